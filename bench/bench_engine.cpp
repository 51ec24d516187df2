// Engine benchmarks: the contact kernel (SIMD against scalar), the cell list, and a full step
// on dense packings at one and two threads, with and without walls. Run: build/bench/bench/bench_engine
#include <benchmark/benchmark.h>

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "packings.hpp"

using namespace interphase;

namespace {

/// The pair kernel alone, in arithmetic Real (double, or float as MixedPrecision runs it).
template <class Model, bool vectorised, class Real = double>
void contact_kernel(benchmark::State& state) {
  auto w = bench::dense_packing<Model>(static_cast<std::size_t>(state.range(0)));
  const auto& nl = w.neighbours();
  const std::size_t m = nl.size();
  std::vector<double> st(m, 0.0), sr(m, 0.0);
  std::vector<Real> out(4 * m);
  const PairKernelPairs pairs{nl.i(), nl.j(), st.data(), sr.data()};
  const PairKernelResults<Real> o{out.data(), out.data() + m, out.data() + 2 * m, out.data() + 3 * m};
  const PairKernelParticles p = w.kernel_particles();
  for (auto _ : state) {
    if constexpr (vectorised)
      compute_pair_forces(w.model(), w.pair_table(), p, pairs, o, 0, m, w.time_step());
    else
      compute_pair_forces_scalar(w.model(), w.pair_table(), p, pairs, o, 0, m, w.time_step());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(m));
  state.counters["pairs"] = static_cast<double>(m);
}

void cell_list_build(benchmark::State& state) {
  auto w = bench::dense_packing<FullModel>(static_cast<std::size_t>(state.range(0)));
  CellList cells;
  for (auto _ : state) {
    cells.build(w.particles().get<field::X>(), w.particles().get<field::Y>(), 1.2e-3);
    benchmark::DoNotOptimize(cells.order().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}

template <class Model, class Precision = DoublePrecision>
void full_step(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  auto w = bench::dense_packing<Model, Precision>(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) w.step();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
  state.counters["threads"] = threads;
  state.counters["pairs_per_particle"] = static_cast<double>(w.neighbours().size()) / static_cast<double>(w.size());
  state.counters["bytes_per_particle"] = static_cast<double>(w.bytes()) / static_cast<double>(w.size());
  // Between rebuilds, and the peak of a rebuild with live springs (its carrying buffers full).
  state.counters["footprint_bytes_per_particle"] =
      static_cast<double>(w.footprint_bytes()) / static_cast<double>(w.size());
  w.refresh_neighbours();
  state.counters["peak_bytes_per_particle"] =
      static_cast<double>(w.peak_footprint_bytes()) / static_cast<double>(w.size());
  state.counters["rebuilds"] = static_cast<double>(w.statistics().neighbour_rebuilds);
}

/// What `interphase run` checks every hundred steps (kind 0: the health check's largest
/// overlap; 1: the energy audit's energies) and every 500 (kind 2: the stiffness monitor's
/// critical step), against a full step's time above.
template <int kind>
void diagnostics(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  auto w = bench::dense_packing<FullModel>(static_cast<std::size_t>(state.range(0)));
  w.run(20);  // springs loaded
  for (auto _ : state) {
    if constexpr (kind == 0) benchmark::DoNotOptimize(w.max_overlap_ratio());
    if constexpr (kind == 1) benchmark::DoNotOptimize(w.energy());
    if constexpr (kind == 2) benchmark::DoNotOptimize(w.current_mode_steps());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
  state.counters["threads"] = threads;
}

// ---- the ceiling: what one core can do of the kernel's three kinds of work ----------------
// bench/ceiling.py combines these with the kernel's counts per pair into an upper bound.

/// Vectorised divisions (kind 0) or square roots (kind 1) of independent doubles: one result
/// per item.
template <int kind>
void ceiling_divide_sqrt(benchmark::State& state) {
  const std::size_t n = 4096;
  AlignedVector<double> a(n), b(n), out(n);
  for (std::size_t k = 0; k < n; ++k) {
    a[k] = 1.0 + 1e-3 * static_cast<double>(k);
    b[k] = 3.0 - 1e-4 * static_cast<double>(k);
  }
  for (auto _ : state) {
    const double* pa = a.data();
    const double* pb = b.data();
    double* po = out.data();
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) po[k] = kind == 0 ? pa[k] / pb[k] : std::sqrt(pa[k]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
}

/// Gathers of doubles at the neighbour list's own indices (i and j of each pair) from a
/// particle array of the benchmark packing: the kernel's access pattern, one item per load.
void ceiling_gather(benchmark::State& state) {
  auto w = bench::dense_packing<FullModel>(static_cast<std::size_t>(state.range(0)));
  const auto& nl = w.neighbours();
  const std::size_t m = nl.size();
  const double* x = w.particles().data<field::X>();
  const std::int32_t* pi = nl.i();
  const std::int32_t* pj = nl.j();
  AlignedVector<double> out(m);
  for (auto _ : state) {
    double* po = out.data();
#pragma omp simd
    for (std::size_t k = 0; k < m; ++k) po[k] = x[pj[k]] - x[pi[k]];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(2 * m));
}

/// dense_packing's lattice, `rows` rows of n / rows disks, between a floor and a ceiling
/// (polylines of one segment per lattice spacing) that every disk of the first and last row
/// touches (overlap up to about 0.2 % of a diameter).
template <class Model>
World<Model> walled_strip(std::size_t n, std::size_t rows, unsigned seed = 1) {
  const ElasticMaterial m = bench::quartz();
  PairTable table(1);
  table.set(0, 0, make_pair_params(m, m, 0.5, 0.1));
  Model model;
  if constexpr (Model::has_damping) model.damping = {0.5, 0.5};
  World<Model> w(model, {m}, table);
  w.reserve(n);
  const std::size_t nx = n / rows;
  const double s = 1.0e-3;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t id = 0;
  for (std::size_t j = 0; j < rows; ++j)
    for (std::size_t i = 0; i < nx; ++i, ++id) {
      const double x = (static_cast<double>(i) + 0.5 * static_cast<double>(j % 2)) * s;
      const double y = static_cast<double>(j) * s * std::sqrt(3.0) / 2.0;
      const double r = 0.5 * s * (1.0 + 0.002 * u(rng) - 0.0008);
      w.add_particle(static_cast<std::int64_t>(id), x, y, r, 0, 1e-3 * (u(rng) - 0.5), 1e-3 * (u(rng) - 0.5),
                     0.1 * (u(rng) - 0.5));
    }
  const double top = static_cast<double>(rows - 1) * s * std::sqrt(3.0) / 2.0;
  std::vector<double> xs, yb, yt;
  for (std::size_t i = 0; i <= nx + 1; ++i) {
    xs.push_back((static_cast<double>(i) - 1.0) * s);
    yb.push_back(-0.4995 * s);
    yt.push_back(top + 0.4995 * s);
  }
  w.add_wall(Wall::polyline("floor", xs, yb, 0));
  w.add_wall(Wall::polyline("ceiling", xs, yt, 0));
  w.set_skin(0.1 * s);
  w.set_time_step(0.2 * w.mode_steps_at_force(1.0).critical());
  w.initialise();
  return w;
}

template <class Model>
void wall_step(benchmark::State& state) {
  omp_set_num_threads(1);
  auto w = walled_strip<Model>(static_cast<std::size_t>(state.range(0)), static_cast<std::size_t>(state.range(1)));
  for (auto _ : state) w.step();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
  state.counters["wall_contacts_per_particle"] =
      static_cast<double>(w.wall_contacts().size()) / static_cast<double>(w.size());
  state.counters["pairs_per_particle"] = static_cast<double>(w.neighbours().size()) / static_cast<double>(w.size());
}
}  // namespace

BENCHMARK_TEMPLATE(ceiling_divide_sqrt, 0)->Name("ceiling/divide");
BENCHMARK_TEMPLATE(ceiling_divide_sqrt, 1)->Name("ceiling/sqrt");
BENCHMARK(ceiling_gather)->Name("ceiling/gather")->Arg(64000);

BENCHMARK_TEMPLATE(contact_kernel, FullModel, true)->Arg(64000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(contact_kernel, FullModel, false)->Arg(64000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(contact_kernel, FullModel, true, float)->Arg(64000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(contact_kernel, FullModel, false, float)->Arg(64000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(contact_kernel, NoRollingModel, true)->Arg(64000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(contact_kernel, FrictionlessModel, true)->Arg(64000)->Unit(benchmark::kMicrosecond);
BENCHMARK(cell_list_build)->Arg(8000)->Arg(64000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(full_step, FullModel)
    ->Args({8000, 1})
    ->Args({8000, 2})
    ->Args({64000, 1})
    ->Args({64000, 2})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
// Cost against particle count (bench/scaling.py draws it): one thread, 2,000 to 1,000,000.
BENCHMARK_TEMPLATE(full_step, FullModel)
    ->Name("scaling/full_step<FullModel>")
    ->ArgsProduct({{2000, 8000, 32000, 128000, 512000, 1000000}, {1}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(full_step, FullModel, MixedPrecision)
    ->Args({8000, 1})
    ->Args({64000, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(full_step, NoRollingModel)
    ->Args({8000, 1})
    ->Args({64000, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(full_step, FrictionlessModel)
    ->Args({8000, 1})
    ->Args({64000, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// The step with walls: 0.49 wall contacts a particle (every disk of 4 rows touches the floor
// or the ceiling) and 0.042 (40 rows, about an interface shear sample's share).
BENCHMARK_TEMPLATE(wall_step, FullModel)
    ->Args({8000, 4})
    ->Args({8000, 40})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

BENCHMARK_TEMPLATE(diagnostics, 0)
    ->Name("diagnostics/max_overlap_ratio")
    ->ArgsProduct({{64000}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(diagnostics, 1)
    ->Name("diagnostics/energy")
    ->ArgsProduct({{64000}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(diagnostics, 2)
    ->Name("diagnostics/current_mode_steps")
    ->ArgsProduct({{64000}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

BENCHMARK_MAIN();

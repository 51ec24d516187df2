// Strain module benchmarks: owner assignment (Eq. 3-3) by ring search against brute force, and
// the whole field (nearest d/r and O'Sullivan 2003) for an 8,000-particle snapshot at 1 D50 and
// D50/4 spacing and on 10^6 grid points, at one and two threads.
// Run: build/bench/bench/bench_strain   (items_per_second = grid points per second)
// Where first-touch page faults are slow (on some virtual machines), fields of 10^6 points are
// dominated by faulting in their ~58 MB; GLIBC_TUNABLES=glibc.malloc.hugetlb=1 lets malloc use
// transparent huge pages and shows the computation itself.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <interphase/core/strain/strain.hpp>

using namespace interphase::strain;

namespace {

/// 8,000 disks, diameters uniform in 0.35-1.05 mm, on a jittered hexagonal lattice of spacing
/// 0.7 mm (160 x 50 sites, about the paper's 128 mm x 28 mm box), and the same particles after
/// a smooth shear with dilation near the bottom and rotations.
struct Snapshots {
  std::vector<std::int64_t> id;
  std::vector<double> x, y, radius, rotation;
  std::vector<double> x1, y1, rotation1;
  Snapshots() {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double s = 0.7e-3;
    for (int j = 0; j < 50; ++j)
      for (int i = 0; i < 160; ++i) {
        const double px = (i + 0.5 * (j % 2) + 0.3 * (u(rng) - 0.5)) * s,
                     py = (j * std::sqrt(3.0) / 2.0 + 0.3 * (u(rng) - 0.5)) * s;
        const double decay = std::exp(-py / 3e-3);
        id.push_back(static_cast<std::int64_t>(id.size()));
        x.push_back(px), y.push_back(py), radius.push_back((0.175 + 0.35 * u(rng)) * 1e-3), rotation.push_back(0.0);
        x1.push_back(px - 1e-3 * decay), y1.push_back(py + 2e-5 * (1.0 - decay)),
            rotation1.push_back(-0.17 * decay + 0.01 * (u(rng) - 0.5));
      }
  }
  [[nodiscard]] Particles ref() const { return {id, x, y, radius, rotation}; }
  [[nodiscard]] Particles cur() const { return {id, x1, y1, radius, rotation1}; }
};

const Snapshots& snapshots() {
  static const Snapshots s;
  return s;
}

/// range(0): 1 for a spacing of one D50, 4 for D50/4, 0 for a grid of about 10^6 points.
Grid bench_grid(std::int64_t arg) {
  const Particles p = snapshots().ref();
  if (arg > 0) {
    const double f = 1.0 / static_cast<double>(arg);
    return grid_over(p, RelativeSpacing{f, f});
  }
  const Bounds b = extent_of(p);
  const double h = std::sqrt((b.x1 - b.x0) * (b.y1 - b.y0) / 1e6);
  return grid_over(b, h, h);
}

void label(benchmark::State& state, const Grid& g) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  state.counters["points"] = static_cast<double>(g.size());
  state.counters["threads"] = static_cast<double>(state.range(1));
}
void count(benchmark::State& state, const Grid& g) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(g.size()));
}

void owners_ring_search(benchmark::State& state) {
  const Grid g = bench_grid(state.range(0));
  label(state, g);
  for (auto _ : state) benchmark::DoNotOptimize(assign_owners(g, snapshots().ref()).data());
  count(state, g);
}

void owners_brute_force(benchmark::State& state) {
  const Grid g = bench_grid(state.range(0));
  label(state, g);
  for (auto _ : state) benchmark::DoNotOptimize(assign_owners_brute_force(g, snapshots().ref()).data());
  count(state, g);
}

template <class Measure, class Method>
void whole_field(benchmark::State& state) {
  const Grid g = bench_grid(state.range(0));
  label(state, g);
  for (auto _ : state) {
    const StrainField f = compute_strain<Measure>(snapshots().ref(), snapshots().cur(), g, Method{});
    benchmark::DoNotOptimize(f.strain.data());
  }
  count(state, g);
}

}  // namespace

BENCHMARK(owners_ring_search)->ArgsProduct({{1, 4, 0}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(owners_brute_force)->ArgsProduct({{1, 4}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(whole_field, GreenStrain, NearestRatio)
    ->ArgsProduct({{1, 4, 0}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(whole_field, SmallStrain, NearestRatio)->Args({4, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(whole_field, GreenStrain, OSullivan2003)
    ->ArgsProduct({{1, 4}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();

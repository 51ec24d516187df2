// Thread scaling of a scene, measured so that a drifting machine cannot fake or hide it: one
// world steps in short chunks that take turns (one thread on each CPU in turn, then two
// threads, ...), so every configuration sees the same minutes of the machine. Where a core's
// speed drifts from one minute to the next (as a virtual machine's may) and cores differ from
// one another, the ratio of two separate runs (one thread, then two) mixes that drift into the
// speed-up.
//
//   bench_scene_threads SCENE.toml [--threads 2] [--chunk 500] [--steps N]
//
// SCENE is a generic scene (bench/compare-lammps writes one); its time step and contact
// model are chosen as `interphase run` chooses them. Prints the particle-steps per second of
// one thread pinned to each CPU and of each thread count, and for each count its speed-up
// against one thread on the mean CPU and on the fastest, and its efficiency (its rate over
// the sum of the rates of as many CPUs, the fastest first); the same figures as one JSON
// line. A further configuration takes its turns too: one copy of the world on each CPU at
// once, one thread each, their rates (each timed on its own CPU) added: what the machine gives
// with every CPU busy (its cores may then run slower, sharing clock limits, caches and
// memory), against which a thread count as large has its `x all busy`. And the same copies
// meeting at a barrier once a step, where the threads of one world meet (`copies in
// lockstep`): a core slowed for a moment (a virtual machine's cores change speed) then holds
// the other back, as it holds back the threads of one world, so their rate over the free
// copies' is what a world whose threads meet every step may hope to get of the machine (a
// fixed-work-quantum measure of its noise), against which the thread count has its
// `x lockstep`. Last, how long a cache line takes to cross between the first two CPUs, timed
// before and after the chunks (JSON: a last row with `line_transfer_ns`): where the host put a
// virtual machine's CPUs changes it several times over, and two threads' scaling with it.
// Errors: a message and exit status 2.
#include <omp.h>
#include <pthread.h>
#include <sched.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "interphase/core/engine/parallel/team_sync.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/scene/build_world.hpp"
#include "scene_loader.hpp"

namespace {

using namespace interphase;

struct Options {
  std::string scene;
  std::vector<int> threads{2};
  std::int64_t chunk = 500;
  std::int64_t steps = 0;  ///< per thread count; 0: the scene's time.steps
};

/// One configuration's chunks: `threads` threads, or one thread pinned to `cpu` (>= 0), or
/// (`all_busy`) one thread on each CPU at once, each stepping its own copy of the world, and
/// with `lockstep` meeting the others at a barrier every step.
struct CountResult {
  int threads = 0;
  int cpu = -1;
  bool all_busy = false;
  bool lockstep = false;
  std::int64_t steps = 0;  ///< of each world
  double seconds = 0.0;
  std::vector<double> copy_seconds = {};  ///< all_busy: each copy's own time (the CPUs differ)
};

/// The CPUs this process may run on.
std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

/// Runs the calling thread on `cpus` only.
void pin_calling_thread(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int c : cpus) CPU_SET(c, &set);
  if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0) throw std::runtime_error("cannot pin the thread");
}

/// How long a cache line takes to cross from CPU `a` to CPU `b` and back, halved, ns: two
/// threads pinned there pass a counter back and forth. Where a virtual machine's CPUs lie on
/// the host decides it (the same two CPUs can differ several times over between placements),
/// and with it what lines that cross cores every step cost two threads.
double line_transfer_ns(int a, int b) {
  struct alignas(64) Ball {
    std::atomic<std::int64_t> count{0};
  } ball;
  constexpr std::int64_t round_trips = 200000;
  std::thread other([&] {
    pin_calling_thread({b});
    for (std::int64_t k = 1; k < 2 * round_trips; k += 2) {
      while (ball.count.load(std::memory_order_acquire) != k) {
      }
      ball.count.store(k + 1, std::memory_order_release);
    }
  });
  pin_calling_thread({a});
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < 2 * round_trips; k += 2) {
    ball.count.store(k + 1, std::memory_order_release);
    while (ball.count.load(std::memory_order_acquire) != k + 2) {
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  other.join();
  return seconds / static_cast<double>(2 * round_trips) * 1e9;
}

template <class Model>
std::vector<CountResult> measure(const scene::SceneSpec& spec, const Options& o) {
  auto world = scene::build_world<Model>(spec);
  scene::plan_time_step(world, spec);
  world.initialise();
  const std::int64_t steps = o.steps > 0 ? o.steps : (spec.time.steps ? *spec.time.steps : 20000);
  const std::vector<int> cpus = allowed_cpus();
  if (cpus.empty()) throw std::runtime_error("cannot read which CPUs this process may run on");
  std::vector<CountResult> results;
  for (const int c : cpus) results.push_back({1, c});
  for (const int t : o.threads) results.push_back({t, -1});
  const int all_cpus = static_cast<int>(cpus.size());
  results.push_back({all_cpus, -1, true});
  results.push_back({all_cpus, -1, true, true});
  for (auto& r : results) r.copy_seconds.assign(r.all_busy ? cpus.size() : 0, 0.0);
  // The copies start from the world's state; each advances in its own turns only, so a scene
  // whose cost changes as it runs is measured a little earlier on them.
  std::vector<decltype(world)> free_copies(cpus.size(), world), lockstep_copies(free_copies);
  TeamSync meeting;
  // Each copy timed on its own thread: the slowest CPU would otherwise set the rate of all
  // (in lockstep it does, which is what that configuration measures).
  const auto run_all_busy = [&](CountResult& r) {
    auto& copies = r.lockstep ? lockstep_copies : free_copies;
    meeting.reset(all_cpus);
    std::vector<std::thread> team;
    std::vector<std::exception_ptr> failed(cpus.size());
    for (std::size_t c = 0; c < cpus.size(); ++c)
      team.emplace_back([&, c] {
        const int me = static_cast<int>(c);
        std::int64_t met = 0;  // barriers passed: one a step, where run() moves the walls
        try {
          pin_calling_thread({cpus[c]});
          omp_set_num_threads(1);  // this thread's own setting: OpenMP's per-thread ICV
          const auto start = std::chrono::steady_clock::now();
          if (r.lockstep)
            copies[c].run(o.chunk, [&] {
              meeting.barrier(me);
              ++met;
            });
          else
            copies[c].run(o.chunk);
          r.copy_seconds[c] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        } catch (...) {
          failed[c] = std::current_exception();
          // The others still meet this one at each of their steps.
          for (; r.lockstep && met < o.chunk; ++met) meeting.barrier(me);
        }
      });
    for (auto& t : team) t.join();
    for (const auto& e : failed)
      if (e) std::rethrow_exception(e);
  };
  // The thread counts' untimed chunks come first, while this thread may use every CPU:
  // OpenMP's threads start now, with that affinity; then each CPU's, then the copies'.
  const auto configure = [&](const CountResult& r) {
    pin_calling_thread(r.cpu >= 0 ? std::vector<int>{r.cpu} : cpus);
    omp_set_num_threads(r.threads);
  };
  const auto run_chunk = [&](CountResult& r) {
    if (r.all_busy) {
      run_all_busy(r);
      return;
    }
    configure(r);
    world.run(o.chunk);
  };
  for (auto it = results.rbegin(); it != results.rend(); ++it) run_chunk(*it);
  for (auto& r : results) r.copy_seconds.assign(r.copy_seconds.size(), 0.0);  // the untimed chunks' times
  while (results.front().steps < steps) {
    for (auto& r : results) {
      const auto start = std::chrono::steady_clock::now();
      run_chunk(r);
      r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      r.steps += o.chunk;
    }
  }
  pin_calling_thread(cpus);
  std::printf("%zu particles, %s, chunks of %lld steps taking turns, %lld steps at each count\n", world.size(),
              Model::describe().c_str(), static_cast<long long>(o.chunk),
              static_cast<long long>(results.front().steps));
  if (world.size() < parallel_threshold && world.neighbours().size() < parallel_threshold)
    std::printf("note: below %zu particles and pairs the engine keeps its loops on one thread: every count runs one\n",
                parallel_threshold);
  return results;
}

int run(const Options& o) {
  const scene::SceneSpec spec = cli::load_scene(o.scene);
  if (spec.interface_shear)
    throw InputError(o.scene +
                     ": an interface shear scene prepares its sample first; give a generic scene "
                     "(bench/compare-lammps writes one)");
  // The line's crossing before and after the timed chunks, between the first two CPUs.
  const std::vector<int> cpus = allowed_cpus();
  std::vector<double> crossing;
  const auto time_crossing = [&] {
    if (cpus.size() < 2) return;
    crossing.push_back(line_transfer_ns(cpus[0], cpus[1]));
    pin_calling_thread(cpus);
  };
  time_crossing();
  std::vector<CountResult> results;
  switch (scene::choose_bundle(spec)) {
    case scene::ModelBundle::full:
      results = measure<FullModel>(spec, o);
      break;
    case scene::ModelBundle::no_rolling:
      results = measure<NoRollingModel>(spec, o);
      break;
    case scene::ModelBundle::frictionless:
      results = measure<FrictionlessModel>(spec, o);
      break;
  }
  time_crossing();
  const double n = static_cast<double>(spec.particles.size());
  // All busy: the copies' own rates added.
  const auto rate = [&](const CountResult& r) {
    const double particle_steps = n * static_cast<double>(r.steps);
    if (!r.all_busy) return particle_steps / r.seconds;
    double sum = 0.0;
    for (const double s : r.copy_seconds) sum += particle_steps / s;
    return sum;
  };
  std::vector<double> single;  // one thread on each CPU, fastest first
  double all_busy = 0.0, lockstep = 0.0;
  for (const auto& r : results) {
    if (r.cpu >= 0) single.push_back(rate(r));
    if (r.all_busy) (r.lockstep ? lockstep : all_busy) = rate(r);
  }
  std::sort(single.begin(), single.end(), std::greater<>());
  double mean = 0.0;
  for (const double r : single) mean += r / static_cast<double>(single.size());
  nlohmann::json line = nlohmann::json::array();
  std::printf("%-22s %12s %16s %16s %11s %11s %11s\n", "", "M p-steps/s", "x 1 (mean CPU)", "x 1 (fastest)",
              "efficiency", "x all busy", "x lockstep");
  for (const auto& r : results) {
    nlohmann::json row{{"threads", r.threads}, {"particle_steps_per_second", rate(r)}};
    const std::string name = r.cpu >= 0   ? "1 thread, CPU " + std::to_string(r.cpu)
                             : r.lockstep ? "copies in lockstep"
                             : r.all_busy ? "1 thread on each CPU"
                                          : std::to_string(r.threads) + " threads";
    std::printf("%-22s %12.2f", name.c_str(), rate(r) / 1e6);
    if (r.cpu >= 0) {
      row["cpu"] = r.cpu;
    } else if (r.all_busy) {
      row["all_cpus_busy"] = true;
      row["speedup_mean_cpu"] = rate(r) / mean;
      std::printf(" %16.3f", rate(r) / mean);
      if (r.lockstep) {
        row["lockstep"] = true;
        row["of_all_cpus_busy"] = rate(r) / all_busy;
        std::printf(" %16s %11s %11.3f", "", "", rate(r) / all_busy);
      }
    } else {
      double best = 0.0;  // the sum of as many CPUs' rates as there are threads, fastest first
      for (std::size_t c = 0; c < std::min(single.size(), static_cast<std::size_t>(r.threads)); ++c) best += single[c];
      row["speedup_mean_cpu"] = rate(r) / mean;
      row["speedup_fastest_cpu"] = rate(r) / single.front();
      row["efficiency"] = rate(r) / best;
      std::printf(" %16.3f %16.3f %11.3f", rate(r) / mean, rate(r) / single.front(), rate(r) / best);
      if (static_cast<std::size_t>(r.threads) == single.size()) {
        row["of_all_cpus_busy"] = rate(r) / all_busy;
        row["of_lockstep_copies"] = rate(r) / lockstep;
        std::printf(" %11.3f %11.3f", rate(r) / all_busy, rate(r) / lockstep);
      }
    }
    std::printf("\n");
    line.push_back(row);
  }
  if (!crossing.empty()) {
    std::printf("a cache line crosses between CPUs %d and %d in %.0f ns before the chunks, %.0f ns after\n", cpus[0],
                cpus[1], crossing.front(), crossing.back());
    line.push_back({{"line_transfer_ns", crossing}, {"cpus", {cpus[0], cpus[1]}}});
  }
  std::printf("%s\n", line.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Thread scaling of a scene: chunks of steps taking turns at each thread count"};
  app.add_option("scene", o.scene, "generic scene file (TOML)")->required();
  app.add_option("--threads", o.threads, "thread counts, comma-separated, to compare with one thread on each CPU")
      ->delimiter(',')
      ->check(CLI::Range(1, 1 << 30));
  app.add_option("--chunk", o.chunk, "steps per turn")->check(CLI::Range(1, 1 << 30));
  app.add_option("--steps", o.steps, "timed steps at each thread count (default: the scene's time.steps)")
      ->check(CLI::Range(1, 1 << 30));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  try {
    return run(o);
  } catch (const InputError& e) {
    std::cerr << "bench_scene_threads: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench_scene_threads: " << e.what() << "\n";
    return 1;
  }
}

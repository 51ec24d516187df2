#!/usr/bin/python3
"""An upper bound on the contact kernel and the full step, from what one core can do.

The pair kernel (kernels/pair_kernel.hpp, double arithmetic) does per pair, for each bundle,
on the benchmark packing (one material, so the pair constants are broadcast, not gathered):

  bundle         divisions  square roots  gathers (8-byte loads at particle index)
  full model         4           5        12 (x, y, vx, vy, omega, r of i and j)
  no rolling         3           4        12
  frictionless       3           3        10

(with several materials add 2 gathers of the materials, 2 of mass coefficients and 5, 4 or 2
of pair constants)
(divisions: 1/|d|, R*, m*, and for rolling I_r of Eq. 15; masses and inertias follow from the
radii, kernels/mass_model.hpp; roots: |d|, sqrt(R* d), the dashpots sqrt(m* k_n), sqrt(m* k_t)
and the rolling one). Everything else is a few dozen multiply-adds, far below these.
bench_engine's ceiling/ benchmarks measure this core's vectorised divide, sqrt and gather rates; the kernel cannot
beat the time its divider needs (division and root share one unit) nor the time its loads
need, and cannot be slower than both together without stalls: so

  optimistic ceiling  = 1 / max(t_divider, t_gathers)       (the two overlap perfectly)
  pessimistic ceiling = 1 / (t_divider + t_gathers)          (they do not overlap at all)

The full step's ceiling keeps the rest of the step (neighbour refresh, walls, gather of forces,
integration) as measured and puts the kernel at its optimistic ceiling.

    bench/ceiling.py [--bench build/bench/bench/bench_engine]
"""
import argparse
import json
import os
import subprocess
import sys

COUNTS = {  # bundle: (divisions, square roots, gathers) per pair
    "FullModel": (4, 5, 12),
    "NoRollingModel": (3, 4, 12),
    "FrictionlessModel": (3, 3, 10),
}


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(root, "build", "bench", "bench", "bench_engine"))
    ap.add_argument("--min-time", type=float, default=0.5)
    args = ap.parse_args()
    if not os.access(args.bench, os.X_OK):
        print(f"ceiling.py: error: {args.bench} is not an executable; build it with "
              "cmake --preset bench && cmake --build --preset bench --target bench_engine", file=sys.stderr)
        return 2
    pattern = "^ceiling/|^contact_kernel<[A-Za-z]+Model, true>|^full_step<[A-Za-z]+Model>/8000/1/"
    r = subprocess.run([args.bench, f"--benchmark_filter={pattern}", "--benchmark_format=json",
                        f"--benchmark_min_time={args.min_time}"], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr, file=sys.stderr)
        return 1
    report = json.loads(r.stdout)
    rate = {b["name"]: b["items_per_second"] for b in report["benchmarks"]}
    extra = {b["name"]: b for b in report["benchmarks"]}
    div, sqrt, gather = rate["ceiling/divide"], rate["ceiling/sqrt"], rate["ceiling/gather/64000"]
    ctx = report["context"]
    print(f"one core of {ctx.get('host_name', '?')} ({ctx.get('mhz_per_cpu', '?')} MHz), load {ctx.get('load_avg', '?')}")
    print(f"vectorised: {div / 1e6:.0f} M divisions/s, {sqrt / 1e6:.0f} M square roots/s, {gather / 1e6:.0f} M gathers/s\n")
    print("| bundle | kernel, M pairs/s | ceiling, M pairs/s (pessimistic - optimistic) | fraction of the optimistic | "
          "full step, M particle-steps/s | its ceiling | fraction |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for bundle, (n_div, n_sqrt, n_gather) in COUNTS.items():
        t_divider = n_div / div + n_sqrt / sqrt
        t_loads = n_gather / gather
        optimistic, pessimistic = 1 / max(t_divider, t_loads), 1 / (t_divider + t_loads)
        kernel = rate[f"contact_kernel<{bundle}, true>/64000"]
        step_name = f"full_step<{bundle}>/8000/1/real_time"
        step = rate[step_name]
        pairs = extra[step_name]["pairs_per_particle"]
        # Seconds per particle-step outside the kernel, kept; the kernel at its ceiling.
        rest = 1 / step - pairs / kernel
        step_ceiling = 1 / (rest + pairs / optimistic)
        print(f"| {bundle} | {kernel / 1e6:.1f} | {pessimistic / 1e6:.0f} - {optimistic / 1e6:.0f} | "
              f"{kernel / optimistic:.2f} | {step / 1e6:.1f} | {step_ceiling / 1e6:.1f} | {step / step_ceiling:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Cost of a full step against particle count, 2,000 to 1,000,000 particles, one thread.

Runs the `scaling/` benchmarks of bench_engine (a dense hexagonal packing of 1 mm disks, full
model: Hertz, Mindlin, EPSD rolling, damping), writes scaling.csv and scaling.png (log-log,
with the line of linear cost through the smallest case) to OUT, and prints a Markdown table.

    bench/scaling.py [--bench build/bench/bench/bench_engine] [--out out/scaling] [--min-time 0.5]
"""
import argparse
import csv
import json
import os
import subprocess
import sys


def main() -> int:
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(root, "build", "bench", "bench", "bench_engine"))
    ap.add_argument("--out", default=os.path.join(root, "out", "scaling"))
    ap.add_argument("--min-time", type=float, default=0.5, help="seconds per benchmark (Google Benchmark)")
    args = ap.parse_args()
    if not os.access(args.bench, os.X_OK):
        print(f"scaling.py: error: {args.bench} is not an executable; build it with "
              "cmake --preset bench && cmake --build --preset bench --target bench_engine", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    run = subprocess.run([args.bench, "--benchmark_filter=^scaling/", "--benchmark_format=json",
                          f"--benchmark_min_time={args.min_time}"], capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stderr, file=sys.stderr)
        return 1
    report = json.loads(run.stdout)
    rows = []
    for b in report["benchmarks"]:
        n = int(b["name"].split("/")[2])
        seconds = b["real_time"] * {"us": 1e-6, "ms": 1e-3, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
        rows.append({"particles": n, "step_ms": 1e3 * seconds, "ns_per_particle_step": 1e9 * seconds / n,
                     "million_particle_steps_per_s": b["items_per_second"] / 1e6,
                     "bytes_per_particle": b["bytes_per_particle"],
                     "footprint_bytes_per_particle": b["footprint_bytes_per_particle"],
                     "peak_bytes_per_particle": b["peak_bytes_per_particle"],
                     "pairs_per_particle": b["pairs_per_particle"]})
    rows.sort(key=lambda r: r["particles"])
    with open(os.path.join(args.out, "scaling.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    ctx = report["context"]
    print(f"host {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
          f"load {ctx.get('load_avg', '?')}; one thread\n")
    print("| particles | ms per step | ns per particle-step | M particle-steps/s | bytes per particle: state "
          "| all, between rebuilds | all, peak of a rebuild |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['particles']:,} | {r['step_ms']:.3g} | {r['ns_per_particle_step']:.1f} | "
              f"{r['million_particle_steps_per_s']:.1f} | {r['bytes_per_particle']:.1f} | "
              f"{r['footprint_bytes_per_particle']:.1f} | {r['peak_bytes_per_particle']:.1f} |")
    first, last = rows[0], rows[-1]
    print(f"\ncost per particle-step at {last['particles']:,} is {last['ns_per_particle_step'] / first['ns_per_particle_step']:.2f} "
          f"times that at {first['particles']:,}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("scaling.py: matplotlib missing, no figure (apt-get install python3-matplotlib)", file=sys.stderr)
        return 0
    n = [r["particles"] for r in rows]
    t = [r["step_ms"] for r in rows]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.loglog(n, t, "o-", label="full step, full model, 1 thread")
    ax.loglog(n, [t[0] * k / n[0] for k in n], "--", color="grey", label="linear in N")
    ax.set_xlabel("particles")
    ax.set_ylabel("wall time per step, ms")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "scaling.png"), dpi=120)
    print(f"wrote {os.path.join(args.out, 'scaling.csv')} and scaling.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""What reading and writing the particle arrays costs from Python, 10^6 particles by default.

Builds a hexagonal packing of 1 mm disks (a particles file in a temporary directory), opens it
as interphase.Simulation, takes a few steps so the engine has reordered its store by cell (the
arrays then gather across the whole store to come out in id order), and times each array read
and the velocity write, the median of --repeats. Prints a Markdown table.

    PYTHONPATH=build/release/python bench/python_arrays.py [--particles 1000000] [--repeats 20]
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

import numpy as np

import interphase

SCENE = """
[model]
gravity = [0.0, -9.81]
damping_normal = 0.3
[[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3
[[friction]]
pair = ["sand", "sand"]
sliding = 0.5
[particles_file]
path = "particles.csv"
[time]
steps = 10
"""


def write_packing(path, n, seed):
    """n disks of radius 0.5 mm on a hexagonal lattice 1 mm apart, ids shuffled."""
    side = int(np.ceil(np.sqrt(n)))
    k = np.arange(n)
    row, col = k // side, k % side
    x = 1e-3 * col + 0.5e-3 * (row % 2)
    y = np.sqrt(3) / 2 * 1e-3 * row
    ids = np.random.default_rng(seed).permutation(n) + 1
    with open(path, "w", encoding="ascii") as f:
        f.write("id,x,y,radius,material\n")
        for i, a, b in zip(ids, x, y):
            f.write(f"{i},{a!r},{b!r},0.0005,sand\n")


def median_ms(f, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="interphase-arrays-") as d:
        write_packing(os.path.join(d, "particles.csv"), args.particles, 1)
        t = time.perf_counter()
        sim = interphase.Simulation.from_string(SCENE, base_dir=d, threads=args.threads)
        opened = time.perf_counter() - t
    sim.step(10)
    v = sim.velocities
    ids = sim.ids
    rows = [
        ("ids", lambda: sim.ids),
        ("positions (N x 2)", lambda: sim.positions),
        ("velocities (N x 2)", lambda: sim.velocities),
        ("radius", lambda: sim.radius),
        ("omega", lambda: sim.omega),
        ("forces (N x 2)", lambda: sim.forces),
        ("velocities = v (all)", lambda: setattr(sim, "velocities", v)),
        ("set_velocities(ids, v) (all, by id)", lambda: sim.set_velocities(ids, v)),
    ]
    print(f"{len(sim):,} particles, {sim.reorders} reorders of the store, opened in {opened:.1f} s "
          f"({args.threads} thread{'s' if args.threads != 1 else ''}, interphase {interphase.__version__})\n")
    print("| array | median ms |\n|---|---|")
    for name, f in rows:
        print(f"| {name} | {median_ms(f, args.repeats):.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

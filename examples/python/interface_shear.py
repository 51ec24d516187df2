#!/usr/bin/python3
"""An interface shear test driven from Python: prepare the sample, shear it with a callback
that reports what the grains do, plot the stress ratio with matplotlib, and compute the strain
field of the whole shear from the particle arrays.

    PYTHONPATH=build/release/python examples/python/interface_shear.py \\
        [--scene tools/scenes/simulation-A.toml] [--out out/python-A] [--every-mm 1.0]

Writes OUT (the run directory, as `interphase run` writes it) and OUT/stress_ratio.png.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import interphase  # noqa: E402


def main() -> int:
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default=os.path.join(root, "tools", "scenes", "simulation-A.toml"))
    ap.add_argument("--out", default=os.path.join(root, "out", "python-A"))
    ap.add_argument("--every-mm", type=float, default=1.0, help="shear between the callback's reports, mm")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()

    test = interphase.InterfaceShear.from_file(args.scene, out=args.out, threads=args.threads)
    test.prepare()
    start = test.snapshot()  # the grains at the start of shearing, in id order
    print(f"{len(test)} grains, porosity {test.summary()['porosity']:.3f}, time step {test.dt:.3g} s")

    def report(t):
        """At every --every-mm: how much of the friction the grain contacts have mobilised."""
        c = t.contacts()
        grains = c["j"] >= 0  # grain on grain; a wall contact has j = -1 - wall
        mobilised = np.abs(c["ft"][grains]).sum() / c["fn"][grains].sum()
        print(f"{t.shear_displacement_mm:5.2f} mm: stress ratio {t.series['stress_ratio'][-1]:.3f}, "
              f"{c['sliding'][grains].mean():5.1%} of {grains.sum()} grain contacts sliding, "
              f"sum |ft| / sum fn = {mobilised:.3f}, top wall {t.walls[1].force[1]:.1f} N")

    test.shear(every_mm=args.every_mm, callback=report)
    summary = test.summary()

    s = test.series
    fig, ax = plt.subplots(figsize=(6.0, 3.5), layout="constrained")
    ax.plot(s["shear_displacement_mm"], s["stress_ratio"], lw=0.8, label="stress ratio")
    ax.plot(s["shear_displacement_mm"], s["interior_stress_ratio"], lw=0.8, label="interior asperities")
    if summary["first_peak_stress_ratio"] is not None:
        ax.plot(summary["shear_displacement_at_first_peak_mm"], summary["first_peak_stress_ratio"], "o",
                label="first peak")
    ax.set_xlabel("shear displacement (mm)")
    ax.set_ylabel("shear / normal stress")
    ax.legend(frameon=False)
    fig.savefig(os.path.join(args.out, "stress_ratio.png"), dpi=150)

    # The strain of the whole shear from the arrays (the paper's method, D50/2 grid), and where
    # the shear concentrates: the row of the largest mean shear strain.
    field = interphase.strain(start, test.snapshot(), spacing="0.5d50", measure="green", method="nearest")
    rows = np.nanmean(np.where(field["inside"], field["gamma_max"], np.nan), axis=1)
    top = int(np.nanargmax(rows))
    d50 = summary["d50_m"]
    print(f"first peak {summary['first_peak_stress_ratio']:.3f} at {summary['shear_displacement_at_first_peak_mm']:.2f} mm, "
          f"residual {summary['residual_stress_ratio']:.3f}, dilation {summary['max_dilation_mm']:.3f} mm")
    band = summary["shear_band_thickness_d50"]
    print(f"strongest shear {rows[top]:.3f} at {(field['y'][top, 0] - summary['surface_top_m']) / d50:.1f} D50 "
          f"above the asperities' tops; band thickness {'n/a' if band is None else f'{band:.1f}'} D50 (column)")
    print(f"wrote {args.out} and {os.path.join(args.out, 'stress_ratio.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

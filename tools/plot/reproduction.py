#!/usr/bin/python3
"""The figures of the reproduction report (interphase sweep --report DIR): it only draws.

DIR holds sweep output directories (sweep.json, summary.csv and ensemble.csv, as
`interphase sweep SWEEP.toml --out DIR/NAME` writes them). For each, sweep.py draws its
figures; then DIR/figures/table31_peaks.png shows the first peak's ensemble mean and 95 %
interval against the varied geometry, one panel per group of Table 3.1, the paper's material
strength dashed, and DIR/figures/calibration_map.png each calibration setting's band against
its first peak beside the paper's. The findings, their intervals and verdicts are computed by the command
(tools/cli/reproduction_report.cpp) and written to DIR/findings.json and DIR/REPRODUCTION.md.
Usage: reproduction.py DIR
"""
import csv
import json
import math
import os
import subprocess
import sys

MATERIAL_STRENGTH = 0.63  # the paper's saturation of the peak stress ratio (section 3.4.3)


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def ensemble_points(directory, suffix):
    """(x, mean, ci95) of the first peak against the varied key ending in `suffix`."""
    with open(os.path.join(directory, "sweep.json")) as f:
        sweep = json.load(f)
    key = next((k for k in sweep["varied"] if k.endswith(suffix)), None)
    path = os.path.join(directory, "ensemble.csv")
    if key is None or not os.path.isfile(path):
        return []
    with open(path) as f:
        rows = list(csv.DictReader(f))
    pts = [(number(r[key]), number(r["first_peak_stress_ratio_mean"]), number(r["first_peak_stress_ratio_ci95"]))
           for r in rows]
    return sorted(p for p in pts if p[0] is not None and p[1] is not None)


def draw_table31(directory, panels):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = {".rt_d50": "$R_t/D_{50}$ (group 1)", ".sr_d50": "$S_r/D_{50}$ (group 2)", ".sw_d50": "$S_w/D_{50}$ (group 3)"}
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6), squeeze=False, sharey=True)
    for ax, (sub, suffix, pts) in zip(axes[0], panels):
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] or 0.0 for p in pts], fmt="o-", color="C0",
                    capsize=3, label="engine: first peak, mean and 95 %")
        ax.axhline(MATERIAL_STRENGTH, color="0.4", ls="--", lw=1, label="paper: material strength")
        if all(p[0] > 0 for p in pts) and max(p[0] for p in pts) / min(p[0] for p in pts) > 20:
            ax.set_xscale("log")
        ax.set_xlabel(labels[suffix])
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("peak stress ratio")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.join(directory, "figures"), exist_ok=True)
    path = os.path.join(directory, "figures", "table31_peaks.png")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print("wrote", path)


PAPER_PEAK_A, PEAK_READING = 0.577, 0.02  # Simulation A's first peak (tan 30 degrees) and its reading
PAPER_BAND, BAND_READING = (8.0, 10.0), 1.0  # "8 to 10 D50" and the reading of a band edge
CALIBRATION_SWEEPS = ("calibration", "preparation")


def draw_calibration_map(directory, subs):
    """Each calibration setting's band against its first peak (means and 95 % intervals both ways,
    every run a dot), beside the paper's peak and band: where the settings can reach together."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    measures = (("band_column_decay_10_d50", "band, column 9 at 2 mm, 10 % decay (D50)"),
                ("band_strain_strips_p90_d50", "band, strain strips p90 at steady state (D50)"))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), squeeze=False)
    colours = {}
    for ax, (key, label) in zip(axes[0], measures):
        lo, hi = PAPER_BAND[0] - BAND_READING, PAPER_BAND[1] + BAND_READING
        ax.add_patch(plt.Rectangle((PAPER_PEAK_A - PEAK_READING, lo), 2 * PEAK_READING, hi - lo, color="0.85",
                                   zorder=0, label="paper: Simulation A's peak and band, as read"))
        for sub in subs:
            name = os.path.basename(sub)
            with open(os.path.join(sub, "summary.csv")) as f:
                runs = [r for r in csv.DictReader(f) if r["status"] == "finished"]
            ax.scatter([number(r["first_peak_stress_ratio"]) for r in runs], [number(r[key]) for r in runs], s=6,
                       color="0.6", zorder=1)
            with open(os.path.join(sub, "ensemble.csv")) as f:
                rows = list(csv.DictReader(f))
            mu_key = next((k for k in rows[0] if k.endswith(".rolling_friction")), None) if rows else None
            face_key = next((k for k in rows[0] if k.endswith(".friction_surface")), None) if rows else None
            for r in rows:
                mu = number(r[mu_key]) if mu_key else None
                colour = colours.setdefault(mu, f"C{len(colours)}")
                marker = "^" if name == "preparation" else ("s" if face_key and number(r[face_key]) == 0.9 else "o")
                ax.errorbar(number(r["first_peak_stress_ratio_mean"]), number(r[f"{key}_mean"]),
                            xerr=number(r["first_peak_stress_ratio_ci95"]) or 0.0, yerr=number(r[f"{key}_ci95"]) or 0.0,
                            fmt=marker, color=colour, capsize=2, ms=5, lw=0.8, zorder=2)
        ax.set_xlabel("first peak stress ratio")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    handles = [plt.Line2D([], [], color=c, marker="o", ls="", label=f"mu_r {mu:g}") for mu, c in colours.items() if mu]
    handles += [plt.Line2D([], [], color="k", marker=m, ls="", label=t)
                for m, t in (("o", "faces 0.05"), ("s", "faces 0.9"), ("^", "preparation friction varied"))]
    handles.append(plt.Rectangle((0, 0), 1, 1, color="0.85", label="paper, as read"))
    axes[0][1].legend(handles=handles, fontsize=7, loc="best")
    fig.suptitle("Calibration map: Simulation A, each setting's mean and 95 % interval (3 samples), runs as dots")
    fig.tight_layout()
    path = os.path.join(directory, "figures", "calibration_map.png")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print("wrote", path)


def main(directory):
    here = os.path.dirname(os.path.abspath(__file__))
    ok = True
    for name in sorted(os.listdir(directory)):
        sub = os.path.join(directory, name)
        if os.path.isfile(os.path.join(sub, "sweep.json")):
            ok = subprocess.run([sys.executable, os.path.join(here, "sweep.py"), sub], check=False).returncode == 0 and ok
    panels = []
    for name, suffix in (("group-1", ".rt_d50"), ("group-2", ".sr_d50"), ("group-3", ".sw_d50")):
        sub = os.path.join(directory, name)
        if os.path.isfile(os.path.join(sub, "sweep.json")):
            pts = ensemble_points(sub, suffix)
            if pts:
                panels.append((sub, suffix, pts))
    if panels:
        draw_table31(directory, panels)
    calibration = [os.path.join(directory, n) for n in CALIBRATION_SWEEPS
                   if os.path.isfile(os.path.join(directory, n, "ensemble.csv"))]
    if calibration:
        draw_calibration_map(directory, calibration)
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: reproduction.py DIR")
    sys.exit(main(sys.argv[1]))

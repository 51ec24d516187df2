#!/usr/bin/python3
"""Figures of a sweep (interphase sweep): DIR/summary.csv and DIR/sweep.json in, PNGs out.

  figures/sweep_peak.png       peak stress ratio against each varied number (one panel each)
  figures/sweep_thickness.png  shear band thickness (both measures) against peak stress ratio
  figures/sweep_column9.png    column 9's horizontal displacement against height, every finished
                               case, at 1 and 2 mm of shear (Figures 3.8 and 3.12)

The peak is the paper's (first_peak_stress_ratio: the first maximum followed by softening);
the largest value of the series is drawn beside it, hollow.
Usage: sweep.py DIR
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def label_of(key):
    names = {"rt_d50": "$R_t/D_{50}$", "sr_d50": "$S_r/D_{50}$", "sw_d50": "$S_w/D_{50}$", "height": "sample height (m)",
             "seed": "surface seed"}
    last = key.rsplit(".", 1)[-1]
    return names.get(last, last)


def main(directory):
    with open(os.path.join(directory, "sweep.json")) as f:
        sweep = json.load(f)
    with open(os.path.join(directory, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    out = os.path.join(directory, "figures")
    os.makedirs(out, exist_ok=True)
    title = sweep.get("title") or sweep.get("name", "")
    numeric = [k for k in sweep["varied"] if all(number(r[k]) is not None for r in rows)]

    panels = max(1, len(numeric))
    fig, axes = plt.subplots(1, panels, figsize=(4.8 * panels, 3.8), squeeze=False)
    for ax, key in zip(axes[0], numeric or [None]):
        if key is None:
            ax.text(0.5, 0.5, "no numeric key varied", ha="center", va="center", transform=ax.transAxes)
            continue
        pts = sorted((number(r[key]), number(r["first_peak_stress_ratio"]), number(r["peak_stress_ratio"])) for r in rows)
        xs = [p[0] for p in pts if p[1] is not None]
        ax.plot(xs, [p[1] for p in pts if p[1] is not None], "o-", color="C0", label="first peak")
        ax.plot([p[0] for p in pts if p[2] is not None], [p[2] for p in pts if p[2] is not None], "o", mfc="none",
                color="C1", label="largest")
        positive = [p[0] for p in pts if p[0] > 0]
        if positive and len(positive) == len(pts) and max(positive) / min(positive) > 20:
            ax.set_xscale("log")
        ax.set_xlabel(label_of(key))
        ax.set_ylabel("stress ratio $\\tau/\\sigma_n$")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    path = os.path.join(out, "sweep_peak.png")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print("wrote", path)

    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    for column, marker, name in (("band_thickness_profile_d50", "o", "column profile"),
                                 ("band_thickness_strain_d50", "s", "strain field")):
        pts = [(number(r["first_peak_stress_ratio"]), number(r[column])) for r in rows]
        pts = [p for p in pts if p[0] is not None and p[1] is not None]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker, label=name)
    ax.set_xlabel("peak stress ratio")
    ax.set_ylabel("shear band thickness ($D_{50}$)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "sweep_thickness.png")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print("wrote", path)

    draw_column9(directory, sweep, rows, out, title)


def column_profile(case_dir, label, column=9, bin_mm=0.7):
    """(height mm, mean ux mm) of one column at one snapshot, in bins of one D50, or None."""
    path = os.path.join(case_dir, "columns.csv")
    if not os.path.isfile(path):
        return None
    bins = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["snapshot_mm"] != label or int(r["column"]) != column:
                continue
            k = int(float(r["y0_mm"]) // bin_mm)
            s = bins.setdefault(k, [0.0, 0])
            s[0] += float(r["ux_mm"])
            s[1] += 1
    if not bins:
        return None
    ks = sorted(bins)
    return [(k + 0.5) * bin_mm for k in ks], [bins[k][0] / bins[k][1] for k in ks]


def draw_column9(directory, sweep, rows, out, title):
    labels = ("1.00", "2.00")
    fig, axes = plt.subplots(1, len(labels), figsize=(9.0, 4.2), squeeze=False, sharey=True)
    drawn = 0
    for ax, label in zip(axes[0], labels):
        for i, r in enumerate(rows):
            if r["status"] != "finished":
                continue
            prof = column_profile(os.path.join(directory, "cases", r["case"]), label)
            if prof is None:
                continue
            ax.plot(prof[1], prof[0], "-", lw=1.2, color=plt.cm.viridis(i / max(1, len(rows) - 1)), label=r["case"])
            drawn += 1
        ax.set_title(f"{float(label):g} mm of shear")
        ax.set_xlabel("horizontal displacement of column 9 (mm)")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("initial height (mm)")
    if drawn == 0:
        plt.close(fig)
        print("sweep.py: no finished case has column 9 at 1 or 2 mm; sweep_column9.png skipped", file=sys.stderr)
        return
    axes[0][-1].legend(fontsize=7, loc="upper left")
    fig.suptitle(title)
    fig.tight_layout()
    path = os.path.join(out, "sweep_column9.png")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print("wrote", path)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: sweep.py DIR")
    main(sys.argv[1])

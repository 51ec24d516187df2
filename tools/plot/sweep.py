#!/usr/bin/python3
"""Figures of a sweep (interphase sweep): DIR/summary.csv and DIR/sweep.json in, PNGs out.

  figures/sweep_peak.png       peak stress ratio against each varied number (one panel each)
  figures/sweep_thickness.png  shear band thickness (both measures) against peak stress ratio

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


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: sweep.py DIR")
    main(sys.argv[1])

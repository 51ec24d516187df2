#!/usr/bin/python3
"""Figures of a sweep (interphase sweep): DIR/ensemble.csv, DIR/summary.csv and DIR/sweep.json
in, PNGs out. It only draws: the statistics are the command's (ensemble.csv).

  figures/sweep_peak.png       peak stress ratio against each varied number (one panel each):
                               the mean over the grain samples with its 95 % interval, and each
                               sample as a small dot
  figures/sweep_thickness.png  shear band thickness (the column's 10 % decay at 2 mm and the
                               strain strips' 90th percentile) against peak stress ratio, means
                               with their intervals
  figures/sweep_column9.png    column 9's horizontal displacement against height at 1 and 2 mm
                               of shear (Figures 3.8 and 3.12): the binned profile bands.json
                               holds, for the first sample of every case

The peak is the paper's (first_peak_stress_ratio: the first maximum followed by softening).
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


def read_csv(path):
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def main(directory):
    with open(os.path.join(directory, "sweep.json")) as f:
        sweep = json.load(f)
    rows = read_csv(os.path.join(directory, "summary.csv"))
    ensembles = read_csv(os.path.join(directory, "ensemble.csv"))
    out = os.path.join(directory, "figures")
    os.makedirs(out, exist_ok=True)
    title = sweep.get("title") or sweep.get("name", "")
    keys = [k for k in sweep["varied"] if k != "interface_shear.sample.seed"]
    numeric = [k for k in keys if ensembles and all(number(e[k]) is not None for e in ensembles)]

    panels = max(1, len(numeric))
    fig, axes = plt.subplots(1, panels, figsize=(4.8 * panels, 3.8), squeeze=False)
    for ax, key in zip(axes[0], numeric or [None]):
        if key is None:
            ax.text(0.5, 0.5, "no numeric key varied", ha="center", va="center", transform=ax.transAxes)
            continue
        pts = sorted((number(e[key]), number(e["first_peak_stress_ratio_mean"]), number(e["first_peak_stress_ratio_ci95"]))
                     for e in ensembles)
        pts = [p for p in pts if p[1] is not None]
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] or 0.0 for p in pts], fmt="o-", color="C0",
                    capsize=3, label="first peak: mean, 95 %")
        samples = [(number(r[key]), number(r["first_peak_stress_ratio"])) for r in rows if r["status"] == "finished"]
        samples = [p for p in samples if p[0] is not None and p[1] is not None]
        ax.plot([p[0] for p in samples], [p[1] for p in samples], ".", color="C0", alpha=0.35, ms=4,
                label="each sample")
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
    for column, marker, name in (("band_column_decay_10_d50", "o", "column 9 at 2 mm, 10 % decay"),
                                 ("band_strain_strips_p90_d50", "s", "strain strips, 90th percentile")):
        pts = [(number(e["first_peak_stress_ratio_mean"]), number(e[column + "_mean"]), number(e[column + "_ci95"]))
               for e in ensembles]
        pts = [p for p in pts if p[0] is not None and p[1] is not None]
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] or 0.0 for p in pts], fmt=marker, capsize=3,
                    label=name)
    ax.set_xlabel("peak stress ratio (mean)")
    ax.set_ylabel("shear band thickness ($D_{50}$)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "sweep_thickness.png")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print("wrote", path)

    draw_column9(directory, rows, out, title)


def column_profile(case_dir, label):
    """(heights, v) of the column profile bands.json holds at the snapshot `label`, in D50 above
    the surface top and as a fraction of the boundary displacement; None if absent."""
    path = os.path.join(case_dir, "bands.json")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        bands = json.load(f)
    for s in bands.get("snapshots", []):
        if s.get("label") == label:
            bins = s.get("profile", {}).get("bins_z_v_count", [])
            if bins:
                return [b[0] for b in bins], [b[1] for b in bins]
    return None


def draw_column9(directory, rows, out, title):
    labels = ("1.00", "2.00")
    first = [r for r in rows if r["status"] == "finished" and r.get("replicate", "1") == "1"]
    fig, axes = plt.subplots(1, len(labels), figsize=(9.0, 4.2), squeeze=False, sharey=True)
    drawn = 0
    for ax, label in zip(axes[0], labels):
        for i, r in enumerate(first):
            prof = column_profile(os.path.join(directory, "cases", r["case"]), label)
            if prof is None:
                continue
            ax.plot(prof[1], prof[0], "-", lw=1.2, color=plt.cm.viridis(i / max(1, len(first) - 1)), label=r["case"])
            drawn += 1
        ax.set_title(f"{float(label):g} mm of shear")
        ax.set_xlabel("horizontal displacement / boundary's")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("initial height above the tips ($D_{50}$)")
    if drawn == 0:
        plt.close(fig)
        print("sweep.py: no finished case has its column profile at 1 or 2 mm; sweep_column9.png skipped",
              file=sys.stderr)
        return
    axes[0][-1].legend(fontsize=7, loc="upper right")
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

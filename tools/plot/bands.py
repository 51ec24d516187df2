#!/usr/bin/python3
"""Figures of `interphase bands RUNDIR` (core/analysis/shear_band.hpp): strain maps with the
detected band outlined, and the column displacement and strain profiles against height in D50
with the band marked (the paper's Figures 3.6, 3.8 and 3.12).

    bands.py RUNDIR [--dpi N]

Reads RUNDIR/bands.json, the grids it names under RUNDIR/strain/, RUNDIR/columns.csv and
RUNDIR/surface.csv (if there is one); writes into RUNDIR/figures/:

  bands-strain-U.UUmm.png  gamma_max (the paper's method above, O'Sullivan's below) at the
                           snapshot of the thickness and at the one nearest the peak: the
                           band-level and mound-level outlines of the 3x3-smoothed field, the
                           band's top, the mound's peak and the principal axes of S2 and of
                           the rupture bands at the ends
  bands-profiles.png       left: v = ux / boundary displacement of the column's particles
                           against height above the surface in D50, each snapshot with its
                           binned profile and band top; right: the row-averaged gamma_max of
                           the strain field with its band top

Exit status 2 for bad input (a missing file or key), with the reason on stderr. Needs
python3-matplotlib and numpy (Debian's /usr/bin/python3).
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


class InputError(Exception):
    pass


def read_json(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file (run `interphase bands` first)")
    with open(path, encoding="utf-8") as f:
        try:
            return json.load(f)
        except json.JSONDecodeError as e:
            raise InputError(f"{path}: not valid JSON: {e}") from e


def read_csv(path, columns):
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    for c in columns:
        if c not in header:
            raise InputError(f"{path}:1: column {c}: missing from the header")
    data = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True, dtype=float))
    return {c: data[c] for c in columns}


def read_grid(path):
    """x, y (m) and gamma_max as 2D arrays (rows of constant y), NaN outside the sample."""
    g = read_csv(path, ["x", "y", "gamma_max", "inside"])
    x, y = g["x"], g["y"]
    changes = np.nonzero(y != y[0])[0]
    nx = int(changes[0]) if len(changes) else len(x)
    if len(x) % nx:
        raise InputError(f"{path}: {len(x)} points do not form rows of {nx}")
    shape = (len(x) // nx, nx)
    gamma = np.where(g["inside"] > 0, g["gamma_max"], np.nan).reshape(shape)
    return x.reshape(shape), y.reshape(shape), gamma


def smoothed(gamma):
    """The 3x3 mean over inside points (NaN outside), as shear_band.hpp's smoothed_gamma."""
    inside = np.isfinite(gamma)
    values = np.where(inside, gamma, 0.0)
    padded_v = np.pad(values, 1)
    padded_n = np.pad(inside.astype(float), 1)
    total = np.zeros_like(values)
    count = np.zeros_like(values)
    ny, nx = values.shape
    for dj in (0, 1, 2):
        for di in (0, 1, 2):
            total += padded_v[dj:dj + ny, di:di + nx]
            count += padded_n[dj:dj + ny, di:di + nx]
    return np.where(inside, total / np.maximum(count, 1), np.nan)


def draw_axis(ax, axis, d50_mm, colour, label):
    if not axis.get("found"):
        return
    cx, cy = axis["centroid_m"]
    half = 0.5 * axis["length_d50"] * d50_mm
    a = np.radians(axis["from_plus_x_deg"])
    xs = 1e3 * cx + half * np.cos(a) * np.array([-1, 1])
    ys = 1e3 * cy + half * np.sin(a) * np.array([-1, 1])
    ax.plot(xs, ys, color=colour, lw=1.6, label=f"{label}: {axis['theta_deg']:.1f}°")


def strain_figure(run, bands, snap, surface, out, dpi):
    d50_mm = 1e3 * bands["d50_m"]
    top_mm = 1e3 * bands["surface_top_m"]
    x0, x1 = (1e3 * v for v in bands["rough_section_m"])
    panels = [("nearest", "the paper's method (Eqs. 3-1 to 3-4)"), ("osullivan", "O'Sullivan et al. 2003")]
    grids = [read_grid(os.path.join(run, snap["strain_grids"][m])) for m, _ in panels]
    finite = np.concatenate([g[2][np.isfinite(g[2])] for g in grids])
    vmax = float(np.percentile(finite, 99)) if finite.size else 1.0
    x, y = grids[0][0], grids[0][1]
    aspect = (y.max() - y.min()) / max(x.max() - x.min(), 1e-12)
    fig, axes = plt.subplots(2, 1, figsize=(10, 2 * (10 * aspect + 0.9)), constrained_layout=True)
    strain = snap["strain"]
    for ax, (x, y, gamma), (method, title) in zip(axes, grids, panels):
        mesh = ax.pcolormesh(1e3 * x, 1e3 * y, gamma, shading="nearest", cmap="jet", vmin=0.0, vmax=vmax or 1.0)
        if surface is not None:
            ax.plot(1e3 * surface["x_m"], 1e3 * surface["y_m"], color="k", lw=0.8)
        if method == "nearest" and strain.get("found"):
            s = smoothed(gamma)
            levels = [lv for lv in (snap["mound"].get("level"), strain["level"]) if lv is not None]
            if levels:
                ax.contour(1e3 * x, 1e3 * y, np.nan_to_num(s, nan=0.0), levels=sorted(set(levels)), colors=["w", "k"][: len(set(levels))],
                           linewidths=[0.8, 1.2][: len(set(levels))], linestyles=["--", "-"][: len(set(levels))])
            band_top = top_mm + strain["thickness_d50"] * d50_mm
            ax.plot([x0, x1], [band_top, band_top], color="m", lw=1.2, ls=":",
                    label=f"band top: {strain['thickness_d50']:.1f} D50 (strain)")
            m = snap["mound"]
            if m.get("found"):
                ax.plot(1e3 * m["x_m"], top_mm + m["height_d50"] * d50_mm, marker="v", color="w", mec="k", ms=8, ls="",
                        label=f"mound: {m['height_d50']:.1f} D50")
            draw_axis(ax, snap["S2"], d50_mm, "w", "S2")
            draw_axis(ax, snap["rupture_right"], d50_mm, "orange", "right end")
            draw_axis(ax, snap["rupture_left"], d50_mm, "yellow", "left end")
            ax.legend(loc="upper right", fontsize=7, framealpha=0.7)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm), start of shearing")
        ax.set_ylabel("y (mm)")
        ax.set_title(f"$\\gamma_{{max}}$ at {snap['label']} mm, {title}", fontsize=10)
    fig.colorbar(mesh, ax=list(axes), label="maximum shear strain $\\gamma_{max}$ (Green)", shrink=0.8)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)


def profiles_figure(run, bands, out, dpi):
    column = bands["column"]
    d50 = bands["d50_m"]
    cols = read_csv(os.path.join(run, "columns.csv"), ["snapshot_mm", "column", "y0_mm", "ux_mm"])
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 6), sharey=True, constrained_layout=True)
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(bands["snapshots"]), 1)))
    for snap, colour in zip(bands["snapshots"], colours):
        u = snap["snapshot_mm"]
        pick = (np.abs(cols["snapshot_mm"] - u) < 0.005) & (np.round(cols["column"]) == column)
        z = (1e-3 * cols["y0_mm"][pick] - bands["surface_top_m"]) / d50
        v = -cols["ux_mm"][pick] / u
        left.plot(v, z, ".", color=colour, ms=3, alpha=0.6)
        p = snap["profile"]
        if p["bins_z_v_count"]:
            b = np.array(p["bins_z_v_count"])
            left.plot(b[:, 1], b[:, 0], "-", color=colour, lw=1.2, label=f"{snap['label']} mm" +
                      (f": {p['thickness_d50']:.1f} D50" if p["found"] else ": no band"))
        if p["found"]:
            left.axhline(p["thickness_d50"], color=colour, ls="--", lw=0.9)
        s = snap["strain"]
        if s["rows_z_gamma_points"]:
            r = np.array(s["rows_z_gamma_points"])
            right.plot(r[:, 1], r[:, 0], "-", color=colour, lw=1.2, label=f"{snap['label']} mm" +
                       (f": {s['thickness_d50']:.1f} D50" if s["found"] else ": no band"))
        if s["found"]:
            right.axhline(s["thickness_d50"], color=colour, ls="--", lw=0.9)
    for ax in (left, right):
        ax.axhline(0.0, color="k", lw=0.8)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    left.set_xlabel("$u_x$ / boundary displacement")
    left.set_ylabel("height above the surface top (D50)")
    left.set_title(f"column {column}: displacement profile, band top dashed", fontsize=10)
    right.set_xlabel("row-averaged $\\gamma_{max}$ over the rough section")
    right.set_title("strain profile, band top dashed", fontsize=10)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)


def draw(run, dpi):
    bands = read_json(os.path.join(run, "bands.json"))
    for key in ("snapshots", "d50_m", "surface_top_m", "rough_section_m", "column", "shear_band_thickness_d50", "mound"):
        if key not in bands:
            raise InputError(f"{os.path.join(run, 'bands.json')}: key {key}: missing")
    surface_path = os.path.join(run, "surface.csv")
    surface = read_csv(surface_path, ["x_m", "y_m"]) if os.path.isfile(surface_path) else None
    figures = os.path.join(run, "figures")
    os.makedirs(figures, exist_ok=True)
    wanted = {bands["shear_band_thickness_d50"]["snapshot_mm"], bands["mound"]["snapshot_mm"]}
    written = []
    for snap in bands["snapshots"]:
        if snap["snapshot_mm"] in wanted:
            out = os.path.join(figures, f"bands-strain-{snap['label']}mm.png")
            strain_figure(run, bands, snap, surface, out, dpi)
            written.append(out)
    out = os.path.join(figures, "bands-profiles.png")
    profiles_figure(run, bands, out, dpi)
    written.append(out)
    return written


def main(argv=None):
    p = argparse.ArgumentParser(description="Figures of `interphase bands RUNDIR`.")
    p.add_argument("run", metavar="RUNDIR", help="run directory with bands.json")
    p.add_argument("--dpi", type=int, default=150, help="resolution (default: 150)")
    args = p.parse_args(argv)
    try:
        written = draw(args.run, args.dpi)
    except InputError as e:
        print(f"bands.py: error: {e}", file=sys.stderr)
        return 2
    for w in written:
        print(f"wrote {w}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

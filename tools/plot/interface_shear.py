#!/usr/bin/python3
"""Figures of an interface shear run (`interphase run` on an [interface_shear] scene), after
section 3.4 of the paper.

    interface_shear.py RUNDIR [--column N] [--out DIR] [--dpi N]

Reads from RUNDIR (columns are found by their header names; extra columns are ignored):

  series.csv          required: shear_displacement_mm, stress_ratio, dilation_mm
                      (top_wall_y_mm used when present)
  summary.json        optional: peak_stress_ratio, shear_displacement_at_peak_mm,
                      residual_stress_ratio, d50_m, box {length_m, height_m, dead_zone_m},
                      snapshots_mm
  columns.csv         optional: snapshot_mm, column, id, x0_mm, y0_mm, x_mm, y_mm, ux_mm
  surface.csv         optional: x_m, y_m of the rough surface at the start of shearing
  snapshots/start.csv optional: id, radius (m), to draw column particles at their size
  strain/*.csv        optional: grid CSVs of `interphase strain`, named METHOD-LABEL.csv with
                      METHOD nearest or osullivan (nearest-green-shear-1.00mm.csv, ...)

and writes into RUNDIR/figures/ (or --out DIR), printing each image's path on stdout:

  stress_ratio_dilation.png  stress ratio and dilation against shear displacement, the peak and
                             the snapshot displacements marked (Figure 3.4)
  columns.png                the deformed particle columns at each snapshot over their initial
                             positions, with the rough surface moved left by the shear
                             displacement (Figure 3.5)
  column_profile.png         horizontal displacement of one column against its initial height
                             y0/D50, one panel per snapshot (Figure 3.8)
  strain_maps-LABEL.png      maximum shear strain over the reference configuration, the paper's
                             method beside O'Sullivan et al.'s on one colour scale (Figures 3.6, 3.7)
  force_chains-LABEL.png     the contacts' normal forces as lines at each snapshot (particles.py)
  fields-LABEL.png           porosity, rotation and D2min maps at each snapshot (particles.py)
  shear.mp4                  the animation of the test from frames/ (particles.py; shear.gif
                             without ffmpeg)

Missing optional inputs are skipped with a note on stderr. A missing series.csv, a malformed
CSV or JSON file, or a --column that columns.csv does not hold ends with exit status 2 and the
reason on stderr.

Needs python3-matplotlib and numpy (Debian's /usr/bin/python3 has them). Shares the grid
reading and map drawing of strain_map.py beside it.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree for the import below
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import particles  # noqa: E402
import strain_map  # noqa: E402  (selects the Agg backend)
from strain_map import InputError  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

PROG = "interface_shear.py"
STYLE = {
    "font.size": 10,
    "axes.titlesize": 10,
    "axes.labelsize": 10.5,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "legend.fontsize": 9,
    "figure.titlesize": 11,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.2,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
}
COLUMN_COLOURS = ("#1f4e79", "#c0504d")  # alternate columns, so neighbours stay apart
SNAPSHOT_COLOURS = plt.get_cmap("viridis")
METHODS = (("nearest", "this paper's method (nearest d/r, Eq. 3-3)"), ("osullivan", "O'Sullivan et al. (2003)"))
MEASURES = {"green": "Green-Lagrange strain", "small": "small strain"}


def note(message):
    print(f"{PROG}: note: {message}", file=sys.stderr)


# ----------------------------------------------------------------------------------------------
# Input


def read_csv(path, required, optional=()):
    """The named columns of a CSV file as float arrays: {name: array}. Every row must have as
    many fields as the header and a number in each column read ("nan" allowed)."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            raise InputError(f"{path}: empty file (no header row)")
        header = [h.strip() for h in header]
        missing = [c for c in required if c not in header]
        if missing:
            raise InputError(f"{path}:1: missing column(s) {', '.join(missing)} in the header")
        index = {c: header.index(c) for c in list(required) + list(optional) if c in header}
        values = {c: [] for c in index}
        for line, row in enumerate(reader, start=2):
            if not any(field.strip() for field in row):
                continue
            if len(row) != len(header):
                raise InputError(f"{path}:{line}: {len(row)} fields, the header has {len(header)}")
            for c, i in index.items():
                try:
                    values[c].append(float(row[i]))
                except ValueError:
                    raise InputError(f"{path}:{line}: column {c}: not a number: {row[i]!r}") from None
    if not values[required[0]]:
        raise InputError(f"{path}: no data rows")
    return {c: np.array(v) for c, v in values.items()}


def read_summary(path):
    if not os.path.isfile(path):
        note(f"{path}: not found; peak and snapshots taken from the other files")
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: malformed JSON: {e.msg}") from None
    if not isinstance(summary, dict):
        raise InputError(f"{path}: malformed summary: expected a JSON object")
    return summary


def number(mapping, key):
    """mapping[key] as a finite float, or None when absent or not a number."""
    value = mapping.get(key) if isinstance(mapping, dict) else None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return float(value)


class Run:
    """What the figures need from a run directory; optional parts are None when absent."""

    def __init__(self, rundir):
        self.dir = rundir
        path = lambda *p: os.path.join(rundir, *p)  # noqa: E731
        s = read_csv(path("series.csv"), ("shear_displacement_mm", "stress_ratio", "dilation_mm"), ("top_wall_y_mm",))
        self.u, self.ratio, self.dilation = s["shear_displacement_mm"], s["stress_ratio"], s["dilation_mm"]
        self.top_wall = s.get("top_wall_y_mm")
        self.summary = read_summary(path("summary.json"))

        self.columns = None
        if os.path.isfile(path("columns.csv")):
            self.columns = read_csv(path("columns.csv"),
                                    ("snapshot_mm", "column", "id", "x0_mm", "y0_mm", "x_mm", "y_mm", "ux_mm"))
            self.columns["snapshot_mm"] = np.round(self.columns["snapshot_mm"], 6)
        else:
            note(f"{path('columns.csv')}: not found; columns.png and column_profile.png skipped")

        self.surface = None
        if os.path.isfile(path("surface.csv")):
            t = read_csv(path("surface.csv"), ("x_m", "y_m"))
            self.surface = (1e3 * t["x_m"], 1e3 * t["y_m"])
        else:
            note(f"{path('surface.csv')}: not found; the rough surface is not drawn")

        self.radius = None  # {id: radius in mm}
        start = path("snapshots", "start.csv")
        if self.columns is not None:
            if os.path.isfile(start):
                t = read_csv(start, ("id", "radius"))
                self.radius = dict(zip(t["id"].astype(np.int64).tolist(), (1e3 * t["radius"]).tolist()))
            else:
                note(f"{start}: not found; column particles drawn as dots")

        self.peak_ratio = number(self.summary, "peak_stress_ratio")
        self.peak_u = number(self.summary, "shear_displacement_at_peak_mm")
        if self.peak_ratio is None or self.peak_u is None:
            k = int(np.nanargmax(self.ratio))
            self.peak_ratio, self.peak_u = float(self.ratio[k]), float(self.u[k])
        self.residual = number(self.summary, "residual_stress_ratio")
        self.snapshots = self._snapshots()
        self.d50 = self._d50()
        self.box = self._box()

    def _snapshots(self):
        listed = self.summary.get("snapshots_mm")
        if isinstance(listed, list) and listed and all(isinstance(v, (int, float)) for v in listed):
            return sorted(round(float(v), 6) for v in listed)
        if self.columns is not None:
            return sorted(set(self.columns["snapshot_mm"].tolist()))
        found = []
        folder = os.path.join(self.dir, "snapshots")
        for name in os.listdir(folder) if os.path.isdir(folder) else ():
            m = re.fullmatch(r"shear-(\d+(?:\.\d+)?)mm\.csv", name)
            if m:
                found.append(round(float(m.group(1)), 6))
        if not found:
            note("no snapshot displacements found (summary.json, columns.csv, snapshots/)")
        return sorted(found)

    def _d50(self):
        d50 = number(self.summary, "d50_m")
        if d50 is not None and d50 > 0:
            return 1e3 * d50
        if self.radius:
            note("summary.json has no d50_m; D50 taken as twice the median radius of snapshots/start.csv")
            return 2.0 * float(np.median(list(self.radius.values())))
        return None

    def _box(self):
        """(length, height, dead zone) in mm; missing parts inferred or None."""
        box = self.summary.get("box") if isinstance(self.summary.get("box"), dict) else {}
        length, height, dead = (number(box, k) for k in ("length_m", "height_m", "dead_zone_m"))
        length = 1e3 * length if length else None
        height = 1e3 * height if height else None
        dead = 1e3 * dead if dead is not None else None
        if length is None and self.columns is not None:
            # Columns are centred at L (c - 1/2) / n, c = 1 .. n.
            c = self.columns
            ids = np.unique(c["column"])
            if len(ids) >= 2:
                first, last = (float(np.mean(c["x0_mm"][c["column"] == i])) for i in (ids[0], ids[-1]))
                length = len(ids) * (last - first) / (ids[-1] - ids[0])
        if height is None and self.top_wall is not None and np.isfinite(self.top_wall[0]):
            height = float(self.top_wall[0])
        return length, height, dead

    def top_wall_at(self, u):
        if self.top_wall is None:
            return self.box[1]
        return float(np.interp(u, self.u, self.top_wall))

    def ratio_at(self, u):
        return float(np.interp(u, self.u, self.ratio))

    def stage(self, u):
        """The paper's names for the states A-E: pre-peak, peak, post-peak, steady state."""
        tolerance = max(0.1 * self.peak_u, 0.02)
        if abs(u - self.peak_u) <= tolerance:
            return "peak"
        if u < self.peak_u:
            return "pre-peak"
        if (self.residual is not None and u >= 0.8 * float(np.nanmax(self.u))
                and abs(self.ratio_at(u) - self.residual) <= 0.1 * abs(self.residual)):
            return "steady state"
        return "post-peak"


def letter(k):
    return chr(ord("A") + k) if k < 26 else str(k + 1)


def snapshot_title(run, k, u):
    return f"{letter(k)}: {u:.2f} mm shear displacement ({run.stage(u)})"


# ----------------------------------------------------------------------------------------------
# Figure 3.4


def figure_stress_dilation(run, out, dpi):
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6.5, 5.8), constrained_layout=True)
    top.plot(run.u, run.ratio, color="k", label="stress ratio")
    bottom.plot(run.u, run.dilation, color="k")
    umax = float(np.nanmax(run.u))
    top.set_xlim(0.0, 1.03 * umax)

    for ax in (top, bottom):
        for u in run.snapshots:
            ax.axvline(u, color="0.45", linestyle=":", linewidth=0.9, zorder=0)
    for k, u in enumerate(run.snapshots):
        top.plot(u, run.ratio_at(u), "o", mfc="white", mec="k", ms=4.5, zorder=3,
                 label="snapshots A, B, ..." if k == 0 else None)
        top.annotate(letter(k), (u, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 3),
                     textcoords="offset points", ha="center", va="bottom", fontsize=9)

    top.plot(run.peak_u, run.peak_ratio, "o", color="#c0504d", ms=6, zorder=4, label="peak")
    top.annotate(f"peak {run.peak_ratio:.3f}\nat {run.peak_u:.2f} mm", (run.peak_u, run.peak_ratio),
                 xytext=(16, 10), textcoords="offset points", ha="left", va="bottom", fontsize=9,
                 arrowprops=dict(arrowstyle="-", color="0.3", linewidth=0.7, shrinkA=0, shrinkB=3))
    if run.residual is not None:
        top.axhline(run.residual, color="#4f81bd", linestyle="--", linewidth=0.9, zorder=1,
                    label=f"residual {run.residual:.3f}")
    lo = min(0.0, float(np.nanmin(run.ratio)))
    top.set_ylim(lo, 1.3 * max(float(np.nanmax(run.ratio)), run.peak_ratio))
    top.set_ylabel("stress ratio $\\tau/\\sigma_n$ (asperities)")
    top.legend(loc="best", frameon=False, handlelength=1.8)
    bottom.axhline(0.0, color="0.6", linewidth=0.6, zorder=0)
    bottom.set_ylabel("dilation (mm)")
    bottom.set_xlabel("shear displacement (mm)")
    for ax, tag in ((top, "(a)"), (bottom, "(b)")):
        ax.text(0.015, 0.96, tag, transform=ax.transAxes, ha="left", va="top", fontsize=10)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


# ----------------------------------------------------------------------------------------------
# Figure 3.5


def draw_discs(ax, x, y, r, **style):
    ax.add_collection(EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.column_stack([x, y]),
                                        offset_transform=ax.transData, **style))


def lower_boundary(run, u, xlim):
    """The lower boundary moved left by u: (x, y) of the rough surface, and the dead zones as
    (x0, x1) pairs (None when unknown)."""
    length, _, dead = run.box
    surface = None
    if run.surface is not None:
        sx, sy = run.surface[0] - u, run.surface[1]
        surface = (np.concatenate([[xlim[0]], sx, [xlim[1]]]), np.concatenate([[sy[0]], sy, [sy[-1]]]))
    zones = None
    if length is not None and dead:
        zones = [(-u, dead - u), (length - dead - u, length - u)]
    return surface, zones


def figure_columns(run, out, dpi):
    c = run.columns
    length, height, _ = run.box
    snaps = sorted(set(c["snapshot_mm"].tolist()))
    have_r = run.radius is not None
    radius = np.array([run.radius.get(int(i), np.nan) for i in c["id"]]) if have_r else None
    if have_r and np.isnan(radius).any():
        note(f"{np.isnan(radius).sum()} column particles not in snapshots/start.csv: drawn as dots")

    xs = np.concatenate([c["x0_mm"], c["x_mm"]])
    ys = np.concatenate([c["y0_mm"], c["y_mm"]])
    x0 = min(0.0, float(xs.min())) if length is not None else float(xs.min())
    x1 = max(length, float(xs.max())) if length is not None else float(xs.max())
    top = max(float(ys.max()), max(run.top_wall_at(u) or 0.0 for u in [0.0] + snaps))
    pad = 0.02 * (x1 - x0)
    xlim, ylim = (x0 - pad, x1 + pad), (-0.08 * top, top + 0.06 * top)
    width = 10.0
    panel_h = width * (ylim[1] - ylim[0]) / (xlim[1] - xlim[0]) + 0.55
    fig, axes = plt.subplots(len(snaps), 1, figsize=(width, panel_h * len(snaps) + 0.5), squeeze=False,
                             constrained_layout=True)
    index = {u: k for k, u in enumerate(run.snapshots)}
    for ax, u in zip(axes[:, 0], snaps):
        rows = c["snapshot_mm"] == u
        col = c["column"][rows]
        colours = np.where(col.astype(int) % 2 == 1, COLUMN_COLOURS[0], COLUMN_COLOURS[1])
        r = radius[rows] if have_r else None
        sized = ~np.isnan(r) if have_r else np.zeros(rows.sum(), bool)
        if sized.any():
            draw_discs(ax, c["x0_mm"][rows][sized], c["y0_mm"][rows][sized], r[sized], facecolors="0.82",
                       edgecolors="none", zorder=1)
            draw_discs(ax, c["x_mm"][rows][sized], c["y_mm"][rows][sized], r[sized], facecolors=colours[sized],
                       edgecolors="none", zorder=2)
        if (~sized).any():
            ax.scatter(c["x0_mm"][rows][~sized], c["y0_mm"][rows][~sized], s=3, color="0.8", linewidths=0, zorder=1)
            ax.scatter(c["x_mm"][rows][~sized], c["y_mm"][rows][~sized], s=3, c=colours[~sized], linewidths=0, zorder=2)

        surface, zones = lower_boundary(run, u, xlim)
        if surface is not None:
            ax.fill_between(surface[0], surface[1], ylim[0], color="0.9", zorder=0)
            ax.plot(surface[0], surface[1], color="k", linewidth=0.7, zorder=3)
        elif length is not None:
            ax.axhline(0.0, color="k", linewidth=0.7, zorder=3)
        if zones is not None:
            for a, b in zones:
                ax.plot([a, b], [0.0, 0.0], color="0.45", linewidth=2.5, solid_capstyle="butt", zorder=3)
        wall = run.top_wall_at(u)
        if length is not None:
            ax.plot([0.0, 0.0], [0.0, top], color="k", linewidth=0.9, zorder=3)
            ax.plot([length, length], [0.0, top], color="k", linewidth=0.9, zorder=3)
        if wall is not None:
            ax.plot([0.0 if length is not None else x0, length if length is not None else x1], [wall, wall],
                    color="k", linewidth=0.9, zorder=3)
        ax.set_aspect("equal")
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_ylabel("y (mm)")
        k = index.get(u)
        ax.set_title(snapshot_title(run, k, u) if k is not None else f"{u:.2f} mm shear displacement", loc="left")
    axes[-1, 0].set_xlabel("x (mm)")
    legend = "grey: initial positions; coloured: current positions"
    if zones_known(run):
        legend += "; thick grey line: dead zones"
    legend += "; the lower boundary moves to the left"
    fig.text(0.5, 0.0, legend, ha="center", va="bottom", fontsize=8.5, color="0.3")
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


def zones_known(run):
    return run.box[0] is not None and bool(run.box[2])


# ----------------------------------------------------------------------------------------------
# Figure 3.8


def figure_column_profile(run, column, out, dpi):
    c = run.columns
    snaps = sorted(set(c["snapshot_mm"].tolist()))
    scale, ylabel = (run.d50, "initial height $y_0/D_{50}$") if run.d50 else (1.0, "initial height $y_0$ (mm)")
    if not run.d50:
        note("no D50 known (summary.json d50_m, snapshots/start.csv): heights drawn in mm")
    n = len(snaps)
    fig, axes = plt.subplots(1, n, sharey=True, figsize=(min(2.3 * n + 1.0, 13.0), 4.6), squeeze=False,
                             constrained_layout=True)
    index = {u: k for k, u in enumerate(run.snapshots)}
    mine = c["column"] == column
    x_centre = float(np.mean(c["x0_mm"][mine]))
    crest = float(np.max(run.surface[1])) / scale if run.surface is not None else None
    wall0 = run.top_wall_at(0.0)
    for j, (ax, u) in enumerate(zip(axes[0], snaps)):
        rows = mine & (c["snapshot_mm"] == u)
        order = np.argsort(c["y0_mm"][rows])
        ux, h = c["ux_mm"][rows][order], c["y0_mm"][rows][order] / scale
        colour = SNAPSHOT_COLOURS(0.75 * j / max(n - 1, 1))
        if crest is not None:
            ax.axhspan(0.0, crest, color="0.88", zorder=0, linewidth=0)
        ax.axvline(0.0, color="0.6", linewidth=0.6, zorder=0)
        ax.axvline(-u, color="0.35", linestyle=":", linewidth=0.9, zorder=0)
        ax.plot(ux, h, "-o", color=colour, ms=3.2, linewidth=0.8, mfc=colour, mec="none")
        if wall0 is not None:
            ax.axhline(wall0 / scale, color="0.35", linestyle="--", linewidth=0.8)
        lo, hi = min(float(np.min(ux)), -u, 0.0), max(float(np.max(ux)), 0.0)
        pad = 0.08 * max(hi - lo, 1e-3)
        ax.set_xlim(lo - pad, hi + pad)
        k = index.get(u)
        ax.set_title(f"{letter(k)}: {u:.2f} mm" if k is not None else f"{u:.2f} mm")
        ax.set_xlabel("$u_x$ (mm)")
        ax.locator_params(axis="x", nbins=4)
    axes[0, 0].set_ylabel(ylabel)
    axes[0, 0].set_ylim(bottom=0.0)
    keys = ["dotted: lower boundary displacement"]
    if wall0 is not None:
        keys.append("dashed: top wall")
    if crest is not None:
        keys.append("grey: asperities")
    fig.suptitle(f"Horizontal displacement of column {column} (x$_0$ = {x_centre:.1f} mm); " + ", ".join(keys), fontsize=9.5)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


# ----------------------------------------------------------------------------------------------
# Figures 3.6 and 3.7


def strain_groups(folder):
    """{label: {method: path}} of the grid CSVs in folder, labels ordered by displacement."""
    groups = {}
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".csv"):
            continue
        m = re.fullmatch(r"(nearest|osullivan)-(.+)\.csv", name)
        if not m:
            note(f"{os.path.join(folder, name)}: not named nearest-LABEL.csv or osullivan-LABEL.csv; skipped")
            continue
        groups.setdefault(m.group(2), {})[m.group(1)] = os.path.join(folder, name)

    def displacement(label):
        m = re.search(r"(\d+(?:\.\d+)?)mm", label)
        return (float(m.group(1)) if m else math.inf, label)

    return {label: groups[label] for label in sorted(groups, key=displacement)}


def strain_title(run, label):
    """"C: 1.00 mm shear displacement (peak), Green-Lagrange strain" from a label like green-shear-1.00mm."""
    m = re.search(r"(\d+(?:\.\d+)?)mm", label)
    measure = next((text for key, text in MEASURES.items() if re.search(rf"(^|-){key}(-|$)", label)), None)
    parts = []
    if m:
        u = float(m.group(1))
        k = next((k for k, s in enumerate(run.snapshots) if abs(s - u) < 1e-6), None)
        parts.append((f"{letter(k)}: " if k is not None else "") + f"{u:.2f} mm shear displacement ({run.stage(u)})")
    else:
        parts.append(label)
    if measure:
        parts.append(measure)
    return ", ".join(parts) + " (reference configuration)"


def read_strain_maps(folder):
    """[(label, [(panel title, grid)])] of the grid CSVs in folder, each grid read (and checked)
    by strain_map.read_grid; empty when the folder is missing."""
    if not os.path.isdir(folder):
        note(f"{folder}: not found; no strain maps")
        return []
    groups = strain_groups(folder)
    if not groups:
        note(f"{folder}: no grid CSVs; no strain maps")
    maps = []
    for label, paths in groups.items():
        missing = [method for method, _ in METHODS if method not in paths]
        if missing:
            note(f"{os.path.join(folder, missing[0] + '-' + label + '.csv')}: not found; "
                 f"strain_maps-{label}.png shows one method")
        maps.append((label, [(text, strain_map.read_grid(paths[method], "gamma_max"))
                             for method, text in METHODS if method in paths]))
    return maps


def figure_strain_maps(run, label, panels, out, dpi):
    title = strain_title(run, label)
    if len(panels) == 1:  # plot_grids then shows the title alone: name the method in it
        title = f"{title}\n{panels[0][0]}"
    return strain_map.plot_grids([grid for _, grid in panels], [text for text, _ in panels], "gamma_max", out,
                                 title=title, dpi=dpi, outline=run.surface)


# ----------------------------------------------------------------------------------------------


def snapshot_states(run):
    """(file stem, label, shear displacement in mm) of each shear snapshot and the final state."""
    states = [(f"shear-{u:.2f}mm", f"{u:.2f}mm", u) for u in run.snapshots]
    final = os.path.join(run.dir, "snapshots", "final.csv")
    if os.path.isfile(final):
        states.append(("final", "final", float(np.nanmax(run.u))))
    return [s for s in states if os.path.isfile(os.path.join(run.dir, "snapshots", s[0] + ".csv"))]


def make_figures(args):
    """Reads (and checks) every input first, so that bad input writes no figure; then draws."""
    run = Run(args.rundir)
    if run.columns is not None and not np.any(run.columns["column"] == args.column):
        held = np.unique(run.columns["column"]).astype(int)
        raise InputError(f"{os.path.join(args.rundir, 'columns.csv')}: no column {args.column} "
                         f"(columns {held.min()} to {held.max()})")
    maps = read_strain_maps(os.path.join(args.rundir, "strain"))
    folder = args.out or os.path.join(args.rundir, "figures")
    os.makedirs(folder, exist_ok=True)
    figure = lambda name: os.path.join(folder, name)  # noqa: E731
    yield figure_stress_dilation(run, figure("stress_ratio_dilation.png"), args.dpi)
    if run.columns is not None:
        yield figure_columns(run, figure("columns.png"), args.dpi)
        yield figure_column_profile(run, args.column, figure("column_profile.png"), args.dpi)
    for label, panels in maps:
        yield figure_strain_maps(run, label, panels, figure(f"strain_maps-{label}.png"), args.dpi)
    for name, label, u in snapshot_states(run):
        base = os.path.join(args.rundir, "snapshots", name)
        if os.path.isfile(base + "-contacts.csv"):
            yield particles.figure_force_chains(run, label, u, base + ".csv", base + "-contacts.csv",
                                                figure(f"force_chains-{label}.png"), min(args.dpi, 150))
        if os.path.isfile(base + "-fields.csv"):
            yield particles.figure_fields(run, label, base + "-fields.csv", figure(f"fields-{label}.png"),
                                          min(args.dpi, 150))
    frames = os.path.join(args.rundir, "frames")
    if os.path.isfile(os.path.join(frames, "frames.csv")):
        made = particles.movie(run, frames, folder, note)
        if made:
            yield made


def main(argv=None):
    p = argparse.ArgumentParser(description="Figures of an interface shear run directory (Figures 3.4-3.8 of the paper).")
    p.add_argument("rundir", metavar="RUNDIR", help="output directory of `interphase run` on an [interface_shear] scene")
    p.add_argument("--column", type=int, default=9, metavar="N", help="column of column_profile.png (default: 9)")
    p.add_argument("--out", metavar="DIR", help="folder for the images (default: RUNDIR/figures)")
    p.add_argument("--dpi", type=int, default=200, help="resolution of the images (default: 200)")
    args = p.parse_args(argv)
    plt.rcParams.update(STYLE)
    try:
        if not os.path.isdir(args.rundir):
            raise InputError(f"{args.rundir}: no such directory")
        for path in make_figures(args):
            print(path, flush=True)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

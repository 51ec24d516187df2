#!/usr/bin/python3
"""Contour map of a strain grid CSV (`interphase strain --out FILE.csv`) over the reference
configuration, like Figures 3.6 and 3.7 of the paper; optionally two grids side by side
(the paper's nearest-d/r method against O'Sullivan et al. 2003).

    strain_map.py FILE.csv [--out PNG] [--field gamma_max] [--compare OTHER.csv]
                  [--labels A B] [--particles REF.csv] [--vmin V] [--vmax V] [--cmap NAME]
                  [--title TEXT] [--dpi N]

The grid CSV has a header row with at least x, y, inside and the field's column; points are
row by row from the lowest y, x fastest. Points whose `inside` is 0 or whose value is not a
number are left blank. Lengths are in metres in the file and drawn in mm.

Default output: FILE-FIELD.png beside FILE.csv. Default colour limits: 0 to the 99th
percentile of the shown grids for gamma_max (so a few spikes at particle boundaries do not
wash out the band), symmetric about 0 at the 99th percentile of |value| for signed fields.
Exit status 2 for bad input (missing file or column, malformed grid), with the reason on
stderr.

Needs python3-matplotlib (Debian) and numpy; the shebang names Debian's /usr/bin/python3, on
whose path those packages are installed.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

DESCRIPTIONS = {
    "gamma_max": ("maximum shear strain $\\gamma_{max}$", False),
    "e_vol": ("volumetric strain $e_{vol}$ (dilation +)", True),
    "exx": ("$e_{xx}$", True),
    "eyy": ("$e_{yy}$", True),
    "exy": ("$e_{xy}$", True),
    "e1": ("major principal strain $e_1$", True),
    "e2": ("minor principal strain $e_2$", True),
    "theta1_deg": ("direction of $e_1$ (degrees from +x)", True),
    "ux": ("displacement $u_x$ (mm)", True),
    "uy": ("displacement $u_y$ (mm)", True),
    "ratio": ("owner's $d/r$ (Eq. 3-3)", False),
}


class InputError(Exception):
    pass


def read_grid(path, field):
    """(x_mm, y_mm, values) as 2D arrays (rows of constant y), masked outside the sample."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    for column in ("x", "y", "inside", field):
        if column not in header:
            raise InputError(f"{path}:1: column {column}: missing from the header")
    try:
        data = np.genfromtxt(path, delimiter=",", names=True, dtype=float)
    except ValueError as e:
        raise InputError(f"{path}: malformed grid CSV: {e}") from e
    data = np.atleast_1d(data)
    x, y = data["x"], data["y"]
    if len(x) < 4:
        raise InputError(f"{path}: a grid needs at least 2 x 2 points, got {len(x)}")
    row_change = np.nonzero(y != y[0])[0]
    nx = int(row_change[0]) if len(row_change) else len(x)
    if len(x) % nx:
        raise InputError(f"{path}: {len(x)} points do not form rows of {nx}")
    ny = len(x) // nx
    shape = (ny, nx)
    values = data[field].reshape(shape)
    if field in ("ux", "uy"):
        values = values * 1e3
    hidden = (data["inside"].reshape(shape) == 0) | ~np.isfinite(values)
    return x.reshape(shape) * 1e3, y.reshape(shape) * 1e3, np.ma.masked_array(values, hidden)


def read_particles(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    data = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True, dtype=float))
    for column in ("x", "y", "radius"):
        if column not in data.dtype.names:
            raise InputError(f"{path}:1: column {column}: missing from the header")
    return data["x"] * 1e3, data["y"] * 1e3, data["radius"] * 1e3


def colour_limits(grids, field, vmin, vmax):
    values = np.concatenate([g[2].compressed() for g in grids])
    signed = DESCRIPTIONS.get(field, (field, True))[1]
    if values.size == 0:
        return (vmin if vmin is not None else 0.0), (vmax if vmax is not None else 1.0)
    if signed:
        top = float(np.percentile(np.abs(values), 99)) or 1.0
        lo, hi = -top, top
    else:
        lo, hi = 0.0, float(np.percentile(values, 99)) or 1.0
    return (vmin if vmin is not None else lo), (vmax if vmax is not None else hi)


def plot_grids(fields, labels, field, out, vmin=None, vmax=None, cmap=None, particles=None, title=None, dpi=200,
               outline=None):
    """Draws the grids `fields` (each (x_mm, y_mm, values) from read_grid) on one colour scale, stacked when the
    sample is more than twice as wide as high, side by side otherwise, and writes the image to `out`.
    `particles`: (x_mm, y_mm, r_mm) outlines drawn over each map; `outline`: (x_mm, y_mm) polyline (the rough
    surface, say) drawn over each map."""
    if len(labels) != len(fields):
        raise InputError(f"--labels: expected {len(fields)} labels, got {len(labels)}")
    vmin, vmax = colour_limits(fields, field, vmin, vmax)
    description, signed = DESCRIPTIONS.get(field, (field, True))
    cmap = cmap or ("RdBu_r" if signed else "jet")

    x0, x1 = min(g[0].min() for g in fields), max(g[0].max() for g in fields)
    y0, y1 = min(g[1].min() for g in fields), max(g[1].max() for g in fields)
    wide = (x1 - x0) > 2.0 * (y1 - y0)
    n = len(fields)
    panel_w = 9.0 if wide else 5.0
    panel_h = max(panel_w * (y1 - y0) / max(x1 - x0, 1e-12), 1.5) + 0.9
    rows, cols = (n, 1) if wide else (1, n)
    fig, axes = plt.subplots(rows, cols, figsize=(panel_w * cols + 1.2, panel_h * rows), squeeze=False, constrained_layout=True)
    mesh = None
    for ax, (x, y, v), label in zip(axes.flat, fields, labels):
        mesh = ax.pcolormesh(x, y, v, shading="nearest", cmap=cmap, vmin=vmin, vmax=vmax)
        if particles is not None:
            px, py, pr = particles
            ax.add_collection(EllipseCollection(2 * pr, 2 * pr, np.zeros_like(pr), units="xy", offsets=np.column_stack([px, py]),
                                                offset_transform=ax.transData, facecolors="none", edgecolors="0.3",
                                                linewidths=0.15))
        if outline is not None:
            ax.plot(outline[0], outline[1], color="k", linewidth=0.6)
        ax.set_aspect("equal")
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_title(label if n > 1 or not title else title, fontsize=10)
    if title and n > 1:
        fig.suptitle(title)
    fig.colorbar(mesh, ax=axes.ravel().tolist(), label=description, shrink=0.9 if wide else 0.8)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


def draw(args):
    fields = [read_grid(path, args.field) for path in [args.csv] + ([args.compare] if args.compare else [])]
    labels = args.labels or [os.path.splitext(os.path.basename(p))[0] for p in [args.csv, args.compare] if p]
    particles = read_particles(args.particles) if args.particles else None
    out = args.out or os.path.splitext(args.csv)[0] + f"-{args.field}.png"
    return plot_grids(fields, labels, args.field, out, vmin=args.vmin, vmax=args.vmax, cmap=args.cmap,
                      particles=particles, title=args.title, dpi=args.dpi)


def main(argv=None):
    p = argparse.ArgumentParser(description="Contour map of a strain grid CSV over the reference configuration.")
    p.add_argument("csv", metavar="FILE.csv", help="grid CSV written by `interphase strain`")
    p.add_argument("--out", metavar="PNG", help="image to write (default: FILE-FIELD.png beside FILE.csv)")
    p.add_argument("--field", default="gamma_max", help="column to draw (default: gamma_max)")
    p.add_argument("--compare", metavar="OTHER.csv", help="a second grid drawn beside the first, same colour scale")
    p.add_argument("--labels", nargs="+", metavar="LABEL", help="panel titles (default: the file names)")
    p.add_argument("--particles", metavar="REF.csv", help="snapshot CSV whose particle outlines to draw over the map")
    p.add_argument("--vmin", type=float, help="lower colour limit")
    p.add_argument("--vmax", type=float, help="upper colour limit")
    p.add_argument("--cmap", help="matplotlib colour map (default: jet for gamma_max, RdBu_r for signed fields)")
    p.add_argument("--title", help="figure title")
    p.add_argument("--dpi", type=int, default=200, help="resolution of the image (default: 200)")
    args = p.parse_args(argv)
    try:
        out = draw(args)
    except InputError as e:
        print(f"strain_map.py: error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

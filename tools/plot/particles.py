#!/usr/bin/python3
"""Figures of the grains themselves, for interface_shear.py: force chains and field maps at each
snapshot, and the animation of the test.

  force_chains-LABEL.png  the grains (grey) and every contact as a line between the centres (or
                          to the wall's contact point), its width proportional to the normal
                          force, over the rough surface moved with the shear; from
                          snapshots/NAME.csv and NAME-contacts.csv
  fields-LABEL.png        porosity (1 - solid fraction), the grains' rotation since the start
                          and D2min in D50^2, from snapshots/NAME-fields.csv
  shear.mp4               the test from frames/ (interface_shear.frames): the sample coloured by
                          horizontal displacement with the strong force chains, above the stress
                          ratio drawn up to the frame's displacement; ffmpeg encodes it, and
                          without ffmpeg the frames go into shear.gif (Pillow)

Needs python3-matplotlib and numpy; ffmpeg for the .mp4.
"""

import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection

from strain_map import InputError


def load(path, names):
    """Columns `names` of a CSV with a header row, as float arrays (numpy's reader: these files
    are large). Raises InputError naming the file for a missing one or a missing column."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    with open(path, encoding="utf-8") as f:
        header = [h.strip() for h in f.readline().split(",")]
    missing = [n for n in names if n not in header]
    if missing:
        raise InputError(f"{path}:1: missing column(s) {', '.join(missing)} in the header")
    try:
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        raise InputError(f"{path}: {e}") from None
    if table.size == 0:
        table = np.zeros((0, len(header)))
    return {n: table[:, header.index(n)] for n in names}


def discs(ax, x, y, r, **style):
    ax.add_collection(EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.column_stack([x, y]),
                                        offset_transform=ax.transData, **style))


def chain_lines(ax, segments, fn, mean, scale=0.5, colour="black"):
    """Lines of width proportional to fn / mean (in points), the weakest hardly visible."""
    widths = np.clip(scale * fn / mean, 0.05, 6.0) if mean > 0 else np.full(len(fn), 0.5)
    ax.add_collection(LineCollection(segments, linewidths=widths, colors=colour, capstyle="round"))


def sample_axes(ax, run, u, x, y):
    """Limits over the grains and the rough surface moved left by u (mm), equal scales."""
    ax.set_aspect("equal")
    pad = 0.02 * (x.max() - x.min())
    ax.set_xlim(x.min() - pad, x.max() + pad)
    ax.set_ylim(min(y.min(), 0.0) - 3 * pad, y.max() + pad)
    if run.surface is not None:
        ax.plot(run.surface[0] - u, run.surface[1], color="#8b5a2b", lw=1.0)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def figure_force_chains(run, label, u, snapshot, contacts, out, dpi):
    g = load(snapshot, ("id", "x", "y", "radius"))
    c = load(contacts, ("i", "j", "x", "y", "fn"))
    row = {int(i): k for k, i in enumerate(g["id"])}
    x, y, r = 1e3 * g["x"], 1e3 * g["y"], 1e3 * g["radius"]
    start = np.array([row[int(i)] for i in c["i"]], dtype=int)
    wall = c["j"] < 0
    end_x = np.where(wall, 1e3 * c["x"], x[[row.get(int(j), 0) for j in c["j"]]])
    end_y = np.where(wall, 1e3 * c["y"], y[[row.get(int(j), 0) for j in c["j"]]])
    segments = np.stack([np.column_stack([x[start], y[start]]), np.column_stack([end_x, end_y])], axis=1)
    fig, ax = plt.subplots(figsize=(11, 4.2), constrained_layout=True)
    discs(ax, x, y, r, facecolors="#e6e6e6", edgecolors="none")
    mean = float(np.mean(c["fn"][~wall])) if np.any(~wall) else 0.0
    chain_lines(ax, segments, c["fn"], mean)
    sample_axes(ax, run, u, x, y)
    ax.set_title(f"Force chains at {label}: line width proportional to the normal force "
                 f"(mean {mean:.3g} N), {len(c['fn'])} contacts")
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


FIELD_PANELS = (("porosity", "porosity (1 - solid fraction)", "viridis"),
                ("rotation_increment", "rotation since the start (rad)", "coolwarm"),
                ("d2min", "D2min (D50$^2$)", "magma"))


def figure_fields(run, label, fields, out, dpi):
    t = load(fields, ("x", "y", "solid_fraction", "inside"))
    with open(fields, encoding="utf-8") as f:
        header = [h.strip() for h in f.readline().split(",")]
    names = [n for n, _, _ in FIELD_PANELS if n == "porosity" or n in header]
    more = load(fields, [n for n in names if n != "porosity"])
    xs, ys = np.unique(1e3 * t["x"]), np.unique(1e3 * t["y"])
    shape = (len(ys), len(xs))
    inside = t["inside"].reshape(shape) > 0
    d50 = run.d50 or 1.0
    fig, axes = plt.subplots(len(names), 1, figsize=(11, 2.6 * len(names)), constrained_layout=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        title, cmap = next((t_, c_) for n_, t_, c_ in FIELD_PANELS if n_ == name)
        if name == "porosity":
            v = 1.0 - t["solid_fraction"]
        elif name == "d2min":
            v = more[name] / (d50 * d50 * 1e-6)
        else:
            v = more[name]
        v = np.ma.masked_where(~inside | ~np.isfinite(v.reshape(shape)), v.reshape(shape))
        if name == "rotation_increment":
            limit = float(np.nanpercentile(np.abs(v.compressed()), 99)) if v.count() else 1.0
            mesh = ax.pcolormesh(xs, ys, v, shading="nearest", cmap=cmap, vmin=-limit, vmax=limit)
        else:
            # The colour scale from the sample's body: its edges, where the kernel reaches past
            # the grains, would take the whole range of the porosity.
            body = v[np.ma.getdata(t["solid_fraction"].reshape(shape)) >= 0.5]
            body = body.compressed() if np.ma.isMaskedArray(body) else body
            lo, hi = (np.nanpercentile(body, (1, 99)) if body.size else (None, None))
            mesh = ax.pcolormesh(xs, ys, v, shading="nearest", cmap=cmap, vmin=lo if name == "porosity" else 0.0,
                                 vmax=hi)
        fig.colorbar(mesh, ax=ax, shrink=0.9, label=title)
        ax.set_aspect("equal")
        if run.surface is not None:
            ax.plot(run.surface[0], run.surface[1], color="white", lw=0.8)
        ax.set_ylabel("y (mm)")
    axes[-1, 0].set_xlabel("x (mm)")
    fig.suptitle(f"Coarse-grained fields at {label} (Gaussian of one D50)")
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


def movie(run, frames_dir, out_dir, note):
    """figures/shear.mp4 (or .gif without ffmpeg) from frames_dir; the path, or None."""
    listed = load(os.path.join(frames_dir, "frames.csv"), ("frame", "shear_displacement_mm"))
    frames = [(int(k), float(u)) for k, u in zip(listed["frame"], listed["shear_displacement_mm"])
              if os.path.isfile(os.path.join(frames_dir, f"frame-{int(k):04d}.csv"))]
    if len(frames) < 2:
        note(f"{frames_dir}: fewer than two frames; no animation")
        return None
    first = load(os.path.join(frames_dir, f"frame-{frames[0][0]:04d}.csv"), ("x", "y", "radius", "ux"))
    x0, y0 = 1e3 * first["x"], 1e3 * first["y"]
    u_total = max(u for _, u in frames)
    ux_limit = max(u_total, 1e-9)
    with tempfile.TemporaryDirectory() as tmp:
        for n, (k, u) in enumerate(frames):
            g = load(os.path.join(frames_dir, f"frame-{k:04d}.csv"), ("x", "y", "radius", "ux"))
            c = load(os.path.join(frames_dir, f"frame-{k:04d}-chains.csv"), ("i", "j", "fn"))
            x, y, r = 1e3 * g["x"], 1e3 * g["y"], 1e3 * g["radius"]
            fig = plt.figure(figsize=(10.24, 5.76), dpi=100)  # 1024 x 576: even sides, as yuv420p needs
            top = fig.add_axes([0.07, 0.36, 0.9, 0.6])
            bottom = fig.add_axes([0.07, 0.08, 0.9, 0.2])
            top.add_collection(EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy",
                                                 offsets=np.column_stack([x, y]), offset_transform=top.transData,
                                                 array=-1e3 * g["ux"], cmap="viridis", clim=(0.0, ux_limit)))
            if len(c["fn"]):
                i, j = c["i"].astype(int), c["j"].astype(int)
                segments = np.stack([np.column_stack([x[i], y[i]]), np.column_stack([x[j], y[j]])], axis=1)
                chain_lines(top, segments, c["fn"], float(np.mean(c["fn"])), scale=0.4, colour="#202020")
            top.set_aspect("equal")
            top.set_xlim(x0.min() - 0.05 * (x0.max() - x0.min()), x0.max() + 0.02 * (x0.max() - x0.min()))
            top.set_ylim(min(y0.min(), 0.0) - 0.5, y0.max() + 0.1 * (y0.max() - y0.min()))
            if run.surface is not None:
                top.plot(run.surface[0] - u, run.surface[1], color="#8b5a2b", lw=1.0)
            top.set_title(f"{u:.2f} mm of shear: grains coloured by how far they moved with the lower boundary "
                          f"(0 to {u_total:.1f} mm), strong force chains")
            top.set_xticks([])
            top.set_yticks([])
            mask = run.u <= u + 1e-9
            bottom.plot(run.u, run.ratio, color="#cccccc", lw=0.8)
            bottom.plot(run.u[mask], run.ratio[mask], color="#1f4e79", lw=1.2)
            bottom.set_xlim(0.0, float(np.nanmax(run.u)))
            bottom.set_xlabel("shear displacement (mm)")
            bottom.set_ylabel("stress ratio")
            fig.savefig(os.path.join(tmp, f"f{n:04d}.png"), dpi=100)
            plt.close(fig)
        ffmpeg = shutil.which("ffmpeg")
        if ffmpeg:
            out = os.path.join(out_dir, "shear.mp4")
            command = [ffmpeg, "-y", "-loglevel", "error", "-framerate", "10", "-i", os.path.join(tmp, "f%04d.png"),
                       "-c:v", "libx264", "-pix_fmt", "yuv420p", out]
            if subprocess.run(command).returncode == 0:
                return out
            note("ffmpeg failed; writing shear.gif instead")
        from PIL import Image
        images = [Image.open(os.path.join(tmp, f"f{n:04d}.png")).convert("P") for n in range(len(frames))]
        out = os.path.join(out_dir, "shear.gif")
        images[0].save(out, save_all=True, append_images=images[1:], duration=100, loop=0)
        return out


if __name__ == "__main__":
    sys.exit("particles.py is used by interface_shear.py")

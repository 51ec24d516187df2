"""interphase: a 2D DEM engine for the direct interface shear test and its shear bands.

Scenes step from Python, with their particle arrays in id order, contacts and walls:

    import interphase
    sim = interphase.Simulation.from_file("tools/scenes/settling.toml", threads=1)
    sim.run(steps=1000, every=100, callback=lambda s: print(s.time, s.positions[:, 1].min()))

    test = interphase.InterfaceShear.from_file("tools/scenes/simulation-A.toml", out="out/a")
    test.prepare()
    test.shear(until_mm=2.0, every_mm=0.5, callback=lambda t: print(t.walls[1].force))
    test.series["stress_ratio"], test.summary()["first_peak_stress_ratio"]

and the strain module and the orientation theories work on arrays or snapshot files:

    field = interphase.strain("run/snapshots/start.csv", "run/snapshots/shear-2.00mm.csv",
                              spacing="1d50", measure="green", method="nearest")
    field["gamma_max"]          # a 2D numpy array on the grid, rows of y, x fastest
    interphase.orient(30.0, 4.9, 44.0)["theta_R"]

Errors in the input raise interphase.InputError (a ValueError) with the message the command
line gives: the file, line or key, and the reason. See docs/python.md.
"""

import json
import os

from ._interphase import InputError, InstabilityError, InterfaceShear, Simulation, Wall, __version__
from . import _interphase

__all__ = [
    "InputError", "InstabilityError", "InterfaceShear", "Simulation", "Wall", "__version__", "bands", "orient",
    "read_contacts", "read_snapshot", "run", "strain",
]


def run(scene, out, overrides=None, threads=1, figures=False):
    """Runs scene file `scene` into directory `out` exactly as `interphase run` does, and returns
    its summary.json as a dict.

    overrides: {"key.path": value} as `--set key.path=value` (for example
    {"interface_shear.sample.seed": 2}). threads: OpenMP threads (0: OpenMP's default).
    figures: draw an interface shear run's figures (off by default here). The GIL is released
    while the run goes. Raises InputError for a bad scene or override (nothing is written) and
    InstabilityError for a run that goes unstable (its outputs up to then are kept).
    """
    status = _interphase.run(os.fspath(scene), os.fspath(out), overrides, int(threads), bool(figures))
    if status != 0:
        raise RuntimeError(f"interphase run {os.fspath(scene)}: exit status {status}")
    with open(os.path.join(os.fspath(out), "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def bands(run_dir, plots=False):
    """The band analysis of a finished interface shear run, as `interphase bands RUNDIR` makes
    it (bands.json, orientations, strain grids; figures with plots=True); returns bands.json as
    a dict. Raises InputError naming the file and the reason for a directory it cannot read.
    """
    status = _interphase.bands(os.fspath(run_dir), bool(plots))
    if status != 0:
        raise RuntimeError(f"interphase bands {os.fspath(run_dir)}: exit status {status}")
    with open(os.path.join(os.fspath(run_dir), "bands.json"), encoding="utf-8") as f:
        return json.load(f)


def orient(phi, psi, beta):
    """The four classical shear band orientations, degrees from the horizontal.

    phi: the peak friction angle phi_p; psi: the peak dilation angle psi_p; beta: the direction
    of the major principal strain increment, from the horizontal (all in degrees). Returns a
    dict with theta_C (Mohr-Coulomb, Eq. 3-5), theta_R (Roscoe, Eqs. 3-6, 3-7), theta_V
    (Vardoulakis, Eqs. 3-8, 3-9), theta_A (Arthur, Eq. 3-10) and zeta (Eq. 3-9). Raises
    InputError for angles outside the theories' domain.
    """
    return _interphase.orient(float(phi), float(psi), float(beta))


def strain(ref, cur, spacing=None, measure="green", method="nearest"):
    """The strain field from configuration `ref` to `cur` on a grid over `ref`.

    ref, cur: snapshot files (CSV with id,x,y,radius,rotation, or LAMMPS text dumps) or dicts
    of arrays with id, x, y, radius and, optionally, rotation (rad; zero when absent); SI
    units. Particles are matched by id. spacing: metres (a number, or a pair dx, dy) or a
    multiple of D50 as text ("0.5d50"); default one D50. measure: "green" (Green-St. Venant,
    Eq. 3-1) or "small" (Eq. 3-2). method: "nearest" (the paper's least-d/r rigid-body method,
    Eqs. 3-3, 3-4) or "osullivan" (O'Sullivan, Bray and Li 2003).

    Returns a dict of 2D arrays (rows of y from the lowest, x fastest): x, y, owner (the owning
    particle's id, -1 for none), ux, uy, exx, eyy, exy (tensor component), gamma_max, e_vol,
    and inside (bool; the strains are NaN where it is False), plus measure and method. The
    arrays are new copies. The GIL is released while the field is computed.
    """
    return _interphase.strain(ref, cur, spacing, measure, method)


def read_snapshot(path):
    """A snapshot file (a snapshot CSV, with or without the forces and masses, or a LAMMPS text
    dump) as a dict of arrays in the file's order: id, x, y, radius, rotation, vx, vy, omega,
    fx, fy, torque and mass (when the file has it); columns the file lacks read as zeros. The
    values are the file's to the bit. Raises InputError naming the file, line and column of bad input.
    """
    return _interphase.read_snapshot(path)


def read_contacts(path):
    """A contacts file (snapshots/NAME-contacts.csv) as the dict of arrays Simulation.contacts()
    gives: i, j, x, y, nx, ny, fn, ft, overlap, sliding. Raises InputError naming the file,
    line and column of bad input.
    """
    return _interphase.read_contacts(path)

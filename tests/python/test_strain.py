"""interphase.strain and interphase.orient from Python: an affine motion's strain from numpy
arrays is the imposed gradient, files and arrays give the same field, and bad input raises
InputError with the command line's message."""

import math

import numpy as np
import pytest

import interphase


def lattice(nx=16, ny=10, r=0.5e-3, seed=3):
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    x = (2.0 * r * i + (j % 2) * r).ravel() + rng.uniform(-0.05, 0.05, nx * ny) * r
    y = (math.sqrt(3.0) * r * j).ravel()
    return {"id": np.arange(1, nx * ny + 1), "x": x, "y": y, "radius": np.full(nx * ny, r)}


def test_version_and_exceptions():
    assert interphase.__version__.count(".") == 2
    assert issubclass(interphase.InputError, ValueError)
    assert issubclass(interphase.InstabilityError, RuntimeError)


def test_small_strain_of_an_affine_motion_is_the_imposed_gradient():
    # Each grain moves rigidly (Eq. 3-4): the grid's finite differences give the gradient on
    # average over the interior, as the C++ test of the method checks (3 % of the strain).
    ref = lattice(24, 16)
    h = np.array([[1.0e-3, 4.0e-3], [-1.0e-3, -2.0e-3]])  # du/dx
    cur = dict(ref)
    cur["x"] = ref["x"] + h[0, 0] * ref["x"] + h[0, 1] * ref["y"]
    cur["y"] = ref["y"] + h[1, 0] * ref["x"] + h[1, 1] * ref["y"]
    cur["rotation"] = np.full(len(ref["x"]), 0.5 * (h[1, 0] - h[0, 1]))
    f = interphase.strain(ref, cur, spacing="0.5d50", measure="small")
    inside = f["inside"]
    assert f["gamma_max"].shape == f["x"].shape == inside.shape
    assert np.all(np.isnan(f["exx"][~inside]))
    margin = 2e-3
    interior = inside & (f["x"] > ref["x"].min() + margin) & (f["x"] < ref["x"].max() - margin)
    interior &= (f["y"] > ref["y"].min() + margin) & (f["y"] < ref["y"].max() - margin)
    assert interior.sum() > 100
    assert np.mean(f["exx"][interior]) == pytest.approx(h[0, 0], abs=0.03e-3)
    assert np.mean(f["eyy"][interior]) == pytest.approx(h[1, 1], abs=0.03e-3)
    assert np.mean(f["exy"][interior]) == pytest.approx(0.5 * (h[0, 1] + h[1, 0]), abs=0.03e-3)
    assert f["measure"] == "small" and f["method"] == "nearest"


def test_files_and_arrays_give_the_same_field(tmp_path):
    ref = lattice()
    cur = dict(ref)
    cur["x"] = ref["x"] + 0.02 * ref["y"]
    paths = []
    for name, s in (("ref.csv", ref), ("cur.csv", cur)):
        rows = ["id,x,y,radius,rotation"]
        rows += [f"{i},{x!r},{y!r},{r!r},0" for i, x, y, r in zip(s["id"], s["x"], s["y"], s["radius"])]
        (tmp_path / name).write_text("\n".join(rows) + "\n")
        paths.append(tmp_path / name)
    a = interphase.strain(ref, cur, spacing=1e-3, method="osullivan")
    b = interphase.strain(paths[0], str(paths[1]), spacing=1e-3, method="osullivan")
    assert np.array_equal(a["gamma_max"], b["gamma_max"], equal_nan=True)


def test_bad_input_raises_input_error_with_the_reason(tmp_path):
    ref = lattice()
    with pytest.raises(interphase.InputError, match="no such file"):
        interphase.strain(tmp_path / "missing.csv", ref)
    with pytest.raises(interphase.InputError, match="radius"):
        interphase.strain({"id": [1], "x": [0.0], "y": [0.0]}, ref)
    with pytest.raises(interphase.InputError, match="measure"):
        interphase.strain(ref, ref, measure="lagrange")
    twice = dict(ref, id=np.concatenate([[7, 7], ref["id"][2:]]))
    with pytest.raises(interphase.InputError, match="duplicate id 7"):
        interphase.strain(twice, ref)
    bad = tmp_path / "bad.csv"
    bad.write_text("id,x,y,radius,rotation\n1,0,0,-1,0\n")
    with pytest.raises(interphase.InputError, match=r"bad.csv:2: column radius"):
        interphase.strain(bad, bad)
    with pytest.raises(ValueError):  # InputError is a ValueError
        interphase.orient(30.0, 45.0, 44.0)


def test_orient_gives_the_four_theories():
    o = interphase.orient(30.0, 4.9, 44.0)
    assert o["theta_C"] == pytest.approx(0.5 * (30.0 - 4.9))
    assert set(o) == {"theta_C", "theta_R", "theta_V", "theta_A", "zeta"}

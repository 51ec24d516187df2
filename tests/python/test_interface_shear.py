"""interphase.InterfaceShear: a test prepared and sheared from Python in several calls writes
the command line's run to the byte, calls its callback where asked, stops where told (a stop
leaves a checkpoint the command line finishes), and refuses calls out of order."""

import gc
import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import interphase

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TINY_SHEAR = os.path.join(SOURCE, "tests", "cli", "tiny-shear.toml")
SETTLING = os.path.join(SOURCE, "tools", "scenes", "settling.toml")
TIMINGS = {"wall_seconds", "particle_steps_per_second", "shear_wall_seconds", "shear_particle_steps_per_second"}


def program():
    path = os.environ.get("INTERPHASE_PROGRAM")
    if not path:
        pytest.skip("INTERPHASE_PROGRAM names no interphase program (ctest sets it)")
    return path


def cli_run(tmp_path, name, *extra):
    subprocess.run([program(), "run", TINY_SHEAR, "--out", str(tmp_path / name), "--threads", "1", "--no-progress",
                    *extra], check=True, capture_output=True)
    return tmp_path / name


def same_files(a, b, names):
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def without_timings(summary):
    return {k: v for k, v in summary.items() if k not in TIMINGS}


def test_a_test_driven_from_python_is_the_command_line_run(tmp_path):
    expected = cli_run(tmp_path, "cli")
    test = interphase.InterfaceShear.from_file(TINY_SHEAR, out=tmp_path / "py", threads=1)
    assert not test.prepared and test.shear_displacement_mm == 0.0
    test.prepare()
    assert test.prepared and test.walls[1].name and len(test) > 100
    seen = []

    def look(t):
        seen.append(t.shear_displacement_mm)
        assert t.positions.shape == (len(t), 2) and t.walls[1].force[1] > 0.0

    assert test.shear(until_mm=0.1, every_mm=0.05, callback=look) is False
    assert 0.1 <= test.shear_displacement_mm < 0.12 and not test.finished
    assert test.shear(every_mm=0.05, callback=look) is True and test.finished
    assert len(seen) == 4 and all(s >= 0.05 * (k + 1) - 1e-9 for k, s in enumerate(seen))
    out = tmp_path / "py"
    same_files(out, expected, ["series.csv", "columns.csv", "surface.csv", "snapshots/start.csv",
                               "snapshots/final.csv", "snapshots/shear-0.10mm.csv", "snapshots/final-contacts.csv"])
    assert not (out / "checkpoint.bin").exists()
    with open(expected / "summary.json", encoding="utf-8") as f:
        cli_summary = json.load(f)
    assert without_timings(test.summary()) == without_timings(cli_summary)
    series = np.genfromtxt(expected / "series.csv", delimiter=",", names=True)
    assert list(test.series) == list(series.dtype.names)
    for name in series.dtype.names:
        assert np.array_equal(test.series[name], series[name]), name
    assert test.series["step"].dtype == np.int64
    # The final snapshot and its contacts, read back, are the test's state to the bit.
    final = interphase.read_snapshot(out / "snapshots" / "final.csv")
    order = np.argsort(final["id"])
    snap = test.snapshot()
    for column in ("x", "y", "radius", "rotation", "vx", "omega", "fx", "torque", "mass"):
        assert np.array_equal(snap[column], final[column][order]), column
    written, contacts = interphase.read_contacts(out / "snapshots" / "final-contacts.csv"), test.contacts()
    assert len(contacts["i"]) > 100 and (contacts["j"] < 0).any()
    for column in contacts:
        assert np.array_equal(contacts[column], written[column]), column
    with pytest.raises(interphase.InputError, match="finished"):
        test.shear()


def test_a_stop_leaves_a_checkpoint_the_command_line_finishes(tmp_path):
    expected = cli_run(tmp_path, "cli")
    test = interphase.InterfaceShear.from_file(TINY_SHEAR, out=tmp_path / "py", threads=1)
    test.prepare()
    assert test.shear(callback=lambda t: t.shear_displacement_mm < 0.05) is False  # False stops
    assert 0.05 <= test.shear_displacement_mm < 0.07
    partial = test.summary()
    assert partial["steps"] == test.steps_done and partial["peak_stress_ratio"] > 0.0
    assert (tmp_path / "py" / "checkpoint.bin").exists()
    del test
    gc.collect()
    subprocess.run([program(), "run", "--resume", str(tmp_path / "py"), "--no-progress"], check=True,
                   capture_output=True)
    same_files(tmp_path / "py", expected, ["series.csv", "columns.csv", "snapshots/final.csv"])


def test_calls_out_of_order_and_bad_scenes_are_refused(tmp_path):
    test = interphase.InterfaceShear.from_file(TINY_SHEAR, threads=1)
    out = test.out
    assert os.path.isdir(out)
    with pytest.raises(interphase.InputError, match="prepare"):
        test.shear()
    test.prepare()
    with pytest.raises(interphase.InputError, match="prepared already"):
        test.prepare()
    test.shear(until_mm=0.05)
    with pytest.raises(interphase.InputError, match="not beyond"):
        test.shear(until_mm=0.01)
    with pytest.raises(interphase.InputError, match="every_mm"):
        test.shear(every_mm=0.0)
    at = test.shear_displacement_mm
    assert test.shear(callback=lambda t: False) is False  # False stops at the next row
    assert at < test.shear_displacement_mm < at + 0.03
    # At the last row a stop is too late: the run finishes.
    assert test.shear(callback=lambda t: t.shear_displacement_mm < 0.2 - 1e-9) is True and test.finished
    assert test.summary()["shear_displacement_at_peak_mm"] > 0.0
    del test
    gc.collect()
    assert not os.path.exists(out)  # the temporary run directory goes with its test
    with pytest.raises(interphase.InputError, match="interphase.Simulation"):
        interphase.InterfaceShear.from_file(SETTLING)
    with pytest.raises(interphase.InputError, match=r"interface_shear\.lenght: unknown key"):
        interphase.InterfaceShear.from_file(TINY_SHEAR, overrides={"interface_shear.lenght": 0.02})


def test_ctrl_c_stops_a_preparation_and_the_half_made_sample_is_refused():
    # A budget so large the preparation outlasts the timer.
    test = interphase.InterfaceShear.from_file(TINY_SHEAR, overrides={"interface_shear.preparation.max_steps": 5_000_000},
                                               threads=1)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            test.prepare()
    finally:
        timer.cancel()
    assert not test.prepared
    with pytest.raises(interphase.InputError, match="interrupted"):
        test.prepare()
    with pytest.raises(interphase.InputError, match="prepare"):
        test.shear()

"""interphase.run and interphase.bands: a scene run from Python gives the command line's
summary.json values to the bit and its snapshots to the byte; a bad key raises InputError
naming it and writes nothing; the band analysis of a finished run comes back as a dict."""

import json
import os
import subprocess

import pytest

import interphase

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SETTLING = os.path.join(SOURCE, "tools", "scenes", "settling.toml")
TINY_SHEAR = os.path.join(SOURCE, "tests", "cli", "tiny-shear.toml")
TIMINGS = {"wall_seconds", "particle_steps_per_second", "shear_wall_seconds", "preparation_wall_seconds"}


def test_run_gives_the_command_line_results(tmp_path):
    program = os.environ.get("INTERPHASE_PROGRAM")
    if not program:
        pytest.skip("INTERPHASE_PROGRAM names no interphase program (ctest sets it)")
    summary = interphase.run(SETTLING, tmp_path / "py", overrides={"time.duration": 0.002}, threads=1)
    subprocess.run([program, "run", SETTLING, "--out", str(tmp_path / "cli"), "--set", "time.duration=0.002",
                    "--threads", "1", "--no-progress"], check=True, capture_output=True)
    with open(tmp_path / "cli" / "summary.json", encoding="utf-8") as f:
        expected = json.load(f)
    assert summary["steps"] > 100
    assert {k: v for k, v in summary.items() if k not in TIMINGS} == \
        {k: v for k, v in expected.items() if k not in TIMINGS}
    for name in ("final.csv", "initial.csv"):
        assert (tmp_path / "py" / "snapshots" / name).read_bytes() == \
            (tmp_path / "cli" / "snapshots" / name).read_bytes()


def test_a_bad_key_raises_input_error_naming_it_and_writes_nothing(tmp_path):
    with pytest.raises(interphase.InputError, match=r"time\.saftey: unknown key"):
        interphase.run(SETTLING, tmp_path / "out", overrides={"time.saftey": 0.1})
    assert not (tmp_path / "out").exists()
    with pytest.raises(interphase.InputError, match="no such file"):
        interphase.run(tmp_path / "missing.toml", tmp_path / "out")


def test_bands_of_a_finished_run(tmp_path):
    summary = interphase.run(TINY_SHEAR, tmp_path / "shear", threads=1)
    assert summary["particles"] > 100
    bands = interphase.bands(tmp_path / "shear")
    assert "band_measures" in bands and "fields" in bands["band_measures"]
    assert bands["d50_m"] == pytest.approx(summary["d50_m"])
    with pytest.raises(interphase.InputError):
        interphase.bands(tmp_path / "nowhere")

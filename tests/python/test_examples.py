"""The worked example of docs/python.md, examples/python/interface_shear.py, runs on the small
test scene and reports what the page shows: the callback's lines, the peak and the band."""

import os
import re
import subprocess
import sys

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def test_the_interface_shear_example_runs(tmp_path):
    out = tmp_path / "run"
    said = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", "interface_shear.py"),
                           "--scene", os.path.join(SOURCE, "tests", "cli", "tiny-shear.toml"), "--out", str(out),
                           "--every-mm", "0.05"], check=True, capture_output=True, text=True, env=os.environ).stdout
    reports = re.findall(r"^ *(\d+\.\d+) mm: stress ratio (\d+\.\d+), .* grain contacts sliding", said, re.M)
    assert len(reports) == 4 and float(reports[-1][0]) >= 0.2 - 1e-9
    assert re.search(r"^first peak \d\.\d+ at \d\.\d+ mm", said, re.M)
    assert re.search(r"^strongest shear \d\.\d+ at -?\d+\.\d D50", said, re.M)
    assert (out / "stress_ratio.png").stat().st_size > 10_000
    assert (out / "summary.json").exists() and (out / "bands.json").exists()

"""The example script reproduces the circle2160 comparison and writes its figure."""

import os
import subprocess
import sys

import pytest

EXAMPLE = os.path.join(os.path.dirname(__file__), os.pardir, "examples",
                       "circle2160_comparison.py")


def test_circle2160_comparison_writes_its_png(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "circle2160.png"
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    out = subprocess.run([sys.executable, EXAMPLE, str(png)], check=True, capture_output=True,
                         text=True, env=env, timeout=300)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20000
    assert "| st-backstepping | " in out.stdout and "| saa-pd | " in out.stdout
    # The paper's claim: the SAA's steady-state error is over 1000 times the ST's on circle2160.
    ratio = float(out.stdout.split("SAA / ST = ")[1].split("x")[0])
    assert ratio > 1000

"""2-D dam break (examples/dambreak2d) at 20 particles across: the run stays
stable, the front advances monotonically and stays within 20 % of Martin &
Moyce's measurements at every point (a regression bound: at this resolution
SPH leads the experiment by 7-17 %; `tools/devenv validate dambreak2d`
reports each point against 10 %)."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1]))


def test_dambreak_front(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "examples/dambreak2d/dambreak2d.py"), "--n", "20",
                           "--out", str(tmp_path)], capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stderr[-2000:]
    metrics = json.loads((tmp_path / "summary.json").read_text())["metrics"]
    assert len(metrics) == 13
    z = [m["value"] for m in metrics]
    assert all(b > a for a, b in zip(z, z[1:]))
    assert all(abs(m["error"]) < 0.20 for m in metrics)


def test_dambreak_long_run_stays_stable(tmp_path):
    """The violent free surface, shortened (issue #8): on to t = 1 s (28 000
    steps; the documented long run, --long 4.0, takes 128 800): the wave hits
    the far wall, overturns and falls back.  No atom lost, nothing NaN, mass
    exact, density within 5 % (c0 for Mach 0.05: an impact raises it by about
    U/c0, 8 % at Mach 0.1), and the mechanical energy never above its start."""
    proc = subprocess.run([sys.executable, str(ROOT / "examples/dambreak2d/dambreak2d.py"), "--n", "20",
                           "--long", "1.0", "--mach", "0.05", "--out", str(tmp_path)], capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stderr[-2000:]
    m = {x["name"]: x for x in json.loads((tmp_path / "summary.json").read_text())["metrics"]}
    assert m["stable_n20"]["value"] == 1.0
    assert m["mass_dev_n20"]["value"] == 0.0
    assert m["rho_dev_n20"]["value"] <= 0.05
    assert m["energy_gain_n20"]["value"] <= 0.01

"""Water at rest in a tank (examples/hydrostatic): the SPH pressure profile
stays hydrostatic within 2 % away from the walls and the free surface does
not drift (tolerances of the fluid issue), 2-D and 3-D, at the coarse level."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1]))


@pytest.mark.parametrize("dim, tend", [(2, 2.0), (3, 1.0)])
def test_hydrostatic_tank(tmp_path, dim, tend):
    proc = subprocess.run([sys.executable, str(ROOT / "examples/hydrostatic/hydrostatic.py"), "--dp", "0.05",
                           "--dim", str(dim), "--tend", str(tend), "--out", str(tmp_path)],
                          capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stderr[-2000:]
    s = json.loads((tmp_path / "summary.json").read_text())
    m = {x["name"]: x for x in s["metrics"]}
    assert 0.0 < m["pressure_l2_dp0.05"]["value"] < 0.02
    assert abs(m["surface_drift_dp0.05"]["value"]) < 0.5
    assert all(x["pass"] is not False for x in s["metrics"])    # reported metrics: pass None

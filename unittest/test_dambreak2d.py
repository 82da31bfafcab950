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

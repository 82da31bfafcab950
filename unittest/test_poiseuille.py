"""Start-up Poiseuille flow (examples/poiseuille) at the coarse levels: the
laminar viscosity term against the series solution, converging with
resolution (< 10 % at 20 and 40 across, stated before running; the 3 % bar
of the fluid issue is for 80 across, in tools/devenv validate poiseuille)."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1]))


def test_poiseuille_converges(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "examples/poiseuille/poiseuille.py"), "--n", "20", "40",
                           "--out", str(tmp_path)], capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stderr[-2000:]
    m = {x["name"]: x["value"] for x in json.loads((tmp_path / "summary.json").read_text())["metrics"]}
    for n in (20, 40):
        for t in ("0.05", "0.2", "1"):
            assert 0.0 < m[f"velocity_l2_n{n}_t{t}"] < 0.10
    for t in ("0.05", "0.2", "1"):
        assert m[f"velocity_l2_n40_t{t}"] < 0.8 * m[f"velocity_l2_n20_t{t}"]

"""The seed's cantilever (examples/beam) at the coarse levels that fit CI:
the calibrated cell model against Timoshenko theory within the
discretisation error it is known to have there (stated before running:
12 % at 4 and 6 % at 6 particles across, converging to < 3 % at 10), the
summary in the validation format, plain and /kk."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1]))
TOLERANCE = {4: 0.12, 6: 0.06}


def run_beam(tmp_path, mode, *args):
    proc = subprocess.run([sys.executable, str(ROOT / "examples/beam/beam.py"), "--mode", mode, "--out", str(tmp_path),
                           *args], capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="2" if mode == "kk" else "1"))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return json.loads((tmp_path / "summary.json").read_text()), json.loads((tmp_path / "beam.json").read_text())


@pytest.mark.parametrize("mode", ["plain", "kk"])
def test_coarse_beam_cell_model(tmp_path, mode, need_kokkos_for):
    need_kokkos_for(mode)
    summary, runs = run_beam(tmp_path, mode, "--N", "4", "6", "--E", "1e7", "--model", "cell", "--protocol", "relax")
    assert summary["case"] == "beam" and summary["full_steps"] > 0 and summary["wall_s"] > 0
    errors = {}
    for m in summary["metrics"]:
        assert set(m) == {"name", "value", "reference", "error", "tolerance", "pass"}
        n = int(m["name"].split("_n")[1])
        assert m["reference"] == pytest.approx(5.156e-3, rel=1e-3)
        assert m["value"] < m["reference"]    # a lattice this coarse is too stiff, not too soft
        assert abs(m["error"]) < TOLERANCE[n]
        errors[n] = m["error"]
    assert abs(errors[6]) < 0.6 * abs(errors[4])    # converging
    assert all(r["converged"] for r in runs)


def test_dynamic_and_relax_protocols_agree(tmp_path):
    """The seed's load history (ramp over 2 s, mean of the last 0.5 s of 3 s)
    and the quasi-static relaxation give the same static deflection."""
    dyn, _ = run_beam(tmp_path / "d", "plain", "--N", "4", "--protocol", "dynamic")
    rel, _ = run_beam(tmp_path / "r", "plain", "--N", "4", "--protocol", "relax")
    assert dyn["metrics"][0]["value"] == pytest.approx(rel["metrics"][0]["value"], rel=5e-3)

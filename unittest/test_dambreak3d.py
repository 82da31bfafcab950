"""SPHERIC test 2 (examples/dambreak3d) at dp = 0.1 m, its first 0.1 s, plain:
the ranks' split across the tank's width (--split y, the default: each rank a
like share of the water throughout) on 2 ranks against LAMMPS' own grid
(--split auto: along x, one rank the water) and against one rank.  The probe
series (pressures, heights, kernel sums) agree to round-off (the sums' order
is all that differs), the log names the grid asked for, and the run reports
what it reached."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1]))
SCRIPT = ROOT / "examples/dambreak3d/dambreak3d.py"


def run(out, ranks, split):
    cmd = [sys.executable, str(SCRIPT), "--dp", "0.1", "--tend", "0.1", "--split", split, "--out", str(out)]
    if ranks > 1:
        cmd = ["mpirun", "-np", str(ranks), "--bind-to", "none"] + cmd
    proc = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"),
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return np.loadtxt(out / "probes.txt"), (out / "log.lammps").read_text()


def test_split_across_width_same_probes(tmp_path):
    y, log_y = run(tmp_path / "y", 2, "y")
    auto, log_auto = run(tmp_path / "auto", 2, "auto")
    one, _ = run(tmp_path / "one", 1, "y")
    assert "1 by 2 by 1 MPI processor grid" in log_y
    assert "2 by 1 by 1 MPI processor grid" in log_auto
    assert y.shape == auto.shape == one.shape and y.shape[0] >= 10
    # the probes at the box read no water yet (NaN) and the same in all three; the column's height and the
    # kernel sums in it move: the series is not a constant
    assert np.ptp(np.nan_to_num(y[:, 1:]), axis=0).max() > 0.0
    scale = np.abs(np.nan_to_num(y)).max(axis=0) + 1e-30    # each column's own size
    for other in (auto, one):
        assert (np.isnan(other) == np.isnan(y)).all()
        assert float((np.abs(np.nan_to_num(other - y)) / scale).max()) < 1e-9
    summary = json.loads((tmp_path / "y" / "summary.json").read_text())
    assert summary["t_end"] >= 0.1 and summary["full_steps"] * 2 == summary["lammps_steps"]

"""The runners of validation cases and benchmarks: --list works, a quick run
writes summaries in the documented format with finite numbers."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1]))


def run(*args, **kw):
    return subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, **kw)


def test_validate_list():
    proc = run(ROOT / "tools/validate.py", "--list")
    assert proc.returncode == 0
    names = [line.split("\t")[0] for line in proc.stdout.splitlines()]
    assert "cantilever" in names


def test_bench_list():
    proc = run(ROOT / "tools/bench.py", "--list")
    assert proc.returncode == 0
    assert "lsm_throughput" in [line.split("\t")[0] for line in proc.stdout.splitlines()]


def test_unknown_case_is_refused():
    proc = run(ROOT / "tools/validate.py", "nosuchcase")
    assert proc.returncode == 2 and "unknown case(s) nosuchcase" in proc.stderr


def test_cantilever_summary_format(tmp_path):
    """A short cantilever run (0.6 s of the 3 s load history) writes summary.json."""
    proc = run(ROOT / "examples/cantilever/cantilever.py", "--N", "3", "--tend", "0.6", "--out", tmp_path,
               env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["case"] == "cantilever" and s["particles"] == 3 * 3 * 11 + 9 and s["steps"] > 0 and s["wall_s"] > 0
    m = s["metrics"][0]
    assert set(m) == {"name", "value", "reference", "error", "tolerance", "pass"}
    assert m["reference"] == pytest.approx(5.156e-3, rel=1e-3)
    assert math.isfinite(m["value"]) and m["value"] > 0
    assert m["error"] == pytest.approx(m["value"] / m["reference"] - 1, rel=1e-12)


def test_bench_quick(tmp_path):
    proc = run(ROOT / "bench/lsm_throughput.py", "--quick", "--out", tmp_path)
    assert proc.returncode == 0, proc.stderr
    b = json.loads((tmp_path / "bench.json").read_text())
    assert b["bench"] == "lsm_throughput" and b["machine"]
    assert len(b["metrics"]) == 4
    for m in b["metrics"]:
        assert set(m) == {"name", "ours", "peer", "unit", "ratio"}
        assert m["ours"] > 0 and m["peer"] > 0 and m["ratio"] == m["ours"] / m["peer"]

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
    assert "beam" in names


def test_bench_list():
    proc = run(ROOT / "tools/bench.py", "--list")
    assert proc.returncode == 0
    assert "lsm_throughput" in [line.split("\t")[0] for line in proc.stdout.splitlines()]


def test_unknown_case_is_refused():
    proc = run(ROOT / "tools/validate.py", "nosuchcase")
    assert proc.returncode == 2 and "unknown case(s) nosuchcase" in proc.stderr


def test_bench_quick(tmp_path):
    proc = run(ROOT / "bench/lsm_throughput.py", "--quick", "--out", tmp_path)
    assert proc.returncode == 0, proc.stderr
    b = json.loads((tmp_path / "bench.json").read_text())
    assert b["bench"] == "lsm_throughput" and b["machine"]
    names = {m["name"] for m in b["metrics"]}
    assert {"cell_plain_1rank_vs_harmonic", "paper_plain_2ranks_vs_harmonic", "cell_kk_2threads_vs_harmonic_kk",
            "cell_volumetric_term_plain_1rank", "cell_kahan_vs_double_kk_2threads",
            "cell_kk_2threads_vs_plain_2ranks"} <= names
    for m in b["metrics"]:
        assert set(m) == {"name", "ours", "peer", "unit", "ratio"}
        assert m["ours"] > 0 and m["peer"] > 0 and m["ratio"] == m["ours"] / m["peer"]


def test_fluid_bench_quick(tmp_path):
    proc = run(ROOT / "bench/fluid.py", "--quick", "--out", tmp_path)
    assert proc.returncode == 0, proc.stderr
    b = json.loads((tmp_path / "bench.json").read_text())
    names = {m["name"] for m in b["metrics"]}
    assert {"pairs_per_s_plain_2ranks", "pairs_per_s_kk_2threads", "particle_steps_per_s_plain_2ranks",
            "cost_xsph", "cost_delta", "scaling_slope", "mpi_efficiency_1to2_ranks",
            "thread_efficiency_kk_1to2_threads", "pairs_per_s_kk_2threads_vs_plain_2ranks",
            "pairs_per_s_plain_1rank_paired"} <= names
    for m in b["metrics"]:
        assert m["ours"] > 0 and m["peer"] > 0 and m["ratio"] == pytest.approx(m["ours"] / m["peer"])
    # one rep (quick): its ratio is the ratio of the medians
    per_rep = {m["name"]: m["ratio_per_rep"] for m in b["metrics"] if "ratio_per_rep" in m}
    assert set(per_rep) == {f"pairs_per_s_{f}{p}" for f in ("plain_2ranks", "kk_2threads")
                            for p in ("", "_float", "_kahan")}
    ratio = {m["name"]: m["ratio"] for m in b["metrics"]}
    for name, r in per_rep.items():
        assert len(r) == 1 and r[0] == pytest.approx(ratio[name], rel=1e-12)
    # ours and the peer at once, one per core: a ratio a round (peer's time per step / ours), their geometric mean
    pr = next(m for m in b["metrics"] if m["name"] == "pairs_per_s_plain_1rank_paired")
    assert pr["paired_rounds"] == len(pr["ratio_per_round"]) == 2 and min(pr["ratio_per_round"]) > 0
    assert pr["paired_geometric_mean"] == pytest.approx(math.prod(pr["ratio_per_round"]) ** 0.5, rel=1e-12)
    # a timing on a shared 2-core machine, 5 steps at 10 k and 30 k particles: only its sign is stable enough to
    # assert (the full benchmark measures the slope, 0.98); once 0.5 < slope was asserted and it read 0.25
    assert math.isfinite(b["scaling"]["slope"]) and b["scaling"]["slope"] > 0
    assert (tmp_path / "fluid_scaling.png").stat().st_size > 1000


def test_coupling_bench_quick(tmp_path):
    proc = run(ROOT / "bench/coupling.py", "--quick", "--out", tmp_path)
    assert proc.returncode == 0, proc.stderr
    b = json.loads((tmp_path / "bench.json").read_text())
    names = {m["name"] for m in b["metrics"]}
    assert {"steps_per_s_plain", "steps_per_s_kk_2threads", "reassignment_fraction_plain",
            "sphlsm_terms_fraction_kk_2threads", "extrapolation_fraction_plain", "extrapolation_fraction_kk_2threads"} <= names
    for label, d in b["detail"].items():
        assert d["n_sphlsm"] > 0, f"{label}: the box never touched the water, nothing was measured"
        assert all(t > 0 for t in d["s_per_step"].values())
        # differences of two runs' timings over one's: finite; on a loaded machine their size and sign are noise
        # (-0.74 once, with another build on the second core), so their value is the bench's output, not a test
        for k in ("reassignment_fraction", "sphlsm_terms_fraction", "extrapolation_fraction"):
            assert math.isfinite(d[k]), (k, d[k])


def test_case_bench_quick(tmp_path):
    """The case benchmark's quick run: every metric, the dam break reached its end time, and both forms walked
    the same lists (each pair once on 2 ranks with newton on as on one: the same entries, the same in reach)."""
    proc = run(ROOT / "bench/case.py", "--quick", "--out", tmp_path)
    assert proc.returncode == 0, proc.stderr
    b = json.loads((tmp_path / "bench.json").read_text())
    m = {x["name"]: x for x in b["metrics"]}
    assert {"wall_s_per_sim_s_kk_2threads", "us_per_particle_step_kk_2threads", "pairs_listed_per_eval",
            "pairs_in_reach_per_eval", "block_pairs_per_s_plain_2ranks"} <= set(m)
    assert b["particles"] > 0 and b["full_steps"] > 0
    assert m["pairs_listed_per_eval"]["plain"] == m["pairs_listed_per_eval"]["kk"]
    assert m["pairs_in_reach_per_eval"]["plain"] == m["pairs_in_reach_per_eval"]["kk"]
    assert 0 < m["pairs_in_reach_per_eval"]["plain"] < m["pairs_listed_per_eval"]["plain"]
    assert all(x["ours"] > 0 and x["peer"] > 0 for x in b["metrics"])

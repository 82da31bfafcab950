"""bench/accuracy_cost.py --quick (issue #7): the report has a table for every
validation case, every point ran, the numbers are finite, and the summary
lines (order of convergence, cheapest settings per error target) are there."""

import json
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

import accuracy_cost  # noqa: E402
import harness  # noqa: E402


def test_quick_report(tmp_path):
    report = tmp_path / "accuracy-cost.md"
    proc = subprocess.run([sys.executable, str(ROOT / "bench/accuracy_cost.py"), "--quick", "--report", str(report),
                           "--out", str(tmp_path)], capture_output=True, text=True, timeout=harness.scaled(1800))
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    data = json.loads((tmp_path / "accuracy_cost.json").read_text())
    assert set(data["cases"]) == set(accuracy_cost.CASES)
    text = report.read_text()
    for name, case in accuracy_cost.CASES.items():
        assert f"## {name} (`{case[0]}`)" in text
        rows = data["cases"][name]["rows"]
        assert len(rows) == len(case[3])
        for r in rows:
            assert "failed" not in r, (name, r)
            assert r["wall_s"] > 0 and r["particles"] > 0 and r["steps"] > 0 and r["peak_MiB"] > 0
            assert r["error"] is None or math.isfinite(r["error"])
        if hasattr(case[2], "metric"):    # against the finest point: every other point has an error
            finest = min(rows, key=lambda r: r["h"])
            assert finest["error"] is None and all(r["error"] is not None for r in rows if r is not finest)
            assert all(r["value"] is None or math.isfinite(r["value"]) for r in rows)
            assert len(rows) == 1 or all(r["value"] is not None for r in rows)
        elif case[2] is not accuracy_cost.no_reference:
            assert all(r["error"] is not None for r in rows)
            assert f"Cheapest point reaching 1 %:" in text.split(f"## {name} ")[1].split("\n## ")[0]
        # a plot of error against time where some point has an error
        assert (tmp_path / "img" / f"accuracy-cost-{name}.png").exists() == any(r["error"] for r in rows), name


def test_every_validation_case_is_swept():
    """Every case of tools/devenv validate has a sweep here (a new validation case must be added to CASES)."""
    sys.path.insert(0, str(ROOT / "tools"))
    import validate
    assert set(validate.CASES) <= set(accuracy_cost.CASES)
    # the full sweep of a validation case: at least 3 resolutions (the precision study is not one: the same
    # lattice spacing, two lattice sizes, three accumulation modes)
    for name in validate.CASES:
        assert len({p["h"] for p in accuracy_cost.CASES[name][4]}) >= 3, name


def test_front_and_order():
    rows = [{"label": "a", "h": 0.1, "option": False, "error": 0.1, "wall_s": 1.0},
            {"label": "b", "h": 0.05, "option": False, "error": 0.025, "wall_s": 4.0},
            {"label": "c", "h": 0.05, "option": True, "error": 0.2, "wall_s": 5.0},
            {"label": "d", "h": 0.025, "option": False, "error": 0.00625, "wall_s": 16.0}]
    assert accuracy_cost.pareto(rows) == ["a", "b", "d"]
    assert accuracy_cost.convergence_order(rows) == __import__("pytest").approx(2.0, rel=1e-12)
    assert accuracy_cost.cheapest(rows, 0.05) == "b" and accuracy_cost.cheapest(rows, 0.001) is None


def test_update_keeps_other_cases(tmp_path):
    """--update: the rerun cases replace theirs, the others (and an old file's sweep fields) are kept, in
    the order of CASES, and the hand-written reading of the report survives."""
    row = {"label": "x", "h": 0.1, "option": False, "error": 0.02, "wall_s": 3.0, "particles": 10, "steps": 5,
           "particle_steps_per_s": 16.7, "peak_MiB": 50.0}
    old = {"quick": False, "mode": "kk", "cases": {"gate2d": {"rows": [row]}, "beam2d": {"rows": [row]},
                                                   "gone": {"rows": [row]}}}
    merged = accuracy_cost.merge(old, {"hydrostatic": {"rows": [dict(row, error=0.01)]},
                                       "beam2d": {"rows": [dict(row, wall_s=7.0)]}}, True, "plain")
    assert list(merged) == ["beam2d", "hydrostatic", "gate2d"]
    assert merged["gate2d"]["quick"] is False and merged["gate2d"]["mode"] == "kk"
    assert merged["beam2d"]["quick"] is True and merged["beam2d"]["rows"][0]["wall_s"] == 7.0
    assert accuracy_cost.sweep_of(merged["gate2d"]).startswith("full sweep, kk, unknown, 3 s")
    path = tmp_path / "r.md"
    path.write_text(f"# old\n\n{accuracy_cost.NOTES[0]}\nwhat it says\n{accuracy_cost.NOTES[1]}\n\n## old table\n")
    notes = accuracy_cost.reading(path)
    accuracy_cost.report(merged, path, False, notes)
    text = path.read_text()
    assert "what it says" in text and "old table" not in text and text.count("## ") == 3
    assert "Points: quick sweep, plain" in text.split("## hydrostatic")[1].split("## ")[0]
    assert accuracy_cost.reading(tmp_path / "none.md") == ""


def test_against_finest():
    err = accuracy_cost.against_finest("ux")
    rows = [{"label": "a", "h": 0.2, "option": False, "value": 1.2, "error": None},
            {"label": "b", "h": 0.1, "option": False, "value": 1.0, "error": None},
            {"label": "c", "h": 0.1, "option": True, "value": 0.9, "error": None},
            {"label": "d", "h": 0.4, "failed": ["exit 1"]}]
    accuracy_cost.the_finest(rows, err)
    assert rows[0]["error"] == __import__("pytest").approx(0.2) and rows[1]["error"] is None
    assert rows[2]["error"] == __import__("pytest").approx(0.1) and "error" not in rows[3]


def test_missed_gates_reported_not_offered(tmp_path):
    """A run that ended but missed one of its own gates is shown (cost, error, what it missed) and is
    neither on the front nor a cheapest setting."""
    row = {"h": 0.1, "option": False, "wall_s": 1.0, "particles": 10, "steps": 5, "particle_steps_per_s": 50.0,
           "peak_MiB": 50.0}
    rows = [dict(row, label="cheap", error=0.001, gates_failed=["rho_dev"]), dict(row, label="ok", error=0.02,
                                                                               wall_s=4.0)]
    res = accuracy_cost.merge(None, {"beam2d": {"rows": rows}}, False, "plain")
    accuracy_cost.report(res, tmp_path / "r.md", False)
    text = (tmp_path / "r.md").read_text()
    assert "| cheap (missed: rho_dev) | 0.1 % |" in text
    assert "1 %: none, 5 %: ok" in text
    # the quick report's beams exit 1 (coarse: their tolerance missed) and still count
    assert "exit" not in " ".join(accuracy_cost.stability_missed(["exit 256"]))


def test_stability_gates_only_and_report_only(tmp_path):
    """Only stability checks mark a point as missed (not the driver's exit status, which a missed accuracy
    tolerance sets too): a coarse beam that misses its
    accuracy tolerance is an ordinary point, in new rows and in stored ones; --report-only rewrites the
    report from the stored results without running anything."""
    assert accuracy_cost.stability_missed(["tip_cell_E10MPa_n6", "rho_dev_rhos500", "stable", "exit 256",
                                           "deflection_thin_plate"]) == ["rho_dev_rhos500", "stable"]
    row = {"h": 0.1, "option": False, "wall_s": 1.0, "particles": 10, "steps": 5, "particle_steps_per_s": 50.0,
           "peak_MiB": 50.0, "error": 0.02}
    stored = {"cases": {"beam": {"quick": False, "mode": "plain", "date": "2026-12-15",
                                 "rows": [dict(row, label="N=6", gates_failed=["tip_cell_E10MPa_n6"]),
                                          dict(row, label="N=8", gates_failed=["tip_cell_E10MPa_n8", "stable"])]}}}
    (tmp_path / "r.json").write_text(__import__("json").dumps(stored))
    assert accuracy_cost.main(["--report-only", "--report", str(tmp_path / "r.md"), "--no-plots"]) == 0
    text = (tmp_path / "r.md").read_text()
    assert "| N=6 | 2 % |" in text and "| N=8 (missed: stable) | 2 % |" in text
    assert "Points: full sweep, plain, 2026-12-15" in text

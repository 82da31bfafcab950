#!/usr/bin/env python3
"""Write doc/beam.md (and doc/img/*.png) from beam.py results.

    python3 report.py RESULT_DIR [RESULT_DIR ...] [--metrics-only DIR ...]

Each RESULT_DIR holds beam.json and summary.json of a beam.py --out run; the
runs of --metrics-only folders are left out, their metrics kept (a metric
named twice: the later one).
"""

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))

import beam  # noqa: E402


def current_commit():
    """The checkout's commit, without git (the userland has none)."""
    git = ROOT / ".git"
    head = (git / "HEAD").read_text().strip()
    if not head.startswith("ref: "):
        return head[:7]
    ref = head[5:]
    if (git / ref).exists():
        return (git / ref).read_text().strip()[:7]
    for line in (git / "packed-refs").read_text().splitlines():
        if line.endswith(ref):
            return line.split()[0][:7]
    return "unknown"


def main(argv):
    dirs, metric_dirs, target = [], [], None
    for arg in argv:
        if arg == "--metrics-only":
            target = metric_dirs
        else:
            (target if target is not None else dirs).append(Path(arg))
    runs, named = [], {}
    for d in dirs + metric_dirs:
        if d in dirs:
            runs += json.loads((d / "beam.json").read_text())
        for m in json.loads((d / "summary.json").read_text())["metrics"]:
            named[m["name"]] = m
    metrics = list(named.values())
    commit = current_commit()
    lines = ["# Cantilever beam (seed section IV) against Timoshenko theory", "",
             "0.5 x 0.1 x 0.1 m, clamped at x = 0 (the particles of that plane are fixed), P = 10 N at the free end,",
             "nu = 0.3, rho = 1000 kg/m^3, c_t = 0.06, lumped masses.  Reference: Timoshenko with kappa = 5/6,",
             "5.156 mm (E = 10 MPa) and 0.5156 mm (E = 100 MPa).  Protocol *dynamic*: the seed's load history",
             "(ramp over 2 s, hold to 3 s, tip deflection = mean of the last 0.5 s); *relax*: full load at once,",
             "viscous damping critical for the first bending mode, run to a static state (same answer, fewer",
             "steps; examples/beam/beam.py).  The paper model is run with a connection damping ratio of 0.05:",
             "undamped it has growing modes.  2-D: plane strain, per unit thickness (load 10 N/m, E -> E/(1 - nu^2)",
             "in the bending term).",
             "", f"Measured on the 2-core development machine; table written at commit {commit}; reproduce with",
             "`tools/devenv validate beam` (about 1.5 hours) or `tools/devenv run -- python3 examples/beam/beam.py --help`.",
             "",
             "| model | dim | E (MPa) | N across | protocol | particles | steps | tip (mm) | Timoshenko (mm) | error | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(runs, key=lambda r: (r["model"], -r.get("dim", 3), r["E"], r["N"])):
        tip = f"{1e3 * r['tip']:.4f}" if r["tip"] is not None else "unstable"
        err = f"{100 * r['error']:+.1f} %" if r.get("error") is not None else "-"
        lines.append(f"| {r['model']} | {r.get('dim', 3)}-D | {r['E'] / 1e6:.0f} | {r['N']} | {r['protocol']} | {r['particles']} | "
                     f"{r['steps']} | {tip} | {1e3 * r['reference']:.4f} | {err} | {r['wall_s']:.1f} |")
    extra = [m for m in metrics if not m["name"].startswith("tip_")]
    if extra:
        lines += ["", "| metric | value | reference | error | tolerance | pass |", "|---|---|---|---|---|---|"]
        for m in extra:
            lines.append(f"| {m['name']} | {m['value']:.6g} | {m['reference']:.6g} | {100 * m['error']:+.3f} % | "
                         f"{100 * m['tolerance']:.1f} % | {'yes' if m['pass'] else 'no'} |")
    img = ROOT / "doc/img"
    img.mkdir(parents=True, exist_ok=True)
    beam.plots([r for r in runs], img)
    lines += ["", "![tip deflection over Timoshenko against resolution](img/beam_deflection.png)", "",
              "![tip deflection histories, dynamic protocol](img/beam_history.png)", ""]
    (ROOT / "doc/beam.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])

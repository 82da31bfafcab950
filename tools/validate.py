#!/usr/bin/env python3
"""tools/devenv validate [--list] [--quick] [CASE...]

Runs the validation examples; each writes RESULTS/validate/CASE/summary.json
({"case", "particles", "steps", "wall_s", "metrics": [{"name", "value",
"reference", "error", "tolerance", "pass"}]}, error a signed fraction), then a
table of all cases is printed.  A case registers by adding a line to CASES.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# name: (description, script, quick arguments, full arguments)
CASES = {
    "cantilever": ("LSM cantilever vs Timoshenko (seed section IV), paper model",
                   "examples/cantilever/cantilever.py",
                   ["--N", "4", "--E", "1e7"],
                   ["--N", "4", "6", "8", "--E", "1e7", "1e8"]),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases", nargs="*", help="cases to run (default: all)")
    ap.add_argument("--list", action="store_true", help="name the cases, one per line")
    ap.add_argument("--quick", action="store_true", help="coarse levels only")
    a = ap.parse_args()
    if a.list:
        for name, (desc, *_rest) in CASES.items():
            print(f"{name}\t{desc}")
        return 0
    unknown = [c for c in a.cases if c not in CASES]
    if unknown:
        print(f"validate: unknown case(s) {', '.join(unknown)}; --list names them", file=sys.stderr)
        return 2
    results = Path(os.environ.get("SPHLSM_RESULTS", ROOT / "build/results")).resolve() / "validate"
    print(f"results: {results}")
    failed = 0
    summaries = []
    for name in a.cases or CASES:
        desc, script, quick, full = CASES[name]
        out = results / name
        out.mkdir(parents=True, exist_ok=True)
        cmd = [sys.executable, str(ROOT / script), "--out", str(out)] + (quick if a.quick else full)
        proc = subprocess.run(cmd)
        if proc.returncode != 0 or not (out / "summary.json").exists():
            print(f"validate: case {name} failed (exit {proc.returncode})", file=sys.stderr)
            failed += 1
            continue
        summaries.append(json.loads((out / "summary.json").read_text()))
    print(f"\n{'case':<12} {'metric':<28} {'value':>12} {'reference':>12} {'error':>8} {'tol':>6} {'pass':>5} {'wall (s)':>8}")
    for s in summaries:
        for m in s["metrics"]:
            print(f"{s['case']:<12} {m['name']:<28} {m['value']:12.5g} {m['reference']:12.5g} "
                  f"{100 * m['error']:7.1f}% {100 * m['tolerance']:5.0f}% {'yes' if m['pass'] else 'NO':>5} "
                  f"{s['wall_s']:8.1f}")
    print(f"\nsummaries under {results}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

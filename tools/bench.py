#!/usr/bin/env python3
"""tools/devenv bench [--list] [--quick] [NAME...]

Runs the bench/ scripts; each writes RESULTS/bench/NAME/bench.json ({"bench",
"machine", "metrics": [{"name", "ours", "peer", "unit", "ratio"}]}, ratio =
ours/peer, higher is better, both measured in the same run), then prints a
table.  A benchmark registers by adding a line to BENCHES.
"""

import json
import subprocess
import sys

import registry
from registry import ROOT

# name: (description, script)
BENCHES = {
    "lsm_throughput": ("LSM connections/s vs bond_style harmonic (plain, 2 ranks, kk 2 threads)",
                       "bench/lsm_throughput.py"),
    "fluid": ("WCSPH pairs/s and particle-steps/s vs pair_style sph/taitwater; cost of each term; scaling",
              "bench/fluid.py"),
    "case": ("SPHERIC test 2 (dam break) to a fixed time, shipped defaults: plain 2 ranks, kk 2 threads; "
             "list counts; the fluid block vs sph/taitwater", "bench/case.py"),
    "coupling": ("cost of the SPH-LSM coupling (reassignment, SPH-LSM terms) as a fraction of a box-drop step",
                 "bench/coupling.py"),
}


def main():
    a, status = registry.parse(__doc__, "benchmark", BENCHES, "names")
    if status is not None:
        return status
    results = registry.results_dir("bench")
    rows, failed = [], 0
    for name in a.names or BENCHES:
        out = results / name
        cmd = [sys.executable, str(ROOT / BENCHES[name][1]), "--out", str(out)] + (["--quick"] if a.quick else [])
        if subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode != 0 or not (out / "bench.json").exists():
            print(f"bench: {name} failed", file=sys.stderr)
            failed += 1
            continue
        rows.append(json.loads((out / "bench.json").read_text()))
    print(f"\n{'bench':<16} {'metric':<30} {'ours':>11} {'peer':>11} {'unit':<15} {'ratio':>6}")
    for r in rows:
        for m in r["metrics"]:
            print(f"{r['bench']:<16} {m['name']:<30} {m['ours']:11.4g} {m['peer']:11.4g} {m['unit']:<15} {m['ratio']:6.2f}")
    print(f"\nbench.json files under {results}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

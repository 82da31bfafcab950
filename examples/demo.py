#!/usr/bin/env python3
"""tools/devenv demo: the main job of SPH-LSM as it stands.

The seed's cantilever (section IV), 0.5 x 0.1 x 0.1 m, P = 10 N, nu = 0.3:
live, both elastic models and both Young's moduli on the coarsest lattice
(4 particles across, quasi-static protocol, about a minute); then the full
table of `tools/devenv validate beam` (all resolutions, both protocols) as
stored in doc/beam.md, with its plots in doc/img/.  Later issues turn this
into the whale scene.
"""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples/beam"))

import beam  # noqa: E402

if __name__ == "__main__":
    print("SPH-LSM demo: the seed's cantilever against Timoshenko beam theory (kappa = 5/6)\n")
    out = Path(os.environ.get("SPHLSM_RESULTS", ROOT / "build/results")) / "demo"
    print(f"live, 4 particles across, quasi-static protocol (plots in {out}):")
    beam.main(["--N", "4", "--E", "1e7", "1e8", "--model", "cell", "paper", "--protocol", "relax", "--plots",
               "--out", str(out)] + sys.argv[1:])
    table = ROOT / "doc/beam.md"
    if table.exists():
        print(f"\nfull table, stored from `tools/devenv validate beam` ({table.relative_to(ROOT)}):\n")
        print(table.read_text())

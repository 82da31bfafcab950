#!/usr/bin/env python3
"""tools/devenv demo: the main job of SPH-LSM as it stands.

For now: the seed's cantilever (section IV) on its coarsest lattice, run to
t = 3 s, its end deflection printed against Timoshenko beam theory.  The beam
issue turns this into the full table, later issues into the whale scene.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "cantilever"))

import cantilever  # noqa: E402

if __name__ == "__main__":
    print("SPH-LSM demo: cantilever of the seed paper, lattice spring model as published "
          "(Eqs. 8-16, lambda = 1), E = 10 MPa, nu = 0.3, P = 10 N")
    sys.argv = [sys.argv[0], "--N", "4", "--E", "1e7"] + sys.argv[1:]
    summary = cantilever.main()
    m = summary["metrics"][0]
    print(f"\nend deflection {1e3 * m['value']:.3f} mm, Timoshenko {1e3 * m['reference']:.3f} mm "
          f"({100 * m['error']:+.1f} %) in {summary['wall_s']:.0f} s; the published model, read literally, "
          "is too stiff: see doc/sphlsm_model.rst")

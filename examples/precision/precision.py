#!/usr/bin/env python3
"""The seed's precision study: the forces of a stiff lattice (E = 0.8 GPa,
L = 1 mm, F ~ E L) in float and in float with compensated summation against
double, and what each mode costs.

    python3 precision.py [--N 12] [--model cell|paper] [--precision float] [--steps 200]
                         [--mode plain|kk] [--out DIR]

Runs in.precision twice in one process: in double (the reference) and in
--precision; the error is max_atoms |f - f_double| / max_atoms |f_double|
(and the median over atoms of |f - f_double| / |f_double|).  The cost is the
time of --steps steps of fix nve (the mode's run only); the summary's wall_s
is that run's.  Writes DIR/summary.json (validation format).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "python"))


def forces_and_time(N, model, precision, steps, mode):
    """Per-atom forces (ID order) of the perturbed block, and the seconds of `steps` steps of fix nve."""
    from sphlsm.run import instance
    lmp = instance(mode, extra=["-var", "N", str(N), "-var", "model", model, "-var", "prec", precision])
    lmp.file(str(HERE / "in.precision"))
    n = lmp.get_natoms()
    f = np.ctypeslib.as_array(lmp.gather("f", 1, 3)).reshape(n, 3).copy()
    lmp.command("fix move all nve")
    t0 = time.perf_counter()
    lmp.command(f"run {steps} pre no post no")
    wall = time.perf_counter() - t0
    lmp.close()
    return f, wall, n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--N", type=int, default=12)
    ap.add_argument("--model", default="cell", choices=["cell", "paper"])
    ap.add_argument("--precision", default="float", choices=["double", "float", "kahan"])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    from sphlsm.run import metric, write_summary
    ref, wall_ref, n = forces_and_time(a.N, a.model, "double", a.steps, a.mode)
    f, wall, _ = forces_and_time(a.N, a.model, a.precision, a.steps, a.mode)
    norm = np.linalg.norm(ref, axis=1)
    diff = np.linalg.norm(f - ref, axis=1)
    err_max = float(diff.max() / norm.max())
    err_median = float(np.median(diff / np.where(norm > 0, norm, np.inf)))
    metrics = [metric("force_error_max", err_max, 0.0, err_max, None),
               metric("force_error_median", err_median, 0.0, err_median, None),
               metric("largest_force_N", float(norm.max()), None, None, None),
               metric("time_ratio_to_double", wall / wall_ref, 1.0, None, None)]
    write_summary(a.out, "precision", [{"particles": n, "steps": a.steps, "wall_s": wall}], metrics, per_step=1,
                      notes=f"{a.model} model, {a.N}^3 lattice, L = 1 mm, E = 0.8 GPa, {a.precision} vs double")
    print(f"{a.precision} ({a.model}, {n} atoms, largest force {norm.max():.3g} N): max error {err_max:.2e}, "
          f"median {err_median:.2e}; {a.steps} steps {wall:.3f} s ({wall / wall_ref:.2f} x double)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

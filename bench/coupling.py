#!/usr/bin/env python3
"""Cost of the SPH-LSM coupling on the 2-D box-drop case (examples/boxdrop):
the reassignment (fix sphlsm/interface) and the SPH-LSM terms, as fractions
of a step.

    python3 coupling.py [--warmup 0.3] [--steps 400] [--reps 5] [--quick] [--out DIR]

The box (rho_s = 500) falls from 1 cm above the water and is run for
--warmup seconds, until it floats in the water with an interface; then, from
that state and in the same process, three variants run --steps LAMMPS steps
each, in turn, --reps times:
  coupled: as the example runs;
  frozen:  fix sphlsm/interface removed, the identities kept as they are (the
           SPH-LSM terms are computed, the reassignment is not);
  none:    every SPH-LSM particle set back to LSM (no SPH-LSM terms: the box
           no longer feels the water; the cost of an uncoupled step);
  extrapolated: as coupled, with the pair's 'interface extrapolate' (the
           SPH-LSM pressures from the fluid's, a second forward comm).
Reassignment = (coupled - frozen) / coupled, SPH-LSM terms = (frozen - none)
/ coupled, extrapolation = (extrapolated - coupled) / coupled (these two first, in
turn, the other three after them), medians of the per-rep times.  Plain on 1 rank and Kokkos-OpenMP
on 2 threads, each in its own process.  Metrics: steps/s coupled (ours)
against uncoupled (peer), and the two fractions.
"""

import json
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve()
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE.parent))

import common  # noqa: E402


def worker(a):
    from lammps import lammps
    lmp = lammps(cmdargs=common.lammps_args(a.kk) + ["-log", "none", "-var", "drive", "1", "-var", "drop", "0.01",
                                                     "-var", "rhos", "500"])
    lmp.file(str(ROOT / "examples/boxdrop/in.boxdrop"))
    lmp.command("thermo 0")
    lmp.command("run 0 post no")
    while lmp.get_thermo("time") < a.warmup:
        lmp.command("run 500 pre no post no")
    nsl = lmp.extract_fix("iface", 0, 1, 3)
    lmp.command("thermo_style custom step time")    # the example's refers to fix iface
    times = {"coupled": [], "frozen": [], "none": [], "coupled_beside_extrapolated": [], "extrapolated": []}
    def v(name):
        return float(lmp.extract_variable(name))
    pair = "pair_style " + lmp.extract_variable("pairstyle")    # in.boxdrop's; the same style keeps its coefficients

    def timed(name):
        lmp.command("run 2 post no")    # setup outside the timing
        t0 = time.perf_counter()
        lmp.command(f"run {a.steps} pre no post no")
        times[name].append(time.perf_counter() - t0)

    for rep in range(a.reps):    # first (the water 'none' lets into the box would blow up the repulsion)
        timed("coupled_beside_extrapolated")
        lmp.command(pair + f" interface extrapolate 0 {-v('g')} 0")
        timed("extrapolated")
        lmp.command(pair)
    for rep in range(a.reps):
        timed("coupled")
        lmp.command("unfix iface")
        timed("frozen")
        lmp.command("set type 4 type 3")
        timed("none")
        lmp.command("fix iface all sphlsm/interface 3 4")
    natoms = lmp.get_natoms()
    lib = lmp.lib
    lmp.close()
    print(json.dumps({"times": times, "natoms": natoms, "n_sphlsm": nsl}))
    common.finalize(lib)


def main():
    ap = common.parser(__doc__)
    ap.add_argument("--warmup", type=float, default=0.3)
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--reps", type=int, default=5)
    a = ap.parse_args()
    if a.quick:
        a.warmup, a.steps, a.reps = 0.1, 50, 1
    if a.worker:
        worker(a)
        return 0
    args = ["--warmup", str(a.warmup), "--steps", str(a.steps), "--reps", str(a.reps)]
    metrics, detail = [], {}
    for label, kk in (("plain", False), ("kk_2threads", True)):
        res = common.run_variant(HERE, args, kk=kk)
        med = {k: statistics.median(v) / a.steps for k, v in res["times"].items()}
        detail[label] = {"s_per_step": med, "natoms": res["natoms"], "n_sphlsm": res["n_sphlsm"],
                         "reassignment_fraction": (med["coupled"] - med["frozen"]) / med["coupled"],
                         "sphlsm_terms_fraction": (med["frozen"] - med["none"]) / med["coupled"],
                         "extrapolation_fraction": (med["extrapolated"] - med["coupled_beside_extrapolated"])
                         / med["coupled_beside_extrapolated"]}
        metrics.append({"name": f"steps_per_s_{label}", "ours": 1 / med["coupled"], "peer": 1 / med["none"],
                        "unit": "steps/s (coupled / uncoupled)"})
        metrics.append({"name": f"reassignment_fraction_{label}", "ours": detail[label]["reassignment_fraction"],
                        "peer": 1.0, "unit": "fraction of a step"})
        metrics.append({"name": f"sphlsm_terms_fraction_{label}", "ours": detail[label]["sphlsm_terms_fraction"],
                        "peer": 1.0, "unit": "fraction of a step"})
        metrics.append({"name": f"extrapolation_fraction_{label}", "ours": detail[label]["extrapolation_fraction"],
                        "peer": 1.0, "unit": "fraction of a step (interface extrapolate over continuity)"})
    result = {"bench": "coupling", "machine": common.machine(),
              "case": f"examples/boxdrop/in.boxdrop, rhos 500, after {a.warmup} s", "steps": a.steps, "reps": a.reps,
              "detail": detail, "metrics": metrics}
    common.write(a.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Time to solution on a real case: SPHERIC test 2 (the 3-D dam break of
examples/dambreak3d, DBC walls) with the shipped defaults, in the plain form
on 2 MPI ranks and the /kk form on 2 OpenMP threads; and, in the same run,
pair_style sph/taitwater on the fluid bench's block (bench/fluid.py).

    python3 case.py [--dp 0.04] [--tend 0.2] [--reps 1] [--block 30] [--quick] [--out DIR]

Each run starts from the case's set-up and runs to --tend simulated seconds
(the water falling, before the impact); the wall time counts the steps only.
Medians of --reps interleaved rounds (plain, /kk, block).  Metrics (ratio =
ours/peer):
  wall_s_per_sim_s_kk_2threads: wall seconds per simulated second of the /kk
    form, peer: the plain form (ratio < 1: the /kk form is faster);
  us_per_particle_step_kk_2threads: microseconds per particle and full
    (symplectic) step, the same peer;
  pairs_listed_per_eval, pairs_in_reach_per_eval: neighbour-list entries and,
    of them, the pairs within 2h, per force evaluation at --tend (compute pair
    sphlsm/fluid), ours = the plain form's, peer = the /kk form's (ratio 1:
    the same lists);
  block_pairs_per_s_plain_2ranks: our pair rate on the fluid block against
    sph/taitwater's, both on 2 ranks (bench/fluid.py's task, --block^3).
Each metric carries the plain form's and the /kk form's own values beside
(plain, kk).
"""

import json
import os
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve()
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(ROOT / "examples" / "dambreak3d"))

import common  # noqa: E402
import fluid  # noqa: E402


def worker(dp, tend, kk, logdir):
    """The dam break to tend: wall s of the steps, full steps, simulated time, particles, the last list counts."""
    from lammps import lammps
    import dambreak3d
    from sphlsm.run import steps_to
    cmds, _ = dambreak3d.commands(dp, os.path.join(logdir, "probes.txt"), 10, "dbc")
    lmp = lammps(cmdargs=common.lammps_args(kk) + ["-log", os.path.join(logdir, "log.lammps")])
    lmp.commands_list(cmds + ["compute np all pair sphlsm/fluid",
                              "thermo_style custom step time f_sph c_rmax c_rmin c_np[1] c_np[2]", "run 0"])
    n0 = lmp.extract_global("ntimestep")
    t0 = time.perf_counter()
    while lmp.get_thermo("time") < tend:
        lmp.command(f"run {steps_to(lmp, tend, 400)} pre no post no")
    wall = time.perf_counter() - t0
    out = {"wall_s": wall, "lammps_steps": lmp.extract_global("ntimestep") - n0, "t_end": lmp.get_thermo("time"),
           "particles": lmp.get_natoms(), "listed": lmp.extract_compute("np", 0, 1)[0],
           "in_reach": lmp.extract_compute("np", 0, 1)[1]}
    me = lmp.extract_setting("world_rank")
    lib = lmp.lib
    lmp.close()
    common.finalize(lib)
    return out if me == 0 else None


def main():
    ap = common.parser(__doc__)
    ap.add_argument("--dp", type=float, default=0.04)
    ap.add_argument("--tend", type=float, default=0.2)
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--block", type=int, default=30, help="the fluid block's particles along an edge")
    ap.add_argument("--steps", type=int, default=50, help="the block's LAMMPS steps")
    a = ap.parse_args()
    if a.worker:
        res = worker(a.dp, a.tend, a.kk, a.logdir)
        if res:
            print(json.dumps(res))
        return 0
    if a.quick:
        a.dp, a.tend, a.reps, a.block, a.steps = 0.1, 0.02, 1, 12, 10
    args = ["--dp", str(a.dp), "--tend", str(a.tend)]
    block_tasks = [["ours", a.block, False, "viscosity laminar 1e-6", "xsph 0.5", a.steps],
                   ["peer", a.block, True, "", "", a.steps]]
    plain, kk, block = [], [], {"ours": [], "peer": []}
    for _ in range(a.reps):    # interleaved: a round's runs see one state of a shared machine
        plain.append(common.run_variant(HERE, args, kk=False, ranks=2))
        kk.append(common.run_variant(HERE, args, kk=True, ranks=1))
        for name, runs in fluid.variant_runs(block_tasks, 1, ranks=2).items():
            block[name].extend(runs)

    def med(runs, key):
        return statistics.median(r[key] for r in runs)

    def per_sim_s(runs):
        return statistics.median(r["wall_s"] / r["t_end"] for r in runs)

    def us_per_particle_step(runs):
        return statistics.median(1e6 * r["wall_s"] / (r["particles"] * r["lammps_steps"] / 2) for r in runs)

    forms = {"plain": plain, "kk": kk}
    metrics = [
        {"name": "wall_s_per_sim_s_kk_2threads", "ours": per_sim_s(kk), "peer": per_sim_s(plain),
         "unit": "wall s / simulated s (peer: plain 2 ranks)", **{f: per_sim_s(r) for f, r in forms.items()}},
        {"name": "us_per_particle_step_kk_2threads", "ours": us_per_particle_step(kk),
         "peer": us_per_particle_step(plain), "unit": "us / (particle full step) (peer: plain 2 ranks)",
         **{f: us_per_particle_step(r) for f, r in forms.items()}},
        {"name": "pairs_listed_per_eval", "ours": med(plain, "listed"), "peer": med(kk, "listed"),
         "unit": "list entries (ours: plain, peer: kk)", **{f: med(r, "listed") for f, r in forms.items()}},
        {"name": "pairs_in_reach_per_eval", "ours": med(plain, "in_reach"), "peer": med(kk, "in_reach"),
         "unit": "pairs within 2h (ours: plain, peer: kk)", **{f: med(r, "in_reach") for f, r in forms.items()}},
        # per LAMMPS step: ours evaluates the forces once (half a symplectic step), the peer once (bench/fluid.py)
        {"name": "block_pairs_per_s_plain_2ranks", "ours": fluid.pairs_within(a.block) / statistics.median(block["ours"]),
         "peer": fluid.pairs_within(a.block) / statistics.median(block["peer"]),
         "unit": "pair interactions/s (peer: sph/taitwater)"},
    ]
    common.write(a.out, {"bench": "case", "machine": common.machine(),
                         "case": f"SPHERIC test 2, dp = {a.dp} m, to {a.tend} s, DBC, shipped defaults",
                         "particles": plain[0]["particles"], "full_steps": plain[0]["lammps_steps"] // 2,
                         "reps": a.reps, "metrics": metrics})
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""WCSPH throughput against LAMMPS' own SPH package (pair_style sph/taitwater
+ fix sph) on the same particles with the same support radius.

    python3 fluid.py [--n 46] [--steps 100] [--reps 3] [--quick] [--out DIR]

A periodic cubic block of n^3 fluid particles (dp = 0.01 m, n = 46: 97 336)
with a small velocity field; support radius 3 dp for both (our h = 1.5 dp,
the peer's h = 3 dp), fixed time step.  Each variant runs in its own process
(one Kokkos configuration per process); medians of --reps runs.  Each rep runs
the plain form and the peer on 2 ranks, then the /kk form on 2 threads, so that
a rep's runs are minutes apart at most; the double runs of both forms (the
goal's metrics) are the two next to the peer's.

Metrics (ratio = ours/peer, higher is better):
  pairs_per_s_plain_2ranks, pairs_per_s_kk_2threads: pair interactions per
    second counted as DualSPHysics does, (pairs within the support) x (force
    evaluations) / wall time; our symplectic step evaluates forces twice
    (two LAMMPS steps), the peer's once per step; ratio_per_rep beside: our
    rate over the peer's in each rep (the spread of a shared machine);
  pairs_per_s_*_float, *_kahan: the same with pair_style sphlsm/fluid
    precision float / kahan (the peer in double);
  particle_steps_per_s_*: particles x full time steps / wall time;
  pairs_per_s_kk_2threads_vs_plain_2ranks: our /kk form on 2 threads against
    our plain form on 2 ranks (peer = ours plain);
  pairs_per_s_plain_1rank_paired: ours (plain, double) and the peer on 1 rank
    each, both at once, one per core, the cores swapped each round
    (bench/paired.py; ours --steps, the peer half as many, so that both run
    about as long), 2 x --reps rounds: the codes' ratio with the machine's
    drift between runs taken out; each round's ratio (ratio_per_round), their
    geometric mean and its standard error beside;
  cost_*: our plain 1-rank rate (steps/s) with a term on against off, both runs at once, one per core,
    the cores swapped each round (bench/paired.py), medians of 2 x --reps rounds; the geometric mean of
    the rounds' ratios and its standard error beside;
  scaling_slope: d log(time per step) / d log(particles), 10 k to 1 M (quick: 10 k to 30 k),
    plotted log-log in DIR/fluid_scaling.png;
  mpi_efficiency_1to2_ranks: t(1 rank) / (2 t(2 ranks)), ours (plain, double)
    against the peer's; thread_efficiency_kk_1to2_threads: the same for our
    /kk form from 1 to 2 OpenMP threads, against the ideal 1.
"""

import json
import os
import statistics
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve()
sys.path.insert(0, str(HERE.parent))

import common  # noqa: E402
import paired  # noqa: E402
from fluid_block import C0, DP, RHO0, block, loop_time  # noqa: E402,F401


def worker(tasks, reps, kk, logdir):
    """tasks: list of [name, n, peer, pair_args, integ_args, steps]"""
    from lammps import lammps
    args = common.lammps_args(kk)
    out = {t[0]: [] for t in tasks}
    for rep in range(reps):
        for name, n, peer, pair_args, integ_args, steps in tasks:
            log = os.path.join(logdir, f"{name}{rep}.log")
            lmp = lammps(cmdargs=args + ["-log", log])
            lmp.commands_list(block(n, peer, pair_args, integ_args) + ["thermo 0", "run 0", f"run {steps}"])
            me = lmp.extract_setting("world_rank")
            lib = lmp.lib
            lmp.close()
            if me == 0:
                out[name].append(loop_time(log))
    common.finalize(lib)
    return out


def variant_runs(tasks, reps, kk=False, ranks=1, threads=2):
    """Time per step of each task: a list, one per rep."""
    res = common.run_variant(HERE, [json.dumps(tasks), "--reps", str(reps)], kk, ranks, threads)
    return {name: [t / s for t, s in runs] for name, runs in res.items()}


def variant(tasks, reps, kk=False, ranks=1, threads=2):
    """Median time per step of each task."""
    return {name: statistics.median(runs) for name, runs in variant_runs(tasks, reps, kk, ranks, threads).items()}


def interleaved(groups, reps):
    """Groups of tasks (tasks, kk, ranks; names distinct over all groups) run once a rep each, in turn, a
    process each: a rep's runs are minutes apart at most, so that ratios within a rep see one state of a
    shared machine.  Returns each task's times per step, one per rep."""
    out = {}
    for _ in range(reps):
        for tasks, kk, ranks in groups:
            for name, runs in variant_runs(tasks, 1, kk, ranks).items():
                out.setdefault(name, []).extend(runs)
    return out


def rep_ratios(ours, peer):
    """Our rate over the peer's in each rep (times per step: peer / ours), in rep order."""
    return [p / o for o, p in zip(ours, peer)]


def pairs_within(n, cut=3 * DP):
    """Pairs of the periodic lattice closer than the support radius (exact)."""
    k = int(cut / DP)
    offsets = [(i, j, l) for i in range(-k, k + 1) for j in range(-k, k + 1) for l in range(-k, k + 1)
               if 0 < (i * i + j * j + l * l) * DP * DP < cut * cut]
    return n ** 3 * len(offsets) // 2


def plot_scaling(sc, path):
    """Time per LAMMPS step against particles, log-log, with the fitted slope and the line of slope 1."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n, t = np.array(sc["particles"], float), np.array(sc["s_per_step"])
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    ax.loglog(n, t, "o-", label=f"pair sphlsm/fluid, plain, 1 rank (slope {sc['slope']:.2f})")
    ax.loglog(n, t[0] * n / n[0], "k--", lw=0.8, label="slope 1")
    ax.set_xlabel("particles")
    ax.set_ylabel("time per LAMMPS step (s)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = common.parser(__doc__, worker_value=True)
    ap.add_argument("--n", type=int, default=46)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--reps", type=int, default=3)
    a = ap.parse_args()
    if a.worker:
        res = worker(json.loads(a.worker), a.reps, a.kk, a.logdir)
        if any(res.values()):
            print(json.dumps(res))
        return 0
    if a.quick:
        a.n, a.steps, a.reps = 16, 20, 1
    n, steps = a.n, a.steps
    ours = [[f"ours{p}", n, False, f"viscosity laminar 1e-6{' precision ' + p[1:] if p else ''}", "xsph 0.5", steps]
            for p in ("", "_float", "_kahan")]
    # the plain form and the peer on 2 ranks, then the /kk form on 2 threads, in turn each rep; the goal's
    # runs (double, plain and /kk) are the ones next to the peer's, so that a rep's ratios compare runs
    # seconds apart: float, kahan, double, peer; then double, float, kahan with /kk
    main_tasks = ours[1:] + [ours[0], ["peer", n, True, "", "", steps]]
    ours_kk = [[name + "_kk"] + rest for name, *rest in ours]
    runs = interleaved([(main_tasks, False, 2), (ours_kk, True, 1)], a.reps)
    mpi = {name: statistics.median(runs[name]) for name, *_ in main_tasks}
    kk = {name: statistics.median(runs[name + "_kk"]) for name, *_ in ours}
    npairs, natoms = pairs_within(n), n ** 3
    metrics = []
    # per LAMMPS step: ours evaluates forces once (half a symplectic step), the peer once (a full step);
    # the goal's metrics are the double ones, the float and compensated-float pair loops (precision) beside them.
    # ratio: of the medians over the reps; ratio_per_rep: ours over the peer's run of the same rep
    for prec in ("", "_float", "_kahan"):
        for label, res, suffix in (("plain_2ranks", mpi, ""), ("kk_2threads", kk, "_kk")):
            metrics.append({"name": f"pairs_per_s_{label}{prec}", "ours": npairs / res["ours" + prec],
                            "peer": npairs / mpi["peer"], "unit": "pair interactions/s",
                            "ratio_per_rep": rep_ratios(runs["ours" + prec + suffix], runs["peer"])})
            if not prec:
                metrics.append({"name": f"particle_steps_per_s_{label}", "ours": natoms / (2 * res["ours"]),
                                "peer": natoms / mpi["peer"], "unit": "particle-steps/s"})
    # our two forms against each other: /kk on 2 OpenMP threads against plain on 2 MPI ranks (the same pairs)
    metrics.append({"name": "pairs_per_s_kk_2threads_vs_plain_2ranks", "ours": npairs / kk["ours"],
                    "peer": npairs / mpi["ours"], "unit": "pair interactions/s (peer: our plain form)"})
    plugin = os.environ.get("LAMMPS_PLUGIN_PATH", str(HERE.parents[1] / "build" / "plugin"))
    nrounds = 2 if a.quick else 2 * a.reps

    # ours and the peer at the same time, one per core (1 rank each): both see the same state of the machine
    psteps = (steps, max(1, steps // 2))
    t_ours, t_peer = paired.rounds([(plugin, ours[0][3], ours[0][4]), (None, "", "")], nrounds, n, psteps,
                                   timer="Loop")
    s_ours, s_peer = [t / psteps[0] for t in t_ours], [t / psteps[1] for t in t_peer]
    per_round = [p / o for o, p in zip(s_ours, s_peer)]
    gm, se, _ = paired.summary(per_round)
    metrics.append({"name": "pairs_per_s_plain_1rank_paired", "ours": npairs / statistics.median(s_ours),
                    "peer": npairs / statistics.median(s_peer), "unit": "pair interactions/s (1 rank each, at once)",
                    "paired_rounds": nrounds, "ratio_per_round": per_round, "paired_geometric_mean": gm,
                    "paired_standard_error_of_log": se})

    # parallel efficiency, the same block: speed-up from one rank to two (ours and the peer's), and of the /kk
    # form from one OpenMP thread to two (against the ideal 1)
    one = variant([ours[0], main_tasks[-1]], a.reps)
    kk1 = variant([ours[0]], a.reps, kk=True, threads=1)
    metrics.append({"name": "mpi_efficiency_1to2_ranks", "ours": one["ours"] / (2 * mpi["ours"]),
                    "peer": one["peer"] / (2 * mpi["peer"]), "unit": "t(1 rank) / (2 t(2 ranks))"})
    metrics.append({"name": "thread_efficiency_kk_1to2_threads", "ours": kk1["ours"] / (2 * kk["ours"]), "peer": 1.0,
                    "unit": "t(1 thread) / (2 t(2 threads)); peer: the ideal 1"})

    # cost of the optional terms: plain, 1 rank, loop time with the term on against off, measured in pairs
    # (both at once, one per core, swapped each round: bench/paired.py), so that both see the same load
    nc = max(12, n // 2)
    base = (plugin, "viscosity none", "xsph 0")
    terms = {"laminar": (plugin, "viscosity laminar 1e-6", "xsph 0"),
             "artificial": (plugin, "viscosity artificial 0.01", "xsph 0"),
             "delta": (plugin, "viscosity none delta 0.1", "xsph 0"),
             "xsph": (plugin, "viscosity none", "xsph 0.5"),
             "cubic": (plugin, "viscosity none kernel cubic", "xsph 0"),
             # no walls in the block: what the fluid pays for the fluid-wall test of every pair
             "repulsion": (plugin, "viscosity none repulsion 30 0.01", "xsph 0")}
    for term, spec in terms.items():
        t_off, t_on = paired.rounds([base, spec], nrounds, nc, steps, timer="Loop")
        gm, se, _ = paired.summary([off / on for off, on in zip(t_off, t_on)])
        metrics.append({"name": f"cost_{term}", "ours": steps / statistics.median(t_on),
                        "peer": steps / statistics.median(t_off), "unit": "steps/s (term on / off, paired)",
                        "paired_rounds": nrounds, "paired_geometric_mean": gm, "paired_standard_error_of_log": se})

    # scaling with particle count
    sizes = [22, 31] if a.quick else [22, 31, 46, 67, 100]
    scale = variant([[f"n{m}", m, False, "viscosity laminar 1e-6", "xsph 0.5", max(5, steps // 5)] for m in sizes], 1)
    x = np.log([m ** 3 for m in sizes])
    y = np.log([scale[f"n{m}"] for m in sizes])
    slope = float(np.polyfit(x, y, 1)[0])
    result = {"bench": "fluid", "machine": common.machine(),
              "block": f"{n}^3 = {natoms} particles, {npairs} pairs within 3 dp", "steps": steps, "reps": a.reps,
              "metrics": metrics,
              "scaling": {"particles": [m ** 3 for m in sizes], "s_per_step": [scale[f"n{m}"] for m in sizes],
                          "slope": slope}}
    metrics.append({"name": "scaling_slope", "ours": slope, "peer": 1.0, "unit": "d log t / d log N"})
    common.write(a.out, result)
    if a.out:
        plot_scaling(result["scaling"], Path(a.out) / "fluid_scaling.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())

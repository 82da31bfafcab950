#!/usr/bin/env python3
"""Two builds of the plugin against each other, measured in pairs: the fluid
bench's block (bench/fluid.py) run by both at the same time, one per core,
the cores swapped each round, so that both see the same load of a shared,
noisy machine (back to back, the same build's pair time varied by 40 % here).

    tools/devenv run -- python3 bench/paired.py DIR_OLD DIR_NEW [--rounds 16]
        [--steps 30] [--n 46] [--kk] [--pair-args "viscosity laminar 1e-6"]
        [--integ-args "xsph 0.5"] [--timer Pair|Loop] [--out DIR]

DIR_OLD and DIR_NEW hold a sphlsmplugin.so each (e.g. a copy of build/plugin
saved before a change).  Each run is a process of its own on one core
(plain form on 1 rank, or with --kk the /kk form on 1 OpenMP thread); what is
compared is the Pair time of the run's log (--timer Loop: the whole run's).  Prints new / old for every round
and their geometric mean with its standard error and the median; with --out
writes DIR/paired.json.  Needs two cores.
"""

import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve()
sys.path.insert(0, str(HERE.parent))

import common  # noqa: E402
import fluid_block  # noqa: E402


def worker(n, steps, kk, pair_args, integ_args, log, peer=False):
    from lammps import lammps
    lmp = lammps(cmdargs=common.lammps_args(kk) + ["-log", log])
    lmp.commands_list(fluid_block.block(n, peer, pair_args, integ_args) + ["thermo 0", "run 0", f"run {steps}"])
    lib = lmp.lib
    lmp.close()
    common.finalize(lib)


def log_time(log, timer="Pair"):
    """The Pair time (timer "Pair") or the loop time ("Loop") of a run's log."""
    if timer == "Loop":
        return fluid_block.loop_time(log)[0]
    return float(re.findall(r"^Pair\s*\|\s*([\d.eE+-]+)", Path(log).read_text(), re.M)[-1])


def start(spec, core, n, steps, kk, log):
    """spec: (plugin folder, pair_style arguments, fix sphlsm/integrate arguments); a plugin folder None runs
    the peer (pair_style sph/taitwater + fix sph, plain form) instead."""
    plugin_dir, pair_args, integ_args = spec
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false")
    if plugin_dir is not None:
        env["LAMMPS_PLUGIN_PATH"] = str(Path(plugin_dir).resolve())
    cmd = ["taskset", "-c", str(core), sys.executable, str(HERE), "--worker", log, "--n", str(n), "--steps",
           str(steps), "--pair-args", pair_args, "--integ-args", integ_args]
    cmd += ["--peer"] if plugin_dir is None else (["--kk"] if kk else [])
    return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


class TooFewCores(RuntimeError):
    """rounds() on a machine with fewer than two cores."""


def rounds(specs, nrounds, n, steps, kk=False, timer="Pair", report=None):
    """Run two specs (plugin folder, pair_style arguments, fix sphlsm/integrate arguments; start()) at the
    same time, one per core, nrounds times, the cores swapped each round; returns their times ([first],
    [second]).  steps: one number for both, or one for each spec."""
    if (os.cpu_count() or 1) < 2:
        raise TooFewCores("paired runs need two cores")
    times = ([], [])
    nsteps = steps if isinstance(steps, (list, tuple)) else (steps, steps)
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(nrounds):
            cores = (0, 1) if k % 2 == 0 else (1, 0)
            logs = [os.path.join(tmp, f"{w}{k}.log") for w in ("a", "b")]
            procs = [start(sp, c, n, ns, kk, log) for sp, c, ns, log in zip(specs, cores, nsteps, logs)]
            for p in procs:
                err = p.communicate()[1]
                if p.returncode != 0:
                    raise RuntimeError(f"a paired run failed:\n{err[-2000:]}")
            for w in (0, 1):
                times[w].append(log_time(logs[w], timer))
            if report:
                report(k, cores, times[0][-1], times[1][-1])
    return times


def summary(ratios):
    """Geometric mean of ratios, the standard error of their log, their median."""
    logs = [math.log(r) for r in ratios]
    se = statistics.stdev(logs) / math.sqrt(len(logs)) if len(logs) > 1 else float("nan")
    return math.exp(statistics.fmean(logs)), se, statistics.median(ratios)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old", nargs="?")
    ap.add_argument("new", nargs="?")
    ap.add_argument("--rounds", type=int, default=16)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--n", type=int, default=46)
    ap.add_argument("--kk", action="store_true")
    ap.add_argument("--pair-args", default="viscosity laminar 1e-6")
    ap.add_argument("--integ-args", default="xsph 0.5")
    ap.add_argument("--timer", choices=["Pair", "Loop"], default="Pair",
                    help="the log's time compared: the pair style's (Pair) or the whole run's (Loop)")
    ap.add_argument("--out")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    ap.add_argument("--peer", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        worker(a.n, a.steps, a.kk, a.pair_args, a.integ_args, a.worker, a.peer)
        return 0
    if not a.old or not a.new:
        ap.error("give the two plugin folders, DIR_OLD DIR_NEW")
    for d in (a.old, a.new):
        if not (Path(d) / "sphlsmplugin.so").exists():
            ap.error(f"no sphlsmplugin.so in {d}")

    def report(k, cores, t_old, t_new):
        print(f"round {k + 1}: old {t_old:.3f} s (core {cores[0]}), new {t_new:.3f} s (core {cores[1]}), "
              f"new / old {t_new / t_old:.3f}", flush=True)

    try:
        told, tnew = rounds([(a.old, a.pair_args, a.integ_args), (a.new, a.pair_args, a.integ_args)], a.rounds,
                            a.n, a.steps, a.kk, timer=a.timer, report=report)
    except TooFewCores as e:
        ap.error(str(e))
    ratios = [b / o for o, b in zip(told, tnew)]
    gm, se, med = summary(ratios)
    result = {"bench": "paired", "machine": common.machine(), "old": str(a.old), "new": str(a.new),
              "form": "kk, 1 thread" if a.kk else "plain, 1 rank", "block": f"{a.n}^3", "steps": a.steps,
              "pair_args": a.pair_args, "integ_args": a.integ_args, "timer": a.timer,
              "time_s": {"old": told, "new": tnew},
              "new_over_old": ratios, "geometric_mean": gm, "standard_error_of_log": se, "median": med}
    print(f"new / old over {len(ratios)} rounds: geometric mean {gm:.3f} (standard error of the log {se:.3f}), "
          f"median {med:.3f}")
    if a.out:
        Path(a.out).mkdir(parents=True, exist_ok=True)
        (Path(a.out) / "paired.json").write_text(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

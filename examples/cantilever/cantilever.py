#!/usr/bin/env python3
"""Cantilever of the SPH-LSM paper (section IV) against Timoshenko beam theory.

    python3 cantilever.py [--N 4 6 ...] [--E 1e7 ...] [--tend 3] [--out DIR] [--mode plain|kk]

Runs in.cantilever to t = tend, reports the end deflection (mean over the
last 0.5 s) and writes DIR/summary.json in the validation format.
"""

import argparse
import json
import math
import os
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def timoshenko(P=10.0, E=1.0e7, nu=0.3, length=0.5, h=0.1, kappa=5.0 / 6.0):
    """End deflection of a cantilever with an end load: bending + shear."""
    inertia = h ** 4 / 12.0
    G = E / (2.0 * (1.0 + nu))
    return P * length ** 3 / (3.0 * E * inertia) + P * length / (kappa * G * h * h)


def run_beam(N, E, nu=0.3, P=10.0, tend=3.0, mode="plain", chunk=2000):
    from lammps import lammps
    args = ["-nocite", "-log", "none", "-screen", "none", "-var", "N", str(N), "-var", "E", str(E),
            "-var", "nu", str(nu), "-var", "P", str(P)]
    if mode == "kk":
        args += ["-k", "on", "t", str(os.environ.get("OMP_NUM_THREADS", "2")), "-sf", "kk"]
    lmp = lammps(cmdargs=args)
    lmp.file(str(HERE / "in.cantilever"))
    t0 = time.perf_counter()
    steps, samples = 0, []
    lmp.command("run 0")
    while lmp.get_thermo("time") < tend:
        lmp.command(f"run {chunk} pre no post no")
        steps += chunk
        t = lmp.get_thermo("time")
        if t >= tend - 0.5:
            samples.append(lmp.extract_variable("defl"))
    wall = time.perf_counter() - t0
    natoms = lmp.get_natoms()
    dt = lmp.extract_global("dt")
    lmp.close()
    return {"N": N, "E": E, "tip": sum(samples) / len(samples), "steps": steps, "wall_s": wall,
            "particles": natoms, "dt": dt}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--N", type=int, nargs="+", default=[4])
    ap.add_argument("--E", type=float, nargs="+", default=[1.0e7])
    ap.add_argument("--tend", type=float, default=3.0)
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--out", default=None, help="folder for summary.json")
    a = ap.parse_args()

    metrics, rows, particles, steps, wall = [], [], 0, 0, 0.0
    for E in a.E:
        ref = timoshenko(E=E)
        for N in a.N:
            r = run_beam(N, E, tend=a.tend, mode=a.mode)
            err = r["tip"] / ref - 1.0
            rows.append((E, N, r, ref, err))
            particles = max(particles, r["particles"])
            steps += r["steps"]
            wall += r["wall_s"]
            # The seed's model, read literally, is known to be far too stiff (issue #3):
            # the tolerance states the paper's claim ("good agreement"), not what passes.
            metrics.append({"name": f"tip_deflection_E{E:.0e}_N{N}", "value": r["tip"], "reference": ref,
                            "error": err, "tolerance": 0.10, "pass": abs(err) <= 0.10})
    print(f"{'E (Pa)':>9} {'N':>3} {'particles':>9} {'steps':>8} {'tip (mm)':>9} {'Timoshenko':>10} {'error':>8} {'wall (s)':>8}")
    for E, N, r, ref, err in rows:
        print(f"{E:9.2e} {N:3d} {r['particles']:9d} {r['steps']:8d} {1e3 * r['tip']:9.4f} {1e3 * ref:10.4f} "
              f"{100 * err:7.1f}% {r['wall_s']:8.1f}")
    summary = {"case": "cantilever", "particles": particles, "steps": steps, "wall_s": wall, "metrics": metrics,
               "notes": "seed model read literally (Eqs. 8-16, lambda = 1); Timoshenko with kappa = 5/6"}
    if a.out:
        Path(a.out).mkdir(parents=True, exist_ok=True)
        (Path(a.out) / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


if __name__ == "__main__":
    main()

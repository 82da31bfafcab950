#!/usr/bin/env python3
"""Poiseuille flow between two plates (2-D, periodic in x, body force F),
against the series solution of the start-up flow (Morris et al. 1997):

  u(y, t) = F/(2 nu) y (L - y)
            - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L) exp(-(2n+1)^2 pi^2 nu t / L^2)

    python3 poiseuille.py [--n 10 20 40] [--tend 1.0] [--walls dbc|mdbc] [--mode plain|kk] [--out DIR]

L = 1e-3 m, nu = 1e-6 m^2/s, F = 2e-4 m/s^2 (u_max = F L^2 / (8 nu) = 2.5e-5 m/s),
n particles across, plates of boundary particles, laminar viscosity (it is
what the case checks), no XSPH.  The boundary particles sit on the plates
and beyond (DualSPHysics' convention: the wall is the first boundary layer),
the fluid particles at y = dp, 2 dp, ..., L - dp.  Metrics: L2 error of the velocity profile
at t = 0.05 s and 0.2 s (start-up) and at tend (steady), relative to the
profile's norm; tolerance 3 % at n >= 80 across (the fluid issue's bar at the
finest level, 80), 10 % coarser.  Measured: the error converges slowly (5.7,
3.8, 2.9 % at 20, 40, 80 across, steady); the velocity is too high, most near
the plates, as if the no-slip wall sat about dp/2 behind the first boundary
layer (DBC and laminar viscosity).  --walls mdbc: the plates' densities from
ghost nodes mirrored across y = dp/2 and L - dp/2, halfway to the fluid
(pair_style sphlsm/fluid boundary mdbc); their velocity stays zero.
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm import fluid  # noqa: E402
from sphlsm.run import instance, metric, write_summary  # noqa: E402

L, NU, F, RHO0 = 1.0e-3, 1.0e-6, 2.0e-4, 1000.0
UMAX = F * L * L / (8 * NU)


def series(y, t, terms=200):
    u = F / (2 * NU) * y * (L - y)
    for n in range(terms):
        k = 2 * n + 1
        u -= 4 * F * L * L / (NU * math.pi ** 3 * k ** 3) * np.sin(k * math.pi * y / L) * math.exp(-k * k * math.pi ** 2 * NU * t / (L * L))
    return u


def commands(n, precision="double", walls="dbc"):
    dp = L / n
    h = fluid.smoothing_length(dp, 2)
    layers = int(-(-2 * h // dp))
    c0 = 100 * UMAX
    length = 10 * dp
    cmds = [
        "units si", "dimension 2", "boundary p f p", "atom_style atomic", "atom_modify map array",
        # boundary particles sit on the plates (y = 0, L) and beyond, where DBC puts
        # the no-slip wall; fluid particles at y = dp ... L - dp
        f"lattice sq {dp} origin 0.5 0.0 0.0",
        f"region box block 0 {length} {-(layers + 0.5) * dp} {L + (layers + 0.5) * dp} -0.5 0.5 units box",
        "create_box 2 box",
        f"region water block 0 {length} {0.5 * dp} {L - 0.5 * dp} -0.5 0.5 units box", "create_atoms 1 region water",
        f"region plates block INF INF {0.5 * dp} {L - 0.5 * dp} INF INF side out units box",
        "create_atoms 2 region plates",
        f"mass * {RHO0 * dp * dp}", "fix rho all property/atom d_rho ghost yes", f"set group all d_rho {RHO0}",
        f"pair_style sphlsm/fluid {h!r} viscosity laminar {NU} precision {precision} boundary {walls}",
        f"pair_coeff 1 1 {RHO0} {c0}", f"pair_coeff 2 2 {RHO0} {c0} boundary",
        "comm_modify vel yes", f"neighbor {0.1 * h} bin", "group water type 1",
        f"fix body water gravity {F} vector 1 0 0", "fix sph all sphlsm/integrate xsph 0",
        "fix 2d all enforce2d", "thermo 500", "group plates type 2"]
    if walls == "mdbc":
        cmds += fluid.box_normals("plates", [None, (0.5 * dp, L - 0.5 * dp), None])
    # the same IDs on any number of ranks, once the pair style sets the ghosts' reach (before it: a warning)
    return cmds + ["reset_atoms id sort yes", "run 0"], h


def run(n, tend=1.0, mode="plain", times=(0.05, 0.2), precision="double", walls="dbc"):
    lmp = instance(mode)
    cmds, h = commands(n, precision, walls)
    lmp.commands_list(cmds)
    checkpoints = sorted(set(list(times) + [tend]))
    errors, steps, t0 = {}, 0, time.perf_counter()
    for tc in checkpoints:
        while lmp.get_thermo("time") < tc:
            dt = lmp.extract_global("dt")
            nrun = max(2, 2 * int(min(200, (tc - lmp.get_thermo("time")) / dt / 2 + 1)))
            lmp.command(f"run {nrun} pre {'no' if steps else 'yes'} post no")
            steps += nrun
        t = lmp.get_thermo("time")
        natoms = lmp.get_natoms()
        x = np.ctypeslib.as_array(lmp.gather("x", 1, 3)).reshape(natoms, 3)
        v = np.ctypeslib.as_array(lmp.gather("v", 1, 3)).reshape(natoms, 3)
        typ = np.ctypeslib.as_array(lmp.gather("type", 0, 1)).reshape(natoms)
        w = typ == 1
        ua = series(x[w, 1], t)
        errors[tc] = float(np.sqrt(np.mean((v[w, 0] - ua) ** 2) / np.mean(ua ** 2)))
    wall = time.perf_counter() - t0
    t_reached = lmp.get_thermo("time")
    lmp.close()
    return {"n": n, "errors": errors, "steps": steps, "wall_s": wall, "tend": t_reached, "particles": natoms, "h": h}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[20, 40])
    ap.add_argument("--tend", type=float, default=1.0)
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--precision", default="double", choices=["double", "float", "kahan"],
                    help="pair_style sphlsm/fluid precision: the pair loop's arithmetic")
    ap.add_argument("--walls", default="dbc", choices=["dbc", "mdbc"])
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    runs, metrics = [], []
    for n in a.n:
        r = run(n, a.tend, a.mode, precision=a.precision, walls=a.walls)
        runs.append(r)
        for t, e in r["errors"].items():
            tol = 0.03 if n >= 80 else 0.10
            metrics.append(metric(f"velocity_l2_n{n}_t{t:g}", e, 0.0, e, tol))
        print(f"n = {n:3d} across: " + ", ".join(f"L2 {100 * e:.2f} % at t = {t:g} s" for t, e in r["errors"].items())
              + f"; {r['particles']} particles, {r['steps'] // 2} full steps, {r['wall_s']:.1f} s", flush=True)
    return write_summary(a.out, "poiseuille", runs, metrics,
                         "tolerance 3 % at n >= 80 across, 10 % coarser; steps are LAMMPS half steps")


if __name__ == "__main__":
    main()

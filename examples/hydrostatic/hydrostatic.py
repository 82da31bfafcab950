#!/usr/bin/env python3
"""Hydrostatic tank: water 0.55 m deep at rest under gravity, walls and floor
of DualSPHysics-style boundary particles, periodic along y (3-D) or 2-D.

    python3 hydrostatic.py [--dp 0.05 ...] [--dim 3] [--tend 2] [--walls dbc|mdbc] [--ddt molteni|fourtakas] [--mode plain|kk] [--out DIR]

Starts in hydrostatic equilibrium and runs to tend.  Metrics: the relative
L2 error of the pressure p = B((rho/rho0)^7 - 1) of the fluid particles more
than 2h below the surface and 2h away from the walls and the floor against
rho0 g (H - z),
averaged over the last quarter of the run (tolerance 2 %), and the drift of
the free surface (the mean height of the top layer) in particle spacings
(tolerance 0.5 dp).  Reported beside them: the pressure of the lowest fluid
layer against rho0 g (H - z) and how far that layer has risen off the floor
(the gap a wall's overpressure opens, in spacings), and the wall particles'
pressure at the floor's first layer against the hydrostatic one there.
--walls mdbc: the walls take their densities from ghost nodes (pair_style
sphlsm/fluid boundary mdbc) instead of DualSPHysics' dynamic boundaries.
--ddt fourtakas: delta-SPH with Fourtakas et al.'s hydrostatic correction
(pair_style ... hydrostatic gx gy gz) instead of Molteni's plain term.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm import fluid  # noqa: E402
from sphlsm.run import instance, metric, steps_to, write_summary  # noqa: E402

DEPTH, WIDTH, HEIGHT, G, RHO0 = 0.55, 1.0, 0.7, 9.81, 1000.0


def run(dp, dim=3, tend=2.0, mode="plain", walls="dbc", ddt="molteni"):
    down = "0 0 -1" if dim == 3 else "0 -1 0"
    gvec = " ".join(repr(G * float(c)) for c in down.split())
    diffusion = "delta 0.1" + (f" hydrostatic {gvec}" if ddt == "fourtakas" else "")
    cmds, info = fluid.tank(WIDTH, DEPTH, HEIGHT, dp, dim=dim, g=G, viscosity="laminar 1e-6", pair_args=diffusion,
                            walls=walls)
    cmds += [f"fix gravity water gravity {G} vector {down}", "fix sph all sphlsm/integrate",
             "thermo_style custom step time f_sph f_sph[2] f_sph[3]", "thermo 200", "run 0"]
    lmp = instance(mode)
    lmp.commands_list(cmds)
    zc = 2 if dim == 3 else 1
    h = info["h"]

    def sample():
        n = lmp.get_natoms()
        x = np.ctypeslib.as_array(lmp.gather("x", 1, 3)).reshape(n, 3)
        t = np.ctypeslib.as_array(lmp.gather("type", 0, 1)).reshape(n)
        rho = np.ctypeslib.as_array(lmp.gather("d_rho", 1, 1)).reshape(n)
        return x, rho, t

    def fluid_only():
        x, rho, t = sample()
        return x[t == 1], rho[t == 1]

    x0, _ = fluid_only()
    top = x0[:, zc] > DEPTH - dp
    bottom = x0[:, zc] < dp
    surface0 = x0[top, zc].mean()
    t0 = time.perf_counter()
    steps, profiles = 0, []
    while lmp.get_thermo("time") < tend:
        n = steps_to(lmp, tend, 100)
        lmp.command(f"run {n} pre {'no' if steps else 'yes'} post no")
        steps += n
        if lmp.get_thermo("time") >= 0.75 * tend:
            profiles.append(sample())
    wall = time.perf_counter() - t0
    x, _ = fluid_only()
    drift = (x[top, zc].mean() - surface0) / dp
    gap = (x[bottom, zc].mean() - 0.5 * dp) / dp
    natoms, t_reached = lmp.get_natoms(), lmp.get_thermo("time")
    lmp.close()

    B = info["c0"] ** 2 * RHO0 / 7.0
    errs, floor_err, wall_err = [], [], []
    for xa, rhoa, ta in profiles:
        x, rho = xa[ta == 1], rhoa[ta == 1]
        low = bottom & (x[:, 0] > 2 * h) & (x[:, 0] < WIDTH - 2 * h)
        p_low = B * ((rho[low] / RHO0) ** 7 - 1)
        floor_err.append(p_low.mean() / (RHO0 * G * (DEPTH - x[low, zc])).mean() - 1)
        first = (ta == 2) & (np.abs(xa[:, zc] + 0.5 * dp) < 0.25 * dp) & (xa[:, 0] > 2 * h) & (xa[:, 0] < WIDTH - 2 * h)
        p_wall = B * ((rhoa[first] / RHO0) ** 7 - 1)
        wall_err.append(p_wall.mean() / (RHO0 * G * (DEPTH + 0.5 * dp)) - 1)
        inner = (x[:, zc] < DEPTH - 2 * h) & (x[:, zc] > 2 * h) & (x[:, 0] > 2 * h) & (x[:, 0] < WIDTH - 2 * h)
        p = B * ((rho[inner] / RHO0) ** 7 - 1)
        pref = RHO0 * G * (DEPTH - x[inner, zc])
        errs.append(np.sqrt(np.sum((p - pref) ** 2) / np.sum(pref ** 2)))
    return {"dp": dp, "dim": dim, "walls": walls, "ddt": ddt, "pressure_l2": float(np.mean(errs)), "surface_drift_dp": float(drift),
            "floor_layer_pressure_err": float(np.mean(floor_err)), "floor_gap_dp": float(gap),
            "wall_pressure_err": float(np.mean(wall_err)),
            "particles": natoms, "steps": steps, "wall_s": wall, "tend": t_reached, "h": h, "c0": info["c0"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dp", type=float, nargs="+", default=[0.05])
    ap.add_argument("--dim", type=int, default=3, choices=[2, 3])
    ap.add_argument("--tend", type=float, default=2.0)
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--walls", default="dbc", choices=["dbc", "mdbc"])
    ap.add_argument("--ddt", default="molteni", choices=["molteni", "fourtakas"])
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    metrics, runs = [], []
    for dp in a.dp:
        r = run(dp, dim=a.dim, tend=a.tend, mode=a.mode, walls=a.walls, ddt=a.ddt)
        runs.append(r)
        tag = f"dp{dp:g}"
        metrics.append(metric(f"pressure_l2_{tag}", r["pressure_l2"], 0.0, r["pressure_l2"], 0.02))
        metrics.append(metric(f"surface_drift_{tag}", r["surface_drift_dp"], 0.0, r["surface_drift_dp"], 0.5))
        for name in ("floor_layer_pressure_err", "wall_pressure_err", "floor_gap_dp"):    # reported, not gated
            metrics.append(metric(f"{name}_{tag}", r[name], 0.0, r[name], None))
        print(f"dp {dp:g} ({a.dim}-D, h {r['h']:.4g}, c0 {r['c0']:.3g}): pressure L2 error {100 * r['pressure_l2']:.2f} %, "
              f"surface drift {r['surface_drift_dp']:+.3f} dp, {r['particles']} particles, {r['steps'] // 2} full steps, "
              f"{r['wall_s']:.1f} s; {a.walls}, {a.ddt}: lowest layer's pressure {100 * r['floor_layer_pressure_err']:+.2f} %, "
              f"{r['floor_gap_dp']:+.3f} dp off the floor, wall's first layer {100 * r['wall_pressure_err']:+.2f} %",
              flush=True)
    return write_summary(a.out, "hydrostatic", runs, metrics,
                         "errors are fractions (pressure) and particle spacings (surface); steps are LAMMPS half steps")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""2-D dam break on a dry floor against Martin & Moyce (1952).

    python3 dambreak2d.py [--n 20 40] [--mode plain|kk] [--out DIR] [--plots] [--long T]

A water column a = 0.1 m wide and 2a high against the left wall of a tank
5a long collapses under gravity.  The front position Z = x/a (x measured
from the wall to the foremost particle's edge, particles within 2 dp of the
floor) is compared with the measured (T, Z), T = t sqrt(2 g / a).  n
particles across the column (dp = a/n); artificial viscosity alpha = 0.01
and delta-SPH 0.1 (DualSPHysics' usual dam-break choice), XSPH 0.5, Wendland
kernel, c0 = 10 sqrt(2 g a) (--mach 0.1).  Tolerance per point: 10 % (stated a priori;
the experiment's gate release delays the early front, SPH usually leads).

--long T goes on to time T (the tank's top open): the wave runs up the far
wall, overturns, splashes and reconnects, sloshing for the rest of the run
(T = 6.5 s is over 1e5 steps at 20 across).  Checked every 0.1 s: no atom
lost, no NaN, mass exact, fluid density within 5 % of rho0, and the
mechanical energy (kinetic + gravitational) never above its start by more
than 1 % of what the collapse can release (down to the water at rest, 0.4 a
deep): the run only dissipates.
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
from sphlsm.run import Checks, instance, metric, write_summary  # noqa: E402

A, G = 0.1, 9.81
MARTIN_MOYCE = [(0.41, 1.11), (0.84, 1.23), (1.19, 1.44), (1.43, 1.67), (1.63, 1.89), (1.82, 2.11), (1.97, 2.33),
                (2.20, 2.56), (2.32, 2.78), (2.50, 3.00), (2.64, 3.22), (2.82, 3.44), (2.96, 3.67)]


def front(lmp, dp):
    n = lmp.get_natoms()
    x = np.ctypeslib.as_array(lmp.gather("x", 1, 3)).reshape(n, 3)
    t = np.ctypeslib.as_array(lmp.gather("type", 0, 1)).reshape(n)
    low = (t == 1) & (x[:, 1] < 2 * dp)
    return (x[low, 0].max() + 0.5 * dp) / A


def run(n, mode="plain", long_t=None, mach=0.1, viscosity="artificial 0.01", delta=0.1, xsph=0.5, kernel="wendland",
        precision="double"):
    dp = A / n
    c0 = math.sqrt(2 * G * A) / mach
    cmds, info = fluid.tank(5 * A, 2 * A, 2.5 * A, dp, dim=2, c0=c0, g=G, viscosity=viscosity,
                            pair_args=f"delta {delta} kernel {kernel} precision {precision}", water_width=A, open_top=bool(long_t))
    cmds += ["fix gravity water gravity 9.81 vector 0 -1 0", f"fix sph all sphlsm/integrate xsph {xsph}",
             "fix 2d all enforce2d", "thermo 1000", "compute ke all ke", "variable epot atom mass*9.81*y",
             "compute pe water reduce sum v_epot", "variable emech equal c_ke+c_pe", "run 0"]
    lmp = instance(mode)
    lmp.commands_list(cmds)
    e0 = lmp.extract_variable("emech")
    scale = math.sqrt(2 * G / A)
    t0, steps, rows = time.perf_counter(), 0, []
    for T, Zref in MARTIN_MOYCE:
        while lmp.get_thermo("time") * scale < T:
            lmp.command(f"run 20 pre {'no' if steps else 'yes'} post no")
            steps += 20
        Z = front(lmp, dp)
        rows.append({"T": T, "T_sim": lmp.get_thermo("time") * scale, "Z": Z, "Z_ref": Zref, "error": Z / Zref - 1})
    wall = time.perf_counter() - t0
    natoms = lmp.get_natoms()
    out = {"n": n, "dp": dp, "rows": rows, "steps": steps, "wall_s": wall, "particles": natoms}
    if long_t:
        out["long"] = long_run(lmp, long_t, e0)
        out["steps"] += out["long"]["steps"]
        out["wall_s"] += out["long"]["wall_s"]
    lmp.close()
    return out


def long_run(lmp, tend, e0):
    """Go on to tend with the stability checks; the energy gain is over what the collapse can release."""
    checks = Checks(lmp)
    m_water = 1000.0 * 2 * A * A                           # per unit thickness
    release = e0 - m_water * G * 0.2 * A                   # down to rest, 0.4 a deep: centre at 0.2 a
    hist, steps, wall = checks.drive(tend, 200, 0.1, lambda t: [t, lmp.extract_variable("emech")])
    e = np.array(hist)[:, 1]
    gain = float((e.max() - e0) / release)
    return {"tend": float(hist[-1][0]), "steps": steps, "wall_s": wall, "energy_gain": gain,
            "dissipated": float((e0 - e[-1]) / release), "checks": checks, "failure": checks.failure}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[20])
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--out")
    ap.add_argument("--long", type=float, help="go on to this time with the stability checks (s)")
    ap.add_argument("--viscosity", default="artificial 0.01", help="'artificial ALPHA' or 'laminar NU'")
    ap.add_argument("--delta", type=float, default=0.1, help="delta-SPH coefficient (0: off)")
    ap.add_argument("--xsph", type=float, default=0.5, help="XSPH epsilon (0: off)")
    ap.add_argument("--kernel", default="wendland", choices=["wendland", "cubic"])
    ap.add_argument("--precision", default="double", choices=["double", "float", "kahan"],
                    help="pair_style sphlsm/fluid precision: the pair loop's arithmetic")
    ap.add_argument("--mach", type=float, default=0.1,
                    help="Mach number of sqrt(2 g a): c0 = sqrt(2 g a)/mach (impacts raise the density by about U/c0)")
    a = ap.parse_args(argv)
    runs, metrics = [], []
    for n in a.n:
        r = run(n, a.mode, a.long, a.mach, a.viscosity, a.delta, a.xsph, a.kernel, a.precision)
        runs.append(r)
        for row in r["rows"]:
            metrics.append(metric(f"front_n{n}_T{row['T']:.2f}", row["Z"], row["Z_ref"], row["error"], 0.10))
        if a.long:
            lr = r.pop("long")
            metrics.extend(lr["checks"].metrics(f"_n{n}", rho_tol=0.05))
            metrics.append(metric(f"energy_gain_n{n}", lr["energy_gain"], 0.0, lr["energy_gain"], 0.01))
            print(f"n = {n}: long run to t = {lr['tend']:.2f} s, {lr['steps'] // 2} full steps, {lr['wall_s']:.0f} s: "
                  f"stable {lr['checks'].stable}, max |rho/rho0-1| {100 * lr['checks'].worst['rho_dev']:.2f} %, "
                  f"energy gain {100 * lr['energy_gain']:+.3f} %, dissipated {100 * lr['dissipated']:.1f} % of what "
                  f"the collapse releases{' (' + lr['failure'].splitlines()[0] + ')' if lr['failure'] else ''}")
        print(f"n = {n} across (dp = {r['dp']:.4g} m, {r['particles']} particles, {r['steps'] // 2} full steps, {r['wall_s']:.1f} s):")
        for row in r["rows"]:
            print(f"  T = {row['T']:.2f}  Z = {row['Z']:.3f}  Martin & Moyce {row['Z_ref']:.2f}  {100 * row['error']:+.1f} %")
    summary = write_summary(a.out, "dambreak2d", runs, metrics,
                            "front = foremost particle within 2 dp of the floor plus dp/2; steps are LAMMPS half steps")
    if a.out:
        out = Path(a.out)
        if a.plots:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            fig, ax = plt.subplots(figsize=(5, 4))
            ax.plot(*zip(*MARTIN_MOYCE), "ks", label="Martin & Moyce (1952)")
            for r in runs:
                ax.plot([x["T_sim"] for x in r["rows"]], [x["Z"] for x in r["rows"]], "o-", label=f"SPH-LSM, {r['n']} across")
            ax.set_xlabel("T = t sqrt(2g/a)")
            ax.set_ylabel("Z = x/a")
            ax.legend()
            fig.tight_layout()
            fig.savefig(out / "dambreak2d_front.png", dpi=120)
    return summary


if __name__ == "__main__":
    main()

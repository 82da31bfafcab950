#!/usr/bin/env python3
"""Elastic box dropped into water (the seed's Fig. 2), 2-D or 3-D: float
height against buoyancy, interface particles, stability.

    python3 boxdrop.py [--dim 2|3] [--rhos 500 1500] [--tend 4] [--dp DP] [--mode plain|kk] [--out DIR] [--plots]

Runs in.boxdrop.  A box of side a = 0.2 m (edge particle to edge particle:
21 x 21 lattice particles at dp = 0.01 m in 2-D, 9 x 9 x 9 at dp = 0.025 m
in 3-D) falls from 0.1 m above the water (2-D: 1 m wide, 0.5 m deep; 3-D:
0.6 m x 0.6 m, 0.4 m deep) and floats (rhos < rho0) or sinks.  Reference,
buoyancy: the box displaces its SPH volume b^n (n = dim, b = a + dp: every
particle owns dp^n) and has the mass fix sphlsm/solid lumps, M = rhos a^n
(its edge-to-edge volume).  Floating, its draft is d = M/(rho0 b^(n-1)) and
the water rises by d (b/W)^(n-1): the centre of the box is at
D + d (b/W)^(n-1) - d + b/2.  Sunk (M > rho0 b^n), it rests on the floor:
b/2.  The measured height is the mean of the box's centre of mass over the
last `--average` seconds (the box heaves with little damping: take whole
periods, about 0.9 s).  Tolerance: one particle spacing dp, stated a priori
(the interface is one spacing thick; b = a or a + 2 dp move the reference by
dp/2).  Checked every 0.1 s: no atom lost, no NaN, no fluid particle inside
the box (the simplices between its particles), fluid density within 3 % of
rho0, total mass constant.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm.geometry import body_cells, inside  # noqa: E402
from sphlsm.run import Checks, gather, metric, start, write_summary  # noqa: E402

RHO0, A, G = 1000.0, 0.2, 9.81
# per dimension: spacing, tank width W, water depth D, height of the box Ht and of the side walls Hw (m)
SCENE = {2: {"dp": 0.01, "W": 1.0, "D": 0.5, "Ht": 1.0, "Hw": 1.0},
         3: {"dp": 0.025, "W": 0.6, "D": 0.4, "Ht": 0.8, "Hw": 0.55}}


def reference_height(rhos, dp, dim, W, D, a=A):
    b = a + dp
    M = rhos * a ** dim
    if M >= RHO0 * b ** dim:
        return b / 2, "sinks"
    d = M / (RHO0 * b ** (dim - 1))
    return D + d * (b / W) ** (dim - 1) - d + b / 2, "floats"


def run(rhos, tend, dp, dim, mode, average, E, out=None, scene=None, a=A, v0=0.0, every=0.1, mach=0.1,
        interface="continuity"):
    scene = scene or SCENE[dim]
    args = ["-var", "dim", str(dim), "-var", "rhos", str(rhos), "-var", "dp", str(dp), "-var", "E", str(E),
            "-var", "a", str(a), "-var", "v0", str(v0), "-var", "mach", str(mach), "-var", "ipress", interface, "-var", "drive", "1"]
    for k in ("W", "D", "Ht", "Hw"):
        args += ["-var", k, str(scene[k])]
    lmp = start(mode, HERE / "in.boxdrop", args, out / f"log.{dim}d.rhos{rhos:g}" if out else None)
    x0, types, _, _ = gather(lmp)
    cells = body_cells(x0[types >= 3, :dim])
    checks, n_in_max = Checks(lmp, RHO0), [0]

    def sample(t):
        return [t, lmp.extract_variable("ybox"), lmp.extract_variable("vbox"), lmp.extract_fix("iface", 0, 1, 2),
                lmp.extract_fix("iface", 0, 1, 3), lmp.extract_fix("sph", 0, 1, 5), lmp.extract_variable("emech")]

    y_start, e_start = lmp.extract_variable("ybox"), lmp.extract_variable("emech")

    def fluid_inside(x, types):
        n_in_max[0] = max(n_in_max[0], inside(x[types == 1, :dim], x[types >= 3, :dim], cells))

    hist, steps, wall = checks.drive(tend, 100, every, sample, fluid_inside)
    lmp.close()
    h = np.array(hist)
    late = h[:, 0] >= tend - average
    y_ref, fate = reference_height(rhos, dp, dim, scene["W"], scene["D"], a)
    # what the box can release: its kinetic energy and its fall to the floor (centre at b/2)
    m_box = rhos * a ** dim
    release = 0.5 * m_box * v0 ** 2 + m_box * G * (y_start - (a + dp) / 2)
    gain = float((h[:, 6].max() - e_start) / release)
    return {"rhos": rhos, "dp": dp, "dim": dim, "E": E, "fate": fate, "y_mean": float(h[late, 1].mean()),
            "y_min": float(h[late, 1].min()), "y_max": float(h[late, 1].max()), "y_ref": y_ref,
            "history": h.tolist(), "checks": checks.rows, "worst": dict(checks.worst, fluid_inside=n_in_max[0]),
            "stable": checks.stable, "failure": checks.failure, "check_metrics": checks.metrics(f"_rhos{rhos:g}"),
            "energy_gain": gain,
            "steps": steps, "wall_s": wall,
            "particles": checks.natoms, "tend": float(h[-1, 0])}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rhos", type=float, nargs="+", default=[500.0])
    ap.add_argument("--tend", type=float, default=4.0)
    ap.add_argument("--average", type=float, default=1.8, help="averaging window at the end (s)")
    ap.add_argument("--dim", type=int, default=2, choices=[2, 3])
    ap.add_argument("--dp", type=float, help="particle spacing (m; default 0.01 in 2-D, 0.025 in 3-D)")
    ap.add_argument("--E", type=float, default=2.0e5)
    ap.add_argument("--a", type=float, default=A, help="box side, edge particle to edge particle (m)")
    ap.add_argument("--W", type=float, help="tank width (m; default: 1.0 in 2-D, 0.6 in 3-D)")
    ap.add_argument("--D", type=float, help="water depth (m; default: 0.5 in 2-D, 0.4 in 3-D)")
    ap.add_argument("--v0", type=float, default=0.0, help="initial vertical velocity of the box (m/s)")
    ap.add_argument("--check-every", type=float, default=0.1, help="time between the stability checks (s)")
    ap.add_argument("--mach", type=float, default=0.1, help="Mach number of the fastest expected speed (sets c0)")
    ap.add_argument("--interface", default="continuity", choices=["continuity", "extrapolate"],
                    help="SPH-LSM pressure: by continuity (the seed's) or extrapolated from the fluid (Adami et al. 2012)")
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    out = Path(a.out) if a.out else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    dp = a.dp or SCENE[a.dim]["dp"]
    scene = dict(SCENE[a.dim])
    if a.W or a.D:    # a smaller tank: walls and box height to match
        scene["W"], scene["D"] = a.W or scene["W"], a.D or scene["D"]
        scene["Ht"] = scene["Hw"] = scene["D"] + 0.1 + a.a + 0.1
    runs, metrics = [], []
    for rhos in a.rhos:
        r = run(rhos, a.tend, dp, a.dim, a.mode, a.average, a.E, out, scene, a.a, a.v0, a.check_every, a.mach, a.interface)
        runs.append(r)
        err = (r["y_mean"] - r["y_ref"]) / dp    # in particle spacings
        metrics.append(metric(f"height_rhos{rhos:g}_in_dp", r["y_mean"], r["y_ref"], err, 1.0))
        metrics.append(metric(f"fluid_in_box_rhos{rhos:g}", r["worst"]["fluid_inside"], 0, r["worst"]["fluid_inside"], 0))
        metrics.extend(r["check_metrics"])
        metrics.append(metric(f"energy_gain_rhos{rhos:g}", r["energy_gain"], 0.0, r["energy_gain"], 0.05))
        print(f"rhos = {rhos:g} ({r['fate']}): centre {r['y_mean']:.4f} m (range {r['y_min']:.4f}-{r['y_max']:.4f} over the "
              f"last {a.average} s), buoyancy {r['y_ref']:.4f} m, error {err:+.2f} dp; max |rho/rho0-1| "
              f"{100 * r['worst']['rho_dev']:.2f} % (t = {r['worst']['t_rho_dev']:.1f} s), fluid inside {r['worst']['fluid_inside']}, "
              f"stable {r['stable']}{' (' + r['failure'].splitlines()[0] + ')' if r['failure'] else ''}, "
              f"{r['particles']} particles, {r['steps'] // 2} full steps, {r['wall_s']:.0f} s to t = {r['tend']:.2f} s")
    summary = write_summary(out, f"boxdrop{a.dim}d", runs, metrics,
                            "height error in particle spacings dp (tolerance 1 dp); steps are LAMMPS half steps; "
                            "history rows: t, y_cm, vy_cm, n_LSM, n_SPH-LSM, sub-steps, kinetic + gravitational energy; "
                            "energy_gain: its largest rise above the start, over what the box can release")
    if out and a.plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (ax, bx) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
        for r in runs:
            h = np.array(r["history"])
            ax.plot(h[:, 0], h[:, 1], label=f"rho_s = {r['rhos']:g}")
            ax.axhline(r["y_ref"], ls="--", lw=0.8, color=ax.lines[-1].get_color())
            bx.plot(h[:, 0], h[:, 4], color=ax.lines[-1].get_color())
        ax.set_ylabel("box centre y (m)")
        ax.legend()
        bx.set_ylabel("SPH-LSM particles")
        bx.set_xlabel("t (s)")
        fig.tight_layout()
        fig.savefig(out / f"boxdrop{a.dim}d_height.png", dpi=120)
    return summary


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Elastic box dropped into water (the seed's Fig. 2), 2-D: float height
against buoyancy, interface particles, stability.

    python3 boxdrop.py [--rhos 500 1500] [--tend 4] [--dp 0.01] [--mode plain|kk] [--out DIR] [--plots]

Runs in.boxdrop2d.  A box of side a = 0.2 m (edge particle to edge
particle, 21 x 21 lattice particles at dp = 0.01 m) falls from 0.1 m above
the water (1 m wide, 0.5 m deep) and floats (rhos < rho0) or sinks.
Reference, buoyancy: the box displaces its SPH volume b^2, b = a + dp (every
particle owns dp x dp), and has the mass fix sphlsm/solid lumps,
M = rhos a^2 (its edge-to-edge volume).  Floating, its draft is d = M/(rho0 b)
and the water rises by b d / W: the centre of the box is at
D + b d/W - d + b/2.  Sunk (M > rho0 b^2), it rests on the floor: b/2.  The
measured height is the mean of the box's centre of mass over the last
`--average` seconds (the box heaves with little damping: take whole
periods, about 0.9 s).  Tolerance: one particle spacing dp, stated a priori
(the interface is one spacing thick; b = a or a + 2 dp move the reference by
dp/2).  Checked every 0.1 s: no atom lost, no NaN, no fluid particle inside
the box (the polygon of its outer particles), fluid density within 3 % of
rho0, total mass constant.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm.run import Checks, gather, metric, start, write_summary  # noqa: E402

RHO0, W, D, A, G = 1000.0, 1.0, 0.5, 0.2, 9.81


def reference_height(rhos, dp):
    b = A + dp
    M = rhos * A * A
    if M >= RHO0 * b * b:
        return b / 2, "sinks"
    d = M / (RHO0 * b)
    return D + b * d / W - d + b / 2, "floats"


def inside(points, polygon):
    """Even-odd rule: which points lie inside the closed polygon (n x 2)."""
    x, y = points[:, 0:1], points[:, 1:2]
    x0, y0 = polygon[:, 0], polygon[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    cross = ((y0 > y) != (y1 > y)) & (x < (x1 - x0) * (y - y0) / np.where(y1 != y0, y1 - y0, 1.0) + x0)
    return cross.sum(axis=1) % 2 == 1


def outer_ring(x0, body, dp):
    """Indices of the box's outer particles in order around it (from the start lattice, spacing dp)."""
    idx = np.flatnonzero(body)
    xb = x0[idx]
    i = np.rint((xb[:, 0] - xb[:, 0].min()) / dp).astype(int)
    j = np.rint((xb[:, 1] - xb[:, 1].min()) / dp).astype(int)
    at = {(a, b): k for a, b, k in zip(i, j, idx)}
    n = i.max()
    ring = [(a, 0) for a in range(n)] + [(n, b) for b in range(n)] + [(a, n) for a in range(n, 0, -1)] \
        + [(0, b) for b in range(n, 0, -1)]
    return np.array([at[p] for p in ring])


def run(rhos, tend, dp, mode, average, E, out=None):
    args = ["-var", "rhos", str(rhos), "-var", "dp", str(dp), "-var", "E", str(E), "-var", "drive", "1"]
    lmp = start(mode, HERE / "in.boxdrop2d", args, out / f"log.rhos{rhos:g}" if out else None)
    x0, types, _, _ = gather(lmp)
    ring = outer_ring(x0, types >= 3, dp)
    checks, n_in_max = Checks(lmp, RHO0), [0]

    def sample(t):
        return [t, lmp.extract_variable("ybox"), lmp.extract_variable("vbox"), lmp.extract_fix("iface", 0, 1, 2),
                lmp.extract_fix("iface", 0, 1, 3), lmp.extract_fix("sph", 0, 1, 5)]

    def fluid_inside(x, types):
        n_in_max[0] = max(n_in_max[0], int(inside(x[types == 1, :2], x[ring, :2]).sum()))

    hist, steps, wall = checks.drive(tend, 100, 0.1, sample, fluid_inside)
    lmp.close()
    h = np.array(hist)
    late = h[:, 0] >= tend - average
    y_ref, fate = reference_height(rhos, dp)
    return {"rhos": rhos, "dp": dp, "E": E, "fate": fate, "y_mean": float(h[late, 1].mean()),
            "y_min": float(h[late, 1].min()), "y_max": float(h[late, 1].max()), "y_ref": y_ref,
            "history": h.tolist(), "checks": checks.rows, "worst": dict(checks.worst, fluid_inside=n_in_max[0]),
            "stable": checks.stable, "failure": checks.failure, "check_metrics": checks.metrics(f"_rhos{rhos:g}"),
            "steps": steps, "wall_s": wall,
            "particles": checks.natoms, "tend": float(h[-1, 0])}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rhos", type=float, nargs="+", default=[500.0])
    ap.add_argument("--tend", type=float, default=4.0)
    ap.add_argument("--average", type=float, default=1.8, help="averaging window at the end (s)")
    ap.add_argument("--dp", type=float, default=0.01)
    ap.add_argument("--E", type=float, default=2.0e5)
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    out = Path(a.out) if a.out else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    runs, metrics = [], []
    for rhos in a.rhos:
        r = run(rhos, a.tend, a.dp, a.mode, a.average, a.E, out)
        runs.append(r)
        err = (r["y_mean"] - r["y_ref"]) / a.dp    # in particle spacings
        metrics.append(metric(f"height_rhos{rhos:g}_in_dp", r["y_mean"], r["y_ref"], err, 1.0))
        metrics.append(metric(f"fluid_in_box_rhos{rhos:g}", r["worst"]["fluid_inside"], 0, r["worst"]["fluid_inside"], 0))
        metrics.extend(r["check_metrics"])
        print(f"rhos = {rhos:g} ({r['fate']}): centre {r['y_mean']:.4f} m (range {r['y_min']:.4f}-{r['y_max']:.4f} over the "
              f"last {a.average} s), buoyancy {r['y_ref']:.4f} m, error {err:+.2f} dp; max |rho/rho0-1| "
              f"{100 * r['worst']['rho_dev']:.2f} %, fluid inside {r['worst']['fluid_inside']}, "
              f"stable {r['stable']}{' (' + r['failure'].splitlines()[0] + ')' if r['failure'] else ''}, "
              f"{r['particles']} particles, {r['steps']} steps, {r['wall_s']:.0f} s to t = {r['tend']:.2f} s")
    summary = write_summary(out, "boxdrop2d", runs, metrics,
                            "height error in particle spacings dp (tolerance 1 dp); steps are LAMMPS half steps; "
                            "history rows: t, y_cm, vy_cm, n_LSM, n_SPH-LSM, sub-steps")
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
        fig.savefig(out / "boxdrop2d_height.png", dpi=120)
    return summary


if __name__ == "__main__":
    main()

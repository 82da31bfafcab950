#!/usr/bin/env python3
"""Water column on an elastic plate (O'Connor & Rogers 2021), 2-D: mid-span
deflection against plate theory, sub-cycling, stability.

    python3 plate.py [--tend 0.5] [--window 0.25 0.5] [--dp 0.01] [--mode plain|kk] [--out DIR] [--plots]

Runs in.plate2d: water 1 m wide and 2 m deep on an aluminium plate (1 m
span, t = 0.05 m, rho_s = 2700 kg/m^3, E = 67.5 GPa, nu = 0.3) clamped at
both ends, from rest with the water at its hydrostatic density and the plate
flat.  Reference: a clamped-clamped plate (plane strain, D = E t^3 /
(12 (1 - nu^2))) under q = g (rho_f H + rho_s t):
w = -q L^4 / (384 D) = -7.06e-5 m (the gate: 5 %), and with Timoshenko's
shear term q L^2 / (8 kappa G t), kappa = 5/6: -7.30e-5 m (reported).
Measured: the mean over the window of the mid-span deflection of the
plate's mid-plane (the column of particles at x = L/2).  Checked every
0.05 s: no atom lost, no NaN, no fluid particle below the plate's top row,
fluid density within 3 % of rho0, total mass constant.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm.run import Checks, coupled_arguments, coupled_variables, metric, start, write_summary  # noqa: E402

RHO0, RHOS, E, NU, G, W, H, T = 1000.0, 2700.0, 67.5e9, 0.3, 9.81, 1.0, 2.0, 0.05


def reference():
    """Mid-span deflection (m) of the clamped-clamped plate: thin plate, and with shear."""
    q = G * (RHO0 * H + RHOS * T)
    D = E * T**3 / (12 * (1 - NU**2))
    thin = -q * W**4 / (384 * D)
    shear = -q * W**2 / (8 * (5 / 6) * E / (2 * (1 + NU)) * T)
    return thin, thin + shear


def run(a, out=None):
    lmp = start(a.mode, HERE / "in.plate2d", coupled_variables(a), out / "log.plate2d" if out else None)
    checks, below_max = Checks(lmp, RHO0), [0]

    def sample(t):
        return [t, lmp.extract_variable("w"), lmp.extract_fix("sph", 0, 1, 0), lmp.extract_fix("sph", 0, 1, 4),
                lmp.extract_fix("sph", 0, 1, 5), lmp.extract_fix("iface", 0, 1, 3)]

    def fluid_below(x, types):
        below_max[0] = max(below_max[0], int((x[types == 1, 1] < T).sum()))

    hist, steps, wall = checks.drive(a.tend, a.chunk, 0.05, sample, fluid_below)
    lmp.close()
    h = np.array(hist)
    win = (h[:, 0] >= a.window[0]) & (h[:, 0] <= a.window[1])
    thin, timo = reference()
    nan = float("nan")
    return {"dp": a.dp, "zeta": a.zeta, "ct": a.ct, "sub": a.sub, "w_mean": float(h[win, 1].mean()) if win.any() else nan,
            "w_min": float(h[win, 1].min()) if win.any() else nan, "w_max": float(h[win, 1].max()) if win.any() else nan,
            "w_thin": thin, "w_timoshenko": timo, "nsub_median": float(np.median(h[:, 4])),
            "dt_median": float(np.median(h[:, 2])), "dt_lsm_median": float(np.median(h[:, 3])),
            "history": h.tolist(), "checks": checks.rows, "worst": dict(checks.worst, fluid_below=below_max[0]),
            "stable": checks.stable, "failure": checks.failure, "check_metrics": checks.metrics(), "steps": steps, "wall_s": wall,
            "particles": checks.natoms, "tend": float(h[-1, 0])}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    coupled_arguments(ap, tend=0.5, dp=0.01, chunk=100)
    ap.add_argument("--window", type=float, nargs=2, default=[0.25, 0.5], help="averaging window (s)")
    a = ap.parse_args(argv)
    out = Path(a.out) if a.out else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    r = run(a, out)
    e_thin = r["w_mean"] / r["w_thin"] - 1
    e_timo = r["w_mean"] / r["w_timoshenko"] - 1
    metrics = [metric("deflection_thin_plate", r["w_mean"], r["w_thin"], e_thin, 0.05),
               metric("deflection_timoshenko", r["w_mean"], r["w_timoshenko"], e_timo, None),
               metric("fluid_below_plate", r["worst"]["fluid_below"], 0, r["worst"]["fluid_below"], 0),
               *r["check_metrics"]]
    print(f"mid-span deflection {r['w_mean']:.4e} m (range {r['w_min']:.3e} .. {r['w_max']:.3e} over t in "
          f"{a.window}), thin plate {r['w_thin']:.4e} m ({100 * e_thin:+.1f} %), Timoshenko {r['w_timoshenko']:.4e} m "
          f"({100 * e_timo:+.1f} %); dt {r['dt_median']:.3g} s, dt_LSM {r['dt_lsm_median']:.3g} s, "
          f"{r['nsub_median']:.0f} sub-steps; max |rho/rho0-1| {100 * r['worst']['rho_dev']:.2f} %, fluid below "
          f"{r['worst']['fluid_below']}, stable {r['stable']}, {r['particles']} particles, "
          f"{r['steps'] // 2} full steps, {r['wall_s']:.0f} s")
    summary = write_summary(out, "plate2d", [r], metrics,
                            "deflection errors are fractions of the reference; steps are LAMMPS half steps; "
                            "history rows: t, w_mid, dt, dt_LSM, sub-steps, n_SPH-LSM")
    if out and a.plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        h = np.array(r["history"])
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(h[:, 0], 1e6 * h[:, 1], lw=0.8, label="SPH-LSM, mid-span")
        ax.axhline(1e6 * r["w_thin"], ls="--", color="k", lw=0.8, label="thin plate")
        ax.axhline(1e6 * r["w_timoshenko"], ls=":", color="k", lw=0.8, label="Timoshenko")
        ax.axvspan(*a.window, color="0.9")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("deflection (µm)")
        ax.legend(loc="upper right")
        fig.tight_layout()
        fig.savefig(out / "plate2d_deflection.png", dpi=120)
    return summary


if __name__ == "__main__":
    main()

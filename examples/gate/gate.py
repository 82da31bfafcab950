#!/usr/bin/env python3
"""Dam break through an elastic gate (Antoci, Gallati & Sibilla 2007), 2-D:
displacement of the gate's free end against time, stability.

    python3 gate.py [--tend 0.4] [--E 10e6] [--nu 0.45] [--dp 0.0025] [--mode plain|kk] [--out DIR] [--plots]

Runs in.gate2d: a water column 0.1 m x 0.14 m held by a rubber gate
(rho = 1100 kg/m^3, E = 10 MPa, nu = 0.45; the literature quotes 7.8-12 MPa
and 0.4-0.49) clamped at its top, its free end 2.5 mm above the floor.  At
dp = 2.5 mm the gate is 3 particles thick (0.005 m edge to edge) and its
free length is 32 spacings, 0.080 m (the experiment's 0.079 m, +1.3 %).
Writes the horizontal and vertical displacement of the free end (the centre
of its 3 particles) every sample to gate2d.csv and to the summary, and
compares the horizontal one with the experiment's six points
(experiment_antoci2007.csv, Antoci et al. 2007, Fig. 6) reached by tend:
each point's error, their root mean square (the issue's bar: 10 %, no point
over 20 %).  Checked every 0.02 s: no atom lost, no NaN, fluid density
within 3 % of rho0, total mass constant.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm.run import Checks, coupled_arguments, coupled_variables, metric, start, write_summary  # noqa: E402

RHO0 = 1000.0


def experiment():
    """The experiment's (t s, x m) points."""
    rows = [ln for ln in (HERE / "experiment_antoci2007.csv").read_text().splitlines() if not ln.startswith("#")]
    d = np.array([[float(v) for v in ln.split(",")] for ln in rows[1:]])    # rows[0]: the column names
    return d[:, 0], 1e-3 * d[:, 1]


def against_experiment(history, tend):
    """Metrics of the free end's horizontal displacement against the experiment's points up to tend: each
    point's error (tolerance 20 %) and their root mean square (10 %); none if no point is reached."""
    h = np.asarray(history)
    te, xe = experiment()
    keep = te <= tend + 1e-9
    if not keep.any():
        return []
    ours = np.interp(te[keep], h[:, 0], h[:, 1])
    err = ours / xe[keep] - 1.0
    out = [metric(f"ux_t{t:.3f}", float(u), float(x), float(e), 0.20) for t, u, x, e in zip(te[keep], ours, xe[keep], err)]
    rms = float(np.sqrt(np.mean(err ** 2)))
    out.append(metric("ux_rms_vs_experiment", rms, 0.0, rms, 0.10))
    return out


def quasi_static_tip(level, E, nu, L=0.079, t=0.005, z_free=0.0025, rho=RHO0, g=9.81):
    """The free end's deflection (m) of a clamped plate strip (plane strain: D = E t^3 / (12 (1 - nu^2))) under
    the hydrostatic pressure of water `level` m deep on one side: the unit-load integral
    int p(s) s^2 (3L - s) / (6 D) ds, s from the clamp.  Linear, small deflection: what the gate would show if
    it followed the water behind it without inertia."""
    D = E * t ** 3 / (12.0 * (1.0 - nu * nu))
    s = np.linspace(0.0, L, 401)
    z = z_free + L - s
    p = rho * g * np.clip(level - z, 0.0, None)
    return float(np.trapezoid(p * s * s * (3 * L - s), s) / (6.0 * D))


def run(a, out=None):
    extra = coupled_variables(a) + ["-var", "E", str(a.E), "-var", "nu", str(a.nu), "-var", "cfac", str(a.cfac),
                                    "-var", "walls", a.walls, "-var", "ddt", a.ddt]
    lmp = start(a.mode, HERE / "in.gate2d", extra, out / "log.gate2d" if out else None)
    checks = Checks(lmp, RHO0)

    def sample(t):
        return [t, lmp.extract_variable("ux"), lmp.extract_variable("uy"), lmp.extract_fix("sph", 0, 1, 5),
                lmp.extract_fix("iface", 0, 1, 3), lmp.extract_fix("level", 0, 1, 0)]

    first = [sample(0.0)]
    hist, steps, wall = checks.drive(a.tend, a.chunk, 0.02, sample)
    lmp.close()
    h = np.array(first + hist)
    return {"dp": a.dp, "E": a.E, "nu": a.nu, "walls": a.walls, "ddt": a.ddt, "zeta": a.zeta, "ct": a.ct, "sub": a.sub,
            "ux_max": float(h[:, 1].max()), "t_ux_max": float(h[np.argmax(h[:, 1]), 0]),
            "uy_max": float(h[:, 2].max()), "t_uy_max": float(h[np.argmax(h[:, 2]), 0]),
            "nsub_median": float(np.median(h[1:, 3])), "history": h.tolist(),
            "quasi_static": [[float(r[0]), quasi_static_tip(r[5], a.E, a.nu)] for r in h[1:]], "checks": checks.rows,
            "worst": checks.worst, "stable": checks.stable, "failure": checks.failure, "check_metrics": checks.metrics(),
            "steps": steps, "wall_s": wall, "particles": checks.natoms, "tend": float(h[-1, 0])}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    coupled_arguments(ap, tend=0.4, dp=0.0025, chunk=50)
    ap.add_argument("--E", type=float, default=10.0e6)
    ap.add_argument("--nu", type=float, default=0.45)
    ap.add_argument("--cfac", type=float, default=10.0, help="c0 = cfac sqrt(g H)")
    ap.add_argument("--walls", default="dbc", choices=["dbc", "mdbc"], help="tank walls: DBC or mDBC")
    ap.add_argument("--ddt", default="molteni", choices=["molteni", "fourtakas"],
                    help="delta-SPH: Molteni's term, or with Fourtakas' hydrostatic correction")
    a = ap.parse_args(argv)
    for name, length in (("gap of the free end above the floor", 0.0025), ("gate thickness", 0.005),
                         ("water column width", 0.1)):
        k = length / a.dp
        if abs(k - round(k)) > 1e-6:
            ap.error(f"--dp {a.dp} must divide the {name} ({length} m) into whole spacings: "
                     "e.g. 0.0025, 0.00125 or 0.0025/3")
    out = Path(a.out) if a.out else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    r = run(a, out)
    metrics = [metric("ux_max", r["ux_max"], None, None, None),
               metric("uy_max", r["uy_max"], None, None, None),
               *r["check_metrics"],
               # reached the end time (the last chunk may step past it): the error is the shortfall
               metric("end_time", r["tend"], a.tend, min(0.0, r["tend"] / a.tend - 1), 0.01),
               *against_experiment(r["history"], r["tend"])]
    print(f"free end: ux max {1e3 * r['ux_max']:.1f} mm at t = {r['t_ux_max']:.3f} s, uy max {1e3 * r['uy_max']:.1f} mm "
          f"at t = {r['t_uy_max']:.3f} s; {r['nsub_median']:.0f} sub-steps; max |rho/rho0-1| "
          f"{100 * r['worst']['rho_dev']:.2f} % (t = {r['worst']['t_rho_dev']:.2f} s), stable {r['stable']} to "
          f"t = {r['tend']:.3f} s, {r['particles']} particles, {r['steps'] // 2} full steps, {r['wall_s']:.0f} s")
    summary = write_summary(out, "gate2d", [r], metrics,
                            "displacements of the free end in m; ux_t* against Antoci et al. 2007, Fig. 6 "
                            "(experiment_antoci2007.csv); steps are LAMMPS half steps; history rows: t, ux, uy, "
                            "sub-steps, n_SPH-LSM, water level behind the gate (m); quasi_static: t, the free end's "
                            "deflection under that level's hydrostatic load, no inertia")
    if out:
        h = np.array(r["history"])[1:]
        qs = np.array(r["quasi_static"])[:, 1]
        np.savetxt(out / "gate2d.csv", np.column_stack([h[:, :3], h[:, 5], qs]), delimiter=",",
                   header="t_s,ux_m,uy_m,water_level_m,ux_quasi_static_m", comments="")
    if out and a.plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        h = np.array(r["history"])
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(h[:, 0], 1e3 * h[:, 1], label="horizontal")
        ax.plot(h[:, 0], 1e3 * h[:, 2], label="vertical")
        te, xe = experiment()
        ax.plot(te, 1e3 * xe, "ko", label="horizontal, experiment (Antoci et al. 2007)")
        qs = np.array(r["quasi_static"])
        ax.plot(qs[:, 0], 1e3 * qs[:, 1], "--", label="quasi-static under the water level behind it")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("free-end displacement (mm)")
        ax.set_title(f"elastic gate, E = {a.E / 1e6:g} MPa, nu = {a.nu:g}")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "gate2d_displacement.png", dpi=120)
    return summary


if __name__ == "__main__":
    main()

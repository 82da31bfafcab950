#!/usr/bin/env python3
"""Cantilever of the SPH-LSM paper (section IV) against Timoshenko beam theory.

    python3 beam.py [--N 4 6 ...] [--E 1e7 1e8] [--model cell paper] [--protocol auto|dynamic|relax]
                    [--out DIR] [--mode plain|kk] [--tend 3]

Protocols (in.beam):
  dynamic  the seed's: end load ramped 0 -> 10 N over 2 s, held to tend = 3 s;
           the tip deflection is the mean over the last 0.5 s.
  relax    quasi-static: the full load at once and a viscous damper on every
           particle, critical for the first bending mode; run until the tip
           moves less than 1e-6 of its deflection per 1/20 of that mode's
           period.  Same static answer, far fewer steps for fine lattices.
  auto     dynamic up to 6 particles across, relax above; relax for the paper
           model (its time step is 5x smaller; both protocols give the same
           deflection: 0.3807 and 0.4550/0.4551 mm at 4 and 6 across).
Writes DIR/summary.json (validation format), DIR/beam.json (all runs, tip
histories) and, with --plots, DIR/beam_deflection.png and DIR/beam_history.png.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "python"))

RHO, NU, P, LENGTH, H = 1000.0, 0.3, 10.0, 0.5, 0.1


def timoshenko(P=P, E=1.0e7, nu=NU, length=LENGTH, h=H, kappa=5.0 / 6.0, dim=3):
    """End deflection of a cantilever with an end load: bending + shear; in
    2-D plane strain per unit thickness (E -> E/(1 - nu^2), I = h^3/12, A = h)."""
    G = E / (2.0 * (1.0 + nu))
    if dim == 2:
        return P * length ** 3 / (3.0 * E / (1 - nu * nu) * h ** 3 / 12.0) + P * length / (kappa * G * h)
    inertia = h ** 4 / 12.0
    return P * length ** 3 / (3.0 * E * inertia) + P * length / (kappa * G * h * h)


def first_mode(E, rho=RHO, length=LENGTH, h=H):
    """Angular frequency of the first bending mode (Euler-Bernoulli; the same
    in 2-D up to the plane-strain factor, which the relaxation does not need)."""
    return 1.875104 ** 2 * math.sqrt(E * h ** 4 / 12.0 / (rho * h * h * length ** 4))


def run_beam(N, E, model="cell", protocol="dynamic", tend=3.0, mode="plain", zeta=0.0, dim=3, precision="double"):
    from sphlsm.run import instance
    omega = first_mode(E)
    nparticles = N ** (dim - 1) * (round(LENGTH * (N - 1) / H) + 1)
    gamma = 2.0 * omega * RHO * LENGTH * H ** (dim - 1) / nparticles if protocol == "relax" else 0.0
    lmp = instance(mode, extra=["-var", "N", str(N), "-var", "E", repr(E), "-var", "model", model,
                                "-var", "tramp", "2.0" if protocol == "dynamic" else "0",
                                "-var", "gamma", repr(gamma), "-var", "zeta", repr(zeta), "-var", "prec", precision])
    lmp.file(str(HERE / ("in.beam" if dim == 3 else "in.beam2d")))
    t0 = time.perf_counter()
    steps, history, tip, converged, failure, energy_drift = 0, [], None, None, None, None
    chunk_time = 2 * math.pi / omega / 20.0
    while tip is None:
        nchunk = max(1, int(chunk_time / lmp.extract_global("dt")))
        try:
            lmp.command(f"run {nchunk} pre {'no' if steps else 'yes'} post no")    # in.beam ends after setup
        except Exception as exc:    # an unstable lattice loses its atoms: report it, do not hide it
            failure = f"t = {history[-1][0] if history else 0.0:.4g} s: {str(exc).splitlines()[0]}"
            break
        steps += nchunk
        t, d = lmp.get_thermo("time"), lmp.extract_variable("defl")
        history.append((t, d, lmp.extract_variable("etot"), lmp.extract_variable("eel")))
        if protocol == "dynamic" and t >= tend:
            late = [h[1] for h in history if h[0] >= tend - 0.5]
            tip = sum(late) / len(late)
            hold = [h for h in history if h[0] >= 2.0]    # constant load: E = KE + E_el - P defl is conserved
            if zeta == 0.0 and len(hold) > 1:
                energy_drift = max(abs(h[2] - hold[0][2]) for h in hold) / max(h[3] for h in hold)
        elif protocol == "relax" and len(history) > 1 and abs(history[-1][1] - history[-2][1]) < 1e-6 * abs(d):
            tip, converged = d, True
        elif protocol == "relax" and t > 20 * 2 * math.pi / omega:
            tip, converged = d, False
    wall = time.perf_counter() - t0
    natoms = lmp.get_natoms()
    lmp.close()
    return {"N": N, "E": E, "model": model, "protocol": protocol, "tip": tip, "steps": steps, "wall_s": wall,
            "particles": natoms, "history": history, "converged": converged, "failure": failure, "zeta": zeta, "dim": dim,
            "energy_drift": energy_drift}


def plots(runs, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    for (model, E, dim), group in sorted(group_by(runs).items()):
        ok = sorted((r for r in group if r["tip"] is not None), key=lambda r: r["N"])
        label = f"{model}{' 2-D' if dim == 2 else ''}, E = {E / 1e6:.0f} MPa"
        style = dict(marker="o" if E < 5e7 else "s", mfc="none" if E > 5e7 else None, ls="-" if E < 5e7 else "--")
        ax.plot([r["N"] for r in ok], [r["tip"] / r["reference"] for r in ok], label=label, **style)
        if model == "cell":
            bx.plot([r["N"] for r in ok], [100 * r["error"] for r in ok], label=label, **style)
    ax.axhline(1.0, color="k", lw=1, ls=":", label="Timoshenko")
    ax.set_xlabel("particles across the section")
    ax.set_ylabel("tip deflection / Timoshenko")
    ax.set_yscale("log")
    ax.legend(fontsize=7)
    ax.set_title("both models")
    for y in (-3, 3):
        bx.axhline(y, color="k", lw=1, ls=":")
    bx.axhline(0, color="k", lw=1)
    bx.set_xlabel("particles across the section")
    bx.set_ylabel("error of the tip deflection (%)")
    bx.set_title("cell model (the 3 % bar dotted)")
    bx.legend(fontsize=7)
    fig.suptitle("Cantilever 0.5 x 0.1 (x 0.1) m, P = 10 N")
    fig.tight_layout()
    fig.savefig(outdir / "beam_deflection.png", dpi=120)
    fig, ax = plt.subplots(figsize=(6, 4))
    for r in runs:
        if r["protocol"] == "dynamic" and r["history"]:
            t, d = [h[0] for h in r["history"]], [h[1] for h in r["history"]]
            ax.plot(t, [1e3 * x for x in d], label=f"{r['model']}, {r['E'] / 1e6:.0f} MPa, N = {r['N']}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("tip deflection (mm)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(outdir / "beam_history.png", dpi=120)


def group_by(runs):
    groups = {}
    for r in runs:
        groups.setdefault((r["model"], r["E"], r.get("dim", 3)), []).append(r)
    return groups


def tolerance(model, N):
    """The issue's bar for the calibrated model (3 % at >= 10 across, stated a
    priori for every level); the paper claims good agreement: 10 %."""
    return 0.03 if model == "cell" else 0.10


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--N", type=int, nargs="+", default=[4])
    ap.add_argument("--E", type=float, nargs="+", default=[1.0e7])
    ap.add_argument("--model", nargs="+", default=["cell"], choices=["cell", "paper"])
    ap.add_argument("--protocol", default="auto", choices=["auto", "dynamic", "relax"])
    ap.add_argument("--zeta", type=float, default=0.0, help="damping ratio of one connection, cell model")
    ap.add_argument("--dim", type=int, default=3, choices=[2, 3], help="2: plane-strain beam, cell model only")
    ap.add_argument("--paper-zeta", type=float, default=0.05,
                    help="damping ratio of one connection, paper model (undamped it has growing modes)")
    ap.add_argument("--paper-max-N", type=int, default=None,
                    help="skip the paper model above this resolution (its time step is ~5x smaller)")
    ap.add_argument("--tend", type=float, default=3.0)
    ap.add_argument("--precision", default="double", choices=["double", "float", "kahan"],
                    help="force accumulation of the bond style (kahan: float with compensated summation)")
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--moduli", action="store_true", help="also measure E_eff and nu_eff of each model")
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--stability", action="store_true",
                    help="also run both models undamped (N = 4, E = 10 MPa, the seed's protocol): energy and survival")
    ap.add_argument("--out", default=None, help="folder for summary.json, beam.json and plots")
    a = ap.parse_args(argv)

    runs, metrics = [], []
    for model in a.model:
        for E in a.E:
            for N in a.N:
                if model == "paper" and a.paper_max_N and N > a.paper_max_N:
                    continue
                protocol = a.protocol if a.protocol != "auto" else ("dynamic" if N <= 6 and model == "cell" else "relax")
                zeta = a.paper_zeta if model == "paper" else a.zeta
                r = run_beam(N, E, model=model, protocol=protocol, tend=a.tend, mode=a.mode, zeta=zeta, dim=a.dim,
                             precision=a.precision)
                r["reference"] = timoshenko(E=E, dim=a.dim)
                r["error"] = r["tip"] / r["reference"] - 1.0 if r["tip"] is not None else None
                runs.append(r)
                metrics.append({"name": f"tip_{model}{'_2d' if a.dim == 2 else ''}_E{E / 1e6:.0f}MPa_n{N}", "value": r["tip"],
                                "reference": r["reference"], "error": r["error"], "tolerance": tolerance(model, N),
                                "pass": r["error"] is not None and abs(r["error"]) <= tolerance(model, N)})
                print(f"{model:>5} E={E:8.2e} N={N:3d} {protocol:>7} zeta {zeta}: " +
                      (f"FAILED at {r['failure']}" if r["failure"] else
                       f"tip {1e3 * r['tip']:8.4f} mm (Timoshenko {1e3 * r['reference']:.4f}, {100 * r['error']:+6.1f} %)")
                      + f", {r['particles']} particles, {r['steps']} steps, {r['wall_s']:.1f} s", flush=True)
        if a.moduli:
            from sphlsm.elastic import measure
            m = measure(E=1.0e7, nu=NU, dim=3, model=model, mode=a.mode)
            e_err, nu_err = float(m["E_error"]), float(m["nu_eff"] / NU - 1.0)
            metrics.append({"name": f"E_eff_{model}", "value": float(m["E_eff"]), "reference": 1.0e7,
                            "error": e_err, "tolerance": 0.01, "pass": abs(e_err) <= 0.01})
            metrics.append({"name": f"nu_eff_{model}", "value": float(m["nu_eff"]), "reference": NU,
                            "error": nu_err, "tolerance": 0.01, "pass": abs(nu_err) <= 0.01})

    if a.stability:
        for model in a.model:
            for N in (4, 6):
                r = run_beam(N, 1.0e7, model=model, protocol="dynamic", tend=a.tend, mode=a.mode, zeta=0.0)
                reached = r["history"][-1][0] if r["history"] else 0.0
                metrics.append({"name": f"undamped_survival_{model}_n{N}_s", "value": reached, "reference": a.tend,
                                "error": reached / a.tend - 1.0, "tolerance": 0.0, "pass": r["failure"] is None})
                if r["energy_drift"] is not None:
                    metrics.append({"name": f"undamped_energy_drift_{model}_n{N}", "value": r["energy_drift"],
                                    "reference": 0.0, "error": r["energy_drift"], "tolerance": 1e-3,
                                    "pass": r["energy_drift"] <= 1e-3})
                print(f"{model} undamped, N = {N}: " + (f"unstable, lost atoms at {r['failure']}" if r["failure"] else
                      f"stable to t = {reached:.3g} s, energy drift over the hold phase {r['energy_drift']:.2e} "
                      "of the elastic energy"), flush=True)

    print(f"\n{'model':>5} {'E (MPa)':>7} {'N':>3} {'protocol':>8} {'particles':>9} {'steps':>8} {'tip (mm)':>9} "
          f"{'Timoshenko':>10} {'error':>7} {'wall (s)':>8}")
    for r in runs:
        tip = f"{1e3 * r['tip']:9.4f}" if r["tip"] is not None else f"{'unstable':>9}"
        err = f"{100 * r['error']:6.1f}%" if r["error"] is not None else f"{'-':>7}"
        print(f"{r['model']:>5} {r['E'] / 1e6:7.0f} {r['N']:3d} {r['protocol']:>8} {r['particles']:9d} {r['steps']:8d} "
              f"{tip} {1e3 * r['reference']:10.4f} {err} {r['wall_s']:8.1f}")
    for m in metrics:
        if m["name"].startswith(("E_eff", "nu_eff")):
            print(f"{m['name']}: {m['value']:.6g} (requested {m['reference']:.6g}, {100 * m['error']:+.2f} %)")
    steps = sum(r["steps"] for r in runs)    # fix nve: one LAMMPS step per time step
    summary = {"case": "beam", "particles": max(r["particles"] for r in runs), "full_steps": steps,
               "lammps_steps": steps, "t_end": max((r["history"][-1][0] for r in runs if r["history"]), default=None),
               "wall_s": sum(r["wall_s"] for r in runs), "metrics": metrics,
               "notes": "Timoshenko with kappa = 5/6; protocols: see examples/beam/beam.py",
               "failures": [f"{r['model']} E={r['E']:.0e} N={r['N']}: {r['failure']}" for r in runs if r["failure"]]}
    if a.out:
        out = Path(a.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").write_text(json.dumps(summary, indent=2, default=lambda o: o.item()))
        (out / "beam.json").write_text(json.dumps(runs, indent=1, default=lambda o: o.item()))
        if a.plots:
            plots(runs, out)
    return summary, runs


if __name__ == "__main__":
    main()

"""Effective elastic moduli of a built lattice: impose homogeneous strains on a
free block, read the stress of its interior, fit an isotropic law.

    python3 -m sphlsm.elastic --E 1e7 --nu 0.3 [--dim 3] [--model cell] [--n 8] [--json out.json]

For each of 6 (3 in 2-D) independent strain states the block is set to
x = x0 + strain (x0 - centre) from its rest positions, the per-atom stress of
the particles at least two cells inside the surface is summed, and
sigma = sum / (count L^dim).  A least-squares fit of
sigma = lambda tr(strain) I + 2 mu strain gives lambda and mu, hence
E = mu (3 lambda + 2 mu)/(lambda + mu) and nu = lambda / (2 (lambda + mu))
(plane strain in 2-D).  The fit also returns the full stiffness in Voigt form
and how far it is from isotropy.
"""

import argparse
import json

import numpy as np

from . import lattice
from .run import kokkos_args

AMPLITUDE = 1.0e-5
VOIGT3 = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
VOIGT2 = [(0, 0), (1, 1), (0, 1)]


def strain_states(dim, amplitude=AMPLITUDE):
    """Independent symmetric strains: unit normal strains and unit shears."""
    pairs = VOIGT3 if dim == 3 else VOIGT2
    states = []
    for a, b in pairs:
        s = np.zeros((3, 3))
        s[a, b] = s[b, a] = amplitude
        states.append(s)
    return states


def commands(E, nu, dim=3, n=8, L=0.01, model="cell", rho=1000.0):
    """LAMMPS commands for the measurement and the names of the variables
    holding the summed interior stress (6 per strain state) and the count."""
    block = lattice.block((n, n, n if dim == 3 else 1), L=L, materials=[f"material * E {E} nu {nu} rho {rho}"],
                          model=model, dim=dim)
    c = 0.5 * (n - 1) * L
    deep = " ".join(f"1.9 {n - 3 + 0.1}" if d < dim else "INF INF" for d in range(3))
    cmds = block + ["run 0", f"region deep block {deep} units lattice", "group deep region deep",
                    "fix ref all store/state 0 x y z", "compute st all stress/atom NULL bond",
                    "compute sum deep reduce sum c_st[1] c_st[2] c_st[3] c_st[4] c_st[5] c_st[6]",
                    "thermo_style custom step c_sum[1]", "variable count equal count(deep)"]
    names = ["count"]
    for m, strain in enumerate(strain_states(dim)):
        for d, name in enumerate("xyz"):
            terms = "+".join(f"({float(strain[d, k])!r})*(f_ref[{k + 1}]-({c!r}))" for k in range(dim))
            cmds += [f"variable p{name} atom f_ref[{d + 1}]+{terms}"]
        cmds += ["set group all x v_px y v_py" + (" z v_pz" if dim == 3 else ""), "run 0"]
        for k in range(6):
            cmds += [f"variable s{m}_{k} equal $(c_sum[{k + 1}]:%.17g)"]
            names.append(f"s{m}_{k}")
    return cmds, names


def fit(values, E=None, nu=None, dim=3, L=0.01):
    """Fit lambda, mu (and the full Voigt stiffness) to the measured stresses."""
    states = strain_states(dim)
    pairs = VOIGT3 if dim == 3 else VOIGT2
    lammps_order = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]    # stress/atom columns
    volume = values["count"] * L ** dim
    rows, rhs, sig_voigt, eps_voigt = [], [], [], []
    for m, strain in enumerate(states):
        sigma = np.zeros((3, 3))
        for k, (a, b) in enumerate(lammps_order):
            sigma[a, b] = sigma[b, a] = values[f"s{m}_{k}"] / volume
        tr = np.trace(strain[:dim, :dim])
        for a, b in pairs:
            rows.append([tr if a == b else 0.0, 2.0 * strain[a, b]])
            rhs.append(sigma[a, b])
        sig_voigt.append([sigma[a, b] for a, b in pairs])
        eps_voigt.append([strain[a, b] * (1 if a == b else 2) for a, b in pairs])
    (lam, mu), *_ = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)
    C = np.array(sig_voigt).T @ np.linalg.inv(np.array(eps_voigt).T)
    iso = np.zeros_like(C)
    nd = dim
    iso[:nd, :nd] = lam
    iso[np.arange(nd), np.arange(nd)] = lam + 2 * mu
    iso[np.arange(nd, len(pairs)), np.arange(nd, len(pairs))] = mu
    out = {"lambda": lam, "mu": mu, "E_eff": mu * (3 * lam + 2 * mu) / (lam + mu), "nu_eff": lam / (2 * (lam + mu)),
           "C": C.tolist(), "anisotropy": float(np.abs(C - iso).max() / np.abs(C).max()), "dim": dim}
    if E is not None:
        out.update(E=E, nu=nu, E_error=out["E_eff"] / E - 1.0, nu_error=out["nu_eff"] - nu)
    return out


def run_here(mode, cmds, names):
    """The values of the variables `names` after `cmds`, in a LAMMPS instance of this process."""
    from lammps import lammps
    args = ["-nocite", "-log", "none", "-screen", "none"]
    if mode == "kk":
        args += kokkos_args(2)
    lmp = lammps(cmdargs=args)
    lmp.commands_list(cmds)
    values = {name: lmp.extract_variable(name) for name in names}
    lmp.close()
    return values


def measure(E, nu, dim=3, model="cell", n=8, L=0.01, mode="plain", run=run_here):
    """Run the measurement; run(mode, cmds, names) returns the variables' values (default: in this process;
    the tests pass one that runs each job in a process of its own)."""
    cmds, names = commands(E, nu, dim=dim, n=n, L=L, model=model)
    return fit(run(mode, cmds, names), E, nu, dim=dim, L=L)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--E", type=float, required=True)
    ap.add_argument("--nu", type=float, required=True)
    ap.add_argument("--dim", type=int, default=3, choices=[2, 3])
    ap.add_argument("--model", default="cell", choices=["cell", "paper"])
    ap.add_argument("--n", type=int, default=8)
    ap.add_argument("--json")
    a = ap.parse_args()
    out = measure(a.E, a.nu, dim=a.dim, model=a.model, n=a.n)
    print(f"model {a.model}, {a.dim}-D: E_eff = {out['E_eff']:.6g} (requested {a.E:.6g}, {100 * out['E_error']:+.3f} %), "
          f"nu_eff = {out['nu_eff']:.5f} (requested {a.nu}), anisotropy {out['anisotropy']:.2e}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2)


if __name__ == "__main__":
    main()

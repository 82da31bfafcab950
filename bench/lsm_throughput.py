#!/usr/bin/env python3
"""LSM force throughput against LAMMPS' own bond_style harmonic on the same
Cubic-II lattice (two bond types, r0 = L and sqrt(2) L), in the same process,
for both elastic models, and the cost of the volumetric term (cell model,
nu = 0.3 against nu = 1/4, where it is compiled out) and of the precision
modes.

    python3 lsm_throughput.py [--n 21] [--steps 200] [--reps 3] [--out DIR] [--quick]

Connections per second = connections x steps / (Bond time of the run).  Each
variant runs in its own process (one Kokkos configuration per process), ours
and the peer alternate inside it; medians of --reps runs are reported.
Variants: plain 1 rank, plain 2 MPI ranks, /kk with 2 OpenMP threads.
"""

import json
import os
import re
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve()
sys.path.insert(0, str(HERE.parent))

import common  # noqa: E402


def bond_time(logfile):
    """The 'Bond' row (avg time) of the last timing breakdown."""
    rows = re.findall(r"^Bond\s+\|\s+([\d.eE+-]+)\s+\|\s+([\d.eE+-]+)", Path(logfile).read_text(), re.M)
    return float(rows[-1][1])


def worker(n, steps, reps, kk, logdir):
    """Runs inside one process (under mpirun for the 2-rank variant)."""
    sys.path.insert(0, str(HERE.parents[1] / "python"))
    from lammps import lammps
    from sphlsm.lattice import block

    L, k = 0.01, 1.0e5
    styles = {
        "paper": dict(model="paper"),
        "cell": dict(model="cell"),
        "cell_novol": dict(model="cell", materials=["material * E 1.0e7 nu 0.25 rho 1000"]),
        "cell_float": dict(model="cell", bond_style="sphlsm/spring precision float"),
        "cell_kahan": dict(model="cell", bond_style="sphlsm/spring precision kahan"),
        "harmonic": dict(bond_style="harmonic", solid=False,
                         bond_coeffs=[f"bond_coeff 1 {k} {L}", f"bond_coeff 2 {k} {2 ** 0.5 * L}"]),
    }
    args = common.lammps_args(kk)
    out = {name: [] for name in styles}
    nbonds = 0
    for rep in range(reps):
        for name, kw in styles.items():
            log = os.path.join(logdir, f"{name}{rep}.log")
            lmp = lammps(cmdargs=args + ["-log", log])
            for c in block((n, n, n), L=L, **kw):
                lmp.command(c)
            lmp.commands_list(["thermo 0", "run 0", "displace_atoms all random 1e-4 1e-4 1e-4 1234 units box",
                               "timestep 1e-7", "fix nve all nve", "run 0", f"run {steps}"])
            nbonds = lmp.extract_global("nbonds")
            me = lmp.extract_setting("world_rank")
            lib = lmp.lib
            lmp.close()
            if me == 0:
                out[name].append(nbonds * steps / bond_time(log))
    common.finalize(lib)
    return out, nbonds


def variant(label, n, steps, reps, kk=False, ranks=1):
    res = common.run_variant(HERE, ["--n", str(n), "--steps", str(steps), "--reps", str(reps)], kk, ranks)
    return {k: statistics.median(v) for k, v in res["rates"].items()}, res["nbonds"]


def main():
    ap = common.parser(__doc__)
    ap.add_argument("--n", type=int, default=21)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--reps", type=int, default=3)
    a = ap.parse_args()
    if a.worker:
        rates, nbonds = worker(a.n, a.steps, a.reps, a.kk, a.logdir)
        if rates["harmonic"]:
            print(json.dumps({"rates": rates, "nbonds": nbonds}))
        return 0
    if a.quick:
        a.n, a.steps, a.reps = 11, 50, 1
    plain, nb = variant("plain", a.n, a.steps, a.reps)
    mpi, _ = variant("mpi", a.n, a.steps, a.reps, ranks=2)
    kk, _ = variant("kk", a.n, a.steps, a.reps, kk=True)
    unit = "connections/s"
    metrics = []
    for label, r in (("plain_1rank", plain), ("plain_2ranks", mpi), ("kk_2threads", kk)):
        peer = "harmonic_kk" if label.startswith("kk") else "harmonic"
        for model in ("cell", "paper"):
            metrics.append({"name": f"{model}_{label}_vs_{peer}", "ours": r[model], "peer": r["harmonic"], "unit": unit})
        # costs as ratios against the default cell model in the same process
        metrics.append({"name": f"cell_volumetric_term_{label}", "ours": r["cell"], "peer": r["cell_novol"], "unit": unit})
        for prec in ("float", "kahan"):
            metrics.append({"name": f"cell_{prec}_vs_double_{label}", "ours": r[f"cell_{prec}"], "peer": r["cell"],
                            "unit": unit})
    for model in ("cell", "paper"):
        metrics.append({"name": f"{model}_kk_2threads_vs_plain_2ranks", "ours": kk[model], "peer": mpi[model], "unit": unit})
    common.write(a.out, {"bench": "lsm_throughput", "machine": common.machine(),
                         "lattice": f"{a.n}^3 = {a.n ** 3} particles, {nb} connections", "steps": a.steps,
                         "reps": a.reps, "metrics": metrics})
    return 0


if __name__ == "__main__":
    sys.exit(main())

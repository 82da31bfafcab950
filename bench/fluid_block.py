"""The fluid bench's block (bench/fluid.py) and the loop time of a run's log, for the benches that run it
(fluid.py, paired.py): a periodic block of n^3 water particles at dp = 0.01 m, support 3 dp, a small
velocity field, ours (pair_style sphlsm/fluid + fix sphlsm/integrate) or the peer (LAMMPS' sph/taitwater +
fix sph)."""

import re
from pathlib import Path

DP, RHO0, C0 = 0.01, 1000.0, 20.0


def loop_time(logfile):
    rows = re.findall(r"^Loop time of ([\d.eE+-]+) on \d+ procs for (\d+) steps", Path(logfile).read_text(), re.M)
    return float(rows[-1][0]), int(rows[-1][1])


def block(n, peer, pair_args="viscosity laminar 1e-6", integ_args="xsph 0.5"):
    common = ["units si", "dimension 3", "boundary p p p", "atom_modify map array", f"lattice sc {DP}",
              f"region box block 0 {n} 0 {n} 0 {n}"]
    vel = ["variable vx atom 0.01*sin(2*PI*y/$(lz))", "variable vy atom 0.01*cos(2*PI*z/$(lz))",
           "velocity all set v_vx v_vy 0.0 units box"]
    cut = 3 * DP
    if peer:
        return (["atom_style sph"] + common + ["create_box 1 box", "create_atoms 1 box", f"mass 1 {RHO0 * DP ** 3}",
                f"set group all sph/rho {RHO0}", f"pair_style sph/taitwater", f"pair_coeff * * {RHO0} {C0} 1e-3 {cut}",
                "comm_modify vel yes", f"neighbor {0.1 * cut} bin"] + vel + ["fix sph all sph", "timestep 1e-5"])
    return (["atom_style atomic"] + common + ["create_box 1 box", "create_atoms 1 box", f"mass 1 {RHO0 * DP ** 3}",
            "fix rho all property/atom d_rho ghost yes", f"set group all d_rho {RHO0}",
            f"pair_style sphlsm/fluid {cut / 2!r} {pair_args}", f"pair_coeff * * {RHO0} {C0}", "comm_modify vel yes",
            f"neighbor {0.1 * cut} bin"] + vel + [f"fix sph all sphlsm/integrate dt 2e-5 {integ_args}"])

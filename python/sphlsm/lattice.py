"""LAMMPS input for Cubic-II lattice blocks (6 axial + 12 face-diagonal
connections per interior particle), built with create_bonds many."""

import math


def block(n=(4, 4, 4), L=0.01, newton="on", ntypes=1, types_by_x=None, materials=None,
          solid_args="", model="cell", correction=True, comm_vel=True, mass="rho",
          bond_style="sphlsm/spring", bond_coeffs=None, solid=True, dim=3):
    """Commands for an n[0] x n[1] x n[2] particle block of spacing L (SI units).

    materials: list of 'material ...' strings for fix sphlsm/solid (default one
    material E=1e7 nu=0.3 rho=1000 for all types).  types_by_x: list of
    (xmin_in_L, type) to paint slabs with other atom types.  mass='rho' sets
    per-type masses rho L^3; 'lumped' uses rmass and fix sphlsm/solid mass lumped.
    model: 'cell' (calibrated, default) or 'paper' (the seed's, with or without
    its local correction).  dim=2 builds a square lattice (n[2] ignored).
    """
    nx, ny, nz = n
    rho = 1000.0
    if materials is None:
        materials = [f"material * E 1.0e7 nu 0.3 rho {rho}"]
    if dim == 2:
        nz, zbox, zbody, perbond, lat, bnd = 1, "-0.5 0.5", "-0.01 0.01", 8, "sq", "f f p"
    else:
        zbox, zbody, perbond, lat, bnd = f"-2 {nz + 1}", f"-0.01 {nz - 1 + 0.01}", 18, "sc", "f f f"
    cmds = [
        "units si",
        f"dimension {dim}",
        f"boundary {bnd}",
        "atom_style bond",
        "atom_modify map array",
        f"newton {newton}",
        f"lattice {lat} {L}",
        f"region box block -2 {nx + 1} -2 {ny + 1} {zbox}",
        f"create_box {ntypes} box bond/types 2 extra/bond/per/atom {perbond} extra/special/per/atom {perbond}",
        f"region body block -0.01 {nx - 1 + 0.01} -0.01 {ny - 1 + 0.01} {zbody}",
        "create_atoms 1 region body",
    ]
    for xmin, t in types_by_x or []:
        cmds += [f"region paint{t} block {xmin - 0.01} INF INF INF INF INF", f"set region paint{t} type {t}"]
    if mass == "lumped":
        cmds += ["fix rm all property/atom rmass ghost yes", f"set group all mass {rho * L ** dim}"]
    cmds += [f"mass * {rho * L ** dim}"]    # per-type masses too: data files need them
    cmds += [
        f"pair_style zero {1.5 * L}",
        "pair_coeff * *",
        f"neighbor {0.1 * L} bin",
        "reset_atoms id sort yes",    # the same IDs on any number of ranks (after pair_style: ghosts' reach)
        "special_bonds lj/coul 0 1 1",
        f"bond_style {bond_style}",
        *(bond_coeffs or [f"bond_coeff 1 {L}", f"bond_coeff 2 {math.sqrt(2.0) * L!r}"]),
        f"create_bonds many all all 1 {0.99 * L} {1.01 * L}",
        f"create_bonds many all all 2 {1.40 * L} {1.42 * L}",
        "special_bonds lj/coul 1 1 1",
    ]
    # ghosts must hold the corners of cells owned across a subdomain boundary
    # (one spacing L); LAMMPS asks for 1.5 times the longest bond (sqrt(2) L)
    cmds += [f"comm_modify cutoff {2.3 * L}" + (" vel yes" if comm_vel else "")]
    if solid:
        opts = [f"model {model}"] + ([] if correction else ["correction no"])
        opts += ["mass lumped"] if mass == "lumped" else []
        cmds += [f"fix solid all sphlsm/solid {' '.join(materials)} {' '.join(opts)} {solid_args}".rstrip()]
    return cmds


def connection_counts(a, b, c):
    """Closed-form axial and face-diagonal connection counts of an a x b x c block."""
    axial = (a - 1) * b * c + a * (b - 1) * c + a * b * (c - 1)
    diag = 2 * ((a - 1) * (b - 1) * c + (a - 1) * b * (c - 1) + a * (b - 1) * (c - 1))
    return axial, diag


def perturb(amplitude, seed=4711, velocity=0.0, dim=3):
    """Commands that displace every atom randomly (independent of the domain
    decomposition) and optionally give a smooth velocity field."""
    az = amplitude if dim == 3 else 0.0
    cmds = [f"displace_atoms all random {amplitude} {amplitude} {az} {seed} units box"]
    if velocity:
        cmds += [f"variable vx atom {velocity}*sin(300*y+1)",
                 f"variable vy atom {velocity}*cos(200*z+300*x)",
                 f"variable vz atom {velocity}*sin(250*x+2)",
                 "velocity all set v_vx v_vy " + ("v_vz" if dim == 3 else "NULL") + " units box"]
    return cmds

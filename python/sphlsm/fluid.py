"""LAMMPS input for SPH fluid blocks and walls (pair_style sphlsm/fluid)."""


def smoothing_length(dp, dim=3, coefh=1.2):
    """DualSPHysics' choice: h = coefh sqrt(dim) dp."""
    return coefh * (dim ** 0.5) * dp


def box(n, dp, dim=3, periodic=True, rho0=1000.0, c0=20.0, h=None, extra_types=0, viscosity="laminar 1e-6",
        pair_args="", atom_style="atomic"):
    """Commands for a block of n[0] x n[1] (x n[2]) fluid particles of spacing
    dp filling a box (periodic by default), with d_rho = rho0 and the pair
    style set up.  Types 2.. (extra_types) get the same fluid properties."""
    h = h or smoothing_length(dp, dim)
    nz = n[2] if dim == 3 else 1
    bnd = ("p p p" if periodic else "f f f") if dim == 3 else ("p p p" if periodic else "f f p")
    zbox = f"0 {nz}" if dim == 3 else "-0.5 0.5"
    ntypes = 1 + extra_types
    cmds = [
        "units si",
        f"dimension {dim}",
        f"boundary {bnd}",
        f"atom_style {atom_style}",
        "atom_modify map array",
        f"lattice {'sc' if dim == 3 else 'sq'} {dp}",
        f"region box block 0 {n[0]} 0 {n[1]} {zbox}",
        f"create_box {ntypes} box",
        "create_atoms 1 box",
        f"mass * {rho0 * dp ** dim}",
        "fix rho all property/atom d_rho ghost yes",
        f"set group all d_rho {rho0}",
        "reset_atoms id sort yes",
        f"pair_style sphlsm/fluid {h!r} viscosity {viscosity} {pair_args}".rstrip(),
        f"pair_coeff * * {rho0} {c0}",
        "comm_modify vel yes",
        f"neighbor {0.1 * h} bin",
    ]
    return cmds

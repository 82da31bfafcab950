"""LAMMPS input for SPH fluid blocks and walls (pair_style sphlsm/fluid)."""

import numpy as np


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
        f"pair_style sphlsm/fluid {h!r} viscosity {viscosity} {pair_args}".rstrip(),
        f"pair_coeff * * {rho0} {c0}",
        "comm_modify vel yes",
        f"neighbor {0.1 * h} bin",
        # the same IDs on any number of ranks; once the pair style sets the ghosts' reach (before it: a warning)
        "reset_atoms id sort yes",
    ]
    return cmds


def tank(width, depth, height, dp, length=None, dim=3, layers=None, rho0=1000.0, g=9.81, c0=None, h=None,
         viscosity="laminar 1e-6", pair_args="", atom_style="atomic", water_width=None, open_top=False,
         walls="dbc"):
    """Commands for water of depth `depth` in a tank `width` wide (x) and
    `height` high (z) (the water only `water_width` wide against the wall at
    x = 0 if given: a dam break), with walls and a floor of boundary particles (type 2,
    DualSPHysics' dynamic boundaries), periodic along y over `length` in 3-D.
    open_top: the domain is shrink-wrapped above (splashes may rise out of the tank).
    walls: "dbc" (DualSPHysics' dynamic boundaries) or "mdbc" (pair_style ...
    boundary mdbc: every wall particle's vector to its ghost node, mirrored
    across the tank's faces at x = 0, x = width and z = 0, in d2_sphlsm_normal).
    Water and boundary particles start in hydrostatic equilibrium:
    rho = rho0 (1 + rho0 g max(H - z, 0)/B)^(1/gamma).
    Returns (commands, info) with h, c0 and the particle layout."""
    h = h or smoothing_length(dp, dim)
    layers = layers or int(-(-2 * h // dp))    # walls as thick as the kernel support
    c0 = c0 or 10.0 * (g * depth) ** 0.5        # Mach number 0.1 for the fastest flow sqrt(g H)
    gamma = 7.0
    B = c0 * c0 * rho0 / gamma
    wall = layers * dp
    ww = water_width or width
    zaxis = "z" if dim == 3 else "y"
    if dim == 3:
        length = length or 4 * dp
        box = f"region box block {-wall} {width + wall} 0 {length} {-wall} {height} units box"
        water = f"region water block 0 {ww} 0 {length} 0 {depth} units box"
        inside = f"region walls block 0 {width} INF INF 0 INF side out units box"
        bnd = "f p fm" if open_top else "f p f"
    else:
        box = f"region box block {-wall} {width + wall} {-wall} {height} -0.5 0.5 units box"
        water = f"region water block 0 {ww} 0 {depth} -0.5 0.5 units box"
        inside = f"region walls block 0 {width} 0 INF INF INF side out units box"
        bnd = "f fm p" if open_top else "f f p"
    cmds = [
        "units si", f"dimension {dim}", f"boundary {bnd}", f"atom_style {atom_style}", "atom_modify map array",
        f"lattice {'sc' if dim == 3 else 'sq'} {dp} origin 0.5 0.5 {0.5 if dim == 3 else 0.0}", box,
        "create_box 2 box", water, "create_atoms 1 region water", inside,
        "create_atoms 2 region walls", f"mass * {rho0 * dp ** dim}",
        "fix rho all property/atom d_rho ghost yes",
        # fluid and boundary particles alike (as DualSPHysics does), rho0 above the water
        f"variable rho0 atom {rho0}*(1+{rho0 * g}*({depth}-{zaxis})*({zaxis}<{depth})*(x<{ww})/{B})^(1/{gamma})",
        "set group all d_rho v_rho0",
        f"pair_style sphlsm/fluid {h!r} viscosity {viscosity} {pair_args}{' boundary mdbc' if walls == 'mdbc' else ''}"
        .rstrip(),
        f"pair_coeff 1 1 {rho0} {c0}", f"pair_coeff 2 2 {rho0} {c0} boundary",
        "comm_modify vel yes", f"neighbor {0.1 * h} bin",
        "group water type 1", "group walls type 2",
    ]
    if walls == "mdbc":
        cmds += box_normals("walls", [(0.0, width), None, (0.0, None)] if dim == 3 else [(0.0, width), (0.0, None)])
        cmds += mdbc_neighbor_limits(dim)
    elif walls != "dbc":
        raise ValueError(f"walls must be dbc or mdbc, got {walls!r}")
    cmds += ["reset_atoms id sort yes"]    # once the pair style is set up (as in box())
    return cmds, {"h": h, "c0": c0, "layers": layers, "B": B}


def mdbc_neighbor_limits(dim):
    """neigh_modify limits for boundary mdbc: a wall particle's list reaches 2h past its ghost node, up to
    about 4 000 fluid neighbours in 3-D (LAMMPS' default 'one' is 2000)."""
    return ["neigh_modify one 8000 page 160000"] if dim == 3 else []


def box_normals(group, ranges):
    """Commands that give the boundary particles of `group` outside a box their vectors to their ghost nodes
    for pair_style sphlsm/fluid boundary mdbc: n = 2 (p - x), p the point of the box nearest x, so that the node
    x + n is x mirrored across the nearest face (across the edge at a corner, as DualSPHysics' normals of a
    box).  ranges: per axis x, y, z a (lo, hi) pair, None on an open side, or None for an axis without walls
    (periodic, or the third axis in 2-D).  d2_sphlsm_normal is created."""
    cmds = ["fix sphlsm_normal all property/atom d2_sphlsm_normal 3"]
    for col, (coord, rng) in enumerate(zip("xyz", ranges), start=1):
        terms = []
        for bound, cmp in zip(rng or (), ("<", ">")):
            if bound is not None:
                terms.append(f"({coord}{cmp}{bound!r})*({bound!r}-{coord})")
        if terms:
            cmds += [f"variable sphlsm_n{coord} atom 2*({'+'.join(terms)})",
                     f"set group {group} d2_sphlsm_normal[{col}] v_sphlsm_n{coord}"]
    return cmds


def inside_box_normals(x, lo, hi, faces):
    """Ghost-node vectors of the particles at x inside a solid block lo..hi (an obstacle in the water): mirrored
    across the nearest of `faces` ((axis, 0 for lo or 1 for hi) pairs: the faces the water touches); zero for
    particles outside the block."""
    x = np.asarray(x, dtype=float)
    n = np.zeros_like(x)
    inside = np.all((x > np.asarray(lo)) & (x < np.asarray(hi)), axis=1)
    planes = [(axis, (lo, hi)[side][axis]) for axis, side in faces]
    dist = np.stack([np.abs(x[:, axis] - at) for axis, at in planes], axis=1)
    nearest = np.argmin(dist, axis=1)
    for k, (axis, at) in enumerate(planes):
        pick = inside & (nearest == k)
        n[pick, axis] = 2.0 * (at - x[pick, axis])
    return n


def set_normals(lmp, normals):
    """Give every atom a new ghost-node vector: normals(x, type, n) -> N x 3 array from the positions, types and
    present vectors of the atoms in ID order (IDs 1..N, atom_modify map array; d2_sphlsm_normal must exist).
    Collective over MPI ranks."""
    import ctypes
    n = lmp.get_natoms()
    x = np.ctypeslib.as_array(lmp.gather("x", 1, 3)).reshape(n, 3)
    t = np.ctypeslib.as_array(lmp.gather("type", 0, 1)).reshape(n)
    now = np.ctypeslib.as_array(lmp.gather("d2_sphlsm_normal", 1, 3)).reshape(n, 3)
    v = np.ascontiguousarray(normals(x, t, now), dtype=np.float64).reshape(3 * n)
    lmp.scatter("d2_sphlsm_normal", 1, 3, v.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))

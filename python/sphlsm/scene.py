"""Scenes as LAMMPS data files: fluid blocks with holes where bodies are, and
one writer for bodies, walls, rotors and fluid together (atom_style bond)."""

import numpy as np


def lattice_block(lo, hi, dp):
    """Sites of the cubic lattice of spacing dp at integer multiples of dp inside [lo, hi] (n x 3):
    bodies built on the same lattice (sphlsm.whale) fit into it site for site."""
    axes = [np.arange(np.ceil(a / dp - 1e-9), np.floor(b / dp + 1e-9) + 1) * dp for a, b in zip(lo, hi)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def fluid_block(lo, hi, dp, bodies=(), clearance=None):
    """Fluid sites of the block [lo, hi] without those closer than `clearance` (default 0.9 dp) to any
    particle of `bodies` (arrays n x 3): the holes where bodies are, one spacing around them."""
    from scipy.spatial import cKDTree
    x = lattice_block(lo, hi, dp)
    clearance = 0.9 * dp if clearance is None else clearance
    for b in bodies:
        if len(b):
            d, _ = cKDTree(b).query(x, distance_upper_bound=clearance)
            x = x[~np.isfinite(d)]
    return x


def write_data(path, lo, hi, x, types, ntypes, masses, bonds=None, bond_kinds=None, nbond_types=0,
               title="SPH-LSM scene (python/sphlsm/scene.py)"):
    """A LAMMPS data file (atom_style bond, one molecule): atoms x (n x 3) of types `types` (1-based), the
    box [lo, hi], `masses` per type (ntypes values), and bonds (pairs of 0-based atom indices, m x 2) of
    types `bond_kinds` (1-based)."""
    x, types = np.asarray(x, dtype=float), np.asarray(types, dtype=int)
    bonds = np.zeros((0, 2), dtype=int) if bonds is None else np.asarray(bonds)
    with open(path, "w") as fh:
        fh.write(f"{title}\n\n{len(x)} atoms\n{len(bonds)} bonds\n{ntypes} atom types\n{nbond_types} bond types\n\n")
        for k, a in enumerate("xyz"):
            fh.write(f"{lo[k]:.10g} {hi[k]:.10g} {a}lo {a}hi\n")
        fh.write("\nMasses\n\n")
        fh.writelines(f"{t + 1} {m:.10g}\n" for t, m in enumerate(masses))
        fh.write("\nAtoms # bond\n\n")
        ids = np.arange(1, len(x) + 1)
        np.savetxt(fh, np.column_stack([ids, np.ones(len(x)), types, x]), fmt="%d %d %d %.10g %.10g %.10g")
        if len(bonds):
            fh.write("\nBonds\n\n")
            np.savetxt(fh, np.column_stack([np.arange(1, len(bonds) + 1), bond_kinds, bonds + 1]), fmt="%d")

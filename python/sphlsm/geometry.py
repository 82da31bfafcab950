"""Geometry of lattice bodies for checks: which points lie inside a body
as its particles move (the simplices between them, piecewise linear)."""

import numpy as np


def body_cells(x0):
    """Simplices (triangles, tetrahedra) that tile the body at its start positions x0 (n x dim); the
    same simplices at the current positions are the deformed body, piecewise linear between its particles."""
    from scipy.spatial import Delaunay
    cells = Delaunay(x0, qhull_options="QJ").simplices    # QJ: the lattice's cocircular points, joggled
    vol = np.abs(np.linalg.det(x0[cells[:, 1:]] - x0[cells[:, :1]]))
    return cells[vol > 1e-6 * vol.max()]                  # without the flat ones joggling leaves


def inside(points, xb, cells):
    """How many of the points lie inside the deformed body: in a simplex of `cells` at positions xb."""
    lo, hi = xb.min(axis=0), xb.max(axis=0)
    p = points[((points >= lo) & (points <= hi)).all(axis=1)]
    if len(p) == 0:
        return 0
    v0 = xb[cells[:, 0]]
    edges = np.transpose(xb[cells[:, 1:]] - v0[:, None, :], (0, 2, 1))    # columns: edges from vertex 0
    lam = np.einsum("sij,psj->psi", np.linalg.inv(edges), p[:, None, :] - v0[None])
    return int(((lam >= -1e-9).all(axis=-1) & (lam.sum(axis=-1) <= 1 + 1e-9)).any(axis=1).sum())

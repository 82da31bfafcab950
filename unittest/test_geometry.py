"""sphlsm.geometry: points inside a deforming lattice body (the checks of
the coupled examples and the hard cases rely on it)."""

import math

import numpy as np
import pytest

from sphlsm.geometry import body_cells, inside


@pytest.mark.parametrize("dim", [2, 3])
def test_inside_a_bent_body(dim):
    n, L = 9, 0.025
    x0 = np.stack(np.meshgrid(*[np.arange(n) * L] * dim, indexing="ij"), -1).reshape(-1, dim)
    cells = body_cells(x0)
    vol = np.abs(np.linalg.det(x0[cells[:, 1:]] - x0[cells[:, :1]])).sum() / math.factorial(dim)
    assert vol == pytest.approx(((n - 1) * L) ** dim, rel=1e-12)    # the cells tile the body
    xb = x0.copy()
    xb[:, 0] += 0.03 * np.sin(np.pi * x0[:, 1] / 0.2)               # bent: x shifts by 0.03 at mid-height
    mid = [0.1] * (dim - 1)
    pts = np.array([[0.1] + mid, [-0.01] + mid, [0.01] + mid, [0.205] + mid, [0.225] + mid, [0.235] + mid])
    assert [inside(p[None], xb, cells) for p in pts] == [1, 0, 0, 1, 1, 0]
    assert inside(pts, xb, cells) == 3

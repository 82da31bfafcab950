"""Independent numpy implementation of the lattice spring force of the seed
(Eqs. 5-10, as documented in doc/sphlsm_model.rst), for tests."""

import numpy as np


def lsm_forces(x, v, types, bonds, r0, weight, kglobal, bglobal, correction=True):
    """Forces [N,3] and total energy.  x, v: [N,3] by atom ID; types: [N];
    bonds: [M,3] (bond type, id1, id2), 1-based ids; r0, weight: per bond
    type (index 0 unused); kglobal, bglobal: [ntypes+1, 3]."""
    bt, i, j = bonds[:, 0], bonds[:, 1] - 1, bonds[:, 2] - 1
    d = x[i] - x[j]
    r = np.linalg.norm(d, axis=1)
    n = d / r[:, None]
    cos = np.abs(n)
    if correction:
        s = np.zeros_like(x)
        np.add.at(s, i, cos)
        np.add.at(s, j, cos)
    else:
        s = np.ones_like(x)
    w = 0.5 * np.asarray(weight)[bt][:, None]
    K = w * (kglobal[types[i]] * s[i] + kglobal[types[j]] * s[j])
    B = w * (bglobal[types[i]] * s[i] + bglobal[types[j]] * s[j])
    dl = r - np.asarray(r0)[bt]
    vn = np.sum((v[i] - v[j]) * n, axis=1)
    f = -(K * dl[:, None] + B * vn[:, None]) * n
    F = np.zeros_like(x)
    np.add.at(F, i, f)
    np.add.at(F, j, -f)
    energy = 0.5 * np.sum(dl ** 2 * np.sum(K * n ** 2, axis=1))
    return F, energy, s

"""sphlsm.whale (issue #6, first part): the minke whale's shape and lattice,
its tissues by depth and connections, and a data file LAMMPS reads with the
elastic model."""

import math

import numpy as np
import pytest

import harness
from sphlsm import whale

LENGTH, L = 7.0, 0.1


@pytest.fixture(scope="module")
def body():
    return whale.build(LENGTH, L)


def test_mass_and_shape(body):
    x, tissue, pairs, kind, d = body
    assert 4000 < whale.minke_mass(LENGTH) < 5000                   # adults 6.9-7.4 m, 4-5 t
    assert whale.profile(1 / 3) == pytest.approx(1.0)
    # the lattice holds the body of revolution's volume within 10 % (plus flukes and flippers)
    volume = len(x) * L ** 3
    assert volume == pytest.approx(whale.minke_mass(LENGTH) / 1000.0, rel=0.15)
    # largest girth about a third of the length from the snout
    body_only = np.abs(x[:, 1]) <= whale.max_radius(LENGTH)        # without the flippers' tips
    xs, area = np.unique(np.round(x[body_only, 0] / L), return_counts=True)    # cross-section in particles
    widest = xs[area >= 0.95 * area.max()] * L                      # the lattice makes a plateau of it
    assert abs(widest.mean() / LENGTH - 1 / 3) < 0.05
    span = x[x[:, 0] > 0.9 * LENGTH, 1]
    assert span.max() - span.min() > 0.12 * LENGTH    # the flukes (span 0.26 length; a coarse lattice loses the thin tips)
    assert np.abs(x[:, 1]).max() > 1.2 * whale.max_radius(LENGTH)   # the flippers


def test_tissues_by_depth(body):
    x, tissue, pairs, kind, d = body
    counts = np.bincount(tissue, minlength=3)
    assert (counts > 0).all()
    t_skin, t_blub = whale.layer_thicknesses(L)
    assert t_skin == 0.5 * L and t_blub == L                          # thickened at this spacing
    assert d[tissue == 0].max() <= t_skin < d[tissue == 1].min()
    assert d[tissue == 2].min() > t_skin + t_blub
    # every surface particle (fewer than 6 axial neighbours) is skin
    axial = np.bincount(pairs[kind == 1].ravel(), minlength=len(x))
    assert (tissue[axial < 6] == 0).all()


def test_connections(body):
    x, tissue, pairs, kind, d = body
    r = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    assert np.allclose(r[kind == 1], L) and np.allclose(r[kind == 2], math.sqrt(2) * L)
    degree = np.bincount(pairs.ravel(), minlength=len(x))
    assert degree.max() == 18 and degree.min() >= 6     # Cubic-II: 6 axial + 12 diagonal; a cube corner has 6


def test_lammps_reads_it(tmp_path):
    x, tissue, pairs, kind, _ = whale.build(LENGTH, 0.35)
    whale.write_data(tmp_path / "whale.data", x, tissue, pairs, kind, 0.35)
    cmds = ["units si", "atom_style bond", "atom_modify map array", "boundary f f f",
            f"read_data {tmp_path}/whale.data extra/bond/per/atom 2 extra/special/per/atom 20",
            "pair_style zero 0.6", "pair_coeff * *", "bond_style sphlsm/spring", "bond_coeff 1 0.35",
            f"bond_coeff 2 {math.sqrt(2) * 0.35!r}", "special_bonds lj/coul 1 1 1", "comm_modify vel yes cutoff 0.9",
            "fix solid all sphlsm/solid material 1*2 E 1.8e7 nu 0.45 rho 1100 material 3*4 E 5e5 nu 0.45 rho 930 "
            "material 5*6 E 8.5e8 nu 0.3 rho 1000", "variable nb equal bonds", "variable n equal atoms", "run 0"]
    res = harness.run("plain", cmds, variables=["nb", "n"]).check()
    assert res.variables["n"] == len(x) and res.variables["nb"] == len(pairs)

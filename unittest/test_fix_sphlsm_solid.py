"""fix sphlsm/solid: lattice statistics, global constants (seed Eqs. 11-16),
lumped masses, time step (Eq. 25), restart and bad input."""

import math

import numpy as np
import pytest

import harness
from harness import lattice, solid


def test_connection_counts(mode):
    a, b, c = 5, 4, 3
    res = harness.run(mode, lattice.block((a, b, c)) + ["run 0"], atoms=["x"], bonds=True).check()
    bonds = res["bonds"]
    axial, diag = lattice.connection_counts(a, b, c)
    assert np.sum(bonds[:, 0] == 1) == axial == 133
    assert np.sum(bonds[:, 0] == 2) == diag == 196
    interior = 1 + np.argmin(np.linalg.norm(res["x"] - np.array([2, 1, 1]) * 0.01, axis=1))
    assert np.sum((bonds[:, 1] == interior) | (bonds[:, 2] == interior)) == 18
    assert len({tuple(sorted(p)) for p in bonds[:, 1:]}) == len(bonds)    # no duplicates


def hand_constants(a, b, c, L, E, nu, lam=1.0):
    """Seed Eqs. 11-16 by hand for an a x b x c particle block."""
    n_p = a * b * c
    n_ax, n_d = lattice.connection_counts(a, b, c)
    ncube = (a - 1) * (b - 1) * (c - 1)
    V = ncube * L ** 3
    suml2 = n_ax * L ** 2 + n_d * 2 * L ** 2
    x = n_d / (12.0 * n_p)
    eps = L / (x * math.sqrt(2.0) * L)
    k0 = lam * 3 * E / (suml2 / (eps * V) * (1 - 2 * nu))
    nv = np.array([a - 1, b - 1, c - 1], float)
    kg = 0.5 * np.array([nv[0] * k0 / nv[2] + nv[0] * k0 / nv[1],
                         nv[1] * k0 / nv[0] + nv[1] * k0 / nv[2],
                         nv[2] * k0 / nv[0] + nv[2] * k0 / nv[1]])
    return dict(npart=n_p, naxial=n_ax, ndiag=n_d, ncube=ncube, volume=V, suml2=suml2, epsilon=eps,
                spacing=L, nvx=nv[0], nvy=nv[1], nvz=nv[2]), k0, kg


def test_global_constants(mode):
    a, b, c, L = 5, 3, 2, 0.02
    E, nu, rho, zeta, lam = 2.0e7, 0.3, 1100.0, 0.2, 0.7
    mats = [f"material 1 E {E} nu {nu} rho {rho} damping {zeta}",
            f"material 2 E {2 * E} nu 0.25 rho {rho}"]
    cmds = lattice.block((a, b, c), L=L, ntypes=2, types_by_x=[(3, 2)], materials=mats, model="paper",
                         solid_args=f"lambda {lam}") + solid.output_variables(2) + ["run 0"]
    res = harness.run(mode, cmds, variables=solid.variable_names(2)).check()
    stats, kg, bg = solid.tables(res, 2)
    want, k0, kg1 = hand_constants(a, b, c, L, E, nu, lam)
    for name, value in want.items():
        assert stats[name] == pytest.approx(value, rel=1e-12), name
    assert kg[1] == pytest.approx(kg1, rel=1e-12)
    _, _, kg2 = hand_constants(a, b, c, L, 2 * E, 0.25, lam)
    assert kg[2] == pytest.approx(kg2, rel=1e-12)
    # damping: b = zeta 2 sqrt(k0 m / 2) with m = rho L^3, then Eqs. 14-16 as for k
    b0 = zeta * 2 * math.sqrt(k0 * rho * L ** 3 / 2)
    assert res.variables["c_1_4"] == pytest.approx(b0, rel=1e-12)
    assert bg[1] == pytest.approx(kg1 * b0 / k0, rel=1e-12)
    assert np.all(bg[2] == 0.0)


def test_lumped_masses(mode):
    a, b, c, L, rho = 4, 3, 3, 0.01, 1000.0
    cmds = lattice.block((a, b, c), L=L, mass="lumped") + ["run 0"]
    res = harness.run(mode, cmds, atoms=["mass", "x"]).check()
    m, x = res["mass"], res["x"]
    ncube = (a - 1) * (b - 1) * (c - 1)
    assert m.sum() == pytest.approx(rho * ncube * L ** 3, rel=1e-13)
    idx = np.rint(x / L).astype(int)
    nb = np.array([a - 1, b - 1, c - 1])
    on_boundary = ((idx == 0) | (idx == nb)).sum(axis=1)       # 0 interior ... 3 corner
    expected = rho * L ** 3 / 2.0 ** on_boundary
    assert m == pytest.approx(expected, rel=1e-13)


def test_restart_keeps_constants(tmp_path):
    """Constants come from the lattice at the first run; a restart of a deformed
    (rotated) body must reuse them, not recompute them."""
    a, b, c = 5, 3, 3
    rfile = tmp_path / "solid.restart"
    first = lattice.block((a, b, c), model="paper") + solid.output_variables(1) + [
        "run 0", "displace_atoms all rotate 0 0 0 0 0 1 30 units box", f"write_restart {rfile}"]
    r1 = harness.run("plain", first, variables=solid.variable_names(1)).check()
    again = ["atom_modify map array", f"read_restart {rfile}",
             "fix solid all sphlsm/solid material * E 1.0e7 nu 0.3 rho 1000 model paper",
             "comm_modify vel yes"] + solid.output_variables(1) + ["run 0"]
    r2 = harness.run("plain", again, variables=solid.variable_names(1)).check()
    for name in solid.variable_names(1)[:-1]:
        assert r2.variables[name] == r1.variables[name], name
    # recomputing on the rotated body would have failed the lattice check
    fresh = lattice.block((a, b, c), model="paper")
    fresh = fresh[:-1] + ["displace_atoms all rotate 0 0 0 0 0 1 30 units box", fresh[-1], "run 0"]
    r3 = harness.run("plain", fresh)
    assert "not on an axis-aligned cubic lattice" in r3.error


@pytest.mark.parametrize("material, message", [
    ("material * E 1e7 nu 0.5 rho 1000", "nu (Poisson's ratio) must be in (-1, 0.5), got 0.5"),
    ("material * E 1e7 nu 0.7 rho 1000", "got 0.7"),
    ("material * E 0 nu 0.3 rho 1000", "E (Young's modulus) must be > 0, got 0"),
    ("material * E -5 nu 0.3 rho 1000", "must be > 0, got -5"),
    ("material * E 1e7 nu 0.3 rho 0", "rho (density) must be > 0, got 0"),
    ("material * E 1e7 nu 0.3 rho 1000 damping -1", "damping (damping ratio) must be >= 0, got -1"),
    ("material * E 1e7 rho 1000", "needs E, nu and rho (missing: nu)"),
    ("material * E 1e7 nu 0.3 rho 1000 lambda 0", "lambda must be > 0, got 0"),
    ("material * E 1e7 nu 0.3 rho 1000 ct -1", "ct must be > 0, got -1"),
    ("material * E 1e7 nu 0.3 rho 1000 mass heavy", "mass must be 'lumped' or 'keep', got heavy"),
    ("material * E 1e7 nu 0.3 rho 1000 colour red", "Unknown fix sphlsm/solid keyword colour"),
    ("material 7 E 1e7 nu 0.3 rho 1000", "Numeric index 7 is out of bounds"),
    ("lambda 2", "needs at least one 'material"),
])
def test_bad_material_input(material, message):
    cmds = lattice.block((3, 3, 3))[:-1] + [f"fix solid all sphlsm/solid {material}", "run 0"]
    res = harness.run("plain", cmds)
    assert res.error is not None and message in res.error, res.error


def test_damping_needs_ghost_velocities():
    cmds = lattice.block((3, 3, 3), comm_vel=False,
                         materials=["material * E 1e7 nu 0.3 rho 1000 damping 0.1"]) + ["run 0"]
    res = harness.run("plain", cmds)
    assert "requires 'comm_modify vel yes'" in res.error


def test_lumped_needs_rmass():
    cmds = lattice.block((3, 3, 3), solid_args="mass lumped") + ["run 0"]
    res = harness.run("plain", cmds)
    assert "mass lumped requires per-atom masses" in res.error


def test_type_without_material():
    cmds = lattice.block((4, 3, 3), ntypes=2, types_by_x=[(2, 2)])[:-1] + [
        "group one type 1", "fix solid one sphlsm/solid material 1 E 1e7 nu 0.3 rho 1000", "run 0"]
    res = harness.run("plain", cmds)
    assert "atom type 2 is in a lattice connection but has no material" in res.error


def test_requires_spring_bond_style():
    cmds = [c.replace("bond_style sphlsm/spring", "bond_style harmonic") for c in lattice.block((3, 3, 3))]
    cmds = [c.replace("bond_coeff 1 0.01", "bond_coeff 1 1.0 0.01") for c in cmds]
    cmds = [c if not c.startswith("bond_coeff 2") else "bond_coeff 2 1.0 0.0141421" for c in cmds] + ["run 0"]
    res = harness.run("plain", cmds)
    assert "Fix sphlsm/solid requires bond_style sphlsm/spring" in res.error


def test_not_3d():
    res = harness.run("plain", lattice.block((4, 4, 1)) + ["run 0"])
    assert "needs a 3-D body at least one cell thick" in res.error

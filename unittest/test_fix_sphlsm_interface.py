"""fix sphlsm/interface: the reassignment rule on hand-built configurations
(just inside / just outside the support 2h, across an MPI boundary, boundary
particles as triggers or not), the force on SPH-LSM particles = F_SPH + F_LSM
with no SPH term between two SPH-LSM particles, conservation in a closed
coupled box, plain vs /kk vs 2 ranks, bad input."""

import math

import numpy as np
import pytest

import harness
from harness.coupled import closed_box

H = 0.012            # smoothing length: support 2h = 0.024
RHO0, C0, GAMMA = 1000.0, 20.0, 7.0
RHO_S = 2000.0
NU = 1.0e-3


def wendland_grad(r, h):
    q = r / h
    a = 21 / (16 * math.pi * h ** 3)
    return a * (-5 * q) * (1 - q / 2) ** 3 / h


def tait(rho):
    return C0 ** 2 * RHO0 / GAMMA * ((rho / RHO0) ** GAMMA - 1)


# ---------------------------------------------------------------------------
# the rule: types 1 fluid, 2 LSM, 3 SPH-LSM, 4 boundary

def rule_case(near="", newton="on"):
    """A fluid particle at x = -0.001 (rank 0 of 2), solid particles at
    distance 2h (1 -/+ 1e-6) from it at x > 0 (rank 1), one SPH-LSM particle
    far from everything, one solid particle next to a boundary particle only."""
    s = 2 * H
    c30, s30 = math.cos(math.pi / 6), math.sin(math.pi / 6)
    xf = (-0.001, 0.0, 0.0)
    atoms = [
        (1, xf),                                                       # 1 fluid
        (2, (xf[0] + s * (1 - 1e-6), 0.0, 0.0)),                       # 2 LSM, just inside
        (2, (xf[0] + s * (1 + 1e-6) * c30, s * (1 + 1e-6) * s30, 0.0)),  # 3 LSM, just outside
        (3, (0.08, 0.0, 0.0)),                                         # 4 SPH-LSM, far: back to LSM
        (4, (-0.08, 0.0, 0.0)),                                        # 5 boundary
        (2, (-0.08 + 0.5 * s, 0.0, 0.0)),                              # 6 LSM near the boundary only
        (3, (xf[0] + 0.5 * s, -0.5 * s, 0.0)),                         # 7 SPH-LSM, inside: stays
    ]
    cmds = ["units si", "dimension 3", "boundary f f f", "atom_style atomic", "atom_modify map array",
            f"newton {newton}", "processors * 1 1",
            "region box block -0.1 0.1 -0.05 0.05 -0.05 0.05 units box", "create_box 4 box"]
    cmds += [f"create_atoms {t} single {x} {y} {z} units box" for t, (x, y, z) in atoms]
    cmds += ["fix p all property/atom rmass d_rho ghost yes", "set group all mass 0.001",
             f"set group all d_rho {RHO0}", "mass * 0.001",
             "comm_modify vel yes", f"pair_style sphlsm/fluid {H}", "pair_coeff * *", f"pair_coeff 1 1 {RHO0} {C0}",
             f"pair_coeff 3 3 {RHO0} {C0} solid {RHO_S}", f"pair_coeff 4 4 {RHO0} {C0} boundary",
             f"fix iface all sphlsm/interface 2 3 {near}".rstrip(),
             *[f"variable n{k} equal f_iface[{k}]" for k in (1, 2, 3, 4)],
             "run 0"]
    return cmds


@pytest.mark.parametrize("newton", ["on", "off"])
def test_rule(mode, newton):
    res = harness.run(mode, rule_case(newton=newton) + ["info fixes out log"], atoms=["type"],
                      variables=["n1", "n2", "n3", "n4"]).check()
    assert ("style = sphlsm/interface/kk" in res.log) == (mode == "kk")
    assert list(res["type"]) == [1, 3, 2, 2, 4, 3, 3]
    assert [res.variables[f"n{k}"] for k in (1, 2, 3, 4)] == [1, 1, 2, 3]    # fluid, boundary, LSM, SPH-LSM


def test_rule_fluid_only(mode):
    """near fluid: boundary particles do not turn solid particles into SPH-LSM ones."""
    res = harness.run(mode, rule_case(near="near fluid"), atoms=["type"]).check()
    assert list(res["type"]) == [1, 3, 2, 2, 4, 2, 3]


# ---------------------------------------------------------------------------
# forces: a perturbed 2x2x2 lattice cube (types 1 LSM, 2 SPH-LSM) under one
# fluid particle (type 3): its top four are within 2h, the bottom four not

def cube(fluid_at, extra=()):
    L = 0.01
    cmds = ["units si", "dimension 3", "boundary f f f", "atom_style bond", "atom_modify map array",
            f"lattice sc {L}", "region box block -2 3 -2 3 -2 3",
            "create_box 3 box bond/types 2 extra/bond/per/atom 18 extra/special/per/atom 18",
            "region body block -0.01 1.01 -0.01 1.01 -0.01 1.01", "create_atoms 1 region body",
            "mass * 1.0", "reset_atoms id sort yes", "group solid type 1",
            "fix p all property/atom rmass d_rho ghost yes",
            "special_bonds lj/coul 0 1 1", "bond_style sphlsm/spring",
            f"bond_coeff 1 {L}", f"bond_coeff 2 {math.sqrt(2) * L!r}",
            f"comm_modify cutoff {2.3 * L} vel yes", f"pair_style sphlsm/fluid {H} viscosity laminar {NU}", "pair_coeff * *",
            f"pair_coeff 2 2 {RHO0} {C0} solid {RHO_S}", f"pair_coeff 3 3 {RHO0} {C0}",
            f"create_bonds many solid solid 1 {0.99 * L} {1.01 * L}",
            f"create_bonds many solid solid 2 {1.40 * L} {1.42 * L}",
            "special_bonds lj/coul 1 1 1",
            "create_atoms 3 single {} {} {} units box".format(*fluid_at),
            "group fluid type 3",
            "variable r atom 1000+3*id", "set group solid d_rho v_r", f"set group fluid d_rho {RHO0 + 4}",
            "set group fluid mass 0.001", "velocity fluid set 0.02 -0.01 -0.1 units box",
            f"fix solid solid sphlsm/solid material * E 1.0e6 nu 0.3 rho {RHO_S} mass lumped",
            "fix iface all sphlsm/interface 1 2", *extra,
            "run 0 post no",    # the constants come from the undeformed lattice
            "displace_atoms solid random 5e-4 5e-4 5e-4 4711 units box", "run 0"]
    return cmds


def test_force_is_sph_plus_lsm(mode):
    near = harness.run(mode, cube((0.005, 0.005, 0.028)), atoms=["x", "v", "f", "type", "rmass", "d_rho"]).check()
    far = harness.run(mode, cube((-0.019, -0.019, 0.029)), atoms=["f", "type"]).check()
    x, v, m, rho = near["x"], near["v"], near["rmass"], near["d_rho"]
    top = np.flatnonzero(x[:8, 2] > 0.005)
    assert len(top) == 4
    assert list(near["type"][:8]) == [2 if a in top else 1 for a in range(8)]
    assert list(far["type"][:8]) == [1] * 8
    b = 8
    f_sph = np.zeros((9, 3))
    for a in top:    # SPH-LSM particles: SPH with the fluid particle, not with each other
        d = x[a] - x[b]
        r = np.linalg.norm(d)
        grad = wendland_grad(r, H) * d / r
        ma, mb = m[a] * RHO0 / RHO_S, m[b]
        fa = -ma * mb * (tait(rho[a]) / rho[a] ** 2 + tait(rho[b]) / rho[b] ** 2) * grad
        fa += ma * mb * 4 * NU * (d @ grad) / ((rho[a] + rho[b]) * (r * r + 0.01 * H * H)) * (v[a] - v[b])
        f_sph[a] += fa
        f_sph[b] -= fa
    f_lsm = far["f"].copy()
    f_lsm[8] = 0.0
    scale = np.abs(near["f"]).max()
    assert np.abs(f_sph).max() > 1e-3 * scale    # both terms matter
    assert np.abs(near["f"] - (f_lsm + f_sph)).max() <= 1e-10 * scale


# ---------------------------------------------------------------------------
# a closed periodic box: a soft 4x4x4 block in water, moving (harness.coupled)

@pytest.fixture(scope="module")
def closed_plain():
    return harness.run("plain", closed_box(), atoms=["x", "v", "type", "rmass"],
                       variables=["px", "py", "pz", "m", "nb", "nlsm", "nsl"]).check()


def test_closed_box_conserves(mode, closed_plain):
    res = closed_plain if mode == "plain" else harness.run(
        mode, closed_box(), atoms=["x", "v", "type", "rmass"],
        variables=["px", "py", "pz", "m", "nb", "nlsm", "nsl"]).check()
    m = res["rmass"]
    ms = m[res["type"] != 3].sum()
    p0 = ms * np.array([0.3, -0.2, 0.1])                      # the block's initial momentum
    p = np.array([res.variables[k] for k in ("px", "py", "pz")])
    assert np.abs(p - p0).max() <= 1e-12 * np.abs(p0).max()   # the fluid took momentum, the total kept it
    fluid_p = (m[:, None] * res["v"])[res["type"] == 3].sum(axis=0)
    assert np.abs(fluid_p).max() > 1e-3 * np.abs(p0).max()    # momentum was exchanged
    # lumped masses: rho_s times the block's volume, edge to edge (3 L)^3
    assert res.variables["m"] == pytest.approx(27 * RHO_S * 1e-6 + (1000 - 64) * RHO0 * 1e-6, rel=1e-12)
    assert res.variables["nb"] == 3 * 4 * 4 * 3 + 2 * 3 * 3 * 4 * 3    # Cubic-II connections of 4x4x4
    # the block's 56 surface particles see water, its 8 interior ones (2h = 2.4 L) too
    assert res.variables["nsl"] + res.variables["nlsm"] == 64
    assert res.variables["nsl"] == 64


def test_closed_box_modes_agree(mode, closed_plain):
    if mode == "plain":
        return
    res = harness.run(mode, closed_box(), atoms=["x", "type"]).check()
    assert list(res["type"]) == list(closed_plain["type"])
    assert np.abs(res["x"] - closed_plain["x"]).max() <= 1e-9


# ---------------------------------------------------------------------------
# bad input

@pytest.mark.parametrize("change, message", [
    (("fix iface all sphlsm/interface 2 3", "fix iface all sphlsm/interface 2 3 4"), "types in pairs"),
    (("fix iface all sphlsm/interface 2 3", "fix iface all sphlsm/interface 2 2"), "must be distinct"),
    (("fix iface all sphlsm/interface 2 3", "fix iface all sphlsm/interface 2 9"), "out of range"),
    (("fix iface all sphlsm/interface 2 3", "fix iface all sphlsm/interface 2 3 near all"), "must be 'sph' or 'fluid'"),
    (("fix iface all sphlsm/interface 2 3", "fix iface all sphlsm/interface 1 3"), "LSM type 1 must have no SPH"),
    ((f"pair_coeff 3 3 {RHO0} {C0} solid {RHO_S}", f"pair_coeff 3 3 {RHO0} {C0}"), "needs 'pair_coeff 3 3 rho0 c0 solid"),
    ((f"pair_coeff 3 3 {RHO0} {C0} solid {RHO_S}", f"pair_coeff 3 3 {RHO0} {C0} solid 0"), "solid density must be > 0"),
    ((f"set group all d_rho {RHO0}", "set type 1 d_rho 1000"), "give them the rest density"),
    (("fix p all property/atom rmass d_rho ghost yes", "fix p all property/atom d_rho ghost yes"), "per-atom masses"),
    ((f"pair_style sphlsm/fluid {H}", "pair_style zero 0.024"), "requires pair_style sphlsm/fluid"),
])
def test_bad_input(mode, change, message):
    old, new = change
    cmds = rule_case()
    assert old in cmds
    cmds = [new if c == old else c for c in cmds]
    if new.startswith("pair_style zero"):
        cmds = [c for c in cmds if not c.startswith("pair_coeff ") or c == "pair_coeff * *"]
    if "rmass" not in new and "property/atom" in new:
        cmds = [c for c in cmds if not c.startswith("set group all mass")]
    res = harness.run(mode, cmds)
    assert res.error and message in res.error, res.error

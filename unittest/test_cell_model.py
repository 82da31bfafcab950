"""fix sphlsm/solid model cell (the default): springs assembled per lattice
cell plus a volumetric term per cell (doc/sphlsm_model.rst).  Connection
weights against a hand count, the volumetric force on a dilated cube in
closed form, the patch test, the effective E and nu, parity and restart."""

import math
import re

import numpy as np
import pytest

import harness
from harness import lattice, solid

L = 0.01


def constants(E, nu, L=L):
    mu = E / (2 * (1 + nu))
    kv = E * (4 * nu - 1) / (2 * (1 + nu) * (1 - 2 * nu))
    return mu * L / 4, mu * L / 2, kv    # per cell: axial share, diagonal share, K_v


@pytest.mark.parametrize("atom, partner, weight", [
    ((0, 0, 0), (1, 0, 0), 0.25),    # block edge: 1 cell of 4
    ((1, 0, 0), (1, 1, 0), 0.50),    # block face: 2 cells
    ((1, 1, 0), (2, 1, 0), 0.50),
    ((1, 1, 0), (1, 1, 1), 1.00),    # leaves the face: 4 cells
    ((1, 1, 1), (2, 1, 1), 1.00),    # bulk: 4 cells
    ((0, 0, 0), (1, 1, 0), 0.50),    # face diagonal on the surface: 1 cell of 2
    ((1, 1, 1), (2, 2, 1), 1.00),    # face diagonal in the bulk: 2 cells
])
def test_connection_weights_by_hand(mode, atom, partner, weight):
    """At nu = 1/4 the volumetric term vanishes; moving one particle by a tiny
    delta along a connection then pulls its partner with w k delta, w the
    share of cells holding the connection (k = mu L on both types)."""
    E, nu = 1.0e7, 0.25
    delta = 1e-7 * L
    a, b = np.array(atom), np.array(partner)
    n = (b - a) / np.linalg.norm(b - a)
    cmds = lattice.block((4, 4, 4), L=L, materials=[f"material * E {E} nu {nu} rho 1000"]) + ["run 0"] + [
        f"region mover block {a[0] - 0.1} {a[0] + 0.1} {a[1] - 0.1} {a[1] + 0.1} {a[2] - 0.1} {a[2] + 0.1} units lattice",
        "group mover region mover",
        f"displace_atoms mover move {float(delta * n[0])!r} {float(delta * n[1])!r} {float(delta * n[2])!r} units box", "run 0"]
    res = harness.run(mode, cmds, atoms=["x", "f"]).check()
    ib = np.argmin(np.linalg.norm(res["x"] - b * L, axis=1))
    k = E / (2 * (1 + nu)) * L
    assert res["f"][ib] @ (-n) == pytest.approx(-weight * k * delta, rel=1e-5)


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_volumetric_force_on_dilated_cube(mode, nu):
    """One cube dilated by (1+e): theta = 3e; every corner feels, per axis,
    k_axial L e + K_v L^2 theta / 4 from its three edges and 2 k_diag L e from
    its three face diagonals, pointing inwards."""
    E, e = 1.0e7, 1.0e-3
    cmds = lattice.block((2, 2, 2), L=L, materials=[f"material * E {E} nu {nu} rho 1000"]) + ["run 0"] + [
        f"displace_atoms all ramp x 0 {e * L!r} x 0 {L} units box",
        f"displace_atoms all ramp y 0 {e * L!r} y 0 {L} units box",
        f"displace_atoms all ramp z 0 {e * L!r} z 0 {L} units box",
        "thermo_style custom step ebond", "variable eb equal ebond", "run 0"]
    res = harness.run(mode, cmds, atoms=["x", "f"], variables=["eb"]).check()
    ka, kd, kv = constants(E, nu)
    theta = 3 * e
    fax = ka * L * e + kv * L * L * theta / 4
    per_axis = fax + 2 * kd * L * e
    sign = np.where(res["x"] < 0.5 * L, 1.0, -1.0)    # corners at 0 pulled to +, at L to -
    assert res["f"] == pytest.approx(sign * per_axis, rel=1e-9)
    energy = 12 * 0.5 * ka * (L * e) ** 2 + 12 * 0.5 * kd * (math.sqrt(2) * L * e) ** 2 + 0.5 * kv * L ** 3 * theta ** 2
    assert res.variables["eb"] == pytest.approx(energy, rel=1e-9)


STRAIN = np.array([[1.0, 0.3, -0.2], [0.3, -0.5, 0.4], [-0.2, 0.4, 0.8]]) * 1e-4


def affine(strain, center):
    """displace_atoms commands applying x -> x + strain (x - center)."""
    cmds = []
    for d, name in enumerate("xyz"):
        terms = "+".join(f"({float(strain[d, k])!r})*({c}-({center[k]!r}))" for k, c in enumerate("xyz"))
        cmds += [f"variable d{name} atom {terms}"]
    return cmds + ["variable zero atom 0", "displace_atoms all move v_dx v_dy v_dz units box"]


def test_patch_test(mode):
    """A uniform strain leaves every interior particle force-free and gives
    every interior cell the same stress: the cell model passes the patch test
    to round-off."""
    n = 6
    cmds = (lattice.block((n, n, n), L=L, materials=["material * E 1.0e7 nu 0.3 rho 1000"]) + ["run 0"]
            + affine(STRAIN, [0.025] * 3)
            + ["compute st all stress/atom NULL bond", "compute sm all reduce sum c_st[1]",
               "thermo_style custom step c_sm", "run 0"])
    res = harness.run(mode, cmds, atoms=["x", "f", ("c_st", 6)]).check()
    idx = np.rint(res["x"] / L).astype(int)
    interior = np.all((idx >= 1) & (idx <= n - 2), axis=1)
    deep = np.all((idx >= 2) & (idx <= n - 3), axis=1)
    fscale = np.abs(res["f"]).max()
    assert np.abs(res["f"][interior]).max() <= 1e-10 * fscale
    st = res["c_st"][deep]
    assert np.abs(st - st.mean(axis=0)).max() <= 1e-10 * np.abs(st).max()


def harness_values(mode, cmds, names):
    """sphlsm.elastic.measure's runner: each job in a process of its own (one Kokkos configuration each)."""
    return harness.run(mode, cmds, variables=names).check().variables


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_effective_moduli_3d(mode, nu):
    from sphlsm.elastic import measure
    out = measure(E=1.0e7, nu=nu, dim=3, mode=mode, run=harness_values)
    assert out["E_eff"] == pytest.approx(1.0e7, rel=1e-3)
    assert out["nu_eff"] == pytest.approx(nu, abs=1e-3)


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_effective_moduli_2d(mode, nu):
    """Square lattice, plane strain: k_axial = 2 k_diag per unit thickness
    and the area term reproduce E and nu."""
    from sphlsm.elastic import measure
    out = measure(E=1.0e7, nu=nu, dim=2, mode=mode, run=harness_values)
    assert out["E_eff"] == pytest.approx(1.0e7, rel=1e-3)
    assert out["nu_eff"] == pytest.approx(nu, abs=1e-3)
    assert out["anisotropy"] < 1e-3


def test_patch_test_2d(mode):
    n = 7
    strain = STRAIN.copy()
    strain[2, :] = strain[:, 2] = 0.0
    cmds = (lattice.block((n, n, 1), L=L, dim=2, materials=["material * E 1.0e7 nu 0.45 rho 1000"]) + ["run 0"]
            + affine(strain, [0.03, 0.03, 0.0])
            + ["compute st all stress/atom NULL bond", "compute sm all reduce sum c_st[1]",
               "thermo_style custom step c_sm", "run 0"])
    res = harness.run(mode, cmds, atoms=["x", "f", ("c_st", 6)]).check()
    idx = np.rint(res["x"][:, :2] / L).astype(int)
    interior = np.all((idx >= 1) & (idx <= n - 2), axis=1)
    deep = np.all((idx >= 2) & (idx <= n - 3), axis=1)
    assert np.abs(res["f"][interior]).max() <= 1e-10 * np.abs(res["f"]).max()
    st = res["c_st"][deep]
    assert np.abs(st - st.mean(axis=0)).max() <= 1e-10 * np.abs(st).max()


def cell_block(n=(6, 5, 4), newton="on", dim=3):
    mats = ["material 1 E 1.0e7 nu 0.3 rho 1000 damping 0.3", "material 2 E 4.0e7 nu 0.45 rho 1200 damping 0.1"]
    return (lattice.block(n, L=L, newton=newton, ntypes=2, types_by_x=[(3, 2)], materials=mats, dim=dim,
                          mass="lumped")
            + solid.output_variables(2) + ["run 0"] + lattice.perturb(0.05 * L, velocity=0.05, dim=dim)
            + ["thermo_style custom step ebond", "variable eb equal ebond", "run 0"])


@pytest.fixture(scope="module")
def cell_plain():
    return {(newton, dim): harness.run("plain", cell_block(newton=newton, dim=dim), atoms=["f"],
                                       variables=["eb", "dtlsm"]).check()
            for newton in ("on", "on off") for dim in (2, 3)}


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("newton", ["on", "on off"])
def test_cell_parity(mode, cell_plain, newton, dim):
    """Two materials, lumped masses, damping, a deformed and moving block:
    plain, /kk and 2 ranks agree (1e-10 relative; with newton_bond off the
    ghost corners' forces return through newton_pair's reverse comm)."""
    ref = cell_plain[(newton, dim)]
    res = ref if mode == "plain" else harness.run(mode, cell_block(newton=newton, dim=dim), atoms=["f"],
                                                  variables=["eb", "dtlsm"]).check()
    tol = 1e-12 if mode == "mpi" else 1e-10
    assert np.abs(res["f"] - ref["f"]).max() <= tol * np.abs(ref["f"]).max()
    assert res.variables["eb"] == pytest.approx(ref.variables["eb"], rel=tol)
    assert res.variables["dtlsm"] == pytest.approx(ref.variables["dtlsm"], rel=tol)


def test_newton_off_is_an_error():
    cmds = [c.replace("newton on", "newton off") for c in lattice.block((3, 3, 3))] + ["run 0"]
    res = harness.run("plain", cmds)
    assert "model cell needs 'newton on'" in res.error


def test_restart_and_data_file_keep_cells(tmp_path):
    """Cells travel in restart files and (declared with fix property/atom) in
    data files, so a deformed body can be read back and computed the same."""
    base = cell_block(n=(5, 4, 4))
    r1 = harness.run("plain", base + [f"write_restart {tmp_path}/c.restart", f"write_data {tmp_path}/c.data"],
                     atoms=["f", ("i2_sphlsm_cell", 7)], variables=["eb"]).check()
    assert np.count_nonzero(r1["i2_sphlsm_cell"][:, 0]) == 4 * 3 * 3
    solid_fix = ("fix solid all sphlsm/solid material 1 E 1.0e7 nu 0.3 rho 1000 damping 0.3 "
                 "material 2 E 4.0e7 nu 0.45 rho 1200 damping 0.1 mass lumped")
    tail = [solid_fix, "comm_modify vel yes cutoff 0.023", "thermo_style custom step ebond", "variable eb equal ebond",
            "run 0"]
    r2 = harness.run("plain", ["atom_modify map array", f"read_restart {tmp_path}/c.restart",
                               "fix rm all property/atom rmass ghost yes"] + tail,
                     atoms=["f"], variables=["eb"]).check()
    assert np.abs(r2["f"] - r1["f"]).max() <= 1e-13 * np.abs(r1["f"]).max()
    head = ["units si", "atom_style bond", "atom_modify map array", "bond_style sphlsm/spring",
            "pair_style zero 0.015", "fix rm all property/atom rmass ghost yes",
            "fix cells all property/atom i2_sphlsm_cell 7",
            f"read_data {tmp_path}/c.data fix rm NULL rm fix cells NULL SPHLSM_CELL_solid",
            "special_bonds lj/coul 1 1 1"]
    r3 = harness.run("plain", head + tail, atoms=["f"], variables=["eb"])
    r3.check()
    assert np.abs(r3["f"] - r1["f"]).max() <= 1e-10 * np.abs(r1["f"]).max()


def cell_by_cell(res, dim, consts):
    """Bond forces and energy of the cell model evaluated cell by cell (doc/bond_sphlsm_spring.rst, "The cell
    model"): consts[t] = (k_axial, k_diag, k_vol, b_axial, b_diag) of type t, mixed per cell as the mean of its
    corners'; the reference for the plain form, which evaluates each connection once."""
    nc = 1 << dim
    index = {int(t): k for k, t in enumerate(res["id"])}
    x, v, types = res["x"], res["v"], res["type"].astype(int)
    f = np.zeros_like(x)
    energy = 0.0
    for k, row in enumerate(res["i2_sphlsm_cell"]):
        if row[0] <= 0:
            continue
        corners = [k] + [index[int(t)] for t in row[: nc - 1]]
        ka, kd, kv, ba, bd = np.mean([consts[types[c]] for c in corners], axis=0)
        share = 2 ** (dim - 1)
        theta = sum(np.linalg.norm(x[corners[a]] - x[corners[b]]) - L
                    for a in range(nc) for b in range(a + 1, nc) if bin(a ^ b).count("1") == 1) / (share * L)
        energy += 0.5 * kv * L ** dim * theta ** 2
        fvol = kv * L ** dim * theta / (share * L)
        for a in range(nc):
            for b in range(a + 1, nc):
                kind = bin(a ^ b).count("1")
                if kind > 2:
                    continue
                d = x[corners[a]] - x[corners[b]]
                r = np.linalg.norm(d)
                n = d / r
                kk, bb = (ka, ba) if kind == 1 else (kd, bd)
                dl = r - L * math.sqrt(kind)
                vn = np.dot(v[corners[a]] - v[corners[b]], n)
                fa = -(kk * dl + bb * vn + (fvol if kind == 1 else 0.0)) * n
                f[corners[a]] += fa
                f[corners[b]] -= fa
                energy += 0.5 * kk * dl * dl
    return f, energy


@pytest.mark.parametrize("dim", [2, 3])
def test_connections_once_equal_cells(mode, dim):
    """Each connection evaluated once, with its cells' shares summed, gives the forces and the energy of the
    cells evaluated one by one (two materials, damping, a deformed and moving block; 1e-11 relative)."""
    cols = {"ka": 9, "kd": 10, "kv": 11, "ba": 12, "bd": 13}
    names = [f"m{t}{c}" for t in (1, 2) for c in cols]
    cmds = cell_block(n=(5, 4, 3), dim=dim) + [f"variable m{t}{c} equal f_solid[{t}][{j}]"
                                               for t in (1, 2) for c, j in cols.items()] + ["run 0"]
    res = harness.run(mode, cmds, atoms=["id", "f", "x", "v", "type", ("i2_sphlsm_cell", (1 << dim) - 1)],
                      variables=["eb"] + names).check()
    consts = {t: [res.variables[f"m{t}{c}"] for c in cols] for t in (1, 2)}
    assert consts[2][2] > 0 and consts[1][3] > 0    # a volumetric term and damping are in play
    f, energy = cell_by_cell(res, dim, consts)
    assert np.abs(res["f"] - f).max() <= 1e-11 * np.abs(f).max()
    assert res.variables["eb"] == pytest.approx(energy, rel=1e-11)

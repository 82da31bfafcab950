"""bond_style sphlsm/spring, model paper: the lattice spring force of the seed
(Eqs. 5-10), against a hand-derived cube, an independent numpy
implementation, Newton's third law, torque, energy, time step, newton on/off,
migration, restart and bad input."""

import functools
import math

import numpy as np
import pytest

import harness
from harness import lattice, solid
from harness.reference_lsm import lsm_forces

L = 0.01
SQ2 = math.sqrt(2.0)
paper_block = functools.partial(lattice.block, model="paper")


def deformed_block(n, newton="on", damping=0.0, amplitude=0.05 * L, velocity=0.0, ntypes=1, **kw):
    """A block whose constants are taken at rest (first run 0), then deformed."""
    mats = kw.pop("materials", None) or [f"material * E 1.0e7 nu 0.3 rho 1000 damping {damping}"]
    return (paper_block(n, L=L, newton=newton, ntypes=ntypes, materials=mats, **kw)
            + solid.output_variables(ntypes) + ["run 0"]
            + lattice.perturb(amplitude, velocity=velocity)
            + ["thermo_style custom step ebond", "variable eb equal ebond", "run 0"])


def run_block(mode, n=(5, 4, 4), ntypes=1, **kw):
    cmds = deformed_block(n, ntypes=ntypes, **kw)
    return harness.run(mode, cmds, atoms=["x", "v", "f", "type", "mass"], bonds=True,
                       variables=solid.variable_names(ntypes) + ["eb"]).check()


def reference(res, ntypes=1, correction=True):
    _, kg, bg = solid.tables(res, ntypes)
    r0 = [0.0, L, SQ2 * L]
    w = [0.0, 1.0, 1.0]
    return lsm_forces(res["x"], res["v"], res["type"], res["bonds"], r0, w, kg, bg, correction)


def test_one_cube_stretched_by_hand(mode):
    """2x2x2 cube stretched by strain e along x.  With q = sqrt((1+e)^2 + 1),
    c = (1+e)/q, s = 1/q and dl = L q - sqrt(2) L (the stretch of the x-y and
    x-z face diagonals), every particle has the cosine sums
    S_x = 1 + 2c, S_y = S_z = 1 + s + 1/sqrt(2), and the particles at x = 0,
    y = 0, z = 0 feel f_x = kg_x S_x (L e + 2 dl c), f_y = f_z = kg_y S_y dl s
    (signs flip on the opposite faces)."""
    e = 0.01
    cmds = (paper_block((2, 2, 2), L=L) + solid.output_variables(1) + ["run 0"]
            + [f"displace_atoms all ramp x 0 {e * L} x 0 {L} units box", "run 0"])
    res = harness.run(mode, cmds, atoms=["x", "f"], variables=solid.variable_names(1)).check()
    stats, kg, _ = solid.tables(res, 1)
    assert stats["ncube"] == 1 and stats["naxial"] == 12 and stats["ndiag"] == 12
    q = math.sqrt((1 + e) ** 2 + 1)
    c, s, dl = (1 + e) / q, 1 / q, L * q - SQ2 * L
    S_x, S_y = 1 + 2 * c, 1 + s + 1 / SQ2
    fx = kg[1, 0] * S_x * (L * e + 2 * dl * c)
    fy = kg[1, 1] * S_y * dl * s
    sign = np.where(res["x"] < 0.5 * L, 1.0, -1.0)
    assert res["f"][:, 0] == pytest.approx(sign[:, 0] * fx, rel=1e-12)
    assert res["f"][:, 1] == pytest.approx(sign[:, 1] * fy, rel=1e-12)
    assert res["f"][:, 2] == pytest.approx(sign[:, 2] * fy, rel=1e-12)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_forces_match_reference(mode, newton):
    res = run_block(mode, newton=newton, damping=0.3, velocity=0.05)
    F, energy, _ = reference(res)
    scale = np.abs(F).max()
    assert scale > 0
    assert np.abs(res["f"] - F).max() <= 1e-10 * scale
    assert res.variables["eb"] == pytest.approx(energy, rel=1e-10)


def test_two_materials_average(mode):
    mats = ["material 1 E 1.0e7 nu 0.3 rho 1000 damping 0.1", "material 2 E 5.0e7 nu 0.2 rho 1000 damping 0.4"]
    res = run_block(mode, ntypes=2, types_by_x=[(2, 2)], materials=mats, velocity=0.05)
    F, _, _ = reference(res, ntypes=2)
    assert np.abs(res["f"] - F).max() <= 1e-10 * np.abs(F).max()


def test_without_correction(mode):
    res = run_block(mode, correction=False, damping=0.2, velocity=0.05)
    F, _, _ = reference(res, correction=False)
    assert np.abs(res["f"] - F).max() <= 1e-10 * np.abs(F).max()


def test_newtons_third_law(mode):
    res = run_block(mode, n=(6, 5, 4), damping=0.3, velocity=0.05)
    f = res["f"]
    assert np.abs(f.sum(axis=0)).max() <= 1e-12 * np.abs(f).sum()


def torque(res):
    x, f = res["x"], res["f"]
    com = np.average(x, axis=0, weights=res["mass"])
    tau = np.cross(x - com, f).sum(axis=0)
    return np.linalg.norm(tau), np.linalg.norm(np.cross(x - com, f), axis=1).sum()


def test_torque_of_rotated_body(mode, record_property):
    """The per-direction [K] is not rotation-invariant: a strained body turned
    off the lattice axes feels a net torque.  It vanishes for an isotropic
    constant (no local correction, cubic box: kg_x = kg_y = kg_z)."""
    def strained(rotate, correction):
        cmds = (paper_block((4, 4, 4), L=L, correction=correction) + ["run 0"]
                + ["displace_atoms all ramp x 0 0.0004 x 0 0.03 units box"]
                + ([f"displace_atoms all rotate 0 0 0 1 2 3 {rotate} units box"] if rotate else []) + ["run 0"])
        return torque(harness.run(mode, cmds, atoms=["x", "f", "mass"]).check())
    tau_iso, ref_iso = strained(35.0, correction=False)
    assert tau_iso <= 1e-12 * ref_iso
    tau_axis, ref_axis = strained(0.0, correction=True)
    assert tau_axis <= 1e-12 * ref_axis
    tau_rot, ref_rot = strained(35.0, correction=True)
    rel = tau_rot / ref_rot
    record_property("relative_net_torque_rotated_35deg", rel)
    print(f"\nnet torque of the strained body rotated by 35 deg: |sum r x f| / sum |r x f| = {rel:.3e}")
    assert 1e-6 < rel < 1.0


def test_newton_on_equals_off():
    on = run_block("plain", newton="on", damping=0.3, velocity=0.05)
    off = run_block("plain", newton="off", damping=0.3, velocity=0.05)
    assert np.abs(on["f"] - off["f"]).max() <= 1e-12 * np.abs(on["f"]).max()


def test_time_step_limit(mode):
    res = run_block(mode, damping=0.0)
    _, kg, _ = solid.tables(res, 1)
    F, _, s = reference(res)
    b, i, j = res["bonds"][:, 0], res["bonds"][:, 1] - 1, res["bonds"][:, 2] - 1
    t = res["type"]
    K = 0.5 * (kg[t[i]] * s[i] + kg[t[j]] * s[j])
    m = res["mass"]
    mu = m[i] * m[j] / (m[i] + m[j])
    dt = 0.06 * np.sqrt(np.min(mu / K.max(axis=1)))
    assert res.variables["dtlsm"] == pytest.approx(dt, rel=1e-12)


def test_timestep_keyword_sets_dt(mode):
    cmds = paper_block((4, 4, 4), L=L, solid_args="timestep yes ct 0.05") + solid.output_variables(1) + [
        "variable dtnow equal dt", "fix nve all nve", "run 3"]
    res = harness.run(mode, cmds, variables=["dtnow", "dtlsm"]).check()
    assert res.variables["dtnow"] == pytest.approx(res.variables["dtlsm"], rel=1e-12)
    assert 1e-7 < res.variables["dtnow"] < 1e-4


def test_free_vibration_conserves_momentum_and_energy(mode):
    """Undamped free vibration: momentum stays zero to round-off.  Without the
    local correction and with a cubic bounding box (kg_x = kg_y = kg_z) every
    connection is a central Hookean spring, so the total energy is conserved to
    the accuracy of velocity Verlet."""
    cmds = (paper_block((4, 4, 4), L=L, correction=False, solid_args="timestep yes ct 0.05") + ["run 0"]
            + lattice.perturb(0.02 * L)
            + ["compute ke all ke", "variable etot equal c_ke+ebond", "thermo_style custom step c_ke ebond v_etot",
               "thermo 10", "fix nve all nve", "run 0", "variable e0 equal $(v_etot)", "run 400",
               "variable e1 equal v_etot"])
    res = harness.run(mode, cmds, atoms=["v", "mass"], variables=["e0", "e1"]).check()
    p = (res["v"] * res["mass"][:, None]).sum(axis=0)
    vscale = np.abs(res["v"]).max() * res["mass"].sum()
    assert np.abs(p).max() <= 1e-10 * vscale
    assert res.variables["e1"] == pytest.approx(res.variables["e0"], rel=2e-3)


def test_restart_continues_exactly(tmp_path):
    base = deformed_block((4, 3, 3), damping=0.2, velocity=0.05)
    r1 = harness.run("plain", base + [f"write_restart {tmp_path}/a.restart"], atoms=["f"], bonds=True).check()
    tail = ["fix solid all sphlsm/solid material * E 1.0e7 nu 0.3 rho 1000 damping 0.2 model paper", "comm_modify vel yes", "run 0"]
    r2 = harness.run("plain", ["atom_modify map array", f"read_restart {tmp_path}/a.restart"] + tail,
                     atoms=["f"], bonds=True).check()
    assert np.array_equal(r1["bonds"], r2["bonds"])
    assert np.abs(r2["f"] - r1["f"]).max() <= 1e-13 * np.abs(r1["f"]).max()


def test_data_file_keeps_lattice(tmp_path):
    """write_data/read_data keep connections and coefficients.  The constants of
    a body come from its undeformed lattice, so a deformed data file cannot give
    them back: that is a clear error (restart files carry the constants)."""
    solid_fix = "fix solid all sphlsm/solid material * E 1.0e7 nu 0.3 rho 1000 model paper"
    reread = ["units si", "atom_style bond", "atom_modify map array", "bond_style sphlsm/spring",
              "pair_style zero 0.015", "read_data {}", "special_bonds lj/coul 1 1 1", "comm_modify vel yes", solid_fix]
    rest = paper_block((4, 3, 3)) + ["run 0", f"write_data {tmp_path}/rest.data"]
    r1 = harness.run("plain", rest + ["run 0"], atoms=["f", "x"], bonds=True).check()
    cmds = [c.format(f"{tmp_path}/rest.data") for c in reread] + ["run 0"]
    r2 = harness.run("plain", cmds, atoms=["f", "x"], bonds=True).check()
    assert np.array_equal(r1["bonds"], r2["bonds"])
    assert np.array_equal(r1["x"], r2["x"])
    deformed = deformed_block((4, 3, 3)) + [f"write_data {tmp_path}/deformed.data"]
    harness.run("plain", deformed).check()
    cmds = [c.format(f"{tmp_path}/deformed.data") for c in reread] + ["run 0"]
    r3 = harness.run("plain", cmds)
    assert "not on an axis-aligned cubic lattice" in r3.error and "restart file" in r3.error


@pytest.mark.parametrize("line, message", [
    ("bond_coeff 1 0", "rest length r0 must be > 0, got 0"),
    ("bond_coeff 1 0.01 -1", "weight must be >= 0, got -1"),
    ("bond_coeff 1", "Bond_coeff for sphlsm/spring needs: type r0 [weight]"),
    ("bond_style sphlsm/spring stiff yes", "Unknown bond_style sphlsm/spring keyword stiff"),
])
def test_bad_bond_input(line, message):
    cmds = paper_block((3, 3, 3)) + [line, "run 0"]
    res = harness.run("plain", cmds)
    assert res.error is not None and message in res.error, res.error


def test_needs_solid_fix():
    cmds = paper_block((3, 3, 3))[:-1] + ["run 0"]
    res = harness.run("plain", cmds)
    assert "requires a fix sphlsm/solid that defines the materials" in res.error


@pytest.fixture(scope="module")
def moving_plain():
    return run_moving("plain")


def run_moving(mode):
    """A vibrating block translating at 8 m/s across the middle of the box
    (where 2 ranks split it): atoms migrate, lists are rebuilt, bonds follow."""
    cmds = (paper_block((8, 4, 4), L=L, materials=["material * E 1.0e7 nu 0.3 rho 1000 damping 0.1"],
                          solid_args="timestep yes")
            + ["run 0"] + lattice.perturb(0.02 * L, velocity=0.05)
            + ["velocity all set 8.0 NULL NULL sum yes units box", "fix nve all nve",
               "thermo_style custom step ebond", "variable eb equal ebond", "variable nb equal bonds",
               "run 1000"])
    return harness.run(mode, cmds, atoms=["x", "f"], bonds=True, variables=["eb", "nb"]).check()


def test_bonds_follow_migrating_atoms(mode, moving_plain):
    res = moving_plain if mode == "plain" else run_moving(mode)
    ref = moving_plain
    assert res.variables["nb"] == ref.variables["nb"] == sum(lattice.connection_counts(8, 4, 4))
    assert np.array_equal(np.sort(res["bonds"], axis=0), np.sort(ref["bonds"], axis=0))
    assert res["x"][:, 0].mean() > 0.035 + 0.6 * L    # a lattice plane crossed the mid-plane
    assert np.abs(res["x"] - ref["x"]).max() <= 1e-9 * L
    assert np.abs(res["f"] - ref["f"]).max() <= 1e-8 * np.abs(ref["f"]).max()


def test_clamped_particles_stay_and_hold(mode):
    """A clamp layer (type 2, not integrated) joined by lattice connections holds
    a block pulled sideways: the clamp does not move, the block deflects."""
    cmds = (paper_block((6, 3, 3), L=L, ntypes=2, types_by_x=[(0, 2), (1, 1)],
                          materials=["material * E 1.0e7 nu 0.3 rho 1000 damping 0.5"], solid_args="timestep yes")
            + ["group clamp type 2", "group free type 1", "region end block 4.99 INF INF INF INF INF units lattice",
               "group end region end", "fix pull end addforce 0.0 0.0 -5.0", "fix nve free nve",
               "run 0", "variable z0 equal $(xcm(end,z))", "variable zc equal $(xcm(clamp,z))",
               "run 3000", "variable dz equal v_z0-xcm(end,z)", "variable dzc equal v_zc-xcm(clamp,z)"])
    res = harness.run(mode, cmds, variables=["dz", "dzc"]).check()
    assert abs(res.variables["dzc"]) < 1e-15    # $(...) keeps 15 digits of z0
    assert res.variables["dz"] > 1e-6

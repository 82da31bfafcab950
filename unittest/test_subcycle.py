"""Solid sub-cycling of fix sphlsm/integrate (subcycle yes): a closed box of
water with a soft moving block (harness.coupled).  The momentum exchanged
between fluid and solid balances to round-off; a sub-cycled run agrees with
the single-step run (one step for all at the elastic limit, the seed's
reference mode) within a stated tolerance; plain, /kk and 2 ranks agree."""

import numpy as np
import pytest

import harness
from harness.coupled import closed_box

VARS = ["px", "py", "pz", "nsub", "dt", "t", "dtlsm"]
ATOMS = ["x", "v", "type", "rmass"]
DT_REF = 5.0e-6       # half the elastic limit (Eq. 25: 1.0e-5 s)
DT_SUB = 1.2e-4       # the fluid's own step (C = 0.2: 1.18e-4 s)
T_END = 6.0e-3


def run(mode, dt, sub, steps=None):
    steps = steps or 2 * round(T_END / dt)    # LAMMPS takes two steps per symplectic step
    return harness.run(mode, closed_box(steps=steps, integrate=f"dt {dt} subcycle {sub}"), atoms=ATOMS,
                       variables=VARS).check()


def test_limits(mode):
    """Automatic step: the fluid's, with ceil(dt/dt_LSM) elastic sub-steps."""
    sub = harness.run(mode, closed_box(steps=2, integrate="cfl 0.2 subcycle yes"),
                      variables=["nsub", "dt", "dtlsm"]).check().variables
    one = harness.run(mode, closed_box(steps=2, integrate="cfl 0.2"), variables=["nsub", "dt"]).check().variables
    assert one["nsub"] == 1 and one["dt"] == pytest.approx(sub["dtlsm"], rel=1e-12)
    assert sub["dt"] > 10 * sub["dtlsm"]
    assert sub["nsub"] == np.ceil(sub["dt"] / sub["dtlsm"])


@pytest.fixture(scope="module")
def reference():
    return run("plain", DT_REF, "no")


@pytest.fixture(scope="module")
def subcycled():
    return run("plain", DT_SUB, "yes")


def block_motion(res):
    solid = res["type"] != 3
    return res["x"][solid], res["v"][solid]


def test_momentum_balances(mode, subcycled):
    res = subcycled if mode == "plain" else run(mode, DT_SUB, "yes")
    assert res.variables["nsub"] == np.ceil(DT_SUB / res.variables["dtlsm"]) > 10
    m, v, fluid = res["rmass"], res["v"], res["type"] == 3
    p = np.array([res.variables[k] for k in ("px", "py", "pz")])
    p0 = m[~fluid].sum() * np.array([0.3, -0.2, 0.1])
    p_fluid = (m[fluid, None] * v[fluid]).sum(axis=0)
    assert np.abs(p_fluid).max() > 0.05 * np.abs(p0).max()    # the block pushed the water
    assert np.abs(p - p0).max() <= 1e-12 * np.abs(p0).max()   # what the fluid took, the block gave


def test_agrees_with_single_step(reference, subcycled):
    """Tolerance 0.5 % of the block's displacement, its velocity and the
    fluid's momentum (the held fluid force is a first-order splitting error of
    the coupling).  Measured: 0.013 %, 0.19 %, 0.14 % with 12 sub-steps (a
    single-step run at twice DT_REF differs from DT_REF by 1e-4 %, 0.015 %,
    4e-4 %)."""
    assert reference.variables["t"] == pytest.approx(subcycled.variables["t"], rel=1e-9)
    x_ref, v_ref = block_motion(reference)
    x_sub, v_sub = block_motion(subcycled)
    moved = 0.3742 * T_END                                    # |v0| t
    assert np.abs(x_sub - x_ref).max() <= 0.005 * moved
    assert np.abs(v_sub - v_ref).max() <= 0.005 * np.abs(v_ref).max()
    fluid = reference["type"] == 3
    p_ref = (reference["rmass"][fluid, None] * reference["v"][fluid]).sum(axis=0)
    p_sub = (subcycled["rmass"][fluid, None] * subcycled["v"][fluid]).sum(axis=0)
    assert np.abs(p_sub - p_ref).max() <= 0.005 * np.abs(p_ref).max()


def test_modes_agree(mode, subcycled):
    if mode == "plain":
        return
    res = run(mode, DT_SUB, "yes")
    assert list(res["type"]) == list(subcycled["type"])
    assert np.abs(res["x"] - subcycled["x"]).max() <= 1e-9
    assert np.abs(res["v"] - subcycled["v"]).max() <= 1e-7


def test_errors(mode):
    # a lattice but no fix sphlsm/solid: the bond style asks for it (with no body at all, subcycle yes only
    # warns, as a body may be read in later: test_whale_turbine.py::test_scene_develops_then_releases)
    cmds = [c for c in closed_box(steps=0, integrate="subcycle yes") if not c.startswith("fix solid")]
    res = harness.run(mode, [c for c in cmds if "f_iface" not in c and not c.startswith("fix iface")])
    assert res.error and "requires a fix sphlsm/solid" in res.error
    res = harness.run(mode, closed_box(steps=0, integrate="subcycle maybe"))
    assert res.error and "Expected boolean parameter" in res.error


@pytest.mark.parametrize("split", [20, 21])
def test_restart_continues(mode, tmp_path, split):
    """write_restart after a whole step (20) or between the predictor and the
    corrector (21: v^n, rho^n and the solid's predictor displacement travel in
    the restart file), read_restart, the fixes given again: the run continues
    the uninterrupted trajectory to round-off."""
    total = 40
    whole = harness.run(mode, closed_box(steps=total, integrate="cfl 0.2 subcycle yes"), atoms=ATOMS).check()
    first = closed_box(steps=split, integrate="cfl 0.2 subcycle yes")
    harness.run(mode, first + [f"write_restart {tmp_path}/c.restart"]).check()
    fixes = [c for c in first if c.startswith(("fix solid", "fix iface", "fix sph"))]
    again = ["atom_modify map array", f"read_restart {tmp_path}/c.restart", "fix p all property/atom rmass d_rho ghost yes",
             "comm_modify vel yes", *fixes, f"run {total - split}"]
    res = harness.run(mode, again, atoms=ATOMS).check()
    assert list(res["type"]) == list(whole["type"])
    d = res["x"] - whole["x"]
    d -= 0.1 * np.round(d / 0.1)    # the periodic box is 0.1 wide: the restart may wrap an atom earlier
    assert np.abs(d).max() <= 1e-12
    assert np.abs(res["v"] - whole["v"]).max() <= 1e-9 * np.abs(whole["v"]).max()

"""fix sphlsm/integrate: the symplectic predictor-corrector (two LAMMPS steps
of dt/2 per step), exact free fall, variable time step, plain vs /kk vs 2
ranks on a collapsing water column, restart in the middle of a step, and
bad input."""

import numpy as np
import pytest

import harness
from sphlsm import fluid

DP = 0.02


def column(dim=2, extra=()):
    """A water column (a x 2a) collapsing in a tank, short run."""
    cmds, info = fluid.tank(0.4, 0.2, 0.3, DP, dim=dim, pair_args="delta 0.1", water_width=0.1)
    down = "0 -1 0" if dim == 2 else "0 0 -1"
    cmds += [f"fix gravity water gravity 9.81 vector {down}", "fix sph all sphlsm/integrate xsph 0.5",
             "variable dtsph equal f_sph", "variable dtf equal f_sph[2]", "variable dtc equal f_sph[3]",
             "variable dtn equal dt"] + list(extra)
    return cmds, info


def test_free_fall_is_exact(mode):
    """One particle, no neighbours, gravity: the scheme is exact for constant
    acceleration, x = x0 + v0 t + g t^2 / 2, at every full step."""
    cmds = ["units si", "dimension 3", "boundary f f f", "atom_style atomic", "atom_modify map array",
            "region box block -1 1 -1 1 -1 1 units box", "create_box 1 box",
            "create_atoms 1 single 0.1 0.2 0.3 units box", "mass 1 0.001", "fix rho all property/atom d_rho",
            "set atom 1 d_rho 1000", "velocity all set 0.5 -0.25 0.75 units box",
            "pair_style sphlsm/fluid 0.01", "pair_coeff * * 1000 20", "comm_modify vel yes",
            "fix g all gravity 9.81 vector 0 0 -1", "fix sph all sphlsm/integrate dt 1e-3", "run 20"]
    res = harness.run(mode, cmds, atoms=["x", "v"]).check()
    t = 10 * 1e-3                     # 20 LAMMPS steps = 10 symplectic steps
    want = np.array([0.1 + 0.5 * t, 0.2 - 0.25 * t, 0.3 + 0.75 * t - 0.5 * 9.81 * t * t])
    assert res["x"][0] == pytest.approx(want, rel=1e-13, abs=1e-15)
    assert res["v"][0] == pytest.approx([0.5, -0.25, 0.75 - 9.81 * t], rel=1e-13)


def test_time_step_criteria(mode):
    cmds, info = column(dim=2)
    res = harness.run(mode, cmds + ["run 10"], variables=["dtsph", "dtf", "dtc", "dtn"]).check()
    v = res.variables
    h = info["h"]
    assert v["dtn"] == pytest.approx(0.5 * v["dtsph"], rel=1e-15)          # LAMMPS' step is half of it
    assert v["dtsph"] == pytest.approx(0.2 * min(v["dtf"], v["dtc"], 0.125 * h * h / 1e-6 / 0.2), rel=1e-12)
    assert v["dtc"] <= h / info["c0"] * (1 + 1e-12)                         # c_s >= c0 when compressed


@pytest.fixture(scope="module")
def column_plain():
    cmds, _ = column(dim=2)
    return harness.run("plain", cmds + ["run 300"], atoms=["x", "v", "d_rho"]).check()


def test_modes_agree_on_a_collapsing_column(mode, column_plain):
    cmds, _ = column(dim=2)
    res = column_plain if mode == "plain" else harness.run(mode, cmds + ["run 300"], atoms=["x", "v", "d_rho"]).check()
    ref = column_plain
    assert np.abs(res["x"] - ref["x"]).max() <= 1e-9 * DP
    assert np.abs(res["d_rho"] - ref["d_rho"]).max() <= 1e-9 * 1000
    assert np.abs(ref["v"]).max() > 0.1    # it moved


@pytest.mark.parametrize("split", [150, 151])
def test_restart_continues_exactly(tmp_path, split):
    """A restart after a full step (150) or in the middle of one (151: the
    predictor's state rho^n, v^n travels in the restart file) continues the
    same trajectory."""
    cmds, _ = column(dim=2)
    whole = harness.run("plain", cmds + ["run 300"], atoms=["x", "d_rho"]).check()
    harness.run("plain", cmds + [f"run {split}", f"write_restart {tmp_path}/c.restart"]).check()
    again = ["atom_modify map array", f"read_restart {tmp_path}/c.restart", "fix rho all property/atom d_rho ghost yes",
             "comm_modify vel yes", "group water type 1", "fix gravity water gravity 9.81 vector 0 -1 0",
             "fix sph all sphlsm/integrate xsph 0.5", f"run {300 - split}"]
    res = harness.run("plain", again, atoms=["x", "d_rho"]).check()
    assert np.abs(res["x"] - whole["x"]).max() <= 1e-12 * DP
    assert np.abs(res["d_rho"] - whole["d_rho"]).max() <= 1e-10


@pytest.mark.parametrize("keyword, message", [
    ("xsph 2", "xsph epsilon must be in [0, 1], got 2"),
    ("cfl 0", "cfl must be in (0, 1], got 0"),
    ("dt -1", "dt must be auto or > 0, got -1"),
    ("dtmin 1 dtmax 0.1", "dtmin 1 is larger than dtmax 0.1"),
    ("speed 3", "Unknown fix sphlsm/integrate keyword speed"),
])
def test_bad_input(keyword, message):
    cmds, _ = column(dim=2)
    cmds = [c if not c.startswith("fix sph all") else f"fix sph all sphlsm/integrate {keyword}" for c in cmds]
    res = harness.run("plain", cmds + ["run 0"])
    assert res.error is not None and message in res.error, res.error


def test_time_step_collapse_is_an_error():
    cmds, _ = column(dim=2)
    cmds = [c if not c.startswith("fix sph all") else "fix sph all sphlsm/integrate dtmin 1.0" for c in cmds]
    res = harness.run("plain", cmds + ["run 0"])
    assert "the time step collapsed" in res.error


def test_needs_the_fluid_pair():
    cmds, _ = column(dim=2)
    cmds = [c.replace("pair_style sphlsm/fluid", "pair_style zero 0.05 #") if c.startswith("pair_style") else c
            for c in cmds]
    cmds = [c if not c.startswith("pair_coeff") else "pair_coeff * *" for c in cmds]
    res = harness.run("plain", cmds + ["run 0"])
    assert "requires pair_style sphlsm/fluid" in res.error


@pytest.mark.parametrize("dt, warned", [(1.0e-2, True), (1.0e-6, False)])
def test_fixed_step_above_the_limit_warns(mode, dt, warned):
    """A fixed step is not limited, but one above the limit dt auto would take
    is named at the start, with that limit (the column's is about 1e-4 s)."""
    cmds, _ = column(dim=2)
    cmds = [c if not c.startswith("fix sph all") else f"fix sph all sphlsm/integrate dt {dt}" for c in cmds]
    res = harness.run(mode, cmds + ["run 0"]).check()
    text = f"the fixed step dt {dt:.6g} is larger than the stability limit"
    assert (text in res.log) == warned, res.log[-2000:]
    if warned:
        limit = float(res.log.split("larger than the stability limit ")[1].split()[0])
        assert 1e-5 < limit < 1e-3


# ---------------------------------------------------------------------------
# rotate (linear, wiggle): boundary particles on a prescribed motion (a rotor), with the
# variable time step (fix move cannot: LAMMPS forbids it a changing step)

P, OMEGA = (0.3, 0.15, 0.0), 20.0    # rad/s about z


def rotor(extra=(), integrate="xsph 0.5"):
    """The collapsing column, and a blade of 6 boundary particles in the dry part of the tank."""
    cmds, info = column(dim=2)
    blade = ["region blade block 0.245 0.355 0.145 0.155 -0.5 0.5 units box", "create_atoms 2 region blade",
             f"set region blade d_rho 1000", "group blade region blade"]
    cmds = [c for c in cmds if not c.startswith("fix sph all")]
    cmds = cmds[:cmds.index("group water type 1")] + blade + cmds[cmds.index("group water type 1"):]
    cmds += [f"fix sph all sphlsm/integrate {integrate} rotate blade {P[0]} {P[1]} {P[2]} 0 0 1 {OMEGA}",
             "variable t equal time", *extra]
    return cmds


def rotated(x0, t, spinup=0.0):
    """The exact rotation about P at OMEGA, t after the origin; with a spin-up over `spinup` the angle is
    OMEGA t^2 / (2 spinup) up to it (angular velocity OMEGA t / spinup), OMEGA (t - spinup / 2) after."""
    if spinup and t < spinup:
        theta, w = 0.5 * OMEGA * t * t / spinup, OMEGA * t / spinup
    else:
        theta, w = OMEGA * (t - 0.5 * spinup), OMEGA
    c, s = np.cos(theta), np.sin(theta)
    d = x0 - np.array(P)
    r = np.array(P) + np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)
    v = w * np.stack([-(r[:, 1] - P[1]), r[:, 0] - P[0], np.zeros(len(r))], axis=1)
    return r, v


@pytest.fixture(scope="module")
def blade_start():
    res = harness.run("plain", rotor(["run 0"]), atoms=["x"], variables=["t"]).check()
    blade = (np.abs(res["x"][:, 1] - 0.15) < 0.006) & (res["x"][:, 0] > 0.24) & (res["x"][:, 0] < 0.36)
    assert blade.sum() == 6
    return res["x"], blade


def test_rotate_follows_the_rotation(mode, blade_start):
    """After 200 LAMMPS steps of variable length the blade is where the exact
    rotation puts it at the final time, with the velocity omega x r."""
    x0, blade = blade_start
    res = harness.run(mode, rotor(["run 200"]), atoms=["x", "v"], variables=["t"]).check()
    t = res.variables["t"]
    assert OMEGA * t > 0.2                                  # it turned (more than 11 degrees)
    r, v = rotated(x0[blade], t)
    assert np.abs(res["x"][blade] - r).max() <= 1e-12
    assert np.abs(res["v"][blade] - v).max() <= 1e-10
    water = ~blade & (x0[:, 0] < 0.1) & (x0[:, 1] > 0)
    assert np.abs(res["x"][water] - x0[water]).max() > 1e-3   # the water moved on its own


@pytest.mark.parametrize("spinup", [1.0, 0.004])
def test_rotate_spins_up(mode, blade_start, spinup):
    """spinup TS: the angular velocity ramps linearly from 0 to omega over TS, exactly: after 200 variable
    steps the blade is where the ramped rotation puts it, during the ramp (TS = 1 s) and after it (4 ms)."""
    x0, blade = blade_start
    cmds = [c + f" spinup {spinup}" if c.startswith("fix sph all") else c for c in rotor(["run 200"])]
    res = harness.run(mode, cmds, atoms=["x", "v"], variables=["t"]).check()
    t = res.variables["t"]
    assert (t < spinup) == (spinup == 1.0)
    r, v = rotated(x0[blade], t, spinup)
    assert np.abs(res["x"][blade] - r).max() <= 1e-12
    assert np.abs(res["v"][blade] - v).max() <= 1e-10
    assert np.abs(res["x"][blade] - rotated(x0[blade], t)[0]).max() > 1e-4      # not the unramped rotation


def test_rotate_restart(mode, tmp_path):
    """Restarted between a predictor and a corrector, the rotation goes on from its origin."""
    whole = harness.run(mode, rotor(["run 60"]), atoms=["x", "v"]).check()
    harness.run(mode, rotor(["run 31", f"write_restart {tmp_path}/r.restart"])).check()
    again = ["atom_modify map array", f"read_restart {tmp_path}/r.restart", "fix rho all property/atom d_rho ghost yes",
             "comm_modify vel yes", "group water type 1", "region blade block 0.245 0.355 0.145 0.155 -0.5 0.5 units box",
             "group blade region blade", "fix gravity water gravity 9.81 vector 0 -1 0",
             f"fix sph all sphlsm/integrate xsph 0.5 rotate blade {P[0]} {P[1]} {P[2]} 0 0 1 {OMEGA}", "run 29"]
    res = harness.run(mode, again, atoms=["x", "v"]).check()
    assert np.abs(res["x"] - whole["x"]).max() <= 1e-12
    assert np.abs(res["v"] - whole["v"]).max() <= 1e-9


VEL, AMP, PERIOD = (0.5, -0.2, 0.0), (0.0, 0.01, 0.0), 0.01


def test_linear_and_wiggle_combine_with_the_rotation(mode, blade_start):
    """rotate, linear and wiggle on one group: x = P + R(x0 - P) + V t + A sin(2 pi t/T), exactly,
    and v its derivative, after 200 variable steps (plain, kk, 2 ranks)."""
    x0, blade = blade_start
    motion = (f" linear blade {VEL[0]} {VEL[1]} {VEL[2]}"
              f" wiggle blade {AMP[0]} {AMP[1]} {AMP[2]} {PERIOD}")
    cmds = [c + motion if c.startswith("fix sph all") else c for c in rotor(["run 200"])]
    res = harness.run(mode, cmds, atoms=["x", "v"], variables=["t"]).check()
    t = res.variables["t"]
    assert t > 0.5 * PERIOD                                 # more than half a wiggle
    r, v = rotated(x0[blade], t)
    w = 2 * np.pi / PERIOD
    r = r + np.array(VEL) * t + np.array(AMP) * np.sin(w * t)
    v = v + np.array(VEL) + np.array(AMP) * w * np.cos(w * t)
    assert np.abs(res["x"][blade] - r).max() <= 1e-12
    assert np.abs(res["v"][blade] - v).max() <= 1e-10


@pytest.mark.parametrize("extra, message", [
    (" linear water 1 0 0", "is not the group blade of the other motion keywords"),
    (" wiggle blade 0 0.01 0 0", "wiggle period must be > 0"),
    (" linear blade 1 0", "Illegal fix sphlsm/integrate linear"),
    (" spinup 0", "spinup must be a time > 0"),
])
def test_motion_bad_input(extra, message):
    cmds = [c + extra if c.startswith("fix sph all") else c for c in rotor(["run 0"])]
    res = harness.run("plain", cmds)
    assert res.error is not None and message in res.error, res.error


def test_spinup_needs_rotate():
    cmds = [c.split(" rotate ")[0] + " spinup 0.1" if c.startswith("fix sph all") else c for c in rotor(["run 0"])]
    res = harness.run("plain", cmds)
    assert res.error is not None and "add rotate or drop spinup" in res.error, res.error


@pytest.mark.parametrize("change, message", [
    ("rotate blade", "rotate water"),
    ("rotate blade", "rotate nosuch"),
    (" 0 0 1 ", " 0 0 0 "),
])
def test_rotate_bad_input(change, message):
    old, new = change, message
    cmds = [c.replace(old, new) if c.startswith("fix sph") else c for c in rotor(["run 0"])]
    res = harness.run("plain", cmds)
    want = {"rotate water": "must hold boundary particles", "rotate nosuch": "group nosuch does not exist",
            " 0 0 0 ": "axis must not be zero"}[new]
    assert res.error is not None and want in res.error, res.error

"""Open boundaries (fix sphlsm/inout, issue #32): a uniform stream through an empty 2-D channel (periodic
across) with an inlet and an outlet stays uniform, and as much water leaves as enters, over five
flow-through times; plain / kk / 2 ranks and across a restart; bad input is refused with a message."""

import numpy as np
import pytest

import harness
from sphlsm import fluid

DP, U, RHO0, C0 = 0.01, 1.0, 1000.0, 20.0
NY, W, LD = 10, 5, 20            # particles across; buffer and domain lengths in spacings
T_FLOW = LD * DP / U             # one flow-through time
H = fluid.smoothing_length(DP, 2)


def channel(t_end, extra=(), inout=None, every=10, v_water=U, t_settle=None, restart=None):
    """The channel: inlet buffer [0, W dp], domain [W dp, (W + LD) dp], outlet buffer past it; the buffers
    moving at U, the water between them at v_water; run to t_settle (default: 2 flow-through times, at
    most t_end), then (window()) to t_end.  restart: write this restart file at t_settle and stop."""
    t_settle = min(2 * T_FLOW if t_settle is None else t_settle, t_end)
    cmds = [
        "units si", "dimension 2", "boundary f p p", "atom_style atomic", "atom_modify map array",
        f"lattice sq {DP} origin 0.5 0.5 0",
        f"region box block -2 {2 * W + LD + 2} 0 {NY} -0.5 0.5", "create_box 3 box",
        f"region water block 0 {2 * W + LD} 0 {NY} -0.5 0.5", "create_atoms 1 region water",
        f"region in block INF {W} INF INF INF INF", "set region in type 2",
        f"region out block {W + LD} INF INF INF INF INF", "set region out type 3",
        f"mass * {RHO0 * DP ** 2}", "fix rho all property/atom d_rho ghost yes", f"set group all d_rho {RHO0}",
        "reset_atoms id sort yes", *pair_and_fixes(inout, every),
        f"velocity all set {U} 0 0 units box", "group water type 1", f"velocity water set {v_water} 0 0 units box",
        *extra, f"fix stop all halt 2 v_t >= {t_settle!r} error continue", "run 1000000", "unfix stop"]
    if restart:
        return cmds + [f"write_restart {restart}"]
    return cmds + window(t_end)


def pair_and_fixes(inout=None, every=10):
    x_out = (W + LD) * DP
    inout = inout or (f"fix io all sphlsm/inout fluid 1 inlet 2 0 {W * DP!r} {U} {DP} "
                      f"outlet 3 {x_out!r} {(2 * W + LD) * DP!r} every {every}")
    return [f"pair_style sphlsm/fluid {H!r} viscosity artificial 0.01", f"pair_coeff * * {RHO0} {C0}",
            f"pair_coeff 2 2 {RHO0} {C0} boundary", f"pair_coeff 3 3 {RHO0} {C0} boundary",
            "comm_modify vel yes", f"neighbor {0.1 * H} bin", "fix sph all sphlsm/integrate xsph 0.5", inout,
            "variable t equal time", "variable n equal atoms"]


def window(t_end):
    """From here to t_end, recording at every full step the water's largest deviation from the stream
    (v_du_max: |vx/U - 1| + |vy/U|, v_dr_max: |rho/rho0 - 1|); v_m1..4: the fix's counts at the start,
    v_c1..6 at the end."""
    return [*[f"variable m{k} equal $(f_io[{k}])" for k in range(1, 5)],
            f"variable du atom (type==1)*(abs(vx/{U}-1)+abs(vy/{U}))", f"variable dr atom (type==1)*abs(d_rho/{RHO0}-1)",
            "compute dev all reduce max v_du v_dr", "fix hist all vector 2 c_dev[1] c_dev[2]",
            f"fix stop all halt 2 v_t >= {t_end!r} error continue", "run 1000000",
            *[f"variable c{k} equal f_io[{k}]" for k in range(1, 7)],
            # their values now: reset_atoms re-initialises fix vector, which then holds one row
            "variable du_max equal $(max(f_hist[1]))", "variable dr_max equal $(max(f_hist[2]))",
            "reset_atoms id sort yes"]


COUNTS = ["c1", "c2", "c3", "c4", "c5", "c6", "m1", "m2", "m3", "m4", "t", "n", "du_max", "dr_max"]
ATOMS = ["id", "type", "x", "v", "d_rho"]


def check_uniform(res):
    """The fluid between the buffers: velocity within 1 % of U, density within 1 %, at the end and at every
    full step after the first two flow-through times; mass flux in = out within 0.5 % over that window;
    every atom accounted for; and the water, inlet and outlet particles still one lattice of spacing dp
    (layers exactly dp apart, NY particles each): the inlet's new layers fit what flows in.  (In a uniform
    stream SPH has no force whatever the positions: the lattice check is what sees misplaced layers.)"""
    fl = res["type"] == 1
    assert abs(fl.sum() - NY * LD) <= NY                          # one layer in transit at most
    v = res["v"][fl]
    assert np.abs(v[:, 0] / U - 1).max() < 0.01 and np.abs(v[:, 1] / U).max() < 0.01
    assert np.abs(res["d_rho"][fl] / RHO0 - 1).max() < 0.01
    c = res.variables
    assert c["du_max"] < 0.01 and c["dr_max"] < 0.01
    into, out = c["c3"] - c["m3"], c["c4"] - c["m4"]
    assert into > 0 and abs(into - out) <= 0.005 * into
    assert abs(c["c3"] - c["c4"]) <= 0.005 * c["c3"]               # and over the whole run
    assert c["n"] == NY * (2 * W + LD) + c["c1"] - c["c2"]        # created and deleted account for every atom
    layers, per_layer = np.unique(np.round(res["x"][:, 0] / (1e-6 * DP)), return_counts=True)
    assert np.abs(np.diff(layers) * 1e-6 - 1.0).max() < 1e-5 and (per_layer == NY).all()


def test_uniform_stream_stays_uniform(mode):
    """Five flow-through times: the stream stays uniform and what enters leaves (counts), in every mode."""
    res = harness.run(mode, channel(5 * T_FLOW), atoms=ATOMS, variables=COUNTS).check()
    assert res.variables["t"] >= 5 * T_FLOW
    # some 5 domain-lengths of water passed through
    assert res.variables["c3"] >= 0.98 * 5 * NY * LD
    check_uniform(res)


def test_inlet_drives_water_started_slower(mode):
    """The water between the buffers starts at 0.8 U: the inlet pushes it to the stream and the outlet lets
    it go, within 1 % at every full step from two to five flow-through times, with as much leaving as
    entering.  With artificial viscosity 0.1: the zones reflect sound (a velocity inlet, a pressure outlet),
    and at 0.01 the start-up's sound waves still ring at 12 % after five flow-through times."""
    cmds = [c.replace("viscosity artificial 0.01", "viscosity artificial 0.1")
            for c in channel(5 * T_FLOW, v_water=0.8 * U)]
    res = harness.run(mode, cmds, atoms=ATOMS, variables=COUNTS).check()
    c = res.variables
    assert c["du_max"] < 0.01 and c["dr_max"] < 0.01
    into, out = c["c3"] - c["m3"], c["c4"] - c["m4"]
    assert into > 0 and abs(into - out) <= 0.005 * into
    fl = res["type"] == 1
    assert np.abs(res["v"][fl, 0] / U - 1).max() < 0.01


def test_plain_kk_mpi_agree(mode):
    """The same counts and the same positions (to round-off) in every mode, after two flow-through times."""
    ref = harness.run("plain", channel(2 * T_FLOW), atoms=ATOMS, variables=COUNTS).check()
    got = harness.run(mode, channel(2 * T_FLOW), atoms=ATOMS, variables=COUNTS).check()
    for k in COUNTS:
        assert got.variables[k] == ref.variables[k]
    assert np.array_equal(got["type"], ref["type"])
    assert np.abs(got["x"] - ref["x"]).max() < 1e-9 * DP


def test_restart_continues_the_stream(tmp_path):
    """A run split by write_restart / read_restart at 2 flow-through times gives the counts and positions of
    the straight run at 4."""
    straight = harness.run("plain", channel(4 * T_FLOW), atoms=ATOMS, variables=COUNTS).check()
    harness.run("plain", channel(4 * T_FLOW, restart=tmp_path / "io.restart")).check()
    back = harness.run("plain", ["atom_modify map array", f"read_restart {tmp_path / 'io.restart'}",
                                 "fix rho all property/atom d_rho ghost yes", *pair_and_fixes(),
                                 *window(4 * T_FLOW)], atoms=ATOMS, variables=COUNTS).check()
    for k in COUNTS:
        assert back.variables[k] == straight.variables[k], k
    assert np.array_equal(back["type"], straight["type"])
    assert np.abs(back["x"] - straight["x"]).max() < 1e-9 * DP
    check_uniform(back)


@pytest.mark.parametrize("inout, message", [
    ("fix io all sphlsm/inout inlet 2 0 0.05 1.0 0.01", "needs the fluid type"),
    ("fix io all sphlsm/inout fluid 1", "needs an inlet, an outlet or both"),
    ("fix io all sphlsm/inout fluid 1 inlet 2 0 0.05 -1.0 0.01", "must be > 0"),
    ("fix io all sphlsm/inout fluid 1 inlet 1 0 0.05 1.0 0.01", "must be a boundary type"),
    ("fix io all sphlsm/inout fluid 2 outlet 3 0.25 0.3", "is not a fluid type"),
    ("fix io all sphlsm/inout fluid 1 outlet 3 0.25 0.3 every 3", "must be even"),
])
def test_bad_input(inout, message):
    res = harness.run("plain", channel(0.0, inout=inout))
    assert res.error and message in res.error


def test_kk_on_two_ranks(need_kokkos):
    """The Kokkos form on 2 ranks (1 thread each): the plain form's counts and positions."""
    ref = harness.run("plain", channel(2 * T_FLOW), atoms=ATOMS, variables=COUNTS).check()
    got = harness.run("kk", channel(2 * T_FLOW), atoms=ATOMS, variables=COUNTS, ranks=2).check()
    assert got.nprocs == 2
    for k in COUNTS:
        assert got.variables[k] == ref.variables[k], k
    assert np.abs(got["x"] - ref["x"]).max() < 1e-9 * DP


def test_window_limits_the_inlet():
    """window ylo yhi: the inlet's layers cover that band only (here the lower half: half the atoms per
    layer); the whole box's band gives the default's run exactly."""
    x_out = (W + LD) * DP
    base = f"fix io all sphlsm/inout fluid 1 inlet 2 0 {W * DP!r} {U} {DP} outlet 3 {x_out!r} {(2 * W + LD) * DP!r}"
    ref = harness.run("plain", channel(T_FLOW), atoms=ATOMS, variables=COUNTS).check()
    full = harness.run("plain", channel(T_FLOW, inout=base + f" window 0 {NY * DP!r}"), atoms=ATOMS,
                       variables=COUNTS).check()
    assert all(full.variables[k] == ref.variables[k] for k in COUNTS)
    half = harness.run("plain", channel(T_FLOW, inout=base + f" window 0 {NY // 2 * DP!r}"), atoms=ATOMS,
                       variables=COUNTS).check()
    assert half.variables["c1"] == ref.variables["c1"] // 2 > 0
    made = half["x"][:, 1][half["x"][:, 0] < W * DP]     # the inlet's new atoms: in the lower half only
    assert (made < NY // 2 * DP).sum() == NY // 2 * W

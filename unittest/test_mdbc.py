"""pair_style sphlsm/fluid boundary mdbc (English et al. 2022): a boundary
particle takes the density interpolated, by first-order corrected SPH, at its
ghost node mirrored into the fluid.  The interpolation reproduces a linear
field exactly, so with the fluid's density linear in space every wall
particle whose node has fluid around it must get the field's value at its own
position: to rounding, for a wall at any angle, on a rotating wall whose
ghost-node vectors turn with it, plain, /kk and on 2 MPI ranks (the ghost
nodes reach across the ranks' boundary).  Plus: a dry wall takes rho0, the
keyword survives a restart, missing vectors end in an error that says what to
add, and a hydrostatic tank keeps its floor pressure with mDBC."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import harness

ROOT = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1]))
DP, RHO0, C0 = 0.01, 1000.0, 20.0
H = 1.5 * DP                       # support 2h = 3 dp: three wall layers
NX, NY, LAYERS = 30, 12, 3         # fluid block NX x NY above a wall NX x LAYERS (half-widths in x)
SLOPE, TOP = 0.5, NY * DP          # rho = rho0 (1 + SLOPE (TOP - s)), s the height above the wall's face


def linear_field(s):
    return RHO0 * (1.0 + SLOPE * (TOP - s))


def wall_commands(theta_deg=0.0, fluid_theta_deg=None, pair_extra=""):
    """A 2-D fluid block on a wall of boundary particles (type 2), the wall's face through the origin, the whole
    turned by theta (the fluid by fluid_theta if given); the fluid's density linear in its height above the face;
    each wall particle's ghost-node vector n = -2 s e_n (mirror across the face)."""
    ft = theta_deg if fluid_theta_deg is None else fluid_theta_deg
    cmds = ["units si", "dimension 2", "boundary f f p", "atom_style atomic", "atom_modify map array",
            f"lattice sq {DP} origin 0.5 0.5 0.0",
            f"region box block -40 40 -40 40 -0.5 0.5", "create_box 2 box",
            f"region water block {-NX // 2} {NX // 2} 0 {NY} -0.5 0.5", "create_atoms 1 region water",
            f"region wall block {-NX // 2} {NX // 2} {-LAYERS} 0 -0.5 0.5", "create_atoms 2 region wall",
            f"mass * {RHO0 * DP ** 2}", "group water type 1", "group walls type 2",
            "fix rho all property/atom d_rho ghost yes", "fix nrm all property/atom d2_sphlsm_normal 3",
            f"displace_atoms water rotate 0 0 0 0 0 1 {ft}", f"displace_atoms walls rotate 0 0 0 0 0 1 {theta_deg}"]
    for grp, ang in (("water", ft), ("walls", theta_deg)):
        c, s = math.cos(math.radians(ang)), math.sin(math.radians(ang))
        cmds += [f"variable s_{grp} atom -x*{s!r}+y*{c!r}"]
    c, s = math.cos(math.radians(theta_deg)), math.sin(math.radians(theta_deg))
    cmds += [f"variable rho atom {RHO0}*(1+{SLOPE}*({TOP}-v_s_water))", "set group water d_rho v_rho",
             f"set group walls d_rho {RHO0}",
             f"variable nx atom -2*v_s_walls*{-s!r}", f"variable ny atom -2*v_s_walls*{c!r}",
             "set group walls d2_sphlsm_normal[1] v_nx", "set group walls d2_sphlsm_normal[2] v_ny",
             f"pair_style sphlsm/fluid {H!r} boundary mdbc {pair_extra}".rstrip(),
             f"pair_coeff 1 1 {RHO0} {C0}", f"pair_coeff 2 2 {RHO0} {C0} boundary", "comm_modify vel yes",
             f"neighbor {0.1 * H} bin"]
    return cmds


def wall_state(res, theta_deg):
    """Wall particles' heights s below the face (< 0), positions along it, densities and ghost-node vectors."""
    c, s = math.cos(math.radians(theta_deg)), math.sin(math.radians(theta_deg))
    x = res["x"]
    wall = res["type"] == 2
    along = x[:, 0] * c + x[:, 1] * s
    height = -x[:, 0] * s + x[:, 1] * c
    normal = res["d2_sphlsm_normal"][:, :2]
    return wall, along, height, res["d_rho"], normal


ATOMS = ["x", "type", "d_rho", ("d2_sphlsm_normal", 3)]


@pytest.mark.parametrize("theta", [0.0, 30.0])
def test_linear_field_at_the_wall(mode, theta):
    """Every wall particle away from the wall's ends gets the linear field at its own position, to 1e-10."""
    res = harness.run(mode, wall_commands(theta) + ["run 0"], atoms=ATOMS).check()
    wall, along, height, rho, _ = wall_state(res, theta)
    inner = wall & (np.abs(along) < (NX / 2 - 3) * DP)
    assert inner.sum() == (NX - 6) * LAYERS
    err = np.abs(rho[inner] / linear_field(height[inner]) - 1.0)
    assert err.max() < 1e-10, err.max()
    assert np.all(rho[wall] >= RHO0) and np.all(np.isfinite(rho[wall]))
    assert f"mDBC on {NX * LAYERS} boundary particles" in res.log


def test_dbc_is_not_the_field():
    """The same wall with DBC keeps the densities it was given (rho0): the test above can fail."""
    cmds = [c.replace(" boundary mdbc", "") for c in wall_commands(0.0)]
    res = harness.run("plain", cmds + ["run 0"], atoms=ATOMS).check()
    wall, along, height, rho, _ = wall_state(res, 0.0)
    assert np.allclose(rho[wall], RHO0)
    assert np.abs(linear_field(height[wall]) / RHO0 - 1).min() > 0.05


def test_dry_wall_takes_rest_density():
    """Ghost nodes away from the fluid (the wall turned upside down: vectors point away from the water) have no
    fluid in reach: rho0."""
    cmds = wall_commands(0.0)
    cmds = [c.replace("variable ny atom -2*v_s_walls*", "variable ny atom 2*v_s_walls*") for c in cmds]
    cmds = [c.replace(f"set group walls d_rho {RHO0}", "set group walls d_rho 1050") for c in cmds]
    res = harness.run("plain", cmds + ["run 0"], atoms=ATOMS).check()
    wall, along, height, rho, _ = wall_state(res, 0.0)
    assert np.allclose(rho[wall & (height < -1.6 * DP)], RHO0, rtol=0, atol=1e-12)


def test_rotating_wall(mode):
    """A wall that starts upside down (turned by 180 degrees, its vectors pointing away from the water) and turns
    back by fix sphlsm/integrate rotate in 20 half steps: its vectors turn with it (to 1e-12 of their length), and
    at the end every inner wall particle gets the field (the water is not integrated: it stays)."""
    steps, dt = 20, 1.0e-4
    omega = math.pi / (steps * dt / 2)
    cmds = wall_commands(180.0, fluid_theta_deg=0.0)
    cmds += [f"fix sph walls sphlsm/integrate dt {dt} rotate walls 0 0 0 0 0 1 {omega!r}", f"run {steps}", "run 0"]
    res = harness.run(mode, cmds, atoms=ATOMS).check()
    wall, along, height, rho, normal = wall_state(res, 0.0)
    assert np.abs(height[wall] + 0.5 * DP * np.round(-2 * height[wall] / DP)).max() < 1e-9    # back on the lattice
    expect = np.stack([np.zeros_like(height), -2 * height], axis=1)
    assert np.abs(normal[wall] - expect[wall]).max() < 1e-12 * 2 * LAYERS * DP + 1e-9 * DP
    inner = wall & (np.abs(along) < (NX / 2 - 3) * DP)
    err = np.abs(rho[inner] / linear_field(height[inner]) - 1.0)
    assert err.max() < 1e-9, err.max()


def test_mdbc_needs_its_vectors():
    cmds = [c for c in wall_commands(0.0) if "sphlsm_normal" not in c and "v_nx" not in c and "v_ny" not in c]
    res = harness.run("plain", cmds + ["run 0"])
    assert res.error and "add 'fix ID all property/atom d2_sphlsm_normal 3'" in res.error, res.error


def test_bad_boundary_keyword():
    cmds = [c.replace("boundary mdbc", "boundary mirror") for c in wall_commands(0.0)]
    res = harness.run("plain", cmds)
    assert res.error and "boundary must be dbc or mdbc, got mirror" in res.error, res.error


def test_mdbc_survives_a_restart(tmp_path):
    cmds = wall_commands(0.0) + ["run 0", f"write_restart {tmp_path}/w.restart"]
    first = harness.run("plain", cmds, atoms=ATOMS).check()
    again = ["atom_modify map array", f"read_restart {tmp_path}/w.restart", "fix rho all property/atom d_rho ghost yes",
             "fix nrm all property/atom d2_sphlsm_normal 3", "comm_modify vel yes", "run 0"]
    res = harness.run("plain", again, atoms=ATOMS).check()
    assert "boundary mdbc" in [ln for ln in res.log.splitlines() if ln.startswith("SPH-LSM: pair_style")][-1]
    assert np.array_equal(res["d2_sphlsm_normal"], first["d2_sphlsm_normal"])
    assert np.abs(res["d_rho"] - first["d_rho"]).max() < 1e-9


@pytest.mark.parametrize("walls", ["dbc", "mdbc"])
def test_hydrostatic_floor(tmp_path, walls):
    """The 2-D hydrostatic tank, 3 s at dp 0.05, delta-SPH with Fourtakas' hydrostatic correction (pair_style ...
    hydrostatic): the interior pressure within 2 %, the lowest fluid layer's pressure and the wall's first
    layer's within 3.5 % of the hydrostatic pressure at their heights (measured: +2.5 %, +2.5-2.7 %, either
    wall), and the lowest layer within 0.05 dp of where it started (no gap opens, none closes)."""
    proc = subprocess.run([sys.executable, str(ROOT / "examples/hydrostatic/hydrostatic.py"), "--dp", "0.05",
                           "--dim", "2", "--tend", "3.0", "--walls", walls, "--ddt", "fourtakas", "--out", str(tmp_path)],
                          capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stderr[-2000:]
    m = {x["name"]: x["value"] for x in json.loads((tmp_path / "summary.json").read_text())["metrics"]}
    assert 0.0 < m["pressure_l2_dp0.05"] < 0.02
    assert abs(m["floor_layer_pressure_err_dp0.05"]) < 0.035, m
    assert abs(m["wall_pressure_err_dp0.05"]) < 0.035, m
    assert abs(m["floor_gap_dp_dp0.05"]) < 0.05, m


def test_hydrostatic_needs_delta():
    cmds = [c.replace(" boundary mdbc", " hydrostatic 0 -9.81 0") for c in wall_commands(0.0)]
    res = harness.run("plain", cmds)
    assert res.error and "hydrostatic corrects delta-SPH diffusion: give 'delta d'" in res.error, res.error

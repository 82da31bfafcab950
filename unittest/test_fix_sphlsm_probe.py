"""fix sphlsm/probe: in water at rest the interpolated pressure at a point is
rho0 g (H - z) and the free-surface height along a vertical line is H (2-D
and 3-D tanks, plain/kk/2 ranks); bad input is refused."""

import numpy as np
import pytest

import harness
from sphlsm import fluid

DP, DEPTH, G = 0.02, 0.3, 9.81


def tank(dim, tmp_path, probes=None):
    cmds, info = fluid.tank(0.4, DEPTH, 0.45, DP, dim=dim, g=G, pair_args="delta 0.1", length=8 * DP)
    down = "0 -1 0" if dim == 2 else "0 0 -1"
    if probes is None and dim == 3:
        probes = "point 0.2 0.08 0.1 point 0.2 0.08 0.2 height 0.2 0.08 height 0.31 0.05"
    elif probes is None:
        probes = "point 0.2 0.1 point 0.2 0.2 height 0.2 height 0.31"
    cmds += [f"fix gravity water gravity {G} vector {down}", "fix sph all sphlsm/integrate",
             f"fix probe water sphlsm/probe 10 file {tmp_path}/probes.txt {probes} zrange 0 0.45",
             "variable p1 equal f_probe[1]", "variable p2 equal f_probe[2]", "variable h1 equal f_probe[3]",
             "variable h2 equal f_probe[4]", "run 20"]
    return cmds


@pytest.mark.parametrize("dim", [2, 3])
def test_probes_in_water_at_rest(mode, dim, tmp_path):
    res = harness.run(mode, tank(dim, tmp_path), variables=["p1", "p2", "h1", "h2"]).check()
    v = res.variables
    assert v["p1"] == pytest.approx(1000 * G * (DEPTH - 0.1), rel=0.03)
    assert v["p2"] == pytest.approx(1000 * G * (DEPTH - 0.2), rel=0.03)
    assert v["h1"] == pytest.approx(DEPTH, abs=0.5 * DP)
    assert v["h2"] == pytest.approx(DEPTH, abs=0.5 * DP)
    data = np.loadtxt(tmp_path / "probes.txt")    # written by rank 0
    assert data.shape == (3, 7)    # setup + every 10 of 20 steps: time, 2 pressures, 2 heights, 2 kernel sums
    assert data[-1, 1] == pytest.approx(v["p1"], rel=1e-9)
    # inside the water the fluid's kernel sum is 1 to the lattice's quadrature error
    assert data[:, 5:7] == pytest.approx(1.0, abs=0.03)


def test_no_water_is_no_number(tmp_path):
    """A point the fluid's kernel covers less than the threshold (here one in
    the air, 2 dp above the surface, and one at the surface) reports no
    pressure (NaN) and its kernel sum, as DualSPHysics' MeasureTool reads no
    value there; a point in the water a pressure."""
    probes = f"point 0.2 0.1 point 0.2 {DEPTH + 2 * DP} point 0.2 {DEPTH + 0.5 * DP} height 0.2"
    harness.run("plain", tank(2, tmp_path, probes)).check()
    data = np.loadtxt(tmp_path / "probes.txt")
    assert data.shape == (3, 8)    # time, 3 pressures, 1 height, 3 kernel sums
    p_water, p_air, p_edge, k_water, k_air, k_edge = data[-1, [1, 2, 3, 5, 6, 7]]
    assert np.isfinite(p_water) and k_water == pytest.approx(1.0, abs=0.03)
    assert np.isnan(p_air) and k_air < 0.5
    assert np.isnan(p_edge) == (k_edge < 0.5)


def test_wall_sensor(mode, tmp_path):
    """A wall point on the floor reads the boundary particles' Shepard mean sum V p W / sum V W, computed here
    from their gathered densities (the fluid's point beside it reads the water): between rho0 g H and
    rho0 g (H + 2h), the floor particles' hydrostatic pressures below the face; NaN never, kernel sum beside."""
    probes = "wall 0.2 0.0 point 0.2 0.0"
    cmds = [c.replace("fix probe water", "fix probe all") for c in tank(2, tmp_path, probes)]
    cmds = [c for c in cmds if not c.startswith("variable h")]
    res = harness.run(mode, cmds, atoms=["x", "type", "d_rho"], variables=["p1", "p2"]).check()
    x, t, rho = res["x"], res["type"], res["d_rho"]
    h = fluid.smoothing_length(DP, 2)
    c0 = 10.0 * (G * DEPTH) ** 0.5
    B = c0 * c0 * 1000.0 / 7.0
    r = np.hypot(x[:, 0] - 0.2, x[:, 1])
    near = (t == 2) & (r < 2 * h)
    w = (1.0 - 0.5 * r[near] / h) ** 4 * (2.0 * r[near] / h + 1.0) / rho[near]    # Wendland, up to its norm
    p = B * ((rho[near] / 1000.0) ** 7 - 1.0)
    expect = np.sum(w * p) / np.sum(w)
    assert res.variables["p1"] == pytest.approx(expect, rel=1e-9)
    assert 1000 * G * DEPTH < res.variables["p1"] < 1000 * G * (DEPTH + 2 * h)
    data = np.loadtxt(tmp_path / "probes.txt")
    assert data.shape == (3, 5) and np.all(np.isfinite(data[:, 1]))    # time, 2 pressures, 2 kernel sums


@pytest.mark.parametrize("args, message", [
    ("0 point 0 0", "interval must be > 0, got 0"),
    ("10", "Illegal fix sphlsm/probe command: missing argument"),
    ("10 file x.txt", "needs at least one 'point', 'wall' or 'height'"),
    ("10 point 0.1 0.1 threshold 1.5", "threshold must be in (0, 1), got 1.5"),
    ("10 height 0.1 zrange 1 0", "zrange needs zmin < zmax, got 1 0"),
    ("10 point 0.1 0.1 size 3", "Unknown fix sphlsm/probe keyword size"),
])
def test_bad_input(args, message, tmp_path):
    cmds = tank(2, tmp_path)
    cmds = [c if not c.startswith("fix probe") else f"fix probe water sphlsm/probe {args}" for c in cmds]
    res = harness.run("plain", cmds)
    assert res.error is not None and message in res.error, res.error

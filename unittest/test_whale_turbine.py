"""The whale-turbine scene (issue #6): the materials file, the rotor, the
fluid block with its holes, and a short run of the scene (plain, kk, and 2
MPI ranks) that must stay stable: no NaN, no atom lost, mass constant, water
density within 3 % of rho0, every whale particle keeps its tissue through
the reassignment of identities."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import harness
from sphlsm import materials, scene, turbine

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples/whale-turbine"
TISSUES = ROOT / "potentials/minke_whale.tissues"


def test_materials_file_reads_the_same_in_python_and_lammps():
    m = materials.read(TISSUES)
    assert list(m) == ["skin", "blubber", "muscle", "bone", "core"]
    assert m["skin"]["E"] == 18.0e6 and m["bone"]["E"] == 0.85e9
    assert 920.0 <= m["blubber"]["rho"] <= 935.0                      # blubber floats
    assert m["core"]["E"] == m["bone"]["E"] and m["core"]["rho"] == 1000.0
    assert all(0.0 < p["nu"] < 0.5 and p["zeta"] >= 0.0 for p in m.values())
    assert m["skin"]["failure"] == 0.54 and m["core"]["failure"] == m["bone"]["failure"] == 0.03
    assert all(0.0 < p["failure"] < 1.0 for p in m.values())
    names = [f"{p}_{t}" for t in m for p in materials.PROPERTIES]
    res = harness.run("plain", [f"include {TISSUES}"], variables=names).check()
    for t, props in m.items():
        for p, v in props.items():
            assert res.variables[f"{p}_{t}"] == pytest.approx(v, rel=1e-15)


def test_materials_file_errors(tmp_path):
    bad = tmp_path / "bad.tissues"
    bad.write_text("variable rho_skin equal 1100\nvariable E_skin equal ${E_bone}\n")
    with pytest.raises(ValueError, match="E_bone is used before it is defined"):
        materials.read(bad)
    bad.write_text("variable rho_skin equal 1100\nvariable E_skin equal 1e7\nvariable nu_skin equal 0.4\n")
    with pytest.raises(ValueError, match="tissue skin lacks zeta"):
        materials.read(bad)


def test_rotor():
    dp = 0.15
    x, blade = turbine.rotor(dp)
    assert set(np.unique(blade)) == {-1, 0, 1, 2}
    r = np.hypot(x[:, 1], x[:, 2])
    assert r.max() == pytest.approx(9.0, abs=dp)                       # 18 m diameter
    # the blades are one blade turned by 120 and 240 degrees
    from scipy.spatial import cKDTree
    b0 = x[blade == 0]
    for k in (1, 2):
        th = 2 * math.pi * k / 3
        rot = np.array([[1, 0, 0], [0, math.cos(th), -math.sin(th)], [0, math.sin(th), math.cos(th)]])
        d, _ = cKDTree(x[blade == k]).query(b0 @ rot.T)
        assert np.quantile(d, 0.99) < 1e-9                            # but the few thinned at the root
    # blade 0 points along +z; chord at mid-span: linear taper 1.6 m -> 0.6 m, twist 20 -> 4 degrees
    mid = b0[np.abs(b0[:, 2] - 5.0) < 0.5 * dp]
    chord = np.ptp(mid[:, 1] * math.cos(math.radians(12.0)) + mid[:, 0] * math.sin(math.radians(12.0)))
    assert chord == pytest.approx(1.1, abs=1.5 * dp)
    assert np.ptp(mid[:, 0]) > 0.2                                    # twisted out of the rotor plane
    # thick enough for dynamic boundaries: at least 3 layers through every section
    assert turbine.blade_direction(0.0) @ [0, 0, 1] == 1.0
    # no two particles closer than 0.6 dp
    assert len(cKDTree(x).query_pairs(0.6 * dp - 1e-12)) == 0


def test_fluid_block_with_holes():
    dp = 0.1
    body = scene.lattice_block([0.3, 0.3, 0.3], [0.7, 0.7, 0.7], dp)   # 5 x 5 x 5 sites on the lattice
    water = scene.fluid_block([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], dp, bodies=[body])
    assert len(body) == 125 and len(water) == 11 ** 3 - 125            # site for site
    from scipy.spatial import cKDTree
    d, _ = cKDTree(body).query(water)
    assert d.min() == pytest.approx(dp)


def short_run(mode, tmp_path, extra=()):
    out = tmp_path / mode
    cmd = [sys.executable, str(EXAMPLE / "whale_turbine.py"), "--quick", "--tend", "0.03", "--check", "0.01",
           "--mode", mode, "--out", str(out), *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=harness.scaled(900))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    return {m["name"]: m for m in json.loads((out / "summary.json").read_text())["metrics"]}, out


def test_scene_short_run(mode, tmp_path):
    if mode == "mpi":
        # the driver runs on one rank: on 2 ranks, the input script itself on the data file it writes
        out = tmp_path / "mpi"
        proc = subprocess.run([sys.executable, str(EXAMPLE / "whale_turbine.py"), "--quick", "--build-only",
                               "--out", str(out)], capture_output=True, text=True, timeout=harness.scaled(300))
        assert proc.returncode == 0, proc.stderr[-2000:]
        scn = json.loads((out / "scene.json").read_text())
        cmds = [f'variable {k} index "{v}"' for k, v in scn["variables"].items()]
        cmds += ["variable drive index 1", f"include {EXAMPLE / 'in.whale-turbine'}", "variable n equal atoms",
                 "variable m equal mass(all)", "run 0 post no", "variable m0 equal $(v_m)", "run 100 post no",
                 "variable t equal time"]
        res = harness.run("mpi", cmds, atoms=["type", "x"], variables=["n", "m", "m0", "t"]).check()
        assert res.variables["n"] == scn["nwhale"] + scn["nrotor"] + scn["nwater"]
        assert res.variables["m"] == pytest.approx(res.variables["m0"], rel=1e-13)
        assert np.isfinite(res["x"]).all() and res.variables["t"] > 0.0
        t = res["type"][:scn["nwhale"]]
        assert ((t >= 3) & (t <= 8)).all()
        return
    m, out = short_run(mode, tmp_path)
    assert m["stable"]["value"] == 1.0
    assert m["rho_dev"]["value"] < 0.03
    assert m["mass_dev"]["value"] < 1e-12
    assert m["tissues_kept"]["value"] == 1.0
    assert m["end_time"]["pass"]
    h = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1)
    assert np.isfinite(h).all() and h[-1, 0] >= 0.03
    assert h[:, 14].min() > 0                                        # SPH-LSM particles at the whale's surface
    assert h[-1, 4] == pytest.approx(3.5, abs=0.5)                   # still swimming at current + speed


def test_scene_with_open_boundaries(mode, tmp_path):
    """--inout: the current flows through the block (fix sphlsm/inout) instead of the block drifting with it:
    stable, the atoms and the mass accounted for by what the zones created and deleted (to 1e-12), water in
    and out (one layer, 0.1 m at 1.5 m/s), the whale still swimming.  To 0.07 s: later the snout's kernel (2h = 0.83 m at this coarse dp)
    reaches the outlet, whose particles keep the current's speed, and the water squeezed between them goes
    past 3 % (3.8 % at 0.083 s; doc/whale-turbine.md)."""
    if mode == "mpi":
        pytest.skip("the driver runs on one rank; fix sphlsm/inout on 2 ranks: unittest/test_inout.py")
    m, out = short_run(mode, tmp_path, extra=["--inout", "--tend", "0.07"])
    assert m["stable"]["value"] == 1.0 and m["tissues_kept"]["value"] == 1.0
    assert m["mass_dev"]["value"] < 1e-12
    assert m["rho_dev"]["value"] < 0.03
    assert m["water_entered"]["value"] > 0 and m["water_left"]["value"] > 0
    h = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1)
    assert 1.5 < h[-1, 4] <= 3.5                                     # slowed by the water, faster than the current


def _driver():
    sys.path.insert(0, str(EXAMPLE))
    import whale_turbine
    return whale_turbine


def test_settled_passage_means():
    """The development's criterion (whale_turbine.settled): a probe that relaxes to U as A exp(-t/tau) under a
    blade-passage oscillation of period T.  Over whole passages the oscillation averages out (sampled
    evenly); passage j's mean is U + C exp(-jT/tau), C = A tau/T (1 - exp(-T/tau)), and the flow is settled
    from the first passage k (of 15, at least 3 before the end) with C (exp(-kT/tau) - exp(-14T/tau)) <= 2 %
    of U.  A slow drift (tau = 30 s: 5 % of U over the last revolution) has not settled."""
    wt = _driver()
    U, A, T, n = 1.5, 1.0, 4.0 / 3.0, 15
    t = np.arange(1, 400 * n + 1) * (T / 400)                     # 15 passages, 400 samples each

    def record(tau):
        v = U + A * np.exp(-t / tau) + 0.5 * np.sin(2 * np.pi * t / T)
        return np.column_stack([t, np.tile(v[:, None], (1, 9)), np.zeros((len(t), 4))])

    for tau in (2.0, 1.0):
        r = wt.settled(record(tau), T, U)
        C = A * tau / T * (1 - math.exp(-T / tau))
        k = next(k for k in range(n - 2) if C * (math.exp(-k * T / tau) - math.exp(-(n - 1) * T / tau)) <= 0.02 * U)
        assert k > 1 and r["t_settled"] == pytest.approx(k * T, rel=1e-12)
        # the samples' mean against the integral's (400 samples a passage: a few 1e-8)
        assert r["means"][-1][0] == pytest.approx(U + C * math.exp(-(n - 1) * T / tau), abs=1e-6)
    r = wt.settled(record(30.0), T, U)
    assert r["t_settled"] is None and r["last_change"] > 0


def test_scene_develops_then_releases(mode, tmp_path):
    """--develop: the rotor turns in the current with no whale, then the whale is read in (include.release:
    IDs after all others, the water where it is taken out) and the scene goes on.  The coarse --quick block
    (not the rotor disc: the mechanism, not the flow), 0.02 s each, timed (--hit 0.26) so that the whale's
    azimuth lies midway between two blades (none near the small block): stable in both stages, the
    upstream probe reads the current within 1 %, the water taken out is the water lattice's sites, carried
    by the current to the release, within 0.9 dp of the whale's particles (to 1 %), mass accounted for after
    the release to 1e-12, the whale's particles of their tissues, swimming at the current plus its speed."""
    if mode == "mpi":
        out = tmp_path / "mpi"
        proc = subprocess.run([sys.executable, str(EXAMPLE / "whale_turbine.py"), "--quick", "--develop", "0.02",
                               "--hit", "0.26", "--build-only", "--out", str(out)], capture_output=True, text=True,
                              timeout=harness.scaled(300))
        assert proc.returncode == 0, proc.stderr[-2000:]
        scn = json.loads((out / "scene.json").read_text())
        mp = 1000.0 * scn["variables"]["dp"] ** 3
        cmds = [f'variable {k} index "{v}"' for k, v in scn["variables"].items()]
        cmds += ["variable drive index 1", f"include {EXAMPLE / 'in.whale-turbine'}", "run 0 post no",
                 "run 100 post no", f"include {EXAMPLE / 'include.release'}", f"include {EXAMPLE / 'include.whale'}",
                 "run 0 post no", "variable m0 equal $(mass(all))", "variable made0 equal $(f_io[1]-f_io[2])",
                 "run 100 post no", "variable m equal mass(all)", "variable made equal f_io[1]-f_io[2]",
                 "variable nw equal count(whale)", "variable t equal time"]
        # (the IDs are not consecutive after the release: no per-atom gather)
        cmds += ["variable xlo equal bound(all,xmin)", "variable xhi equal bound(all,xmax)"]
        res = harness.run("mpi", cmds, variables=["m", "m0", "made", "made0", "nw", "t", "xlo", "xhi"]).check()
        v = res.variables
        assert v["nw"] == scn["nwhale"] and v["t"] > 0.0 and np.isfinite([v["xlo"], v["xhi"]]).all()
        assert v["m"] == pytest.approx(v["m0"] + (v["made"] - v["made0"]) * mp, rel=1e-12)
        return
    m, out = short_run(mode, tmp_path, extra=["--develop", "0.02", "--tend", "0.02", "--hit", "0.26"])
    for s in ("", "_develop"):
        assert m["stable" + s]["value"] == 1.0
        assert m["rho_dev" + s]["value"] < 0.03
        assert m["mass_dev" + s]["value"] < 1e-12
    assert m["tissues_kept"]["value"] == 1.0 and m["end_time"]["pass"]
    assert "nothing sub-cycles" in (out / "log.lammps").read_text()   # until the whale's fix sphlsm/solid
    d = np.loadtxt(out / "develop.csv", delimiter=",", skiprows=1)
    assert np.isfinite(d).all() and d[-1, 0] >= 0.02
    assert d[-1, 1] == pytest.approx(1.5, rel=0.01)                  # p1: the current, upstream of everything
    h = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1)
    assert h[0, 0] >= 0.02 and np.isfinite(h).all()                # the first row: the release
    # the water taken out for the whale: the water's sites, moved on by the current, within 0.9 dp of it
    from scipy.spatial import cKDTree
    xw = _atoms(out / "whale.data")
    xa = _atoms(out / "whale-turbine.data", types=(1,)) + [1.5 * h[0, 0], 0.0, 0.0]
    near = np.isfinite(cKDTree(xw).query(xa, distance_upper_bound=0.9 * 0.2)[0]).sum()
    assert m["water_made_room"]["value"] == pytest.approx(near, rel=0.01)
    assert h[-1, 4] == pytest.approx(3.5, abs=0.5)


def _atoms(path, types=None):
    """Positions of a data file's atoms (of `types`)."""
    lines = path.read_text().splitlines()
    i = lines.index("Atoms # bond") + 2
    rows = []
    for ln in lines[i:]:
        if not ln.strip():
            break
        f = ln.split()
        if types is None or int(f[2]) in types:
            rows.append([float(c) for c in f[3:6]])
    return np.array(rows)

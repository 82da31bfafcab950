"""Hard coupled scenes with gravity and walls, small enough for CI: the box
drop of examples/boxdrop (in.boxdrop, driven by boxdrop.py) at dp = 0.02 m,
a 0.1 m box (6 x 6 particles) in a 0.4 m tank of water 0.2 m deep, with a
bone-stiff box, a light and a heavy one, and a fast one shot at the water
(and through it onto the floor).  Each asserts, from the driver's summary:
no atom lost and nothing NaN (checked every 0.02 s), mass exactly constant,
fluid density within 5 % of rho0 (c0 for Mach 0.05), no fluid particle inside the box, and no
mechanical energy gained (kinetic + gravitational may not rise above its
start by more than 5 % of what the box can release: its kinetic energy and
its fall to the floor; the water's own start holds some compression energy,
about 1 % of that)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import harness

ROOT = Path(__file__).resolve().parents[1]
DRIVER = ROOT / "examples/boxdrop/boxdrop.py"
# Ma = 0.05: an impact raises the density by about U/c0 (water hammer), 10 % at the example's Ma = 0.1
BASE = ["--dp", "0.02", "--a", "0.1", "--W", "0.4", "--D", "0.2", "--check-every", "0.02", "--mach", "0.05"]

# name: (driver arguments, end time)
SCENES = {
    "stiff": (["--rhos", "1900", "--E", "1e10"], 0.3),      # bone: dt_LSM 100 times below the fluid's
    "light": (["--rhos", "100"], 0.4),                       # rho_s / rho_f = 0.1
    "heavy": (["--rhos", "10000"], 0.3),                     # rho_s / rho_f = 10: sinks onto the floor
    "fast": (["--rhos", "3000", "--v0", "-10"], 0.1),        # 10 m/s into the water and onto the floor
}


def run_scene(name, mode, tmp_path):
    args, tend = SCENES[name]
    out = tmp_path / name
    cmd = [sys.executable, str(DRIVER), *BASE, *args, "--tend", str(tend), "--average", str(tend / 4),
           "--mode", mode, "--out", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=harness.scaled(900))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    return {m["name"].rsplit("_rhos", 1)[0]: m for m in json.loads((out / "summary.json").read_text())["metrics"]}


@pytest.mark.parametrize("name", list(SCENES))
def test_hard_scene(name, mode, tmp_path):
    if mode == "mpi":
        pytest.skip("the example drivers run on one rank (2 ranks: test_robustness.py)")
    m = run_scene(name, mode, tmp_path)
    assert m["stable"]["value"] == 1.0, m
    assert m["mass_dev"]["value"] == 0.0
    assert m["rho_dev"]["value"] <= 0.05, m["rho_dev"]
    assert m["fluid_in_box"]["value"] == 0, m["fluid_in_box"]
    assert m["energy_gain"]["value"] <= 0.05, m["energy_gain"]


# ---------------------------------------------------------------------------
# A soft body at 10 m/s onto a rotating blade (the turbine's tip speed):
# 2-D, periodic water at rest without gravity, a blade of boundary particles
# (0.2 m x 3 layers) turning at 100 rad/s (tip 10 m/s, fix sphlsm/integrate
# rotate) so that its left arm sweeps up, a soft block (E = 1 MPa, 6 x 6
# particles) shot down at it at 10 m/s, 4 spacings above that arm.  c0 =
# 300 m/s (an impact raises the density by U/c0, 3 %).  Asserts: nothing lost
# or NaN, connections kept, mass exact, density within 5 %, no fluid in the
# block, and that it was struck: its vertical momentum reversed (drag alone
# only slows it).  No energy bound: the prescribed blade does work.

BLADE_STEPS = 3000


def blade_scene(steps=BLADE_STEPS):
    dp, c0 = 0.01, 300.0
    h = 1.2 * 2 ** 0.5 * dp
    return [
        "units si", "dimension 2", "boundary p p p", "atom_style bond", "atom_modify map array",
        f"lattice sq {dp} origin 0.5 0.5 0.0", "region box block 0 0.5 0 0.4 -0.5 0.5 units box",
        "create_box 4 box bond/types 2 extra/bond/per/atom 8 extra/special/per/atom 8",
        "region blade block 0.2 0.4 0.185 0.215 -0.5 0.5 units box",
        "region body block 0.2 0.26 0.25 0.31 -0.5 0.5 units box",
        "region water union 2 blade body side out", "create_atoms 1 region water", "create_atoms 2 region blade",
        "create_atoms 3 region body", "mass * 1.0", "reset_atoms id sort yes",
        "group water type 1", "group blade type 2", "group body type 3 4",
        "fix p all property/atom rmass d_rho ghost yes", f"set group all mass {1000.0 * dp * dp}",
        "set group all d_rho 1000.0",
        "special_bonds lj/coul 0 1 1", "bond_style sphlsm/spring", f"bond_coeff 1 {dp}", f"bond_coeff 2 {2 ** 0.5 * dp!r}",
        "comm_modify vel yes", f"pair_style sphlsm/fluid {h!r} viscosity artificial 0.02 delta 0.1", "pair_coeff * *",
        f"pair_coeff 1 1 1000.0 {c0}", f"pair_coeff 2 2 1000.0 {c0} boundary",
        f"pair_coeff 4 4 1000.0 {c0} solid 1100.0 volume {dp * dp}",
        f"create_bonds many body body 1 {0.99 * dp} {1.01 * dp}",
        f"create_bonds many body body 2 {1.40 * dp} {1.42 * dp}", "special_bonds lj/coul 1 1 1",
        f"neighbor {0.1 * h} bin",
        "velocity body set 0.0 -10.0 0.0 units box",
        "fix solid body sphlsm/solid material 3*4 E 1.0e6 nu 0.3 rho 1100 damping 0.05 mass lumped",
        "fix iface all sphlsm/interface 3 4",
        "fix sph all sphlsm/integrate xsph 0.5 subcycle yes rotate blade 0.3 0.2 0.0 0 0 1 -100.0",
        "fix 2d all enforce2d", "variable px equal mass(body)*vcm(body,x)", "variable py equal mass(body)*vcm(body,y)",
        "variable t equal time", "variable nb equal bonds", f"run {steps}",
    ]


def test_soft_body_onto_rotating_blade(mode):
    from sphlsm.geometry import body_cells, inside
    atoms = ["x", "v", "type", "rmass", "d_rho"]
    start = harness.run(mode, blade_scene(0), atoms=atoms, variables=["px", "py", "nb"]).check()
    end = harness.run(mode, blade_scene(), atoms=atoms, variables=["px", "py", "t", "nb"]).check()
    body = start["type"] >= 3
    assert len(end["type"]) == len(start["type"]) and end.variables["nb"] == start.variables["nb"]
    assert np.isfinite(end["x"]).all() and np.isfinite(end["v"]).all()
    assert end["rmass"].sum() == start["rmass"].sum()
    water = end["type"] == 1
    assert np.abs(end["d_rho"][water] / 1000.0 - 1).max() < 0.05
    cells = body_cells(start["x"][body, :2])
    assert inside(end["x"][water, :2], end["x"][body, :2], cells) == 0
    p0 = [start.variables["px"], start.variables["py"]]
    p1 = [end.variables["px"], end.variables["py"]]
    assert p0[1] < 0 < p1[1], (p0, p1)                                 # the blade struck it


# ---------------------------------------------------------------------------
# A thin layer: one particle of skin (E = 18 MPa, rho 1100) over soft blubber
# (E = 0.5 MPa, rho 930): a slab of 20 x 5 particles (0.2 m x 0.05 m) lying on the floor of a tank
# under 0.15 m of water, loaded by its weight and the water's, 0.17 s.  Two
# materials in one lattice, each with its LSM and SPH-LSM type.  Asserts: no
# atom or connection lost, nothing NaN, mass exact, density within 5 %, no
# fluid inside the slab, the skin still the slab's top row, and the
# mechanical energy never above its start (it settles: the start is
# hydrostatic for the water only).

def skin_scene(steps):
    dp = 0.01
    h = 1.2 * 2 ** 0.5 * dp
    c0 = (9.81 * 0.15) ** 0.5 / 0.05
    B = c0 * c0 * 1000.0 / 7
    return [
        "units si", "dimension 2", "boundary f fm p", "atom_style bond", "atom_modify map array",
        f"lattice sq {dp} origin 0.5 0.5 0.0", "region box block -0.04 0.34 -0.04 0.3 -0.5 0.5 units box",
        "create_box 6 box bond/types 2 extra/bond/per/atom 8 extra/special/per/atom 8",
        "region slab block 0.05 0.25 0 0.05 -0.5 0.5 units box", "region skin block 0.05 0.25 0.04 0.05 -0.5 0.5 units box",
        "region tank block 0 0.3 0 0.15 -0.5 0.5 units box",
        "region slabout block 0.05 0.25 0 0.05 -0.5 0.5 side out units box",
        "region water intersect 2 tank slabout", "create_atoms 1 region water",
        "region inner block 0 0.3 0 INF -0.5 0.5 side out units box",
        "region low block INF INF INF 0.25 INF INF units box", "region walls intersect 2 inner low",
        "create_atoms 2 region walls", "create_atoms 3 region slab", "set region skin type 5",
        "mass * 1.0", "reset_atoms id sort yes",
        "group water type 1", "group walls type 2", "group body type 3 4 5 6", "group mobile union water body",
        "fix p all property/atom rmass d_rho ghost yes", f"set group all mass {1000.0 * dp * dp}",
        f"variable rhyd atom 1000*(1+1000*9.81*(0.15-y)*(y<0.15)/{B})^(1/7)", "set group all d_rho v_rhyd",
        "set group body d_rho 1000.0",
        "special_bonds lj/coul 0 1 1", "bond_style sphlsm/spring", f"bond_coeff 1 {dp}", f"bond_coeff 2 {2 ** 0.5 * dp!r}",
        "comm_modify vel yes", f"pair_style sphlsm/fluid {h!r} viscosity artificial 0.02 delta 0.1 "
        f"repulsion {5 * 9.81 * 0.15} {dp}", "pair_coeff * *",
        f"pair_coeff 1 1 1000.0 {c0}", f"pair_coeff 2 2 1000.0 {c0} boundary",
        f"pair_coeff 4 4 1000.0 {c0} solid 930.0 volume {dp * dp}", f"pair_coeff 6 6 1000.0 {c0} solid 1100.0 volume {dp * dp}",
        f"create_bonds many body body 1 {0.99 * dp} {1.01 * dp}",
        f"create_bonds many body body 2 {1.40 * dp} {1.42 * dp}", "special_bonds lj/coul 1 1 1",
        f"neighbor {0.1 * h} bin",
        "fix solid body sphlsm/solid material 3*4 E 5.0e5 nu 0.45 rho 930 damping 0.05 "
        "material 5*6 E 1.8e7 nu 0.45 rho 1100 damping 0.05 mass lumped",
        "fix iface all sphlsm/interface 3 4 5 6", "fix gravity mobile gravity 9.81 vector 0 -1 0",
        "fix sph all sphlsm/integrate xsph 0.5 subcycle yes", "fix 2d all enforce2d",
        "compute ke all ke", "variable epot atom mass*9.81*y", "compute pe mobile reduce sum v_epot",
        "variable emech equal c_ke+c_pe", "variable nb equal bonds", "variable t equal time",
        "variable nsub equal f_sph[6]", f"run {steps}",
    ]


def test_thin_skin_layer(mode):
    from sphlsm.geometry import body_cells, inside
    atoms = ["x", "v", "type", "rmass", "d_rho"]
    start = harness.run(mode, skin_scene(0), atoms=atoms, variables=["nb", "emech"]).check()
    end = harness.run(mode, skin_scene(2400), atoms=atoms, variables=["nb", "emech", "t", "nsub"]).check()
    body, skin = start["type"] >= 3, start["type"] >= 5
    assert skin.sum() == 20 and body.sum() == 100    # 20 x 5, the top row skin
    assert end.variables["t"] > 0.15 and end.variables["nsub"] > 1
    assert len(end["type"]) == len(start["type"]) and end.variables["nb"] == start.variables["nb"] > 0
    assert np.isfinite(end["x"]).all() and np.isfinite(end["v"]).all()
    assert end["rmass"].sum() == start["rmass"].sum()
    water = end["type"] == 1
    assert np.abs(end["d_rho"][water] / 1000.0 - 1).max() < 0.05
    assert inside(end["x"][water, :2], end["x"][body, :2], body_cells(start["x"][body, :2])) == 0
    assert end["x"][skin, 1].min() > end["x"][body & ~skin, 1].max() - 0.005    # the skin stays on top
    assert end.variables["emech"] <= start.variables["emech"]


# ---------------------------------------------------------------------------
# Aluminium under a water column (examples/plate, the coupling issue's plate)
# shortened: dp = 0.025 m (3 rows through the plate), 0.05 s, 200 elastic
# sub-steps per fluid step.  Asserts stability only (no atom lost, nothing
# NaN, mass exact, density within 5 %, no fluid below the plate's top row):
# its deflection at this resolution and time is not the validation's
# (`tools/devenv validate plate2d`).

def test_aluminium_plate_under_water(mode, tmp_path):
    if mode == "mpi":
        pytest.skip("the example drivers run on one rank")
    proc = subprocess.run([sys.executable, str(ROOT / "examples/plate/plate.py"), "--dp", "0.025", "--tend", "0.05",
                           "--window", "0.025", "0.05", "--mode", mode, "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=harness.scaled(900))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    m = {x["name"]: x for x in json.loads((tmp_path / "summary.json").read_text())["metrics"]}
    assert m["stable"]["value"] == 1.0 and m["mass_dev"]["value"] == 0.0
    assert m["rho_dev"]["value"] <= 0.05 and m["fluid_below_plate"]["value"] == 0
    assert "200 sub-steps" in proc.stdout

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

import pytest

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
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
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

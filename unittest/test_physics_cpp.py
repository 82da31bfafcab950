"""The formula header alone (unittest/cpp/test_sphlsm_physics.cpp): closed-form
values, symmetries and clamps, without LAMMPS."""

import os
import subprocess
from pathlib import Path

import pytest

BIN = Path(os.environ.get("SPHLSM_ROOT", Path(__file__).resolve().parents[1])) / "build/plugin/test_sphlsm_physics"


def test_physics_header():
    if not BIN.exists():
        pytest.fail(f"{BIN} is missing: run tools/devenv build")
    proc = subprocess.run([str(BIN)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "0 failures" in proc.stdout

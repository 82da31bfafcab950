"""pytest fixtures of SPH-LSM: `mode` runs a test plain, under Kokkos-OpenMP
(-k on t 2 -sf kk) and on 2 MPI ranks; SPHLSM_TEST_MODES=plain,kk limits it."""

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import harness  # noqa: E402

_KOKKOS = None


def kokkos_available():
    global _KOKKOS
    if _KOKKOS is None:
        _KOKKOS = harness.have_kokkos()
    return _KOKKOS


def selected_modes():
    wanted = os.environ.get("SPHLSM_TEST_MODES", ",".join(harness.MODES))
    return [m for m in harness.MODES if m in wanted.split(",")]


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: long validation runs (deselect with -m 'not slow')")


@pytest.fixture(params=selected_modes())
def mode(request):
    if request.param == "kk" and not kokkos_available():
        pytest.skip("LAMMPS or the plugin was built without KOKKOS")
    return request.param


@pytest.fixture
def need_kokkos():
    if not kokkos_available():
        pytest.skip("LAMMPS or the plugin was built without KOKKOS")


@pytest.fixture
def need_kokkos_for():
    def check(mode):
        if mode == "kk" and not kokkos_available():
            pytest.skip("LAMMPS or the plugin was built without KOKKOS")
    return check

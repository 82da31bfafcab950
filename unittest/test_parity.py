"""Plain vs /kk vs MPI: the same deformed, damped, moving block gives the same
forces, energy and time-step limit (plain vs /kk to 1e-10 relative, 1 vs 2
ranks to round-off), with newton_bond on and off."""

import numpy as np
import pytest

import harness
from harness import solid
from test_bond_sphlsm_spring import deformed_block

ATOMS = ["f"]


def run(mode, newton, ranks=None):
    cmds = deformed_block((6, 5, 4), newton=newton, damping=0.3, velocity=0.05)
    return harness.run(mode, cmds, atoms=ATOMS, variables=["eb", "dtlsm"], ranks=ranks).check()


@pytest.fixture(scope="module")
def plain():
    return {newton: run("plain", newton) for newton in ("on", "off")}


def compare(ref, res, rtol):
    scale = np.abs(ref["f"]).max()
    assert np.abs(res["f"] - ref["f"]).max() <= rtol * scale
    assert res.variables["eb"] == pytest.approx(ref.variables["eb"], rel=rtol)
    assert res.variables["dtlsm"] == pytest.approx(ref.variables["dtlsm"], rel=rtol)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_kk_matches_plain(plain, newton, need_kokkos):
    compare(plain[newton], run("kk", newton), 1e-10)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_two_ranks_match_one(plain, newton):
    res = run("mpi", newton)
    assert res.nprocs == 2
    compare(plain[newton], res, 1e-12)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_kk_on_two_ranks_matches_plain(plain, newton, need_kokkos):
    res = run("kk", newton, ranks=2)
    assert res.nprocs == 2
    compare(plain[newton], res, 1e-10)

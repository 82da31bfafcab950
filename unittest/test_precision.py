"""bond_style sphlsm/spring precision double|float|kahan: forces evaluated and
summed per particle in float, optionally with compensated summation (the
seed's GPU choice).  A stiff lattice (E = 0.8 GPa, L = 1 mm: F ~ E L ~ 1e5 N,
the seed's example): float modes stay within float accuracy of double, plain
and /kk agree, and the measured errors are reported."""

import numpy as np
import pytest

import harness
from harness import lattice

L = 1.0e-3


def forces(mode, model, precision):
    cmds = lattice.block((6, 5, 4), L=L, model=model, materials=["material * E 0.8e9 nu 0.3 rho 950"])
    cmds = [c.replace("bond_style sphlsm/spring", f"bond_style sphlsm/spring precision {precision}") for c in cmds]
    cmds += ["run 0"] + lattice.perturb(0.01 * L) + ["run 0"]
    return harness.run(mode, cmds, atoms=["f"]).check()["f"]


@pytest.fixture(scope="module")
def double():
    return {model: forces("plain", model, "double") for model in ("cell", "paper")}


@pytest.mark.parametrize("model", ["cell", "paper"])
@pytest.mark.parametrize("precision", ["float", "kahan"])
def test_float_modes_close_to_double(mode, double, model, precision, record_property):
    ref = double[model]
    f = forces(mode, model, precision)
    err = np.abs(f - ref).max() / np.abs(ref).max()
    record_property(f"rel_error_{model}_{precision}", err)
    print(f"\n{model} {precision} ({mode}): max |f - f_double| / max |f_double| = {err:.2e}")
    assert 0.0 < err < 1e-5    # float, not double, and no worse than float's epsilon times a few terms


@pytest.mark.parametrize("model", ["cell", "paper"])
def test_compensation_does_not_matter_here(double, model):
    """A particle sums some 18 connection (or 8 cell) forces: too few for
    rounding in the sum to matter.  The float error comes from evaluating
    each force, above all from the extension r - r0 of a connection that is
    stretched by 1e-2 of its length (cancellation).  Compensated summation
    therefore changes the error by less than 10 % (measured, not assumed)."""
    ref = double[model]
    ef = np.abs(forces("plain", model, "float") - ref).max()
    ek = np.abs(forces("plain", model, "kahan") - ref).max()
    assert ek == pytest.approx(ef, rel=0.1)


def test_bad_precision():
    cmds = lattice.block((3, 3, 3)) + ["bond_style sphlsm/spring precision half"]
    res = harness.run("plain", cmds)
    assert "precision must be double, float or kahan, got half" in res.error

"""Hard cases and what must never be lost (doc/robustness.md lists them with
their results): identity flicker at the edge of the kernel support, random
small coupled scenes, restarts on another number of MPI ranks, a body
crossing a processor boundary, determinism.  All on the closed coupled box
of harness.coupled (periodic water around a soft lattice block, no gravity).
The coupled scenes with gravity and walls (stiff, light, heavy, fast bodies)
are in test_hard_scenes.py."""

import re
import random

import numpy as np
import pytest

import harness
from harness.coupled import L, closed_box

ATOMS = ["x", "v", "type", "rmass", "d_rho"]
BOX = 10 * L    # the periodic box of closed_box (n = 10)


def wrapped(d):
    return d - BOX * np.round(d / BOX)


# ---------------------------------------------------------------------------
# Interface flicker: a breathing block whose faces cross the edge of the
# water's kernel support every half period.  Reassignment must inject
# nothing: the kernel and its gradient vanish at the support radius, so a
# particle changing identity there changes no force.  The proof is exact: the
# trajectory equals (to round-off) that of the same block kept SPH-LSM
# throughout, where no identity changes at all.

FLICKER = dict(gap=1, h=0.0105, velocity=300.0, integrate="dt 5e-6", E=1.0e6, steps=0)
FLICKER_STEPS, FLICKER_SAMPLES = 2400, 48


def flicker_commands(interface):
    cmds = closed_box(interface=interface, **FLICKER)
    out = []
    for k in range(FLICKER_SAMPLES):
        out.append(f"run {FLICKER_STEPS // FLICKER_SAMPLES}")
        if interface:
            out.append(f"variable n{k} equal $(f_iface[4])")
    return cmds + out


def test_flicker_injects_nothing(mode):
    """Face particles 0.02 m from the water, support 2h = 0.021 m: the block
    breathes (v = 300 (x - x_c), 4.5 m/s at the faces) and its face particles
    go in and out of reach.  Tolerance 1e-10 m and 1e-8 of the velocity scale
    (round-off over 2400 steps; the identities differ, the physics must not)."""
    samples = [f"n{k}" for k in range(FLICKER_SAMPLES)]
    flick = harness.run(mode, flicker_commands(True), atoms=ATOMS, variables=samples).check()
    fixed = harness.run(mode, flicker_commands(False), atoms=ATOMS).check()
    n = [flick.variables[k] for k in samples]
    changes = sum(1 for a, b in zip(n, n[1:]) if a != b)
    assert max(n) > 0 and min(n) < max(n) and changes >= 3, n    # it flickers
    assert np.abs(wrapped(flick["x"] - fixed["x"])).max() <= 1e-10
    assert np.abs(flick["v"] - fixed["v"]).max() <= 1e-8 * np.abs(fixed["v"]).max()
    assert np.abs(flick["d_rho"] - fixed["d_rho"]).max() <= 1e-8 * 1000.0


# ---------------------------------------------------------------------------
# Random small scenes (property-based, fixed seeds): materials within
# physical ranges, random block size, position and velocity.  Momentum is
# conserved to round-off, mass exactly, nothing is lost and nothing is NaN.

def random_scene(seed):
    rng = random.Random(seed)
    lo = rng.randint(1, 4)
    return dict(E=10 ** rng.uniform(5, 7), nu=rng.uniform(0.0, 0.45), rho_s=rng.uniform(100.0, 10000.0),
                velocity=tuple(rng.uniform(-1.0, 1.0) for _ in range(3)), block=(lo, lo + rng.randint(1, 4)),
                integrate="cfl 0.2 subcycle " + rng.choice(["yes", "no"]), steps=30)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_random_scene_conserves(mode, seed):
    scene = random_scene(seed)
    start = harness.run(mode, closed_box(**dict(scene, steps=0)), atoms=ATOMS, variables=["px", "py", "pz", "nb"]).check()
    end = harness.run(mode, closed_box(**scene), atoms=ATOMS, variables=["px", "py", "pz", "nb", "m"]).check()
    assert len(end["type"]) == len(start["type"]) and end.variables["nb"] == start.variables["nb"] > 0
    assert np.isfinite(end["x"]).all() and np.isfinite(end["v"]).all() and np.isfinite(end["d_rho"]).all()
    assert end["rmass"].sum() == start["rmass"].sum()                            # exactly
    p0 = np.array([start.variables[k] for k in ("px", "py", "pz")])
    p1 = np.array([end.variables[k] for k in ("px", "py", "pz")])
    scale = (start["rmass"][:, None] * np.abs(start["v"])).sum()
    assert np.abs(p1 - p0).max() <= 1e-12 * scale, (scene, p0, p1)
    fluid = end["type"] == 3
    assert np.abs(end["d_rho"][fluid] / 1000.0 - 1).max() < 0.05, scene        # density within 5 %


# ---------------------------------------------------------------------------
# Restart on another number of ranks: 1 -> 2 and 2 -> 1, in the middle of a
# sub-cycled coupled run (split between the predictor and the corrector).

@pytest.mark.parametrize("first, second", [("plain", "mpi"), ("mpi", "plain")])
def test_restart_other_rank_count(tmp_path, first, second):
    total, split = 40, 21
    whole = harness.run(first, closed_box(steps=total, integrate="cfl 0.2 subcycle yes"), atoms=ATOMS).check()
    cmds = closed_box(steps=split, integrate="cfl 0.2 subcycle yes")
    harness.run(first, cmds + [f"write_restart {tmp_path}/c.restart"]).check()
    fixes = [c for c in cmds if c.startswith(("fix solid", "fix iface", "fix sph"))]
    again = ["atom_modify map array", f"read_restart {tmp_path}/c.restart",
             "fix p all property/atom rmass d_rho ghost yes", "comm_modify vel yes", *fixes, f"run {total - split}"]
    res = harness.run(second, again, atoms=ATOMS).check()
    assert res.nprocs == (2 if second == "mpi" else 1)
    assert list(res["type"]) == list(whole["type"])
    assert np.abs(wrapped(res["x"] - whole["x"])).max() <= 1e-12
    assert np.abs(res["v"] - whole["v"]).max() <= 1e-9 * np.abs(whole["v"]).max()


# ---------------------------------------------------------------------------
# A body crossing the processor boundary (2 ranks split the box in x at
# 0.05 m): the block and the water stream across it; the block's connections
# and identities are those of the one-rank run.

def test_body_crosses_ranks():
    def cmds(steps):
        c = closed_box(steps=0, velocity=(3.5, 0.0, 0.0), integrate="cfl 0.2 subcycle yes", block=(1, 3))
        # 2 ranks: split in x, at x = 0.05 m; the water flows along at 3 m/s, the block at 3.5 m/s
        return [c[0], "processors * 1 1", *c[1:], "velocity fluid set 3.0 0.0 0.0 units box", f"run {steps}"]
    start = harness.run("plain", cmds(0), atoms=ATOMS).check()
    one = harness.run("plain", cmds(240), atoms=ATOMS, variables=["nb"]).check()
    two = harness.run("mpi", cmds(240), atoms=ATOMS, variables=["nb"]).check()
    assert two.nprocs == 2
    solid = one["type"] != 3
    x0, x1 = start["x"][solid, 0], start["x"][solid, 0] + wrapped(one["x"][solid, 0] - start["x"][solid, 0])
    crossed = ((x0 < 0.05) & (x1 > 0.05)).sum()
    assert crossed >= solid.sum() // 3, (crossed, solid.sum())    # a third of the block changed rank
    assert two.variables["nb"] == one.variables["nb"] > 0
    assert list(two["type"]) == list(one["type"])
    assert np.abs(wrapped(two["x"] - one["x"])).max() <= 1e-9


# ---------------------------------------------------------------------------
# Deterministic: the same run twice gives the same bits (fixed ranks, threads).

def test_deterministic(mode):
    cmds = closed_box(steps=40, integrate="cfl 0.2 subcycle yes")
    a = harness.run(mode, cmds, atoms=ATOMS).check()
    b = harness.run(mode, cmds, atoms=ATOMS).check()
    for k in ("x", "v", "d_rho", "type"):
        assert np.array_equal(a[k], b[k]), k


# ---------------------------------------------------------------------------
# Input that once passed silently and gave NaN positions a few steps on: a mass or a density of 0.  Each ends
# in an error naming the atom, its type and what to set.  (Numbers LAMMPS cannot read, 1e400 or a NaN
# variable, LAMMPS itself refuses.)

@pytest.mark.parametrize("case, message", [
    ("mass keep", r"Fix sphlsm/solid(/kk)? solid: atom \d+ \(type 1\) has mass 0: with 'mass keep' its atoms keep the "
                  r"masses they have: set them \('set type T mass M': per-atom masses are on"),
    ("no fluid mass", r"Fix sphlsm/integrate(/kk)?: atom \d+ \(type 3\) has mass 0: every atom it moves needs a mass > 0 "
                      r"\(per-atom masses are on"),
    ("no density", r"Fix sphlsm/integrate(/kk)?: atom \d+ \(type 3\) has density d_rho 0: an SPH particle needs a density "
                   r"> 0 \(set it with 'set type 3 d_rho RHO', e.g. its rest density 1000\)"),
])
def test_zero_or_infinite_input_is_an_error(case, message, mode):
    cmds = closed_box(steps=2)
    edit = {"mass keep": lambda c: c.replace("mass lumped", "mass keep"),
            "no fluid mass": lambda c: None if c.startswith("set group fluid mass") else c,
            "no density": lambda c: c.replace("set group all d_rho", "set group solid d_rho")}[case]
    edited = [e for e in map(edit, cmds) if e is not None]
    assert edited != cmds
    res = harness.run(mode, edited)
    assert res.error is not None and re.search(message, res.error), res.error


# ---------------------------------------------------------------------------
# Bad input that is not one style's argument (those are in each style's tests)

@pytest.mark.parametrize("case, message", [
    ("atomic", "Bond_style command when no bonds allowed"),           # atom_style without bonds
    ("no_bonds", "has no lattice connections: create them first"),    # connections where none were made
    ("few_slots", "exceeded"),                                         # more than extra/bond/per/atom allows
])
def test_bad_setup(case, message):
    cmds = closed_box(steps=0)
    if case == "atomic":
        cmds = [c.replace("atom_style bond", "atom_style atomic").replace(
            " bond/types 2 extra/bond/per/atom 18 extra/special/per/atom 18", "") for c in cmds]
    elif case == "no_bonds":
        cmds = [c for c in cmds if not c.startswith("create_bonds")]
    else:
        cmds = [c.replace("extra/bond/per/atom 18", "extra/bond/per/atom 4") for c in cmds]
    res = harness.run("plain", cmds)
    assert res.error is not None and message in res.error, res.error


@pytest.mark.parametrize("style, message", [
    ("pair_style sphlsm/fluid", "Pair style sphlsm/fluid is the plain form, but Kokkos is on: use sphlsm/fluid/kk"),
    ("bond_style sphlsm/spring", "Bond style sphlsm/spring is the plain form, but Kokkos is on: use sphlsm/spring/kk"),
    ("fix solid", "Fix sphlsm/solid is the plain form, but Kokkos is on: use sphlsm/solid/kk"),
    ("fix iface", "Fix sphlsm/interface is the plain form, but Kokkos is on: use sphlsm/interface/kk"),
    ("fix sph", "Fix sphlsm/integrate is the plain form, but Kokkos is on: use sphlsm/integrate/kk"),
])
def test_plain_style_in_a_kokkos_run(style, message):
    """The plain form of a style in a run with Kokkos on ends with an error
    naming the /kk form, not a crash (it crashed: a segmentation fault in the
    plain bond style's compute under Kokkos' Verlet, not traced further; and
    a plain property/atom fix realloc()ed Kokkos' arrays)."""
    cmds = closed_box(steps=2, integrate="cfl 0.2 subcycle yes")
    at = next(i for i, c in enumerate(cmds) if c.startswith(style))
    res = harness.run("kk", [*cmds[:at], "suffix off", cmds[at], "suffix on", *cmds[at + 1:]])
    assert res.error is not None and message in res.error, res.error


@pytest.mark.parametrize("case, message", [
    ("solid timestep", "Fix sphlsm/solid timestep yes: fix sphlsm/integrate sets the time step (it takes the solid's "
                       "elastic limit): drop 'timestep yes'"),
    ("dt/reset", "Fix sphlsm/integrate sets the time step (dt auto or dt value): remove fix dt/reset"),
])
def test_one_time_step_owner(case, message):
    """LAMMPS' time step has one owner: fix sphlsm/integrate when it is there,
    else fix sphlsm/solid timestep yes or LAMMPS' fix dt/reset."""
    cmds = closed_box(steps=2)
    if case == "solid timestep":
        edited = [c + " timestep yes" if c.startswith("fix solid ") else c for c in cmds]
    else:
        at = next(i for i, c in enumerate(cmds) if c.startswith("fix sph "))
        edited = [*cmds[:at + 1], "fix reset all dt/reset 1 NULL 1.0e-4 0.001", *cmds[at + 1:]]
    assert edited != cmds
    res = harness.run("plain", edited)
    assert res.error is not None and message in res.error, res.error


def test_special_bonds_that_drop_pairs():
    """special_bonds with a 0 weight would take bonded pairs out of the pair
    list (a clamp joined to its body loses their SPH interaction): an error."""
    cmds = closed_box(steps=0)
    cmds = [c for c in cmds if c != "special_bonds lj/coul 1 1 1"]    # left at 0 1 1 after create_bonds
    res = harness.run("plain", cmds)
    assert res.error is not None and "special_bonds lj weight 0 for 1-2 neighbours drops bonded pairs" in res.error

"""pair_style sphlsm/fluid: a pair of particles against a hand computation
(Eqs. 1-4, Wendland kernel, laminar and artificial viscosity, delta-SPH),
momentum conservation in a periodic box, 1 vs 2 ranks, half vs full neighbour lists, bad input."""

import math

import numpy as np
import pytest

import harness
from sphlsm import fluid

DP = 0.01
RHO0, C0, GAMMA = 1000.0, 20.0, 7.0


def wendland(r, h, dim=3):
    q = r / h
    a = 21 / (16 * math.pi * h ** 3) if dim == 3 else 7 / (4 * math.pi * h ** 2)
    return a * (1 - q / 2) ** 4 * (2 * q + 1), a * (-5 * q) * (1 - q / 2) ** 3 / h    # W, dW/dr


def tait(rho):
    return C0 ** 2 * RHO0 / GAMMA * ((rho / RHO0) ** GAMMA - 1)


def two_particles(visc="laminar 1e-3", pair_args=""):
    """Two particles of a non-periodic box, with chosen densities and velocities."""
    h = 0.012
    cmds = ["units si", "dimension 3", "boundary f f f", "atom_style atomic", "atom_modify map array",
            "region box block -0.1 0.1 -0.1 0.1 -0.1 0.1 units box", "create_box 1 box",
            "create_atoms 1 single 0.0 0.0 0.0 units box", "create_atoms 1 single 0.006 0.004 -0.003 units box",
            "mass 1 0.001", "fix rho all property/atom d_rho ghost yes",
            "set atom 1 d_rho 1010.0", "set atom 2 d_rho 995.0",
            "velocity all set 0 0 0 units box", "set atom 1 vx 0.3 vy -0.1 vz 0.2", "set atom 2 vx -0.2 vy 0.05 vz 0.1",
            f"pair_style sphlsm/fluid {h} viscosity {visc} {pair_args}", f"pair_coeff * * {RHO0} {C0}",
            "comm_modify vel yes", "run 0"]
    return cmds, h


@pytest.mark.parametrize("visc", ["laminar 1e-3", "artificial 0.1", "none"])
def test_pair_by_hand(mode, visc):
    cmds, h = two_particles(visc)
    res = harness.run(mode, cmds, atoms=["f"]).check()
    xa, xb = np.zeros(3), np.array([0.006, 0.004, -0.003])
    va, vb = np.array([0.3, -0.1, 0.2]), np.array([-0.2, 0.05, 0.1])
    ra, rb, m = 1010.0, 995.0, 0.001
    d = xa - xb
    r = np.linalg.norm(d)
    _, dw = wendland(r, h)
    grad = dw * d / r                                    # grad_a W_ab
    f = -m * m * (tait(ra) / ra ** 2 + tait(rb) / rb ** 2) * grad
    vab = va - vb
    eta2 = 0.01 * h * h
    kind, *val = visc.split()
    if kind == "laminar":
        f += m * m * 4 * float(val[0]) * (d @ grad) / ((ra + rb) * (r * r + eta2)) * vab
    elif kind == "artificial" and vab @ d < 0:
        cs = lambda rho: C0 * (rho / RHO0) ** ((GAMMA - 1) / 2)
        mu = h * (vab @ d) / (r * r + eta2)
        pi_ab = -float(val[0]) * 0.5 * (cs(ra) + cs(rb)) * mu / (0.5 * (ra + rb))
        f += -m * m * pi_ab * grad
    assert res["f"][0] == pytest.approx(f, rel=1e-10)
    assert res["f"][1] == pytest.approx(-f, rel=1e-10)


def test_density_rate_by_hand(mode):
    """Continuity (Eq. 3) and delta-SPH read back through a tiny symplectic
    half step: rho^{n+1/2} = rho^n + dt/2 drho/dt."""
    cmds, h = two_particles("none", "delta 0.1")
    dt = 1e-7
    cmds = cmds[:-1] + [f"fix sph all sphlsm/integrate dt {dt} xsph 0", "run 1"]
    res = harness.run(mode, cmds, atoms=["d_rho"]).check()
    xa, xb = np.zeros(3), np.array([0.006, 0.004, -0.003])
    va, vb = np.array([0.3, -0.1, 0.2]), np.array([-0.2, 0.05, 0.1])
    ra, rb, m = 1010.0, 995.0, 0.001
    d = xa - xb
    r = np.linalg.norm(d)
    _, dw = wendland(r, h)
    grad = dw * d / r
    cont = m * (va - vb) @ grad
    cs = lambda rho: C0 * (rho / RHO0) ** ((GAMMA - 1) / 2)
    diff = 2 * 0.1 * h * 0.5 * (cs(ra) + cs(rb)) * (rb - ra) * (-(d @ grad)) / (r * r + 0.01 * h * h)
    drho_a = cont + diff * m / rb
    drho_b = cont - diff * m / ra
    assert res["d_rho"][0] == pytest.approx(ra + 0.5 * dt * drho_a, rel=1e-13)
    assert res["d_rho"][1] == pytest.approx(rb + 0.5 * dt * drho_b, rel=1e-13)


def periodic_box(dim=3, n=(8, 7, 6)):
    cmds = fluid.box(n, DP, dim=dim, c0=C0, viscosity="laminar 1e-3", pair_args="delta 0.1")
    cmds += [f"displace_atoms all random {0.1 * DP} {0.1 * DP} {0.1 * DP if dim == 3 else 0} 11 units box",
             "variable vx atom 0.1*sin(2*PI*y/0.07)", "variable vy atom 0.1*cos(2*PI*x/0.08)",
             "variable r atom 1000+5*sin(2*PI*x/0.08)*cos(2*PI*y/0.07)", "set group all d_rho v_r",
             "velocity all set v_vx v_vy NULL units box", "run 0"]
    return cmds


@pytest.mark.parametrize("dim", [2, 3])
def test_momentum_conserved(mode, dim):
    res = harness.run(mode, periodic_box(dim), atoms=["f"]).check()
    f = res["f"]
    assert np.abs(f.sum(axis=0)).max() <= 1e-12 * np.abs(f).sum()


@pytest.fixture(scope="module")
def box_plain():
    return harness.run("plain", periodic_box(3), atoms=["f"]).check()


def test_modes_agree(mode, box_plain):
    res = box_plain if mode == "plain" else harness.run(mode, periodic_box(3), atoms=["f"]).check()
    assert np.abs(res["f"] - box_plain["f"]).max() <= 1e-10 * np.abs(box_plain["f"]).max()


def walled_box(neigh, newton="on"):
    """The periodic box with its bottom rows boundary particles, every pair term on (artificial viscosity,
    delta-SPH, wall repulsion, XSPH) and the integrator, pair_style ... neigh half or full."""
    cmds = fluid.box((8, 7, 6), DP, c0=C0, extra_types=1, viscosity="artificial 0.1",
                     pair_args=f"delta 0.1 repulsion 5.0 {DP} neigh {neigh}")
    cmds.insert(1, f"newton {newton}")
    cmds += [f"pair_coeff 2 2 {RHO0} {C0} boundary", "region low block INF INF INF INF 0 1.5 units lattice",
             "set region low type 2", f"displace_atoms all random {0.1 * DP} {0.1 * DP} {0.1 * DP} 11 units box",
             "variable vx atom 0.1*sin(2*PI*y/0.07)", "variable vy atom 0.1*cos(2*PI*x/0.08)",
             "variable r atom 1000+5*sin(2*PI*x/0.08)*cos(2*PI*y/0.07)", "set group all d_rho v_r",
             "velocity all set v_vx v_vy NULL units box", "fix sph all sphlsm/integrate xsph 0.5",
             "variable p equal press", "variable dt equal dt", "thermo 1", "run 3"]
    return cmds


@pytest.fixture(scope="module")
def walled_full():
    return harness.run("plain", walled_box("full"), atoms=["x", "v", "f", "d_rho"], variables=["p", "dt"]).check()


@pytest.mark.parametrize("style", ["plain", "kk"])
@pytest.mark.parametrize("newton, ranks", [("on", 1), ("off", 1), ("on", 2), ("off", 2)])
def test_half_and_full_lists_agree(walled_full, style, newton, ranks):
    """neigh half (each pair once, the neighbour's share added to it; ghosts' shares go home by reverse
    comm with newton on, are dropped with it off) gives what neigh full gives (every pair from both ends):
    positions, velocities, densities and forces after 3 steps, whose variable time step takes the largest
    viscous rate per atom, and the virial (pressure), to round-off.  The /kk form on 1 rank runs 2 threads,
    so 2 blocks of rows with sums of their own."""
    if style == "kk" and not harness.have_kokkos():
        pytest.skip("LAMMPS or the plugin was built without KOKKOS")
    res = harness.run(style, walled_box("half", newton), atoms=["x", "v", "f", "d_rho"], variables=["p", "dt"],
                      ranks=ranks).check()
    assert res.nprocs == ranks
    ref = walled_full
    for name in ("v", "f"):
        assert np.abs(res[name] - ref[name]).max() <= 1e-9 * np.abs(ref[name]).max(), name
    assert np.abs(res["x"] - ref["x"]).max() <= 1e-12
    assert np.abs(res["d_rho"] - ref["d_rho"]).max() <= 1e-9 * np.abs(ref["d_rho"] - RHO0).max()
    assert res.variables["dt"] == pytest.approx(ref.variables["dt"], rel=1e-12)
    assert res.variables["p"] == pytest.approx(ref.variables["p"], rel=1e-9)
    assert abs(ref.variables["p"]) > 0.0


@pytest.mark.parametrize("precision", ["float", "kahan"])
def test_single_precision_close_to_double(mode, box_plain, precision, record_property):
    """precision float / kahan: the pair loop in float (compensated sums with kahan) gives the double
    forces to float accuracy (the block's positions are 0.08 m, float resolves 5e-9 m of them), not to
    double's; momentum is conserved to float accuracy only (with neigh full each pair is evaluated from both
    ends)."""
    cmds = [c + f" precision {precision}" if c.startswith("pair_style sphlsm/fluid") else c for c in periodic_box(3)]
    res = harness.run(mode, cmds, atoms=["f"]).check()
    ref = box_plain["f"]
    err = np.abs(res["f"] - ref).max() / np.abs(ref).max()
    record_property(f"rel_force_error_{precision}", err)
    print(f"\n{precision} ({mode}): max |f - f_double| / max |f_double| = {err:.2e}")
    assert 1e-9 < err < 1e-4    # float, not double, and within a few hundred float epsilons
    assert np.abs(res["f"].sum(axis=0)).max() <= 1e-5 * np.abs(res["f"]).sum()


@pytest.mark.parametrize("change, message", [
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0"), "smoothing length h must be > 0, got 0"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 precision half"),
     "precision must be double, float or kahan, got half"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid -1"), "must be > 0, got -1"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 neigh halfway"), "neigh must be half or full, got halfway"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * 1000.0 0"), "speed of sound c0 must be > 0, got 0"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * -5 20"), "rest density rho0 must be > 0, got -5"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * 1000 20 gamma 0"), "gamma must be > 0, got 0"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 kernel gauss"), "kernel must be wendland or cubic, got gauss"),
    (("fix rho all property/atom d_rho ghost yes", "fix rho all property/atom d_rh ghost yes"), "requires the per-atom density d_rho"),
    (("comm_modify vel yes", "comm_modify vel no"), "requires 'comm_modify vel yes'"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * 1000 20 volume 1e-6"), "volume is for solid types: give 'solid rho_s'"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * 1000 20 solid 2000 volume 0"), "volume must be > 0"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 repulsion -1 0.01"),
     "repulsion strength D must be >= 0 (m^2/s^2, about 5 g H), got -1"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 repulsion 30 0.03"),
     "repulsion range r0 must be > 0 and at most the kernel support 2h = 0.024"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 repulsion 30"), "Expected floating point parameter instead of 'viscosity'"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * 1000 20 ambient 0"), "ambient pressure must be > 0"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * 1000 20 ambient 1e6"),
     "ambient pressure 1e+06 must be below the Tait constant B = c0^2 rho0 / gamma = 57142.9: raise c0"),
    (("pair_coeff * * 1000.0 20.0", "pair_coeff * * 1000 20 boundary ambient 1e4"), "ambient is for fluid types"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 interface adami"),
     "interface must be continuity or extrapolate gx gy gz, got adami"),
    (("pair_style sphlsm/fluid 0.012", "pair_style sphlsm/fluid 0.012 interface extrapolate 0 -9.81"),
     "Expected floating point parameter instead of 'viscosity'"),
])
def test_bad_input(change, message):
    cmds, _ = two_particles("laminar 1e-3")
    old, new = change
    cmds = [c.replace(old, new) if c.startswith(old.split()[0]) else c for c in cmds]
    cmds = [c for c in cmds if not (new.endswith("d_rh ghost yes") and c.startswith("set atom") and "d_rho" in c)]
    res = harness.run("plain", cmds)
    assert res.error is not None and message in res.error, res.error


@pytest.mark.parametrize("volume", [None, 1.5e-6])
def test_boundary_with_solid_mass(mode, volume):
    """'boundary solid rho_s [volume V]' (a clamped part of an elastic body):
    the pair force is the fluid formula with the SPH mass m rho0/rho_s for the
    second particle, or rho0 V with 'volume V'; under fix sphlsm/integrate its
    density evolves and it does not move."""
    rho_s, dt = 2700.0, 1e-6
    cmds, h = two_particles("none")
    cmds = [c.replace("create_box 1 box", "create_box 2 box").replace("mass 1 0.001", "mass * 0.001")
            for c in cmds[:-1]]
    cmds = [c for c in cmds if not c.startswith("pair_coeff")]
    cmds += ["set atom 2 type 2", "set atom 2 d_rho 1005.0", "mass 2 0.0027", f"pair_coeff 1 1 {RHO0} {C0}",
             f"pair_coeff 2 2 {RHO0} {C0} boundary solid {rho_s}" + (f" volume {volume}" if volume else ""), "run 0",
             "variable fx equal fx[1]", "variable fy equal fy[1]", "variable fz equal fz[1]",
             "variable f0x equal $(v_fx)", "variable f0y equal $(v_fy)", "variable f0z equal $(v_fz)",
             f"fix sph all sphlsm/integrate dt {dt} xsph 0", "run 2",
             "variable x2 equal x[2]", "variable rho2 equal d_rho[2]"]
    res = harness.run(mode, cmds, variables=["f0x", "f0y", "f0z", "x2", "rho2"]).check()
    xa, xb = np.zeros(3), np.array([0.006, 0.004, -0.003])
    ra, rb = 1010.0, 1005.0
    d = xa - xb
    r = np.linalg.norm(d)
    grad = wendland(r, h)[1] * d / r
    ma, mb = 0.001, (RHO0 * volume if volume else 0.0027 * RHO0 / rho_s)
    f = -ma * mb * (tait(ra) / ra ** 2 + tait(rb) / rb ** 2) * grad
    assert [res.variables[k] for k in ("f0x", "f0y", "f0z")] == pytest.approx(f, rel=1e-10)
    assert res.variables["x2"] == 0.006                         # a boundary particle: not moved
    assert res.variables["rho2"] != rb and abs(res.variables["rho2"] / rb - 1) < 1e-3   # continuity, one step


# (pair_coeff of atom 1's type, of atom 2's type, extra pair_style keywords, whether the pair is repelled)
REPULSION_PAIRS = {
    "fluid-wall": ("", " boundary", "", True),
    "fluid-fluid": ("", "", "", False),
    "fluid-solid": ("", " solid 1000", "", False),                  # the seed's coupling: SPH pressure alone
    "solid-wall": (" solid 1000", " boundary", "", False),
    "fluid-solid-extrapolated": ("", " solid 1000", " interface extrapolate 0 0 0", True),   # solids are walls
    "solid-wall-extrapolated": (" solid 1000", " boundary", " interface extrapolate 0 0 0", True),   # a landing body
    "solid-solid-extrapolated": (" solid 1000", " solid 1000", " interface extrapolate 0 0 0", False),
}


@pytest.mark.parametrize("pair", list(REPULSION_PAIRS))
def test_wall_repulsion(mode, pair):
    """'repulsion D r0' (Monaghan 1994) adds mu D ((r0/r)^12 - (r0/r)^4)/r^2 r_ab,
    mu = 2 m_a m_b/(m_a + m_b), to a pair closer than r0 of a boundary and a
    fluid particle, and with 'interface extrapolate' of an SPH-LSM particle and
    a fluid or boundary particle; nothing to others: the force with it minus
    the force without."""
    D, r0 = 30.0, 0.01
    coeff1, coeff2, extra, repelled = REPULSION_PAIRS[pair]
    forces = []
    for rep_args in ("", f" repulsion {D} {r0}"):
        cmds, h = two_particles("laminar 1e-3", extra + rep_args)
        cmds = [c.replace("create_box 1 box", "create_box 2 box").replace("mass 1 0.001", "mass * 0.001")
                for c in cmds[:-1] if not c.startswith("pair_coeff")]
        cmds += ["set atom 2 type 2", "mass 2 0.003", f"pair_coeff 1 1 {RHO0} {C0}{coeff1}",
                 f"pair_coeff 2 2 {RHO0} {C0}{coeff2}", "pair_coeff 1 2", "run 0"]
        forces.append(harness.run(mode, cmds, atoms=["f"]).check()["f"])
    d = -np.array([0.006, 0.004, -0.003])                 # x_a - x_b
    rsq = d @ d
    s4 = (r0 * r0 / rsq) ** 2
    rep = 2 * 0.001 * 0.003 / 0.004 * D * (s4 ** 3 - s4) / rsq * d if repelled else np.zeros(3)
    assert np.linalg.norm(rep) > (50 if repelled else -1)    # a strong push at r = 0.78 r0 (96 N)
    assert forces[1][0] - forces[0][0] == pytest.approx(rep, rel=1e-9, abs=1e-12)
    assert forces[1][1] - forces[0][1] == pytest.approx(-rep, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("other", ["fluid", "boundary"])
def test_coincident_particles(mode, other, precision):
    """A fluid particle and another (fluid: two water particles of a squeezed film can merge to the last bit;
    or a wall particle) at one point, a third fluid particle in reach, the wall repulsion on: every force
    finite (once, 0 times the repulsion of a pair that does not repel was NaN at r = 0), and two coincident
    fluid particles get the same force."""
    cmds, h = two_particles("artificial 0.1", f"repulsion 30.0 0.01 precision {precision}")
    cmds = [c.replace("create_box 1 box", "create_box 2 box").replace("mass 1 0.001", "mass * 0.001")
            for c in cmds[:-1] if not c.startswith("pair_coeff")]
    cmds += ["create_atoms 1 single 0.0 0.0 0.0 units box", "set atom 3 d_rho 1010.0", "set atom 3 vx 0.3 vy -0.1 vz 0.2",
             f"set atom 3 type {1 if other == 'fluid' else 2}", f"pair_coeff 1 1 {RHO0} {C0}",
             f"pair_coeff 2 2 {RHO0} {C0} boundary", "pair_coeff 1 2", "run 0"]
    f = harness.run(mode, cmds, atoms=["f"]).check()["f"]
    assert np.isfinite(f).all(), f
    assert np.linalg.norm(f[1]) > 0
    if other == "fluid":
        assert f[0] == pytest.approx(f[2], rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("ambient", [None, 2.0e4])
def test_cavitation_floor(mode, ambient):
    """'ambient Pa': a fluid cannot be pulled below P = -Pa.  A free block
    stretched by the velocity field v = k (x - centre) (its density falls by
    continuity) keeps every density at or above rho_min = rho0 (1 - Pa/B)^(1/7),
    where P = -Pa, and reaches it; without ambient it falls below."""
    B = C0 ** 2 * RHO0 / GAMMA
    cmds = [c.replace("boundary f f f", "boundary m m m")
            for c in fluid.box((8, 8, 8), DP, periodic=False, c0=C0, viscosity="none")]
    cmds += ["velocity all set v_vx v_vy v_vz units box"]
    if ambient:
        cmds = [c.replace(f"pair_coeff * * {RHO0} {C0}", f"pair_coeff * * {RHO0} {C0} ambient {ambient}") for c in cmds]
    k = 100.0
    cmds = cmds[:-1] + [f"variable vx atom {k}*(x-0.04)", f"variable vy atom {k}*(y-0.04)",
                        f"variable vz atom {k}*(z-0.04)", cmds[-1],
                        "fix sph all sphlsm/integrate dt 1e-5 xsph 0",
                        "compute r all property/atom d_rho", "compute rmin all reduce min c_r",
                        "variable rmin equal c_rmin", "thermo_style custom step c_rmin", "run 100"]
    res = harness.run(mode, cmds, variables=["rmin"]).check()
    floor = RHO0 * (1 - ambient / B) ** (1 / GAMMA) if ambient else None
    if ambient:
        assert res.variables["rmin"] == pytest.approx(floor, rel=1e-12)
        assert tait(floor) == pytest.approx(-ambient, rel=1e-10)
    else:
        assert res.variables["rmin"] < RHO0 * (1 - 2.0e4 / B) ** (1 / GAMMA) - 1.0    # well below that floor


def extrapolation_scene(densities, g=(0.0, 0.0, -9.81)):
    """A solid particle (SPH-LSM type 2, atom 1) at x = -0.002 beside the x = 0 plane
    where 2 MPI ranks split the box, 12 fluid particles around it on both sides,
    and a second solid particle (atom 14) with no fluid in reach; no viscosity."""
    rng = np.random.default_rng(7)
    h, rho_s = 0.012, 2000.0
    xs = np.array([-0.002, 0.0, 0.0]) + rng.uniform(-0.014, 0.014, size=(12, 3))
    xs[:, 2] = np.abs(xs[:, 2]) + 0.003                 # the fluid above the solid particle
    xs = np.round(xs, 6)
    rho_f = rng.uniform(*densities, size=12)
    cmds = ["units si", "dimension 3", "boundary f f f", "atom_style atomic", "atom_modify map array",
            "region box block -0.1 0.1 -0.1 0.1 -0.1 0.1 units box", "create_box 2 box",
            "create_atoms 2 single -0.002 0.0 0.0 units box"]
    cmds += [f"create_atoms 1 single {x:.6f} {y:.6f} {z:.6f} units box" for x, y, z in xs]
    cmds += ["create_atoms 2 single -0.06 -0.06 -0.06 units box", "mass 1 0.001", "mass 2 0.002",
             "fix rho all property/atom d_rho ghost yes", "set atom 1 d_rho 1020.0", "set atom 14 d_rho 1003.0"]
    cmds += [f"set atom {k + 2} d_rho {r:.6f}" for k, r in enumerate(rho_f)]
    cmds += [f"pair_style sphlsm/fluid {h} viscosity none interface extrapolate {g[0]} {g[1]} {g[2]}",
             f"pair_coeff 1 1 {RHO0} {C0}", f"pair_coeff 2 2 {RHO0} {C0} solid {rho_s}",
             "comm_modify vel yes", "run 0"]
    return cmds, h, xs, np.round(rho_f, 6), rho_s


@pytest.mark.parametrize("densities", [(1000.0, 1012.0), (985.0, 999.0)], ids=["compressed", "suction"])
def test_interface_extrapolate(mode, densities):
    """'interface extrapolate gx gy gz' (Adami et al. 2012): an SPH-LSM particle
    takes the density of P = sum_f W (P_f + rho_f g.(x_i - x_f)) / sum_f W, held
    at or above P = 0 (suction: all fluid below rho0, so rho0), a solid particle
    with no fluid in reach keeps its density, and the fluid feels the solid with
    that density, across the ranks' boundary too (the ghost copy is sent anew)."""
    g = np.array([0.0, 0.0, -9.81])
    cmds, h, xs, rho_f, rho_s = extrapolation_scene(densities, g)
    res = harness.run(mode, cmds, atoms=["d_rho", "f"]).check()
    xi = np.array([-0.002, 0.0, 0.0])
    r = np.linalg.norm(xs - xi, axis=1)
    w = np.where(r < 2 * h, wendland(np.minimum(r, 2 * h), h)[0], 0.0)
    assert (w > 0).sum() >= 6 and (xs[w > 0, 0] > 0).sum() >= 2    # fluid in reach on both ranks' sides
    p = (w * (tait(rho_f) + rho_f * ((xi - xs) @ g))).sum() / w.sum()
    rho_i = RHO0 * (1 + max(p, 0.0) * GAMMA / (C0 ** 2 * RHO0)) ** (1 / GAMMA)
    if densities[1] < RHO0:
        assert p < 0 and rho_i == RHO0
    assert res["d_rho"][0] == pytest.approx(rho_i, rel=1e-12)
    assert res["d_rho"][13] == 1003.0
    # the pressure force of every fluid particle, by hand, with that density for the solid
    xa = np.vstack([xi, xs])
    rho = np.concatenate([[rho_i], rho_f])
    m = np.concatenate([[0.002 * RHO0 / rho_s], np.full(12, 0.001)])
    fluid = np.arange(1, 13)
    f = np.zeros((13, 3))
    for a in fluid:
        for b in range(13):
            d = xa[a] - xa[b]
            rab = np.linalg.norm(d)
            if b == a or rab >= 2 * h:
                continue
            f[a] += -0.001 * m[b] * (tait(rho[a]) / rho[a] ** 2 + tait(rho[b]) / rho[b] ** 2) * wendland(rab, h)[1] * d / rab
    assert res["f"][1:13] == pytest.approx(f[1:13], rel=1e-9, abs=1e-12 * np.abs(f).max())


def test_interface_extrapolate_restart(tmp_path):
    """The interface setting and its gravity vector travel in a restart file: the
    restarted job (no pair_style given) extrapolates the same density."""
    cmds, *_ = extrapolation_scene((1000.0, 1012.0))
    first = harness.run("plain", cmds, atoms=["d_rho"]).check()
    harness.run("plain", cmds + ["set atom 1 d_rho 1020.0", f"write_restart {tmp_path}/e.restart"]).check()
    again = ["atom_modify map array", f"read_restart {tmp_path}/e.restart", "fix rho all property/atom d_rho ghost yes",
             "comm_modify vel yes", "run 0"]
    res = harness.run("plain", again, atoms=["d_rho"]).check()
    assert res["d_rho"][0] != 1020.0 and res["d_rho"][0] == pytest.approx(first["d_rho"][0], rel=1e-14)


def test_no_boundary_pairs_listed(mode):
    """The pair style leaves boundary-boundary pairs out of the neighbour lists by itself (DBC needs none):
    LAMMPS' neighbour count of the walled box (neigh half: each pair once, ghosts included) equals the pairs
    within the list's cutoff, counted here over the periodic images (the box is shorter than two cutoffs,
    so a pair can meet through more than one), less those of two boundary particles."""
    import itertools
    cmds = [c.replace("neigh full", "neigh half") for c in walled_box("half")]
    cmds = [c for c in cmds if not c.startswith("run")]
    cmds += ["compute np all pair sphlsm/fluid", "thermo_style custom step c_np[1] c_np[2]", "run 0 post yes"]
    cmds += [f"variable {a}{e} equal {a}{e}" for a in "xyz" for e in ("lo", "hi")]
    cmds += ["variable listed equal c_np[1]", "variable reached equal c_np[2]"]
    res = harness.run(mode, cmds, atoms=["x", "type"],
                      variables=[f"{a}{e}" for a in "xyz" for e in ("lo", "hi")] + ["listed", "reached"]).check()
    assert "boundary-boundary pairs left out of the neighbor lists (1 type pair)" in res.log
    total = int(res.log.split("Total # of neighbors =")[1].split()[0])
    cut = float(res.log.split("master list distance cutoff =")[1].split()[0])
    lo = np.array([res.variables[a + "lo"] for a in "xyz"])
    hi = np.array([res.variables[a + "hi"] for a in "xyz"])
    x, wall = res["x"], res["type"] == 2
    h = float(res.log.split("SPH-LSM: pair_style sphlsm/fluid")[1].split()[0])
    pairs = walls = reach = reach_walls = 0
    for s in itertools.product((-1, 0, 1), repeat=3):             # (i, image of j): each pair twice over
        d = np.linalg.norm(x[:, None, :] - x[None, :, :] - np.array(s) * (hi - lo), axis=2)
        near, inside = d < cut, d < 2 * h
        if s == (0, 0, 0):
            np.fill_diagonal(near, False)
            np.fill_diagonal(inside, False)
        pairs += near.sum()
        walls += (near & wall[:, None] & wall[None, :]).sum()
        reach += inside.sum()
        reach_walls += (inside & wall[:, None] & wall[None, :]).sum()
    assert walls // 2 > 1000                                       # there were wall pairs to leave out
    assert total == (pairs - walls) // 2
    # compute pair sphlsm/fluid: the list's entries, and of them the pairs within the support 2h
    assert res.variables["listed"] == total
    assert res.variables["reached"] == (reach - reach_walls) // 2 < total

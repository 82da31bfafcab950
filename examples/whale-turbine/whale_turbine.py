#!/usr/bin/env python3
"""A minke whale struck by a tidal-turbine rotor, submerged (issue #6): builds
the scene, runs in.whale-turbine and writes the time histories, the frames
and a summary.

    python3 whale_turbine.py [--size small|production] [--speed 2.0] [--current 1.5] [--rpm 15]
                             [--tend T] [--dp DP] [--mode plain|kk] [--out DIR] [--frames N] [--dumps N]
                             [--steps N] [--sub yes|no] [--damage yes|no] [--inout] [--develop T]
                             [--quick] [--build-only]

The scene (doc/whale-turbine.md): a 7 m minke whale (python/sphlsm/whale.py;
skin, blubber and core, materials from potentials/minke_whale.tissues) with
its axis at radius --radius from the rotor axis, swimming at --speed through
water that flows at --current along +x into the plane x = 0 of an 18 m
three-blade rotor (python/sphlsm/turbine.py) turning at --rpm.  The water is
a block around the whale and the part of the blade's path that crosses it,
with free faces (no gravity); the blade that strikes starts just outside the
block, already turning, and is timed to sweep through the whale's axis when
a point --hit behind the snout (at --speed) crosses the rotor plane.

Written to --out (default build/results/whale-turbine): history.csv (time,
the whale's centre of mass and its velocity, the largest strain of the
connections still on per tissue, the force and axial torque on the rotor, SPH-LSM count, the
closest whale-rotor distance, the damaged volume per tissue), frames (PNG,
frame.* coloured by speed, damage.* the whale coloured by damage) and dumps
if asked, summary.json.  Connections break at their tissue's failure strain
(--damage no: never).  Checked every --check s: no atom lost, no NaN, water
density within 3 % of rho0, mass constant, every whale particle keeps its
tissue (its type is the tissue's LSM or SPH-LSM type).  --steps N: run N
steps only and report the cost per simulated second (for the production
size).

--develop T: the rotor's own flow first.  The block spans the rotor disc
(--margin past the tips, --wake past the rotor plane; with --quick the
small block instead: the mechanism only), the current flows through it
(--inout), and the rotor turns for T s with no whale in the water (from
rest: it reaches --rpm after --spinup s);
velocity probes upstream, before the rotor plane and in the wake
(develop.csv, develop.png) say when the flow has settled (from then on,
over one revolution at least, the means over each blade passage stay
within 2 % of the current of each other).  Then the whale comes in at --release-x
(include.release: the water where it is taken out) and the scene goes on
for --tend s; with --steps N only the development's cost is measured.
"""

import argparse
import json
import math
import shlex
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm import fluid, materials, scene, turbine, whale  # noqa: E402
from sphlsm.run import Checks, gather, instance, metric, write_summary  # noqa: E402

RHO0 = 1000.0
TISSUES = ("skin", "blubber", "core")
# block around the whale: half-widths across (y: the blade's path, z: radial) and reach behind/ahead (m)
# mach: c0 = the fastest speed in the water / mach; 0.05 holds the impact's density to 4.3 % at 1.3x the cost
# of 0.1 (16.7 %; doc/whale-turbine.md), the quick scene ends before the blade enters (0.44 % at 0.1)
SIZES = {"small": {"dp": 0.12, "half": 1.3, "behind": 0.6, "ahead": 1.5, "tend": 0.4, "mach": 0.05},
         "production": {"dp": 0.06, "half": 2.5, "behind": 1.0, "ahead": 3.0, "tend": 1.0, "mach": 0.05}}
QUICK = {"dp": 0.2, "half": 1.0, "behind": 0.4, "ahead": 0.8, "tend": 0.05, "mach": 0.1}


def arguments(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", default="small", choices=sorted(SIZES))
    ap.add_argument("--quick", action="store_true", help="a coarse, short version (validation --quick, tests)")
    ap.add_argument("--dp", type=float, help="particle spacing (default by size)")
    ap.add_argument("--tend", type=float, help="end time (s; default by size)")
    ap.add_argument("--speed", type=float, default=2.0, help="the whale's speed through the water (m/s)")
    ap.add_argument("--current", type=float, default=1.5, help="current along +x (m/s)")
    ap.add_argument("--rpm", type=float, default=15.0, help="rotor speed (rpm; tip speed 14 m/s at 15)")
    ap.add_argument("--radius", type=float, default=6.0, help="radius of the whale's axis from the rotor axis (m)")
    ap.add_argument("--hit", type=float, default=2.0, help="where the blade strikes: m behind the snout")
    ap.add_argument("--timing-speed", type=float, help="time the blade for this swimming speed instead (speed study)")
    ap.add_argument("--length", type=float, default=7.0, help="whale length (m)")
    ap.add_argument("--mach", type=float, help="c0 = fastest speed in the water / mach (default 0.05; --quick 0.1)")
    ap.add_argument("--viscosity", default="artificial 0.01", help="'artificial ALPHA' or 'laminar NU'")
    ap.add_argument("--delta", type=float, default=0.0, help="delta-SPH coefficient (0: off)")
    ap.add_argument("--ambient", type=float, default=4.0e5,
                    help="absolute pressure around the water (Pa; 4 bar at 30 m depth); 0: none")
    ap.add_argument("--ct", type=float, default=0.5)
    ap.add_argument("--sub", default="yes", choices=["yes", "no"], help="solid sub-cycling")
    ap.add_argument("--inout", action="store_true",
                    help="open boundaries: the current flows through the block (fix sphlsm/inout) instead of the "
                         "block drifting with it")
    ap.add_argument("--develop", type=float, default=0.0,
                    help="the rotor turns in the current for this long (s) before the whale comes in, so that its "
                         "flow develops (implies --inout; the block spans the rotor disc but with --quick); --tend "
                         "then counts from the whale's release")
    ap.add_argument("--release-x", type=float, default=-2.0, help="--develop: the snout's x at the release (m)")
    ap.add_argument("--wake", type=float, help="--develop: the block's reach past the rotor plane (m; default 4, "
                                               "--quick: its block's)")
    ap.add_argument("--margin", type=float, default=1.0, help="--develop: the block's reach past the rotor tips (m)")
    ap.add_argument("--spinup", type=float, default=1.0,
                    help="--develop: the rotor starts from rest and reaches --rpm after this long (s; at most --develop)")
    ap.add_argument("--damage", default="yes", choices=["yes", "no"],
                    help="connections break at their tissue's failure strain (potentials/minke_whale.tissues)")
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--chunk", type=int, default=20, help="LAMMPS steps between samples")
    ap.add_argument("--check", type=float, default=0.05, help="time between stability checks (s)")
    ap.add_argument("--frames", type=int, default=0, help="dump image every N steps (0: none)")
    ap.add_argument("--dumps", type=int, default=0, help="dump custom every N steps (0: none)")
    ap.add_argument("--steps", type=int, help="run this many steps only and report the cost per simulated second")
    ap.add_argument("--build-only", action="store_true", help="write the data file and the variables, do not run")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    size = dict(QUICK if a.quick else SIZES[a.size])
    if a.develop < 0:
        ap.error(f"--develop {a.develop}: a time >= 0 (s)")
    a.inout = a.inout or a.develop > 0
    a.dp = a.dp or size["dp"]
    a.mach = a.mach or size["mach"]
    a.tend = a.tend or size["tend"]
    a.t_end = a.develop + a.tend                                      # --tend counts from the whale's release
    a.geometry = size
    return a


def build(a, out):
    """The data file(s) and what the run needs to know: {variables, nwhale, tissue, bonds, kinds, ...}.
    With --develop: the rotor, the water and the zones in one file, the whale in another (include.release
    reads it in after the development)."""
    dp, half = a.dp, a.geometry["half"]
    omega = a.rpm * 2.0 * math.pi / 60.0
    vwhale = a.current + a.speed
    h = fluid.smoothing_length(dp, 3)
    zc = dp * round(a.radius / dp)                                    # on the lattice
    xw, tissue, bonds, kinds, _ = whale.build(a.length, dp)
    xw = xw * np.array([-1.0, 1.0, 1.0])                              # snout at x = 0, tail towards -x
    xw[:, 2] += zc
    r_out = zc + half
    probes = {}
    if a.develop > 0:
        # the whale comes in at release_x; the blade sweeps through its axis when the point --hit behind the
        # snout crosses the rotor plane, develop + t_hit after the start.  The block spans the rotor disc
        # (centred on the rotor axis) but with --quick (centred on the whale, as without --develop).
        shift = dp * round(a.release_x / dp)
        t_hit = (a.hit - shift) / (a.current + (a.timing_speed or a.speed))
        spinup = min(a.spinup, a.develop)
        phi = omega * (a.develop + t_hit - 0.5 * spinup)              # the angle turned by then, spin-up included
        wake = a.wake if a.wake is not None else a.geometry["ahead"] if a.quick else 4.0
        if not a.quick:
            half, zc0, r_out = turbine.RADIUS + a.margin, 0.0, turbine.RADIUS
        else:
            zc0 = zc
        xw[:, 0] += shift
        lo = np.array([shift - a.length - a.geometry["behind"], -half, zc0 - half])
        hi = np.array([wake, half, zc0 + half])
        # velocity probes at the whale's radius: where the snout starts, before the rotor plane, in the wake
        probes = {"p1": (shift, 0.0, zc), "p2": (-3.0 * h, 0.0, zc), "p3": (0.5 * wake, 0.0, zc)}
    else:
        lo = np.array([-a.length - a.geometry["behind"], -half, zc - half])
        hi = np.array([a.geometry["ahead"], half, zc + half])
        # the striking blade starts just outside the block (2h clear of it), turning: find its angle
        r_in = zc - half
        phi = 0.0
        while True:
            xr, _ = turbine.rotor(dp, phase=-phi, r_min=r_in - 2 * h)
            near = np.all((xr > lo - 2 * h) & (xr < hi + 2 * h), axis=1)
            if not near.any():
                break
            phi += 0.01
        t_hit = phi / omega
        # the snout at 0 + shift: the point --hit behind it crosses the rotor plane at t_hit
        shift = dp * round((a.hit - (a.current + (a.timing_speed or a.speed)) * t_hit) / dp)
        xw[:, 0] += shift
        lo[0] += shift
    rotor, _ = turbine.rotor(dp, phase=-phi)
    holes = [rotor] if a.develop > 0 else [xw, rotor]                 # the whale's hole is cut at its release
    water = scene.fluid_block(lo, hi, dp, bodies=holes)
    zones, ztypes = np.zeros((0, 3)), np.zeros(0, dtype=int)
    nbuf = int(math.ceil(2 * h / dp)) + 1                             # buffer layers: a full kernel and one
    inout = {}
    if a.inout:
        # an inlet of nbuf layers before the block and an outlet of nbuf after it, on the block's lattice
        inlet = scene.fluid_block(lo - [nbuf * dp, 0, 0], [lo[0] - 0.5 * dp, hi[1], hi[2]], dp, bodies=holes)
        outlet = scene.fluid_block([hi[0] + 0.5 * dp, lo[1], lo[2]], hi + [nbuf * dp, 0, 0], dp, bodies=holes)
        zones = np.concatenate([inlet, outlet])
        ztypes = np.concatenate([np.full(len(inlet), 9), np.full(len(outlet), 10)])
        ys, zs = water[:, 1], water[:, 2]
        inout = {"xin_lo": inlet[:, 0].min() - 0.5 * dp, "xin_hi": water[:, 0].min() - 0.5 * dp,
                 "xout_lo": water[:, 0].max() + 0.5 * dp, "xout_hi": outlet[:, 0].max() + 0.5 * dp,
                 "ylo": ys.min() - 0.5 * dp, "yhi": ys.max() + 0.5 * dp, "zlo": zs.min() - 0.5 * dp,
                 "zhi": zs.max() + 0.5 * dp}
    mats = materials.read()
    masses = [RHO0 * dp ** 3, RHO0 * dp ** 3] + [mats[t]["rho"] * dp ** 3 for t in TISSUES for _ in (0, 1)] \
        + [RHO0 * dp ** 3, RHO0 * dp ** 3]                          # 9, 10: inlet and outlet buffers
    R = turbine.RADIUS + 2 * h
    x_all = np.concatenate([xw, rotor, water, zones])
    box_lo = np.minimum(x_all.min(axis=0), [lo[0], -R, -R]) - 2 * h
    box_hi = np.maximum(x_all.max(axis=0), [hi[0], R, R]) + 2 * h
    data = out / "whale-turbine.data"
    title = "SPH-LSM minke whale and tidal-turbine rotor (examples/whale-turbine)"
    wtypes = 2 * tissue + 3
    rest = [np.full(len(rotor), 2), np.ones(len(water), dtype=int), ztypes]
    extra = {}
    if a.develop > 0:
        # the rotor's atoms first (IDs 1..nrotor), the whale's come after all others at its release
        scene.write_data(data, box_lo, box_hi, np.concatenate([rotor, water, zones]), np.concatenate(rest), 10,
                         masses, None, None, 2, title + ": the rotor and the water, no whale yet")
        scene.write_data(out / "whale.data", box_lo, box_hi, xw, wtypes, 10, masses, bonds, kinds, 2,
                         title + ": the whale (include.release)")
        # LAMMPS stores a connection on its first atom (newton_bond on): make room for the most any has
        extra = {"develop": a.develop, "spinup": spinup, "whaledata": str(out / "whale.data"),
                 "extrabonds": int(np.bincount(bonds[:, 0]).max()),
                 **{f"{p}{c}": v for p, xyz in probes.items() for c, v in zip("xyz", xyz)}}
    else:
        scene.write_data(data, box_lo, box_hi, x_all, np.concatenate([wtypes, *rest]), 10, masses, bonds, kinds,
                         2, title)
    vmax = max(omega * r_out + a.current, vwhale)                     # fastest speed in the water
    c0 = vmax / a.mach
    variables = {"data": str(data), "tissues": str(ROOT / "potentials/minke_whale.tissues"), "dp": dp,
                 "c0": c0, "omega": omega, "U": a.current, "Vw": a.speed, "Drep": vmax ** 2, "ct": a.ct,
                 "visc": a.viscosity, "delta": a.delta, "Pamb": a.ambient,
                 "sub": a.sub, "damage": int(a.damage == "yes"), "tend": a.t_end, "vmax": vmax,
                 "zcut": zc, "inout": int(a.inout), **inout, **extra, "here": str(HERE)}
    look = (np.array([-1.0, 0.0, zc]) - box_lo) / (box_hi - box_lo)           # the camera's centre, as fractions
    variables.update({"xc": look[0], "yc": look[1], "zc": look[2]})
    info = {"variables": variables, "nwhale": len(xw), "nrotor": len(rotor), "nwater": len(water),
            "nbuffer": len(zones), "develop": a.develop, "probes": probes,
            # atom IDs before the whale's and the rotor's first (the whale's, with --develop, at its release)
            "whale_id0": 0, "rotor_id0": 0 if a.develop > 0 else len(xw),
            "tissue": tissue, "bonds": bonds, "r0": np.where(kinds == 1, dp, math.sqrt(2.0) * dp),
            # per tissue: the connections with an end in it
            "bond_tissue": [(tissue[bonds[:, 0]] == t) | (tissue[bonds[:, 1]] == t) for t in range(len(TISSUES))],
            "t_hit": a.develop + t_hit, "phase": -phi, "snout0": shift,
            "block": [lo.tolist(), hi.tolist()], "h": h}
    (out / "scene.json").write_text(json.dumps({k: v for k, v in info.items()
                                                if k not in ("tissue", "bonds", "r0", "bond_tissue")}, indent=2))
    return info


def start(a, info, out):
    extra = []
    for k, v in info["variables"].items():
        extra += ["-var", k, str(v)]
    extra += ["-var", "drive", "1", "-var", "image", str(a.frames), "-var", "dump", str(a.dumps)]
    lmp = instance(a.mode, extra=extra)
    lmp.command(f"log {out / 'log.lammps'}")
    lmp.command(f"shell cd {out}")
    lmp.file(str(HERE / "in.whale-turbine"))
    lmp.command("thermo 1000")
    lmp.command("run 0 post no")
    return lmp


def connections_on(lmp, info):
    """Which of the whale's connections are still on: fix sphlsm/solid turns torn ones off (bond type 0)."""
    nb, raw = lmp.gather_bonds()
    rows = np.ctypeslib.as_array(raw).reshape(nb, 3)
    rows = rows[rows[:, 0] > 0]
    b, n = info["bonds"], info["whale_id0"] + info["nwhale"] + 1
    on = np.minimum(rows[:, 1], rows[:, 2]) * n + np.maximum(rows[:, 1], rows[:, 2])
    tags = b + 1 + info["whale_id0"]               # atom IDs: the whale's are consecutive
    return np.isin(np.minimum(tags[:, 0], tags[:, 1]) * n + np.maximum(tags[:, 0], tags[:, 1]), on)


def parts(ids, info):
    """The rows of gather()'s arrays (atom IDs `ids`, ascending) that hold the whale and the rotor (their IDs
    are consecutive; open boundaries create and delete others)."""
    w, r = (int(np.searchsorted(ids, info[k] + 1)) for k in ("whale_id0", "rotor_id0"))
    return slice(w, w + info["nwhale"]), slice(r, r + info["nrotor"])


def strains(xw, info, on):
    """Largest strain |r|/r0 - 1 (stretch or compression, by magnitude) per tissue (either end) of the
    connections still on; xw: the whale's positions."""
    b = info["bonds"]
    e = np.abs(np.linalg.norm(xw[b[:, 0]] - xw[b[:, 1]], axis=1) / info["r0"] - 1.0)
    return [float(e[mask & on].max()) if (mask & on).any() else 0.0 for mask in info["bond_tissue"]]


def develop(a, info, out, lmp):
    """The rotor turns in the current with no whale (--develop): the probes' velocities and the rotor's load
    over time, and when the flow settled (settled())."""
    checks = Checks(lmp, RHO0, inout="io", particle_mass=RHO0 * a.dp ** 3)
    names = [f"p{k}v{c}" for k in (1, 2, 3) for c in "xyz"]

    def sample(t):
        return [t] + [lmp.extract_variable(v) for v in names] + \
            [lmp.extract_compute("frotor", 0, 1)[k] for k in range(3)] + [lmp.extract_compute("trotor", 0, 0)]

    hist = [sample(lmp.get_thermo("time"))]
    if a.steps:        # cost only: a first chunk to settle the set-up, then the timed steps
        ok, wall, sim = checks.timed(a.steps, a.chunk)
        checks.take(lmp.get_thermo("time"))
        rows, steps = [sample(lmp.get_thermo("time"))], a.steps + a.chunk
        cost = wall / sim if ok and sim > 0 else float("nan")
    else:
        rows, steps, wall = checks.drive(a.develop, a.chunk, a.check, sample)
        cost = wall / max(lmp.get_thermo("time"), 1e-30)
    h = np.array(hist + rows)
    np.savetxt(out / "develop.csv", h, delimiter=",", comments="",
               header="t_s," + ",".join(f"{n}_m_s" for n in names) + ",Fx_rotor_N,Fy_rotor_N,Fz_rotor_N,Tx_rotor_Nm")
    period = 60.0 / a.rpm / 3.0                                       # one blade passage (s)
    return {"history": h, "checks": checks, "steps": steps, "wall_s": wall, "cost_s_per_s": cost,
            "period": period, **settled(h, period, a.current)}


def settled(h, period, U, tol=0.02):
    """When the flow settled: the probes' velocities averaged over each blade passage (whole passages only);
    settled from the first passage after which every probe's averages stay within tol x U of each other (max -
    min) to the end, over one revolution (3 passages) at least.  Returns {t_settled (None: not yet),
    last_change (the largest change between the last two passages, m/s), means}."""
    t, v = h[:, 0], h[:, 1:10]
    windows = [(t > k * period) & (t <= (k + 1) * period) for k in range(int(t[-1] / period + 1e-9))]
    means = np.array([v[w].mean(axis=0) for w in windows if w.any()])
    if len(means) < 2:
        return {"t_settled": None, "last_change": None, "means": means.tolist()}
    quiet = [k for k in range(len(means) - 2) if np.ptp(means[k:], axis=0).max() <= tol * U]
    return {"t_settled": quiet[0] * period if quiet else None,
            "last_change": float(np.abs(means[-1] - means[-2]).max()), "means": means.tolist()}


def release(a, info, lmp):
    """The whale comes into the developed flow: include.release reads it in (its IDs after every ID in
    use), include.whale sets it up; returns how many water particles made room for it."""
    info["whale_id0"] = int(gather(lmp, ids=True)[4].max())
    n = lmp.get_natoms()
    lmp.command(f"include {HERE / 'include.release'}")
    lmp.command(f"include {HERE / 'include.whale'}")
    lmp.command("run 0 post no")
    return int(n + info["nwhale"] - lmp.get_natoms())


def run(a, info, out, lmp):
    from scipy.spatial import cKDTree
    checks = Checks(lmp, RHO0, inout="io" if a.inout else None, particle_mass=RHO0 * a.dp ** 3)
    kept = {"tissues": True}
    worst = []

    def sample(t):
        x, types, _, _, ids = gather(lmp, ids=True)
        w, r = parts(ids, info)
        gap = float(cKDTree(x[r]).query(x[w])[0].min())
        f = [lmp.extract_compute("frotor", 0, 1)[k] for k in range(3)]
        return [t] + [lmp.extract_variable(v) for v in ("xw", "yw", "zw", "vxw", "vyw", "vzw")] \
            + strains(x[w], info, connections_on(lmp, info)) \
            + f + [lmp.extract_compute("trotor", 0, 0), lmp.extract_fix("iface", 0, 1, 3), gap,
                   lmp.extract_fix("sph", 0, 1, 5)] + [lmp.extract_compute("dvol", 0, 1)[k] for k in range(3)]

    def check(x, types):
        t = info["tissue"]
        w, r = parts(checks.ids, info)                  # the IDs of the x and types Checks.take gathered
        kept["tissues"] &= bool(np.all((types[w] == 2 * t + 3) | (types[w] == 2 * t + 4)))
        # where the water deviates most from rho0 (the check just taken found it): how far from the rotor and the whale
        row = checks.rows[-1]
        p = np.array(row["worst"]["x"])
        worst.append([row["t"], row["worst"]["rho_rel"], *p, float(np.linalg.norm(x[r] - p, axis=1).min()),
                      float(np.linalg.norm(x[w] - p, axis=1).min())])

    hist = [sample(lmp.get_thermo("time"))]
    if a.steps:        # cost only: a first chunk to settle the set-up, then the timed steps
        ok, wall, sim = checks.timed(a.steps, a.chunk)
        x, types, _ = checks.take(lmp.get_thermo("time"))
        check(x, types)
        rows, steps = [sample(lmp.get_thermo("time"))], a.steps + a.chunk
        result = {"cost_s_per_s": wall / sim if ok and sim > 0 else float("nan"), "timed_steps": a.steps,
                  "timed_wall_s": wall, "timed_sim_s": sim}
    else:
        rows, steps, wall = checks.drive(a.t_end, a.chunk, a.check, sample, check)
        result = {"cost_s_per_s": wall / max(lmp.get_thermo("time") - a.develop, 1e-30)}
    # open boundaries: water particles that entered the block and that left it
    flow = [lmp.extract_fix("io", 0, 1, k) for k in (2, 3)] if a.inout else [0.0, 0.0]
    lmp.close()
    h = np.array(hist + rows)
    np.savetxt(out / "checks.csv", np.array(worst).reshape(-1, 7), delimiter=",", comments="",
               header="t_s,rho_dev_water_max,x_m,y_m,z_m,distance_to_rotor_m,distance_to_whale_m")
    contact = h[:, 15] < 1.5 * a.dp
    result.update({
        "history": h, "steps": steps, "wall_s": wall, "particles": checks.natoms, "tend": float(h[-1, 0]),
        "stable": checks.stable, "failure": checks.failure, "worst": checks.worst, "tissues_kept": kept["tissues"],
        "check_metrics": checks.metrics(), "contact": bool(contact.any()),
        "t_contact": float(h[np.argmax(contact), 0]) if contact.any() else None,
        "peak_strain": {t: float(h[:, 7 + k].max()) for k, t in enumerate(TISSUES)},
        "peak_force": float(np.linalg.norm(h[:, 10:13], axis=1).max()),
        "dvy_whale": float(h[:, 5].max() - h[:, 5].min()), "nsub_median": float(np.median(h[1:, 16])),
        "damaged_volume": {t: float(h[-1, 17 + k]) for k, t in enumerate(TISSUES)},
        "entered": flow[0], "left": flow[1]})
    return result


COLUMNS = ("t_s,xcm_m,ycm_m,zcm_m,vxcm_m_s,vycm_m_s,vzcm_m_s,strain_skin,strain_blubber,strain_core,"
           "Fx_rotor_N,Fy_rotor_N,Fz_rotor_N,Tx_rotor_Nm,n_sphlsm,gap_whale_rotor_m,substeps,"
           "damaged_volume_skin_m3,damaged_volume_blubber_m3,damaged_volume_core_m3")


def frames_to_png(out):
    """LAMMPS built without libpng writes PPM: convert the frames (Pillow)."""
    from PIL import Image
    for p in sorted([*out.glob("frame.*.ppm"), *out.glob("damage.*.ppm")]):
        Image.open(p).save(p.with_suffix(".png"))
        p.unlink()


def plots(r, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    h = r["history"]
    fig, ax = plt.subplots(3, 2, figsize=(10, 10), sharex=True)
    ax[0, 0].plot(h[:, 0], h[:, 4], label="vx")
    ax[0, 0].plot(h[:, 0], h[:, 5], label="vy")
    ax[0, 0].plot(h[:, 0], h[:, 6], label="vz")
    ax[0, 0].set_ylabel("whale centre-of-mass velocity (m/s)")
    for k, t in enumerate(TISSUES):
        ax[0, 1].plot(h[:, 0], h[:, 7 + k], label=t)
    ax[0, 1].set_ylabel("largest connection strain")
    for k, c in enumerate("xyz"):
        ax[1, 0].plot(h[:, 0], h[:, 10 + k] / 1e3, label=f"F{c}")
    ax[1, 0].set_ylabel("force on the rotor (kN)")
    ax[1, 1].plot(h[:, 0], h[:, 15], label="gap")
    ax[1, 1].axhline(1.5 * r["dp"], color="k", lw=0.5, ls="--", label="contact")
    ax[1, 1].set_ylabel("closest whale-rotor distance (m)")
    for k, t in enumerate(TISSUES):
        ax[2, 0].plot(h[:, 0], h[:, 17 + k], label=t)
    ax[2, 0].set_ylabel("damaged volume (m$^3$)")
    ax[2, 1].plot(h[:, 0], h[:, 13] / 1e3, label="Tx")
    ax[2, 1].set_ylabel("torque on the rotor (kN m)")
    for a_ in ax.flat:
        a_.legend()
    for a_ in ax[2]:
        a_.set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out / "histories.png", dpi=100)
    plt.close(fig)


def plot_develop(d, out, U):
    """develop.png: the probes' axial velocity over the development, and its mean over each blade passage."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    h, T = d["history"], d["period"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, name in enumerate(("p1: where the snout starts", "p2: before the rotor plane", "p3: wake")):
        line, = ax.plot(h[:, 0], h[:, 1 + 3 * k], lw=0.8, label=name)
        if d["means"]:
            m = np.array(d["means"])[:, 3 * k]
            ax.step(T * np.arange(1, len(m) + 1), m, where="pre", color=line.get_color(), lw=2)
    ax.axhline(U, color="k", lw=0.5, ls="--", label="current")
    if d["t_settled"] is not None:
        ax.axvline(d["t_settled"], color="k", lw=0.5, label="settled")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("axial velocity of the water (m/s)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "develop.png", dpi=100)
    plt.close(fig)


def main(argv=None):
    a = arguments(argv)
    out = Path(a.out or ROOT / "build/results/whale-turbine").resolve()
    out.mkdir(parents=True, exist_ok=True)
    info = build(a, out)
    print(f"scene: {info['nwhale']} whale, {info['nrotor']} rotor, {info['nwater']} water particles "
          + (f"(+ {info['nbuffer']} inlet and outlet) " if a.inout else "") +
          f"(dp {a.dp} m, c0 {info['variables']['c0']:.0f} m/s); blade at the whale's axis at t = "
          f"{info['t_hit']:.3f} s")
    if a.build_only:
        print(" ".join(f"-var {k} {shlex.quote(str(v))}" for k, v in info["variables"].items()))
        return 0
    lmp = start(a, info, out)
    case = "whale-turbine" + ("-quick" if a.quick else "" if a.size == "small" else "-" + a.size) \
        + ("-develop" if a.develop > 0 else "")
    dev_metrics, runs = [], []
    if a.develop > 0:
        d = develop(a, info, out, lmp)
        c = d["checks"]
        dev_metrics = [*c.metrics("_develop"),
                       metric("develop_cost_s_per_simulated_s", d["cost_s_per_s"], None, None, None),
                       metric("develop_settled_s", d["t_settled"] if d["t_settled"] is not None else float("nan"),
                              None, None, None),
                       metric("develop_last_change_m_s", d["last_change"], None, None, None)]
        runs.append({"particles": c.natoms, "steps": d["steps"], "wall_s": d["wall_s"], "stage": "develop",
                     "period_s": d["period"], "passage_means_m_s": d["means"]})
        print(f"develop: {c.natoms} particles, {d['steps'] // 2} full steps to t = {lmp.get_thermo('time'):.3f} s in "
              f"{d['wall_s']:.0f} s ({d['cost_s_per_s']:.0f} s per simulated s); stable {c.stable}, water density "
              f"within {100 * c.worst['rho_dev']:.2f} %; settled at {d['t_settled']} s (passages of "
              f"{d['period']:.3f} s; last change {d['last_change']} m/s)")
        if not a.steps:
            plot_develop(d, out, a.current)
        if a.steps or not c.stable:
            lmp.close()
            write_summary(out, case, runs, dev_metrics, "the rotor's flow developing, no whale yet (--develop)")
            return 0 if c.stable else 1
        made_room = release(a, info, lmp)
        dev_metrics.append(metric("water_made_room", made_room, None, None, None))
        print(f"release at t = {lmp.get_thermo('time'):.3f} s: {info['nwhale']} whale particles in, {made_room} "
              "water particles out")
    r = run(a, info, out, lmp)
    r["dp"] = a.dp
    np.savetxt(out / "history.csv", r["history"], delimiter=",", header=COLUMNS, comments="")
    if a.frames:
        frames_to_png(out)
    if not a.steps:
        plots(r, out)
    metrics = [*dev_metrics, *r["check_metrics"],
               metric("tissues_kept", float(r["tissues_kept"]), 1.0, 0.0 if r["tissues_kept"] else 1.0, 0.0),
               metric("cost_s_per_simulated_s", r["cost_s_per_s"], None, None, None),
               metric("contact", float(r["contact"]), None, None, None),
               *[metric(f"peak_strain_{t}", v, None, None, None) for t, v in r["peak_strain"].items()],
               *[metric(f"damaged_volume_{t}_m3", v, None, None, None) for t, v in r["damaged_volume"].items()],
               metric("peak_rotor_force_N", r["peak_force"], None, None, None),
               metric("water_entered", r["entered"], None, None, None),
               metric("water_left", r["left"], None, None, None)]
    if not a.steps:
        # reached the end time (the last chunk may step past it): the error is the shortfall
        metrics.append(metric("end_time", r["tend"], a.t_end, min(0.0, r["tend"] / a.t_end - 1), 1e-9))
    keep = {k: v for k, v in r.items() if k != "history"}
    keep.update({"size": a.size, "quick": a.quick, "speed": a.speed, "current": a.current, "rpm": a.rpm,
                 "mode": a.mode, "sub": a.sub, "damage": a.damage, "t_hit": info["t_hit"]})
    write_summary(out, case, runs + [keep], metrics,
                  "no reference: a demonstration scene (the seed's Fig. 6); gates stability only. cost = wall s per "
                  "simulated s; strains are |r|/r0 - 1 of the connections; damaged volume = sum of damage x particle "
                  "volume; contact = the closest whale-rotor "
                  "distance below 1.5 dp")
    print(f"{r['particles']} particles, {r['steps'] // 2} full steps to t = {r['tend']:.3f} s in {r['wall_s']:.0f} s "
          f"({r['cost_s_per_s']:.0f} s per simulated s, {r['nsub_median']:.0f} sub-steps); stable {r['stable']}, "
          f"water density within {100 * r['worst']['rho_dev']:.2f} %, tissues kept {r['tissues_kept']}; contact "
          f"{r['contact']} (t = {r['t_contact']}), peak strain " +
          ", ".join(f"{t} {v:.3f}" for t, v in r["peak_strain"].items()) +
          "; damaged volume " + ", ".join(f"{t} {v:.4f}" for t, v in r["damaged_volume"].items()) + " m^3" +
          f"; peak rotor force {r['peak_force'] / 1e3:.1f} kN; whale vy range {r['dvy_whale']:.3f} m/s")
    ok = r["stable"] and r["tissues_kept"] and r["worst"]["rho_dev"] <= 0.03
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""3-D dam break with an obstacle: SPHERIC benchmark test 2 (Kleefsman et al.
2005, J. Comput. Phys. 206: 363-393).

    python3 dambreak3d.py [--dp 0.04] [--tend 2] [--walls dbc|mdbc] [--mode plain|kk] [--split y|auto]
                          [--balance none|start|fix] [--out DIR] [--plots]

Tank 3.22 x 1.0 x 1.0 m; water 1.228 m long (x from 1.992 to 3.22 m), 1.0 m
wide, 0.55 m deep; a box 0.161 x 0.403 x 0.161 m on the floor, x from 0.6635
to 0.8245 m, y from 0.295 to 0.698 m.  Walls, floor and box are dynamic
boundary particles (as many layers as the kernel support needs).  Pressure
probes on the box's water-facing face (x = 0.8245 m, y = 0.5 m) at z = 0.021,
0.061, 0.101, 0.141 m and on its top (z = 0.161 m) at x = 0.8035, 0.7635,
0.7235, 0.6835 m; free-surface height probes at x = 0.496, 0.992, 1.488,
2.638 m (y = 0.5 m).  Settings as DualSPHysics' dam-break case: Wendland
kernel, c0 = 20 sqrt(g H), artificial viscosity 0.01, delta-SPH 0.1,
XSPH 0.5, CFL 0.2.  Writes DIR/probes.txt (time series), DIR/summary.json
(with the measured impact time and peak pressure at P1, and the largest
density deviation, for which WCSPH's usual bound of 5 % is the tolerance)
and, with --plots, DIR/dambreak3d_probes.png.  Against the experiment's
values (experiment_kleefsman2005.json): P1's first rise above 1 kPa
(tolerance 15 ms), its first peak read where its kernel sum is above the
probe's threshold (goal 25 %: read over the first 40 ms after the rise, raw
samples, no time filter) and H4 at 0.5 s and 1.0 s (5 %), each where the run
reaches it.  --walls mdbc:
walls, floor and box take their densities from ghost nodes (pair_style
sphlsm/fluid boundary mdbc), mirrored across the tank's faces and the box's
nearest wet face.
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from sphlsm import fluid  # noqa: E402
from sphlsm.run import instance, metric, steps_to, write_summary  # noqa: E402

G, RHO0, H = 9.81, 1000.0, 0.55
PRESSURE = [(0.8245, 0.5, z) for z in (0.021, 0.061, 0.101, 0.141)] + [(x, 0.5, 0.161) for x in (0.8035, 0.7635, 0.7235, 0.6835)]
HEIGHTS = [(x, 0.5) for x in (0.496, 0.992, 1.488, 2.638)]
# wall sensors on the box's face at P1-P4 (fix sphlsm/probe wall: the boundary particles' pressure there)
WALLS = [(0.8245, 0.5, z) for z in (0.021, 0.061, 0.101, 0.141)]
NP = len(PRESSURE) + len(WALLS)    # the probe file: t, NP pressures, the heights, NP kernel sums


OBSTACLE = ((0.6635, 0.295, 0.0), (0.8245, 0.698, 0.161))
# the faces of the box that the water touches: x low and high, y low and high, top
OBSTACLE_FACES = [(0, 0), (0, 1), (1, 0), (1, 1), (2, 1)]


def obstacle_normals(x, t, n):
    """The box's particles' ghost-node vectors (across its nearest wet face) beside the walls' (fluid.box_normals)."""
    inside = fluid.inside_box_normals(x, OBSTACLE[0], OBSTACLE[1], OBSTACLE_FACES)
    return np.where(((t == 2) & np.any(inside != 0, axis=1))[:, None], inside, n)


def commands(dp, probe_file, every, walls="dbc", split="y"):
    h = fluid.smoothing_length(dp, 3)
    layers = int(-(-2 * h // dp))
    w = layers * dp
    c0 = 20.0 * math.sqrt(G * H)
    B = c0 * c0 * RHO0 / 7.0
    probe = " ".join([f"point {x} {y} {z}" for x, y, z in PRESSURE] + [f"wall {x} {y} {z}" for x, y, z in WALLS]
                     + [f"height {x} {y}" for x, y in HEIGHTS])
    cmds = [
        "units si", "dimension 3", "boundary f f f", "atom_style atomic", "atom_modify map array",
        f"lattice sc {dp} origin 0.5 0.5 0.5",
        f"region box block {-w} {3.22 + w} {-w} {1.0 + w} {-w} 1.0 units box"]
    if split == "y":    # ranks across the width: each a half of the water and walls at every time (the flow is in x-z)
        cmds += ["processors 1 * 1"]
    cmds += [
        "create_box 2 box", f"region water block 1.992 3.22 0 1.0 0 {H} units box", "create_atoms 1 region water",
        "region tank block 0 3.22 0 1.0 0 INF side out units box", "create_atoms 2 region tank",
        "region obstacle block {} {} {} {} {} {} units box".format(*(v for pair in zip(*OBSTACLE) for v in pair)),
        "create_atoms 2 region obstacle",
        f"mass * {RHO0 * dp ** 3}", "fix rho all property/atom d_rho ghost yes",
        f"variable rho0 atom {RHO0}*(1+{RHO0 * G}*({H}-z)*(z<{H})*(x>1.99)/{B})^(1/7)", "set group all d_rho v_rho0",
        f"pair_style sphlsm/fluid {h!r} viscosity artificial 0.01 delta 0.1 boundary {walls}",
        f"pair_coeff 1 1 {RHO0} {c0}", f"pair_coeff 2 2 {RHO0} {c0} boundary",
        "comm_modify vel yes", f"neighbor {0.1 * h} bin", "neigh_modify every 1 delay 0 check yes",
        "group water type 1", f"fix gravity water gravity {G} vector 0 0 -1",
        "fix sph all sphlsm/integrate xsph 0.5 cfl 0.2",
        f"fix probe all sphlsm/probe {every} file {probe_file} {probe} zrange 0 1.0",
        "compute prho water property/atom d_rho", "compute rmax water reduce max c_prho",
        "compute rmin water reduce min c_prho",
        "thermo_style custom step time f_sph c_rmax c_rmin", "thermo 200"]
    if walls == "mdbc":    # the walls' vectors (the box's: obstacle_normals, once the atoms exist)
        cmds += ["group walls type 2"] + fluid.box_normals("walls", [(0.0, 3.22), (0.0, 1.0), (0.0, None)])
        cmds += fluid.mdbc_neighbor_limits(3)
    # the same IDs on any number of ranks, once the pair style sets the ghosts' reach (before it: a warning)
    cmds += ["reset_atoms id sort yes"]
    return cmds, {"h": h, "c0": c0, "layers": layers}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dp", type=float, default=0.04)
    ap.add_argument("--tend", type=float, default=2.0)
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--walls", default="dbc", choices=["dbc", "mdbc"])
    ap.add_argument("--split", default="y", choices=["y", "auto"],
                    help="MPI ranks' domains: y: slabs across the tank's width (processors 1 * 1), each rank "
                         "a like share of water and walls throughout; auto: LAMMPS' grid (along x on 2 ranks: "
                         "one rank the water, the other walls)")
    ap.add_argument("--balance", default="none", choices=["none", "start", "fix"],
                    help="MPI ranks' load balance: none; start: once after the set-up (balance shift along the "
                         "split, weighted by neighbour counts); fix: also every 400 steps where the imbalance "
                         "passes 1.05")
    ap.add_argument("--out", default=".")
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--replot", action="store_true", help="only plot OUT/probes.txt of an earlier run")
    a = ap.parse_args(argv)
    if a.replot:
        plot(np.loadtxt(Path(a.out) / "probes.txt"), a.dp, Path(a.out))
        return
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    cmds, info = commands(a.dp, str(out / "probes.txt"), 10, a.walls, a.split)
    lmp = instance(a.mode, log=out / "log.lammps")
    lmp.commands_list(cmds)
    if a.walls == "mdbc":
        fluid.set_normals(lmp, obstacle_normals)
    lmp.command("run 0")
    axis = "y" if a.split == "y" else "x"
    if a.balance != "none":    # weigh the ranks' shares by their pairs (with split auto the water starts on one side)
        lmp.command(f"balance 1.0 shift {axis} 20 1.02 weight neigh 1.0")
    if a.balance == "fix":
        lmp.command(f"fix balance all balance 400 1.05 shift {axis} 10 1.02 weight neigh 1.0")
    me = lmp.extract_setting("world_rank")
    t0, steps, rmax, rmin = time.perf_counter(), 0, RHO0, RHO0
    while lmp.get_thermo("time") < a.tend:
        n = steps_to(lmp, a.tend, 200)
        lmp.command(f"run {n} pre {'no' if steps else 'yes'} post no")
        steps += n
        rmax = max(rmax, lmp.extract_compute("rmax", 0, 0))
        rmin = min(rmin, lmp.extract_compute("rmin", 0, 0))
    wall = time.perf_counter() - t0
    natoms, t_reached = lmp.get_natoms(), lmp.get_thermo("time")
    lib = lmp.lib
    lmp.close()
    if me == 0:
        report(a, out, natoms, steps, wall, t_reached, rmin, rmax, info)
    lib.lammps_mpi_finalize()    # every rank, after rank 0 has written: mpirun must not cut rank 0 short


def experiment():
    import json
    return json.loads((Path(__file__).resolve().parent / "experiment_kleefsman2005.json").read_text())


def first_rise(t, p):
    """The first time p is above 1 kPa where it reads water (None: never)."""
    up = np.isfinite(p) & (p > 1000.0)
    return float(t[np.argmax(up)]) if up.any() else None


def against_experiment(data):
    """P1's rise above 1 kPa and first peak (the largest value in the 40 ms after the rise, raw samples) against
    the experiment, read by the fluid point P1 and by the wall sensor W1 at the same place on the face, and H4's
    heights, where the run reaches them."""
    ref, t = experiment(), data[:, 0]
    out = []
    for name, p in (("P1", data[:, 1]), ("W1", data[:, 1 + len(PRESSURE)])):
        rise = first_rise(t, p)
        if rise is None:
            continue
        out.append(metric(f"{name}_rise_vs_experiment_s", rise, ref["P1_rise_1kPa_s"], rise - ref["P1_rise_1kPa_s"],
                          0.015))
        first = np.isfinite(p) & (t >= rise) & (t <= rise + 0.040)
        peak = float(np.max(p[first]))
        out.append(metric(f"{name}_first_peak_vs_experiment_Pa", peak, ref["P1_peak_Pa"], peak / ref["P1_peak_Pa"] - 1.0,
                          0.25))
    h4 = data[:, 1 + NP + 3]
    for when, href in ref["H4_m"].items():
        tw = float(when)
        if t[-1] >= tw - 1e-9:
            k = int(np.argmin(np.abs(t - tw)))
            out.append(metric(f"H4_t{tw:g}_vs_experiment_m", float(h4[k]), href, float(h4[k] / href - 1.0), 0.05))
    return out


def report(a, out, natoms, steps, wall, t_reached, rmin, rmax, info):
    data = np.loadtxt(out / "probes.txt")
    t, p1 = data[:, 0], data[:, 1]
    k1 = data[:, 1 + NP + len(HEIGHTS)]    # P1's kernel sum; p1 is NaN where it is below the threshold
    wet = np.isfinite(p1)
    rise = first_rise(t, p1)
    peak = float(np.nanmax(p1)) if np.any(wet) else None
    dev = max(rmax / RHO0 - 1.0, 1.0 - rmin / RHO0)
    metrics = [metric("max_density_deviation", dev, 0.0, dev, 0.05),
               metric("P1_impact_time_s", None if rise is None else float(rise), None, None, None),
               metric("P1_peak_pressure_Pa", peak, None, None, None),
               metric("P1_samples_in_water", float(wet.mean()), None, None, None),
               metric("P1_max_kernel_sum", float(k1.max()), None, None, None),
               *against_experiment(data)]
    p1_text = ("P1 reads no water in any sample (its kernel sum reached at most "
               f"{k1.max():.3g}, below the probe's threshold): no pressure there at this resolution"
               if peak is None else
               f"P1 in water in {100 * wet.mean():.0f} % of the samples, above 1 kPa first at t = "
               f"{'never' if rise is None else f'{rise:.3f} s'}, peak {peak:.0f} Pa")
    w1 = data[:, 1 + len(PRESSURE)]
    w_rise = first_rise(t, w1)
    p1_text += (f"; the wall sensor W1 there above 1 kPa first at "
                f"{'never' if w_rise is None else f'{w_rise:.3f} s'}, its largest {np.nanmax(w1):.0f} Pa")
    write_summary(out, "dambreak3d", [{"particles": natoms, "steps": steps, "wall_s": wall, "tend": t_reached}], metrics,
                  f"dp = {a.dp} m, h = {info['h']:.4g} m, c0 = {info['c0']:.3g} m/s, {info['layers']} boundary "
                  f"layers, walls {a.walls}; {p1_text}; probe series in probes.txt; "
                  "*_vs_experiment against experiment_kleefsman2005.json; W1: wall sensor (boundary particles) at P1")
    print(f"dp {a.dp}: {natoms} particles, {steps} steps, {wall:.0f} s; density within [{rmin:.1f}, {rmax:.1f}] "
          f"({100 * dev:.1f} %); {p1_text}")
    if a.plots:
        plot(data, a.dp, out)


def plot(data, dp, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = data[:, 0]
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for k in range(4):
        axes[0].plot(t, data[:, 1 + k] / 1e3, label=f"P{k + 1} (z = {PRESSURE[k][2]} m)")
    axes[0].plot(t, data[:, 1 + len(PRESSURE)] / 1e3, "k-", lw=0.8, label="W1, wall sensor at P1")
    ref = experiment()
    axes[0].plot([ref["P1_rise_1kPa_s"], ref["P1_peak_time_s"]], [1.0, ref["P1_peak_Pa"] / 1e3], "ko",
                 label="P1, experiment: rise, first peak")
    axes[1].plot([float(k) for k in ref["H4_m"]], list(ref["H4_m"].values()), "ks", label="H4, experiment")
    axes[0].set_ylabel("pressure (kPa)")
    axes[0].legend(fontsize=7)
    for k in range(4):
        axes[1].plot(t, data[:, 1 + NP + k], label=f"H at x = {HEIGHTS[k][0]} m")
    axes[1].set_ylabel("free surface (m)")
    axes[1].set_xlabel("time (s)")
    axes[1].legend(fontsize=7)
    fig.suptitle(f"SPHERIC test 2, dp = {dp} m")
    fig.tight_layout()
    fig.savefig(out / "dambreak3d_probes.png", dpi=120)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Kokkos kernel launches per fluid step of a sub-cycled /kk run, counted by a Kokkos Tools library
(bench/kokkos_launches.cpp, built beside the plugin): the stiff hard scene of unittest/test_hard_scenes.py, a
bone-stiff box (E = 10 GPa, 1900 kg/m^3, 6 x 6 particles) dropped into water at dp = 0.02 m, 2-D, where the
solid takes hundreds of elastic sub-steps per fluid step.  On a GPU each launch costs microseconds, on
OpenMP each is a barrier of the threads: what a sub-step launches is what sub-cycling costs beyond its
arithmetic.

    tools/devenv run -- python3 bench/launches.py [--plugin DIR] [--steps 40] [--out DIR]

--plugin: a folder with sphlsmplugin.so (default: the build's), e.g. a saved build of an earlier commit; the
counter library is the build's.  Prints launches per fluid step (parallel_for, _reduce, _scan, and fences)
and per elastic sub-step; with --out writes DIR/launches.json.
"""

import argparse
import ctypes
import json
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "python"))

BUILD = Path(os.environ.get("SPHLSM_ROOT", ROOT)) / "build" / "plugin"
# the stiff hard scene (unittest/test_hard_scenes.py: BASE and SCENES["stiff"]) as in.boxdrop's variables
SCENE = {"dim": 2, "rhos": 1900, "dp": 0.02, "E": 1e10, "a": 0.1, "v0": 0.0, "mach": 0.05, "ipress": "continuity",
         "drive": 1, "W": 0.4, "D": 0.2, "Ht": 1.0, "Hw": 1.0}


def counts(lib):
    out = (ctypes.c_uint64 * 4)()
    lib.sphlsm_launches(out)
    return list(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plugin", type=Path, default=BUILD, help="folder with the sphlsmplugin.so to count")
    ap.add_argument("--steps", type=int, default=40, help="LAMMPS steps counted (two a fluid step)")
    ap.add_argument("--out", type=Path)
    a = ap.parse_args(argv)
    tool = BUILD / "libsphlsm_launches.so"
    if not tool.exists():
        ap.error(f"no {tool}: build the plugin with Kokkos (tools/devenv build)")
    if a.steps % 2:
        ap.error("--steps must be even: a fluid step is two LAMMPS steps (predictor, corrector)")
    os.environ["KOKKOS_TOOLS_LIBS"] = str(tool)    # read when Kokkos starts, in the LAMMPS instance below
    os.environ["LAMMPS_PLUGIN_PATH"] = str(a.plugin.resolve())
    from sphlsm.run import start  # noqa: E402

    args = []
    for k, v in SCENE.items():
        args += ["-var", k, str(v)]
    lmp = start("kk", ROOT / "examples/boxdrop/in.boxdrop", args)
    lib = ctypes.CDLL(str(tool))    # the library Kokkos loaded: the same counters
    lmp.command("run 20 post no")    # past the set-up
    before = counts(lib)
    names = Path(os.environ.get("SPHLSM_RESULTS", ROOT / "build" / "results")) / "launches"
    names.mkdir(parents=True, exist_ok=True)
    lib.sphlsm_launches_by_name(str(names / "before.txt").encode())
    lmp.command(f"run {a.steps} post no")
    after = counts(lib)
    lib.sphlsm_launches_by_name(str(names / "after.txt").encode())
    nsub = lmp.extract_fix("sph", 0, 1, 5)
    lmp.close()
    fluid_steps = a.steps // 2
    per_step = [(y - x) / fluid_steps for x, y in zip(before, after)]
    kernels = sum(per_step[:3])
    taken = (int(nsub) + 1) // 2 + int(nsub)    # the predictor's sub-steps to n+1/2, the corrector's from n to n+1
    result = {"case": "stiff hard scene, /kk", "plugin": str(a.plugin), "fluid_steps": fluid_steps, "nsub": nsub,
              "substeps_per_fluid_step": taken, "per_fluid_step": dict(zip(("for", "reduce", "scan", "fence"), per_step)),
              "kernels_per_fluid_step": kernels, "kernels_per_substep": kernels / taken}
    print(f"{a.plugin}: nsub {nsub:g}, {taken} elastic sub-steps a fluid step; per fluid step {kernels:.0f} kernels "
          f"(for {per_step[0]:.0f}, reduce {per_step[1]:.0f}, scan {per_step[2]:.0f}), {per_step[3]:.0f} fences; "
          f"{kernels / taken:.2f} kernels and {per_step[3] / taken:.2f} fences a sub-step")
    first = {k: int(c) for c, k in (l.split(" ", 1) for l in (names / "before.txt").read_text().splitlines())}
    rows = sorted(((int(c) - first.get(k, 0)) / fluid_steps, k) for c, k in
                  (l.split(" ", 1) for l in (names / "after.txt").read_text().splitlines()))
    result["by_kernel_per_fluid_step"] = {k: n for n, k in reversed(rows) if n > 0}
    for n, k in reversed(rows[-12:]):
        if n > 0:
            print(f"  {n:8.1f}  {k[:110]}")
    if a.out:
        a.out.mkdir(parents=True, exist_ok=True)
        (a.out / "launches.json").write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()

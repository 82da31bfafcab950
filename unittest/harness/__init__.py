"""Test harness of SPH-LSM: run a LAMMPS job plain, under Kokkos-OpenMP or on
2 MPI ranks, each in its own process (one Kokkos configuration per process),
and hand back per-atom arrays sorted by atom ID."""

import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphlsm.run import kokkos_args

HERE = Path(__file__).resolve().parent
RUNNER = HERE / "runner.py"
MODES = ("plain", "kk", "mpi")

MODE_ARGS = {
    "plain": [],
    "kk": kokkos_args(2),    # SPHLSM_KOKKOS_DEVICE='g 1': on a GPU (tools/gpu_test.sh)
    "mpi": [],
}
MODE_THREADS = {"plain": "1", "kk": "2", "mpi": "1"}
MODE_RANKS = {"plain": 1, "kk": 1, "mpi": 2}


class LammpsError(AssertionError):
    pass


# Timeouts guard against a hung job, not against a slow machine: each is a quiet machine's allowance times
# how much slower this one runs now, from a small fixed job timed once a test session, plain and (whose
# threads wait for each other at every kernel, so that a loaded machine slows it most) Kokkos on 2 threads.
CALIBRATION_S = {"plain": 0.95, "kk": 0.9}    # its wall times (s) on a quiet 2-core machine: 0.93-0.97, 0.86-0.91
CALIBRATION = ["units si", "dimension 3", "boundary p p p", "atom_style atomic", "lattice sc 0.01",
               "region box block 0 20 0 20 0 20", "create_box 1 box", "create_atoms 1 box", "mass 1 0.001",
               "fix rho all property/atom d_rho ghost yes", "set group all d_rho 1000", "pair_style sphlsm/fluid 0.015",
               "pair_coeff * * 1000 20", "comm_modify vel yes", "fix sph all sphlsm/integrate dt 1e-5", "run 100"]


def time_scale():
    """How many times slower than a quiet machine this one runs (at least 1): the calibration job's wall time
    over CALIBRATION_S, the larger of the plain and the kk ratio, measured once and kept in SPHLSM_TIME_SCALE
    for the processes the tests start."""
    if "SPHLSM_TIME_SCALE" not in os.environ:
        import time
        scale = 1.0
        for mode in ("plain", "kk") if have_kokkos() else ("plain",):
            t0 = time.perf_counter()
            run(mode, CALIBRATION, timeout=3600).check()
            scale = max(scale, (time.perf_counter() - t0) / CALIBRATION_S[mode])
        os.environ["SPHLSM_TIME_SCALE"] = repr(scale)
    return float(os.environ["SPHLSM_TIME_SCALE"])


def scaled(seconds):
    """A timeout of `seconds` on a quiet machine, on this one."""
    return seconds * time_scale()


@dataclass
class Result:
    mode: str
    atoms: dict = field(default_factory=dict)
    variables: dict = field(default_factory=dict)
    error: str | None = None
    nprocs: int = 1
    log: str = ""

    def __getitem__(self, name):
        return self.atoms[name]

    def check(self):
        """Raise with the LAMMPS message if the job failed."""
        if self.error:
            raise LammpsError(f"LAMMPS failed ({self.mode}): {self.error}\n--- log tail ---\n"
                              + "\n".join(self.log.splitlines()[-30:]))
        return self


def run(mode, commands, atoms=(), variables=(), bonds=False, timeout=None, ranks=None):
    """Run `commands` (list of LAMMPS commands) in `mode`; gather `atoms`
    ([(name, count)] or names with count 3 for x/v/f and 1 otherwise); timeout: seconds (default 600 on a
    quiet machine, scaled)."""
    timeout = timeout or scaled(600)
    spec = []
    for a in atoms:
        if isinstance(a, str):
            spec.append([a, 3 if a in ("x", "v", "f") else 1])
        else:
            spec.append(list(a))
    nranks = ranks or MODE_RANKS[mode]
    args, threads = MODE_ARGS[mode], MODE_THREADS[mode]
    if mode == "kk" and nranks > 1:    # 2 cores: one thread per rank
        args, threads = kokkos_args(1), "1"
    job = {"args": args, "commands": list(commands), "atoms": spec,
           "variables": list(variables), "bonds": bonds}
    with tempfile.TemporaryDirectory(prefix="sphlsm-") as tmp:
        jobfile, outfile = os.path.join(tmp, "job.json"), os.path.join(tmp, "out.npz")
        with open(jobfile, "w") as fh:
            json.dump(job, fh)
        env = dict(os.environ, OMP_NUM_THREADS=threads, OMP_PROC_BIND="false")
        cmd = [sys.executable, str(RUNNER), jobfile, outfile]
        if nranks > 1:
            cmd = ["mpirun", "-np", str(nranks), "--bind-to", "none"] + cmd
        proc = subprocess.run(cmd, env=env, cwd=tmp, capture_output=True, text=True, timeout=timeout)
        log = Path(outfile + ".log").read_text() if os.path.exists(outfile + ".log") else ""
        if not os.path.exists(outfile):
            raise LammpsError(f"runner died ({mode}, exit {proc.returncode}):\n{proc.stdout[-3000:]}\n"
                              f"{proc.stderr[-3000:]}\n--- log tail ---\n" + "\n".join(log.splitlines()[-30:]))
        with np.load(outfile) as data:
            meta = json.loads(str(data["meta"]))
            arrays = {k: data[k] for k in data.files if k != "meta"}
    return Result(mode=mode, atoms=arrays, variables=meta["variables"], error=meta["error"],
                  nprocs=meta["nprocs"], log=log)


def have_kokkos():
    """True if this LAMMPS has KOKKOS and the plugin its /kk styles."""
    probe = subprocess.run(
        [sys.executable, "-c",
         "from lammps import lammps; l = lammps(cmdargs=['-nocite', '-log', 'none', '-screen', 'none']);"
         "print(int(l.has_package('KOKKOS')), int(l.has_style('bond', 'sphlsm/spring/kk')))"],
        capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    return probe.stdout.split() == ["1", "1"]

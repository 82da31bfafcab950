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


def run(mode, commands, atoms=(), variables=(), bonds=False, timeout=600, ranks=None):
    """Run `commands` (list of LAMMPS commands) in `mode`; gather `atoms`
    ([(name, count)] or names with count 3 for x/v/f and 1 otherwise)."""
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

"""What the benchmarks share: each variant runs in its own process (one
Kokkos configuration per process, MPI ranks through mpirun), reports a JSON
line, and the result goes to DIR/bench.json."""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

from sphlsm.run import kokkos_args


def run_variant(script, args, kk=False, ranks=1, threads=2):
    """Run `script --worker ARGS --logdir TMP [--kk]` (with `threads` OpenMP threads) and return its last JSON line."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, str(script), "--worker", *args, "--logdir", tmp] + (["--kk"] if kk else [])
        if ranks > 1:
            cmd = ["mpirun", "-np", str(ranks), "--bind-to", "none"] + cmd
        env = dict(os.environ, OMP_NUM_THREADS=str(threads) if kk else "1", OMP_PROC_BIND="false")
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if proc.returncode != 0:
            raise RuntimeError(f"{Path(script).name} variant failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
        return json.loads(proc.stdout.strip().splitlines()[-1])


def parser(doc, worker_value=False):
    """The argument parser of a benchmark with the options every one has:
    --quick, --out, and the worker's own (--worker, with a value if
    worker_value, --kk, --logdir; set by run_variant)."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out")
    if worker_value:
        ap.add_argument("--worker", help=argparse.SUPPRESS)
    else:
        ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--kk", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--logdir", help=argparse.SUPPRESS)
    return ap


def lammps_args(kk):
    return ["-nocite", "-screen", "none"] + (kokkos_args() if kk else [])


def finalize(lib):
    """End Kokkos and MPI of this worker (not lmp.finalize(): it would end this Python too)."""
    lib.lammps_kokkos_finalize()
    lib.lammps_mpi_finalize()


def machine():
    return f"{platform.node()} {platform.machine()} {os.cpu_count()} cores"


def write(out, result):
    for m in result["metrics"]:
        m["ratio"] = m["ours"] / m["peer"]
    if out:
        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / "bench.json").write_text(json.dumps(result, indent=2))
    print(json.dumps(result, indent=2))

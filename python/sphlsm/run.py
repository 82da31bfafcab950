"""What the example drivers share: a LAMMPS instance in a harness mode, and
the validation summary ({"case", "particles", "steps", "wall_s", "metrics"})."""

import json
import os
from pathlib import Path


def instance(mode="plain", log="none", extra=()):
    """A LAMMPS instance, plain or Kokkos-OpenMP with OMP_NUM_THREADS threads;
    `extra`: more command-line arguments (-var name value ...)."""
    from lammps import lammps
    args = ["-nocite", "-log", str(log), "-screen", "none", *extra]
    if mode == "kk":
        args += ["-k", "on", "t", os.environ.get("OMP_NUM_THREADS", "2"), "-sf", "kk"]
    return lammps(cmdargs=args)


def metric(name, value, reference, error, tolerance):
    """One metric of a summary; pass is None where there is no tolerance."""
    ok = None if tolerance is None or error is None else bool(abs(error) <= tolerance)
    return {"name": name, "value": value, "reference": reference, "error": error, "tolerance": tolerance, "pass": ok}


def write_summary(out, case, runs, metrics, notes=""):
    """Write out/summary.json for `runs` (dicts with particles, steps, wall_s)."""
    summary = {"case": case, "particles": max(r["particles"] for r in runs), "steps": sum(r["steps"] for r in runs),
               "wall_s": sum(r["wall_s"] for r in runs), "metrics": metrics, "notes": notes}
    if out:
        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / "summary.json").write_text(json.dumps(summary, indent=2, default=lambda o: o.item()))
    return summary

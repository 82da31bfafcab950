"""What the example drivers share: a LAMMPS instance in a harness mode, and
the validation summary ({"case", "particles", "full_steps", "lammps_steps", "t_end", "wall_s", "metrics"})."""

import json
import math
import os
from pathlib import Path


def kokkos_args(threads=None):
    """The command-line arguments of a /kk run: Kokkos on the device SPHLSM_KOKKOS_DEVICE names (LAMMPS' '-k
    on' words, e.g. 'g 1' for one GPU of a CUDA build) if set, else on `threads` OpenMP threads (default
    OMP_NUM_THREADS, else 2)."""
    device = os.environ.get("SPHLSM_KOKKOS_DEVICE", "").split()
    spec = device or ["t", str(threads or os.environ.get("OMP_NUM_THREADS", "2"))]
    return ["-k", "on", *spec, "-sf", "kk"]


def instance(mode="plain", log="none", extra=()):
    """A LAMMPS instance, plain or Kokkos (kokkos_args);
    `extra`: more command-line arguments (-var name value ...)."""
    from lammps import lammps
    args = ["-nocite", "-log", str(log), "-screen", "none", *extra]
    if mode == "kk":
        args += kokkos_args()
    return lammps(cmdargs=args)


def metric(name, value, reference, error, tolerance):
    """One metric of a summary; pass is None where there is no tolerance."""
    ok = None if tolerance is None or error is None else bool(abs(error) <= tolerance)
    return {"name": name, "value": value, "reference": reference, "error": error, "tolerance": tolerance, "pass": ok}


def write_summary(out, case, runs, metrics, notes="", per_step=2):
    """Write out/summary.json for `runs` (dicts with particles, steps: LAMMPS steps, wall_s, and the simulated
    time reached as tend where known): full_steps counts whole time steps, `per_step` LAMMPS steps each (2:
    fix sphlsm/integrate's symplectic steps; 1: fix nve), t_end the latest simulated time of the runs (None
    where none said)."""
    steps = sum(r["steps"] for r in runs)
    ends = [r["tend"] for r in runs if r.get("tend") is not None]
    summary = {"case": case, "particles": max(r["particles"] for r in runs), "full_steps": steps // per_step,
               "lammps_steps": steps, "t_end": max(ends) if ends else None,
               "wall_s": sum(r["wall_s"] for r in runs), "metrics": metrics, "notes": notes}
    if out:
        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / "summary.json").write_text(json.dumps(summary, indent=2, default=lambda o: o.item()))
    return summary


def steps_to(lmp, t_stop, chunk):
    """LAMMPS steps for the next run towards simulated time t_stop: `chunk`, or fewer to end at the first
    full step at or past t_stop at the present time step (whole symplectic steps of 2 LAMMPS steps of
    update->dt; a time step that shrinks on the way leaves a short run more)."""
    left = (t_stop - lmp.get_thermo("time")) / lmp.extract_global("dt")
    return max(2, min(chunk, 2 * math.ceil(left / 2 - 1e-9)))


def gather(lmp, ids=False):
    """Positions, types, densities and masses (per atom, or per type) of all atoms, in atom-ID order (numpy);
    with ids, the IDs (ascending) too.  The IDs need not be consecutive (open boundaries create and delete
    atoms)."""
    import numpy as np
    n = lmp.get_natoms()

    def concat(name, dtype, count):
        a = np.ctypeslib.as_array(lmp.gather_concat(name, dtype, count))
        return a.reshape(n, count) if count > 1 else a.reshape(n)

    tags = concat("id", 0, 1)
    order = np.argsort(tags, kind="stable")
    types = concat("type", 0, 1)[order].copy()
    if lmp.extract_setting("rmass_flag"):
        m = concat("rmass", 1, 1)[order].copy()
    else:
        per_type = np.ctypeslib.as_array(lmp.extract_atom("mass"), shape=(lmp.extract_setting("ntypes") + 1,))
        m = per_type[types]
    out = concat("x", 1, 3)[order].copy(), types, concat("d_rho", 1, 1)[order].copy(), m
    return (*out, tags[order].copy()) if ids else out


class Checks:
    """The stability checks of the coupled examples, taken now and then over a
    run: no atom lost, no NaN, the largest |rho/rho0 - 1| of the fluid (type
    `fluid`), total mass constant; `worst` keeps the extremes, with the time
    of the largest density deviation."""

    def __init__(self, lmp, rho0=1000.0, fluid=1, inout=None, particle_mass=None):
        _, types, _, m = gather(lmp)
        self.lmp, self.rho0, self.fluid = lmp, rho0, fluid
        self.failure = None    # the LAMMPS error that ended the run, if one did
        self.natoms0, self.mass0 = len(types), float(m.sum())
        # open boundaries (fix sphlsm/inout ID): atoms and mass change by what it created and deleted
        self.inout, self.particle_mass = inout, particle_mass
        self.made0 = self.made()
        self.natoms = self.natoms0
        self.rows = []
        self.ids = None        # the atom IDs of the last check (take)
        self.worst = {"rho_dev": 0.0, "t_rho_dev": 0.0, "mass_dev": 0.0}

    def made(self):
        """Atoms created less atoms deleted by the open boundaries (0 without)."""
        if not self.inout:
            return 0
        return round(self.lmp.extract_fix(self.inout, 0, 1, 0) - self.lmp.extract_fix(self.inout, 0, 1, 1))

    def take(self, t):
        """Check at time t; returns (x, types) for the caller's own checks and whether to go on.  The row
        also keeps where the fluid's density deviates most: that particle's index, position and rho/rho0 - 1."""
        import numpy as np
        x, types, rho, m, self.ids = gather(self.lmp, ids=True)    # ids: for a caller's check(x, types)
        net = self.made() - self.made0
        self.natoms = self.natoms0 + net
        mass0 = self.mass0 + (self.particle_mass * net if net else 0.0)
        fluid = np.flatnonzero(types == self.fluid)
        i = fluid[np.argmax(np.abs(rho[fluid] / self.rho0 - 1))]
        dev = float(abs(rho[i] / self.rho0 - 1))
        row = {"t": t, "natoms": len(types), "expected": self.natoms, "finite": bool(np.isfinite(x).all() and np.isfinite(rho).all()),
               "rho_dev": dev, "mass": float(m.sum()),
               "worst": {"index": int(i), "x": x[i].tolist(), "rho_rel": float(rho[i] / self.rho0 - 1)}}
        self.rows.append(row)
        if dev > self.worst["rho_dev"]:
            self.worst["rho_dev"], self.worst["t_rho_dev"] = dev, t
        self.worst["mass_dev"] = max(self.worst["mass_dev"], abs(row["mass"] / mass0 - 1))
        return x, types, row["finite"] and row["natoms"] == row["expected"]

    def advance(self, steps):
        """Run `steps` more steps; a LAMMPS error (lost atoms, NaN) ends the run
        as a failed check instead of the script.  Returns whether to go on."""
        try:
            self.lmp.command(f"run {steps} pre no post no")
            return True
        except Exception as e:    # the lammps module raises a plain Exception
            self.failure = str(e).strip()
            return False

    def timed(self, steps, settle):
        """Cost only: `settle` steps to settle the set-up, then `steps` timed ones.  Returns (whether to go
        on, their wall time in s, the simulated time they took)."""
        import time
        self.advance(settle)
        t0, s0 = time.perf_counter(), self.lmp.get_thermo("time")
        ok = self.advance(steps)
        return ok, time.perf_counter() - t0, self.lmp.get_thermo("time") - s0

    def drive(self, tend, chunk, every, sample, check=None):
        """Run to time tend in chunks of `chunk` steps: after each, append
        sample(t) to the history; every `every` time units (and at the end) take
        the checks, and call check(x, types) for the caller's own.  Stops early
        when a check or LAMMPS fails; the last chunk ends at the first full step past tend (steps_to).
        Returns (history rows, LAMMPS steps, wall s)."""
        import time
        hist, steps, next_check = [], 0, self.lmp.get_thermo("time") + every
        t0 = time.perf_counter()
        while self.lmp.get_thermo("time") < tend:
            n = steps_to(self.lmp, tend, chunk)
            if not self.advance(n):
                break
            steps += n
            t = self.lmp.get_thermo("time")
            hist.append(sample(t))
            if t >= next_check or t >= tend:
                next_check += every
                x, types, go_on = self.take(t)
                if check:
                    check(x, types)
                if not go_on:
                    break
        return hist, steps, time.perf_counter() - t0

    @property
    def stable(self):
        return self.failure is None and all(r["finite"] and r["natoms"] == r["expected"] for r in self.rows)

    def metrics(self, suffix="", rho_tol=0.03):
        w = self.worst
        return [metric(f"rho_dev{suffix}", w["rho_dev"], 0.0, w["rho_dev"], rho_tol),
                metric(f"mass_dev{suffix}", w["mass_dev"], 0.0, w["mass_dev"], 1e-12),
                metric(f"stable{suffix}", float(self.stable), 1.0, 0.0 if self.stable else 1.0, 0.0)]


def start(mode, script, extra=(), log=None):
    """A LAMMPS instance that has read `script` (with -var drive 1 among `extra`:
    set up, not run) and run 0 steps, so that the lumped masses are set."""
    lmp = instance(mode, extra=extra)
    lmp.command(f"log {log or 'none'}")
    lmp.file(str(script))
    lmp.command("thermo 2000")
    lmp.command("run 0 post no")
    return lmp


def coupled_arguments(ap, tend, dp, chunk):
    """The command-line options the coupled examples share."""
    ap.add_argument("--tend", type=float, default=tend)
    ap.add_argument("--dp", type=float, default=dp)
    ap.add_argument("--zeta", type=float, default=0.05, help="damping ratio of one connection")
    ap.add_argument("--ct", type=float, default=0.5, help="elastic time-step coefficient (seed Eq. 25)")
    ap.add_argument("--sub", default="yes", choices=["yes", "no"], help="solid sub-cycling")
    ap.add_argument("--chunk", type=int, default=chunk, help="LAMMPS steps between samples")
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--out")


def coupled_variables(a):
    """-var arguments of the shared options."""
    return ["-var", "dp", str(a.dp), "-var", "zeta", str(a.zeta), "-var", "ct", str(a.ct), "-var", "sub", a.sub,
            "-var", "drive", "1"]

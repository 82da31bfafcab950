#!/usr/bin/env python3
"""What accuracy costs in time: every validation case over resolutions and
options, error against its reference beside wall time, written as a report.

    python3 bench/accuracy_cost.py [--quick] [--cases C ...] [--update] [--out DIR] [--report FILE] [--mode plain|kk]

Each point runs a validation example (examples/*/*.py) as its own process
with the settings of the point, reads the summary.json it writes (error,
particles, steps) and measures its wall time and peak memory (the child's
maximum resident set).  The report (default doc/accuracy-cost.md) has a
table per case, its Pareto front (the points no other point beats in both
error and time), the cheapest point that reaches 1 %, 5 % and 10 %, and the
observed order of convergence with resolution (the slope of log error
against log spacing over the resolution sweep); one PNG per case plots error
against wall time, each point labelled.  The precision case measures the
bond style's accumulation modes (double, float, compensated float) on a
stiff lattice against double; the Poiseuille and 2-D dam-break cases sweep
the fluid pair's (pair_style sphlsm/fluid precision float|kahan).  Cases without a stored reference
(the 3-D dam break's probes, the gate's displacements, the whale-turbine
scene) report cost only.

--quick runs a few small points per case (minutes; CI tests that the report
has every case with finite numbers); the full sweep takes hours here, so
--cases with --update reruns some cases and keeps the others of the folder's
accuracy_cost.json (each case's table says how, when and in which mode its
points ran) and the reading written by hand into the report between the
markers of NOTES.  The store is named after the report (accuracy-cost.md:
accuracy_cost.json; the plots img/accuracy-cost-CASE.png).  Times
are on a shared 2-core machine: read ratios, not digits.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def beam_error(s, point):
    m = [x for x in s["metrics"] if x["name"].startswith("tip_cell")]
    return abs(m[0]["error"])


def max_error(prefix):
    return lambda s, point: max(abs(x["error"]) for x in s["metrics"] if x["name"].startswith(prefix))


def mean_error(prefix):
    def f(s, point):
        e = [abs(x["error"]) for x in s["metrics"] if x["name"].startswith(prefix)]
        return sum(e) / len(e)
    return f


def boxdrop_error(s, point):
    """Height error as a fraction of the box side (the summary gives it in spacings dp)."""
    m = [x for x in s["metrics"] if x["name"].startswith("height_")][0]
    return abs(m["error"]) * point["h"] / point.get("a", 0.2)


def relative_error(name):
    """|error / reference| of the summary's metric `name` (an error stated in the metric's own unit)."""
    def error(s, point):
        m = next((x for x in s["metrics"] if x["name"] == name), None)
        return None if m is None or m["error"] is None or not m["reference"] else abs(m["error"] / m["reference"])
    return error


def no_reference(s, point):
    return None


def against_finest(metric):
    """Cases without a stored reference: the error is the change of the summary's `metric` from its value at the
    finest resolution point (self-convergence; that point has none).  Set by the_finest, after the case ran."""
    def error(s, point):
        return None
    error.metric = metric
    return error


def sound(row):
    """A point that ran and passed its stability checks: one the front, the orders and the cheapest settings use."""
    return "failed" not in row and "gates_failed" not in row


def the_finest(rows, error):
    """Fill in the errors of a case measured against_finest: |value / value at the smallest h - 1|."""
    if not hasattr(error, "metric"):
        return rows
    good = [r for r in rows if sound(r) and r.get("value") is not None]
    base = [r for r in good if not r["option"]]
    if not base:
        return rows
    ref = min(base, key=lambda r: r["h"])
    for r in good:
        r["error"] = None if r is ref or ref["value"] == 0 else abs(r["value"] / ref["value"] - 1)
    return rows


def P(label, args, h, **extra):
    return dict(label=label, args=args, h=h, **extra)


# the walls (pair_style sphlsm/fluid boundary) and delta-SPH's hydrostatic correction, beside DBC with Molteni's term
WALLS = (("mdbc", ["--walls", "mdbc"]), ("fourtakas", ["--ddt", "fourtakas"]),
         ("mdbc fourtakas", ["--walls", "mdbc", "--ddt", "fourtakas"]))


# the box drops' SPH-LSM pressure: the seed's (the resolution points) and the extrapolated one (an option)
INTERFACES = (("", "continuity"), ("extrapolate", "extrapolate"))


# case: (script, what the error is, error(summary, point), quick points, full points); h: the spacing
CASES = {
    "beam": ("examples/beam/beam.py", "|tip deflection / Timoshenko - 1|, cell model, E = 10 MPa", beam_error,
             [P(f"N={n} {p}", ["--N", str(n), "--protocol", "relax", "--precision", p], 0.1 / (n - 1))
              for n, p in ((4, "double"), (6, "double"), (4, "float"), (4, "kahan"))],
             [P(f"N={n} {p}", ["--N", str(n), "--protocol", "relax", "--precision", p], 0.1 / (n - 1))
              for n in (4, 6, 8, 10, 12) for p in ("double", "float", "kahan")]),
    "beam2d": ("examples/beam/beam.py", "|tip deflection / Timoshenko - 1|, 2-D plane strain, cell model", beam_error,
               [P(f"N={n}", ["--dim", "2", "--N", str(n), "--protocol", "relax"], 0.1 / (n - 1)) for n in (6, 8)],
               [P(f"N={n}", ["--dim", "2", "--N", str(n), "--protocol", "relax"], 0.1 / (n - 1))
                for n in (6, 8, 10, 12, 16)]),
    "hydrostatic": ("examples/hydrostatic/hydrostatic.py", "L2 error of the pressure profile", max_error("pressure_l2"),
                    [P("dp=0.0625", ["--dp", "0.0625", "--tend", "0.5"], 0.0625), P("dp=0.05", ["--dp", "0.05", "--tend", "0.5"], 0.05)],
                    [P(f"dp={d}", ["--dp", str(d)], d) for d in (0.0625, 0.05, 0.025)]
                    + [P(f"dp=0.05 {lab}", ["--dp", "0.05", *arg], 0.05, option=True) for lab, arg in WALLS]),
    "poiseuille": ("examples/poiseuille/poiseuille.py", "largest L2 error of the velocity profile over time",
                   max_error("velocity_l2"),
                   [P(f"n={n}", ["--n", str(n)], 1e-3 / n) for n in (10, 20)]
                   + [P(f"n=20 {p}", ["--n", "20", "--precision", p], 5e-5, option=True) for p in ("float", "kahan")],
                   [P(f"n={n}", ["--n", str(n)], 1e-3 / n) for n in (10, 20, 40, 80)]
                   + [P(f"n={n} {p}", ["--n", str(n), "--precision", p], 1e-3 / n, option=True)
                      for n in (40, 80) for p in ("float", "kahan")]
                   + [P(f"n={n} mdbc", ["--n", str(n), "--walls", "mdbc"], 1e-3 / n, option=True) for n in (20, 40)]),
    "dambreak2d": ("examples/dambreak2d/dambreak2d.py", "mean |Z / Martin & Moyce - 1| over the 13 points",
                   mean_error("front_"),
                   [P("n=10", ["--n", "10"], 0.01), P("n=20", ["--n", "20"], 0.005),
                    P("n=10 laminar", ["--n", "10", "--viscosity", "laminar 1e-6"], 0.01, option=True),
                    P("n=10 no XSPH", ["--n", "10", "--xsph", "0"], 0.01, option=True),
                    P("n=10 no delta", ["--n", "10", "--delta", "0"], 0.01, option=True),
                    P("n=10 cubic", ["--n", "10", "--kernel", "cubic"], 0.01, option=True),
                    P("n=10 float", ["--n", "10", "--precision", "float"], 0.01, option=True)],
                   [P(f"n={n}", ["--n", str(n)], 0.1 / n) for n in (10, 20, 40, 80)]
                   + [P(f"n=20 {lab}", ["--n", "20", *arg], 0.005, option=True)
                      for lab, arg in (("laminar", ["--viscosity", "laminar 1e-6"]), ("no XSPH", ["--xsph", "0"]),
                                       ("no delta", ["--delta", "0"]), ("cubic", ["--kernel", "cubic"]),
                                       ("float", ["--precision", "float"]), ("kahan", ["--precision", "kahan"]))]),
    "dambreak3d": ("examples/dambreak3d/dambreak3d.py",
                   "|time the wall sensor W1 (on the box's face at P1) first reads 1 kPa - the experiment's 0.394 s| / "
                   "0.394 s (Kleefsman et al. 2005)", relative_error("W1_rise_vs_experiment_s"),
                   [P("dp=0.1 0.65 s", ["--dp", "0.1", "--tend", "0.65"], 0.1)],
                   [P(f"dp={d}", ["--dp", str(d), "--tend", "1.0"], d) for d in (0.08, 0.06, 0.04)]
                   + [P(f"dp={d} mdbc", ["--dp", str(d), "--tend", "1.0", "--walls", "mdbc"], d, option=True)
                      for d in (0.08, 0.06)]),
    "boxdrop2d": ("examples/boxdrop/boxdrop.py", "|float height - buoyancy| / box side (rho_s = 500)", boxdrop_error,
                  [P(f"dp=0.02 a=0.1{' ' + lab if lab else ''}",
                     ["--dp", "0.02", "--a", "0.1", "--W", "0.4", "--D", "0.2", "--tend", "0.6", "--average", "0.3",
                      "--rhos", "500", "--interface", iface], 0.02, a=0.1, option=bool(lab))
                   for lab, iface in INTERFACES],
                  [P(f"dp={d}{' ' + lab if lab else ''}", ["--dp", str(d), "--tend", "4.0", "--rhos", "500",
                                                           "--interface", iface], d, option=bool(lab))
                   for d in (0.025, 0.02, 0.01) for lab, iface in INTERFACES]),
    "boxdrop3d": ("examples/boxdrop/boxdrop.py", "|float height - buoyancy| / box side (3-D, rho_s = 500)",
                  boxdrop_error,
                  [P("dp=0.05 0.3 s", ["--dim", "3", "--dp", "0.05", "--tend", "0.3", "--average", "0.1", "--rhos", "500"],
                     0.05)],
                  [P(f"dp={d:.3g}{' ' + lab if lab else ''}", ["--dim", "3", "--dp", str(d), "--tend", "3.0", "--average",
                                                           "1.2", "--rhos", "500", "--interface", iface], d,
                     option=bool(lab))
                   for d in (0.05, 0.1 / 3, 0.025) for lab, iface in INTERFACES]),
    "plate2d": ("examples/plate/plate.py", "|mean mid-span deflection / thin plate - 1|",
                max_error("deflection_thin_plate"),
                [P("dp=0.025 0.05 s", ["--dp", "0.025", "--tend", "0.05", "--window", "0.025", "0.05"], 0.025)],
                [P(f"dp={d}", ["--dp", str(d), "--tend", "0.5"], d) for d in (0.025, 0.0125, 0.01)]),
    "gate2d": ("examples/gate/gate.py",
               "root mean square of the free end's horizontal displacement against the experiment's six points "
               "(Antoci et al. 2007, Fig. 6)", max_error("ux_rms_vs_experiment"),
               # dp must divide the 2.5 mm gap and the 5 mm thickness (gate.py)
               [P(f"dp={d:.3g} 0.05 s", ["--dp", repr(d), "--tend", "0.05"], d) for d in (0.0025, 0.00125)],
               [P(f"dp={d:.3g}", ["--dp", repr(d), "--tend", "0.25"], d) for d in (0.0025, 0.00125, 0.0025 / 3)]
               + [P(f"dp={d:.3g} mdbc", ["--dp", repr(d), "--tend", "0.25", "--walls", "mdbc"], d, option=True)
                  for d in (0.0025, 0.00125)]),
    # the seed's precision argument: force accumulation modes on a stiff lattice (the beam's modes act on a soft
    # one, where the discretisation error hides them); time: the whole process, the double reference included;
    # particle-steps/s: the mode's own timed steps
    "precision": ("examples/precision/precision.py",
                  "max |f - f_double| / max |f_double| on a stiff lattice (E = 0.8 GPa, L = 1 mm, 1 % random strain: forces to 40 N, cell model, or 500 N, paper model)",
                  max_error("force_error_max"),
                  [P(f"N=8 {m} {p}", ["--N", "8", "--model", m, "--precision", p, "--steps", "100"], 1e-3,
                     option=True) for m in ("cell", "paper") for p in ("double", "float", "kahan")],
                  [P(f"N={n} {m} {p}", ["--N", str(n), "--model", m, "--precision", p, "--steps", "500"], 1e-3,
                     option=True) for n in (12, 24) for m in ("cell", "paper") for p in ("double", "float", "kahan")]),
    "whale-turbine": ("examples/whale-turbine/whale_turbine.py",
                      "the water's largest |rho/rho0 - 1| over the run (the scene's 3 % density check; its motion "
                      "has no reference), against the means of holding it: sound speed (--mach), density diffusion "
                      "(--delta)",
                      lambda s, point: next(x["value"] for x in s["metrics"] if x["name"] == "rho_dev"),
                      [P("dp=0.2 0.03 s", ["--quick", "--tend", "0.03"], 0.2)],
                      # the resolution at Mach 0.1 (the scene's default is 0.05), then the means of holding the density
                      [P(f"dp={d} 0.4 s", ["--dp", str(d), "--mach", "0.1"], d) for d in (0.2, 0.16, 0.12)]
                      + [P(f"dp=0.12 0.4 s {name}", ["--dp", "0.12", *args], 0.12, option=True)
                         for name, args in (("delta 0.1", ["--delta", "0.1", "--mach", "0.1"]),
                                            ("Mach 0.05", ["--mach", "0.05"]), ("Mach 0.035", ["--mach", "0.035"]),
                                            ("Mach 0.03", ["--mach", "0.03"]))]),
}


# the summaries' stability checks (sphlsm.run.Checks and the drivers), with or without a suffix (_rhos500)
STABILITY = ("stable", "rho_dev", "mass_dev", "fluid_in_box", "energy_gain", "tissues_kept", "end_time",
             "max_density_deviation", "fluid_below_plate")


def stability_missed(names):
    """Of the names of missed gates, those that say a run was not sound (not that it was inaccurate)."""
    return [n for n in names if any(n == g or n.startswith(g + "_") for g in STABILITY)]


def run_point(name, point, mode):
    """Run one point of case `name`; returns its row (error, wall, particles, steps, memory) or the failure."""
    script, _, error = CASES[name][:3]
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, str(ROOT / script), *point["args"], "--mode", mode, "--out", tmp]
        env = dict(os.environ, OMP_NUM_THREADS="2" if mode == "kk" else "1")
        errfile = Path(tmp) / "stderr.txt"
        t0 = time.perf_counter()
        with open(errfile, "w") as err:    # no pipes: wait4 must not wait on a child blocked writing
            proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err, env=env)
            _, status, usage = os.wait4(proc.pid, 0)    # the child's own peak memory
            proc.returncode = status
        wall = time.perf_counter() - t0
        err_text = errfile.read_text()
        summary = Path(tmp) / "summary.json"
        if not summary.exists():
            return {"label": point["label"], "failed": err_text.strip().splitlines()[-1:] or ["exit " + str(status)]}
        s = json.loads(summary.read_text())
    # a run that ended but missed one of its own stability gates: its cost and error are reported, marked,
    # and it is not offered as a cheapest setting (a coarse point that misses an accuracy tolerance is a point)
    # (not the exit status: the drivers exit 1 for a missed accuracy tolerance too)
    missed = stability_missed([m["name"] for m in s["metrics"] if m.get("pass") is False])
    value = next((m["value"] for m in s["metrics"] if m["name"] == getattr(error, "metric", None)), None)
    value = value if value is not None and math.isfinite(value) else None    # NaN: it did not happen
    return {"label": point["label"], "h": point["h"], "option": point.get("option", False),
            "error": error(s, point), "value": value, "wall_s": wall, "particles": s["particles"], "steps": s["lammps_steps"],
            "particle_steps_per_s": s["particles"] * s["lammps_steps"] / s["wall_s"] if s["wall_s"] > 0 else None,
            "peak_MiB": usage.ru_maxrss / 1024.0, **({"gates_failed": missed} if missed else {})}



def pareto(rows):
    """Points with an error that no cheaper point reaches."""
    ok = sorted((r for r in rows if r.get("error") is not None), key=lambda r: r["wall_s"])
    front, best = [], math.inf
    for r in ok:
        if r["error"] < best:
            front.append(r["label"])
            best = r["error"]
    return front


def convergence_order(rows):
    """Slope of log error against log spacing over the resolution points (not the option variants)."""
    pts = [(math.log(r["h"]), math.log(r["error"])) for r in rows
           if not r["option"] and r.get("error") and r["error"] > 0]
    hs = {p[0] for p in pts}
    if len(hs) < 2:
        return None
    n = len(pts)
    mx, my = sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)


def cheapest(rows, target):
    ok = [r for r in rows if r.get("error") is not None and r["error"] <= target]
    return min(ok, key=lambda r: r["wall_s"])["label"] if ok else None


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def sweep_of(res):
    """How a case's points ran: 'full' or 'quick', the mode, the date and the summed wall time."""
    kind = "quick" if res["quick"] else "full"
    return f"{kind} sweep, {res['mode']}, {res['date']}, {sum(r.get('wall_s', 0.0) for r in res['rows']):.0f} s"


def merge(old, results, quick, mode):
    """The cases of `results` (this run's: `quick`, `mode`, today) over those of `old`
    (an earlier accuracy_cost.json, or None), in the order of CASES.  Cases of an
    earlier file without their own sweep fields take that file's."""
    merged = {}
    for name, res in ((old or {}).get("cases") or {}).items():
        if name in CASES:
            merged[name] = {"quick": old.get("quick", True), "mode": old.get("mode", "plain"),
                            "date": old.get("date", "unknown"), **res}
    for name, res in results.items():
        merged[name] = {"quick": quick, "mode": mode, "date": time.strftime("%Y-%m-%d"), **res}
    for res in merged.values():    # rows stored before the stability filter
        for r in res["rows"]:
            if "gates_failed" in r:
                r["gates_failed"] = stability_missed(r["gates_failed"])
                if not r["gates_failed"]:
                    del r["gates_failed"]
    return {name: merged[name] for name in CASES if name in merged}


NOTES = ("<!-- reading: kept by --update -->", "<!-- /reading -->")


def reading(path):
    """The hand-written reading of an earlier report (between the NOTES markers), to keep."""
    text = path.read_text() if path.exists() else ""
    if NOTES[0] in text and NOTES[1] in text:
        return text[text.index(NOTES[0]):text.index(NOTES[1]) + len(NOTES[1])]
    return ""


def report(results, path, plots, notes=""):
    kinds = {res["quick"] for res in results.values()}
    lines = ["# What accuracy costs in time", "",
             f"`python3 bench/accuracy_cost.py` wrote this ({time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, "
             "shared machine: read ratios, not digits); each case says how its points ran (`--quick` or the full "
             "sweep, `--mode`, date, the sum of their wall times; `--update` reran only some cases).  "
             "Each point is one run of the validation example with the settings of its label; the error is the "
             "case's measure against its reference, the time the whole run's wall time, the memory the run's peak "
             "resident set.  Front: the points no cheaper point beats in error.  Order: the slope of log error "
             "against log spacing over the resolution points."
             + (" **Quick sweeps**: small points, for the form of the report; the full sweep gives the numbers "
                "to use." if True in kinds else ""), ""] + ([notes, ""] if notes else [])
    for name, res in results.items():
        script, measure = CASES[name][0], CASES[name][1]
        rows = res["rows"]
        good = [r for r in rows if sound(r)]
        order = convergence_order(good)
        front = pareto(good)
        lines += [f"## {name} (`{script}`)", "", f"Error: {measure}.  Points: {sweep_of(res)}.", "",
                  "| settings | error | wall (s) | particles | LAMMPS steps | particle-steps/s | peak MiB | front |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in rows:
            if "failed" in r:
                lines.append(f"| {r['label']} | failed: {' '.join(r['failed'])[:80]} | | | | | | |")
                continue
            missed = f" (missed: {', '.join(r['gates_failed'])})" if "gates_failed" in r else ""
            lines.append(f"| {r['label']}{missed} | {fmt(None if r['error'] is None else 100 * r['error'], '.3g')}"
                         f"{'' if r['error'] is None else ' %'} | {r['wall_s']:.1f} | {r['particles']} | {r['steps']} | "
                         f"{fmt(r['particle_steps_per_s'], '.3g')} | {r['peak_MiB']:.0f} | "
                         f"{'yes' if r['label'] in front else ''} |")
        if any(r.get("error") is not None for r in good):
            lines += ["", f"Observed order of convergence: {fmt(order, '.2f')}.  Cheapest point reaching "
                      + ", ".join(f"{int(100 * t)} %: {cheapest(good, t) or 'none'}" for t in (0.01, 0.05, 0.10)) + "."]
        if plots and any(r.get("error") for r in good):
            lines += ["", f"![{name}: error against wall time](img/{Path(path).stem}-{name}.png)"]
        lines.append("")
    Path(path).write_text("\n".join(lines))


def plot(results, folder, prefix):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for name, res in results.items():
        good = [r for r in res["rows"] if r.get("error") is not None and r["error"] > 0]
        if not good:
            continue
        fig, ax = plt.subplots(figsize=(5, 3.6))
        front = set(pareto(good))
        for r in good:
            ax.loglog(r["wall_s"], 100 * r["error"], "o", color="C1" if r["label"] in front else "C0")
            ax.annotate(r["label"], (r["wall_s"], 100 * r["error"]), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("error (%)")
        ax.set_title(f"{name}: front in orange", fontsize=9)
        fig.tight_layout()
        fig.savefig(Path(folder) / f"{prefix}-{name}.png", dpi=110)
        plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--mode", default="plain", choices=["plain", "kk"])
    ap.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    ap.add_argument("--out", help="folder for accuracy_cost.json and the plots (default: beside the report)")
    ap.add_argument("--report", default=str(ROOT / "doc/accuracy-cost.md"))
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--update", action="store_true",
                    help="keep the other cases of the folder's accuracy_cost.json (rerun only --cases)")
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: write the report and plots again from the stored results (implies --update)")
    a = ap.parse_args(argv)
    a.update = a.update or a.report_only
    results = {}
    for name in [] if a.report_only else a.cases:
        quick, full = CASES[name][3:]
        rows = []
        for point in (quick if a.quick else full):
            rows.append(run_point(name, point, a.mode))
            r = rows[-1]
            print(f"{name:12s} {r['label']:22s} " + (f"failed: {r['failed']}" if "failed" in r else
                  f"error {fmt(None if r['error'] is None else 100 * r['error'], '8.3g')} %  "
                  f"{r['wall_s']:7.1f} s  {r['particles']} particles"
                  + (f"  missed: {r['gates_failed']}" if "gates_failed" in r else "")), flush=True)
        results[name] = {"rows": the_finest(rows, CASES[name][2])}
    out = Path(a.out) if a.out else Path(a.report).parent
    out.mkdir(parents=True, exist_ok=True)
    store = out / (Path(a.report).stem.replace("-", "_") + ".json")    # accuracy-cost.md: accuracy_cost.json
    old = json.loads(store.read_text()) if a.update and store.exists() else None
    results = merge(old, results, a.quick, a.mode)
    store.write_text(json.dumps({"cases": results}, indent=2))
    if not a.no_plots:
        img = Path(a.report).parent / "img"
        img.mkdir(parents=True, exist_ok=True)
        plot(results, img, Path(a.report).stem)
    notes = reading(Path(a.report)) if a.update else ""
    report(results, a.report, not a.no_plots, notes)
    return 0


if __name__ == "__main__":
    sys.exit(main())

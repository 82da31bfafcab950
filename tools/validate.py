#!/usr/bin/env python3
"""tools/devenv validate [--list] [--quick] [CASE...]

Runs the validation examples; each writes RESULTS/validate/CASE/summary.json
({"case", "particles", "full_steps", "lammps_steps", "t_end", "wall_s", "metrics": [{"name", "value",
"reference", "error", "tolerance", "pass"}]}, error a signed fraction), then a
table of all cases is printed.  A case registers by adding a line to CASES.
"""

import json
import subprocess
import sys

import registry
from registry import ROOT

# name: (description, script, quick arguments, full arguments)
CASES = {
    "beam": ("LSM cantilever vs Timoshenko (seed section IV), cell and paper models",
             "examples/beam/beam.py",
             ["--N", "4", "6", "--E", "1e7", "1e8", "--model", "cell", "paper", "--protocol", "relax", "--moduli"],
             ["--N", "4", "6", "8", "10", "12", "--E", "1e7", "1e8", "--model", "cell", "paper",
              "--paper-max-N", "10", "--moduli", "--stability", "--plots"]),
    "beam2d": ("LSM cantilever in 2-D (plane strain) vs Timoshenko, cell model",
               "examples/beam/beam.py",
               ["--dim", "2", "--N", "6", "10", "--protocol", "relax"],
               ["--dim", "2", "--N", "6", "8", "10", "12", "16", "--E", "1e7", "1e8", "--protocol", "relax",
                "--plots"]),
    "hydrostatic": ("SPH water at rest in a tank: pressure profile, free-surface drift",
                    "examples/hydrostatic/hydrostatic.py",
                    ["--dp", "0.05"],
                    ["--dp", "0.05", "0.025"]),
    "poiseuille": ("laminar viscosity: start-up Poiseuille flow between plates vs the series solution",
                   "examples/poiseuille/poiseuille.py",
                   ["--n", "20", "40"],
                   ["--n", "10", "20", "40", "80"]),
    "dambreak2d": ("2-D dam break on a dry floor: water front vs Martin & Moyce (1952)",
                   "examples/dambreak2d/dambreak2d.py",
                   ["--n", "20"],
                   ["--n", "20", "40", "80", "--plots"]),
    "dambreak3d": ("SPHERIC test 2: 3-D dam break with an obstacle, pressure and height probes",
                   "examples/dambreak3d/dambreak3d.py",
                   ["--dp", "0.04", "--tend", "0.5"],
                   ["--dp", "0.04", "--tend", "2.0", "--mode", "kk", "--plots"]),
    "boxdrop2d": ("elastic box dropped into water (seed Fig. 2), 2-D: float height vs buoyancy, stability",
                  "examples/boxdrop/boxdrop.py",
                  ["--rhos", "500", "--tend", "2.0", "--average", "0.9", "--interface", "extrapolate", "--mach", "0.08"],
                  ["--rhos", "500", "1500", "--tend", "4.0", "--mode", "kk", "--interface", "extrapolate", "--mach",
                   "0.08", "--plots"]),
    "boxdrop3d": ("elastic box dropped into water (seed Fig. 2), 3-D: float height vs buoyancy, stability",
                  "examples/boxdrop/boxdrop.py",
                  ["--dim", "3", "--rhos", "500", "--tend", "1.0", "--average", "0.4", "--mode", "kk",
                   "--interface", "extrapolate", "--mach", "0.08"],
                  ["--dim", "3", "--rhos", "500", "1500", "--tend", "3.0", "--average", "1.2", "--mode", "kk",
                   "--interface", "extrapolate", "--mach", "0.08", "--plots"]),
    "plate2d": ("water column on a clamped aluminium plate (O'Connor & Rogers 2021), 2-D, sub-cycled: "
                "mid-span deflection vs plate theory",
                "examples/plate/plate.py",
                ["--tend", "0.3", "--window", "0.15", "0.3"],
                ["--tend", "0.5", "--plots"]),
    "gate2d": ("dam break through a rubber gate (Antoci et al. 2007), 2-D: free-end displacement, stability",
               "examples/gate/gate.py",
               ["--tend", "0.1"],
               ["--tend", "0.4", "--plots"]),
    "whale-turbine": ("a minke whale struck by a tidal-turbine rotor, submerged (seed Figs. 5-6): stability, "
                      "tissues kept, contact, strains, cost",
                      "examples/whale-turbine/whale_turbine.py",
                      ["--quick"],
                      ["--size", "small", "--mode", "kk", "--frames", "200"]),
}


def main():
    a, status = registry.parse(__doc__, "case", CASES, "cases")
    if status is not None:
        return status
    results = registry.results_dir("validate")
    failed = 0
    summaries = []
    for name in a.cases or CASES:
        desc, script, quick, full = CASES[name]
        out = results / name
        out.mkdir(parents=True, exist_ok=True)
        cmd = [sys.executable, str(ROOT / script), "--out", str(out)] + (quick if a.quick else full)
        proc = subprocess.run(cmd)
        if proc.returncode != 0 or not (out / "summary.json").exists():
            print(f"validate: case {name} failed (exit {proc.returncode})", file=sys.stderr)
            failed += 1
            continue
        summaries.append(json.loads((out / "summary.json").read_text()))
    print(f"\n{'case':<12} {'metric':<28} {'value':>12} {'reference':>12} {'error':>8} {'tol':>6} {'pass':>5} {'wall (s)':>8}")
    def cell(x, fmt, width, scale=1.0, unit=""):
        """x formatted, or '-' for a value a metric does not have (a reported-only metric)."""
        return format(scale * x, fmt) + unit if x is not None else "-".rjust(width)

    for s in summaries:
        for m in s["metrics"]:
            ok = "-" if m["pass"] is None else ("yes" if m["pass"] else "NO")
            print(f"{s['case']:<12} {m['name']:<28} {cell(m['value'], '12.5g', 12)} {cell(m['reference'], '12.5g', 12)} "
                  f"{cell(m['error'], '7.1f', 8, 100, '%')} {cell(m['tolerance'], '5.0f', 6, 100, '%')} {ok:>5} "
                  f"{s['wall_s']:8.1f}")
    print(f"\nsummaries under {results}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

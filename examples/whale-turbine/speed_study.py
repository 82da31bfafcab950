#!/usr/bin/env python3
"""The seed's question: is there a speed below which the whale is swept clear
of the rotor by the wake?  Runs the small whale-turbine scene (whale_turbine.py)
once per swimming speed, with the same scene for all (the whale and the blade
start where they do for --timing-speed, the speed the blade is timed for), and
prints a table: speed, contact yes/no and when, the closest whale-rotor
distance, the peak connection strain per tissue, the whale's sideways
velocity change and the peak force on the rotor.

    python3 speed_study.py [--speeds 0.5 1 2 3] [--timing-speed 2.0] [--tend 0.6] [--mode kk] [--out DIR]
                           [--quick] (other options go to whale_turbine.py)

Writes DIR/speed_study.md and DIR/speed_study.json; each run's own output in DIR/speed_<v>/.
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import whale_turbine  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--speeds", type=float, nargs="+", default=[0.5, 1.0, 2.0, 3.0])
    ap.add_argument("--timing-speed", type=float, default=2.0)
    ap.add_argument("--out", default=str(whale_turbine.ROOT / "build/results/whale-turbine-speeds"))
    a, rest = ap.parse_known_args(argv)
    out = Path(a.out).resolve()
    rows = []
    for v in a.speeds:
        run_out = out / f"speed_{v:g}"
        whale_turbine.main(["--speed", str(v), "--timing-speed", str(a.timing_speed), "--out", str(run_out), *rest])
        s = json.loads((run_out / "summary.json").read_text())
        m = {x["name"]: x["value"] for x in s["metrics"]}
        gap = float(np.loadtxt(run_out / "history.csv", delimiter=",", skiprows=1, ndmin=2)[:, 15].min())
        rows.append({"speed": v, "contact": bool(m["contact"]), "gap_min": gap,
                     "strain": {t: m[f"peak_strain_{t}"] for t in whale_turbine.TISSUES},
                     "peak_force": m["peak_rotor_force_N"], "stable": bool(m["stable"]), "rho_dev": m["rho_dev"],
                     "wall_s": s["wall_s"]})
    head = ("| whale speed (m/s) | contact | closest distance (m) | peak strain skin | blubber | core | "
            "peak rotor force (kN) | stable | water density dev | wall (s) |")
    lines = [head, "|---" * (head.count("|") - 1) + "|"]
    for r in rows:
        lines.append(f"| {r['speed']:g} | {'yes' if r['contact'] else 'no'} | {r['gap_min']:.3f} | "
                     f"{r['strain']['skin']:.3f} | {r['strain']['blubber']:.3f} | {r['strain']['core']:.3f} | "
                     f"{r['peak_force'] / 1e3:.1f} | {'yes' if r['stable'] else 'NO'} | {100 * r['rho_dev']:.2f} % | "
                     f"{r['wall_s']:.0f} |")
    table = "\n".join(lines)
    print(table)
    (out / "speed_study.md").write_text(table + "\n")
    (out / "speed_study.json").write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

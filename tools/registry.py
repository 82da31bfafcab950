"""What tools/validate.py and tools/bench.py share: the command line over a
registry of named entries and the results folder."""

import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def parse(doc, kind, registry, positional):
    """Parse [--list] [--quick] [NAME...]; print the list or refuse unknown
    names.  Returns (args, exit status or None to go on)."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(positional, nargs="*", help=f"{kind}s to run (default: all)")
    ap.add_argument("--list", action="store_true", help=f"name the {kind}s, one per line, name first")
    ap.add_argument("--quick", action="store_true", help="coarse levels only")
    a = ap.parse_args()
    names = getattr(a, positional)
    if a.list:
        for name, entry in registry.items():
            print(f"{name}\t{entry[0]}")
        return a, 0
    unknown = [n for n in names if n not in registry]
    if unknown:
        print(f"{Path(sys.argv[0]).stem}: unknown {kind}(s) {', '.join(unknown)}; --list names them", file=sys.stderr)
        return a, 2
    return a, None


def results_dir(sub):
    path = Path(os.environ.get("SPHLSM_RESULTS", ROOT / "build/results")).resolve() / sub
    print(f"results: {path}")
    return path

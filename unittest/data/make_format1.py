#!/usr/bin/env python3
"""How unittest/data/format1-*.restart were made: restart files of SPH-LSM's unversioned restart format (1),
written by the plugin of commit 8936057 (before the versioned records), for test_restart_format.py.

    git worktree add /tmp/old 8936057 && cmake -S /tmp/old -B /tmp/old/build ... && cmake --build /tmp/old/build
    LAMMPS_PLUGIN_PATH=/tmp/old/build python3 unittest/data/make_format1.py    (in the userland: tools/devenv run)
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from test_bond_sphlsm_spring import deformed_block  # noqa: E402
from test_fix_sphlsm_integrate import column  # noqa: E402


def main():
    from lammps import lammps
    fluid, _ = column(dim=2)
    for name, cmds in [("fluid", fluid + ["run 4"]), ("lattice", deformed_block((4, 3, 3), damping=0.2))]:
        lmp = lammps(cmdargs=["-nocite", "-log", "none", "-screen", "none"])
        lmp.commands_list(cmds + [f"write_restart {HERE / f'format1-{name}.restart'}"])
        lmp.close()


if __name__ == "__main__":
    main()

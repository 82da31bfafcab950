"""Read fix sphlsm/solid outputs back into numpy, for tests."""

import numpy as np

STATS = ["npart", "naxial", "ndiag", "ncube", "volume", "suml2", "epsilon", "spacing", "nvx", "nvy", "nvz"]
NCONST = 8


def output_variables(ntypes, fix="solid"):
    """Commands defining equal-style variables for the fix's vector and array."""
    cmds = [f"variable st_{name} equal f_{fix}[{k + 1}]" for k, name in enumerate(STATS)]
    cmds += [f"variable c_{t}_{j} equal f_{fix}[{t}][{j + 1}]" for t in range(1, ntypes + 1) for j in range(NCONST)]
    cmds += [f"variable dtlsm equal f_{fix}"]
    return cmds


def variable_names(ntypes):
    return ([f"st_{name}" for name in STATS] + [f"c_{t}_{j}" for t in range(1, ntypes + 1) for j in range(NCONST)]
            + ["dtlsm"])


def tables(result, ntypes):
    """stats dict, kglobal and bglobal [ntypes+1, 3] from a Result."""
    v = result.variables
    stats = {name: v[f"st_{name}"] for name in STATS}
    kg = np.zeros((ntypes + 1, 3))
    bg = np.zeros((ntypes + 1, 3))
    for t in range(1, ntypes + 1):
        kg[t] = [v[f"c_{t}_{j}"] for j in (1, 2, 3)]
        bg[t] = [v[f"c_{t}_{j}"] for j in (5, 6, 7)]
    return stats, kg, bg

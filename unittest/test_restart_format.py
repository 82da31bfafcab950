"""Restart records: each style writes a magic number and its format version
first, then its fields one by one (sphlsm_restart.h).  A file of the
unversioned format 1 (unittest/data/format1-*.restart, written by the plugin
before the versioned records: data/make_format1.py) or of another version is
refused with a message naming both formats; the settings of a run survive a
restart, every keyword (the pair and the bond log them at init)."""

import re
import struct
from pathlib import Path

import numpy as np

import harness
from test_bond_sphlsm_spring import deformed_block
from test_fix_sphlsm_integrate import DP, column

DATA = Path(__file__).resolve().parent / "data"
REFUSED = "the restart file holds SPH-LSM restart format 1 (unversioned), this plugin reads format 2"
# the pair reads format 3 (boundary mdbc) and format 2 (DBC, the only boundaries before it)
REFUSED_PAIR = "the restart file holds SPH-LSM restart format 1 (unversioned), this plugin reads formats 2 to 3"
MAGIC = 0x4D534C53    # sphlsm_restart.h


def test_old_pair_record_refused():
    res = harness.run("plain", ["atom_modify map array", f"read_restart {DATA / 'format1-fluid.restart'}"])
    assert res.error and "Pair style sphlsm/fluid: " + REFUSED_PAIR in res.error, res.error


def test_old_bond_record_refused():
    res = harness.run("plain", ["atom_modify map array", f"read_restart {DATA / 'format1-lattice.restart'}"])
    assert res.error and "Bond style sphlsm/spring: " + REFUSED in res.error, res.error


def patched_fix_record(src, dst, version):
    """A copy of restart file src with the version of its fix records (a list of doubles that begins with the
    magic number) set to version."""
    data = bytearray(src.read_bytes())
    head = struct.pack("<dd", float(MAGIC), 2.0)
    n = data.count(head)
    assert n >= 1
    dst.write_bytes(bytes(data).replace(head, struct.pack("<dd", float(MAGIC), float(version))))
    return n


def test_fix_record_of_another_version_refused(tmp_path):
    cmds, _ = column(dim=2)
    harness.run("plain", cmds + ["run 3", f"write_restart {tmp_path}/c.restart"]).check()
    assert patched_fix_record(tmp_path / "c.restart", tmp_path / "v3.restart", 3) == 1
    again = ["atom_modify map array", f"read_restart {tmp_path}/v3.restart", "fix rho all property/atom d_rho ghost yes",
             "comm_modify vel yes", "fix sph all sphlsm/integrate xsph 0.5"]
    res = harness.run("plain", again)
    assert res.error and ("Fix sphlsm/integrate sph: the restart file holds SPH-LSM restart format 3, this plugin "
                          "reads format 2") in res.error, res.error


def logged(log, style):
    return re.findall(rf"^SPH-LSM: ({style} .*)$", log, re.M)


def test_every_keyword_survives_a_restart(tmp_path, mode):
    """Every pair_style keyword set away from its default, and the bond's precision: the restarted run logs the
    same settings and continues the same trajectory."""
    pair = ("kernel cubic viscosity artificial 0.05 delta 0.1 hydrostatic 0 -9.81 0 repulsion 20 0.02 "
            "interface extrapolate 0 -9.81 0 neigh half precision kahan")
    cmds, _ = column(dim=2)
    cmds = [re.sub(r"^(pair_style sphlsm/fluid \S+).*$", rf"\1 {pair}", c) for c in cmds]
    assert any(pair in c for c in cmds)
    whole = harness.run(mode, cmds + ["run 40"], atoms=["x", "d_rho"]).check()
    first = harness.run(mode, cmds + ["run 20", f"write_restart {tmp_path}/c.restart"]).check()
    again = ["atom_modify map array", f"read_restart {tmp_path}/c.restart", "fix rho all property/atom d_rho ghost yes",
             "comm_modify vel yes", "group water type 1", "fix gravity water gravity 9.81 vector 0 -1 0",
             "fix sph all sphlsm/integrate xsph 0.5", "run 20"]
    res = harness.run(mode, again, atoms=["x", "d_rho"]).check()
    line = logged(first.log, "pair_style sphlsm/fluid")
    assert line and line[-1].endswith(pair), line
    assert logged(res.log, "pair_style sphlsm/fluid")[-1] == line[-1]
    assert np.abs(res["x"] - whole["x"]).max() <= 1e-12 * DP
    assert np.abs(res["d_rho"] - whole["d_rho"]).max() <= 1e-9

    base = deformed_block((4, 3, 3), damping=0.2, velocity=0.05, bond_style="sphlsm/spring precision float")
    r1 = harness.run("plain", base + [f"write_restart {tmp_path}/b.restart"], atoms=["f"]).check()
    tail = ["fix solid all sphlsm/solid material * E 1.0e7 nu 0.3 rho 1000 damping 0.2 model paper",
            "comm_modify vel yes", "run 0"]
    r2 = harness.run("plain", ["atom_modify map array", f"read_restart {tmp_path}/b.restart"] + tail,
                     atoms=["f"]).check()
    for r in (r1, r2):
        assert set(logged(r.log, "bond_style sphlsm/spring")) == {"bond_style sphlsm/spring precision float"}
    assert np.abs(r2["f"] - r1["f"]).max() <= 1e-6 * np.abs(r1["f"]).max()    # float sums


def test_pair_format2_still_reads(tmp_path):
    """A pair record of format 2 (before boundary mdbc and hydrostatic: its fields without the mdbc flag and the
    3 gravity components) reads as DBC with Molteni's diffusion."""
    cmds, _ = column(dim=2)
    first = harness.run("plain", cmds + ["run 3", f"write_restart {tmp_path}/c.restart"], atoms=["x"]).check()
    data = tmp_path.joinpath("c.restart").read_bytes()
    head = struct.pack("<ii", MAGIC, 3)
    assert data.count(head) == 1
    at = data.index(head) + 8 + 7 * 4    # magic, version, then 7 ints: the 8th is the mdbc flag
    assert struct.unpack("<i", data[at:at + 4]) == (0,)
    ghyd = at + 4 + 10 * 8    # after the 10 doubles of format 2: hydrostatic's gx gy gz
    assert struct.unpack("<3d", data[ghyd:ghyd + 24]) == (0.0, 0.0, 0.0)
    old = (data[:data.index(head)] + struct.pack("<ii", MAGIC, 2) + data[data.index(head) + 8:at] + data[at + 4:ghyd]
           + data[ghyd + 24:])
    tmp_path.joinpath("v2.restart").write_bytes(old)
    again = ["atom_modify map array", f"read_restart {tmp_path}/v2.restart", "fix rho all property/atom d_rho ghost yes",
             "comm_modify vel yes", "run 0"]
    res = harness.run("plain", again, atoms=["x"]).check()
    assert "boundary mdbc" not in logged(res.log, "pair_style sphlsm/fluid")[-1]
    assert np.array_equal(res["x"], first["x"])

#!/usr/bin/env python3
"""tools/devenv cuda-check [--jobs N] [--ptxas] [FILE ...]

Compiles every /kk translation unit of the plugin with nvcc for an H100 (sm_90), host and device code, against
the userland's Kokkos headers turned into a CUDA + OpenMP Kokkos by a folder of five configuration headers put
first on the include path (generated here from the installed ones; see make_override).  It fails on any error,
on any warning whose location is in the plugin's sources, and on any warning elsewhere (Kokkos', LAMMPS',
CUDA's headers) that is not in KNOWN below with its explanation.  It cannot link (no CUDA libkokkoscore is
packaged) and cannot run anything: it checks that the code compiles for a GPU, not that it is right there.

Writes RESULTS/cuda-check/report.json: per translation unit its wall time, peak memory, object size, warnings,
and (--ptxas) the kernels' register use and spills from `ptxas -v`.
"""

import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "src" / "USER-SPHLSM"
KOKKOS_INC = Path("/usr/include/kokkos")
MPI_INC = Path("/usr/lib/x86_64-linux-gnu/openmpi/include")
ARCH = "sm_90"

# Warnings in headers that are not ours, each with why it is there and harmless (number: explanation).  A
# warning of another number outside the plugin fails the check until it is understood and listed here.
KNOWN = {}

# The five configuration headers of the installed (OpenMP) Kokkos and the lines that make it a CUDA + OpenMP
# Kokkos for Hopper, as a CUDA build of Kokkos 5.2 writes them.  desul's OpenMP atomics stay off: Kokkos turns
# them on for its OpenMPTarget back end only (its tpls/desul CMake), not for OpenMP.
OVERRIDES = {
    "KokkosCore_config.h": [
        ("/* #undef KOKKOS_ENABLE_CUDA */", "#define KOKKOS_ENABLE_CUDA"),
        ("/* #undef KOKKOS_ARCH_HOPPER */", "#define KOKKOS_ARCH_HOPPER"),
        ("/* #undef KOKKOS_ARCH_HOPPER90 */", "#define KOKKOS_ARCH_HOPPER90"),
    ],
    # the OpenMP back end's declarations first, then CUDA's (CUDA's first does not compile)
    "KokkosCore_Config_DeclareBackend.hpp": [
        ("#include <decl/Kokkos_Declare_OPENMP.hpp>",
         "#include <decl/Kokkos_Declare_OPENMP.hpp>\n#include <decl/Kokkos_Declare_CUDA.hpp>"),
    ],
    "KokkosCore_Config_FwdBackend.hpp": [
        ("#include <fwd/Kokkos_Fwd_OPENMP.hpp>",
         "#include <fwd/Kokkos_Fwd_OPENMP.hpp>\n#include <fwd/Kokkos_Fwd_CUDA.hpp>"),
    ],
    "KokkosCore_Config_SetupBackend.hpp": [
        ("#define KOKKOS_SETUP_HPP_\n", "#define KOKKOS_SETUP_HPP_\n#include <setup/Kokkos_Setup_Cuda.hpp>\n"),
    ],
    "desul/atomics/Config.hpp": [
        ("/* #undef DESUL_ATOMICS_ENABLE_CUDA */", "#define DESUL_ATOMICS_ENABLE_CUDA"),
    ],
}


def make_override(dest, kokkos_inc=KOKKOS_INC):
    """The configuration headers of a CUDA + OpenMP Kokkos in dest, from the installed ones."""
    for name, edits in OVERRIDES.items():
        text = (kokkos_inc / name).read_text()
        for old, new in edits:
            if old not in text:
                raise SystemExit(f"cuda-check: {kokkos_inc / name} has no '{old}': not the Kokkos 5.2 layout "
                                 "this check was written for")
            text = text.replace(old, new, 1)
        out = dest / name
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text)


def kk_sources():
    return sorted(SRC.glob("*_kokkos.cpp"))


def nvcc_command(nvcc, override, lammps_src, source, obj, ptxas):
    cmd = [str(nvcc), "-x", "cu", "-std=c++20", f"-arch={ARCH}", "--extended-lambda", "--expt-relaxed-constexpr",
           "-O3", "-Xcompiler", "-fopenmp", "-Xcompiler", "-fPIC",
           # warnings about device code by number, so that they can be matched against KNOWN
           "--display-error-number",
           "-DLAMMPS_SMALLBIG", "-DLMP_KOKKOS", "-DLMP_KOKKOS_DOUBLE_DOUBLE", "-DLMP_KOKKOS_LAYOUT_LEGACY",
           "-DLAMMPS_OMP_COMPAT=4", "-DOMPI_SKIP_MPICXX",
           f"-I{override}", f"-I{KOKKOS_INC}", f"-I{MPI_INC}", f"-I{lammps_src}/src", f"-I{lammps_src}/src/KOKKOS",
           f"-I{SRC}", "-c", str(source), "-o", str(obj)]
    if ptxas:
        cmd[1:1] = ["-Xptxas", "-v"]
    return cmd


DIAG = re.compile(r'^(?P<file>[^\s(][^(]*)\((?P<line>\d+)\): (?P<kind>warning|error)(?: #(?P<num>[\w-]+))?: '
                  r'(?P<msg>.*)$')
# the host compiler's (GCC's) own diagnostics of the host pass: file:line:column: warning: message [-Wflag]
GCC_DIAG = re.compile(r'^(?P<file>[^\s:][^:]*):(?P<line>\d+):\d+: (?P<kind>warning|error): (?P<msg>.*?)'
                      r'(?: \[(?P<num>-W[\w=-]+)\])?$')
PTXAS_FUNC = re.compile(r"ptxas info\s*: (?:Compiling entry function|Function properties for) '?(\S+?)'?( for|$)")
PTXAS_REGS = re.compile(r"ptxas info\s*: Used (\d+) registers")
PTXAS_SPILL = re.compile(r"(\d+) bytes spill stores, (\d+) bytes spill loads")


def parse(text):
    """Diagnostics of nvcc's output: [{file, line, kind, num, msg, context}] (context: the lines after the
    diagnostic, where nvcc says from which instantiation it came), and ptxas' summary of every function
    compiled for the device: [{function (mangled), registers, spill_stores, spill_loads}]."""
    diags, cur = [], None
    funcs, func = [], None
    for line in text.splitlines():
        m = DIAG.match(line.strip()) or GCC_DIAG.match(line.strip())
        if m:
            cur = dict(m.groupdict(), context=[])
            diags.append(cur)
            continue
        if not line.strip():
            cur = None
        elif cur is not None and not line.startswith("ptxas"):
            cur["context"].append(line.strip())
        f = PTXAS_FUNC.search(line)
        if f:
            func = {"function": f.group(1), "registers": None, "spill_stores": 0, "spill_loads": 0}
            funcs.append(func)
        s = PTXAS_SPILL.search(line)
        if s and func is not None:
            func["spill_stores"], func["spill_loads"] = int(s.group(1)), int(s.group(2))
        r = PTXAS_REGS.search(line)
        if r and func is not None:
            func["registers"] = int(r.group(1))
    return diags, funcs


def ptxas_summary(funcs):
    """Kernels (functions with a register count), the largest register count, and those that spill."""
    kernels = [f for f in funcs if f["registers"] is not None]
    return {"kernels": len(kernels), "max_registers": max((f["registers"] for f in kernels), default=None),
            "spilling": [f for f in kernels if f["spill_stores"] or f["spill_loads"]], "functions": kernels}


def ours(path):
    try:
        return Path(path).resolve().is_relative_to(SRC)
    except OSError:
        return False


def compile_one(args, source, outdir):
    obj = outdir / (source.stem + ".o")
    cmd = nvcc_command(args.nvcc, args.override, args.lammps_src, source, obj, args.ptxas)
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out = proc.stdout.read()
    # reaped here rather than by Popen, for the peak memory of nvcc and the compilers it ran
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.monotonic() - t0
    (outdir / (source.stem + ".log")).write_text(out)
    diags, ptx = parse(out)
    return {
        "source": source.name, "returncode": proc.returncode, "wall_s": round(wall, 1),
        "peak_mib": round(usage.ru_maxrss / 1024),
        "object_bytes": obj.stat().st_size if obj.exists() and proc.returncode == 0 else None,
        "diagnostics": diags, "ptxas": ptxas_summary(ptx) if args.ptxas else None,
        "log": str(outdir / (source.stem + ".log")),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="*", help="translation units (default: every src/USER-SPHLSM/*_kokkos.cpp)")
    ap.add_argument("--nvcc", type=Path, required=True)
    ap.add_argument("--override", type=Path, required=True, help="folder for the generated configuration headers")
    ap.add_argument("--lammps-src", type=Path, default=Path(os.environ.get("SPHLSM_LAMMPS_SRC", "")))
    ap.add_argument("--jobs", type=int, default=int(os.environ.get("SPHLSM_JOBS", os.cpu_count() or 1)))
    ap.add_argument("--ptxas", action="store_true", help="ptxas -v: register use and spills of every kernel")
    args = ap.parse_args()
    if not (args.lammps_src / "src" / "lammps.h").exists():
        ap.error(f"--lammps-src {args.lammps_src} is not a LAMMPS source tree")
    make_override(args.override)
    sources = [Path(f).resolve() for f in args.files] or kk_sources()
    outdir = Path(os.environ.get("SPHLSM_RESULTS", ROOT / "build" / "results")) / "cuda-check"
    outdir.mkdir(parents=True, exist_ok=True)

    print(f"cuda-check: {len(sources)} translation units, nvcc for {ARCH}, {args.jobs} at a time", flush=True)
    t0 = time.monotonic()
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(compile_one, args, s, outdir): s for s in sources}
        for fut in concurrent.futures.as_completed(futures):
            r = fut.result()
            results.append(r)
            print(f"  {r['source']:36s} {'ok' if r['returncode'] == 0 else 'FAILED':6s} {r['wall_s']:7.1f} s"
                  f"  {len(r['diagnostics'])} diagnostics", flush=True)
            if r["ptxas"]:
                p = r["ptxas"]
                print(f"    ptxas: {p['kernels']} kernels, at most {p['max_registers']} registers, "
                      f"{len(p['spilling'])} spill", flush=True)
    results.sort(key=lambda r: r["source"])

    failures = []
    foreign = {}
    for r in results:
        if r["returncode"] != 0 and not any(d["kind"] == "error" for d in r["diagnostics"]):
            failures.append(f"{r['source']}: nvcc exit status {r['returncode']} (see {r['log']})")
        for d in r["diagnostics"]:
            where = f"{d['file']}({d['line']})"
            if d["kind"] == "error" or ours(d["file"]):
                failures.append(f"{r['source']}: {where}: {d['kind']} {d['num'] or ''}: {d['msg']}")
            elif d["num"] not in KNOWN:
                failures.append(f"{r['source']}: {where}: warning {d['num']} outside the plugin, not explained in "
                                f"tools/cuda_check.py KNOWN: {d['msg']}")
            else:
                foreign.setdefault(d["num"], set()).add(where)

    report = {"arch": ARCH, "wall_s": round(time.monotonic() - t0, 1), "units": results,
              "known_warnings": {n: {"explanation": KNOWN[n], "where": sorted(w)} for n, w in foreign.items()},
              "failures": failures}
    (outdir / "report.json").write_text(json.dumps(report, indent=1))
    for n, w in sorted(foreign.items()):
        print(f"  known warning {n} at {len(w)} places in headers not ours: {KNOWN[n]}")
    if failures:
        print(f"cuda-check: FAILED ({len(failures)}):")
        for f in failures:
            print("  " + f)
        print(f"logs and report.json in {outdir}")
        return 1
    print(f"cuda-check: passed, {len(results)} translation units in {report['wall_s']} s (report: {outdir})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

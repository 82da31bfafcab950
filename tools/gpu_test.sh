#!/usr/bin/env bash
# tools/gpu_test.sh [PYTEST ARGS...] -- on a machine with an NVIDIA GPU and a CUDA build of LAMMPS 4 Jul 2026:
# build the plugin against that LAMMPS, then run the test suite's kk mode on one GPU (-k on g 1 -sf kk).
#
#   LAMMPS_SOURCE_DIR=/path/to/lammps LAMMPS_BUILD_DIR=/path/to/lammps/build tools/gpu_test.sh
#
# LAMMPS must be built with PKG_KOKKOS=ON (Kokkos_ENABLE_CUDA, a shared Kokkos), PKG_PLUGIN=ON, PKG_SPH=ON,
# PKG_MOLECULE=ON, PKG_PYTHON=ON and BUILD_SHARED_LIBS=ON, and its Python module importable by python3 (numpy and
# pytest installed).  The plugin is compiled with LAMMPS' own C++ compiler (its nvcc_wrapper) into
# build/gpu.  Environment: SPHLSM_GPU_BUILD (build folder), SPHLSM_KOKKOS_DEVICE (default 'g 1'), SPHLSM_JOBS.
# Not run by this project's CI (there is no GPU there): tools/devenv cuda-check is what CI checks.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
: "${LAMMPS_SOURCE_DIR:?set LAMMPS_SOURCE_DIR to the LAMMPS source tree (the folder with src/ and cmake/)}"
: "${LAMMPS_BUILD_DIR:?set LAMMPS_BUILD_DIR to the CUDA LAMMPS build folder (with CMakeCache.txt, liblammps.so)}"
CACHE=$LAMMPS_BUILD_DIR/CMakeCache.txt
[ -f "$CACHE" ] || { echo "gpu_test: $CACHE not found" >&2; exit 1; }
grep -q '^PKG_KOKKOS:BOOL=ON' "$CACHE" || { echo "gpu_test: $LAMMPS_BUILD_DIR has no KOKKOS package" >&2; exit 1; }
CXX=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$CACHE")
BUILD=${SPHLSM_GPU_BUILD:-$ROOT/build/gpu}

cmake -S "$ROOT" -B "$BUILD" -D CMAKE_BUILD_TYPE=Release -D CMAKE_CXX_COMPILER="$CXX" \
  -D LAMMPS_SOURCE_DIR="$LAMMPS_SOURCE_DIR" -D LAMMPS_BUILD_DIR="$LAMMPS_BUILD_DIR"
cmake --build "$BUILD" -j "${SPHLSM_JOBS:-$(nproc)}"

export LAMMPS_PLUGIN_PATH=$BUILD SPHLSM_TEST_MODES=kk SPHLSM_KOKKOS_DEVICE=${SPHLSM_KOKKOS_DEVICE:-g 1}
export PYTHONPATH=$LAMMPS_SOURCE_DIR/python:$ROOT/python${PYTHONPATH:+:$PYTHONPATH}
export LD_LIBRARY_PATH=$LAMMPS_BUILD_DIR${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export SPHLSM_ROOT=$ROOT SPHLSM_LAMMPS_SRC=$LAMMPS_SOURCE_DIR SPHLSM_RESULTS=$ROOT/build/results-gpu
exec python3 "$ROOT/unittest/run_all.py" "$@"

# SPH-LSM: a LAMMPS plugin (sphlsmplugin.so) built against a LAMMPS 4Jul2026 source tree.
#
#   cmake -S . -B build -D LAMMPS_SOURCE_DIR=/path/to/lammps [-D LAMMPS_BUILD_DIR=/path/to/lammps/build]
#   cmake --build build
#
# The Kokkos styles are compiled when that LAMMPS has KOKKOS (read from LAMMPS_BUILD_DIR's
# CMakeCache.txt, or SPHLSM_KOKKOS=ON/OFF), against the same Kokkos installation.
cmake_minimum_required(VERSION 3.20)
project(sphlsm VERSION 0.1.0 LANGUAGES CXX)

set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS 4Jul2026 source tree (the folder with src/ and cmake/)")
set(LAMMPS_BUILD_DIR "" CACHE PATH "LAMMPS build folder (optional; its configuration is read)")
set(SPHLSM_KOKKOS "AUTO" CACHE STRING "Build the /kk styles: AUTO (as LAMMPS), ON or OFF")
set_property(CACHE SPHLSM_KOKKOS PROPERTY STRINGS AUTO ON OFF)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammps.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' is not a LAMMPS source tree (no src/lammps.h): "
                      "pass -D LAMMPS_SOURCE_DIR=/path/to/lammps")
endif()
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" _lmp_version REGEX "LAMMPS_VERSION")
if(NOT _lmp_version MATCHES "4 Jul 2026")
  message(WARNING "SPH-LSM is written for LAMMPS 4 Jul 2026; found ${_lmp_version}. Plugins have no ABI check.")
endif()

# What the LAMMPS build was configured with: the plugin must match it.
set(_lmp_kokkos OFF)
set(_lmp_sizes "SMALLBIG")
set(_lmp_prec "DOUBLE")
set(_lmp_layout "LEGACY")
if(LAMMPS_BUILD_DIR)
  if(NOT EXISTS "${LAMMPS_BUILD_DIR}/CMakeCache.txt")
    message(FATAL_ERROR "LAMMPS_BUILD_DIR='${LAMMPS_BUILD_DIR}' has no CMakeCache.txt")
  endif()
  load_cache("${LAMMPS_BUILD_DIR}" READ_WITH_PREFIX LMP_ PKG_KOKKOS LAMMPS_SIZES KOKKOS_PREC KOKKOS_LAYOUT Kokkos_DIR)
  if(LMP_PKG_KOKKOS)
    set(_lmp_kokkos ON)
  endif()
  if(LMP_LAMMPS_SIZES)
    string(TOUPPER "${LMP_LAMMPS_SIZES}" _lmp_sizes)
  endif()
  if(LMP_KOKKOS_PREC)
    string(TOUPPER "${LMP_KOKKOS_PREC}" _lmp_prec)
  endif()
  if(LMP_KOKKOS_LAYOUT)
    string(TOUPPER "${LMP_KOKKOS_LAYOUT}" _lmp_layout)
  endif()
  if(LMP_Kokkos_DIR AND NOT Kokkos_DIR)
    set(Kokkos_DIR "${LMP_Kokkos_DIR}")
  endif()
endif()
if(SPHLSM_KOKKOS STREQUAL "AUTO")
  set(SPHLSM_KOKKOS ${_lmp_kokkos})
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(OpenMP COMPONENTS CXX)

set(SPHLSM_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src/USER-SPHLSM)
set(_sources ${SPHLSM_SRC}/sphlsmplugin.cpp ${SPHLSM_SRC}/bond_sphlsm_spring.cpp ${SPHLSM_SRC}/fix_sphlsm_solid.cpp
             ${SPHLSM_SRC}/pair_sphlsm_fluid.cpp ${SPHLSM_SRC}/fix_sphlsm_integrate.cpp ${SPHLSM_SRC}/fix_sphlsm_probe.cpp
             ${SPHLSM_SRC}/fix_sphlsm_interface.cpp ${SPHLSM_SRC}/compute_sphlsm_damage_atom.cpp
             ${SPHLSM_SRC}/fix_sphlsm_inout.cpp)
set(_kokkos_sources ${SPHLSM_SRC}/bond_sphlsm_spring_kokkos.cpp ${SPHLSM_SRC}/fix_sphlsm_solid_kokkos.cpp
                    ${SPHLSM_SRC}/pair_sphlsm_fluid_kokkos.cpp ${SPHLSM_SRC}/fix_sphlsm_integrate_kokkos.cpp
                    ${SPHLSM_SRC}/fix_sphlsm_probe_kokkos.cpp ${SPHLSM_SRC}/fix_sphlsm_interface_kokkos.cpp
                    ${SPHLSM_SRC}/fix_sphlsm_inout_kokkos.cpp)

if(SPHLSM_KOKKOS)
  find_package(Kokkos 5.1 REQUIRED)
  set(CMAKE_CXX_STANDARD 20)    # Kokkos 5 requires C++20
  list(APPEND _sources ${_kokkos_sources})
endif()

add_library(sphlsmplugin MODULE ${_sources})
set_target_properties(sphlsmplugin PROPERTIES PREFIX "" SUFFIX ".so")
target_include_directories(sphlsmplugin PRIVATE ${SPHLSM_SRC} ${LAMMPS_SOURCE_DIR}/src)
target_compile_definitions(sphlsmplugin PRIVATE LAMMPS_${_lmp_sizes})
target_link_libraries(sphlsmplugin PRIVATE MPI::MPI_CXX)
if(OpenMP_CXX_FOUND)
  target_compile_definitions(sphlsmplugin PRIVATE LAMMPS_OMP_COMPAT=4)
endif()
if(SPHLSM_KOKKOS)
  # LAMMPS keeps these defines private to its own build: a Kokkos plugin must repeat them
  target_include_directories(sphlsmplugin PRIVATE ${LAMMPS_SOURCE_DIR}/src/KOKKOS)
  if(_lmp_prec STREQUAL "DOUBLE")
    set(_prec DOUBLE_DOUBLE)
  elseif(_lmp_prec STREQUAL "MIXED")
    set(_prec SINGLE_DOUBLE)
  else()
    set(_prec SINGLE_SINGLE)
  endif()
  target_compile_definitions(sphlsmplugin PRIVATE LMP_KOKKOS LMP_KOKKOS_${_prec} LMP_KOKKOS_LAYOUT_${_lmp_layout})
  target_link_libraries(sphlsmplugin PRIVATE Kokkos::kokkos)
endif()
if(APPLE)
  target_link_options(sphlsmplugin PRIVATE "-Wl,-undefined,dynamic_lookup")
else()
  target_link_options(sphlsmplugin PRIVATE "-rdynamic")
endif()
target_compile_options(sphlsmplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)

# The pair loops are SIMD loops (#pragma omp simd, no branches): they vectorise with these flags.  No errno and
# no trapping maths let sqrt and divisions be vector instructions under a mask.  SPHLSM_NATIVE compiles for the
# CPU that builds (as LAMMPS' INTEL package does with -xHost).  With AVX-512 also hardware gathers, which GCC
# turns off by default on CPUs with the Gather Data Sampling mitigation (it emulates them: 1.4x slower on such
# an Intel CPU).  Without AVX-512 GCC's own choice: on an AMD Zen 2 (AVX2) hardware gathers made the fluid
# bench's pair loop 1.45x slower than the emulated ones (doc/benchmarks.md).  Turn SPHLSM_NATIVE off to build
# a plugin for other machines.
option(SPHLSM_NATIVE "Compile for the CPU of the building machine" ON)
include(CheckCXXCompilerFlag)
include(CheckCXXSourceCompiles)
set(_simd_flags -fopenmp-simd -fno-math-errno -fno-trapping-math)
set(SPHLSM_HAS_AVX512 OFF)
if(SPHLSM_NATIVE)
  list(APPEND _simd_flags -march=native)
  set(CMAKE_REQUIRED_FLAGS -march=native)
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() { return 0; }" SPHLSM_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(SPHLSM_AVX512)
    set(SPHLSM_HAS_AVX512 ON)
    list(APPEND _simd_flags -mgather -mprefer-vector-width=512)
    target_compile_definitions(sphlsmplugin PRIVATE SPHLSM_HW_GATHERS)
  endif()
endif()
set(_simd_ok)
foreach(_flag IN LISTS _simd_flags)
  string(MAKE_C_IDENTIFIER "HAS${_flag}" _var)
  check_cxx_compiler_flag("${_flag}" ${_var})
  if(${_var})
    list(APPEND _simd_ok ${_flag})
  endif()
endforeach()
target_compile_options(sphlsmplugin PRIVATE ${_simd_ok})

# A Kokkos Tools library counting kernel launches (bench/launches.py)
if(SPHLSM_KOKKOS)
  add_library(sphlsm_launches MODULE bench/kokkos_launches.cpp)
  set_target_properties(sphlsm_launches PROPERTIES PREFIX "lib" SUFFIX ".so")
endif()

# Tests of the formula headers alone (no LAMMPS)
add_executable(test_sphlsm_physics unittest/cpp/test_sphlsm_physics.cpp)
target_include_directories(test_sphlsm_physics PRIVATE ${SPHLSM_SRC})
target_compile_options(test_sphlsm_physics PRIVATE ${_simd_ok})    # the pair loop as the plugin compiles it

message(STATUS "SPH-LSM: LAMMPS at ${LAMMPS_SOURCE_DIR}, Kokkos styles: ${SPHLSM_KOKKOS}, sizes ${_lmp_sizes}, native ${SPHLSM_NATIVE}, AVX-512 ${SPHLSM_HAS_AVX512}")

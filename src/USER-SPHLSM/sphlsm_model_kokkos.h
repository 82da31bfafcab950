/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The /kk fixes' read-only view of pair_style sphlsm/fluid/kk: the same
   results as FluidModel::Results (sphlsm_model.h), as views on the
   pair's execution space, and the per-type table there.
------------------------------------------------------------------------- */

#ifndef LMP_SPHLSM_MODEL_KOKKOS_H
#define LMP_SPHLSM_MODEL_KOKKOS_H

#include "sphlsm_model.h"

#include <Kokkos_Core.hpp>

namespace SPHLSM_NS {

template <class DeviceType> struct FluidResultsKokkos {
  Kokkos::View<const double *, Kokkos::LayoutRight, DeviceType> drho, viscmax, soundspeed;
  Kokkos::View<const double *[3], Kokkos::LayoutRight, DeviceType> xsph;
  Kokkos::View<const FluidTypeProps *, DeviceType> props;    ///< per atom type
};

/// Reached from a FluidModel by dynamic_cast: a pair on another execution space has none of this DeviceType.
template <class DeviceType> class FluidModelKokkos {
 public:
  /// current on DeviceType after the pair's compute() (the fixes run after it)
  virtual FluidResultsKokkos<DeviceType> device_results() const = 0;

 protected:
  ~FluidModelKokkos() = default;
};

}    // namespace SPHLSM_NS

#endif

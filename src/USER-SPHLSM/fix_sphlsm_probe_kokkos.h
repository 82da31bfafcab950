/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphlsm/probe/kk,FixSPHLSMProbeKokkos<LMPDeviceType>);
FixStyle(sphlsm/probe/kk/device,FixSPHLSMProbeKokkos<LMPDeviceType>);
FixStyle(sphlsm/probe/kk/host,FixSPHLSMProbeKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_FIX_SPHLSM_PROBE_KOKKOS_H
#define LMP_FIX_SPHLSM_PROBE_KOKKOS_H

#include "fix_sphlsm_probe.h"
#include "kokkos_type.h"

namespace LAMMPS_NS {

/* ----------------------------------------------------------------------
   Probes sample every N steps, a few points each: the Kokkos form copies
   what they read to the host on those steps only, and moves no atom data
   on the others.
------------------------------------------------------------------------- */

template <class DeviceType> class FixSPHLSMProbeKokkos : public FixSPHLSMProbe {
 public:
  FixSPHLSMProbeKokkos(class LAMMPS *, int, char **);

 protected:
  void sync_host() override;
};

}    // namespace LAMMPS_NS

#endif
#endif

/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphlsm/interface/kk,FixSPHLSMInterfaceKokkos<LMPDeviceType>);
FixStyle(sphlsm/interface/kk/device,FixSPHLSMInterfaceKokkos<LMPDeviceType>);
FixStyle(sphlsm/interface/kk/host,FixSPHLSMInterfaceKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_FIX_SPHLSM_INTERFACE_KOKKOS_H
#define LMP_FIX_SPHLSM_INTERFACE_KOKKOS_H

#include "fix_sphlsm_interface.h"
#include "kokkos_base.h"
#include "kokkos_type.h"
#include "sphlsm_model_kokkos.h"

namespace LAMMPS_NS {

/* ----------------------------------------------------------------------
   The reassignment on the device, from a full Kokkos neighbour list of
   its own: every owned solid atom looks at its own neighbours (no reverse
   comm), the new types of ghosts follow by a device forward comm.
------------------------------------------------------------------------- */

template <class DeviceType> class FixSPHLSMInterfaceKokkos : public FixSPHLSMInterface, public KokkosBase {
 public:
  typedef ArrayTypes<DeviceType> AT;
  FixSPHLSMInterfaceKokkos(class LAMMPS *, int, char **);
  void init() override;
  int pack_forward_comm_kokkos(int, DAT::tdual_int_1d, DAT::tdual_double_1d &, int, int *) override;
  void unpack_forward_comm_kokkos(int, int, DAT::tdual_double_1d &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  // public: they launch device lambdas (CUDA forbids extended lambdas in protected or private members)
  void reassign() override;
  void count() override;

 protected:
  SPHLSM_NS::FluidModelKokkos<DeviceType> *kfluid;    // the pair on this fix's execution space
  Kokkos::View<int *, DeviceType> d_to_sphlsm, d_to_lsm, d_near;
  void sync_host_for_check() override;
};

}    // namespace LAMMPS_NS

#endif
#endif

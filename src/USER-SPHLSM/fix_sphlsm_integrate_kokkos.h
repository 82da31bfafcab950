/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphlsm/integrate/kk,FixSPHLSMIntegrateKokkos<LMPDeviceType>);
FixStyle(sphlsm/integrate/kk/device,FixSPHLSMIntegrateKokkos<LMPDeviceType>);
FixStyle(sphlsm/integrate/kk/host,FixSPHLSMIntegrateKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_FIX_SPHLSM_INTEGRATE_KOKKOS_H
#define LMP_FIX_SPHLSM_INTEGRATE_KOKKOS_H

#include "fix_sphlsm_integrate.h"
#include "kokkos_type.h"
#include "sphlsm_model_kokkos.h"

namespace LAMMPS_NS {

/* ----------------------------------------------------------------------
   The predictor, the corrector and the time-step reduction run on the
   device, on the Kokkos pair's results (FluidModelKokkos); the step logic (phases,
   criteria, MPI reduction) is the plain fix's.
------------------------------------------------------------------------- */

template <class DeviceType> class FixSPHLSMIntegrateKokkos : public FixSPHLSMIntegrate {
 public:
  FixSPHLSMIntegrateKokkos(class LAMMPS *, int, char **);
  void init() override;
  void setup(int) override;
  // public: they launch device lambdas (CUDA forbids extended lambdas in protected or private members)
  void compute_dt_fluid(double &dt_force, double &dt_acoustic) override;
  template <int PHASE> void advance_kk();
  void sub_save() override;
  void sub_split() override;
  void sub_restart() override;
  void sub_kick_drift(double, double, int) override;
  void sub_kick(double) override;
  void sub_restore() override;

 protected:
  SPHLSM_NS::FluidModelKokkos<DeviceType> *kfluid;    // the pair on this fix's execution space
  void predictor() override;
  void corrector() override;
  Kokkos::View<double *[3], DeviceType> d_fsave, d_fslow;
  Kokkos::View<int *, DeviceType> d_sublist;    // owned atoms that take the sub-steps, nsublist of them
  int nsublist = 0;
  int nlattice() const;    // nsublist and, with newton_bond, the ghosts: where the lattice forces are zeroed
};

}    // namespace LAMMPS_NS

#endif
#endif

/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "fix_sphlsm_probe_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"

using namespace LAMMPS_NS;

template <class DeviceType>
FixSPHLSMProbeKokkos<DeviceType>::FixSPHLSMProbeKokkos(LAMMPS *lmp, int narg, char **arg) :
    FixSPHLSMProbe(lmp, narg, arg)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = EMPTY_MASK;
  datamask_modify = EMPTY_MASK;
}

template <class DeviceType> void FixSPHLSMProbeKokkos<DeviceType>::sync_host()
{
  atomKK->sync(Host, X_MASK | TYPE_MASK | MASK_MASK | RMASS_MASK | DVECTOR_MASK);
}

namespace LAMMPS_NS {
template class FixSPHLSMProbeKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixSPHLSMProbeKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS

/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#include "fix_sphlsm_interface_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "neigh_list_kokkos.h"
#include "neigh_request.h"
#include "neighbor.h"

#include "sphlsm_physics.h"

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;

template <class DeviceType>
FixSPHLSMInterfaceKokkos<DeviceType>::FixSPHLSMInterfaceKokkos(LAMMPS *lmp, int narg, char **arg) :
    FixSPHLSMInterface(lmp, narg, arg), kfluid(nullptr)
{
  kokkosable = 1;
  forward_comm_device = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | TYPE_MASK | MASK_MASK;
  datamask_modify = TYPE_MASK;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixSPHLSMInterfaceKokkos<DeviceType>::init()
{
  FixSPHLSMInterface::init();
  kfluid = dynamic_cast<SPHLSM_NS::FluidModelKokkos<DeviceType> *>(fluid);
  if (!kfluid)
    error->all(FLERR, "Fix {} needs pair_style sphlsm/fluid/kk on the same device (use -sf kk for both)", style);
  // a full list of its own, as the plain form (the pair's may be half)
  auto request = neighbor->add_request(this, NeighConst::REQ_FULL);
  request->set_kokkos_host(std::is_same_v<DeviceType, LMPHostType> && !std::is_same_v<DeviceType, LMPDeviceType>);
  request->set_kokkos_device(std::is_same_v<DeviceType, LMPDeviceType>);
  const int n = atom->ntypes + 1;
  d_to_sphlsm = Kokkos::View<int *, DeviceType>("sphlsm/interface:to_sphlsm", n);
  d_to_lsm = Kokkos::View<int *, DeviceType>("sphlsm/interface:to_lsm", n);
  auto h_s = Kokkos::create_mirror_view(d_to_sphlsm);
  auto h_l = Kokkos::create_mirror_view(d_to_lsm);
  for (int t = 0; t < n; t++) {
    h_s(t) = to_sphlsm[t];
    h_l(t) = to_lsm[t];
  }
  Kokkos::deep_copy(d_to_sphlsm, h_s);
  Kokkos::deep_copy(d_to_lsm, h_l);
}

/* ----------------------------------------------------------------------
   mark, then retype (two passes: no thread reads a type another writes)
------------------------------------------------------------------------- */

template <class DeviceType> void FixSPHLSMInterfaceKokkos<DeviceType>::reassign()
{
  atomKK->sync(execution_space, X_MASK | TYPE_MASK | MASK_MASK);
  auto x = atomKK->k_x.view<DeviceType>();
  auto type = atomKK->k_type.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  auto k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  auto d_neighbors = k_list->d_neighbors;
  auto d_ilist = k_list->d_ilist;
  auto d_numneigh = k_list->d_numneigh;
  auto props = kfluid->device_results().props;
  auto tos = d_to_sphlsm;
  auto tol = d_to_lsm;
  const int bit = groupbit;
  const int trig = trigger_boundary;
  const double rc2 = cutsq;
  const int inum = list->inum;
  if ((int) d_near.extent(0) < inum) d_near = Kokkos::View<int *, DeviceType>("sphlsm/interface:near", inum);
  auto near_ = d_near;

  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, inum), KOKKOS_LAMBDA(const int ii) {
    const int i = d_ilist(ii);
    const int t = type(i);
    near_(ii) = 0;
    if (!(mask(i) & bit) || (!tos(t) && !tol(t))) return;
    for (int jj = 0; jj < d_numneigh(i); jj++) {
      const int j = d_neighbors(i, jj) & NEIGHMASK;
      const int role = props(type(j)).role;
      if (!(role == phys::ROLE_FLUID || (trig && role == phys::ROLE_BOUNDARY))) continue;
      const double dx = x(i, 0) - x(j, 0), dy = x(i, 1) - x(j, 1), dz = x(i, 2) - x(j, 2);
      if (dx * dx + dy * dy + dz * dz < rc2) {
        near_(ii) = 1;
        return;
      }
    }
  });
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, inum), KOKKOS_LAMBDA(const int ii) {
    const int i = d_ilist(ii);
    const int t = type(i);
    if (!(mask(i) & bit)) return;
    if (near_(ii) && tos(t)) type(i) = tos(t);
    else if (!near_(ii) && tol(t)) type(i) = tol(t);
  });
  atomKK->modified(execution_space, TYPE_MASK);
  comm->forward_comm(this);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixSPHLSMInterfaceKokkos<DeviceType>::count()
{
  atomKK->sync(execution_space, TYPE_MASK | MASK_MASK);
  auto type = atomKK->k_type.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  auto props = kfluid->device_results().props;
  auto tos = d_to_sphlsm;
  auto tol = d_to_lsm;
  const int bit = groupbit;
  double nf = 0.0, nb = 0.0, nl = 0.0, ns = 0.0;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, atom->nlocal),
      KOKKOS_LAMBDA(const int i, double &f, double &b, double &l, double &s) {
        if (!(mask(i) & bit)) return;
        const int t = type(i);
        if (tos(t)) l += 1.0;
        else if (tol(t)) s += 1.0;
        else if (props(t).role == phys::ROLE_FLUID) f += 1.0;
        else if (props(t).role == phys::ROLE_BOUNDARY) b += 1.0;
      },
      nf, nb, nl, ns);
  double mine[NCOUNT] = {nf, nb, nl, ns};
  MPI_Allreduce(mine, counts, NCOUNT, MPI_DOUBLE, MPI_SUM, world);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixSPHLSMInterfaceKokkos<DeviceType>::sync_host_for_check()
{
  atomKK->sync(Host, TYPE_MASK | MASK_MASK | DVECTOR_MASK);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType>
int FixSPHLSMInterfaceKokkos<DeviceType>::pack_forward_comm_kokkos(int n, DAT::tdual_int_1d k_sendlist,
                                                                  DAT::tdual_double_1d &buf, int, int *)
{
  atomKK->sync(execution_space, TYPE_MASK);
  auto type = atomKK->k_type.view<DeviceType>();
  auto sendlist = k_sendlist.view<DeviceType>();
  auto b = buf.view<DeviceType>();
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int i) {
    b(i) = type(sendlist(i));
  });
  return n;
}

template <class DeviceType>
void FixSPHLSMInterfaceKokkos<DeviceType>::unpack_forward_comm_kokkos(int n, int first, DAT::tdual_double_1d &buf)
{
  auto type = atomKK->k_type.view<DeviceType>();
  auto b = buf.view<DeviceType>();
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int i) {
    type(first + i) = static_cast<int>(b(i));
  });
  atomKK->modified(execution_space, TYPE_MASK);
}

/* ----------------------------------------------------------------------
   host path of the forward comm (legacy comm)
------------------------------------------------------------------------- */

template <class DeviceType>
int FixSPHLSMInterfaceKokkos<DeviceType>::pack_forward_comm(int n, int *list, double *buf, int pbc_flag, int *pbc)
{
  atomKK->sync(Host, TYPE_MASK);
  return FixSPHLSMInterface::pack_forward_comm(n, list, buf, pbc_flag, pbc);
}

template <class DeviceType> void FixSPHLSMInterfaceKokkos<DeviceType>::unpack_forward_comm(int n, int first, double *buf)
{
  FixSPHLSMInterface::unpack_forward_comm(n, first, buf);
  atomKK->modified(Host, TYPE_MASK);
}

namespace LAMMPS_NS {
template class FixSPHLSMInterfaceKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixSPHLSMInterfaceKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS

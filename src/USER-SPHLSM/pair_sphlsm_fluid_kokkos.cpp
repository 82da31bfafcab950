/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Kokkos form of pair style sphlsm/fluid: the same formulas
   (sphlsm_physics.h), gathered per particle over a full neighbour list.
------------------------------------------------------------------------- */

#include "pair_sphlsm_fluid_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "kokkos.h"
#include "memory_kokkos.h"
#include "neigh_list_kokkos.h"
#include "neigh_request.h"
#include "neighbor.h"

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;

/* ---------------------------------------------------------------------- */

template <class DeviceType>
PairSPHLSMFluidKokkos<DeviceType>::PairSPHLSMFluidKokkos(LAMMPS *lmp) :
    PairSPHLSMFluid(lmp), nlocal(0), rmass_flag(0), first(0), irho_kk(-1), vflag_global_on(0), vflag_atom_on(0)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | V_MASK | F_MASK | TYPE_MASK | RMASS_MASK | DVECTOR_MASK | VIRIAL_MASK;
  datamask_modify = F_MASK | DVECTOR_MASK | VIRIAL_MASK;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> PairSPHLSMFluidKokkos<DeviceType>::~PairSPHLSMFluidKokkos()
{
  if (copymode) return;
  memoryKK->destroy_kokkos(k_drho, drho);
  memoryKK->destroy_kokkos(k_xsph, xsph);
  memoryKK->destroy_kokkos(k_viscmax, viscmax);
  memoryKK->destroy_kokkos(k_soundspeed, soundspeed);
  memoryKK->destroy_kokkos(k_vatom, vatom);
}

/* ----------------------------------------------------------------------
   the per-atom arrays are DualViews whose host side is the plain style's
------------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::grow_arrays(int n)
{
  check_packed_size(n);
  nmax = n;
  memoryKK->destroy_kokkos(k_drho, drho);
  memoryKK->destroy_kokkos(k_xsph, xsph);
  memoryKK->destroy_kokkos(k_viscmax, viscmax);
  memoryKK->destroy_kokkos(k_soundspeed, soundspeed);
  memoryKK->create_kokkos(k_drho, drho, nmax, "sphlsm/fluid:drho");
  memoryKK->create_kokkos(k_xsph, xsph, nmax, "sphlsm/fluid:xsph");
  memoryKK->create_kokkos(k_viscmax, viscmax, nmax, "sphlsm/fluid:viscmax");
  memoryKK->create_kokkos(k_soundspeed, soundspeed, nmax, "sphlsm/fluid:soundspeed");
  d_drho = k_drho.template view<DeviceType>();
  d_xsph = k_xsph.template view<DeviceType>();
  d_viscmax = k_viscmax.template view<DeviceType>();
  d_soundspeed = k_soundspeed.template view<DeviceType>();
  // the packed rows in the pair loop's arithmetic only
  const bool single = params.precision != phys::PREC_DOUBLE;
  npacked = nmax;
  d_packed = decltype(d_packed)("sphlsm/fluid:packed", single ? 0 : phys::SPH_NPACK * npacked);
  d_packed_f = decltype(d_packed_f)("sphlsm/fluid:packed_f", single ? phys::SPH_NPACK * npacked : 0);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::init_style()
{
  init_checks();
  auto request = neighbor->add_request(this, NeighConst::REQ_FULL);    // gather: every particle sums its own neighbours
  request->set_kokkos_host(std::is_same_v<DeviceType, LMPHostType> && !std::is_same_v<DeviceType, LMPDeviceType>);
  request->set_kokkos_device(std::is_same_v<DeviceType, LMPDeviceType>);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> double PairSPHLSMFluidKokkos<DeviceType>::init_one(int i, int j)
{
  const double cut = PairSPHLSMFluid::init_one(i, j);
  if (i == 1 && j == 1) {
    // per-type table for the device (init_one runs for all i <= j after coeff and restart)
    const int n = atom->ntypes + 1;
    d_props = Kokkos::View<TypeProps *, DeviceType>("sphlsm/fluid:props", n);
    auto h_props = Kokkos::create_mirror_view(d_props);
    for (int t = 0; t < n; t++) h_props(t) = {rho0[t], c0[t], gamma[t], mass_scale[t], fixed_mass[t], rho_floor[t], roles[t]};
    Kokkos::deep_copy(d_props, h_props);
  }
  return cut;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::compute(int eflag_in, int vflag_in)
{
  ev_init(eflag_in, vflag_in, 0);
  no_virial_fdotr_compute = 1;    // full list: virial from the pair terms
  if (vflag_atom) {
    if ((int) k_vatom.extent(0) < maxvatom) {
      memoryKK->destroy_kokkos(k_vatom, vatom);
      memoryKK->create_kokkos(k_vatom, vatom, maxvatom, "sphlsm/fluid:vatom");
      d_vatom = k_vatom.template view<DeviceType>();
    } else
      Kokkos::deep_copy(d_vatom, 0.0);
  }

  if (atom->nmax > nmax) grow_arrays(atom->nmax);
  atomKK->sync(execution_space, datamask_read);
  x = atomKK->k_x.view<DeviceType>();
  v = atomKK->k_v.view<DeviceType>();
  f = atomKK->k_f.view<DeviceType>();
  type = atomKK->k_type.view<DeviceType>();
  rmass = atomKK->k_rmass.view<DeviceType>();
  mass = atomKK->k_mass.view<DeviceType>();
  nlocal = atom->nlocal;
  rmass_flag = atom->rmass_flag;
  irho_kk = irho;
  pair_table = phys::sph_pair_table<double>(extrapolate);
  pair_table_f = phys::sph_pair_table<float>(extrapolate);
  params_f = phys::fluid_params_as<float>(params);
  vflag_global_on = vflag_global;
  vflag_atom_on = vflag_atom;

  // densities of the ghosts (device path of the forward comm)
  comm->forward_comm(this);
  atomKK->sync(execution_space, DVECTOR_MASK);
  dvector = atomKK->k_dvector.view<DeviceType>();

  auto k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  d_neighbors = k_list->d_neighbors;
  d_ilist = k_list->d_ilist;
  d_numneigh = k_list->d_numneigh;
  const int inum = list->inum;

  copymode = 1;
  const int nall = atom->nlocal + atom->nghost;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidEOS>(0, nall), *this);
  if (extrapolate) {    // the SPH-LSM particles' densities from the fluid's pressure, then theirs anew
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidExtrapolate>(0, inum), *this);
    atomKK->modified(execution_space, DVECTOR_MASK);
    copymode = 0;
    comm->forward_comm(this);
    copymode = 1;
    atomKK->sync(execution_space, DVECTOR_MASK);
    dvector = atomKK->k_dvector.view<DeviceType>();
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidRepackSolid>(0, nall), *this);
  }
  EV_FLOAT ev;
  phys::sph_dispatch(params, [&](auto variant) {
    using Var = decltype(variant);
    if (evflag)
      Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidForce<Var, 1>>(0, inum), *this, ev);
    else
      Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidForce<Var, 0>>(0, inum), *this, ev);
  });
  copymode = 0;

  if (vflag_global)
    for (int k = 0; k < 6; k++) virial[k] += ev.v[k];
  if (vflag_atom) {
    k_vatom.template modify<DeviceType>();
    k_vatom.sync_host();
  }
  for (auto *dv : {&k_drho, &k_viscmax, &k_soundspeed}) dv->template modify<DeviceType>();
  k_xsph.template modify<DeviceType>();
  atomKK->modified(execution_space, F_MASK);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::sync_arrays_host()
{
  for (auto *dv : {&k_drho, &k_viscmax, &k_soundspeed}) dv->sync_host();
  k_xsph.sync_host();
}

/* ---------------------------------------------------------------------- */

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidEOS, const int &i) const
{
  pack_atom_kk(i);
}

template <class DeviceType> KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::pack_atom_kk(int i) const
{
  const int t = type(i);
  const TypeProps &p = d_props(t);
  const double xi[3] = {x(i, 0), x(i, 1), x(i, 2)}, vi[3] = {v(i, 0), v(i, 1), v(i, 2)};
  double row[phys::SPH_NPACK];
  d_soundspeed(i) = phys::sph_pack(row, xi, vi, double(dvector(irho_kk, i)), p.role, p.rho0, p.c0, p.gamma,
                                   rmass_flag ? double(rmass(i)) : double(mass(t)), p.mass_scale, p.fixed_mass);
  for (int k = 0; k < phys::SPH_NPACK; k++) {
    const long at = phys::sph_packed_index(long(npacked), i, k);
    if (d_packed_f.extent(0) > 0) d_packed_f(at) = float(row[k]);
    else d_packed(at) = row[k];
  }
}

/* ----------------------------------------------------------------------
   interface extrapolate (as the plain style's extrapolate_solids): an owned
   SPH-LSM particle takes the density of the pressure extrapolated from the
   fluid in reach; then the SPH-LSM rows, ghosts included, are packed anew
------------------------------------------------------------------------- */

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidExtrapolate,
                                                                        const int &ii) const
{
  const int i = d_ilist(ii);
  const TypeProps &p = d_props(type(i));
  if (p.role != phys::ROLE_SOLID) return;
  const double rho_old = dvector(irho_kk, i);
  dvector(irho_kk, i) = d_packed_f.extent(0) > 0 ? extrapolated_density<float>(i, p, rho_old)
                                                 : extrapolated_density<double>(i, p, rho_old);
}

template <class DeviceType>
template <class T>
KOKKOS_INLINE_FUNCTION double PairSPHLSMFluidKokkos<DeviceType>::extrapolated_density(int i, const TypeProps &p,
                                                                                     double rho_old) const
{
  const int *const nb = &d_neighbors(i, 0);
  const int nstride = d_neighbors.stride(1);    // int: a float loop cannot gather at 64-bit offsets (AVX2)
  const auto neighbour = [nb, nstride](int jj) { return nb[jj * nstride] & NEIGHMASK; };
  const T *const pk = packed_as<T>();
  const phys::sph_index_t<T> np = npacked;
  const auto packed_value = [pk, np](int j, int k) { return pk[phys::sph_packed_index(np, j, k)]; };
  return phys::sph_extrapolated_density(params.kernel, params.dim, params.h, gravity, i, d_numneigh(i), neighbour,
                                        packed_value, rho_old, p.rho0, p.c0, p.gamma);
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidRepackSolid,
                                                                        const int &i) const
{
  if (d_props(type(i)).role == phys::ROLE_SOLID) pack_atom_kk(i);
}

/* ----------------------------------------------------------------------
   particle i and all its neighbours (full list); the inner loop as the plain
   style's (compute_pairs): no branches, a SIMD loop on CPUs
------------------------------------------------------------------------- */

template <class DeviceType>
template <class Var, int EVFLAG>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidForce<Var, EVFLAG>,
                                                                        const int &ii, EV_FLOAT &ev) const
{
  using T = typename Var::real;
  const int i = d_ilist(ii);
  phys::FluidRowSums r = {{0.0, 0.0, 0.0}, 0.0, {0.0, 0.0, 0.0}, 0.0, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
  const int *const nb = &d_neighbors(i, 0);    // i's row, whatever the layout (stride 1 on CPUs)
  const int nstride = d_neighbors.stride(1);    // int: a float loop cannot gather at 64-bit offsets (AVX2)
  const auto neighbour = [nb, nstride](int jj) { return nb[jj * nstride] & NEIGHMASK; };
  const T *const pk = packed_as<T>();    // raw pointers, as the plain form: the loop vectorises better
  const phys::sph_index_t<T> np = npacked;
  const auto packed_value = [pk, np](int j, int k) { return pk[phys::sph_packed_index(np, j, k)]; };
  if (int(packed_value(i, phys::PK_ROLE)) != phys::ROLE_NONE) {
    if constexpr (std::is_same_v<T, float>)
      r = phys::sph_fluid_row<Var, EVFLAG>(params_f, pair_table_f, i, d_numneigh(i), neighbour, packed_value);
    else
      r = phys::sph_fluid_row<Var, EVFLAG>(params, pair_table, i, d_numneigh(i), neighbour, packed_value);
  }
  for (int d = 0; d < 3; d++) {
    f(i, d) += r.f[d];
    d_xsph(i, d) = r.xsph[d];
  }
  d_drho(i) = r.drho;
  d_viscmax(i) = r.viscmax;
  if (EVFLAG) {    // half of each pair's virial (each pair is summed from both ends)
    for (int k = 0; k < 6; k++) {
      if (vflag_global_on) ev.v[k] += 0.5 * r.virial[k];
      if (vflag_atom_on) d_vatom(i, k) += 0.5 * r.virial[k];
    }
  }
}

/* ---------------------------------------------------------------------- */

template <class DeviceType>
int PairSPHLSMFluidKokkos<DeviceType>::pack_forward_comm_kokkos(int n, DAT::tdual_int_1d k_sendlist,
                                                               DAT::tdual_double_1d &buf, int, int *)
{
  atomKK->sync(execution_space, DVECTOR_MASK);
  dvector = atomKK->k_dvector.view<DeviceType>();
  irho_kk = irho;
  d_sendlist = k_sendlist.view<DeviceType>();
  v_buf = buf.view<DeviceType>();
  copymode = 1;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidPackForward>(0, n), *this);
  copymode = 0;
  return n;
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidPackForward,
                                                                        const int &i) const
{
  v_buf(i) = dvector(irho_kk, d_sendlist(i));
}

template <class DeviceType>
void PairSPHLSMFluidKokkos<DeviceType>::unpack_forward_comm_kokkos(int n, int first_in, DAT::tdual_double_1d &buf)
{
  first = first_in;
  v_buf = buf.view<DeviceType>();
  dvector = atomKK->k_dvector.view<DeviceType>();
  copymode = 1;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidUnpackForward>(0, n), *this);
  copymode = 0;
  atomKK->modified(execution_space, DVECTOR_MASK);
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidUnpackForward,
                                                                        const int &i) const
{
  dvector(irho_kk, i + first) = v_buf(i);
}

/* ----------------------------------------------------------------------
   host path of the forward comm (legacy comm): through atom->dvector
------------------------------------------------------------------------- */

template <class DeviceType>
int PairSPHLSMFluidKokkos<DeviceType>::pack_forward_comm(int n, int *list_in, double *buf, int pbc_flag, int *pbc)
{
  atomKK->sync(Host, DVECTOR_MASK);
  return PairSPHLSMFluid::pack_forward_comm(n, list_in, buf, pbc_flag, pbc);
}

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::unpack_forward_comm(int n, int first_in, double *buf)
{
  PairSPHLSMFluid::unpack_forward_comm(n, first_in, buf);
  atomKK->modified(Host, DVECTOR_MASK);
}

namespace LAMMPS_NS {
template class PairSPHLSMFluidKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class PairSPHLSMFluidKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS

/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Kokkos form of pair style sphlsm/fluid: the same formulas
   (sphlsm_physics.h), over a full neighbour list (each particle gathers its
   own sums) or, on a host execution space, a half list (blocks of rows with
   sums of their own, added per atom afterwards).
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

#include "sphlsm_dispatch.h"
#include "sphlsm_row.h"

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;

/* ----------------------------------------------------------------------
   neighbour jj of atom i in a Kokkos neighbour list: on CPUs the list is
   LayoutRight (a row is contiguous); on a GPU LayoutLeft, entry jj lies jj
   times the list's atoms further on, an offset past 2^31 for about 14 M
   atoms at 150 neighbours: 64-bit
------------------------------------------------------------------------- */

template <class NeighView> KOKKOS_INLINE_FUNCTION auto neighbour_row(const NeighView &list, int i)
{
  const int *const row = &list(i, 0);
  if constexpr (std::is_same_v<typename NeighView::array_layout, Kokkos::LayoutRight>)
    return [row](int jj) { return row[jj] & NEIGHMASK; };
  else {
    const size_t stride = list.stride(1);
    return [row, stride](int jj) { return row[size_t(jj) * stride] & NEIGHMASK; };
  }
}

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
  const bool single = params.precision != PREC_DOUBLE;
  npacked = nmax;
  d_packed = decltype(d_packed)("sphlsm/fluid:packed", single ? 0 : phys::SPH_NPACK * npacked);
  d_packed_f = decltype(d_packed_f)("sphlsm/fluid:packed_f", single ? phys::SPH_NPACK * npacked : 0);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::init_style()
{
  init_checks();
  // neigh half on a host space (blocks of rows, one per thread); on a GPU, and with neigh full, a full list
  // (every particle sums its own neighbours); interface extrapolate sums over every neighbour: a full list too
  half_kk = HOST_KERNELS && half_list;
  const bool host = std::is_same_v<DeviceType, LMPHostType> && !std::is_same_v<DeviceType, LMPDeviceType>;
  const bool device = std::is_same_v<DeviceType, LMPDeviceType>;
  auto request = neighbor->add_request(this, half_kk ? NeighConst::REQ_DEFAULT : NeighConst::REQ_FULL);
  request->set_kokkos_host(host);
  request->set_kokkos_device(device);
  if (wants_full_list() && half_kk) {
    auto full = neighbor->add_request(this, NeighConst::REQ_FULL);
    full->set_id(1);
    full->set_kokkos_host(host);
    full->set_kokkos_device(device);
  }
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::init_list(int id, NeighList *ptr)
{
  if (id == 0) list = ptr;
  if ((id == 0 && !half_kk) || id == 1) full_list = ptr;    // extrapolate's and mDBC's (see init_style)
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
    for (int t = 0; t < n; t++) h_props(t) = props[t];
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
  pair_table = phys::sph_pair_table<double>(extrapolate, mdbc);
  pair_table_f = phys::sph_pair_table<float>(extrapolate, mdbc);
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
  if (wants_full_list()) {
    auto k_full = static_cast<NeighListKokkos<DeviceType> *>(full_list);
    d_fneighbors = k_full->d_neighbors;
    d_filist = k_full->d_ilist;
    d_fnumneigh = k_full->d_numneigh;
  }

  copymode = 1;
  const int nall = atom->nlocal + atom->nghost;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidEOS>(0, nall), *this);
  if (mdbc) {    // the boundary particles' densities from their ghost nodes, then theirs anew
    atomKK->sync(execution_space, DARRAY_MASK);
    d_normal = atomKK->k_darray.view_host()(inormal).k_view.template view<DeviceType>();
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidMDBC>(0, full_list->inum), *this);
    repack_role_kk(phys::ROLE_BOUNDARY);
  }
  if (extrapolate) {    // the SPH-LSM particles' densities from the fluid's pressure, then theirs anew
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidExtrapolate>(0, full_list->inum), *this);
    repack_role_kk(phys::ROLE_SOLID);
  }
  if (eflag_global) {    // what compute pair reads: this rank's list entries and pairs in reach
    // one reduction of the functor's own value type (two results would wrap the functor in a combined
    // reducer, which a GPU compiler rejects: its destructor is host code); counts are exact in doubles
    EV_FLOAT counts;
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidCount>(0, inum), *this, counts);
    pvector[0] = counts.evdwl;
    pvector[1] = counts.ecoul;
  }
  EV_FLOAT ev;
  if (half_kk) {
    // the blocks' sums: per block SPH_NACC values (and with the virial 6) for every atom, zeroed as they are added
    nchunk = typename DeviceType::execution_space().concurrency();
    inum_kk = inum;
    if ((int) d_chunk_first.extent(0) != nchunk + 1)
      d_chunk_first = decltype(d_chunk_first)("sphlsm/fluid:chunk_first", nchunk + 1);
    if ((int) d_row_work.extent(0) < inum)
      d_row_work = decltype(d_row_work)("sphlsm/fluid:row_work", inum + inum / 8 + 1);
    work_total = 0;
    Kokkos::parallel_scan(Kokkos::RangePolicy<DeviceType>(0, inum),
                          SPHLSMFluidRowWork<DeviceType>{d_ilist, d_numneigh, d_row_work}, work_total);
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidChunkBounds>(0, nchunk + 1), *this);
    newton_kk = force->newton_pair;
    nsum = newton_kk ? nall : nlocal;    // whose virial halves count (as the plain form)
    if (chunk_atoms != nmax) {
      chunk_atoms = nmax;
      d_acc = decltype(d_acc)("sphlsm/fluid:acc", long(nchunk) * phys::SPH_NACC * chunk_atoms);
      d_vhalf = decltype(d_vhalf)();
    }
    if (vflag_either && d_vhalf.extent(0) == 0)
      d_vhalf = decltype(d_vhalf)("sphlsm/fluid:vhalf", long(nchunk) * 6 * chunk_atoms);
    // the longest row the list can hold and its padding, either arithmetic
    chunk_stride = phys::sph_stage_stride(d_neighbors.extent(1) + SPHLSM_LANES(float));
    if ((long) d_near.extent(0) < nchunk * chunk_stride) {
      d_near = decltype(d_near)("sphlsm/fluid:near", nchunk * chunk_stride);
      d_stage = decltype(d_stage)("sphlsm/fluid:stage", nchunk * phys::SPH_NSTAGE * chunk_stride);
    }
    if (params.precision == PREC_FLOAT && (long) d_stage_f.extent(0) < nchunk * phys::SPH_NSTAGE * chunk_stride)
      d_stage_f = decltype(d_stage_f)("sphlsm/fluid:stage_f", nchunk * phys::SPH_NSTAGE * chunk_stride);
  }
  // a GPU's kernels take the optional terms at run time (phys::SPH_DEVICE_TERMS), and have no half-list form
  constexpr int TERMS = HOST_KERNELS ? phys::SPH_HOST_TERMS : phys::SPH_DEVICE_TERMS;
  phys::sph_dispatch<TERMS>(params, [&](auto variant) {
    using Var = decltype(variant);
    if constexpr (HOST_KERNELS)
      if (half_kk) {
        if (vflag_either)
          Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidForceHalf<Var, 1>>(0, nchunk), *this);
        else
          Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidForceHalf<Var, 0>>(0, nchunk), *this);
        return;
      }
    if (evflag)
      Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidForce<Var, 1>>(0, inum), *this, ev);
    else
      Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidForce<Var, 0>>(0, inum), *this, ev);
  });
  if constexpr (HOST_KERNELS)
    if (half_kk) Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidSumChunks>(0, nall), *this, ev);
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
  if (half_kk && newton_kk) {    // ghosts' density rates, XSPH sums and viscous rates home (host comm, as plain)
    for (auto *dv : {&k_drho, &k_viscmax}) dv->sync_host();
    k_xsph.sync_host();
    comm->reverse_comm(this);
    for (auto *dv : {&k_drho, &k_viscmax}) {
      dv->modify_host();
      dv->template sync<DeviceType>();
    }
    k_xsph.modify_host();
    k_xsph.template sync<DeviceType>();
  }
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::sync_results_host()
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
  const int i = d_filist(ii);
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
  const auto neighbour = neighbour_row(d_fneighbors, i);
  const T *const pk = packed_as<T>();
  const phys::sph_index_t<T> np = npacked;
  const phys::SPHPackedView<T> packed_value = {pk, np};
  return phys::sph_extrapolated_density(params.kernel, params.dim, params.h, gravity, i, d_fnumneigh(i), neighbour,
                                        packed_value, rho_old, p.rho0, p.c0, p.gamma);
}

/* ----------------------------------------------------------------------
   boundary mdbc (as the plain style's mdbc_boundaries): an owned boundary
   particle with a ghost node takes the density interpolated there
------------------------------------------------------------------------- */

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidMDBC, const int &ii) const
{
  const int i = d_filist(ii);
  const TypeProps &p = d_props(type(i));
  const double n[3] = {d_normal(i, 0), d_normal(i, 1), d_normal(i, 2)};
  if (p.role != phys::ROLE_BOUNDARY || !phys::mdbc_active(n, params.h)) return;
  dvector(irho_kk, i) = d_packed_f.extent(0) > 0 ? mdbc_density<float>(i, p, n) : mdbc_density<double>(i, p, n);
}

template <class DeviceType>
template <class T>
KOKKOS_INLINE_FUNCTION double PairSPHLSMFluidKokkos<DeviceType>::mdbc_density(int i, const TypeProps &p,
                                                                             const double n[3]) const
{
  const auto neighbour = neighbour_row(d_fneighbors, i);
  const T *const pk = packed_as<T>();
  const phys::sph_index_t<T> np = npacked;
  const phys::SPHPackedView<T> packed_value = {pk, np};
  return phys::sph_mdbc_density(params.kernel, params.dim, params.h, i, n, d_fnumneigh(i), neighbour, packed_value,
                                p.rho0, p.rho_floor);
}

/* ----------------------------------------------------------------------
   after the mDBC or extrapolate pass: the new densities to the ghosts,
   and the particles of that role packed anew
------------------------------------------------------------------------- */

template <class DeviceType> void PairSPHLSMFluidKokkos<DeviceType>::repack_role_kk(int role)
{
  atomKK->modified(execution_space, DVECTOR_MASK);
  copymode = 0;
  comm->forward_comm(this);
  copymode = 1;
  atomKK->sync(execution_space, DVECTOR_MASK);
  dvector = atomKK->k_dvector.view<DeviceType>();
  repack = role;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMFluidRepack>(0, atom->nlocal + atom->nghost), *this);
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidRepack, const int &i) const
{
  if (d_props(type(i)).role == repack) pack_atom_kk(i);
}

/* ----------------------------------------------------------------------
   particle i and all its neighbours (full list); the inner loop as the plain
   style's (compute_pairs): no branches, a SIMD loop on CPUs
------------------------------------------------------------------------- */

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidCount, const int &ii,
                                                                        EV_FLOAT &counts) const
{
  long listed = 0, reached = 0;
  if (d_packed_f.extent(0) > 0) count_row<float>(d_ilist(ii), listed, reached);
  else count_row<double>(d_ilist(ii), listed, reached);
  counts.evdwl += double(listed);    // list entries
  counts.ecoul += double(reached);   // of them, pairs within 2h
}

template <class DeviceType>
template <class T>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::count_row(int i, long &listed, long &reached) const
{
  const auto neighbour = neighbour_row(d_neighbors, i);
  const phys::sph_index_t<T> np = npacked;
  const phys::SPHPackedView<T> packed_value = {packed_as<T>(), np};
  if (int(packed_value(i, phys::PK_ROLE)) == phys::ROLE_NONE) return;
  listed += d_numneigh(i);
  reached += phys::sph_count_in_reach(i, d_numneigh(i), neighbour, packed_value, T(4.0 * params.h * params.h));
}

template <class DeviceType>
template <class Var, int EVFLAG>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidForce<Var, EVFLAG>,
                                                                        const int &ii, EV_FLOAT &ev) const
{
  using T = typename Var::real;
  const int i = d_ilist(ii);
  phys::FluidRowSums r = {{0.0, 0.0, 0.0}, 0.0, {0.0, 0.0, 0.0}, 0.0, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
  const auto neighbour = neighbour_row(d_neighbors, i);
  const T *const pk = packed_as<T>();    // raw pointers, as the plain form: the loop vectorises better
  const phys::sph_index_t<T> np = npacked;
  const phys::SPHPackedView<T> packed_value = {pk, np};
  if (int(packed_value(i, phys::PK_ROLE)) != phys::ROLE_NONE)
    r = phys::sph_fluid_row<Var, EVFLAG>(params_as<T>(), table_as<T>(), i, d_numneigh(i), neighbour, packed_value);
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

/* ----------------------------------------------------------------------
   drho, xsph, viscmax, sound speed per atom, the packed rows, the blocks' sums
------------------------------------------------------------------------- */

template <class DeviceType> double PairSPHLSMFluidKokkos<DeviceType>::memory_usage()
{
  return Pair::memory_usage() + 6.0 * nmax * sizeof(double) + d_packed.size() * sizeof(double) +
         d_packed_f.size() * sizeof(float) + (d_acc.size() + d_vhalf.size() + d_stage.size()) * sizeof(double) +
         d_stage_f.size() * sizeof(float) + d_near.size() * sizeof(int) + d_row_work.size() * sizeof(long);
}

/* ----------------------------------------------------------------------
   neigh half: block c of the rows (as the plain style's compute_pairs), its
   sums, and what its pairs give their neighbours, into block c's own sums
------------------------------------------------------------------------- */

template <class DeviceType>
template <class Var, int VIRIAL>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidForceHalf<Var, VIRIAL>,
                                                                        const int &c) const
{
  using T = typename Var::real;
  const phys::FluidParams<T> &prm = params_as<T>();
  const T *const pk = packed_as<T>();
  const phys::sph_index_t<T> np = npacked;
  const phys::SPHPackedView<T> packed_value = {pk, np};
  double *const acc = d_acc.data() + long(c) * phys::SPH_NACC * chunk_atoms;
  double *const vh = VIRIAL ? d_vhalf.data() + long(c) * 6 * chunk_atoms : nullptr;
  int *const near = d_near.data() + c * chunk_stride;
  float *const stage_f = d_stage_f.extent(0) ? d_stage_f.data() + c * phys::SPH_NSTAGE * chunk_stride : nullptr;
  const phys::SPHScatter scatter = {acc, vh, d_stage.data() + c * phys::SPH_NSTAGE * chunk_stride, chunk_stride,
                                    stage_f};
  const T cut2 = T(4) * prm.h * prm.h;
  const int end = d_chunk_first(c + 1);
  for (int ii = d_chunk_first(c); ii < end; ii++) {
    const int i = d_ilist(ii);
    if (int(packed_value(i, phys::PK_ROLE)) == phys::ROLE_NONE) continue;
    const int jnum = phys::sph_in_reach(i, int(d_numneigh(i)), neighbour_row(d_neighbors, i), packed_value, cut2, near);
    const phys::FluidRowSums r = phys::sph_fluid_row<Var, VIRIAL>(prm, table_as<T>(), i, jnum,
                                                                 [near](int jj) { return near[jj]; }, packed_value,
                                                                 scatter);
    scatter.template add_own<VIRIAL>(i, r);
  }
}

/* ----------------------------------------------------------------------
   neigh half: block c starts at the first row whose running sum passes
   c / nchunk of the total (c = nchunk: none passes the total, the end)
------------------------------------------------------------------------- */

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidChunkBounds,
                                                                        const int &c) const
{
  const long target = work_total * c / nchunk;
  int lo = 0, hi = inum_kk;    // the first ii with d_row_work(ii) > target
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (d_row_work(mid) > target) hi = mid;
    else lo = mid + 1;
  }
  d_chunk_first(c) = lo;
}

/* ----------------------------------------------------------------------
   neigh half: atom k's sums over the blocks, in block order (then zeroed)
------------------------------------------------------------------------- */

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void PairSPHLSMFluidKokkos<DeviceType>::operator()(TagSPHLSMFluidSumChunks, const int &k,
                                                                        EV_FLOAT &ev) const
{
  double s[phys::SPH_NACC] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int c = 0; c < nchunk; c++) {
    double *const a = d_acc.data() + (long(c) * chunk_atoms + k) * phys::SPH_NACC;
    for (int q = 0; q < 7; q++) s[q] += a[q];
    s[7] = a[7] > s[7] ? a[7] : s[7];
    for (int q = 0; q < phys::SPH_NACC; q++) a[q] = 0.0;
  }
  for (int d = 0; d < 3; d++) {
    f(k, d) += s[d];
    d_xsph(k, d) = s[4 + d];
  }
  d_drho(k) = s[3];
  d_viscmax(k) = s[7];
  if (vflag_global_on || vflag_atom_on) {    // as the plain form: with newton_pair off the owned atoms' halves
    double w[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (int c = 0; c < nchunk; c++) {
      double *const vh = d_vhalf.data() + (long(c) * chunk_atoms + k) * 6;
      for (int q = 0; q < 6; q++) {
        w[q] += vh[q];
        vh[q] = 0.0;
      }
    }
    if (k < nsum)
      for (int q = 0; q < 6; q++) {
        if (vflag_global_on) ev.v[q] += w[q];
        if (vflag_atom_on) d_vatom(k, q) += w[q];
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

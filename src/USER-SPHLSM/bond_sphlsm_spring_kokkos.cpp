/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Kokkos form of bond style sphlsm/spring: same formulas (sphlsm_physics.h),
   gathered per atom instead of scattered per bond.
------------------------------------------------------------------------- */

#include "bond_sphlsm_spring_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "kokkos.h"
#include "memory_kokkos.h"
#include "neighbor_kokkos.h"

#include "sphlsm_physics.h"

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;

static constexpr double BIG = 1.0e300;

/* ---------------------------------------------------------------------- */

template <class DeviceType>
BondSPHLSMSpringKokkos<DeviceType>::BondSPHLSMSpringKokkos(LAMMPS *lmp) :
    BondSPHLSMSpring(lmp), csr_stamp(-1), csr_nbond(-1), ncsr(0)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  neighborKK = (NeighborKokkos *) neighbor;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | V_MASK | F_MASK | TYPE_MASK | RMASS_MASK | ENERGY_MASK | VIRIAL_MASK;
  datamask_modify = F_MASK | ENERGY_MASK | VIRIAL_MASK;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> BondSPHLSMSpringKokkos<DeviceType>::~BondSPHLSMSpringKokkos()
{
  if (copymode) return;
  memoryKK->destroy_kokkos(k_cosine_sum, cosine_sum);
  memoryKK->destroy_kokkos(k_eatom, eatom);
  memoryKK->destroy_kokkos(k_vatom, vatom);
}

/* ----------------------------------------------------------------------
   per-type tables to the device (after bond_coeff, restart or new materials)
------------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::upload_tables()
{
  const int nb = atom->nbondtypes + 1;
  k_r0 = Kokkos::DualView<double *, DeviceType>("sphlsm/spring:r0", nb);
  k_weight = Kokkos::DualView<double *, DeviceType>("sphlsm/spring:weight", nb);
  for (int t = 1; t < nb; t++) {
    k_r0.view_host()(t) = r0[t];
    k_weight.view_host()(t) = weight[t];
  }
  const int nt = ntypes_mat + 1;
  k_kglobal = Kokkos::DualView<double *[3], DeviceType>("sphlsm/spring:kglobal", nt);
  k_bglobal = Kokkos::DualView<double *[3], DeviceType>("sphlsm/spring:bglobal", nt);
  for (int t = 1; t < nt; t++)
    for (int d = 0; d < 3; d++) {
      k_kglobal.view_host()(t, d) = kglobal[t][d];
      k_bglobal.view_host()(t, d) = bglobal[t][d];
    }
  k_r0.modify_host();
  k_weight.modify_host();
  k_kglobal.modify_host();
  k_bglobal.modify_host();
  k_r0.template sync<DeviceType>();
  k_weight.template sync<DeviceType>();
  k_kglobal.template sync<DeviceType>();
  k_bglobal.template sync<DeviceType>();
  d_r0 = k_r0.template view<DeviceType>();
  d_weight = k_weight.template view<DeviceType>();
  d_kglobal = k_kglobal.template view<DeviceType>();
  d_bglobal = k_bglobal.template view<DeviceType>();
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::grow_cosine_sum(int n)
{
  nmax = n;
  memoryKK->destroy_kokkos(k_cosine_sum, cosine_sum);
  memoryKK->create_kokkos(k_cosine_sum, cosine_sum, nmax, "sphlsm/spring:cosine_sum");
  d_cosine_sum = k_cosine_sum.template view<DeviceType>();
}

/* ----------------------------------------------------------------------
   per-atom rows of the bond list, sorted by partner for a fixed sum order
------------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::build_rows()
{
  const int nbondlist = neighborKK->nbondlist;
  ncsr = newton_bond ? atom->nlocal + atom->nghost : atom->nlocal;
  if ((int) d_count.extent(0) < ncsr + 1) {
    d_count = Kokkos::View<int *, DeviceType>("sphlsm/spring:count", ncsr + 1);
    d_row = Kokkos::View<int *, DeviceType>("sphlsm/spring:row", ncsr + 1);
  } else
    Kokkos::deep_copy(d_count, 0);

  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringCount>(0, nbondlist), *this);

  auto count = d_count;
  auto row = d_row;
  const int n = ncsr;
  int nnz = 0;
  Kokkos::parallel_scan(
      Kokkos::RangePolicy<DeviceType>(0, n + 1),
      KOKKOS_LAMBDA(const int i, int &sum, const bool final) {
        const int c = (i < n) ? count(i) : 0;
        if (final) row(i) = sum;
        sum += c;
      },
      nnz);
  if ((int) d_partner.extent(0) < nnz) {
    d_partner = Kokkos::View<int *, DeviceType>("sphlsm/spring:partner", nnz);
    d_btype = Kokkos::View<int *, DeviceType>("sphlsm/spring:btype", nnz);
  }
  Kokkos::deep_copy(d_count, 0);    // now the fill position within each row
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringFill>(0, nbondlist), *this);
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringSort>(0, ncsr), *this);
  csr_stamp = neighbor->ncalls;
  csr_nbond = nbondlist;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::init_style()
{
  BondSPHLSMSpring::init_style();
  csr_stamp = -1;
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringCount,
                                                                         const int &n) const
{
  const int i1 = bondlist(n, 0), i2 = bondlist(n, 1);
  if (i1 < ncsr) Kokkos::atomic_inc(&d_count(i1));
  if (i2 < ncsr) Kokkos::atomic_inc(&d_count(i2));
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringFill,
                                                                         const int &n) const
{
  const int i1 = bondlist(n, 0), i2 = bondlist(n, 1), bt = bondlist(n, 2);
  if (i1 < ncsr) {
    const int p = d_row(i1) + Kokkos::atomic_fetch_add(&d_count(i1), 1);
    d_partner(p) = i2;
    d_btype(p) = bt;
  }
  if (i2 < ncsr) {
    const int p = d_row(i2) + Kokkos::atomic_fetch_add(&d_count(i2), 1);
    d_partner(p) = i1;
    d_btype(p) = bt;
  }
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringSort,
                                                                         const int &i) const
{
  // insertion sort of one short row (18 connections in the bulk)
  for (int p = d_row(i) + 1; p < d_row(i + 1); p++) {
    const int j = d_partner(p), bt = d_btype(p);
    int q = p - 1;
    while (q >= d_row(i) && d_partner(q) > j) {
      d_partner(q + 1) = d_partner(q);
      d_btype(q + 1) = d_btype(q);
      q--;
    }
    d_partner(q + 1) = j;
    d_btype(q + 1) = bt;
  }
}

/* ---------------------------------------------------------------------- */

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringCosines,
                                                                         const int &i) const
{
  double sx = 0.0, sy = 0.0, sz = 0.0;
  for (int p = d_row(i); p < d_row(i + 1); p++) {
    const int j = d_partner(p);
    const double delx = x(i, 0) - x(j, 0), dely = x(i, 1) - x(j, 1), delz = x(i, 2) - x(j, 2);
    const auto c = phys::lsm_abs_cosines(delx, dely, delz, sqrt(delx * delx + dely * dely + delz * delz));
    sx += c.x;
    sy += c.y;
    sz += c.z;
  }
  d_cosine_sum(i, 0) = sx;
  d_cosine_sum(i, 1) = sy;
  d_cosine_sum(i, 2) = sz;
}

/* ----------------------------------------------------------------------
   all connections of atom i: force on i (Eq. 5), half of each connection's
   energy and virial, and the smallest oscillation time (Eq. 25)
------------------------------------------------------------------------- */

template <class DeviceType>
template <int EVFLAG>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringForce<EVFLAG>,
                                                                         const int &i, EV_FLOAT &ev) const
{
  const int ti = type(i);
  const phys::Vec3<double> one = {1.0, 1.0, 1.0};
  const phys::Vec3<double> si = correction_on ? phys::Vec3<double>{d_cosine_sum(i, 0), d_cosine_sum(i, 1), d_cosine_sum(i, 2)} : one;
  const phys::Vec3<double> kgi = {d_kglobal(ti, 0), d_kglobal(ti, 1), d_kglobal(ti, 2)};
  const phys::Vec3<double> bgi = {d_bglobal(ti, 0), d_bglobal(ti, 1), d_bglobal(ti, 2)};
  const double mi = rmass_flag ? double(rmass(i)) : double(mass(ti));
  double fx = 0.0, fy = 0.0, fz = 0.0, dt2 = BIG;
  for (int p = d_row(i); p < d_row(i + 1); p++) {
    const int j = d_partner(p), bt = d_btype(p), tj = type(j);
    const double delx = x(i, 0) - x(j, 0), dely = x(i, 1) - x(j, 1), delz = x(i, 2) - x(j, 2);
    const double r = sqrt(delx * delx + dely * dely + delz * delz);
    const phys::Vec3<double> sj = correction_on ? phys::Vec3<double>{d_cosine_sum(j, 0), d_cosine_sum(j, 1), d_cosine_sum(j, 2)} : one;
    const phys::Vec3<double> kgj = {d_kglobal(tj, 0), d_kglobal(tj, 1), d_kglobal(tj, 2)};
    const phys::Vec3<double> bgj = {d_bglobal(tj, 0), d_bglobal(tj, 1), d_bglobal(tj, 2)};
    const auto K = phys::lsm_connection_constants(d_weight(bt), kgi, si, kgj, sj);
    const auto B = phys::lsm_connection_constants(d_weight(bt), bgi, si, bgj, sj);
    double dvx = 0.0, dvy = 0.0, dvz = 0.0;
    if (damping_on) {
      dvx = v(i, 0) - v(j, 0);
      dvy = v(i, 1) - v(j, 1);
      dvz = v(i, 2) - v(j, 2);
    }
    const auto out = phys::lsm_spring_force(K, B, delx, dely, delz, r, d_r0(bt), dvx, dvy, dvz);
    fx += out.f.x;
    fy += out.f.y;
    fz += out.f.z;
    if (dt_on) {
      const double mj = rmass_flag ? double(rmass(j)) : double(mass(tj));
      const double t2 = phys::lsm_dt_squared(mi, mj, K);
      dt2 = t2 < dt2 ? t2 : dt2;
    }
    if (EVFLAG) {
      const double e = 0.5 * out.energy;
      const double vv[6] = {0.5 * delx * out.f.x, 0.5 * dely * out.f.y, 0.5 * delz * out.f.z,
                            0.5 * delx * out.f.y, 0.5 * delx * out.f.z, 0.5 * dely * out.f.z};
      if (eflag_global_on) ev.evdwl += e;
      if (eflag_atom_on) d_eatom(i) += e;
      for (int k = 0; k < 6; k++) {
        if (vflag_global_on) ev.v[k] += vv[k];
        if (vflag_atom_on) d_vatom(i, k) += vv[k];
      }
    }
  }
  f(i, 0) += fx;
  f(i, 1) += fy;
  f(i, 2) += fz;
  if (dt_on) d_dt2(i) = dt2;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::compute(int eflag_in, int vflag_in)
{
  ev_init(eflag_in, vflag_in, 0);

  if (eflag_atom) {
    if ((int) k_eatom.extent(0) < maxeatom) {
      memoryKK->destroy_kokkos(k_eatom, eatom);
      memoryKK->create_kokkos(k_eatom, eatom, maxeatom, "sphlsm/spring:eatom");
      d_eatom = k_eatom.template view<DeviceType>();
    } else
      Kokkos::deep_copy(d_eatom, 0.0);
  }
  if (vflag_atom) {
    if ((int) k_vatom.extent(0) < maxvatom) {
      memoryKK->destroy_kokkos(k_vatom, vatom);
      memoryKK->create_kokkos(k_vatom, vatom, maxvatom, "sphlsm/spring:vatom");
      d_vatom = k_vatom.template view<DeviceType>();
    } else
      Kokkos::deep_copy(d_vatom, 0.0);
  }

  atomKK->sync(execution_space, datamask_read);
  x = atomKK->k_x.view<DeviceType>();
  v = atomKK->k_v.view<DeviceType>();
  f = atomKK->k_f.view<DeviceType>();
  type = atomKK->k_type.view<DeviceType>();
  rmass = atomKK->k_rmass.view<DeviceType>();
  mass = atomKK->k_mass.view<DeviceType>();
  neighborKK->k_bondlist.template sync<DeviceType>();
  bondlist = neighborKK->k_bondlist.template view<DeviceType>();
  nlocal = atom->nlocal;
  newton_bond = force->newton_bond;
  rmass_flag = atom->rmass_flag;
  correction_on = correction;
  damping_on = damping;
  dt_on = dt_flag;
  eflag_global_on = eflag_global;
  eflag_atom_on = eflag_atom;
  vflag_global_on = vflag_global;
  vflag_atom_on = vflag_atom;

  if (check_pending) {
    neighborKK->k_bondlist.sync_host();
    atomKK->k_type.sync_host();
    auto h_bondlist = neighborKK->k_bondlist.view_host();
    auto h_type = atomKK->k_type.view_host();
    check_materials(neighborKK->nbondlist, [&](int n, int m) { return h_type(h_bondlist(n, m)); });
    upload_tables();
  }

  copymode = 1;

  // rows follow the bond list: rebuilt after every neighbor build (the count
  // restarts at each run's init, where init_style() resets the stamp)
  if (csr_stamp != neighbor->ncalls || csr_nbond != neighborKK->nbondlist ||
      ncsr != (newton_bond ? atom->nlocal + atom->nghost : atom->nlocal))
    build_rows();

  // pass 1: direction-cosine sums of Eqs. 8-10, exchanged through the host

  if (correction) {
    if (atom->nmax > nmax) grow_cosine_sum(atom->nmax);
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringCosines>(0, ncsr), *this);
    k_cosine_sum.template modify<DeviceType>();
    k_cosine_sum.sync_host();
    if (newton_bond) comm->reverse_comm(this);
    comm->forward_comm(this);
    k_cosine_sum.modify_host();
    k_cosine_sum.template sync<DeviceType>();
  }

  // pass 2: forces, gathered per atom

  if (dt_flag && (int) d_dt2.extent(0) < ncsr) d_dt2 = Kokkos::View<double *, DeviceType>("sphlsm/spring:dt2", ncsr);
  EV_FLOAT ev;
  if (evflag)
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringForce<1>>(0, ncsr), *this, ev);
  else
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringForce<0>>(0, ncsr), *this, ev);

  if (eflag_global) energy += ev.evdwl;
  if (vflag_global)
    for (int k = 0; k < 6; k++) virial[k] += ev.v[k];
  if (eflag_atom) {
    k_eatom.template modify<DeviceType>();
    k_eatom.sync_host();
  }
  if (vflag_atom) {
    k_vatom.template modify<DeviceType>();
    k_vatom.sync_host();
  }

  if (dt_flag) {
    auto dt2v = d_dt2;
    double dt2 = BIG;
    Kokkos::parallel_reduce(
        Kokkos::RangePolicy<DeviceType>(0, ncsr),
        KOKKOS_LAMBDA(const int i, double &m) { m = dt2v(i) < m ? dt2v(i) : m; }, Kokkos::Min<double>(dt2));
    dt2_min = dt2;
  }

  copymode = 0;
}

namespace LAMMPS_NS {
template class BondSPHLSMSpringKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class BondSPHLSMSpringKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS

/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Kokkos form of bond style sphlsm/spring: same formulas (sphlsm_physics.h),
   gathered per atom instead of scattered per bond or cell.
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

#include <type_traits>
#include <vector>

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;


/* ---------------------------------------------------------------------- */

template <class DeviceType>
BondSPHLSMSpringKokkos<DeviceType>::BondSPHLSMSpringKokkos(LAMMPS *lmp) :
    BondSPHLSMSpring(lmp), csr_stamp(-1), csr_nbond(-1), ncsr(0), cell_upload_stamp(-1), ncatoms(0), lengths_on(0), volume_on(0), ibroken(-1)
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

/* ---------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::init_style()
{
  BondSPHLSMSpring::init_style();
  csr_stamp = -1;    // the neighbor build count restarts at each run's init
  cell_upload_stamp = -1;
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
  k_material = Kokkos::DualView<LSMMaterial *, DeviceType>("sphlsm/spring:material", hs->material.size());
  for (std::size_t t = 0; t < hs->material.size(); t++) k_material.view_host()(t) = hs->material[t];
  k_r0.modify_host();
  k_weight.modify_host();
  k_material.modify_host();
  k_r0.template sync<DeviceType>();
  k_weight.template sync<DeviceType>();
  k_material.template sync<DeviceType>();
  d_r0 = k_r0.template view<DeviceType>();
  d_weight = k_weight.template view<DeviceType>();
  d_material = k_material.template view<DeviceType>();
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::grow_cosine_sum(int n)
{
  nmax = n;
  memoryKK->destroy_kokkos(k_cosine_sum, cosine_sum);
  memoryKK->create_kokkos(k_cosine_sum, cosine_sum, nmax, "sphlsm/spring:cosine_sum");
  d_cosine_sum = k_cosine_sum.template view<DeviceType>();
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
  damping_on = damping;
  correction_on = any_correction;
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

  dt2_min = BIG;
  ndt2_paper = 0;
  EV_FLOAT ev;
  copymode = 1;
  if (any_paper) compute_paper_kk(ev);
  if (any_cell) compute_cells_kk(ev);
  copymode = 0;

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
}

/* ======================================================================
   paper model
====================================================================== */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::compute_paper_kk(EV_FLOAT &ev)
{
  // rows follow the bond list: rebuilt after every neighbor build
  if (csr_stamp != neighbor->ncalls || csr_nbond != neighborKK->nbondlist ||
      ncsr != (newton_bond ? atom->nlocal + atom->nghost : atom->nlocal))
    build_rows();

  // pass 1: direction-cosine sums of Eqs. 8-10, exchanged through the host

  if (any_correction) {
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
  if (precision == PREC_FLOAT) launch_paper<PREC_FLOAT>(ev);
  else if (precision == PREC_KAHAN) launch_paper<PREC_KAHAN>(ev);
  else launch_paper<PREC_DOUBLE>(ev);
  ndt2_paper = dt_flag ? ncsr : 0;
}

template <class DeviceType>
template <int PREC>
void BondSPHLSMSpringKokkos<DeviceType>::launch_paper(EV_FLOAT &ev)
{
  EV_FLOAT evp;
  if (evflag)
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringForce<1, PREC>>(0, ncsr), *this, evp);
  else
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMSpringForce<0, PREC>>(0, ncsr), *this, evp);
  ev += evp;
}

/* ----------------------------------------------------------------------
   per-atom rows of the paper-model bonds, sorted by partner for a fixed
   summation order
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

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringCount,
                                                                         const int &n) const
{
  const int i1 = bondlist(n, 0), i2 = bondlist(n, 1);
  if (d_material(type(i1)).model != LSM_PAPER) return;
  if (i1 < ncsr) Kokkos::atomic_inc(&d_count(i1));
  if (i2 < ncsr) Kokkos::atomic_inc(&d_count(i2));
}

template <class DeviceType>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringFill,
                                                                         const int &n) const
{
  const int i1 = bondlist(n, 0), i2 = bondlist(n, 1), bt = bondlist(n, 2);
  if (d_material(type(i1)).model != LSM_PAPER) return;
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
    const auto c = phys::lsm_abs_cosines(delx, dely, delz, phys::math::sqrt(delx * delx + dely * dely + delz * delz));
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
template <int EVFLAG, int PREC>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMSpringForce<EVFLAG, PREC>,
                                                                         const int &i, EV_FLOAT &ev) const
{
  typedef typename std::conditional<PREC == PREC_DOUBLE, double, float>::type T;
  phys::Sum3<T, PREC == PREC_KAHAN> fsum;
  const LSMMaterial &mi = d_material(type(i));
  const phys::Vec3<double> one = {1.0, 1.0, 1.0};
  const phys::Vec3<double> si = mi.correction ? phys::Vec3<double>{d_cosine_sum(i, 0), d_cosine_sum(i, 1), d_cosine_sum(i, 2)} : one;
  const phys::Vec3<double> kgi = {mi.kg[0], mi.kg[1], mi.kg[2]};
  const phys::Vec3<double> bgi = {mi.bg[0], mi.bg[1], mi.bg[2]};
  const double massi = rmass_flag ? double(rmass(i)) : double(mass(type(i)));
  double dt2 = BIG;
  for (int p = d_row(i); p < d_row(i + 1); p++) {
    const int j = d_partner(p), bt = d_btype(p);
    const LSMMaterial &mj = d_material(type(j));
    const double delx = x(i, 0) - x(j, 0), dely = x(i, 1) - x(j, 1), delz = x(i, 2) - x(j, 2);
    const double r = phys::math::sqrt(delx * delx + dely * dely + delz * delz);
    const phys::Vec3<double> sj = mj.correction ? phys::Vec3<double>{d_cosine_sum(j, 0), d_cosine_sum(j, 1), d_cosine_sum(j, 2)} : one;
    const phys::Vec3<double> kgj = {mj.kg[0], mj.kg[1], mj.kg[2]};
    const phys::Vec3<double> bgj = {mj.bg[0], mj.bg[1], mj.bg[2]};
    const auto K = phys::lsm_connection_constants(d_weight(bt), kgi, si, kgj, sj);
    const auto B = phys::lsm_connection_constants(d_weight(bt), bgi, si, bgj, sj);
    double dvx = 0.0, dvy = 0.0, dvz = 0.0;
    if (damping_on) {
      dvx = v(i, 0) - v(j, 0);
      dvy = v(i, 1) - v(j, 1);
      dvz = v(i, 2) - v(j, 2);
    }
    const auto out = phys::lsm_spring_force<T>({T(K.x), T(K.y), T(K.z)}, {T(B.x), T(B.y), T(B.z)}, T(delx),
                                               T(dely), T(delz), T(r), T(d_r0(bt)), T(dvx), T(dvy), T(dvz));
    fsum.add(out.f.x, out.f.y, out.f.z);
    if (dt_on) {
      const double massj = rmass_flag ? double(rmass(j)) : double(mass(type(j)));
      const double t2 = phys::lsm_dt_squared(massi, massj, K);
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
  f(i, 0) += fsum.x.value();
  f(i, 1) += fsum.y.value();
  f(i, 2) += fsum.z.value();
  if (dt_on) d_dt2(i) = dt2;
}

/* ======================================================================
   cell model
====================================================================== */

/* ----------------------------------------------------------------------
   the host's cells and their connections (BondSPHLSMSpring::build_cells,
   build_connections) to the device, with per-atom rows into the
   per-connection force buffer
------------------------------------------------------------------------- */

template <class Dual, class Fill>
static void upload(Dual &k, typename Dual::t_dev &d, const char *name, std::size_t n, const Fill &fill)
{
  k = Dual(name, n > 0 ? n : 1);
  fill(k.view_host());
  k.modify_host();
  k.sync_device();
  d = k.view_device();
}

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::upload_cells()
{
  atomKK->sync(Host, X_MASK | TYPE_MASK | RMASS_MASK | IARRAY_MASK | IVECTOR_MASK);
  build_cells();
  build_connections();
  const auto &h = *hs;
  const int ncell_atoms = atom->nlocal + atom->nghost;

  upload(k_conn_ends, d_conn_ends, "sphlsm/spring:conn_ends", nconn, [&](auto a) {
    for (int m = 0; m < nconn; m++) a(m, 0) = h.conn_ends[2 * m], a(m, 1) = h.conn_ends[2 * m + 1];
  });
  upload(k_conn_ref, d_conn_ref, "sphlsm/spring:conn_ref", nconn, [&](auto a) {
    for (int m = 0; m < nconn; m++)
      for (int s = 0; s < 4; s++) a(m, s) = h.conn_ref[4 * m + s];
  });
  const auto flat_int = [&](auto &k, auto &d, const char *name, const std::vector<int> &src) {
    upload(k, d, name, src.size(), [&](auto a) {
      for (std::size_t q = 0; q < src.size(); q++) a(q) = src[q];
    });
  };
  const auto flat_double = [&](auto &k, auto &d, const char *name, const std::vector<double> &src) {
    upload(k, d, name, src.size(), [&](auto a) {
      for (std::size_t q = 0; q < src.size(); q++) a(q) = src[q];
    });
  };
  flat_int(k_conn_axial, d_conn_axial, "sphlsm/spring:conn_axial", h.conn_axial);
  flat_int(k_cell_conn, d_cell_conn, "sphlsm/spring:cell_conn", h.cell_conn);
  std::vector<int> owner(ncell);
  for (int n = 0; n < ncell; n++) owner[n] = cell_corner[n][0];
  flat_int(k_cell_owner, d_cell_owner, "sphlsm/spring:cell_owner", owner);
  flat_double(k_conn_r0, d_conn_r0, "sphlsm/spring:conn_r0", h.conn_r0);
  flat_double(k_conn_k, d_conn_k, "sphlsm/spring:conn_k", h.conn_k);
  flat_double(k_conn_b, d_conn_b, "sphlsm/spring:conn_b", h.conn_b);
  flat_double(k_cell_L, d_cell_L, "sphlsm/spring:cell_L", h.cell_L);
  flat_double(k_cell_kvol, d_cell_kvol, "sphlsm/spring:cell_kvol", h.cell_kvol);
  upload(k_cell_mat, d_cell_mat, "sphlsm/spring:cell_mat", ncell, [&](auto a) {
    for (int n = 0; n < ncell; n++) a(n) = h.cell_mat[n];
  });

  // the atoms with connections (slots, in index order: the fluid around a body has none), and their rows,
  // by connection then end: a fixed summation order
  std::vector<int> count(ncell_atoms, 0), slot(ncell_atoms, -1), catoms;
  for (int m = 0; m < 2 * nconn; m++) count[h.conn_ends[m]]++;
  for (int i = 0; i < ncell_atoms; i++)
    if (count[i] > 0) slot[i] = catoms.size(), catoms.push_back(i);
  ncatoms = catoms.size();
  std::vector<int> row(ncatoms + 1, 0), fill(ncatoms, 0), entry(2 * (std::size_t) nconn);
  for (int q = 0; q < ncatoms; q++) row[q + 1] = row[q] + count[catoms[q]];
  for (int m = 0; m < 2 * nconn; m++) {
    const int q = slot[h.conn_ends[m]];
    entry[row[q] + fill[q]++] = m;    // 2 (connection) + end
  }
  flat_int(k_catoms, d_catoms, "sphlsm/spring:catoms", catoms);
  flat_int(k_crow, d_crow, "sphlsm/spring:crow", row);
  flat_int(k_centry, d_centry, "sphlsm/spring:centry", entry);
  upload(k_conn_slot, d_conn_slot, "sphlsm/spring:conn_slot", nconn, [&](auto a) {
    for (int m = 0; m < nconn; m++) a(m, 0) = slot[h.conn_ends[2 * m]], a(m, 1) = slot[h.conn_ends[2 * m + 1]];
  });

  if ((int) d_conn_r.extent(0) < nconn) {
    d_conn_r = Kokkos::View<double *, DeviceType>("sphlsm/spring:conn_r", nconn);
    d_conne = Kokkos::View<double *, DeviceType>("sphlsm/spring:conne", nconn);
    d_connf = Kokkos::View<double *[3], DeviceType>("sphlsm/spring:connf", nconn);
    d_connv = Kokkos::View<double *[6], DeviceType>("sphlsm/spring:connv", nconn);
  }
  if ((int) d_cell_tension.extent(0) < ncell) {
    d_cell_tension = Kokkos::View<double *, DeviceType>("sphlsm/spring:cell_tension", ncell);
    d_cell_e = Kokkos::View<double *, DeviceType>("sphlsm/spring:cell_e", ncell);
  }
  cell_upload_stamp = neighbor->ncalls;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void BondSPHLSMSpringKokkos<DeviceType>::compute_cells_kk(EV_FLOAT &ev)
{
  if (cell_upload_stamp != neighbor->ncalls || cell_stamp != neighbor->ncalls) upload_cells();
  nc = cell_nc;
  // damage: the cells' masks are their owners' i_sphlsm_broken, read and written on the device
  ibroken = broken_index();
  if (ibroken >= 0) {
    atomKK->sync(execution_space, IVECTOR_MASK);
    d_ivector = atomKK->k_ivector.template view<DeviceType>();
  }
  volume_on = any_volume;
  lengths_on = any_volume || ibroken >= 0;

  if (precision == PREC_FLOAT) launch_cells<PREC_FLOAT>(ev);
  else if (precision == PREC_KAHAN) launch_cells<PREC_KAHAN>(ev);
  else launch_cells<PREC_DOUBLE>(ev);
  // the cells' time-step terms depend on their materials and masses only: fixed for a cell list
  if (dt_flag) dt2_min = MIN(dt2_min, cell_dt2);
  if (ibroken >= 0) atomKK->modified(execution_space, IVECTOR_MASK);
}

/* ----------------------------------------------------------------------
   the time-step limit of the last compute(), reduced when asked for: the
   sub-steps of fix sphlsm/integrate compute the lattice forces hundreds of
   times between two requests, and a reduction waits for its kernel
------------------------------------------------------------------------- */

template <class DeviceType> double BondSPHLSMSpringKokkos<DeviceType>::dt_squared_min()
{
  if (ndt2_paper > 0) dt2_min = MIN(dt2_min, min_of(d_dt2, ndt2_paper));
  ndt2_paper = 0;
  return dt2_min;
}

template <class DeviceType> double BondSPHLSMSpringKokkos<DeviceType>::min_of(Kokkos::View<double *, DeviceType> a, int n)
{
  double m = BIG;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int i, double &v) { v = a(i) < v ? a(i) : v; },
      Kokkos::Min<double>(m));
  return m;
}

template <class DeviceType>
template <int PREC>
void BondSPHLSMSpringKokkos<DeviceType>::launch_cells(EV_FLOAT &ev)
{
  EV_FLOAT evcell, evconn;    // a reduction sets its result: one each
  if (lengths_on) {
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMConnLength<PREC>>(0, nconn), *this);
    if (cell_dim == 3) launch_cell_volume<3, PREC>(evcell);
    else launch_cell_volume<2, PREC>(evcell);
  }
  if constexpr (block_sums) {
    // host threads: each block of connections adds its forces to its own per-atom sums, then one pass over
    // the atoms adds the blocks' sums in block order (no force buffer to write and gather back)
    nblock = typename DeviceType::execution_space().concurrency();
    auto &sums = fblock<PREC>();
    if ((bigint) sums.extent(0) < (bigint) nblock * ncatoms)
      sums = typename std::remove_reference<decltype(sums)>::type("sphlsm/spring:fblock", (bigint) nblock * ncatoms);
    if (evflag)
      Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMConnScatter<1, PREC>>(0, nblock), *this, evconn);
    else
      Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMConnScatter<0, PREC>>(0, nblock), *this);
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMBlockSum<PREC>>(0, ncatoms), *this);
  } else {
    if (evflag)
      Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, TagSPHLSMConnForce<1, PREC>>(0, nconn), *this, evconn);
    else
      Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMConnForce<0, PREC>>(0, nconn), *this);
  }
  if (eflag_global) ev.evdwl += evcell.evdwl + evconn.evdwl;
  if (vflag_global)
    for (int k = 0; k < 6; k++) ev.v[k] += evconn.v[k];

  if (evflag && (eflag_atom || vflag_atom))
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMCellGather<1, PREC>>(0, ncatoms), *this);
  else if (!block_sums)
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, TagSPHLSMCellGather<0, PREC>>(0, ncatoms), *this);
}

template <class DeviceType>
template <int DIM, int PREC>
void BondSPHLSMSpringKokkos<DeviceType>::launch_cell_volume(EV_FLOAT &evc)
{
  using Policy = Kokkos::RangePolicy<DeviceType, TagSPHLSMCellVolume<DIM, PREC>>;
  if (evflag) Kokkos::parallel_reduce(Policy(0, ncell), *this, evc);
  else Kokkos::parallel_for(Policy(0, ncell), *this);
}

/* ----------------------------------------------------------------------
   one connection's length, for the cells' volume and breaking test
------------------------------------------------------------------------- */

template <class DeviceType>
template <int PREC>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMConnLength<PREC>,
                                                                         const int &m) const
{
  typedef typename std::conditional<PREC == PREC_DOUBLE, double, float>::type T;
  const int i = d_conn_ends(m, 0), j = d_conn_ends(m, 1);
  const T dx = T(x(i, 0) - x(j, 0)), dy = T(x(i, 1) - x(j, 1)), dz = T(x(i, 2) - x(j, 2));
  d_conn_r(m) = double(Kokkos::sqrt(dx * dx + dy * dy + dz * dz));
}

/* ----------------------------------------------------------------------
   one cell: its breaks (the owner, corner 0, holds its mask: one cell per
   owner, no race) and its volumetric tension and energy
------------------------------------------------------------------------- */

template <class DeviceType>
template <int DIM, int PREC>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMCellVolume<DIM, PREC>,
                                                                         const int &n, EV_FLOAT &ev) const
{
  typedef typename std::conditional<PREC == PREC_DOUBLE, double, float>::type T;
  constexpr int NC = 1 << DIM, NP = NC * (NC - 1) / 2;
  const int *cc = &d_cell_conn(NP * n);
  const T L = T(d_cell_L(n));
  unsigned broken = 0u;
  if (ibroken >= 0) {
    const int owner = d_cell_owner(n);
    const unsigned old = unsigned(d_ivector(ibroken, owner));
    broken = phys::lsm_cell_breaks<T, DIM>(
        old, [&](int p) { return T(d_conn_r(cc[p])); }, L, T(d_cell_mat(n).failure));
    if (broken != old) d_ivector(ibroken, owner) = int(broken);    // irreversible: bits are only ever set
  }
  T tension = T(0), e = T(0);
  const double kvol = d_cell_kvol(n);    // 0 in a cell broken before this cell list
  if (volume_on && !broken && kvol != 0.0) {
    const T ext = phys::lsm_cell_axial_extension<T, DIM>([&](int p) { return T(d_conn_r(cc[p])); }, L);
    tension = phys::lsm_cell_volume_tension<T, DIM>(T(kvol), L, ext, e);
  }
  d_cell_tension(n) = double(tension);
  d_cell_e(n) = double(e);
  ev.evdwl += double(e);
}

/* ----------------------------------------------------------------------
   one connection's force to the buffer: its cells' intact shares (summed
   here when springs can break, else assembled once on the host) and
   their volumetric tensions; energy and virial reduced, and kept for the
   per-atom sums (a cell's volumetric energy spread over its axial edges
   reaches each corner as 1/2^DIM of it)
------------------------------------------------------------------------- */

template <class DeviceType>
template <int PREC>
KOKKOS_FORCEINLINE_FUNCTION typename BondSPHLSMSpringKokkos<DeviceType>::template ConnOut<PREC>
BondSPHLSMSpringKokkos<DeviceType>::conn_force(const int m) const
{
  typedef CellReal<PREC> T;
  ConnOut<PREC> c;
  const int i = d_conn_ends(m, 0), j = d_conn_ends(m, 1);
  const bool axial = d_conn_axial(m);
  double k = d_conn_k(m), b = d_conn_b(m);
  if (ibroken >= 0) {
    const auto cc = phys::lsm_connection_constants(
        axial, [&](int s) { return d_conn_ref(m, s); }, [&](int n) -> const phys::CellMaterial & { return d_cell_mat(n); },
        [&](int n) { return unsigned(d_ivector(ibroken, d_cell_owner(n))); });
    k = cc.k;
    b = cc.b;
  }
  const T dx = c.dx = T(x(i, 0) - x(j, 0)), dy = c.dy = T(x(i, 1) - x(j, 1)), dz = c.dz = T(x(i, 2) - x(j, 2));
  const T r = lengths_on ? T(d_conn_r(m)) : T(Kokkos::sqrt(dx * dx + dy * dy + dz * dz));
  T tension = T(0);
  c.evol = 0.0;    // read only where energies are tallied: the compiler drops it elsewhere
  if (volume_on && axial)
    for (int s = 0; s < 4 && d_conn_ref(m, s) >= 0; s++) {
      tension += T(d_cell_tension(d_conn_ref(m, s) >> 5));
      c.evol += d_cell_e(d_conn_ref(m, s) >> 5);
    }
  T dvx = T(0), dvy = T(0), dvz = T(0);
  if (damping_on) {
    dvx = T(v(i, 0) - v(j, 0));
    dvy = T(v(i, 1) - v(j, 1));
    dvz = T(v(i, 2) - v(j, 2));
  }
  c.s = {{T(0), T(0), T(0)}, T(0)};
  if (k != 0.0 || b != 0.0)    // else every share broken
    c.s = phys::lsm_connection_force<T>(T(k), T(b), tension, dx, dy, dz, r, T(d_conn_r0(m)), dvx, dvy, dvz);
  return c;
}

template <class DeviceType>
template <int PREC>
KOKKOS_FORCEINLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::conn_tally(const int m, const ConnOut<PREC> &c,
                                                                              EV_FLOAT &ev) const
{
  const auto &s = c.s;
  const double w[6] = {double(c.dx * s.f.x), double(c.dy * s.f.y), double(c.dz * s.f.z),
                       double(c.dx * s.f.y), double(c.dx * s.f.z), double(c.dy * s.f.z)};
  ev.evdwl += double(s.energy);
  for (int q = 0; q < 6; q++) ev.v[q] += w[q];
  // a cube has 12 axial edges, a square 4
  if (eflag_atom_on) d_conne(m) = double(s.energy) + c.evol / (nc == 8 ? 12.0 : 4.0);
  if (vflag_atom_on)
    for (int q = 0; q < 6; q++) d_connv(m, q) = w[q];
}

template <class DeviceType>
template <int EVFLAG, int PREC>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMConnForce<EVFLAG, PREC>,
                                                                         const int &m, EV_FLOAT &ev) const
{
  const auto c = conn_force<PREC>(m);
  d_connf(m, 0) = c.s.f.x;
  d_connf(m, 1) = c.s.f.y;
  d_connf(m, 2) = c.s.f.z;
  if (EVFLAG) conn_tally<PREC>(m, c, ev);    // not in the sub-steps: the virial's stores cost more than the force
}

/* ----------------------------------------------------------------------
   host threads: the connections of block blk (a contiguous share), their
   forces added to the block's own per-atom sums in connection order
------------------------------------------------------------------------- */

template <class DeviceType>
template <int EVFLAG, int PREC>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMConnScatter<EVFLAG, PREC>,
                                                                         const int &blk, EV_FLOAT &ev) const
{
  const int lo = int((bigint) nconn * blk / nblock), hi = int((bigint) nconn * (blk + 1) / nblock);
  const auto &sums = fblock<PREC>();
  const bigint base = (bigint) blk * ncatoms;
  for (int m = lo; m < hi; m++) {
    const auto c = conn_force<PREC>(m);
    sums(base + d_conn_slot(m, 0)).add(c.s.f.x, c.s.f.y, c.s.f.z);
    sums(base + d_conn_slot(m, 1)).add(-c.s.f.x, -c.s.f.y, -c.s.f.z);
    if (EVFLAG) conn_tally<PREC>(m, c, ev);
  }
}

/* ----------------------------------------------------------------------
   host threads: atom i's force, its blocks' sums in block order (each
   zeroed for the next compute)
------------------------------------------------------------------------- */

template <class DeviceType>
template <int PREC>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMBlockSum<PREC>, const int &q) const
{
  const auto &sums = fblock<PREC>();
  const int i = d_catoms(q);
  double fx = 0.0, fy = 0.0, fz = 0.0;
  for (int blk = 0; blk < nblock; blk++) {
    auto &s = sums((bigint) blk * ncatoms + q);
    fx += s.x.value();
    fy += s.y.value();
    fz += s.z.value();
    s = typename std::remove_reference<decltype(s)>::type();
  }
  f(i, 0) += fx;
  f(i, 1) += fy;
  f(i, 2) += fz;
}

/* ----------------------------------------------------------------------
   the connection forces of atom i, summed in a fixed order
------------------------------------------------------------------------- */

template <class DeviceType>
template <int EVFLAG, int PREC>
KOKKOS_INLINE_FUNCTION void BondSPHLSMSpringKokkos<DeviceType>::operator()(TagSPHLSMCellGather<EVFLAG, PREC>,
                                                                         const int &q) const
{
  typedef typename std::conditional<PREC == PREC_DOUBLE, double, float>::type T;
  phys::Sum3<T, PREC == PREC_KAHAN> fsum;
  const int i = d_catoms(q);
  for (int p = d_crow(q); p < d_crow(q + 1); p++) {
    const int e = d_centry(p), m = e >> 1;
    const T sign = (e & 1) ? T(-1) : T(1);
    if (!block_sums) fsum.add(sign * T(d_connf(m, 0)), sign * T(d_connf(m, 1)), sign * T(d_connf(m, 2)));
    if (EVFLAG) {
      if (eflag_atom_on) d_eatom(i) += 0.5 * d_conne(m);
      if (vflag_atom_on)
        for (int k = 0; k < 6; k++) d_vatom(i, k) += 0.5 * d_connv(m, k);
    }
  }
  if (block_sums) return;    // host threads: the blocks' sums (TagSPHLSMBlockSum) gave them
  f(i, 0) += fsum.x.value();
  f(i, 1) += fsum.y.value();
  f(i, 2) += fsum.z.value();
}

namespace LAMMPS_NS {
template class BondSPHLSMSpringKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class BondSPHLSMSpringKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS

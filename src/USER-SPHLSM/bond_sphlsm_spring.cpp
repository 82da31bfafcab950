/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Lattice spring model of SPH-LSM.  Two models per atom type, both with
   formulas in sphlsm_physics.h:
   - paper: the seed's Hookean connections with per-direction, locally
     corrected constants (9th SPHERIC workshop 2014, III-A/B), over the
     bond list;
   - cell: springs assembled per lattice cell plus a volumetric term per
     cell (doc/sphlsm_model.rst), over the cells owned by local atoms.
------------------------------------------------------------------------- */

#include "bond_sphlsm_spring.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"

#include "sphlsm_physics.h"
#include "sphlsm_restart.h"

#include <cmath>
#include <cstring>
#include <type_traits>

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;


static inline phys::Vec3<double> vec(const double *a)
{
  return {a[0], a[1], a[2]};
}

template <class T> static inline phys::Vec3<T> cast(const phys::Vec3<double> &a)
{
  return {T(a.x), T(a.y), T(a.z)};
}

// one force contribution: straight into f in double mode, else into the sums
template <class T, bool COMPENSATED>
static inline void add_force(double **f, phys::Sum3<T, COMPENSATED> *sum, int i, T fx, T fy, T fz)
{
  if constexpr (std::is_same_v<T, double> && !COMPENSATED) {
    f[i][0] += fx;
    f[i][1] += fy;
    f[i][2] += fz;
  } else
    sum[i].add(fx, fy, fz);
}

/* ---------------------------------------------------------------------- */

BondSPHLSMSpring::BondSPHLSMSpring(LAMMPS *_lmp) :
    Bond(_lmp), r0(nullptr), weight(nullptr), any_paper(0), any_cell(0), any_correction(0), any_volume(0), any_failure(0), damping(0),
    precision(PREC_DOUBLE), check_pending(1), cosine_sum(nullptr), nmax(0), dt_flag(0), dt2_min(BIG), ncell(0), maxcell(0),
    cell_dim(3), cell_nc(8), cell_corner(nullptr), cell_stamp(-1), nconn(0), cell_dt2(BIG)
{
  hs = new HostState;
  comm_forward = 3;
  comm_reverse = 3;
  writedata = 1;
  reinitflag = 0;
}

/* ---------------------------------------------------------------------- */

BondSPHLSMSpring::~BondSPHLSMSpring()
{
  if (copymode) return;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(r0);
    memory->destroy(weight);
  }
  memory->destroy(cosine_sum);
  memory->destroy(cell_corner);
  delete hs;
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (check_pending)
    check_materials(neighbor->nbondlist, [&](int n, int m) { return atom->type[neighbor->bondlist[n][m]]; });
  dt2_min = BIG;
  if (precision == PREC_FLOAT) {
    if (any_paper) compute_paper<float, false>();
    if (any_cell) compute_cells<float, false>();
    add_force_sums<float, false>(atom->nlocal + atom->nghost);
  } else if (precision == PREC_KAHAN) {
    if (any_paper) compute_paper<float, true>();
    if (any_cell) compute_cells<float, true>();
    add_force_sums<float, true>(atom->nlocal + atom->nghost);
  } else {
    if (any_paper) compute_paper<double, false>();
    if (any_cell) compute_cells<double, false>();
  }
}

/* ----------------------------------------------------------------------
   per-atom force sums of the float modes, zeroed; double sums go to f
------------------------------------------------------------------------- */

template <class T, bool COMPENSATED> phys::Sum3<T, COMPENSATED> *BondSPHLSMSpring::force_sums(int nall)
{
  if constexpr (std::is_same_v<T, double>) {
    return nullptr;
  } else {
    auto &v = sum_vector<COMPENSATED>();
    if ((int) v.size() < nall) v.resize(nall);
    return v.data();
  }
}

template <class T, bool COMPENSATED> void BondSPHLSMSpring::add_force_sums(int nall)
{
  auto &v = sum_vector<COMPENSATED>();
  double **f = atom->f;
  for (int i = 0; i < nall && i < (int) v.size(); i++) {
    f[i][0] += v[i].x.value();
    f[i][1] += v[i].y.value();
    f[i][2] += v[i].z.value();
    v[i] = phys::Sum3<float, COMPENSATED>();
  }
}

/* ----------------------------------------------------------------------
   paper model over the bond list: cosine sums (Eqs. 8-10), then Eq. 5
------------------------------------------------------------------------- */

template <class T, bool COMPENSATED> void BondSPHLSMSpring::compute_paper()
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const int *type = atom->type;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_bond = force->newton_bond;
  const LSMMaterial *mat = hs->material.data();

  // pass 1: direction-cosine sums, complete on ghosts after comm

  if (any_correction) {
    if (atom->nmax > nmax) grow_cosine_sum(atom->nmax);
    for (int i = 0; i < nall; i++) cosine_sum[i][0] = cosine_sum[i][1] = cosine_sum[i][2] = 0.0;
    for (int n = 0; n < nbondlist; n++) {
      const int i1 = bondlist[n][0], i2 = bondlist[n][1];
      if (mat[type[i1]].model != LSM_PAPER) continue;
      const double delx = x[i1][0] - x[i2][0];
      const double dely = x[i1][1] - x[i2][1];
      const double delz = x[i1][2] - x[i2][2];
      const auto c = phys::lsm_abs_cosines(delx, dely, delz, sqrt(delx * delx + dely * dely + delz * delz));
      for (const int i : {i1, i2}) {
        cosine_sum[i][0] += c.x;
        cosine_sum[i][1] += c.y;
        cosine_sum[i][2] += c.z;
      }
    }
    if (newton_bond) comm->reverse_comm(this);
    comm->forward_comm(this);
  }

  // pass 2: forces of Eq. 5, evaluated and summed in T

  auto *sum = force_sums<T, COMPENSATED>(nall);
  const phys::Vec3<double> one = {1.0, 1.0, 1.0};
  double dt2 = BIG;
  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], btype = bondlist[n][2];
    const LSMMaterial &m1 = mat[type[i1]], &m2 = mat[type[i2]];
    if (m1.model != LSM_PAPER) continue;
    const double delx = x[i1][0] - x[i2][0];
    const double dely = x[i1][1] - x[i2][1];
    const double delz = x[i1][2] - x[i2][2];
    const double r = sqrt(delx * delx + dely * dely + delz * delz);

    const auto s1 = m1.correction ? vec(cosine_sum[i1]) : one;
    const auto s2 = m2.correction ? vec(cosine_sum[i2]) : one;
    const auto K = phys::lsm_connection_constants(weight[btype], vec(m1.kg), s1, vec(m2.kg), s2);
    const auto B = phys::lsm_connection_constants(weight[btype], vec(m1.bg), s1, vec(m2.bg), s2);
    double dvx = 0.0, dvy = 0.0, dvz = 0.0;
    if (damping) {
      dvx = v[i1][0] - v[i2][0];
      dvy = v[i1][1] - v[i2][1];
      dvz = v[i1][2] - v[i2][2];
    }
    const auto out = phys::lsm_spring_force<T>(cast<T>(K), cast<T>(B), T(delx), T(dely), T(delz), T(r),
                                               T(r0[btype]), T(dvx), T(dvy), T(dvz));

    if (newton_bond || i1 < nlocal) add_force(f, sum, i1, out.f.x, out.f.y, out.f.z);
    if (newton_bond || i2 < nlocal) add_force(f, sum, i2, -out.f.x, -out.f.y, -out.f.z);
    if (evflag) ev_tally_xyz(i1, i2, nlocal, newton_bond, out.energy, out.f.x, out.f.y, out.f.z, delx, dely, delz);
    if (dt_flag) {
      const double ma = rmass ? rmass[i1] : mass[type[i1]];
      const double mb = rmass ? rmass[i2] : mass[type[i2]];
      dt2 = MIN(dt2, phys::lsm_dt_squared(ma, mb, K));
    }
  }
  dt2_min = MIN(dt2_min, dt2);
}

/* ----------------------------------------------------------------------
   cell model: the cells owned by local atoms, corners mapped to local or
   ghost indices once per neighbor list build
------------------------------------------------------------------------- */

void BondSPHLSMSpring::build_cells()
{
  int icol, flag, ncols;
  icol = atom->find_custom(CELL_PROPERTY, flag, ncols);
  cell_dim = domain->dimension;
  cell_nc = 1 << cell_dim;
  if (icol < 0 || flag != 0 || ncols != cell_nc - 1)
    error->all(FLERR, "Bond style sphlsm/spring model cell needs the per-atom array i2_{} with {} columns (fix property/atom)",
               CELL_PROPERTY, cell_nc - 1);
  int **cells = atom->iarray[icol];
  const int nlocal = atom->nlocal;
  const int *type = atom->type;

  ncell = 0;
  for (int i = 0; i < nlocal; i++)
    if (cells[i][0] > 0 && hs->material[type[i]].model == LSM_CELL) ncell++;
  if (ncell > maxcell) {
    maxcell = ncell;
    memory->destroy(cell_corner);
    memory->create(cell_corner, maxcell, 8, "bond:cell_corner");
  }
  const int *masks = broken_masks();
  int missing = 0;
  tagint missing_tag = 0;
  int n = 0;
  for (int i = 0; i < nlocal; i++) {
    if (cells[i][0] <= 0 || hs->material[type[i]].model != LSM_CELL) continue;
    cell_corner[n][0] = i;
    for (int c = 1; c < cell_nc; c++) {
      const int j = atom->map(cells[i][c - 1]);
      if (j < 0) {
        // a corner torn off (every spring of the cell to it broken) may be anywhere: it stands in as corner 0
        if (!masks || !phys::lsm_cell_corner_torn(unsigned(masks[i]), c, cell_nc)) {
          missing = 1;
          missing_tag = cells[i][c - 1];
        }
        cell_corner[n][c] = i;
      } else
        cell_corner[n][c] = domain->closest_image(i, j);
    }
    n++;
  }
  int anymissing;
  MPI_Allreduce(&missing, &anymissing, 1, MPI_INT, MPI_MAX, world);
  if (anymissing) {
    if (missing)
      error->one(FLERR, "Bond style sphlsm/spring: cell corner atom {} is not on this rank or its ghosts: "
                 "the ghost cutoff must exceed one lattice spacing (comm_modify cutoff)", missing_tag);
    error->all(FLERR, "Bond style sphlsm/spring: cell corners missing");
  }
  cell_stamp = neighbor->ncalls;
}

/* ----------------------------------------------------------------------
   the atoms' masks of broken springs (i_sphlsm_broken), none without damage;
   looked up each time: the atoms' arrays move when they grow
------------------------------------------------------------------------- */

int BondSPHLSMSpring::broken_index()
{
  if (!any_failure) return -1;
  int flag, ncols;
  const int ib = atom->find_custom(BROKEN_PROPERTY, flag, ncols);
  if (ib < 0 || flag != 0 || ncols != 0)
    error->all(FLERR, "Bond style sphlsm/spring: a material with a failure strain needs the per-atom vector i_{} "
               "(fix sphlsm/solid makes it; declare it with fix property/atom to read it from a data file)",
               BROKEN_PROPERTY);
  return ib;
}

int *BondSPHLSMSpring::broken_masks()
{
  const int ib = broken_index();
  return ib < 0 ? nullptr : atom->ivector[ib];
}

/* ----------------------------------------------------------------------
   plain form of the cell model: every spring of the local cells becomes
   one connection, found by its lower end's chain, with the cells (cell,
   corner pair) that hold it; the cells' materials are mixed once.  A
   connection whose cells sit on two ranks has an entry on each, with the
   shares of that rank's cells: the sum is the same.
------------------------------------------------------------------------- */

void BondSPHLSMSpring::build_connections()
{
  const int nall = atom->nlocal + atom->nghost;
  const int *type = atom->type;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int nc = cell_nc, np = nc * (nc - 1) / 2;
  auto &h = *hs;
  if (ncell >= (1 << 26))    // conn_ref packs a cell and a corner pair in an int
    error->one(FLERR, "Bond style sphlsm/spring: {} cells on one rank, at most 2^26: use more MPI ranks", ncell);
  h.conn_head.assign(nall, -1);
  h.conn_next.clear();
  h.conn_ends.clear();
  h.conn_axial.clear();
  h.conn_ref.clear();
  h.conn_r0.clear();
  h.cell_conn.assign((size_t) np * ncell, -1);
  h.cell_mat.assign(ncell, phys::CellMaterial());
  h.cell_L.resize(ncell);
  cell_dt2 = BIG;
  nconn = 0;
  for (int n = 0; n < ncell; n++) {
    const int *corner = cell_corner[n];
    phys::CellMaterial &cm = h.cell_mat[n];
    for (int c = 0; c < nc; c++) {
      const int i = corner[c];
      cm.add_corner(hs->material[type[i]], rmass ? rmass[i] : mass[type[i]], nc);
    }
    const double L = h.cell_L[n] = hs->material[type[corner[0]]].L;
    cell_dt2 = MIN(cell_dt2, cm.dt_squared(L, cell_dim));
    for (int a = 0, p = 0; a < nc; a++)
      for (int b = a + 1; b < nc; b++, p++) {
        const int kind = phys::lsm_cell_pair_kind(a, b);
        if (kind > 2) continue;
        const int lo = MIN(corner[a], corner[b]), hi = MAX(corner[a], corner[b]);
        const double r0 = kind == 1 ? L : M_SQRT2 * L;
        int m = h.conn_head[lo];
        while (m >= 0 && !(h.conn_ends[2 * m + 1] == hi && h.conn_r0[m] == r0)) m = h.conn_next[m];
        if (m < 0) {
          m = nconn++;
          h.conn_next.push_back(h.conn_head[lo]);
          h.conn_head[lo] = m;
          h.conn_ends.insert(h.conn_ends.end(), {lo, hi});
          h.conn_axial.push_back(kind == 1);
          h.conn_r0.push_back(r0);
          h.conn_ref.insert(h.conn_ref.end(), {-1, -1, -1, -1});
        }
        // the same two atoms are one spring of at most 4 cells (2^(dim-1) around an axial edge)
        int *ref = &h.conn_ref[4 * m];
        int slot = 0;
        while (slot < 4 && ref[slot] >= 0) slot++;
        if (slot == 4)
          error->one(FLERR, "Bond style sphlsm/spring: a connection in more than 4 cells (overlapping lattices?)");
        ref[slot] = n << 5 | p;
        h.cell_conn[(size_t) np * n + p] = m;
      }
  }
  h.conn_k.resize(nconn);
  h.conn_b.resize(nconn);
  h.conn_break.resize(nconn);
  h.conn_r.resize(nconn);
  h.cell_kvol.resize(ncell);
  h.cell_tension.assign(ncell, 0.0);
  assemble_connections(broken_masks());
}

/* ----------------------------------------------------------------------
   the connections' constants from their cells' intact shares, and the
   cells' volumetric moduli (none in a cell with a broken spring)
------------------------------------------------------------------------- */

void BondSPHLSMSpring::assemble_connections(const int *masks)
{
  auto &h = *hs;
  const auto mat = [&](int n) -> const phys::CellMaterial & { return h.cell_mat[n]; };
  const auto mask = [&](int n) { return masks ? unsigned(masks[cell_corner[n][0]]) : 0u; };
  for (int n = 0; n < ncell; n++) h.cell_kvol[n] = mask(n) ? 0.0 : h.cell_mat[n].k.k_vol;
  for (int m = 0; m < nconn; m++) {
    const auto c = phys::lsm_connection_constants(
        h.conn_axial[m], [&](int s) { return h.conn_ref[4 * m + s]; }, mat, mask);
    h.conn_k[m] = c.k;
    h.conn_b[m] = c.b;
    // a little short of the cells' own test (lsm_cell_breaks, in T), which decides
    h.conn_break[m] = c.failure > 0.0 ? h.conn_r0[m] * (1.0 + c.failure) * (1.0 - 1.0e-6) : 0.0;
  }
}

/* ---------------------------------------------------------------------- */

template <class T, bool COMPENSATED> void BondSPHLSMSpring::compute_cells()
{
  if (cell_stamp != neighbor->ncalls) {
    build_cells();
    build_connections();
  }
  // the volumetric term costs nothing where no material has one (nu = 1/4)
  if (cell_dim == 3) {
    if (any_volume) compute_connections<T, COMPENSATED, 3, true>();
    else compute_connections<T, COMPENSATED, 3, false>();
  } else {
    if (any_volume) compute_connections<T, COMPENSATED, 2, true>();
    else compute_connections<T, COMPENSATED, 2, false>();
  }
  if (dt_flag) dt2_min = MIN(dt2_min, cell_dt2);
}

/* ----------------------------------------------------------------------
   lengths (for the volume and the breaking test), the cells' breaks and
   tensions, then each connection's force once
------------------------------------------------------------------------- */

template <class T, bool COMPENSATED, int DIM, bool VOL> void BondSPHLSMSpring::compute_connections()
{
  constexpr int NC = 1 << DIM, NP = NC * (NC - 1) / 2;
  auto &h = *hs;
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const int *ends = h.conn_ends.data();
  const double *r0 = h.conn_r0.data();
  double *len = h.conn_r.data();
  auto *sum = force_sums<T, COMPENSATED>(atom->nlocal + atom->nghost);
  const bool lengths_first = VOL || any_failure;

  if (lengths_first) {
    bool maybe = false;
    for (int m = 0; m < nconn; m++) {
      const int i = ends[2 * m], j = ends[2 * m + 1];
      const T dx = T(x[i][0] - x[j][0]), dy = T(x[i][1] - x[j][1]), dz = T(x[i][2] - x[j][2]);
      const T r = std::sqrt(dx * dx + dy * dy + dz * dz);
      len[m] = double(r);
      if (h.conn_break[m] > 0.0 && double(r) > h.conn_break[m]) maybe = true;
    }
    int *masks = maybe ? broken_masks() : nullptr;
    if (masks) {
      bool changed = false;
      for (int n = 0; n < ncell; n++) {
        const int *cc = &h.cell_conn[(size_t) NP * n];
        const unsigned old = unsigned(masks[cell_corner[n][0]]);
        const unsigned now = phys::lsm_cell_breaks<T, DIM>(
            old, [&](int p) { return T(len[cc[p]]); }, T(h.cell_L[n]), T(h.cell_mat[n].failure));
        if (now != old) {
          masks[cell_corner[n][0]] = int(now);    // irreversible: bits are only ever set
          changed = true;
        }
      }
      if (changed) assemble_connections(masks);
    }
  }

  if (VOL) {
    for (int n = 0; n < ncell; n++) {
      T tension = T(0), e = T(0);
      if (h.cell_kvol[n] != 0.0) {
        const int *cc = &h.cell_conn[(size_t) NP * n];
        const T L = T(h.cell_L[n]);
        const T ext = phys::lsm_cell_axial_extension<T, DIM>([&](int p) { return T(len[cc[p]]); }, L);
        tension = phys::lsm_cell_volume_tension<T, DIM>(T(h.cell_kvol[n]), L, ext, e);
      }
      h.cell_tension[n] = double(tension);
      if (eflag_either && e != T(0)) {
        if (eflag_global) energy += e;
        if (eflag_atom)
          for (int c = 0; c < NC; c++) eatom[cell_corner[n][c]] += e / NC;
      }
    }
  }

  const double *kk = h.conn_k.data(), *bb = h.conn_b.data();
  const int *ref = h.conn_ref.data(), *axial = h.conn_axial.data();
  const double *tension_of = h.cell_tension.data();
  const bool damped = damping;
  for (int m = 0; m < nconn; m++) {
    if (kk[m] == 0.0 && bb[m] == 0.0) continue;    // every share broken
    const int i = ends[2 * m], j = ends[2 * m + 1];
    const T dx = T(x[i][0] - x[j][0]), dy = T(x[i][1] - x[j][1]), dz = T(x[i][2] - x[j][2]);
    const T r = lengths_first ? T(len[m]) : std::sqrt(dx * dx + dy * dy + dz * dz);
    T tension = T(0);
    if (VOL && axial[m])
      for (int slot = 0; slot < 4 && ref[4 * m + slot] >= 0; slot++) tension += T(tension_of[ref[4 * m + slot] >> 5]);
    T dvx = T(0), dvy = T(0), dvz = T(0);
    if (damped) {
      dvx = T(v[i][0] - v[j][0]);
      dvy = T(v[i][1] - v[j][1]);
      dvz = T(v[i][2] - v[j][2]);
    }
    const auto s = phys::lsm_connection_force<T>(T(kk[m]), T(bb[m]), tension, dx, dy, dz, r, T(r0[m]), dvx, dvy, dvz);
    add_force(f, sum, i, s.f.x, s.f.y, s.f.z);
    add_force(f, sum, j, -s.f.x, -s.f.y, -s.f.z);
    if (evflag) {
      // the connection's entry on this rank is its local cells' share: count it whatever its ends are
      if (eflag_global) energy += s.energy;
      if (eflag_atom) {
        eatom[i] += 0.5 * s.energy;
        eatom[j] += 0.5 * s.energy;
      }
      if (vflag_either) {
        const double w[6] = {dx * s.f.x, dy * s.f.y, dz * s.f.z, dx * s.f.y, dx * s.f.z, dy * s.f.z};
        for (int q = 0; q < 6; q++) {
          if (vflag_global) virial[q] += w[q];
          if (vflag_atom) {
            vatom[i][q] += 0.5 * w[q];
            vatom[j][q] += 0.5 * w[q];
          }
        }
      }
    }
  }
}

/* ----------------------------------------------------------------------
   every connection must join two atoms of types with the same model
------------------------------------------------------------------------- */

void BondSPHLSMSpring::report_bad_material(int missing, int mixed)
{
  int bad[2] = {missing, mixed}, anybad[2];
  MPI_Allreduce(bad, anybad, 2, MPI_INT, MPI_MAX, world);
  if (anybad[0] && modify->get_fix_by_style("^sphlsm/solid").empty())
    error->all(FLERR, "Bond style sphlsm/spring requires a fix sphlsm/solid that defines the materials");
  if (anybad[0])
    error->all(FLERR,
               "Bond style sphlsm/spring: atom type {} is in a lattice connection but has no "
               "material; add 'material {} E ... nu ... rho ...' to a fix sphlsm/solid",
               anybad[0], anybad[0]);
  if (anybad[1])
    error->all(FLERR, "Bond style sphlsm/spring: a connection of atom type {} joins two elastic models (paper and cell): one body, one model", anybad[1]);
  check_pending = 0;
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "precision") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "bond_style sphlsm/spring precision", error);
      if (strcmp(arg[iarg + 1], "double") == 0) precision = PREC_DOUBLE;
      else if (strcmp(arg[iarg + 1], "float") == 0) precision = PREC_FLOAT;
      else if (strcmp(arg[iarg + 1], "kahan") == 0) precision = PREC_KAHAN;
      else error->all(FLERR, iarg + 1, "Bond_style sphlsm/spring precision must be double, float or kahan, got {}", arg[iarg + 1]);
      iarg += 2;
    } else
      error->all(FLERR, iarg, "Unknown bond_style sphlsm/spring keyword {} (the elastic model is chosen in fix sphlsm/solid)", arg[iarg]);
  }
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::write_restart_settings(FILE *fp)
{
  write_restart_header(fp, RESTART_VERSION);
  write_field(fp, precision);
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::read_restart_settings(FILE *fp)
{
  read_restart_header(lmp, fp, RESTART_VERSION, "Bond style sphlsm/spring");
  read_field(lmp, fp, precision);
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::allocate()
{
  allocated = 1;
  const int np1 = atom->nbondtypes + 1;
  memory->create(r0, np1, "bond:r0");
  memory->create(weight, np1, "bond:weight");
  memory->create(setflag, np1, "bond:setflag");
  for (int i = 1; i < np1; i++) setflag[i] = 0;
}

/* ----------------------------------------------------------------------
   bond_coeff T r0 [weight]
------------------------------------------------------------------------- */

void BondSPHLSMSpring::coeff(int narg, char **arg)
{
  if (narg < 2 || narg > 3)
    error->all(FLERR, "Bond_coeff for sphlsm/spring needs: type r0 [weight], got {} values", narg);
  if (!allocated) allocate();

  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  const double r0_one = utils::numeric(FLERR, arg[1], false, lmp);
  const double w_one = (narg == 3) ? utils::numeric(FLERR, arg[2], false, lmp) : 1.0;
  if (r0_one <= 0.0)
    error->all(FLERR, 1, "Bond_coeff sphlsm/spring rest length r0 must be > 0, got {}", r0_one);
  if (w_one < 0.0)
    error->all(FLERR, 2, "Bond_coeff sphlsm/spring weight must be >= 0, got {}", w_one);

  for (int i = ilo; i <= ihi; i++) {
    r0[i] = r0_one;
    weight[i] = w_one;
    setflag[i] = 1;
  }
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::init_style()
{
  check_pending = 1;
  cell_stamp = -1;
  static const char *const precisions[] = {"double", "float", "kahan"};
  if (comm->me == 0) utils::logmesg(lmp, "SPH-LSM: bond_style sphlsm/spring precision {}\n", precisions[precision]);
}

/* ----------------------------------------------------------------------
   the elastic model and constants of one atom type
------------------------------------------------------------------------- */

void BondSPHLSMSpring::set_material(int itype, const LSMMaterial &m)
{
  if ((int) hs->material.size() < atom->ntypes + 1) hs->material.resize(atom->ntypes + 1, LSMMaterial{});
  hs->material[itype] = m;
  any_paper = any_cell = any_correction = damping = any_volume = any_failure = 0;
  for (const auto &mt : hs->material) {
    if (mt.model == LSM_CELL && mt.failure > 0.0) any_failure = 1;
    if (mt.model == LSM_CELL && mt.cell_k[2] != 0.0) any_volume = 1;
    if (mt.model == LSM_PAPER) any_paper = 1;
    if (mt.model == LSM_PAPER && mt.correction) any_correction = 1;
    if (mt.model == LSM_CELL) any_cell = 1;
    for (int d = 0; d < 3; d++)
      if (mt.bg[d] != 0.0) damping = 1;
    if (mt.cell_b[0] != 0.0 || mt.cell_b[1] != 0.0) damping = 1;
  }
  partial_flag = any_failure;    // torn connections are turned off (type 0): LAMMPS must list only the others
  if (any_cell && !force->newton)
    error->all(FLERR, "Bond style sphlsm/spring model cell needs 'newton on' (or newton_bond on): cells on other ranks add forces to ghost corners");
  check_pending = 1;
}

/* ----------------------------------------------------------------------
   true if two atom types have the same elastic constants (fix sphlsm/interface)
------------------------------------------------------------------------- */

bool BondSPHLSMSpring::same_material(int t1, int t2) const
{
  const int n = hs->material.size();
  if (t1 >= n || t2 >= n) return t1 >= n && t2 >= n;
  return std::memcmp(&hs->material[t1], &hs->material[t2], sizeof(LSMMaterial)) == 0;
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::grow_cosine_sum(int n)
{
  nmax = n;
  memory->destroy(cosine_sum);
  memory->create(cosine_sum, nmax, 3, "bond:cosine_sum");
}

/* ---------------------------------------------------------------------- */

double BondSPHLSMSpring::equilibrium_distance(int i)
{
  return r0[i];
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::write_restart(FILE *fp)
{
  write_restart_settings(fp);    // the settings (precision) travel too, as a pair style's do
  fwrite(&r0[1], sizeof(double), atom->nbondtypes, fp);
  fwrite(&weight[1], sizeof(double), atom->nbondtypes, fp);
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  if (comm->me == 0) {
    utils::sfread(FLERR, &r0[1], sizeof(double), atom->nbondtypes, fp, nullptr, error);
    utils::sfread(FLERR, &weight[1], sizeof(double), atom->nbondtypes, fp, nullptr, error);
  }
  MPI_Bcast(&r0[1], atom->nbondtypes, MPI_DOUBLE, 0, world);
  MPI_Bcast(&weight[1], atom->nbondtypes, MPI_DOUBLE, 0, world);
  for (int i = 1; i <= atom->nbondtypes; i++) setflag[i] = 1;
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++) fprintf(fp, "%d %.15g %.15g\n", i, r0[i], weight[i]);
}

/* ----------------------------------------------------------------------
   paper model: energy and the force component along the connection, from
   the cosine sums of the last compute(), no damping; cell model: 0 (its
   connections have no force of their own)
------------------------------------------------------------------------- */

double BondSPHLSMSpring::single(int btype, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  const int ti = atom->type[i], tj = atom->type[j];
  if (ti >= (int) hs->material.size() || tj >= (int) hs->material.size()) return 0.0;
  const LSMMaterial &mi = hs->material[ti], &mj = hs->material[tj];
  if (mi.model != LSM_PAPER || mj.model != LSM_PAPER) return 0.0;
  double **x = atom->x;
  const double delx = x[i][0] - x[j][0], dely = x[i][1] - x[j][1], delz = x[i][2] - x[j][2];
  const double r = sqrt(rsq);
  const phys::Vec3<double> one = {1.0, 1.0, 1.0};
  const bool have_s = cosine_sum && i < nmax && j < nmax;
  const auto s1 = (have_s && mi.correction) ? vec(cosine_sum[i]) : one;
  const auto s2 = (have_s && mj.correction) ? vec(cosine_sum[j]) : one;
  const auto K = phys::lsm_connection_constants(weight[btype], vec(mi.kg), s1, vec(mj.kg), s2);
  const phys::Vec3<double> B = {0.0, 0.0, 0.0};
  const auto out = phys::lsm_spring_force(K, B, delx, dely, delz, r, r0[btype], 0.0, 0.0, 0.0);
  if (rsq > 0.0) fforce = (out.f.x * delx + out.f.y * dely + out.f.z * delz) / rsq;
  return out.energy;
}

/* ---------------------------------------------------------------------- */

void *BondSPHLSMSpring::extract(const char *str, int &dim)
{
  dim = -1;
  if (strcmp(str, LatticeModel::NAME) == 0) return static_cast<void *>(static_cast<LatticeModel *>(this));
  dim = 1;
  if (strcmp(str, "r0") == 0) return (void *) r0;
  if (strcmp(str, "weight") == 0) return (void *) weight;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

int BondSPHLSMSpring::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    buf[m++] = cosine_sum[j][0];
    buf[m++] = cosine_sum[j][1];
    buf[m++] = cosine_sum[j][2];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    cosine_sum[i][0] = buf[m++];
    cosine_sum[i][1] = buf[m++];
    cosine_sum[i][2] = buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

int BondSPHLSMSpring::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    buf[m++] = cosine_sum[i][0];
    buf[m++] = cosine_sum[i][1];
    buf[m++] = cosine_sum[i][2];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    cosine_sum[j][0] += buf[m++];
    cosine_sum[j][1] += buf[m++];
    cosine_sum[j][2] += buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

double BondSPHLSMSpring::memory_usage()
{
  double bytes = Bond::memory_usage();
  bytes += 3.0 * nmax * sizeof(double);
  bytes += 8.0 * maxcell * sizeof(int);
  const auto &h = *hs;
  bytes += (double) (h.conn_ends.capacity() + h.conn_axial.capacity() + h.conn_ref.capacity() +
                     h.cell_conn.capacity() + h.conn_head.capacity() + h.conn_next.capacity()) * sizeof(int);
  bytes += (double) (h.conn_r0.capacity() + h.conn_k.capacity() + h.conn_b.capacity() + h.conn_break.capacity() +
                     h.conn_r.capacity() + h.cell_L.capacity() + h.cell_kvol.capacity() +
                     h.cell_tension.capacity()) * sizeof(double);
  bytes += (double) h.cell_mat.capacity() * sizeof(phys::CellMaterial);
  return bytes;
}

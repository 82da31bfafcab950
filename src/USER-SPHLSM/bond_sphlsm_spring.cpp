/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Lattice spring model of the SPH-LSM paper (9th SPHERIC workshop, 2014),
   section III-A/B: Hookean connections with per-direction, locally
   corrected spring and damping constants.  Formulas: sphlsm_physics.h.
------------------------------------------------------------------------- */

#include "bond_sphlsm_spring.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"

#include "sphlsm_physics.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;

static constexpr double BIG = 1.0e300;

static inline phys::Vec3<double> vec(const double *a)
{
  return {a[0], a[1], a[2]};
}

/* ---------------------------------------------------------------------- */

BondSPHLSMSpring::BondSPHLSMSpring(LAMMPS *_lmp) :
    Bond(_lmp), r0(nullptr), weight(nullptr), correction(1), ntypes_mat(0), kglobal(nullptr),
    bglobal(nullptr), material_set(nullptr), damping(0), check_pending(1), cosine_sum(nullptr), nmax(0),
    dt_flag(0), dt2_min(BIG)
{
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
  memory->destroy(kglobal);
  memory->destroy(bglobal);
  memory->destroy(material_set);
  memory->destroy(cosine_sum);
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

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

  if (check_pending)
    check_materials(nbondlist, [&](int n, int m) { return type[bondlist[n][m]]; });

  // pass 1: direction-cosine sums of Eqs. 8-10, complete on ghosts after comm

  if (correction) {
    if (atom->nmax > nmax) grow_cosine_sum(atom->nmax);
    for (int i = 0; i < nall; i++) cosine_sum[i][0] = cosine_sum[i][1] = cosine_sum[i][2] = 0.0;
    for (int n = 0; n < nbondlist; n++) {
      const int i1 = bondlist[n][0], i2 = bondlist[n][1];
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

  // pass 2: forces of Eq. 5

  const phys::Vec3<double> one = {1.0, 1.0, 1.0};
  double dt2 = BIG;
  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], btype = bondlist[n][2];
    const int t1 = type[i1], t2 = type[i2];
    const double delx = x[i1][0] - x[i2][0];
    const double dely = x[i1][1] - x[i2][1];
    const double delz = x[i1][2] - x[i2][2];
    const double r = sqrt(delx * delx + dely * dely + delz * delz);

    const auto s1 = correction ? phys::Vec3<double>{cosine_sum[i1][0], cosine_sum[i1][1], cosine_sum[i1][2]} : one;
    const auto s2 = correction ? phys::Vec3<double>{cosine_sum[i2][0], cosine_sum[i2][1], cosine_sum[i2][2]} : one;
    const auto K = phys::lsm_connection_constants(weight[btype], vec(kglobal[t1]), s1, vec(kglobal[t2]), s2);
    const auto B = phys::lsm_connection_constants(weight[btype], vec(bglobal[t1]), s1, vec(bglobal[t2]), s2);
    double dvx = 0.0, dvy = 0.0, dvz = 0.0;
    if (damping) {
      dvx = v[i1][0] - v[i2][0];
      dvy = v[i1][1] - v[i2][1];
      dvz = v[i1][2] - v[i2][2];
    }
    const auto out = phys::lsm_spring_force(K, B, delx, dely, delz, r, r0[btype], dvx, dvy, dvz);

    if (newton_bond || i1 < nlocal) {
      f[i1][0] += out.f.x;
      f[i1][1] += out.f.y;
      f[i1][2] += out.f.z;
    }
    if (newton_bond || i2 < nlocal) {
      f[i2][0] -= out.f.x;
      f[i2][1] -= out.f.y;
      f[i2][2] -= out.f.z;
    }
    if (evflag) ev_tally_xyz(i1, i2, nlocal, newton_bond, out.energy, out.f.x, out.f.y, out.f.z, delx, dely, delz);
    if (dt_flag) {
      const double m1 = rmass ? rmass[i1] : mass[t1];
      const double m2 = rmass ? rmass[i2] : mass[t2];
      dt2 = MIN(dt2, phys::lsm_dt_squared(m1, m2, K));
    }
  }
  dt2_min = dt2;
}

/* ----------------------------------------------------------------------
   every connection must join two atoms whose types have a material
------------------------------------------------------------------------- */

void BondSPHLSMSpring::report_bad_material(int bad)
{
  int anybad;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
  if (anybad && modify->get_fix_by_style("^sphlsm/solid").empty())
    error->all(FLERR, "Bond style sphlsm/spring requires a fix sphlsm/solid that defines the materials");
  if (anybad)
    error->all(FLERR,
               "Bond style sphlsm/spring: atom type {} is in a lattice connection but has no "
               "material; add 'material {} E ... nu ... rho ...' to a fix sphlsm/solid",
               anybad, anybad);
  check_pending = 0;
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "correction") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "bond_style sphlsm/spring correction", error);
      correction = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else
      error->all(FLERR, iarg, "Unknown bond_style sphlsm/spring keyword {}", arg[iarg]);
  }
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
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::grow_material_tables()
{
  const int n = atom->ntypes;
  if (n <= ntypes_mat) return;
  memory->grow(kglobal, n + 1, 3, "bond:kglobal");
  memory->grow(bglobal, n + 1, 3, "bond:bglobal");
  memory->grow(material_set, n + 1, "bond:material_set");
  for (int t = ntypes_mat + 1; t <= n; t++) {
    kglobal[t][0] = kglobal[t][1] = kglobal[t][2] = 0.0;
    bglobal[t][0] = bglobal[t][1] = bglobal[t][2] = 0.0;
    material_set[t] = 0;
  }
  if (ntypes_mat == 0) material_set[0] = 0;
  ntypes_mat = n;
}

/* ----------------------------------------------------------------------
   global spring and damping constants per direction of one atom type
------------------------------------------------------------------------- */

void BondSPHLSMSpring::set_material(int itype, const double *kg, const double *bg)
{
  grow_material_tables();
  for (int d = 0; d < 3; d++) {
    kglobal[itype][d] = kg[d];
    bglobal[itype][d] = bg[d];
  }
  material_set[itype] = 1;
  damping = 0;
  for (int t = 1; t <= ntypes_mat; t++)
    if (bglobal[t][0] != 0.0 || bglobal[t][1] != 0.0 || bglobal[t][2] != 0.0) damping = 1;
  check_pending = 1;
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
  fwrite(&r0[1], sizeof(double), atom->nbondtypes, fp);
  fwrite(&weight[1], sizeof(double), atom->nbondtypes, fp);
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::read_restart(FILE *fp)
{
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

void BondSPHLSMSpring::write_restart_settings(FILE *fp)
{
  fwrite(&correction, sizeof(int), 1, fp);
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &correction, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&correction, 1, MPI_INT, 0, world);
}

/* ---------------------------------------------------------------------- */

void BondSPHLSMSpring::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++) fprintf(fp, "%d %.15g %.15g\n", i, r0[i], weight[i]);
}

/* ----------------------------------------------------------------------
   energy and the force component along the connection, from the cosine
   sums of the last compute(); no damping (no velocities here)
------------------------------------------------------------------------- */

double BondSPHLSMSpring::single(int btype, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  if (!material_set || atom->type[i] > ntypes_mat || atom->type[j] > ntypes_mat) return 0.0;
  double **x = atom->x;
  const double delx = x[i][0] - x[j][0], dely = x[i][1] - x[j][1], delz = x[i][2] - x[j][2];
  const double r = sqrt(rsq);
  const phys::Vec3<double> one = {1.0, 1.0, 1.0};
  const bool have_s = correction && cosine_sum && i < nmax && j < nmax;
  const auto s1 = have_s ? vec(cosine_sum[i]) : one;
  const auto s2 = have_s ? vec(cosine_sum[j]) : one;
  const auto K = phys::lsm_connection_constants(weight[btype], vec(kglobal[atom->type[i]]), s1,
                                                vec(kglobal[atom->type[j]]), s2);
  const phys::Vec3<double> B = {0.0, 0.0, 0.0};
  const auto out = phys::lsm_spring_force(K, B, delx, dely, delz, r, r0[btype], 0.0, 0.0, 0.0);
  if (rsq > 0.0) fforce = (out.f.x * delx + out.f.y * dely + out.f.z * delz) / rsq;
  return out.energy;
}

/* ---------------------------------------------------------------------- */

void *BondSPHLSMSpring::extract(const char *str, int &dim)
{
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
  return bytes;
}

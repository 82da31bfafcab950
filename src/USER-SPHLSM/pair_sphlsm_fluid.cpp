/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Weakly-compressible SPH fluid of SPH-LSM (seed section II, as in
   DualSPHysics): Wendland or cubic-spline kernel, Tait equation of state,
   laminar (Lo & Shao) or artificial (Monaghan) viscosity, continuity with
   optional delta-SPH diffusion, XSPH sums, and DualSPHysics' dynamic
   boundary particles.  Formulas: sphlsm_physics.h; the pair loop: sphlsm_row.h.
------------------------------------------------------------------------- */

#include "pair_sphlsm_fluid.h"

#include "sphlsm_dispatch.h"
#include "sphlsm_params.h"
#include "sphlsm_restart.h"
#include "sphlsm_row.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;

static const char cite_mdbc[] =
    "pair_style sphlsm/fluid boundary mdbc: doi:10.1007/s40571-021-00403-3\n\n"
    "@Article{English2022,\n"
    " author = {A. English and J. M. Dom{\\'\\i}nguez and R. Vacondio and A. J. C. Crespo and P. K. Stansby and "
    "S. J. Lind and L. Chiapponi and M. G{\\'o}mez-Gesteira},\n"
    " title = {Modified dynamic boundary conditions ({mDBC}) for general-purpose smoothed particle hydrodynamics "
    "({SPH}): application to tank sloshing, dam break and fish pass problems},\n"
    " journal = {Computational Particle Mechanics},\n"
    " year = 2022, volume = 9, pages = {1--15}\n}\n\n";

/* ---------------------------------------------------------------------- */

PairSPHLSMFluid::PairSPHLSMFluid(LAMMPS *lmp) :
    Pair(lmp), drho(nullptr), xsph(nullptr), viscmax(nullptr), soundspeed(nullptr), rho0(nullptr), c0(nullptr),
    gamma(nullptr), mass_scale(nullptr), fixed_mass(nullptr), ambient(nullptr), roles(nullptr),
    props(nullptr), irho(-1), full_list(nullptr), vhalf(nullptr), acc(nullptr), stage(nullptr), stage_f(nullptr),
    near(nullptr), nstage(0), nmax(0), packed(nullptr), packed_f(nullptr)
{
  params = {phys::KERNEL_WENDLAND, 3, phys::VISC_LAMINAR, phys::DIFF_NONE, 1, 0.0, 1.0e-6, 0.0, 0.0, 0.0, 0.0, 0.0,
            0, 0.0, 0.0, PREC_DOUBLE, {0.0, 0.0, 0.0}};
  extrapolate = 0;
  mdbc = 0;
  inormal = -1;
  mdbc_reach = 0.0;
  half_list = DEFAULT_HALF_LIST;
  nextra = 2;    // compute pair sphlsm/fluid: list entries and pairs in reach, last energy step (count_pairs)
  pvector = new double[nextra]{0.0, 0.0};
  gravity[0] = gravity[1] = gravity[2] = 0.0;
  comm_forward = 1;
  comm_reverse = 5;                 // drho, xsph, viscmax of ghosts (half list, newton_pair on)
  no_virial_fdotr_compute = 1;    // the virial from the pair terms (SPH-LSM particles' forces are not all pair forces)
  restartinfo = 1;
  single_enable = 0;
  one_coeff = 0;
}

/* ---------------------------------------------------------------------- */

PairSPHLSMFluid::~PairSPHLSMFluid()
{
  if (copymode) return;
  delete[] pvector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(rho0);
    memory->destroy(c0);
    memory->destroy(gamma);
    memory->destroy(mass_scale);
    memory->destroy(fixed_mass);
    memory->destroy(ambient);
    memory->destroy(roles);
    memory->destroy(props);
  }
  memory->destroy(drho);
  memory->destroy(xsph);
  memory->destroy(viscmax);
  memory->destroy(soundspeed);
  memory->destroy(vhalf);
  memory->destroy(acc);
  memory->destroy(packed);
  memory->destroy(packed_f);
  memory->destroy(stage);
  memory->destroy(stage_f);
  memory->destroy(near);
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::check_packed_size(int n)
{
  if (n > phys::SPH_NPACK_MAX_ATOMS)
    error->one(FLERR, "Pair style sphlsm/fluid: {} atoms and ghosts on one rank, at most {}: use more MPI ranks", n,
               phys::SPH_NPACK_MAX_ATOMS);
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::grow_arrays(int n)
{
  check_packed_size(n);
  nmax = n;
  memory->destroy(drho);
  memory->destroy(xsph);
  memory->destroy(viscmax);
  memory->destroy(soundspeed);
  memory->create(drho, nmax, "pair:drho");
  memory->create(xsph, nmax, 3, "pair:xsph");
  memory->create(viscmax, nmax, "pair:viscmax");
  memory->create(soundspeed, nmax, "pair:soundspeed");
  memory->destroy(vhalf);
  memory->create(vhalf, nmax, 6, "pair:vhalf");
  memory->destroy(acc);
  memory->create(acc, phys::SPH_NACC * nmax, "pair:acc");
  memory->destroy(packed);
  memory->destroy(packed_f);
  if (params.precision == PREC_DOUBLE) memory->create(packed, phys::SPH_NPACK * nmax, "pair:packed");
  else memory->create(packed_f, phys::SPH_NPACK * nmax, "pair:packed_f");
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  if (atom->nmax > nmax) grow_arrays(atom->nmax);
  const int nall = atom->nlocal + atom->nghost;

  // densities of the ghosts, then pressure, sound speed, SPH mass and role once per atom

  comm->forward_comm(this);
  eos_all(nall);
  if (mdbc) {    // the boundary particles' densities from their ghost nodes, then theirs anew
    if (params.precision == PREC_DOUBLE) mdbc_boundaries<double>();
    else mdbc_boundaries<float>();
    repack_role(phys::ROLE_BOUNDARY);
  }
  if (extrapolate) {    // the SPH-LSM particles' densities from the fluid's pressure, then theirs anew
    if (params.precision == PREC_DOUBLE) extrapolate_solids<double>();
    else extrapolate_solids<float>();
    repack_role(phys::ROLE_SOLID);
  }

  if (eflag_global) {    // what compute pair reads: this rank's list entries and pairs in reach
    if (params.precision == PREC_DOUBLE) count_pairs<double>();
    else count_pairs<float>();
  }

  phys::sph_dispatch<phys::SPH_HOST_TERMS>(params, [&](auto variant) {
    using Var = decltype(variant);
    if (half_list) {
      if (vflag_either) compute_pairs<Var, 1, 1>();
      else compute_pairs<Var, 0, 1>();
    } else {
      if (vflag_either) compute_pairs<Var, 1, 0>();
      else compute_pairs<Var, 0, 0>();
    }
  });
}

/* ----------------------------------------------------------------------
   pvector: this rank's neighbour-list entries and, of them, the pairs
   within 2h (phys::sph_count_in_reach), rows of particles with SPH only
------------------------------------------------------------------------- */

template <class T> void PairSPHLSMFluid::count_pairs()
{
  const phys::sph_index_t<T> n = nmax;
  const phys::SPHPackedView<T> packed_value = {packed_as<T>(), n};
  const T cut2 = T(4.0 * params.h * params.h);
  double listed = 0.0, reached = 0.0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (int(packed_value(i, phys::PK_ROLE)) == phys::ROLE_NONE) continue;
    const int *const jlist = list->firstneigh[i];
    const auto neighbour = [jlist](int jj) { return jlist[jj] & NEIGHMASK; };
    listed += list->numneigh[i];
    reached += phys::sph_count_in_reach(i, list->numneigh[i], neighbour, packed_value, cut2);
  }
  pvector[0] = listed;
  pvector[1] = reached;
}

/* ----------------------------------------------------------------------
   the pair loop of one compiled variant (arithmetic, kernel, viscosity,
   diffusion, XSPH, repulsion, virial), both lists: phys::sph_fluid_row,
   the loop of the /kk form too.  HALF (pair_style ... neigh half): each
   pair once, i's sums returned and j's added where j is (phys::SPHScatter),
   each row over the neighbours in reach alone (phys::sph_in_reach: the
   list's skin holds a third of its pairs); ghosts' sums go home by reverse
   comm with newton_pair on; with it off a pair with a ghost is in the lists
   of both ranks and the ghost's share is dropped.  Full (neigh full): every
   particle gathers over all its neighbours, each pair from both ends.  The
   virial: half of each pair to each end (vhalf), summed over the atoms
   that own their halves
------------------------------------------------------------------------- */

template <class Var, int VIRIAL, int HALF> void PairSPHLSMFluid::compute_pairs()
{
  using T = typename Var::real;
  const T *const pk = packed_as<T>();
  double **f = atom->f;
  const phys::FluidParams<T> prm = phys::fluid_params_as<T>(params);
  const phys::SPHPairTable<T> table = phys::sph_pair_table<T>(extrapolate, mdbc);
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const phys::sph_index_t<T> n = nmax;
  const phys::SPHPackedView<T> packed_value = {pk, n};
  const int nall = atom->nlocal + atom->nghost;
  if (VIRIAL) memset(&vhalf[0][0], 0, sizeof(double) * 6 * nall);
  memset(acc, 0, sizeof(double) * phys::SPH_NACC * nall);
  int longest = 0;    // the stage holds the longest row and its COMP padding
  if (HALF)
    for (int ii = 0; ii < inum; ii++) longest = numneigh[ilist[ii]] > longest ? numneigh[ilist[ii]] : longest;
  const long stride = HALF ? phys::sph_stage_stride(longest + SPHLSM_LANES(T)) : 0;
  if (stride > nstage) {
    nstage = stride;
    memory->destroy(stage);
    memory->destroy(stage_f);
    memory->destroy(near);
    memory->create(stage, phys::SPH_NSTAGE * nstage, "pair:stage");
    memory->create(stage_f, phys::SPH_NSTAGE * nstage, "pair:stage_f");
    memory->create(near, nstage, "pair:near");
  }
  const phys::SPHScatter scatter = {acc, VIRIAL ? &vhalf[0][0] : nullptr, stage, stride, stage_f};
  const T cut2 = T(4) * prm.h * prm.h;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (int(packed_value(i, phys::PK_ROLE)) == phys::ROLE_NONE) continue;
    const int *const all = firstneigh[i];
    const auto listed = [all](int jj) { return all[jj] & NEIGHMASK; };
    phys::FluidRowSums r;
    if constexpr (HALF) {
      const int jnum = phys::sph_in_reach(i, numneigh[i], listed, packed_value, cut2, near);
      const int *const jlist = near;
      r = phys::sph_fluid_row<Var, VIRIAL>(prm, table, i, jnum, [jlist](int jj) { return jlist[jj]; }, packed_value,
                                           scatter);
    } else
      r = phys::sph_fluid_row<Var, VIRIAL>(prm, table, i, numneigh[i], listed, packed_value);
    scatter.add_own<VIRIAL>(i, r);
  }
  for (int k = 0; k < nall; k++) {
    const double *const a = acc + phys::SPH_NACC * k;
    for (int d = 0; d < 3; d++) {
      f[k][d] += a[d];
      xsph[k][d] = a[4 + d];
    }
    drho[k] = a[3];
    viscmax[k] = a[7];
  }
  if (HALF && force->newton_pair) comm->reverse_comm(this);
  if (VIRIAL) {    // as ev_tally_xyz: with newton_pair off only the owned atoms' halves
    const int nv = force->newton_pair ? nall : atom->nlocal;
    for (int k = 0; k < nv; k++)
      for (int c = 0; c < 6; c++) {
        if (vflag_global) virial[c] += vhalf[k][c];
        if (vflag_atom) vatom[k][c] += vhalf[k][c];
      }
  }
}

/* ----------------------------------------------------------------------
   pressure and sound speed once per atom (compute_pairs writes the sums)
------------------------------------------------------------------------- */

void PairSPHLSMFluid::eos_all(int nall)
{
  for (int i = 0; i < nall; i++) pack_atom(i);
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::pack_atom(int i)
{
  const double *rho = atom->dvector[irho];
  const double *rmass = atom->rmass;
  const int t = atom->type[i];
  double row[phys::SPH_NPACK];
  soundspeed[i] = phys::sph_pack(row, atom->x[i], atom->v[i], rho[i], roles[t], rho0[t], c0[t], gamma[t],
                                 rmass ? rmass[i] : atom->mass[t], mass_scale[t], fixed_mass[t]);
  const bool single = params.precision != PREC_DOUBLE;
  for (int k = 0; k < phys::SPH_NPACK; k++) {
    const long at = phys::sph_packed_index(long(nmax), i, k);
    if (single) packed_f[at] = float(row[k]);
    else packed[at] = row[k];
  }
}

/* ----------------------------------------------------------------------
   every owned particle of `role` takes the density that density(i, type,
   jnum, neighbour, packed values, its density) gives from its row of the
   full list (interface extrapolate, boundary mdbc)
------------------------------------------------------------------------- */

template <class T, class Density> void PairSPHLSMFluid::renew_densities(int role, Density density)
{
  const phys::sph_index_t<T> n = nmax;
  const phys::SPHPackedView<T> packed_value = {packed_as<T>(), n};
  double *rho = atom->dvector[irho];
  const int *type = atom->type;
  for (int ii = 0; ii < full_list->inum; ii++) {
    const int i = full_list->ilist[ii];
    if (roles[type[i]] != role) continue;
    const int *const jlist = full_list->firstneigh[i];
    const auto neighbour = [jlist](int jj) { return jlist[jj] & NEIGHMASK; };
    rho[i] = density(i, type[i], full_list->numneigh[i], neighbour, packed_value, rho[i]);
  }
}

/* ----------------------------------------------------------------------
   interface extrapolate: every owned SPH-LSM particle takes the density of
   the pressure extrapolated from the fluid in reach (Adami et al. 2012),
   held at or above 0 (no suction); with no fluid in reach it keeps its own
------------------------------------------------------------------------- */

template <class T> void PairSPHLSMFluid::extrapolate_solids()
{
  const double *g = gravity;
  renew_densities<T>(phys::ROLE_SOLID, [this, g](int i, int t, int jnum, auto neighbour, auto pk, double rho) {
    return phys::sph_extrapolated_density(params.kernel, params.dim, params.h, g, i, jnum, neighbour, pk, rho,
                                          rho0[t], c0[t], gamma[t]);
  });
}

/* ----------------------------------------------------------------------
   boundary mdbc: every owned boundary particle with a vector to its ghost
   node takes the density interpolated there (phys::sph_mdbc_density); the
   others keep DBC's
------------------------------------------------------------------------- */

template <class T> void PairSPHLSMFluid::mdbc_boundaries()
{
  double **normal = atom->darray[inormal];
  renew_densities<T>(phys::ROLE_BOUNDARY, [this, normal](int i, int t, int jnum, auto neighbour, auto pk, double rho) {
    if (!phys::mdbc_active(normal[i], params.h)) return rho;
    return phys::sph_mdbc_density(params.kernel, params.dim, params.h, i, normal[i], jnum, neighbour, pk, rho0[t],
                                  props[t].rho_floor);
  });
}

/* ----------------------------------------------------------------------
   after mdbc_boundaries or extrapolate_solids: the new densities to the
   ghosts, and the particles of that role packed anew
------------------------------------------------------------------------- */

void PairSPHLSMFluid::repack_role(int role)
{
  comm->forward_comm(this);
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++)
    if (roles[atom->type[i]] == role) pack_atom(i);
}

/* ----------------------------------------------------------------------
   pair_style sphlsm/fluid h [kernel K] [viscosity laminar nu | artificial alpha | none] [delta d]
                           [hydrostatic gx gy gz] [repulsion D r0] [interface ...] [boundary dbc|mdbc]
                           [neigh half|full] [precision double|float|kahan]
------------------------------------------------------------------------- */

void PairSPHLSMFluid::settings(int narg, char **arg)
{
  if (narg < 1) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid", error);
  params.h = utils::numeric(FLERR, arg[0], false, lmp);
  if (!positive_finite(params.h)) error->all(FLERR, "Pair style sphlsm/fluid smoothing length h must be > 0, got {}", params.h);
  params.kernel = phys::KERNEL_WENDLAND;
  params.viscosity = phys::VISC_LAMINAR;
  params.nu0 = 1.0e-6;
  params.diffusion = phys::DIFF_NONE;
  params.repulsion = 0;
  params.precision = PREC_DOUBLE;
  params.ghyd[0] = params.ghyd[1] = params.ghyd[2] = 0.0;
  nmax = 0;    // the per-atom arrays anew at the next computation (their type follows the precision)
  params.rep_d = params.rep_r0sq = 0.0;
  extrapolate = 0;
  mdbc = 0;
  half_list = DEFAULT_HALF_LIST;
  gravity[0] = gravity[1] = gravity[2] = 0.0;
  int iarg = 1;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "kernel") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid kernel", error);
      if (strcmp(arg[iarg + 1], "wendland") == 0) params.kernel = phys::KERNEL_WENDLAND;
      else if (strcmp(arg[iarg + 1], "cubic") == 0) params.kernel = phys::KERNEL_CUBIC;
      else error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid kernel must be wendland or cubic, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "viscosity") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid viscosity", error);
      if (strcmp(arg[iarg + 1], "none") == 0) {
        params.viscosity = phys::VISC_NONE;
        iarg += 2;
        continue;
      }
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid viscosity", error);
      const double value = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (value < 0.0) error->all(FLERR, iarg + 2, "Pair style sphlsm/fluid viscosity must be >= 0, got {}", value);
      if (strcmp(arg[iarg + 1], "laminar") == 0) {
        params.viscosity = phys::VISC_LAMINAR;
        params.nu0 = value;
      } else if (strcmp(arg[iarg + 1], "artificial") == 0) {
        params.viscosity = phys::VISC_ARTIFICIAL;
        params.alpha = value;
      } else
        error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid viscosity must be laminar, artificial or none, got {}", arg[iarg + 1]);
      iarg += 3;
    } else if (strcmp(arg[iarg], "delta") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid delta", error);
      params.delta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (params.delta < 0.0) error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid delta must be >= 0, got {}", params.delta);
      params.diffusion = params.delta > 0.0 ? phys::DIFF_MOLTENI : phys::DIFF_NONE;
      iarg += 2;
    } else if (strcmp(arg[iarg], "repulsion") == 0) {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid repulsion", error);
      params.rep_d = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      const double r0 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (params.rep_d < 0.0)
        error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid repulsion strength D must be >= 0 (m^2/s^2, about 5 g H), "
                   "got {}", params.rep_d);
      if (r0 <= 0.0 || r0 > 2.0 * params.h)
        error->all(FLERR, iarg + 2, "Pair style sphlsm/fluid repulsion range r0 must be > 0 and at most the kernel "
                   "support 2h = {} (the particle spacing is usual), got {}", 2.0 * params.h, r0);
      params.rep_r0sq = r0 * r0;
      params.repulsion = params.rep_d > 0.0 ? 1 : 0;
      iarg += 3;
    } else if (strcmp(arg[iarg], "interface") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid interface", error);
      if (strcmp(arg[iarg + 1], "continuity") == 0) {
        extrapolate = 0;
        iarg += 2;
      } else if (strcmp(arg[iarg + 1], "extrapolate") == 0) {
        if (iarg + 5 > narg)
          utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid interface extrapolate (gx gy gz: the gravity vector)",
                                  error);
        extrapolate = 1;
        for (int d = 0; d < 3; d++) gravity[d] = utils::numeric(FLERR, arg[iarg + 2 + d], false, lmp);
        iarg += 5;
      } else
        error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid interface must be continuity or extrapolate gx gy gz, got {}",
                   arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "hydrostatic") == 0) {
      if (iarg + 4 > narg)
        utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid hydrostatic (gx gy gz: the gravity vector)", error);
      for (int d = 0; d < 3; d++) params.ghyd[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      iarg += 4;
    } else if (strcmp(arg[iarg], "boundary") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid boundary", error);
      if (strcmp(arg[iarg + 1], "dbc") == 0) mdbc = 0;
      else if (strcmp(arg[iarg + 1], "mdbc") == 0) mdbc = 1;
      else error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid boundary must be dbc or mdbc, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "neigh") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid neigh", error);
      if (strcmp(arg[iarg + 1], "half") == 0) half_list = 1;
      else if (strcmp(arg[iarg + 1], "full") == 0) half_list = 0;
      else error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid neigh must be half or full, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "precision") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style sphlsm/fluid precision", error);
      if (strcmp(arg[iarg + 1], "double") == 0) params.precision = PREC_DOUBLE;
      else if (strcmp(arg[iarg + 1], "float") == 0) params.precision = PREC_FLOAT;
      else if (strcmp(arg[iarg + 1], "kahan") == 0) params.precision = PREC_KAHAN;
      else
        error->all(FLERR, iarg + 1, "Pair style sphlsm/fluid precision must be double, float or kahan, got {}",
                   arg[iarg + 1]);
      iarg += 2;
    } else
      error->all(FLERR, iarg, "Unknown pair_style sphlsm/fluid keyword {}", arg[iarg]);
  }
  params.eta2 = 0.01 * params.h * params.h;
  if (hydrostatic_diffusion() && params.diffusion == phys::DIFF_NONE)
    error->all(FLERR, "Pair style sphlsm/fluid hydrostatic corrects delta-SPH diffusion: give 'delta d' (d > 0) too");
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(rho0, n, "pair:rho0");
  memory->create(c0, n, "pair:c0");
  memory->create(gamma, n, "pair:gamma");
  memory->create(mass_scale, n, "pair:mass_scale");
  memory->create(fixed_mass, n, "pair:fixed_mass");
  memory->create(ambient, n, "pair:ambient");
  memory->create(roles, n, "pair:roles");
  memory->create(props, n, "pair:props");
  for (int i = 0; i < n; i++) {
    roles[i] = phys::ROLE_NONE;
    mass_scale[i] = 1.0;
    fixed_mass[i] = ambient[i] = 0.0;
    rho0[i] = c0[i] = 0.0;
    gamma[i] = 7.0;
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I I rho0 c0 [gamma g] [boundary] [solid rho_s] [volume V] [ambient Pa]
     fluid, boundary or SPH-LSM type (an SPH-LSM particle of solid density
     rho_s takes part in SPH with the mass of its volume of fluid); a fluid
     with an ambient pressure Pa cavitates rather than go below P = -Pa
   pair_coeff I J    I, J interact (also by mixing)
------------------------------------------------------------------------- */

void PairSPHLSMFluid::coeff(int narg, char **arg)
{
  if (narg < 2) utils::missing_cmd_args(FLERR, "pair_coeff for sphlsm/fluid", error);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const bool props = narg > 2;
  double rho0_one = 0.0, c0_one = 0.0, gamma_one = 7.0, scale_one = 1.0, volume_one = 0.0, ambient_one = 0.0;
  int role_one = phys::ROLE_FLUID;
  bool boundary = false, solid = false;
  if (props) {
    if (narg < 4)
      error->all(FLERR, "Pair_coeff for sphlsm/fluid needs: I I rho0 c0 [gamma g] [boundary] [solid rho_s] [volume V] "
                 "[ambient Pa]");
    rho0_one = utils::numeric(FLERR, arg[2], false, lmp);
    c0_one = utils::numeric(FLERR, arg[3], false, lmp);
    if (!positive_finite(rho0_one)) error->all(FLERR, 2, "Pair_coeff sphlsm/fluid rest density rho0 must be > 0, got {}", rho0_one);
    if (!positive_finite(c0_one)) error->all(FLERR, 3, "Pair_coeff sphlsm/fluid speed of sound c0 must be > 0, got {}", c0_one);
    int iarg = 4;
    while (iarg < narg) {
      if (strcmp(arg[iarg], "gamma") == 0) {
        if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff sphlsm/fluid gamma", error);
        gamma_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!positive_finite(gamma_one)) error->all(FLERR, iarg + 1, "Pair_coeff sphlsm/fluid gamma must be > 0, got {}", gamma_one);
        iarg += 2;
      } else if (strcmp(arg[iarg], "boundary") == 0) {
        boundary = true;
        iarg += 1;
      } else if (strcmp(arg[iarg], "solid") == 0) {
        if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff sphlsm/fluid solid", error);
        const double rho_s = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!positive_finite(rho_s)) error->all(FLERR, iarg + 1, "Pair_coeff sphlsm/fluid solid density must be > 0, got {}", rho_s);
        solid = true;
        scale_one = rho0_one / rho_s;
        iarg += 2;
      } else if (strcmp(arg[iarg], "volume") == 0) {
        if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff sphlsm/fluid volume", error);
        volume_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!positive_finite(volume_one))
          error->all(FLERR, iarg + 1, "Pair_coeff sphlsm/fluid volume must be > 0 (the volume a particle stands for, "
                     "e.g. L^3 of its lattice), got {}", volume_one);
        iarg += 2;
      } else if (strcmp(arg[iarg], "ambient") == 0) {
        if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff sphlsm/fluid ambient", error);
        ambient_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (ambient_one <= 0.0)
          error->all(FLERR, iarg + 1, "Pair_coeff sphlsm/fluid ambient pressure must be > 0 (the absolute pressure "
                     "around the fluid, e.g. 1e5 Pa at the surface of the sea), got {}", ambient_one);
        iarg += 2;
      } else
        error->all(FLERR, iarg, "Unknown pair_coeff sphlsm/fluid keyword {}", arg[iarg]);
    }
    // boundary solid rho_s: a clamped part of an elastic body, a boundary particle with a solid's mass
    role_one = boundary ? phys::ROLE_BOUNDARY : (solid ? phys::ROLE_SOLID : phys::ROLE_FLUID);
    if (volume_one > 0.0 && !solid)
      error->all(FLERR, "Pair_coeff sphlsm/fluid volume is for solid types: give 'solid rho_s' too");
    if (ambient_one > 0.0 && role_one != phys::ROLE_FLUID)
      error->all(FLERR, "Pair_coeff sphlsm/fluid ambient is for fluid types (boundary particles never go below rho0)");
    const double tait_b = c0_one * c0_one * rho0_one / gamma_one;
    if (ambient_one >= tait_b)
      error->all(FLERR, "Pair_coeff sphlsm/fluid ambient pressure {:.6g} must be below the Tait constant B = c0^2 rho0 / "
                 "gamma = {:.6g}: raise c0 or lower the ambient pressure", ambient_one, tait_b);
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      if (props && i != j) continue;    // per-type properties go on the diagonal
      if (props) {
        rho0[i] = rho0_one;
        c0[i] = c0_one;
        gamma[i] = gamma_one;
        roles[i] = role_one;
        mass_scale[i] = scale_one;
        fixed_mass[i] = rho0_one * volume_one;
        ambient[i] = ambient_one;
      }
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0)
    error->all(FLERR, "Pair_coeff sphlsm/fluid: rho0 and c0 belong to one type at a time (pair_coeff I I ... or * *)");
}

/* ----------------------------------------------------------------------
   type pairs the lists leave out (init_one's cutoff 0): two boundary
   particles never interact (DBC and mDBC, phys::sph_interacts) and no other
   style of this plugin reads their pairs (the walls are most of a dam break)
------------------------------------------------------------------------- */

static bool unlisted(int role_a, int role_b)
{
  return role_a == phys::ROLE_BOUNDARY && role_b == phys::ROLE_BOUNDARY;
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::init_style()
{
  init_checks();
  // the pair loop's list; interface extrapolate sums over every neighbour: a full list too
  neighbor->add_request(this, half_list ? NeighConst::REQ_DEFAULT : NeighConst::REQ_FULL);
  if (wants_full_list() && half_list) neighbor->add_request(this, NeighConst::REQ_FULL)->set_id(1);
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::init_list(int id, NeighList *ptr)
{
  if (id == 0) list = ptr;
  if ((id == 0 && !half_list) || id == 1) full_list = ptr;    // extrapolate's and mDBC's (see init_style)
}

/* ----------------------------------------------------------------------
   what init_style checks and sets up, both forms
------------------------------------------------------------------------- */

void PairSPHLSMFluid::init_checks()
{
  int flag, cols;
  irho = atom->find_custom("rho", flag, cols);
  if (irho < 0 || flag != 1 || cols != 0)
    error->all(FLERR, "Pair style sphlsm/fluid requires the per-atom density d_rho: add 'fix ID all property/atom d_rho'");
  if (!comm->ghost_velocity) error->all(FLERR, "Pair style sphlsm/fluid requires 'comm_modify vel yes'");
  if (extrapolate && !params.repulsion && comm->me == 0)
    error->warning(FLERR, "Pair style sphlsm/fluid interface extrapolate without repulsion D r0: nothing keeps the "
                          "fluid out of the bodies (add 'repulsion D r0', e.g. D = 5 g H, r0 = the particle spacing)");
  params.dim = domain->dimension;
  params.hinv = 1.0 / params.h;
  params.norm = phys::sph_kernel_norm(params.kernel, params.dim, params.h);
  // each type's lowest density, from its coefficients: rho0 for boundary particles, the cavitation density
  // with an ambient pressure, none else
  for (int i = 1; i <= atom->ntypes; i++) {
    const double rho_floor = roles[i] == phys::ROLE_BOUNDARY ? rho0[i]
                             : ambient[i] > 0.0 ? phys::sph_cavitation_density(rho0[i], c0[i], gamma[i], ambient[i])
                                                : 0.0;
    props[i] = {rho0[i], c0[i], gamma[i], mass_scale[i], fixed_mass[i], rho_floor, roles[i]};
  }
  props[0] = {};
  mdbc_checks();
  // the XSPH sum only if a fix uses it (fix sphlsm/integrate xsph epsilon > 0)
  params.xsph = 0;
  for (const auto &ifix : modify->get_fix_list()) {
    int dim = 0;
    const auto *eps = static_cast<const double *>(ifix->extract(FluidModel::XSPH_NAME, dim));
    if (eps && *eps > 0.0) params.xsph = 1;
  }
  if (comm->me == 0) utils::logmesg(lmp, "SPH-LSM: {}\n", settings_line());
  int walls = 0;    // init_one gives their pairs cutoff 0
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) walls += unlisted(roles[i], roles[j]);
  if (walls && comm->me == 0)
    utils::logmesg(lmp, "SPH-LSM: boundary-boundary pairs left out of the neighbor lists ({} type pair{})\n", walls,
                   walls > 1 ? "s" : "");
}

/* ---------------------------------------------------------------------- */

double PairSPHLSMFluid::init_one(int i, int j)
{
  if (setflag[i][j] == 0 && roles[i] != phys::ROLE_NONE && roles[j] != phys::ROLE_NONE)
    setflag[i][j] = 1;    // mixing: SPH types interact (as phys::sph_interacts says)
  if (unlisted(roles[i], roles[j])) return 0.0;    // cutoff 0 keeps the pairs out of the lists
  // mDBC: a boundary particle reaches the fluid around its ghost node; the pair loop stops at 2h
  const bool ghost_reach = mdbc && ((roles[i] == phys::ROLE_BOUNDARY && roles[j] == phys::ROLE_FLUID) ||
                                    (roles[j] == phys::ROLE_BOUNDARY && roles[i] == phys::ROLE_FLUID));
  return 2.0 * params.h + (ghost_reach ? mdbc_reach : 0.0);
}

/* ----------------------------------------------------------------------
   boundary mdbc: the vectors to the ghost nodes exist, and the longest
   sets the boundary-fluid cutoff (init_one)
------------------------------------------------------------------------- */

void PairSPHLSMFluid::mdbc_checks()
{
  inormal = -1;
  mdbc_reach = 0.0;
  if (!mdbc) return;
  if (lmp->citeme) lmp->citeme->add(cite_mdbc);
  int flag, cols;
  inormal = atom->find_custom("sphlsm_normal", flag, cols);
  if (inormal < 0 || flag != 1 || cols != 3)
    error->all(FLERR, "Pair style sphlsm/fluid boundary mdbc requires each boundary particle's vector to its ghost "
                      "node: add 'fix ID all property/atom d2_sphlsm_normal 3' and set it (doc/pair_sphlsm_fluid.rst, "
                      "boundary mdbc)");
  double **normal = atom->darray[inormal];
  const int *type = atom->type;
  double longest = 0.0;
  int used = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (roles[type[i]] != phys::ROLE_BOUNDARY) continue;
    const double *v = normal[i];
    if (!std::isfinite(v[0] + v[1] + v[2]))
      error->one(FLERR, "Pair style sphlsm/fluid boundary mdbc: atom {} has a ghost-node vector that is not a number",
                 atom->tag[i]);
    if (!phys::mdbc_active(v, params.h)) continue;
    longest = MAX(longest, sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    used++;
  }
  MPI_Allreduce(&longest, &mdbc_reach, 1, MPI_DOUBLE, MPI_MAX, world);
  int total = 0;
  MPI_Allreduce(&used, &total, 1, MPI_INT, MPI_SUM, world);
  if (total == 0 && comm->me == 0)
    error->warning(FLERR, "Pair style sphlsm/fluid boundary mdbc: no boundary particle has a ghost-node vector "
                          "(d2_sphlsm_normal): every wall stays DBC");
  if (comm->me == 0)
    utils::logmesg(lmp, "SPH-LSM: mDBC on {} boundary particles (vectors shorter than 4h), ghost nodes up to {:.6g} "
                   "away\n", total, mdbc_reach);
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    fwrite(&roles[i], sizeof(int), 1, fp);
    fwrite(&mass_scale[i], sizeof(double), 1, fp);
    fwrite(&fixed_mass[i], sizeof(double), 1, fp);
    fwrite(&rho0[i], sizeof(double), 1, fp);
    fwrite(&c0[i], sizeof(double), 1, fp);
    fwrite(&gamma[i], sizeof(double), 1, fp);
    fwrite(&ambient[i], sizeof(double), 1, fp);
    for (int j = i; j <= atom->ntypes; j++) fwrite(&setflag[i][j], sizeof(int), 1, fp);
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++) {
    if (me == 0) {
      utils::sfread(FLERR, &roles[i], sizeof(int), 1, fp, nullptr, error);
      utils::sfread(FLERR, &mass_scale[i], sizeof(double), 1, fp, nullptr, error);
      utils::sfread(FLERR, &fixed_mass[i], sizeof(double), 1, fp, nullptr, error);
      utils::sfread(FLERR, &rho0[i], sizeof(double), 1, fp, nullptr, error);
      utils::sfread(FLERR, &c0[i], sizeof(double), 1, fp, nullptr, error);
      utils::sfread(FLERR, &gamma[i], sizeof(double), 1, fp, nullptr, error);
      utils::sfread(FLERR, &ambient[i], sizeof(double), 1, fp, nullptr, error);
    }
    MPI_Bcast(&roles[i], 1, MPI_INT, 0, world);
    MPI_Bcast(&mass_scale[i], 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&fixed_mass[i], 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&rho0[i], 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&c0[i], 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&gamma[i], 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&ambient[i], 1, MPI_DOUBLE, 0, world);
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::write_restart_settings(FILE *fp)
{
  write_restart_header(fp, RESTART_VERSION);
  for (const int *v : {&params.kernel, &params.viscosity, &params.diffusion, &params.repulsion, &params.precision,
                       &extrapolate, &half_list, &mdbc})
    write_field(fp, *v);
  for (const double *v : {&params.h, &params.nu0, &params.alpha, &params.delta, &params.eta2, &params.rep_d,
                          &params.rep_r0sq, &gravity[0], &gravity[1], &gravity[2], &params.ghyd[0], &params.ghyd[1],
                          &params.ghyd[2]})
    write_field(fp, *v);
}

/* ----------------------------------------------------------------------
   the fields in write_restart_settings' order; the dimension, 1/h, the
   kernel's norm (init_style) and XSPH (fix sphlsm/integrate) are derived
------------------------------------------------------------------------- */

void PairSPHLSMFluid::read_restart_settings(FILE *fp)
{
  const int version = read_restart_header(lmp, fp, RESTART_VERSION, "Pair style sphlsm/fluid", 2);
  mdbc = 0;    // format 2: DBC
  for (int *v : {&params.kernel, &params.viscosity, &params.diffusion, &params.repulsion, &params.precision,
                 &extrapolate, &half_list})
    read_field(lmp, fp, *v);
  if (version >= 3) read_field(lmp, fp, mdbc);
  for (double *v : {&params.h, &params.nu0, &params.alpha, &params.delta, &params.eta2, &params.rep_d,
                    &params.rep_r0sq, &gravity[0], &gravity[1], &gravity[2]})
    read_field(lmp, fp, *v);
  params.ghyd[0] = params.ghyd[1] = params.ghyd[2] = 0.0;    // format 2: Molteni's term
  if (version >= 3)
    for (double &g : params.ghyd) read_field(lmp, fp, g);
  nmax = 0;    // the per-atom arrays anew at the next computation (their type follows the precision)
}

/* ----------------------------------------------------------------------
   the settings as the pair_style command that makes them (logged at init:
   what a run, or a run from a restart file, computes with)
------------------------------------------------------------------------- */

std::string PairSPHLSMFluid::settings_line() const
{
  static const char *const kernels[] = {"wendland", "cubic"}, *const precisions[] = {"double", "float", "kahan"};
  std::string line = fmt::format("pair_style sphlsm/fluid {:.15g} kernel {}", params.h, kernels[params.kernel]);
  if (params.viscosity == phys::VISC_LAMINAR) line += fmt::format(" viscosity laminar {:.15g}", params.nu0);
  else if (params.viscosity == phys::VISC_ARTIFICIAL) line += fmt::format(" viscosity artificial {:.15g}", params.alpha);
  else line += " viscosity none";
  line += fmt::format(" delta {:.15g}", params.delta);
  if (hydrostatic_diffusion())
    line += fmt::format(" hydrostatic {:.15g} {:.15g} {:.15g}", params.ghyd[0], params.ghyd[1], params.ghyd[2]);
  if (params.repulsion) line += fmt::format(" repulsion {:.15g} {:.15g}", params.rep_d, sqrt(params.rep_r0sq));
  if (mdbc) line += " boundary mdbc";
  if (extrapolate)
    line += fmt::format(" interface extrapolate {:.15g} {:.15g} {:.15g}", gravity[0], gravity[1], gravity[2]);
  return line + fmt::format(" neigh {} precision {}", half_list ? "half" : "full", precisions[params.precision]);
}

/* ---------------------------------------------------------------------- */

std::string PairSPHLSMFluid::type_coeffs(int i) const
{
  std::string extra;
  if (roles[i] == phys::ROLE_BOUNDARY) extra = " boundary";
  if (roles[i] == phys::ROLE_SOLID || mass_scale[i] != 1.0)
    extra += fmt::format(" solid {:.15g}", rho0[i] / mass_scale[i]);
  if (fixed_mass[i] > 0.0) extra += fmt::format(" volume {:.15g}", fixed_mass[i] / rho0[i]);
  if (ambient[i] > 0.0) extra += fmt::format(" ambient {:.15g}", ambient[i]);
  return fmt::format("{:.15g} {:.15g} gamma {:.15g}{}", rho0[i], c0[i], gamma[i], extra);
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    if (roles[i] != phys::ROLE_NONE) fprintf(fp, "%d %s\n", i, type_coeffs(i).c_str());
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (i == j && roles[i] != phys::ROLE_NONE)
        fprintf(fp, "%d %d %s\n", i, j, type_coeffs(i).c_str());
      else if (i != j && setflag[i][j])
        fprintf(fp, "%d %d\n", i, j);
}

/* ---------------------------------------------------------------------- */

int PairSPHLSMFluid::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  const double *rho = atom->dvector[irho];
  for (int i = 0; i < n; i++) buf[i] = rho[list[i]];
  return n;
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::unpack_forward_comm(int n, int first, double *buf)
{
  double *rho = atom->dvector[irho];
  for (int i = 0; i < n; i++) rho[first + i] = buf[i];
}

/* ----------------------------------------------------------------------
   ghosts' sums of the half list (newton_pair on) to their owners
------------------------------------------------------------------------- */

int PairSPHLSMFluid::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    buf[m++] = drho[i];
    for (int d = 0; d < 3; d++) buf[m++] = xsph[i][d];
    buf[m++] = viscmax[i];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void PairSPHLSMFluid::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    drho[j] += buf[m++];
    for (int d = 0; d < 3; d++) xsph[j][d] += buf[m++];
    viscmax[j] = MAX(viscmax[j], buf[m]);
    m++;
  }
}

/* ---------------------------------------------------------------------- */

void *PairSPHLSMFluid::extract(const char *str, int &dim)
{
  dim = -1;    // not a coefficient: pair hybrid hands it on as it is
  if (strcmp(str, FluidModel::NAME) == 0) return static_cast<void *>(static_cast<FluidModel *>(this));
  dim = 1;
  if (strcmp(str, "rho0") == 0) return (void *) rho0;
  if (strcmp(str, "c0") == 0) return (void *) c0;
  dim = 0;
  if (strcmp(str, "h") == 0) return (void *) &params.h;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

FluidModel::Results PairSPHLSMFluid::host_results()
{
  sync_results_host();
  return {drho, xsph, viscmax, soundspeed};
}

/* ---------------------------------------------------------------------- */

double PairSPHLSMFluid::memory_usage()
{
  return Pair::memory_usage() + (6.0 + 6.0 + phys::SPH_NACC) * nmax * sizeof(double) +
         phys::SPH_NPACK * nmax * (params.precision == PREC_DOUBLE ? sizeof(double) : sizeof(float));
}

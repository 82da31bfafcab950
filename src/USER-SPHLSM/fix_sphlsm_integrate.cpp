/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Symplectic predictor-corrector of DualSPHysics with XSPH and a variable
   time step (seed section II and III-D), for fluid, boundary and solid
   particles.  One symplectic step of length dt takes two LAMMPS steps of
   dt/2: the first one's forces (at x^n) drive the predictor, the second
   one's (at x^{n+1/2}) the corrector.  Formulas: sphlsm_physics.h.
------------------------------------------------------------------------- */

#include "fix_sphlsm_integrate.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "integrate.h"
#include "modify.h"
#include "output.h"
#include "pair.h"
#include "pair_sphlsm_fluid.h"
#include "update.h"

#include "sphlsm_physics.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace SPHLSM_NS;

static constexpr double BIG = 1.0e300;

/* ---------------------------------------------------------------------- */

FixSPHLSMIntegrate::FixSPHLSMIntegrate(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), epsilon_xsph(0.5), cfl(0.2), variable_dt(1), dt_full(0.0), dtmin(0.0), dtmax(BIG),
    phase(0), irho(-1), irho_n(-1), iv_n(-1), pair(nullptr)
{
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = NDT;
  global_freq = 1;
  extscalar = extvector = 0;
  time_integrate = 1;
  restart_global = 1;
  for (double &d : dts) d = 0.0;

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "xsph") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/integrate xsph", error);
      epsilon_xsph = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (epsilon_xsph < 0.0 || epsilon_xsph > 1.0)
        error->all(FLERR, iarg + 1, "Fix sphlsm/integrate xsph epsilon must be in [0, 1], got {}", epsilon_xsph);
      iarg += 2;
    } else if (strcmp(arg[iarg], "cfl") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/integrate cfl", error);
      cfl = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (cfl <= 0.0 || cfl > 1.0) error->all(FLERR, iarg + 1, "Fix sphlsm/integrate cfl must be in (0, 1], got {}", cfl);
      iarg += 2;
    } else if (strcmp(arg[iarg], "dt") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/integrate dt", error);
      if (strcmp(arg[iarg + 1], "auto") == 0) variable_dt = 1;
      else {
        variable_dt = 0;
        dt_full = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (dt_full <= 0.0) error->all(FLERR, iarg + 1, "Fix sphlsm/integrate dt must be auto or > 0, got {}", dt_full);
      }
      iarg += 2;
    } else if (strcmp(arg[iarg], "dtmin") == 0 || strcmp(arg[iarg], "dtmax") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, fmt::format("fix sphlsm/integrate {}", arg[iarg]), error);
      const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (value <= 0.0) error->all(FLERR, iarg + 1, "Fix sphlsm/integrate {} must be > 0, got {}", arg[iarg], value);
      if (strcmp(arg[iarg], "dtmin") == 0) dtmin = value;
      else dtmax = value;
      iarg += 2;
    } else
      error->all(FLERR, iarg, "Unknown fix sphlsm/integrate keyword {}", arg[iarg]);
  }
  if (dtmin > dtmax) error->all(FLERR, "Fix sphlsm/integrate dtmin {} is larger than dtmax {}", dtmin, dtmax);
}

/* ---------------------------------------------------------------------- */

FixSPHLSMIntegrate::~FixSPHLSMIntegrate()
{
  if (!id_state.empty() && modify->get_fix_by_id(id_state)) modify->delete_fix(id_state);
}

/* ----------------------------------------------------------------------
   rho^n and v^n must survive the atom exchange between the predictor and
   the corrector: a fix property/atom carries them
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::post_constructor()
{
  id_state = std::string("SPHLSM_STATE_") + id;
  modify->add_fix(fmt::format("{} all property/atom d_sphlsm_rho_n d2_sphlsm_v_n 3 ghost no", id_state));
}

/* ---------------------------------------------------------------------- */

int FixSPHLSMIntegrate::setmask()
{
  return FINAL_INTEGRATE | END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::init()
{
  pair = dynamic_cast<PairSPHLSMFluid *>(force->pair);
  if (!pair) error->all(FLERR, "Fix sphlsm/integrate requires pair_style sphlsm/fluid");
  pair->set_xsph(epsilon_xsph > 0.0);    // the pair sums XSPH only if it is used
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix sphlsm/integrate cannot be used with run_style respa");
  int flag, cols;
  irho = atom->find_custom("rho", flag, cols);
  irho_n = atom->find_custom("sphlsm_rho_n", flag, cols);
  iv_n = atom->find_custom("sphlsm_v_n", flag, cols);
  if (irho < 0) error->all(FLERR, "Fix sphlsm/integrate requires the per-atom density d_rho: add 'fix ID all property/atom d_rho'");
  if (irho_n < 0 || iv_n < 0) error->all(FLERR, "Fix sphlsm/integrate: its state arrays are missing");
}

/* ----------------------------------------------------------------------
   the first setup's forces (at x^0) set the first time step; later runs
   and restarts keep the one the last corrector chose, so that a run split
   in parts follows the same trajectory as in one piece
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::setup(int /*vflag*/)
{
  if (phase == 0 && dt_full <= 0.0) compute_dt();
  if (dt_full > 0.0) set_timestep(dt_full);
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::final_integrate()
{
  if (phase == 0) {
    predictor();
    phase = 1;
  } else {
    corrector();
    phase = 0;
  }
}

/* ----------------------------------------------------------------------
   after a corrector: the time step of the next symplectic step
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::end_of_step()
{
  if (phase == 0) {
    compute_dt();
    set_timestep(dt_full);
  }
}

/* ----------------------------------------------------------------------
   PHASE 0, predictor: x, v, rho to n+1/2 with the forces at n, keeping
   rho^n and v^n; PHASE 1, corrector: to n+1 with the forces at n+1/2
   (formulas: sphlsm_physics.h, sph_predict, sph_correct, sph_density_*)
------------------------------------------------------------------------- */

template <int PHASE> void FixSPHLSMIntegrate::advance()
{
  pair->sync_arrays_host();
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double *rho = atom->dvector[irho];
  double *rho_n = atom->dvector[irho_n];
  double **v_n = atom->darray[iv_n];
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *amask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = dt_full;

  for (int i = 0; i < nlocal; i++) {
    if (!(amask[i] & groupbit)) continue;
    const int t = type[i];
    const bool has_rho = pair->role(t) != phys::ROLE_NONE;    // fluid, boundary and SPH-LSM types
    if (PHASE == 0) {
      for (int d = 0; d < 3; d++) v_n[i][d] = v[i][d];
      rho_n[i] = rho[i];
      if (has_rho) rho[i] += 0.5 * dt * pair->drho[i];
    } else if (has_rho)
      rho[i] = phys::sph_density_corrector(rho_n[i], pair->drho[i], rho[i], dt);
    if (pair->is_boundary(t)) {    // moved by fix move, or fixed
      rho[i] = phys::sph_boundary_density(rho[i], pair->rest_density(t));
      continue;
    }
    const double minv = 1.0 / (rmass ? rmass[i] : mass[t]);
    const double eps = pair->is_fluid(t) ? epsilon_xsph : 0.0;
    for (int d = 0; d < 3; d++) {
      if (PHASE == 0) phys::sph_predict(x[i][d], v[i][d], f[i][d] * minv, pair->xsph[i][d], eps, dt);
      else phys::sph_correct(x[i][d], v[i][d], v_n[i][d], f[i][d] * minv, pair->xsph[i][d], eps, dt);
    }
  }
}

template void FixSPHLSMIntegrate::advance<0>();
template void FixSPHLSMIntegrate::advance<1>();

/* ----------------------------------------------------------------------
   dt = min(C min(dt_f, dt_cv, dt_nu), dt_LSM), seed section III-D and Eqs. 23-25
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::compute_dt()
{
  if (!variable_dt) {
    dts[DT_STEP] = dt_full;
    return;
  }
  double mine[2], all[2];
  compute_dt_fluid(mine[0], mine[1]);
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MIN, world);
  combine_dt(all[0], all[1]);
}

/* ----------------------------------------------------------------------
   this rank's force (Eq. 23) and acoustic-viscous (Eq. 24) limits
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::compute_dt_fluid(double &dt_force, double &dt_acoustic)
{
  pair->sync_arrays_host();
  double **f = atom->f;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *amask = atom->mask;
  const int nlocal = atom->nlocal;
  const double h = pair->smoothing_length();
  dt_force = dt_acoustic = BIG;
  for (int i = 0; i < nlocal; i++) {
    if (!(amask[i] & groupbit) || !pair->is_fluid(type[i])) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    const double acc = sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]) / m;
    dt_force = MIN(dt_force, phys::sph_dt_force(h, acc));
    dt_acoustic = MIN(dt_acoustic, phys::sph_dt_acoustic(h, pair->soundspeed[i], pair->viscmax[i]));
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::combine_dt(double dt_force, double dt_acoustic)
{
  const double h = pair->smoothing_length();
  dts[DT_FORCE] = dt_force;
  dts[DT_ACOUSTIC] = dt_acoustic;
  const double nu = pair->kinematic_viscosity();
  dts[DT_VISCOUS] = nu > 0.0 ? 0.125 * h * h / nu / cfl : BIG;    // C times this is 0.125 h^2/nu
  dts[DT_SOLID] = BIG;
  for (const auto &ifix : modify->get_fix_by_style("^sphlsm/solid"))
    dts[DT_SOLID] = MIN(dts[DT_SOLID], ifix->compute_scalar());

  double dt = MIN(cfl * MIN(MIN(dts[DT_FORCE], dts[DT_ACOUSTIC]), dts[DT_VISCOUS]), dts[DT_SOLID]);
  if (dt < dtmin)
    error->all(FLERR, "Fix sphlsm/integrate: the time step collapsed to {:.6g} (dtmin {:.6g}); limits: force {:.6g}, "
               "acoustic {:.6g}, solid {:.6g}.  Check the speed of sound, h and the initial state", dt, dtmin,
               dts[DT_FORCE], dts[DT_ACOUSTIC], dts[DT_SOLID]);
  if (dt >= BIG) dt = dt_full > 0.0 ? dt_full : update->dt * 2.0;
  dt_full = MIN(dt, dtmax);
  dts[DT_STEP] = dt_full;
}

/* ----------------------------------------------------------------------
   LAMMPS' timestep is half the symplectic step, set as fix dt/reset does
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::set_timestep(double dt)
{
  if (0.5 * dt == update->dt) return;
  update->update_time();
  update->dt = 0.5 * dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (const auto &ifix : modify->get_fix_list())
    if (ifix != this) ifix->reset_dt();
  output->reset_dt();
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::reset_dt()
{
  if (!variable_dt) dt_full = 2.0 * update->dt;
}

/* ---------------------------------------------------------------------- */

double FixSPHLSMIntegrate::compute_scalar()
{
  return dt_full;
}

/* ----------------------------------------------------------------------
   1 dt (full symplectic step), 2 force limit, 3 acoustic/viscous limit,
   4 laminar diffusion limit / C, 5 elastic limit (all before the factor C)
------------------------------------------------------------------------- */

double FixSPHLSMIntegrate::compute_vector(int n)
{
  return dts[n];
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::write_restart(FILE *fp)
{
  const double list[2] = {double(phase), dt_full};
  if (comm->me == 0) {
    const int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 2, fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::restart(char *buf)
{
  const auto *list = (double *) buf;
  phase = static_cast<int>(list[0]);
  dt_full = list[1];
}

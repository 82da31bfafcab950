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
#include "bond.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "integrate.h"
#include "modify.h"
#include "output.h"
#include "pair.h"
#include "update.h"

#include "sphlsm_util.h"
#include "sphlsm_params.h"
#include "sphlsm_physics.h"
#include "sphlsm_restart.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace SPHLSM_NS;


/* ---------------------------------------------------------------------- */

FixSPHLSMIntegrate::FixSPHLSMIntegrate(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), epsilon_xsph(0.5), cfl(0.2), variable_dt(1), dt_full(0.0), dtmin(0.0), dtmax(BIG),
    phase(0), irho(-1), irho_n(-1), iv_n(-1), idx(-1), fluid(nullptr), subcycle(0), solidbit(0), nsub(1), movebit(0),
    motion{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.0, 0.0}, move_t0(-1.0), ix0(-1), inormal(-1), normal_t(0.0)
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
  bool rotate = false;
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
        if (!positive_finite(dt_full)) error->all(FLERR, iarg + 1, "Fix sphlsm/integrate dt must be auto or > 0, got {}", dt_full);
      }
      iarg += 2;
    } else if (strcmp(arg[iarg], "dtmin") == 0 || strcmp(arg[iarg], "dtmax") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, fmt::format("fix sphlsm/integrate {}", arg[iarg]), error);
      const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!positive_finite(value)) error->all(FLERR, iarg + 1, "Fix sphlsm/integrate {} must be > 0, got {}", arg[iarg], value);
      if (strcmp(arg[iarg], "dtmin") == 0) dtmin = value;
      else dtmax = value;
      iarg += 2;
    } else if (strcmp(arg[iarg], "rotate") == 0 || strcmp(arg[iarg], "linear") == 0 ||
               strcmp(arg[iarg], "wiggle") == 0) {
      // one group moves: rotate, linear and wiggle combine (phys::prescribed_motion)
      const std::string kw = arg[iarg];
      const int nval = kw == "rotate" ? 7 : kw == "linear" ? 3 : 4;
      if (iarg + 2 + nval > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/integrate " + kw, error);
      if (!move_group.empty() && move_group != arg[iarg + 1])
        error->all(FLERR, iarg + 1, "Fix sphlsm/integrate {}: group {} is not the group {} of the other motion keywords "
                   "(one group moves; rotate, linear and wiggle combine)", kw, arg[iarg + 1], move_group);
      move_group = arg[iarg + 1];
      double val[7];
      for (int k = 0; k < nval; k++) val[k] = utils::numeric(FLERR, arg[iarg + 2 + k], false, lmp);
      if (kw == "rotate") {
        rotate = true;
        const double len = sqrt(val[3] * val[3] + val[4] * val[4] + val[5] * val[5]);
        if (len == 0.0) error->all(FLERR, iarg + 5, "Fix sphlsm/integrate rotate axis must not be zero");
        for (int k = 0; k < 3; k++) {
          motion.p[k] = val[k];
          motion.a[k] = val[3 + k] / len;
        }
        motion.omega = val[6];
      } else if (kw == "linear") {
        for (int k = 0; k < 3; k++) motion.vel[k] = val[k];
      } else {
        if (val[3] <= 0.0) error->all(FLERR, iarg + 5, "Fix sphlsm/integrate wiggle period must be > 0, got {}", val[3]);
        for (int k = 0; k < 3; k++) motion.amp[k] = val[k];
        motion.wfreq = 2.0 * M_PI / val[3];
      }
      iarg += 2 + nval;
    } else if (strcmp(arg[iarg], "spinup") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/integrate spinup", error);
      motion.spinup = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!positive_finite(motion.spinup))
        error->all(FLERR, iarg + 1, "Fix sphlsm/integrate spinup must be a time > 0, got {}", motion.spinup);
      iarg += 2;
    } else if (strcmp(arg[iarg], "subcycle") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/integrate subcycle", error);
      subcycle = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else
      error->all(FLERR, iarg, "Unknown fix sphlsm/integrate keyword {}", arg[iarg]);
  }
  if (dtmin > dtmax) error->all(FLERR, "Fix sphlsm/integrate dtmin {} is larger than dtmax {}", dtmin, dtmax);
  if (motion.spinup > 0.0 && !rotate)
    error->all(FLERR, "Fix sphlsm/integrate spinup ramps the rotation of keyword rotate: add rotate or drop spinup");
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
  // the Kokkos form of property/atom whenever Kokkos is on: the plain one cannot grow Kokkos' per-atom arrays
  modify->add_fix(fmt::format("{} all {} d_sphlsm_rho_n d2_sphlsm_v_n 3 d2_sphlsm_dx 3 d2_sphlsm_x0 3 ghost no",
                              id_state, lmp->kokkos ? "property/atom/kk" : "property/atom"));
}

/* ---------------------------------------------------------------------- */

int FixSPHLSMIntegrate::setmask()
{
  return FINAL_INTEGRATE | END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::init()
{
  fluid = find_fluid_model(lmp);
  if (!fluid) error->all(FLERR, "Fix sphlsm/integrate requires pair_style sphlsm/fluid");
  if (!modify->get_fix_by_style("^dt/reset").empty())
    error->all(FLERR, "Fix sphlsm/integrate sets the time step (dt auto or dt value): remove fix dt/reset");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix sphlsm/integrate cannot be used with run_style respa");
  int flag, cols;
  irho = atom->find_custom("rho", flag, cols);
  irho_n = atom->find_custom("sphlsm_rho_n", flag, cols);
  iv_n = atom->find_custom("sphlsm_v_n", flag, cols);
  idx = atom->find_custom("sphlsm_dx", flag, cols);
  ix0 = atom->find_custom("sphlsm_x0", flag, cols);
  if (irho < 0) error->all(FLERR, "Fix sphlsm/integrate requires the per-atom density d_rho: add 'fix ID all property/atom d_rho'");
  if (irho_n < 0 || iv_n < 0 || idx < 0 || ix0 < 0) error->all(FLERR, "Fix sphlsm/integrate: its state arrays are missing");
  inormal = atom->find_custom("sphlsm_normal", flag, cols);
  if (inormal >= 0 && (flag != 1 || cols != 3)) inormal = -1;
  // special_bonds weight 0 takes bonded pairs out of the pair list: a lattice's clamps (boundary particles
  // joined to the body) would lose their SPH interaction with it, and fix sphlsm/interface would not see them
  if (atom->molecular != Atom::ATOMIC && atom->nbonds > 0)
    for (int k = 1; k <= 3; k++)
      if (force->special_lj[k] == 0.0)
        error->all(FLERR, "Fix sphlsm/integrate: special_bonds lj weight 0 for 1-{} neighbours drops bonded pairs from "
                   "the SPH pair list; set 'special_bonds lj/coul 1 1 1' after create_bonds", k + 1);
  movebit = 0;
  if (!move_group.empty()) {
    const int igroup = group->find(move_group);
    if (igroup < 0) error->all(FLERR, "Fix sphlsm/integrate rotate/linear/wiggle: group {} does not exist", move_group);
    movebit = group->bitmask[igroup];
    // its atoms must be boundary particles: the integrator moves no others by a prescribed motion
    int bad = 0, anybad = 0;
    for (int i = 0; i < atom->nlocal; i++)
      if ((atom->mask[i] & movebit) && (!(atom->mask[i] & groupbit) || !fluid->is_boundary(atom->type[i]))) bad = 1;
    MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
    if (anybad)
      error->all(FLERR, "Fix sphlsm/integrate rotate/linear/wiggle: group {} must hold boundary particles (pair_coeff ... boundary) "
                 "of the fix's group only", move_group);
  }
  solidbit = 0;
  for (const auto &ifix : modify->get_fix_by_style("^sphlsm/solid")) solidbit |= ifix->groupbit;
  // a body may come later (read_data add between runs): until then one step for all, said once per run
  if (subcycle && !solidbit && comm->me == 0)
    error->warning(FLERR, "Fix sphlsm/integrate subcycle yes: no fix sphlsm/solid (its group is what sub-cycles) "
                   "yet: nothing sub-cycles");
  if (subcycle && !force->bond)
    error->all(FLERR, "Fix sphlsm/integrate subcycle yes needs a bond style (the lattice forces are the fast ones)");
}

/* ----------------------------------------------------------------------
   the first setup's forces (at x^0) set the first time step; later runs
   and restarts keep the one the last corrector chose, so that a run split
   in parts follows the same trajectory as in one piece
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::setup(int /*vflag*/)
{
  check_atoms();
  if (movebit) setup_motion();
  normal_t = now();    // the ghost-node vectors as they are now
  if (phase == 0 && dt_full <= 0.0) compute_dt();
  if (phase == 0 && !variable_dt) check_fixed_dt();
  if (dt_full > 0.0) set_timestep(dt_full);
  // a body may have been read in (read_data add) or changed between runs: its limit as it is now
  if (subcycle) dts[DT_SOLID] = solid_limit();
  update_nsub();
}

/* ----------------------------------------------------------------------
   every atom it moves has a mass > 0, every SPH particle a density > 0,
   both finite: else NaN positions a few steps on (a division by 0), so an
   error that names the first such atom and what to set
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::check_atoms()
{
  const double *rho = atom->dvector[irho];
  enum { MASS, DENSITY };
  const BadAtom bad = first_bad_atom(lmp, groupbit, [&](int i, double &value) {
    value = atom_mass(atom, i);
    if (!positive_finite(value)) return int(MASS);
    value = rho[i];
    return fluid->role(atom->type[i]) != phys::ROLE_NONE && !positive_finite(value) ? int(DENSITY) : -1;
  });
  if (bad.tag == 0) return;
  if (bad.what == MASS)
    error->all(FLERR, "Fix {}: atom {} (type {}) has mass {}: every atom it moves needs a mass > 0 ({})", style,
               bad.tag, bad.type, bad.value, atom->rmass_flag ?
               "per-atom masses are on, and 'mass' of a type is ignored: set them with 'set type T mass M', or for a "
               "body with fix sphlsm/solid mass lumped" : "set it with 'mass T M'");
  error->all(FLERR, "Fix {}: atom {} (type {}) has density d_rho {}: an SPH particle needs a density > 0 (set it "
             "with 'set type {} d_rho RHO', e.g. its rest density {})", style, bad.tag, bad.type, bad.value, bad.type,
             fluid->rest_density(bad.type));
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::predictor()
{
  advance<0>();
  if (subcycle) subcycle_solid<0>();
}

void FixSPHLSMIntegrate::corrector()
{
  advance<1>();
  if (subcycle) subcycle_solid<1>();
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
  const FluidModel::Results res = fluid->host_results();
  const FluidTypeProps *props = fluid->type_table();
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
  double **x0 = atom->darray[ix0];
  const double tnow = now();
  double **normal = inormal >= 0 ? atom->darray[inormal] : nullptr;
  const double turn = normal_turn(tnow);

  for (int i = 0; i < nlocal; i++) {
    if (!(amask[i] & groupbit)) continue;
    const int t = type[i];
    const bool has_rho = props[t].role != phys::ROLE_NONE;    // fluid, boundary and SPH-LSM types
    if (PHASE == 0) {
      for (int d = 0; d < 3; d++) v_n[i][d] = v[i][d];
      rho_n[i] = rho[i];
      if (has_rho) rho[i] += 0.5 * dt * res.drho[i];
    } else if (has_rho)
      rho[i] = phys::sph_density_corrector(rho_n[i], res.drho[i], rho[i], dt);
    if (has_rho) rho[i] = phys::sph_density_floor(rho[i], props[t].rho_floor);
    if (props[t].role == phys::ROLE_BOUNDARY) {    // fixed, or moved (rotate, linear, wiggle)
      if (amask[i] & movebit) {
        phys::prescribed_motion(motion, tnow - move_t0, x0[i], x[i], v[i]);
        if (normal && turn != 0.0) phys::rotate_vector(motion.a, turn, normal[i]);
      }
      continue;
    }
    if (subcycle && (amask[i] & solidbit)) continue;    // x, v: subcycle_solid()
    const double minv = 1.0 / (rmass ? rmass[i] : mass[t]);
    const double eps = props[t].role == phys::ROLE_FLUID ? epsilon_xsph : 0.0;
    for (int d = 0; d < 3; d++) {
      if (PHASE == 0) phys::sph_predict(x[i][d], v[i][d], f[i][d] * minv, res.xsph[i][d], eps, dt);
      else phys::sph_correct(x[i][d], v[i][d], v_n[i][d], f[i][d] * minv, res.xsph[i][d], eps, dt);
    }
  }
}

template void FixSPHLSMIntegrate::advance<0>();
template void FixSPHLSMIntegrate::advance<1>();

/* ----------------------------------------------------------------------
   Solid sub-cycling (multiple time stepping, as run_style respa does with
   bonds on the inner level, and SPHinXsys' dual-criteria FSI stepping).
   The solid's force splits into a fast part, the lattice (the bond style),
   and a slow part, everything else at the last force computation (fluid,
   gravity, other fixes), held over the interval.  The predictor takes the
   solid from step n to n+1/2 with the slow force at x^n, the corrector from
   step n again to n+1 with the slow force at x^{n+1/2}, both by velocity-
   Verlet sub-steps within the elastic limit (Eq. 25).  So the solid's
   momentum changes by dt F_slow^{n+1/2}, exactly what the fluid's symplectic
   corrector takes from the fluid: the exchange balances.  The fluid sees
   the solid at n+1/2 and at n+1.
------------------------------------------------------------------------- */

template <int PHASE> void FixSPHLSMIntegrate::subcycle_solid()
{
  const int m = PHASE == 0 ? (nsub + 1) / 2 : nsub;
  const double ds = (PHASE == 0 ? 0.5 * dt_full : dt_full) / m;
  sub_save();
  fast_forces();    // at x^n (predictor) or x^{n+1/2} (corrector)
  sub_split();
  if (PHASE == 1) {
    sub_restart();
    comm->forward_comm();
    fast_forces();
  }
  // velocity Verlet, a sub-step's closing half kick merged with the next one's opening half kick
  for (int k = 0; k < m; k++) {
    sub_kick_drift(k == 0 ? 0.5 * ds : ds, ds, PHASE == 0 && k == 0 ? -1 : PHASE == 0);
    comm->forward_comm();
    fast_forces();
  }
  sub_kick(0.5 * ds);
  sub_restore();
}

template void FixSPHLSMIntegrate::subcycle_solid<0>();
template void FixSPHLSMIntegrate::subcycle_solid<1>();

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::fast_forces()
{
  force->bond->compute(0, 0);
  if (force->newton_bond) comm->reverse_comm();
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::update_nsub()
{
  nsub = subcycle ? phys::lsm_substeps(dt_full, dts[DT_SOLID]) : 1;
  dts[NSUB] = nsub;
}

/* ----------------------------------------------------------------------
   the elastic limit (Eq. 25) of all sphlsm/solid fixes
------------------------------------------------------------------------- */

double FixSPHLSMIntegrate::solid_limit()
{
  double dt = BIG;
  for (const auto &ifix : modify->get_fix_by_style("^sphlsm/solid")) dt = MIN(dt, ifix->compute_scalar());
  return dt;
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::zero_lattice_forces()
{
  double **f = atom->f;
  for (const int i : sublist) f[i][0] = f[i][1] = f[i][2] = 0.0;
  if (force->newton_bond)
    for (int i = atom->nlocal; i < atom->nlocal + atom->nghost; i++) f[i][0] = f[i][1] = f[i][2] = 0.0;
}

void FixSPHLSMIntegrate::sub_save()
{
  const int nlocal = atom->nlocal;
  fsave.resize(3 * nlocal);
  fslow.resize(3 * nlocal);
  double **f = atom->f;
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < 3; d++) fsave[3 * i + d] = f[i][d];
  // atoms do not migrate within a fluid step: the sub-steps loop over this list only
  const int *type = atom->type, *amask = atom->mask;
  sublist.clear();
  for (int i = 0; i < nlocal; i++)
    if (phys::lsm_substepped(amask[i], groupbit, solidbit, fluid->is_boundary(type[i]))) sublist.push_back(i);
  zero_lattice_forces();
}

void FixSPHLSMIntegrate::sub_split()
{
  double **f = atom->f;
  for (const int i : sublist)
    for (int d = 0; d < 3; d++) fslow[3 * i + d] = fsave[3 * i + d] - f[i][d];
}

void FixSPHLSMIntegrate::sub_restart()
{
  double **x = atom->x, **v = atom->v;
  double **v_n = atom->darray[iv_n], **dx = atom->darray[idx];
  for (const int i : sublist)
    for (int d = 0; d < 3; d++) phys::lsm_restart(x[i][d], v[i][d], dx[i][d], v_n[i][d]);
  zero_lattice_forces();
}

/* ----------------------------------------------------------------------
   v += c (fslow + f)/m; with DRIFT then x += ds v (track: 1 add the drift
   to dx, -1 start dx with it, 0 leave dx) and the lattice forces zeroed
------------------------------------------------------------------------- */

template <int DRIFT> void FixSPHLSMIntegrate::kick(double c, double ds, int track)
{
  double **x = atom->x, **v = atom->v, **f = atom->f, **dx = atom->darray[idx];
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type;
  for (const int i : sublist) {
    const double minv = 1.0 / (rmass ? rmass[i] : mass[type[i]]);
    for (int d = 0; d < 3; d++) {
      phys::lsm_kick(v[i][d], fslow[3 * i + d], f[i][d], minv, c);
      if (DRIFT) phys::lsm_drift(x[i][d], dx[i][d], v[i][d], ds, track);
    }
  }
  if (DRIFT) zero_lattice_forces();
}

void FixSPHLSMIntegrate::sub_kick_drift(double c, double ds, int track)
{
  kick<1>(c, ds, track);
}

void FixSPHLSMIntegrate::sub_kick(double c)
{
  kick<0>(c, 0.0, 0);
}

void FixSPHLSMIntegrate::sub_restore()
{
  double **f = atom->f;
  for (int i = 0; i < atom->nlocal; i++)
    for (int d = 0; d < 3; d++) f[i][d] = fsave[3 * i + d];
}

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
  const FluidModel::Results res = fluid->host_results();
  const FluidTypeProps *props = fluid->type_table();
  double **f = atom->f;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *amask = atom->mask;
  const int nlocal = atom->nlocal;
  const double h = fluid->smoothing_length();
  dt_force = dt_acoustic = BIG;
  for (int i = 0; i < nlocal; i++) {
    if (!(amask[i] & groupbit) || props[type[i]].role != phys::ROLE_FLUID) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    const double acc = sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]) / m;
    dt_force = MIN(dt_force, phys::sph_dt_force(h, acc));
    dt_acoustic = MIN(dt_acoustic, phys::sph_dt_acoustic(h, res.soundspeed[i], res.viscmax[i]));
  }
}

/* ---------------------------------------------------------------------- */

double FixSPHLSMIntegrate::stable_dt(double dt_force, double dt_acoustic)
{
  const double h = fluid->smoothing_length();
  dts[DT_FORCE] = dt_force;
  dts[DT_ACOUSTIC] = dt_acoustic;
  const double nu = fluid->kinematic_viscosity();
  dts[DT_VISCOUS] = nu > 0.0 ? 0.125 * h * h / nu / cfl : BIG;    // C times this is 0.125 h^2/nu
  dts[DT_SOLID] = solid_limit();

  // sub-cycled, the solid's limit sets the sub-steps, not the step
  double dt = cfl * MIN(MIN(dts[DT_FORCE], dts[DT_ACOUSTIC]), dts[DT_VISCOUS]);
  if (!subcycle) dt = MIN(dt, dts[DT_SOLID]);
  return dt;
}

/* ----------------------------------------------------------------------
   a fixed step (dt value) is not limited: say so at the start if it is
   larger than the step dt auto would take there
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::check_fixed_dt()
{
  double mine[2], all[2];
  compute_dt_fluid(mine[0], mine[1]);
  MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MIN, world);
  const double limit = stable_dt(all[0], all[1]);
  if (dt_full > limit && comm->me == 0)
    error->warning(FLERR, "Fix sphlsm/integrate: the fixed step dt {:.6g} is larger than the stability limit {:.6g} "
                   "(cfl {} x min(force {:.6g}, acoustic {:.6g}, viscous {:.6g}){}): the run may blow up; use "
                   "'dt auto' or dt <= {:.6g}", dt_full, limit, cfl, dts[DT_FORCE], dts[DT_ACOUSTIC], dts[DT_VISCOUS],
                   subcycle ? std::string() : fmt::format(", solid {:.6g}", dts[DT_SOLID]), limit);
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::combine_dt(double dt_force, double dt_acoustic)
{
  double dt = stable_dt(dt_force, dt_acoustic);
  if (dt < dtmin)
    error->all(FLERR, "Fix sphlsm/integrate: the time step collapsed to {:.6g} (dtmin {:.6g}); limits: force {:.6g}, "
               "acoustic {:.6g}, solid {:.6g}.  Check the speed of sound, h and the initial state", dt, dtmin,
               dts[DT_FORCE], dts[DT_ACOUSTIC], dts[DT_SOLID]);
  if (dt >= BIG) dt = dt_full > 0.0 ? dt_full : update->dt * 2.0;
  dt_full = MIN(dt, dtmax);
  dts[DT_STEP] = dt_full;
  update_nsub();
}

/* ----------------------------------------------------------------------
   LAMMPS' timestep is half the symplectic step, set as fix dt/reset does
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::set_timestep(double dt)
{
  if (0.5 * dt != update->dt) set_lammps_timestep(lmp, 0.5 * dt, this);    // not this fix: reset_dt() sets dt_full
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::reset_dt()
{
  if (!variable_dt) dt_full = 2.0 * update->dt;
}

/* ----------------------------------------------------------------------
   what the pair reads: the XSPH coefficient (it sums XSPH if it is > 0)
------------------------------------------------------------------------- */

void *FixSPHLSMIntegrate::extract(const char *str, int &dim)
{
  dim = 0;
  if (strcmp(str, FluidModel::XSPH_NAME) == 0) return &epsilon_xsph;
  if (strcmp(str, FluidModel::PHASE_NAME) == 0) return &phase;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double FixSPHLSMIntegrate::compute_scalar()
{
  return dt_full;
}

/* ----------------------------------------------------------------------
   1 dt (full symplectic step), 2 force limit, 3 acoustic/viscous limit,
   4 laminar diffusion limit / C, 5 elastic limit (all before the factor C),
   6 solid sub-steps per step (1 without subcycle)
------------------------------------------------------------------------- */

double FixSPHLSMIntegrate::compute_vector(int n)
{
  return dts[n];
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::write_restart(FILE *fp)
{
  double list[5] = {0.0, 0.0, double(phase), dt_full, move_t0};
  restart_list_header(list, RESTART_VERSION);
  if (comm->me == 0) {
    const int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 5, fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMIntegrate::restart(char *buf)
{
  const auto *list = (double *) buf;
  check_restart_list(error, list, RESTART_VERSION, fmt::format("Fix {} {}", style, id));
  phase = static_cast<int>(list[2]);
  dt_full = list[3];
  move_t0 = list[4];
}

/* ----------------------------------------------------------------------
   boundary mdbc's ghost-node vectors of the rotating group: the angle
   they turn by from when they last held to tnow (both forms of advance)
------------------------------------------------------------------------- */

double FixSPHLSMIntegrate::normal_turn(double tnow)
{
  double theta1, theta0, w;
  phys::rotation_angle(motion.omega, motion.spinup, tnow - move_t0, theta1, w);
  phys::rotation_angle(motion.omega, motion.spinup, normal_t - move_t0, theta0, w);
  normal_t = tnow;
  return theta1 - theta0;
}

/* ----------------------------------------------------------------------
   simulation time at the end of the current LAMMPS step (final_integrate
   comes after the step's ntimestep++)
------------------------------------------------------------------------- */

double FixSPHLSMIntegrate::now() const
{
  return step_end_time(update);
}

/* ----------------------------------------------------------------------
   the motion's origin: the positions at the first setup (a restart keeps
   them and the time); the velocities of the moved particles from the start
------------------------------------------------------------------------- */

void FixSPHLSMIntegrate::setup_motion()
{
  double **x = atom->x, **v = atom->v, **x0 = atom->darray[ix0];
  const int *amask = atom->mask;
  const bool origin = move_t0 < 0.0;
  if (origin) move_t0 = now();
  const double t = now() - move_t0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(amask[i] & movebit)) continue;
    if (origin)
      for (int d = 0; d < 3; d++) x0[i][d] = x[i][d];
    phys::prescribed_motion(motion, t, x0[i], x[i], v[i]);
  }
}

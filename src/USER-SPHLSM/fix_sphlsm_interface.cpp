/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The seed's coupling (section III-D, Fig. 2): before every force
   computation an LSM particle within the kernel support 2h of an SPH
   particle becomes an SPH-LSM particle, and back when none is in reach.
   Identities are atom types (one LSM and one SPH-LSM type per material), so
   pair_style sphlsm/fluid's roles are the interaction matrix; the pair's
   own neighbour list is used, ghosts get the new types by a forward comm.
------------------------------------------------------------------------- */

#include "fix_sphlsm_interface.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"

#include "sphlsm_physics.h"
#include "sphlsm_util.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace SPHLSM_NS;

/* ----------------------------------------------------------------------
   fix ID group sphlsm/interface Tlsm Tsphlsm [Tlsm Tsphlsm ...] [near sph|fluid]
------------------------------------------------------------------------- */

FixSPHLSMInterface::FixSPHLSMInterface(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), trigger_boundary(1), cutsq(0.0), fluid(nullptr), list(nullptr)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix sphlsm/interface", error);
  to_sphlsm.assign(atom->ntypes + 1, 0);
  to_lsm.assign(atom->ntypes + 1, 0);
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "near") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/interface near", error);
      if (strcmp(arg[iarg + 1], "sph") == 0) trigger_boundary = 1;
      else if (strcmp(arg[iarg + 1], "fluid") == 0) trigger_boundary = 0;
      else error->all(FLERR, iarg + 1, "Fix sphlsm/interface near must be 'sph' or 'fluid', got {}", arg[iarg + 1]);
      iarg += 2;
      continue;
    }
    if (iarg + 2 > narg)
      error->all(FLERR, iarg, "Fix sphlsm/interface needs types in pairs (LSM type, SPH-LSM type), got a lone {}", arg[iarg]);
    const int tl = utils::inumeric(FLERR, arg[iarg], false, lmp);
    const int ts = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
    for (const int t : {tl, ts})
      if (t < 1 || t > atom->ntypes) error->all(FLERR, iarg, "Fix sphlsm/interface atom type {} out of range 1-{}", t, atom->ntypes);
    if (tl == ts || to_sphlsm[tl] || to_lsm[tl] || to_sphlsm[ts] || to_lsm[ts])
      error->all(FLERR, iarg, "Fix sphlsm/interface: types {} and {} must be distinct and used once", tl, ts);
    to_sphlsm[tl] = ts;
    to_lsm[ts] = tl;
    iarg += 2;
  }
  vector_flag = 1;
  size_vector = NCOUNT;
  global_freq = 1;
  extvector = 1;
  comm_forward = 1;
  for (double &c : counts) c = 0.0;
}

/* ---------------------------------------------------------------------- */

int FixSPHLSMInterface::setmask()
{
  return PRE_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMInterface::init()
{
  fluid = find_fluid_model(lmp);
  if (!fluid) error->all(FLERR, "Fix sphlsm/interface requires pair_style sphlsm/fluid");
  if (!atom->rmass_flag)
    error->all(FLERR, "Fix sphlsm/interface requires per-atom masses (fix property/atom rmass, or an atom style "
                      "with rmass): per-type masses would change with the identity");
  const LatticeModel *spring = find_lattice_model(lmp);
  for (int t = 1; t <= atom->ntypes; t++) {
    if (to_sphlsm[t] && fluid->role(t) != phys::ROLE_NONE)
      error->all(FLERR, "Fix sphlsm/interface: LSM type {} must have no SPH properties in pair_coeff", t);
    if (to_lsm[t] && fluid->role(t) != phys::ROLE_SOLID)
      error->all(FLERR, "Fix sphlsm/interface: SPH-LSM type {} needs 'pair_coeff {} {} rho0 c0 solid rho_s'", t, t, t);
    if (to_sphlsm[t] && spring && !spring->same_material(t, to_sphlsm[t]))
      error->all(FLERR, "Fix sphlsm/interface: LSM type {} and SPH-LSM type {} must share one material in fix sphlsm/solid", t, to_sphlsm[t]);
  }
  const double h = fluid->smoothing_length();
  cutsq = 4.0 * h * h;
  // a full list of its own (a copy of the pair's when that is full): the pair's may be half
  if (!kokkosable) neighbor->add_request(this, NeighConst::REQ_FULL);
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMInterface::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMInterface::setup_pre_force(int vflag)
{
  check_density();
  pre_force(vflag);
}

/* ----------------------------------------------------------------------
   a solid particle enters SPH with the density it carries in d_rho
------------------------------------------------------------------------- */

void FixSPHLSMInterface::check_density()
{
  sync_host_for_check();
  const double *rho = atom->dvector[fluid->density_index()];
  const int *type = atom->type;
  const int *amask = atom->mask;
  int bad = 0, badtype = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const int t = type[i];
    if ((amask[i] & groupbit) && (to_sphlsm[t] || to_lsm[t]) && !(rho[i] > 0.0)) {
      bad = 1;
      badtype = t;
    }
  }
  int any = 0;
  MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, world);
  if (any) {
    int t = 0;
    MPI_Allreduce(&badtype, &t, 1, MPI_INT, MPI_MAX, world);
    const int ts = to_sphlsm[t] ? to_sphlsm[t] : t;
    error->all(FLERR, "Fix sphlsm/interface: solid atoms of type {} have d_rho <= 0; give them the rest density of "
                      "their SPH-LSM type {} (e.g. 'set type {} d_rho {}')", t, ts, t, fluid->rest_density(ts));
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMInterface::pre_force(int /*vflag*/)
{
  reassign();
  count();
}

/* ---------------------------------------------------------------------- */

int FixSPHLSMInterface::triggers(int role) const
{
  return role == phys::ROLE_FLUID || (trigger_boundary && role == phys::ROLE_BOUNDARY);
}

/* ----------------------------------------------------------------------
   a full list: every owned solid atom looks for an SPH particle
   within 2h among its own neighbours; owned atoms are retyped, ghosts get
   the new types by a forward communication
------------------------------------------------------------------------- */

void FixSPHLSMInterface::reassign()
{
  double **x = atom->x;
  int *type = atom->type;
  const int *amask = atom->mask;
  const int nlocal = atom->nlocal;
  const FluidTypeProps *props = fluid->type_table();
  near.assign(nlocal, 0);

  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int ti = type[i];
    if (!(to_sphlsm[ti] || to_lsm[ti])) continue;
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!triggers(props[type[j]].role)) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      if (dx * dx + dy * dy + dz * dz < cutsq) {
        near[i] = 1;
        break;
      }
    }
  }

  for (int i = 0; i < nlocal; i++) {
    if (!(amask[i] & groupbit)) continue;
    const int t = type[i];
    if (near[i] && to_sphlsm[t]) type[i] = to_sphlsm[t];
    else if (!near[i] && to_lsm[t]) type[i] = to_lsm[t];
  }
  comm->forward_comm(this);
}

/* ----------------------------------------------------------------------
   identities in the group: fluid, boundary, LSM, SPH-LSM
------------------------------------------------------------------------- */

void FixSPHLSMInterface::count()
{
  double mine[NCOUNT] = {0.0, 0.0, 0.0, 0.0};
  const int *type = atom->type;
  const int *amask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(amask[i] & groupbit)) continue;
    const int t = type[i];
    if (to_sphlsm[t]) mine[NLSM] += 1.0;
    else if (to_lsm[t]) mine[NSPHLSM] += 1.0;
    else if (fluid->role(t) == phys::ROLE_FLUID) mine[NFLUID] += 1.0;
    else if (fluid->role(t) == phys::ROLE_BOUNDARY) mine[NBOUNDARY] += 1.0;
  }
  MPI_Allreduce(mine, counts, NCOUNT, MPI_DOUBLE, MPI_SUM, world);
}

/* ---------------------------------------------------------------------- */

double FixSPHLSMInterface::compute_vector(int n)
{
  return counts[n];
}

/* ---------------------------------------------------------------------- */

int FixSPHLSMInterface::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  const int *type = atom->type;
  for (int i = 0; i < n; i++) buf[i] = type[list[i]];
  return n;
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMInterface::unpack_forward_comm(int n, int first, double *buf)
{
  int *type = atom->type;
  for (int i = 0; i < n; i++) type[first + i] = static_cast<int>(buf[i]);
}


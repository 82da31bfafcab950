/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Probes of an SPH fluid, as DualSPHysics' MeasureTool: pressure at points
   (Shepard-normalised kernel interpolation of the fluid particles'
   pressures, with the kernel sum sum_b (m_b/rho_b) W beside it; no water,
   NaN, where that sum is below the threshold), at wall points (the same of
   the boundary particles: a wall sensor, as English et al. 2022 read
   pressures on mDBC walls; no threshold) and the height of the free
   surface along vertical lines (the highest point where the kernel sum
   reaches the threshold, 0.5 by default), written to a file every N steps.
------------------------------------------------------------------------- */

#include "fix_sphlsm_probe.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include "sphlsm_physics.h"
#include "sphlsm_util.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace SPHLSM_NS;

/* ----------------------------------------------------------------------
   fix ID group sphlsm/probe N file F [point x y z]... [wall x y z]... [height x y]...
       [zrange zmin zmax] [threshold t]
------------------------------------------------------------------------- */

FixSPHLSMProbe::FixSPHLSMProbe(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), zmin(0.0), zmax(1.0), threshold(0.5), fp(nullptr), fluid(nullptr)
{
  if (narg < 6) utils::missing_cmd_args(FLERR, "fix sphlsm/probe", error);
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, 3, "Fix sphlsm/probe interval must be > 0, got {}", nevery);
  const int dim = domain->dimension;
  int iarg = 4;
  bool have_range = false;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "file") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/probe file", error);
      filename = arg[iarg + 1];
      iarg += 2;
    } else if (strcmp(arg[iarg], "point") == 0 || strcmp(arg[iarg], "wall") == 0) {
      if (iarg + 1 + dim > narg) utils::missing_cmd_args(FLERR, fmt::format("fix sphlsm/probe {}", arg[iarg]), error);
      Point p = {{0.0, 0.0, 0.0}, strcmp(arg[iarg], "wall") == 0 ? 1 : 0};
      for (int d = 0; d < dim; d++) p.x[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      points.push_back(p);
      iarg += 1 + dim;
    } else if (strcmp(arg[iarg], "height") == 0) {
      if (iarg + dim > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/probe height", error);
      Point p = {{0.0, 0.0, 0.0}, 0};
      for (int d = 0; d < dim - 1; d++) p.x[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      lines.push_back(p);
      iarg += dim;
    } else if (strcmp(arg[iarg], "zrange") == 0) {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/probe zrange", error);
      zmin = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      zmax = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (zmax <= zmin) error->all(FLERR, iarg + 2, "Fix sphlsm/probe zrange needs zmin < zmax, got {} {}", zmin, zmax);
      have_range = true;
      iarg += 3;
    } else if (strcmp(arg[iarg], "threshold") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix sphlsm/probe threshold", error);
      threshold = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (threshold <= 0.0 || threshold >= 1.0)
        error->all(FLERR, iarg + 1, "Fix sphlsm/probe threshold must be in (0, 1), got {}", threshold);
      iarg += 2;
    } else
      error->all(FLERR, iarg, "Unknown fix sphlsm/probe keyword {}", arg[iarg]);
  }
  if (points.empty() && lines.empty()) error->all(FLERR, "Fix sphlsm/probe needs at least one 'point', 'wall' or 'height'");
  if (!lines.empty() && !have_range) {
    const int up = dim - 1;
    zmin = domain->boxlo[up];
    zmax = domain->boxhi[up];
  }
  values.assign(2 * points.size() + lines.size(), 0.0);    // pressures, heights, the pressures' kernel sums
  vector_flag = 1;
  size_vector = values.size();
  global_freq = nevery;
  extvector = 0;

  if (comm->me == 0 && !filename.empty()) {
    fp = fopen(filename.c_str(), "w");
    if (!fp) error->one(FLERR, "Fix sphlsm/probe cannot open file {}: {}", filename, utils::getsyserror());
    fprintf(fp, "# fix sphlsm/probe %s: time, pressure at", id);
    for (const auto &p : points) fprintf(fp, " %s(%g %g %g)", p.wall ? "wall" : "", p.x[0], p.x[1], p.x[2]);
    fprintf(fp, ", free-surface height at");
    for (const auto &p : lines) fprintf(fp, " (%g %g)", p.x[0], p.x[1]);
    fprintf(fp, ", kernel sum at each pressure point (of the boundary particles at wall points); pressure nan: "
                "kernel sum below %g, no water (not at wall points)\n", threshold);
  }
}

/* ---------------------------------------------------------------------- */

FixSPHLSMProbe::~FixSPHLSMProbe()
{
  if (fp) fclose(fp);
}

/* ---------------------------------------------------------------------- */

int FixSPHLSMProbe::setmask()
{
  return END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMProbe::init()
{
  fluid = find_fluid_model(lmp);
  if (!fluid) error->all(FLERR, "Fix sphlsm/probe requires pair_style sphlsm/fluid");
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMProbe::setup(int /*vflag*/)
{
  end_of_step();
}

/* ---------------------------------------------------------------------- */

void FixSPHLSMProbe::end_of_step()
{
  sample();
  if (fp) {
    fprintf(fp, "%.10g", update->atime + (update->ntimestep - update->atimestep) * update->dt);
    for (const double v : values) fprintf(fp, " %.10g", v);
    fprintf(fp, "\n");
    fflush(fp);
  }
}

/* ----------------------------------------------------------------------
   kernel sums of the local fluid particles of the group, reduced over ranks
------------------------------------------------------------------------- */

void FixSPHLSMProbe::sample()
{
  sync_host();
  double **x = atom->x;
  const double *rho = atom->dvector[fluid->density_index()];
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *amask = atom->mask;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension, up = dim - 1;
  const double h = fluid->smoothing_length(), support = 2.0 * h;
  const int kernel = fluid->kernel_type();
  const FluidTypeProps *props = fluid->type_table();

  // pressure probes: sum_b V_b p_b W / sum_b V_b W
  const int np = points.size(), nl = lines.size();
  const double dz = 0.25 * h;
  const int nz = static_cast<int>((zmax - zmin) / dz) + 1;
  std::vector<double> sums(2 * np + nl * nz, 0.0), all(sums.size());
  for (int i = 0; i < nlocal; i++) {
    const int role = props[type[i]].role;
    if (!(amask[i] & groupbit) || (role != phys::ROLE_FLUID && role != phys::ROLE_BOUNDARY)) continue;
    const double vol = (rmass ? rmass[i] : mass[type[i]]) / rho[i];
    const int t = type[i];
    for (int n = 0; n < np; n++) {
      if (points[n].wall != (role == phys::ROLE_BOUNDARY)) continue;    // wall points: boundary particles only
      const double dx = x[i][0] - points[n].x[0], dy = x[i][1] - points[n].x[1];
      const double dzp = dim == 3 ? x[i][2] - points[n].x[2] : 0.0;
      const double r = sqrt(dx * dx + dy * dy + dzp * dzp);
      if (r >= support) continue;
      const double w = vol * phys::sph_kernel(kernel, dim, r, h).w;
      sums[2 * n] += w * phys::tait_pressure(rho[i], props[t].rho0, props[t].c0, props[t].gamma);
      sums[2 * n + 1] += w;
    }
    if (role != phys::ROLE_FLUID) continue;
    for (int n = 0; n < nl; n++) {
      const double dx = x[i][0] - lines[n].x[0];
      const double dy = dim == 3 ? x[i][1] - lines[n].x[1] : 0.0;
      const double rh2 = dx * dx + dy * dy;
      if (rh2 >= support * support) continue;
      const int k0 = MAX(0, static_cast<int>((x[i][up] - support - zmin) / dz));
      const int k1 = MIN(nz - 1, static_cast<int>((x[i][up] + support - zmin) / dz) + 1);
      for (int k = k0; k <= k1; k++) {
        const double dv = x[i][up] - (zmin + k * dz);
        const double r = sqrt(rh2 + dv * dv);
        if (r < support) sums[2 * np + n * nz + k] += vol * phys::sph_kernel(kernel, dim, r, h).w;
      }
    }
  }
  MPI_Allreduce(sums.data(), all.data(), sums.size(), MPI_DOUBLE, MPI_SUM, world);
  // below the threshold the point is not in water: a Shepard sum of one or two edge particles is no pressure
  for (int n = 0; n < np; n++) {
    const bool read = points[n].wall ? all[2 * n + 1] > 0.0 : all[2 * n + 1] >= threshold;
    values[n] = read ? all[2 * n] / all[2 * n + 1] : std::nan("");
    values[np + nl + n] = all[2 * n + 1];
  }
  for (int n = 0; n < nl; n++) {
    double height = zmin;
    for (int k = nz - 1; k >= 0; k--)
      if (all[2 * np + n * nz + k] >= threshold) {
        // linear interpolation to the threshold between k and k + 1
        const double s0 = all[2 * np + n * nz + k], s1 = k + 1 < nz ? all[2 * np + n * nz + k + 1] : 0.0;
        height = zmin + (k + (s0 - threshold) / (s0 - s1)) * dz;
        break;
      }
    values[np + n] = height;
  }
}

/* ---------------------------------------------------------------------- */

double FixSPHLSMProbe::compute_vector(int n)
{
  return values[n];
}

/* ----------------------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Kokkos form of fix sphlsm/integrate: the same predictor and corrector
   (sphlsm_physics.h) as device loops.
------------------------------------------------------------------------- */

#include "fix_sphlsm_integrate_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "error.h"
#include "force.h"

#include "sphlsm_physics.h"

using namespace LAMMPS_NS;
using namespace SPHLSM_NS;

static constexpr uint64_t READ = X_MASK | V_MASK | F_MASK | TYPE_MASK | MASK_MASK | RMASS_MASK | DVECTOR_MASK | DARRAY_MASK;
static constexpr uint64_t WRITTEN = X_MASK | V_MASK | DVECTOR_MASK | DARRAY_MASK;

/* ---------------------------------------------------------------------- */

template <class DeviceType>
FixSPHLSMIntegrateKokkos<DeviceType>::FixSPHLSMIntegrateKokkos(LAMMPS *lmp, int narg, char **arg) :
    FixSPHLSMIntegrate(lmp, narg, arg), kfluid(nullptr)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = READ;
  datamask_modify = WRITTEN;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::init()
{
  atomKK->sync(Host, TYPE_MASK | MASK_MASK);    // the motion group's check reads them
  FixSPHLSMIntegrate::init();
  kfluid = dynamic_cast<FluidModelKokkos<DeviceType> *>(fluid);
  if (!kfluid)
    error->all(FLERR, "Fix sphlsm/integrate/kk requires pair_style sphlsm/fluid/kk (run with -sf kk, or use the plain fix)");
}

/* ----------------------------------------------------------------------
   the plain fix's setup sets the motion's origin and velocities on the host
------------------------------------------------------------------------- */

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::setup(int vflag)
{
  atomKK->sync(Host, TYPE_MASK | MASK_MASK | TAG_MASK | RMASS_MASK | DVECTOR_MASK);    // check_atoms
  if (movebit) atomKK->sync(Host, X_MASK | V_MASK | MASK_MASK | DARRAY_MASK);
  FixSPHLSMIntegrate::setup(vflag);
  if (movebit) atomKK->modified(Host, X_MASK | V_MASK | DARRAY_MASK);
}

/* ----------------------------------------------------------------------
   PHASE 0: predictor, PHASE 1: corrector (see the plain fix for the equations)
------------------------------------------------------------------------- */

template <class DeviceType> template <int PHASE> void FixSPHLSMIntegrateKokkos<DeviceType>::advance_kk()
{
  atomKK->sync(execution_space, READ);
  auto x = atomKK->k_x.view<DeviceType>();
  auto v = atomKK->k_v.view<DeviceType>();
  auto f = atomKK->k_f.view<DeviceType>();
  auto type = atomKK->k_type.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mass = atomKK->k_mass.view<DeviceType>();
  auto dvector = atomKK->k_dvector.view<DeviceType>();
  auto v_n = atomKK->k_darray.view_host()(iv_n).k_view.template view<DeviceType>();
  auto x0 = atomKK->k_darray.view_host()(ix0).k_view.template view<DeviceType>();
  const phys::Motion<double> mot = motion;
  const double tmot = now() - move_t0;
  // boundary mdbc's ghost-node vectors turn with a rotation (an empty view: none)
  decltype(x0) normal;
  if (inormal >= 0) normal = atomKK->k_darray.view_host()(inormal).k_view.template view<DeviceType>();
  const double turn = normal_turn(now());
  const int rbit = movebit;
  const FluidResultsKokkos<DeviceType> res = kfluid->device_results();
  auto drho = res.drho;
  auto xsph = res.xsph;
  auto props = res.props;
  const int ir = irho, irn = irho_n, rmass_flag = atom->rmass_flag, bit = groupbit;
  const int subbit = subcycle ? solidbit : 0;
  const double dt = dt_full, eps_xsph = epsilon_xsph;

  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, atom->nlocal), KOKKOS_LAMBDA(const int i) {
    if (!(mask(i) & bit)) return;
    const auto &p = props(type(i));
    const bool has_rho = p.role != phys::ROLE_NONE;    // fluid, boundary and SPH-LSM types
    if (PHASE == 0) {
      for (int d = 0; d < 3; d++) v_n(i, d) = v(i, d);
      dvector(irn, i) = dvector(ir, i);
      if (has_rho) dvector(ir, i) += 0.5 * dt * drho(i);
    } else if (has_rho)
      dvector(ir, i) = phys::sph_density_corrector(double(dvector(irn, i)), drho(i), double(dvector(ir, i)), dt);
    if (has_rho) dvector(ir, i) = phys::sph_density_floor(double(dvector(ir, i)), p.rho_floor);
    if (p.role == phys::ROLE_BOUNDARY) {    // fixed, or moved (rotate, linear, wiggle)
      if (mask(i) & rbit) {
        const double r0[3] = {x0(i, 0), x0(i, 1), x0(i, 2)};
        double r[3], w[3];
        phys::prescribed_motion(mot, tmot, r0, r, w);
        for (int d = 0; d < 3; d++) {
          x(i, d) = r[d];
          v(i, d) = w[d];
        }
        if (normal.extent(0) > 0 && turn != 0.0) {
          double n[3] = {normal(i, 0), normal(i, 1), normal(i, 2)};
          phys::rotate_vector(mot.a, turn, n);
          for (int d = 0; d < 3; d++) normal(i, d) = n[d];
        }
      }
      return;
    }
    if (mask(i) & subbit) return;    // x, v: subcycle_solid()
    const double minv = 1.0 / (rmass_flag ? double(rmass(i)) : double(mass(type(i))));
    const double eps = p.role == phys::ROLE_FLUID ? eps_xsph : 0.0;
    for (int d = 0; d < 3; d++) {
      if (PHASE == 0) phys::sph_predict(x(i, d), v(i, d), double(f(i, d)) * minv, xsph(i, d), eps, dt);
      else phys::sph_correct(x(i, d), v(i, d), v_n(i, d), double(f(i, d)) * minv, xsph(i, d), eps, dt);
    }
  });
  atomKK->modified(execution_space, WRITTEN);
}

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::predictor()
{
  advance_kk<0>();
  if (subcycle) subcycle_solid<0>();
}

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::corrector()
{
  advance_kk<1>();
  if (subcycle) subcycle_solid<1>();
}

/* ----------------------------------------------------------------------
   the per-atom loops of the solid sub-cycling (the algorithm: the plain
   fix's subcycle_solid) on the device
------------------------------------------------------------------------- */

template <class DeviceType> int FixSPHLSMIntegrateKokkos<DeviceType>::nlattice() const
{
  return nsublist + (force->newton_bond ? atom->nghost : 0);
}

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::sub_save()
{
  atomKK->sync(execution_space, F_MASK | TYPE_MASK | MASK_MASK);
  const int nlocal = atom->nlocal;
  if ((int) d_fsave.extent(0) < nlocal) {
    d_fsave = Kokkos::View<double *[3], DeviceType>("sphlsm/integrate:fsave", nlocal);
    d_fslow = Kokkos::View<double *[3], DeviceType>("sphlsm/integrate:fslow", nlocal);
    d_sublist = Kokkos::View<int *, DeviceType>("sphlsm/integrate:sublist", nlocal);
  }
  auto f = atomKK->k_f.view<DeviceType>();
  auto fs = d_fsave;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nlocal), KOKKOS_LAMBDA(const int i) {
    for (int d = 0; d < 3; d++) fs(i, d) = f(i, d);
  });
  // atoms do not migrate within a fluid step: the sub-steps loop over this list only
  auto type = atomKK->k_type.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  auto props = kfluid->device_results().props;
  auto list = d_sublist;
  const int bit = groupbit, sbit = solidbit;
  int n = 0;
  Kokkos::parallel_scan(
      Kokkos::RangePolicy<DeviceType>(0, nlocal),
      KOKKOS_LAMBDA(const int i, int &k, const bool final) {
        if (!phys::lsm_substepped(mask(i), bit, sbit, props(type(i)).role == phys::ROLE_BOUNDARY)) return;
        if (final) list(k) = i;
        k++;
      },
      n);
  nsublist = n;
  const int ns = nsublist, nlocal_ = nlocal;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nlattice()), KOKKOS_LAMBDA(const int ii) {
    const int i = ii < ns ? list(ii) : nlocal_ + ii - ns;
    for (int d = 0; d < 3; d++) f(i, d) = 0.0;
  });
  atomKK->modified(execution_space, F_MASK);
}

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::sub_split()
{
  atomKK->sync(execution_space, F_MASK);
  auto f = atomKK->k_f.view<DeviceType>();
  auto fs = d_fsave;
  auto fl = d_fslow;
  auto list = d_sublist;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nsublist), KOKKOS_LAMBDA(const int ii) {
    const int i = list(ii);
    for (int d = 0; d < 3; d++) fl(i, d) = fs(i, d) - f(i, d);
  });
}

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::sub_restore()
{
  atomKK->sync(execution_space, F_MASK);
  auto f = atomKK->k_f.view<DeviceType>();
  auto fs = d_fsave;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, atom->nlocal), KOKKOS_LAMBDA(const int i) {
    for (int d = 0; d < 3; d++) f(i, d) = fs(i, d);
  });
  atomKK->modified(execution_space, F_MASK);
}

/* ----------------------------------------------------------------------
   one kernel each: the sub-stepped atoms' update and the lattice forces
   zeroed (index ii below nsublist: a sub-stepped atom; above: a ghost)
------------------------------------------------------------------------- */

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::sub_restart()
{
  atomKK->sync(execution_space, X_MASK | V_MASK | F_MASK | DARRAY_MASK);
  auto x = atomKK->k_x.view<DeviceType>();
  auto v = atomKK->k_v.view<DeviceType>();
  auto f = atomKK->k_f.view<DeviceType>();
  auto v_n = atomKK->k_darray.view_host()(iv_n).k_view.template view<DeviceType>();
  auto dx = atomKK->k_darray.view_host()(idx).k_view.template view<DeviceType>();
  auto list = d_sublist;
  const int ns = nsublist, nlocal = atom->nlocal;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nlattice()), KOKKOS_LAMBDA(const int ii) {
    const int i = ii < ns ? list(ii) : nlocal + ii - ns;
    if (ii < ns)
      for (int d = 0; d < 3; d++) phys::lsm_restart(x(i, d), v(i, d), double(dx(i, d)), double(v_n(i, d)));
    for (int d = 0; d < 3; d++) f(i, d) = 0.0;
  });
  atomKK->modified(execution_space, X_MASK | V_MASK | F_MASK);
}

template <class DeviceType>
void FixSPHLSMIntegrateKokkos<DeviceType>::sub_kick_drift(double c, double ds, int track)
{
  atomKK->sync(execution_space, X_MASK | V_MASK | F_MASK | TYPE_MASK | RMASS_MASK | DARRAY_MASK);
  auto x = atomKK->k_x.view<DeviceType>();
  auto v = atomKK->k_v.view<DeviceType>();
  auto f = atomKK->k_f.view<DeviceType>();
  auto type = atomKK->k_type.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mass = atomKK->k_mass.view<DeviceType>();
  auto dx = atomKK->k_darray.view_host()(idx).k_view.template view<DeviceType>();
  auto fl = d_fslow;
  auto list = d_sublist;
  const int rmass_flag = atom->rmass_flag, ns = nsublist, nlocal = atom->nlocal;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nlattice()), KOKKOS_LAMBDA(const int ii) {
    const int i = ii < ns ? list(ii) : nlocal + ii - ns;
    if (ii < ns) {
      const double minv = 1.0 / (rmass_flag ? double(rmass(i)) : double(mass(type(i))));
      for (int d = 0; d < 3; d++) {
        phys::lsm_kick(v(i, d), fl(i, d), double(f(i, d)), minv, c);
        phys::lsm_drift(x(i, d), dx(i, d), double(v(i, d)), ds, track);
      }
    }
    for (int d = 0; d < 3; d++) f(i, d) = 0.0;
  });
  atomKK->modified(execution_space, X_MASK | V_MASK | F_MASK | (track ? DARRAY_MASK : 0));
}

template <class DeviceType> void FixSPHLSMIntegrateKokkos<DeviceType>::sub_kick(double c)
{
  atomKK->sync(execution_space, V_MASK | F_MASK | TYPE_MASK | RMASS_MASK);
  auto v = atomKK->k_v.view<DeviceType>();
  auto f = atomKK->k_f.view<DeviceType>();
  auto type = atomKK->k_type.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mass = atomKK->k_mass.view<DeviceType>();
  auto fl = d_fslow;
  auto list = d_sublist;
  const int rmass_flag = atom->rmass_flag;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nsublist), KOKKOS_LAMBDA(const int ii) {
    const int i = list(ii);
    const double minv = 1.0 / (rmass_flag ? double(rmass(i)) : double(mass(type(i))));
    for (int d = 0; d < 3; d++) phys::lsm_kick(v(i, d), fl(i, d), double(f(i, d)), minv, c);
  });
  atomKK->modified(execution_space, V_MASK);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType>
void FixSPHLSMIntegrateKokkos<DeviceType>::compute_dt_fluid(double &dt_force, double &dt_acoustic)
{
  atomKK->sync(execution_space, F_MASK | TYPE_MASK | MASK_MASK | RMASS_MASK);
  auto f = atomKK->k_f.view<DeviceType>();
  auto type = atomKK->k_type.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mass = atomKK->k_mass.view<DeviceType>();
  const FluidResultsKokkos<DeviceType> res = kfluid->device_results();
  auto cs = res.soundspeed;
  auto vmax = res.viscmax;
  auto props = res.props;
  const int rmass_flag = atom->rmass_flag, bit = groupbit;
  const double h = fluid->smoothing_length();
  dt_force = dt_acoustic = BIG;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, atom->nlocal),
      KOKKOS_LAMBDA(const int i, double &tf) {
        const auto &p = props(type(i));
        if (!(mask(i) & bit) || p.role != phys::ROLE_FLUID) return;
        const double m = rmass_flag ? double(rmass(i)) : double(mass(type(i)));
        const double acc = phys::math::sqrt(double(f(i, 0) * f(i, 0) + f(i, 1) * f(i, 1) + f(i, 2) * f(i, 2))) / m;
        const double t = phys::sph_dt_force(h, acc);
        tf = t < tf ? t : tf;
      },
      Kokkos::Min<double>(dt_force));
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, atom->nlocal),
      KOKKOS_LAMBDA(const int i, double &ta) {
        const auto &p = props(type(i));
        if (!(mask(i) & bit) || p.role != phys::ROLE_FLUID) return;
        const double t = phys::sph_dt_acoustic(h, cs(i), vmax(i));
        ta = t < ta ? t : ta;
      },
      Kokkos::Min<double>(dt_acoustic));
}

namespace LAMMPS_NS {
template class FixSPHLSMIntegrateKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixSPHLSMIntegrateKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS

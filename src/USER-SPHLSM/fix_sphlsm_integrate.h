/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphlsm/integrate,FixSPHLSMIntegrate);
// clang-format on
#else

#ifndef LMP_FIX_SPHLSM_INTEGRATE_H
#define LMP_FIX_SPHLSM_INTEGRATE_H

#include "fix.h"
#include "sphlsm_model.h"
#include "sphlsm_physics.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixSPHLSMIntegrate : public Fix {
 public:
  FixSPHLSMIntegrate(class LAMMPS *, int, char **);
  ~FixSPHLSMIntegrate() override;
  void post_constructor() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void final_integrate() override;
  void end_of_step() override;
  double compute_scalar() override;
  void *extract(const char *, int &) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void reset_dt() override;

  enum { DT_STEP, DT_FORCE, DT_ACOUSTIC, DT_VISCOUS, DT_SOLID, NSUB, NDT };
  static constexpr int RESTART_VERSION = 2;    // sphlsm_restart.h; 1: phase, dt, motion origin without a header

 protected:
  double epsilon_xsph;       // XSPH coefficient
  double cfl;                // Courant number C of seed section III-D
  int variable_dt;           // 1: time step from the criteria every step
  double dt_full;            // the symplectic step (LAMMPS' timestep is half of it)
  double dtmin, dtmax;
  int phase;                 // 0: the next force computation is the predictor's, 1: the corrector's
  double dts[NDT];           // last time-step criteria
  std::string id_state;      // fix property/atom with rho^n, v^n and the solid's predictor displacement
  int irho, irho_n, iv_n, idx;
  SPHLSM_NS::FluidModel *fluid;    // pair_style sphlsm/fluid, read only
  int subcycle;              // 1: the solid takes elastic sub-steps within the fluid step
  int solidbit;              // atoms of the sphlsm/solid fixes' groups
  int nsub;                  // sub-steps per symplectic step
  // prescribed motion of a group of boundary particles (rotate, linear, wiggle keywords)
  int movebit;               // its group's bit, 0: none
  std::string move_group;    // the group of the prescribed motion (rotate, linear, wiggle)
  SPHLSM_NS::phys::Motion<double> motion;
  double move_t0;            // simulation time of its origin (< 0: not yet set)
  int ix0;                   // per-atom positions at the origin
  int inormal;               // boundary mdbc's ghost-node vectors (d2_sphlsm_normal), turned with a rotation; -1: none
  double normal_t;           // simulation time at which they hold
  double normal_turn(double tnow);    // the angle they turn by to hold at tnow (then they hold there)
  double now() const;        // simulation time at the end of the current LAMMPS step
  void setup_motion();
  void check_atoms();

  virtual void predictor();
  virtual void corrector();
  template <int PHASE> void advance();

  // solid sub-cycling: the algorithm once (subcycle_solid), its per-atom loops virtual, each one pass over the
  // atoms (one kernel in the /kk form); "f = 0": where the lattice forces that the sub-steps read are summed,
  // the sub-stepped atoms and, with newton_bond, the ghosts (their forces go home by reverse comm)
  template <int PHASE> void subcycle_solid();
  void fast_forces();
  void update_nsub();
  double solid_limit();
  virtual void sub_save();               // fsave = f (owned atoms), f = 0; the list of sub-stepped atoms
  virtual void sub_split();              // fslow = fsave - f (sub-cycled atoms)
  virtual void sub_restart();            // x = x - dx, v = v^n (corrector: back to step n), f = 0
  virtual void sub_kick_drift(double c, double ds, int track);    // v += c (fslow + f)/m, x += ds v, f = 0
  virtual void sub_kick(double c);       // v += c (fslow + f)/m
  template <int DRIFT> void kick(double c, double ds, int track);
  virtual void sub_restore();            // f = fsave
  void zero_lattice_forces();
  std::vector<double> fsave, fslow;
  std::vector<int> sublist;              // owned atoms that take the sub-steps (phys::lsm_substepped)
  virtual void compute_dt();
  virtual void compute_dt_fluid(double &dt_force, double &dt_acoustic);
  void combine_dt(double dt_force, double dt_acoustic);
  double stable_dt(double dt_force, double dt_acoustic);
  void check_fixed_dt();
  void set_timestep(double);
};

}    // namespace LAMMPS_NS

#endif
#endif

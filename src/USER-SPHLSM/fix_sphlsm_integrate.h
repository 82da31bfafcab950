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

#include <string>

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
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void reset_dt() override;

  enum { DT_STEP, DT_FORCE, DT_ACOUSTIC, DT_VISCOUS, DT_SOLID, NDT };

 protected:
  double epsilon_xsph;       // XSPH coefficient
  double cfl;                // Courant number C of seed section III-D
  int variable_dt;           // 1: time step from the criteria every step
  double dt_full;            // the symplectic step (LAMMPS' timestep is half of it)
  double dtmin, dtmax;
  int phase;                 // 0: the next force computation is the predictor's, 1: the corrector's
  double dts[NDT];           // last time-step criteria
  std::string id_state;      // fix property/atom with rho^n and v^n
  int irho, irho_n, iv_n;
  class PairSPHLSMFluid *pair;

  virtual void predictor() { advance<0>(); }
  virtual void corrector() { advance<1>(); }
  template <int PHASE> void advance();
  virtual void compute_dt();
  virtual void compute_dt_fluid(double &dt_force, double &dt_acoustic);
  void combine_dt(double dt_force, double dt_acoustic);
  void set_timestep(double);
};

}    // namespace LAMMPS_NS

#endif
#endif

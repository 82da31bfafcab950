/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphlsm/probe,FixSPHLSMProbe);
// clang-format on
#else

#ifndef LMP_FIX_SPHLSM_PROBE_H
#define LMP_FIX_SPHLSM_PROBE_H

#include "fix.h"
#include "sphlsm_model.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixSPHLSMProbe : public Fix {
 public:
  FixSPHLSMProbe(class LAMMPS *, int, char **);
  ~FixSPHLSMProbe() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;

 protected:
  struct Point {
    double x[3];
    int wall;    // pressure from the boundary particles (a wall sensor), else from the fluid
  };
  std::vector<Point> points;       // pressure probes
  std::vector<Point> lines;        // free-surface probes: vertical lines through (x, y) (x in 2-D)
  std::vector<double> values;      // pressures, heights, the pressure points' kernel sums
  double zmin, zmax, threshold;    // free-surface search range; kernel sum of water (heights, pressures)
  std::string filename;
  FILE *fp;
  SPHLSM_NS::FluidModel *fluid;    // pair_style sphlsm/fluid, read only

  void sample();
  virtual void sync_host() {}
};

}    // namespace LAMMPS_NS

#endif
#endif

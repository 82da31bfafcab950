/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphlsm/interface,FixSPHLSMInterface);
// clang-format on
#else

#ifndef LMP_FIX_SPHLSM_INTERFACE_H
#define LMP_FIX_SPHLSM_INTERFACE_H

#include "fix.h"
#include "sphlsm_model.h"

#include <vector>

namespace LAMMPS_NS {

class FixSPHLSMInterface : public Fix {
 public:
  FixSPHLSMInterface(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  enum { NFLUID, NBOUNDARY, NLSM, NSPHLSM, NCOUNT };

 protected:
  std::vector<int> to_sphlsm;    // per type: the SPH-LSM type of an LSM type, else 0
  std::vector<int> to_lsm;       // per type: the LSM type of an SPH-LSM type, else 0
  int trigger_boundary;          // 1: boundary particles make SPH-LSM particles too
  double cutsq;                  // (2h)^2
  double counts[NCOUNT];
  std::vector<int> near;         // per atom: an SPH particle is in reach
  SPHLSM_NS::FluidModel *fluid;    // pair_style sphlsm/fluid, read only
  class NeighList *list;         // its own full list (both forms: the pair's may be half)

  virtual void reassign();
  virtual void count();
  virtual void sync_host_for_check() {}
  void check_density();
  int triggers(int role) const;
};

}    // namespace LAMMPS_NS

#endif
#endif

/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef BOND_CLASS
// clang-format off
BondStyle(sphlsm/spring,BondSPHLSMSpring);
// clang-format on
#else

#ifndef LMP_BOND_SPHLSM_SPRING_H
#define LMP_BOND_SPHLSM_SPRING_H

#include "bond.h"

namespace LAMMPS_NS {

class BondSPHLSMSpring : public Bond {
 public:
  BondSPHLSMSpring(class LAMMPS *);
  ~BondSPHLSMSpring() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  void *extract(const char *, int &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // what fix sphlsm/solid sets and reads

  void set_material(int itype, const double *kg, const double *bg);
  void request_dt(int flag) { dt_flag = flag; }
  double dt_squared_min() const { return dt2_min; }    // this rank, last compute()
  double rest_length(int btype) const { return r0[btype]; }

 protected:
  double *r0;            // rest length per bond type
  double *weight;        // stiffness weight per bond type
  int correction;        // 1: local correction of seed Eqs. 8-10; 0: none
  int ntypes_mat;        // atom types the material tables hold
  double **kglobal;      // (k_global)_d per atom type [ntypes+1][3]
  double **bglobal;      // (b_global)_d per atom type [ntypes+1][3]
  int *material_set;     // 1 if the atom type has a material
  int damping;           // 1 if any material has damping: needs ghost velocities
  int check_pending;     // 1: verify materials of all connections at the next compute()

  double **cosine_sum;   // sum_b |cos(theta_ab)_d| per atom [nmax][3]
  int nmax;
  int dt_flag;           // 1: compute the time-step limit of Eq. 25
  double dt2_min;

  void allocate();
  void grow_material_tables();
  virtual void grow_cosine_sum(int);
  void report_bad_material(int);

  // type_of(n, m): atom type of end m (0, 1) of bond n of the bond list
  template <class TypeOf> void check_materials(int nbondlist, TypeOf type_of)
  {
    int bad = 0;
    for (int n = 0; n < nbondlist && !bad; n++)
      for (int m = 0; m < 2; m++) {
        const int t = type_of(n, m);
        if (t > ntypes_mat || !material_set[t]) bad = t;
      }
    report_bad_material(bad);
  }
};

}    // namespace LAMMPS_NS

#endif
#endif

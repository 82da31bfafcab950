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
#include "sphlsm_model.h"
#include "sphlsm_params.h"
#include "sphlsm_physics.h"

#include <vector>

namespace LAMMPS_NS {

class BondSPHLSMSpring : public Bond, public SPHLSM_NS::LatticeModel {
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

  // SPHLSM_NS::LatticeModel: what fix sphlsm/solid sets and the fixes read (found by name through extract)
  void set_material(int itype, const SPHLSM_NS::LSMMaterial &) override;
  void request_dt(int flag) override { dt_flag = flag; }
  double dt_squared_min() override { return dt2_min; }    // this rank, last compute()
  double rest_length(int btype) const override { return r0[btype]; }
  bool same_material(int t1, int t2) const override;

 protected:
  double *r0;            // rest length per bond type
  double *weight;        // stiffness weight per bond type (paper model)
  // host-side containers held by pointer: the /kk form's kernels copy the style, and must copy no container
  struct HostState {
    std::vector<SPHLSM_NS::LSMMaterial> material;    // per atom type [ntypes+1]
    std::vector<SPHLSM_NS::phys::Sum3<float, false>> sums_float;    // per-atom force sums, float modes
    std::vector<SPHLSM_NS::phys::Sum3<float, true>> sums_kahan;
    // cell model: each spring of the local cells once, as a connection that sums the shares of the cells
    // holding it, and the cells' own constants (build_connections; the /kk form copies them to the device)
    std::vector<int> conn_ends;       // [2 nconn] local or ghost indices of the ends a, b
    std::vector<int> conn_axial;      // 1: an axial edge (takes the cells' volumetric tension)
    std::vector<int> conn_ref;        // [4 nconn] cell << 5 | corner pair of each cell holding it, -1 after the last
    std::vector<double> conn_r0;      // rest length
    std::vector<double> conn_k, conn_b;    // the intact shares' sums (assemble_connections)
    std::vector<double> conn_break;   // a length past which some share may break, 0: none can
    std::vector<double> conn_r;       // lengths of the last evaluation
    std::vector<int> cell_conn;       // [pairs ncell] the connection of each corner pair, -1 (body diagonals)
    std::vector<SPHLSM_NS::phys::CellMaterial> cell_mat;
    std::vector<double> cell_L, cell_kvol, cell_tension;    // k_vol 0 where broken
    std::vector<int> conn_head, conn_next;                  // build_connections' lookup by lower end
  };
  HostState *hs;
  int any_paper, any_cell, any_correction, any_volume, any_failure, damping;
  static constexpr int RESTART_VERSION = 2;    // sphlsm_restart.h; 1: the precision alone, without the coeffs' section
  int precision;         // SPHLSM_NS::Precision
  int check_pending;     // 1: verify materials (and rebuild tables) at the next compute()

  double **cosine_sum;   // paper model: sum_b |cos(theta_ab)_d| per atom [nmax][3]
  int nmax;
  int dt_flag;           // 1: compute the time-step limit of Eq. 25
  double dt2_min;

  // cell model: the cells owned by local atoms, corners as local/ghost indices
  int ncell, maxcell, cell_dim, cell_nc;
  int **cell_corner;     // [maxcell][8]
  bigint cell_stamp;     // neighbor->ncalls of the last cell list
  int nconn;             // connections of the local cells
  double cell_dt2;       // the cells' smallest time-step term (fixed per cell list)
  void build_cells();
  void build_connections();
  void assemble_connections(const int *masks);
  int broken_index();    // index of i_sphlsm_broken among the atoms' integer vectors, -1 without damage
  int *broken_masks();    // the atoms' i_sphlsm_broken, null without damage

  void allocate();
  virtual void grow_cosine_sum(int);
  template <class T, bool COMPENSATED> void compute_paper();
  template <class T, bool COMPENSATED> void compute_cells();
  template <class T, bool COMPENSATED, int DIM, bool VOL> void compute_connections();
  template <class T, bool COMPENSATED> SPHLSM_NS::phys::Sum3<T, COMPENSATED> *force_sums(int nall);
  template <class T, bool COMPENSATED> void add_force_sums(int nall);
  template <bool COMPENSATED> auto &sum_vector()
  {
    if constexpr (COMPENSATED) return hs->sums_kahan;
    else return hs->sums_float;
  }
  void report_bad_material(int, int);

  // type_of(n, m): atom type of end m (0, 1) of bond n of the bond list
  template <class TypeOf> void check_materials(int nbondlist, TypeOf type_of)
  {
    const int ntypes = (int) hs->material.size() - 1;
    int missing = 0, mixed = 0;
    for (int n = 0; n < nbondlist && !missing && !mixed; n++) {
      const int t1 = type_of(n, 0), t2 = type_of(n, 1);
      if (t1 > ntypes || hs->material[t1].model == SPHLSM_NS::LSM_NONE) missing = t1;
      else if (t2 > ntypes || hs->material[t2].model == SPHLSM_NS::LSM_NONE) missing = t2;
      else if (hs->material[t1].model != hs->material[t2].model) mixed = t1;
    }
    report_bad_material(missing, mixed);
  }
};

}    // namespace LAMMPS_NS

#endif
#endif

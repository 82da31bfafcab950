/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sphlsm/fluid,PairSPHLSMFluid);
// clang-format on
#else

#ifndef LMP_PAIR_SPHLSM_FLUID_H
#define LMP_PAIR_SPHLSM_FLUID_H

#include "pair.h"
#include "sphlsm_model.h"
#include "sphlsm_physics.h"

#include <string>
#include <type_traits>

namespace LAMMPS_NS {

class PairSPHLSMFluid : public Pair, public SPHLSM_NS::FluidModel {
 public:
  PairSPHLSMFluid(class LAMMPS *);
  ~PairSPHLSMFluid() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void init_list(int, class NeighList *) override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // SPHLSM_NS::FluidModel: what the fixes read (found by name through extract)
  const SPHLSM_NS::FluidTypeProps *type_table() const override { return props; }
  double smoothing_length() const override { return params.h; }
  int kernel_type() const override { return params.kernel; }
  double kinematic_viscosity() const override
  {
    return params.viscosity == SPHLSM_NS::phys::VISC_LAMINAR ? params.nu0 : 0.0;
  }
  int density_index() const override { return irho; }
  Results host_results() override;

 protected:
  // per atom, the results of the last compute() (host_results())
  double *drho;          // density rate (continuity + diffusion)
  double **xsph;         // XSPH velocity correction, without epsilon
  double *viscmax;       // max over neighbours of |h v.r/(r^2 + eta^2)|, Eq. 24
  double *soundspeed;    // at the current density
  virtual void sync_results_host() {}    // the Kokkos form: the results made current on the host

  static constexpr int RESTART_VERSION = 3;    // sphlsm_restart.h; 3: boundary mdbc; 1: the raw parameter struct
  SPHLSM_NS::phys::FluidParams<double> params;
  double *rho0, *c0, *gamma;     // per type
  double *mass_scale;            // per type: SPH mass / mass (rho0/rho_s for SPH-LSM types, else 1)
  double *fixed_mass;            // per type: a fixed SPH mass rho0 V (pair_coeff ... volume V), 0: none
  double *ambient;               // per type: ambient pressure (pair_coeff ... ambient Pa), 0: none
  int *roles;                    // per type: SPHLSM_NS::phys::SPHRole
  SPHLSM_NS::FluidTypeProps *props;    // per type: the above and the density floor, resolved (init_style)
  int extrapolate;               // 1: SPH-LSM pressures from the fluid's (interface extrapolate), 0: continuity
  int mdbc;                      // 1: boundary densities from ghost nodes (boundary mdbc), 0: DBC's continuity
  int inormal;                   // boundary mdbc: index of d2_sphlsm_normal, the vectors to the ghost nodes
  double mdbc_reach;             // boundary mdbc: the longest such vector (init_style)
  int half_list;                 // pair_style ... neigh half (1) or full (0); the /kk form: half on a host space only
  // neigh's default: half, measured faster on every CPU timed (AVX2 and AVX-512; doc/benchmarks.md)
  static constexpr int DEFAULT_HALF_LIST = 1;
  double gravity[3];             // its gravity vector
  int irho;                      // index of d_rho
  class NeighList *full_list;    // interface extrapolate's and mDBC's full list (`list` itself with neigh full)
  bool wants_full_list() const { return extrapolate || mdbc; }
  bool hydrostatic_diffusion() const { return params.ghyd[0] != 0.0 || params.ghyd[1] != 0.0 || params.ghyd[2] != 0.0; }
  double **vhalf;                // per atom: its halves of its pairs' virials (compute_pairs)
  double *acc;                   // per atom: its sums in compute_pairs (phys::SPHScatter)
  // neigh half: a row's neighbours' shares (phys::SPHScatter; in float too: a staged row of floats') and its
  // neighbours in reach (phys::sph_in_reach), for rows of up to nstage values.  Raw arrays, not vectors: the
  // /kk form's kernels copy the style
  double *stage;
  float *stage_f;
  int *near;
  long nstage;
  int nmax;
  // per atom: what the pair loop reads (phys::sph_pack), in the loop's arithmetic (eos_all)
  double *packed;
  float *packed_f;
  template <class T> const T *packed_as() const
  {
    if constexpr (std::is_same_v<T, float>) return packed_f;
    else return packed;
  }

  void allocate();
  void init_checks();
  void mdbc_checks();
  template <class T> void count_pairs();
  std::string type_coeffs(int) const;
  std::string settings_line() const;
  virtual void grow_arrays(int);
  void check_packed_size(int n);    // the packed arrays' int indices (phys::sph_packed_index)
  void eos_all(int nall);
  void pack_atom(int i);
  template <class T> void extrapolate_solids();
  template <class T> void mdbc_boundaries();
  template <class T, class Density> void renew_densities(int role, Density density);
  void repack_role(int role);
  template <class Var, int VIRIAL, int HALF> void compute_pairs();    // Var: a phys::SPHVariant
};

}    // namespace LAMMPS_NS

#endif
#endif

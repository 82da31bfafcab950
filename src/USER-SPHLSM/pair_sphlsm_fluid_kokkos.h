/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sphlsm/fluid/kk,PairSPHLSMFluidKokkos<LMPDeviceType>);
PairStyle(sphlsm/fluid/kk/device,PairSPHLSMFluidKokkos<LMPDeviceType>);
PairStyle(sphlsm/fluid/kk/host,PairSPHLSMFluidKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_PAIR_SPHLSM_FLUID_KOKKOS_H
#define LMP_PAIR_SPHLSM_FLUID_KOKKOS_H

#include "kokkos_base.h"
#include "kokkos_type.h"
#include "pair_sphlsm_fluid.h"
#include "sphlsm_model_kokkos.h"

namespace LAMMPS_NS {

struct TagSPHLSMFluidEOS {};
struct TagSPHLSMFluidExtrapolate {};
struct TagSPHLSMFluidMDBC {};
struct TagSPHLSMFluidRepack {};
// neigh half: the running sum of the rows' work, a row's list entries and a few for the row itself (its
// sums and their scatter); its own functor, as the pair's value_type is EV_FLOAT
template <class DeviceType> struct SPHLSMFluidRowWork {
  typedef long value_type;
  typename ArrayTypes<DeviceType>::t_int_1d_randomread ilist, numneigh;
  Kokkos::View<long *, DeviceType> work;
  KOKKOS_INLINE_FUNCTION void operator()(const int ii, long &sum, const bool final) const
  {
    sum += long(numneigh(ilist(ii))) + 8;
    if (final) work(ii) = sum;
  }
};
template <class Var, int EVFLAG> struct TagSPHLSMFluidForce {};    // Var: a phys::SPHVariant
template <class Var, int VIRIAL> struct TagSPHLSMFluidForceHalf {};
struct TagSPHLSMFluidSumChunks {};
struct TagSPHLSMFluidChunkBounds {};
struct TagSPHLSMFluidCount {};
struct TagSPHLSMFluidPackForward {};
struct TagSPHLSMFluidUnpackForward {};

/* ----------------------------------------------------------------------
   The plain style's pair loop (phys::sph_fluid_row) in two forms:
   - a full list (neigh full, and always on a GPU): every particle gathers
     its own force, density rate, XSPH sum and time-step term, each pair
     evaluated from both sides, nothing written with atomics;
   - a half list (neigh half on a host execution space, OpenMP): the rows in
     as many contiguous blocks as the space has threads, each block summing
     into sums of its own (what each pair gives both its particles, as the
     plain form), then the blocks' sums added per atom in block order; the
     ghosts' sums go home by reverse comm with newton_pair on.
   Either way the result does not depend on thread scheduling.  The density
   of ghosts is exchanged on the device before the pass.
------------------------------------------------------------------------- */

template <class DeviceType>
class PairSPHLSMFluidKokkos : public PairSPHLSMFluid, public SPHLSM_NS::FluidModelKokkos<DeviceType>, public KokkosBase {
 public:
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef EV_FLOAT value_type;
  // the half-list form and the CPU variants of the pair loop: host execution spaces only
  static constexpr bool HOST_KERNELS = ExecutionSpaceFromDevice<DeviceType>::space != Device;

  typedef SPHLSM_NS::FluidTypeProps TypeProps;

  PairSPHLSMFluidKokkos(class LAMMPS *);
  ~PairSPHLSMFluidKokkos() override;
  void compute(int, int) override;
  void init_style() override;
  double init_one(int, int) override;
  SPHLSM_NS::FluidResultsKokkos<DeviceType> device_results() const override
  {
    return {d_drho, d_viscmax, d_soundspeed, d_xsph, d_props};
  }
  int pack_forward_comm_kokkos(int, DAT::tdual_int_1d, DAT::tdual_double_1d &, int, int *) override;
  void unpack_forward_comm_kokkos(int, int, DAT::tdual_double_1d &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidEOS, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidExtrapolate, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidMDBC, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidRepack, const int &) const;
  void repack_role_kk(int role);    // public: it launches a kernel of this class
  KOKKOS_INLINE_FUNCTION void pack_atom_kk(int) const;
  template <class T> KOKKOS_INLINE_FUNCTION double extrapolated_density(int, const TypeProps &, double) const;
  template <class T> KOKKOS_INLINE_FUNCTION double mdbc_density(int, const TypeProps &, const double[3]) const;
  template <class Var, int EVFLAG>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidForce<Var, EVFLAG>, const int &, EV_FLOAT &) const;
  template <class Var, int VIRIAL>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidForceHalf<Var, VIRIAL>, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidSumChunks, const int &, EV_FLOAT &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidChunkBounds, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidCount, const int &, EV_FLOAT &) const;
  template <class T> KOKKOS_INLINE_FUNCTION void count_row(int, long &, long &) const;
  void init_list(int, class NeighList *) override;
  double memory_usage() override;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidPackForward, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMFluidUnpackForward, const int &) const;

 protected:
  // the results on the device (device_results())
  typedef Kokkos::DualView<double *, Kokkos::LayoutRight, DeviceType> tdual_scalar;
  typedef Kokkos::DualView<double *[3], Kokkos::LayoutRight, DeviceType> tdual_vec3;
  tdual_scalar k_drho, k_viscmax, k_soundspeed;
  tdual_vec3 k_xsph;
  typename tdual_scalar::t_dev d_drho, d_viscmax, d_soundspeed;
  typename tdual_vec3::t_dev d_xsph;
  Kokkos::View<TypeProps *, DeviceType> d_props;

  void sync_results_host() override;
  typename AT::t_kkfloat_1d_3_lr_randomread x;
  typename AT::t_kkfloat_1d_3_randomread v;
  typename AT::t_kkacc_1d_3 f;
  typename AT::t_int_1d_randomread type;
  typename AT::t_kkfloat_1d_randomread rmass;
  typename AT::t_kkfloat_1d_randomread mass;
  typename AT::t_kkfloat_2d dvector;
  typename AT::t_neighbors_2d d_neighbors;
  typename AT::t_int_1d_randomread d_ilist;
  typename AT::t_int_1d_randomread d_numneigh;
  typename AT::t_neighbors_2d d_fneighbors;    // the full list of extrapolate and mDBC (`list` when full)
  typename AT::t_int_1d_randomread d_filist;
  typename AT::t_int_1d_randomread d_fnumneigh;
  typename AT::t_int_1d d_sendlist;
  typename AT::t_double_1d_um v_buf;

  // per atom, filled by the EOS pass: what the pair loop reads (phys::sph_pack), in its arithmetic
  Kokkos::View<double *, DeviceType> d_packed;    // phys::sph_packed_index(npacked, j, k)
  Kokkos::View<float *, DeviceType> d_packed_f;
  int npacked = 0;
  template <class T> KOKKOS_INLINE_FUNCTION const T *packed_as() const
  {
    if constexpr (std::is_same_v<T, float>) return d_packed_f.data();
    else return d_packed.data();
  }
  SPHLSM_NS::phys::SPHPairTable<double> pair_table;
  SPHLSM_NS::phys::SPHPairTable<float> pair_table_f;
  SPHLSM_NS::phys::FluidParams<float> params_f;
  template <class T> KOKKOS_INLINE_FUNCTION const SPHLSM_NS::phys::FluidParams<T> &params_as() const
  {
    if constexpr (std::is_same_v<T, float>) return params_f;
    else return params;
  }
  template <class T> KOKKOS_INLINE_FUNCTION const SPHLSM_NS::phys::SPHPairTable<T> &table_as() const
  {
    if constexpr (std::is_same_v<T, float>) return pair_table_f;
    else return pair_table;
  }

  // neigh half (host): per block of rows its sums (phys::SPHScatter's acc, SPH_NACC per atom), virial
  // halves (6 per atom), neighbours' shares (stage) and neighbours in reach (near); zeroed as they are added
  int half_kk = 0;                 // the half-list form runs (init_style)
  int nchunk = 0, inum_kk = 0, nsum = 0, newton_kk = 0;
  // the blocks' rows: like shares of list entries, not of rows (a dam break's wall rows hold few)
  Kokkos::View<long *, DeviceType> d_row_work;      // running sum of the rows' entries (+ a row's own cost)
  Kokkos::View<int *, DeviceType> d_chunk_first;    // block c: rows d_chunk_first(c) to d_chunk_first(c + 1)
  long work_total = 0;
  long chunk_atoms = 0, chunk_stride = 0;    // atoms a block's sums hold; the stage's row stride
  Kokkos::View<double *, DeviceType> d_acc, d_vhalf, d_stage;
  Kokkos::View<float *, DeviceType> d_stage_f;    // precision float: a staged row's shares and values
  Kokkos::View<int *, DeviceType> d_near;
  void compute_half();

  int nlocal, rmass_flag, first, irho_kk;
  int repack = 0;    // the role TagSPHLSMFluidRepack packs anew
  Kokkos::View<double **, Kokkos::LayoutRight, DeviceType> d_normal;    // boundary mdbc: d2_sphlsm_normal
  int vflag_global_on, vflag_atom_on;
  typedef Kokkos::DualView<double *[6], Kokkos::LayoutRight, DeviceType> tdual_virial;
  tdual_virial k_vatom;
  typename tdual_virial::t_dev d_vatom;

  void grow_arrays(int) override;
};

}    // namespace LAMMPS_NS

#endif
#endif

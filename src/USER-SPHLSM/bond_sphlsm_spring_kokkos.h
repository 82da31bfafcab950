/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef BOND_CLASS
// clang-format off
BondStyle(sphlsm/spring/kk,BondSPHLSMSpringKokkos<LMPDeviceType>);
BondStyle(sphlsm/spring/kk/device,BondSPHLSMSpringKokkos<LMPDeviceType>);
BondStyle(sphlsm/spring/kk/host,BondSPHLSMSpringKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_BOND_SPHLSM_SPRING_KOKKOS_H
#define LMP_BOND_SPHLSM_SPRING_KOKKOS_H

#include "bond_sphlsm_spring.h"
#include "kokkos_type.h"

namespace LAMMPS_NS {

struct TagSPHLSMSpringCount {};
struct TagSPHLSMSpringFill {};
struct TagSPHLSMSpringSort {};
struct TagSPHLSMSpringCosines {};
template <int EVFLAG, int PREC> struct TagSPHLSMSpringForce {};
template <int PREC> struct TagSPHLSMConnLength {};
template <int DIM, int PREC> struct TagSPHLSMCellVolume {};
template <int EVFLAG, int PREC> struct TagSPHLSMConnForce {};
template <int EVFLAG, int PREC> struct TagSPHLSMCellGather {};
template <int EVFLAG, int PREC> struct TagSPHLSMConnScatter {};
template <int PREC> struct TagSPHLSMBlockSum {};

/* ----------------------------------------------------------------------
   Paper model: the bond list is turned into per-atom rows (CSR) once per
   reneighboring; each step every atom gathers over its own connections,
   so forces are written without atomics (each connection is evaluated
   from both ends).  Rows hold owned atoms (newton_bond off) or owned +
   ghost atoms (newton_bond on; ghost forces go back through reverse comm).
   Cell model: the host's connections of the local cells (each spring
   once, BondSPHLSMSpring::build_connections) on the device; passes over
   the connections (lengths), the cells (breaks, volumetric tension) and
   the connections again (forces, to a buffer), then a gather per atom,
   again without atomics.
------------------------------------------------------------------------- */

template <class DeviceType> class BondSPHLSMSpringKokkos : public BondSPHLSMSpring {
 public:
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef EV_FLOAT value_type;

  BondSPHLSMSpringKokkos(class LAMMPS *);
  ~BondSPHLSMSpringKokkos() override;
  void compute(int, int) override;
  void init_style() override;

  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMSpringCount, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMSpringFill, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMSpringSort, const int &) const;
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMSpringCosines, const int &) const;
  template <int EVFLAG, int PREC>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMSpringForce<EVFLAG, PREC>, const int &, EV_FLOAT &) const;
  template <int PREC> KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMConnLength<PREC>, const int &) const;
  template <int DIM, int PREC>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMCellVolume<DIM, PREC>, const int &, EV_FLOAT &) const;
  template <int DIM, int PREC>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMCellVolume<DIM, PREC> tag, const int &n) const
  {
    EV_FLOAT ev;    // without energy and virial (the sub-steps): a parallel_for, no reduction to wait for
    (*this)(tag, n, ev);
  }
  template <int EVFLAG, int PREC>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMConnForce<EVFLAG, PREC>, const int &, EV_FLOAT &) const;
  template <int PREC> KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMConnForce<0, PREC> tag, const int &m) const
  {
    EV_FLOAT ev;    // unused: EVFLAG 0 computes no energy or virial
    (*this)(tag, m, ev);
  }
  template <int EVFLAG, int PREC>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMCellGather<EVFLAG, PREC>, const int &) const;
  template <int EVFLAG, int PREC>
  KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMConnScatter<EVFLAG, PREC>, const int &, EV_FLOAT &) const;
  template <int PREC> KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMConnScatter<0, PREC> tag, const int &blk) const
  {
    EV_FLOAT ev;    // unused: EVFLAG 0 computes no energy or virial
    (*this)(tag, blk, ev);
  }
  template <int PREC> KOKKOS_INLINE_FUNCTION void operator()(TagSPHLSMBlockSum<PREC>, const int &) const;
  double dt_squared_min() override;
  // public: they launch device lambdas (CUDA forbids extended lambdas in protected or private members)
  static double min_of(Kokkos::View<double *, DeviceType>, int n);
  void build_rows();
  void compute_paper_kk(EV_FLOAT &);
  void compute_cells_kk(EV_FLOAT &);

 protected:
  typedef Kokkos::DualView<double *[3], Kokkos::LayoutRight, DeviceType> tdual_vec3;
  typedef Kokkos::DualView<double *, Kokkos::LayoutRight, DeviceType> tdual_scalar;
  typedef Kokkos::DualView<double *[6], Kokkos::LayoutRight, DeviceType> tdual_virial;

  class NeighborKokkos *neighborKK;
  typename AT::t_kkfloat_1d_3_lr_randomread x;
  typename AT::t_kkfloat_1d_3_randomread v;
  typename AT::t_kkacc_1d_3 f;
  typename AT::t_int_1d_randomread type;
  typename AT::t_kkfloat_1d_randomread rmass;
  typename AT::t_kkfloat_1d_randomread mass;
  typename AT::t_int_2d_lr bondlist;

  // paper model: per-atom rows of the bond list
  Kokkos::View<int *, DeviceType> d_count, d_row;
  Kokkos::View<int *, DeviceType> d_partner, d_btype;
  bigint csr_stamp;    // neighbor->ncalls of the list the rows were built from
  int csr_nbond;       // its length
  int ncsr;            // atoms with rows

  tdual_vec3 k_cosine_sum;
  typename tdual_vec3::t_dev d_cosine_sum;
  Kokkos::View<double *, DeviceType> d_dt2;
  tdual_scalar k_eatom;
  tdual_virial k_vatom;
  typename tdual_scalar::t_dev d_eatom;
  typename tdual_virial::t_dev d_vatom;

  // cell model: the connections (ends, their slots, cells holding them, constants), the cells (connection of
  // each corner pair, material, owner), per-connection force buffers, and the atoms with connections (slots
  // q: catoms(q) the atom) with their rows into the buffers (2 m + end)
  template <class V> using dual = Kokkos::DualView<V, Kokkos::LayoutRight, DeviceType>;
  dual<int *[2]> k_conn_ends, k_conn_slot;
  dual<int *[4]> k_conn_ref;
  dual<int *> k_conn_axial, k_cell_conn, k_cell_owner, k_crow, k_centry, k_catoms;
  dual<double *> k_conn_r0, k_conn_k, k_conn_b, k_cell_L, k_cell_kvol;
  dual<SPHLSM_NS::phys::CellMaterial *> k_cell_mat;
  typename dual<int *[2]>::t_dev d_conn_ends, d_conn_slot;
  typename dual<int *[4]>::t_dev d_conn_ref;
  typename dual<int *>::t_dev d_conn_axial, d_cell_conn, d_cell_owner, d_crow, d_centry, d_catoms;
  typename dual<double *>::t_dev d_conn_r0, d_conn_k, d_conn_b, d_cell_L, d_cell_kvol;
  typename dual<SPHLSM_NS::phys::CellMaterial *>::t_dev d_cell_mat;
  Kokkos::View<double *, DeviceType> d_conn_r, d_conne, d_cell_tension, d_cell_e;
  Kokkos::View<double *[3], DeviceType> d_connf;
  Kokkos::View<double *[6], DeviceType> d_connv;
  // host threads: per-block force sums of the atoms with connections [block * ncatoms + slot], in the
  // precision's own sum
  template <int PREC> using CellReal = typename std::conditional<PREC == SPHLSM_NS::PREC_DOUBLE, double, float>::type;
  template <int PREC> using CellSum = SPHLSM_NS::phys::Sum3<CellReal<PREC>, PREC == SPHLSM_NS::PREC_KAHAN>;
  Kokkos::View<CellSum<SPHLSM_NS::PREC_DOUBLE> *, DeviceType> d_fblock_double;
  Kokkos::View<CellSum<SPHLSM_NS::PREC_FLOAT> *, DeviceType> d_fblock_float;
  Kokkos::View<CellSum<SPHLSM_NS::PREC_KAHAN> *, DeviceType> d_fblock_kahan;
  template <int PREC, class Self> KOKKOS_INLINE_FUNCTION static auto &fblock_of(Self &self)
  {
    if constexpr (PREC == SPHLSM_NS::PREC_DOUBLE) return self.d_fblock_double;
    else if constexpr (PREC == SPHLSM_NS::PREC_FLOAT) return self.d_fblock_float;
    else return self.d_fblock_kahan;
  }
  template <int PREC> KOKKOS_INLINE_FUNCTION auto &fblock() const { return fblock_of<PREC>(*this); }
  template <int PREC> auto &fblock() { return fblock_of<PREC>(*this); }
  int nblock = 0;    // blocks of connections on host threads (one a thread)
  // host threads sum forces by blocks; GPUs write the buffer that the gather adds (with per-atom energy and virial)
  static constexpr bool block_sums =
      Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename DeviceType::memory_space>::accessible;

  // one connection's force on its end i (j takes minus it), from conn_force
  template <int PREC> struct ConnOut {
    SPHLSM_NS::phys::SpringOut<CellReal<PREC>> s;
    CellReal<PREC> dx, dy, dz;
    double evol;    // its cells' volumetric energies (the per-atom sums)
  };
  template <int PREC> KOKKOS_FORCEINLINE_FUNCTION ConnOut<PREC> conn_force(const int m) const;
  template <int PREC> KOKKOS_FORCEINLINE_FUNCTION void conn_tally(const int m, const ConnOut<PREC> &, EV_FLOAT &) const;
  bigint cell_upload_stamp;
  int ncatoms;    // atoms (local or ghost) with connections when the cells were copied
  int lengths_on, volume_on;
  typename AT::t_int_2d_lr d_ivector;    // the atoms' integer vectors: row ibroken holds the cells' damage masks
  int ibroken;                           // that row, -1: no damage

  Kokkos::DualView<double *, DeviceType> k_r0, k_weight;
  typename Kokkos::DualView<double *, DeviceType>::t_dev d_r0, d_weight;
  Kokkos::DualView<SPHLSM_NS::LSMMaterial *, DeviceType> k_material;
  typename Kokkos::DualView<SPHLSM_NS::LSMMaterial *, DeviceType>::t_dev d_material;

  int nlocal, newton_bond, rmass_flag, damping_on, dt_on, correction_on, nc;
  int ndt2_paper = 0;    // rows of the last compute's time-step terms not yet reduced
  int eflag_global_on, eflag_atom_on, vflag_global_on, vflag_atom_on;

  void grow_cosine_sum(int) override;
  void upload_tables();
  void upload_cells();
  template <int PREC> void launch_paper(EV_FLOAT &);
  template <int PREC> void launch_cells(EV_FLOAT &);
  template <int DIM, int PREC> void launch_cell_volume(EV_FLOAT &);
};

}    // namespace LAMMPS_NS

#endif
#endif

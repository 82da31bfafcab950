/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The pair loop of pair sphlsm/fluid, plain and /kk, CPU and GPU: one
   particle over its neighbours (sph_fluid_row), the neighbours in reach
   of a half list's row (sph_in_reach), what a half row gives its
   neighbours (SPHScatter), and the extrapolated density of interface
   extrapolate.  Portable C++ with the formulas of sphlsm_physics.h; on
   CPUs with AVX, compiled by a host compiler, the half rows' staging and
   scatter also take the vector code of sphlsm_row_x86.h.
------------------------------------------------------------------------- */

#ifndef LMP_SPHLSM_ROW_H
#define LMP_SPHLSM_ROW_H

#include "sphlsm_physics.h"

/// SPHLSM_AVX_ADD: on CPUs with AVX, in code that no GPU compiler compiles, a half list's row of doubles or
/// floats (not compensated) picks its neighbours in reach (sph_in_reach, four at a time), stages their values
/// (sph_stage_load4, load8) and adds their shares to their sums (sph_scatter_add) by AVX vector code
/// (sphlsm_row_x86.h), four (floats: eight) neighbours at a time; elsewhere scalar loops do it, and the
/// SIMD loop reads the neighbours' values from the packed array.
#if defined(__AVX__) && !defined(SPHLSM_DEVICE_COMPILER)
#define SPHLSM_AVX_ADD 1
#endif

/// SPHLSM_SIMD(clauses): `#pragma omp simd clauses` before a pair loop on CPUs
/// (the loops are branch-free for it; -fopenmp-simd enables it); nothing in
/// device code, where one thread takes one particle.
#ifdef SPHLSM_DEVICE_PASS
#define SPHLSM_SIMD(clauses)
#else
#define SPHLSM_PRAGMA(x) _Pragma(#x)
#define SPHLSM_SIMD(clauses) SPHLSM_PRAGMA(omp simd clauses)
#endif
/// SPHLSM_UNROLL: unroll the short loop that follows completely (inside a SIMD loop): `unroll` for Clang and
/// in a GPU compiler's device pass, GCC's own pragma for GCC (also the host pass of nvcc, which GCC compiles).
#if defined(__clang__) || defined(SPHLSM_DEVICE_PASS)
#define SPHLSM_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define SPHLSM_UNROLL _Pragma("GCC unroll 16")
#else
#define SPHLSM_UNROLL
#endif
#ifdef __NVCC__
// nvcc's front end warns that it does not know GCC's pragma (#1675-D), and passes it on to GCC, which unrolls by it
#pragma nv_diag_suppress 1675
#endif

namespace SPHLSM_NS {
namespace phys {

/// Lanes of the compensated pair loop's SIMD sums: two 64-byte vectors of T on CPUs, 1 on a GPU.
#ifdef SPHLSM_DEVICE_PASS
#define SPHLSM_LANES(T) 1
#else
#define SPHLSM_LANES(T) int(128 / sizeof(T))
#endif

/// Lanes a pair loop in T runs at once on CPUs: GCC sizes its vectors by the loop's narrowest type
/// (512-bit with AVX-512, see CMakeLists.txt, 256-bit with AVX, else 128-bit; 1 on a GPU).  A loop that
/// reads the packed array has the int neighbour index, so one vector of ints: 8 doubles (two vectors) or
/// 8 floats with AVX2.  A half row with AVX reads its neighbours' values from the stage
/// (sph_stage_load4, load8) and has no int: one vector, 4 doubles or 8 floats with AVX2 (8 doubles
/// forced by simdlen(8) are slower, doc/dev/log.md).  A half list's rows are padded to it.
#define SPHLSM_MIN_SIZE(T) (sizeof(T) < sizeof(int) ? sizeof(T) : sizeof(int))
#ifdef SPHLSM_AVX_ADD
#define SPHLSM_LANE_SIZE(T) (sizeof(T) == sizeof(double) ? sizeof(T) : SPHLSM_MIN_SIZE(T))
#else
#define SPHLSM_LANE_SIZE(T) SPHLSM_MIN_SIZE(T)
#endif
#ifdef SPHLSM_DEVICE_PASS
#define SPHLSM_VLEN(T) 1
#elif defined(SPHLSM_HW_GATHERS) && defined(__AVX512F__)
#define SPHLSM_VLEN(T) int(64 / SPHLSM_LANE_SIZE(T))
#elif defined(__AVX__)
#define SPHLSM_VLEN(T) int(32 / SPHLSM_LANE_SIZE(T))
#else
#define SPHLSM_VLEN(T) int(16 / SPHLSM_LANE_SIZE(T))
#endif

  /// Entry `role` (0 to SPH_NROLES - 1, held as a T) of a row: three compares and selects of values in
  /// registers (vector masks in a SIMD loop, no gather).  With the one division of sph_fluid_pair, measured
  /// on the fluid bench's block (1 rank, 40 steps, pair time): 2.94 s indexed (a gather), 2.69 s so.  (A
  /// select between values loaded from memory, or a shift of a bit mask, stopped GCC 14 from vectorising
  /// the loop: unittest/test_plugin.py::test_pair_loop_vectorised checks for vector gathers.)
  /// V: T, or a vector of T (GCC vector extensions, sphlsm_row_x86.h: sph_stage_load4 and load8 pick for four or
  /// eight neighbours at once; sph_splat broadcasts the row's entries).
  template <class V, class T> SPHLSM_INLINE V sph_splat(T x)
  {
    if constexpr (std::is_arithmetic_v<V>) return x;
    else return V{} + x;
  }
  template <class T, class V> SPHLSM_INLINE V sph_role_pick(const SPHRoleRow<T> row, V role)
  {
    return role < T(0.5)   ? sph_splat<V>(row.e0)
           : role < T(1.5) ? sph_splat<V>(row.e1)
           : role < T(2.5) ? sph_splat<V>(row.e2)
                           : sph_splat<V>(row.e3);
  }
  static_assert(SPH_NROLES == 4, "sph_role_pick picks among four roles");

  /// How far a half list's row of jnum neighbours is read: jnum rounded up to the SIMD width, so
  /// that the SIMD loop has no scalar remainder (a scalar remainder of rows of about 46 neighbours is a
  /// tenth of the row's time).
  template <class T> SPHLSM_INLINE int sph_row_end(int jnum)
  {
    return (jnum + SPHLSM_VLEN(T) - 1) / SPHLSM_VLEN(T) * SPHLSM_VLEN(T);
  }

  /// A particle's sums over its neighbours (double, whatever the loop's type).
  struct FluidRowSums {
    double f[3], drho, xsph[3], viscmax;
    double virial[6];    ///< sum over neighbours of del (x) f: xx yy zz xy xz yz (both ends' halves: halve it)
  };

  /// What one neighbour adds to a particle's sums (zero if out of reach or without SPH).
  template <class T> struct FluidRowTerm {
    T q[13];    ///< f (3), drho, xsph (3), virial (6)
    T visc_rate;
  };

  /// What a half list's row gave its neighbours, summed for the particle itself: minus its force, and its
  /// largest viscous rate (a pair's is the same for both ends).
  struct SPHRowShares {
    double f[3], vmax;
  };

  /// sph_fluid_row's scatter of a full list's row: nothing goes to the neighbours (every pair is summed from
  /// both ends).
  struct SPHNoScatter {};

  /// Where a half list's row adds what a pair gives its neighbour j (plain form: one thread per
  /// rank, so no two writers): acc[SPH_NACC j + q], q = 0-2 the force, 3 the density rate, 4-6 the
  /// XSPH sum, 7 the largest viscous rate (one cache line per atom), and with VIRIAL half the
  /// pair's virial into vhalf[6j..] (the other half is the row's, add_own).  The SIMD loop stores each
  /// neighbour's share in stage (its first SPH_NSTAGE_OUT rows of `stride` >= the row's length: contiguous
  /// vector stores), then sph_scatter_add adds them one neighbour at a time and returns their sums the row
  /// itself needs (SPHRowShares): so the SIMD loop keeps 4 sums fewer in registers.  With AVX,
  /// sph_scatter_add takes four neighbours at a time (sph_scatter_add4): their shares out of the stage's rows by 4 x 4
  /// transposes, into each neighbour's cache line by two vector adds (the viscous rate by a max):
  /// two stores a neighbour instead of eight.  Each neighbour's sums take the same additions in the
  /// same order either way; the row's own force is summed in four partial sums.
  ///
  /// With AVX the stage has SPH_NSTAGE_IN rows more, after the SPH_NSTAGE_OUT rows of the shares: the values
  /// a staged row reads of its neighbours (row SPH_NSTAGE_OUT + k holds packed value k, PK_X to PK_ROLE),
  /// copied there by sph_stage_load4 (doubles; load8 into stage_f, floats) before the SIMD loop, so that the loop reads
  /// them by contiguous vector loads instead of one scalar load per value and lane (GCC's gathers on AVX2).
  constexpr int SPH_NSTAGE_OUT = 14, SPH_NSTAGE_IN = PK_ROLE + 1, SPH_NSTAGE = SPH_NSTAGE_OUT + SPH_NSTAGE_IN;
  constexpr int SPH_NACC = 8;
  /// The stage's row stride (doubles) for rows of up to n values: an odd number of 64-byte lines, so that no
  /// two rows start at the same offset modulo 4 KiB (a load from one row would wait for stores to another
  /// that match it in the address bits below 4 KiB).
  SPHLSM_INLINE long sph_stage_stride(long n) { return ((n + 7) / 8 | 1) * 8; }
  struct SPHScatter {
    double *acc, *vhalf;
    double *stage;
    long stride;
    float *stage_f = nullptr;    ///< a staged half row of floats' stage (AVX): SPH_NSTAGE rows of `stride` floats
    /// The stage of a row whose shares are kept in S: stage_f for a staged row of floats, else stage.
    template <class S> SPHLSM_INLINE S *stage_as() const
    {
      if constexpr (std::is_same_v<S, float>) return stage_f;
      else return stage;
    }
    template <int XSPH, int VIRIAL, class S, class T> SPHLSM_INLINE void put(int jj, const FluidRowTerm<T> &u) const
    {
      S *const st = stage_as<S>();
      for (int q = 0; q < 4; q++) st[q * stride + jj] = S(u.q[q]);
      if (XSPH)
        for (int q = 4; q < 7; q++) st[q * stride + jj] = S(u.q[q]);
      if (VIRIAL)
        for (int q = 7; q < 13; q++) st[q * stride + jj] = S(u.q[q]);
      st[13 * stride + jj] = S(u.visc_rate);
    }
    /// Row i's own sums (sph_fluid_row's result) into acc[SPH_NACC i..], half its virial into vhalf[6i..].
    template <int VIRIAL> SPHLSM_INLINE void add_own(int i, const FluidRowSums &r) const
    {
      double *const a = acc + long(SPH_NACC) * i;
      for (int d = 0; d < 3; d++) {
        a[d] += r.f[d];
        a[4 + d] += r.xsph[d];
      }
      a[3] += r.drho;
      a[7] = r.viscmax > a[7] ? r.viscmax : a[7];
      if (VIRIAL)
        for (int k = 0; k < 6; k++) vhalf[6 * long(i) + k] += 0.5 * r.virial[k];
    }
  };

}    // namespace phys
}    // namespace SPHLSM_NS

#ifdef SPHLSM_AVX_ADD
#include "sphlsm_row_x86.h"    // the vector forms that SPHScatter's users below call
#endif

namespace SPHLSM_NS {
namespace phys {

  /// What a half row's neighbours took (the stage's first SPH_NSTAGE_OUT rows, SPHScatter::put) added to
  /// their sums, one neighbour at a time (with AVX four or eight at a time first: sph_scatter_add4, add8);
  /// returns the sums of it that the row itself needs (SPHRowShares).
  template <int XSPH, int VIRIAL, class S, class Neigh>
  SPHLSM_INLINE SPHRowShares sph_scatter_add(const SPHScatter &sc, int jnum, const Neigh neigh)
  {
    SPHRowShares own = {{0.0, 0.0, 0.0}, 0.0};
    const S *const st = sc.stage_as<S>();
    int jj = 0;
#ifdef SPHLSM_AVX_ADD
    if constexpr (std::is_same_v<S, float>) jj = sph_scatter_add8<XSPH>(sc, jnum, neigh, own);
    else jj = sph_scatter_add4<XSPH>(sc, jnum, neigh, own);
#endif
    for (; jj < jnum; jj++) {
      double *const a = sc.acc + long(SPH_NACC) * neigh(jj);
      for (int q = 0; q < (XSPH ? 7 : 4); q++) a[q] += double(st[q * sc.stride + jj]);
      for (int d = 0; d < 3; d++) own.f[d] -= double(st[d * sc.stride + jj]);
      const double vr = double(st[13 * sc.stride + jj]);
      a[7] = vr > a[7] ? vr : a[7];
      own.vmax = vr > own.vmax ? vr : own.vmax;
    }
    if (VIRIAL)
      for (jj = 0; jj < jnum; jj++)
        for (int k = 0; k < 6; k++) sc.vhalf[6 * long(neigh(jj)) + k] += 0.5 * double(st[(7 + k) * sc.stride + jj]);
    return own;
  }

  /// The neighbours of i within the support (rsq < cut2, as sph_fluid_row decides) among its jnum
  /// neighbours neigh(jj), written to near; returns how many, m.  A row of the pair loop over
  /// them alone computes what it computes over the whole list (those beyond add zero) without the
  /// list's skin: about a third of its pairs.  near[m] to near[sph_row_end<T>(m) - 1] are set to i
  /// (the padding a half list's row reads and drops): near holds at least jnum + SPHLSM_VLEN(T).
  /// With AVX, four neighbours at a time first (sph_in_reach4).
  template <class Neigh, class Packed, class T>
  SPHLSM_INLINE int sph_in_reach(int i, int jnum, const Neigh neigh, const Packed pk, T cut2, int *near)
  {
    const T xi = pk(i, PK_X), yi = pk(i, PK_X + 1), zi = pk(i, PK_X + 2);
    int m = 0, jj = 0;
#ifdef SPHLSM_AVX_ADD
    jj = sph_in_reach4(i, jnum, neigh, pk, cut2, near, m);
#endif
    for (; jj < jnum; jj++) {
      const int j = neigh(jj);
      const T dx = xi - pk(j, PK_X), dy = yi - pk(j, PK_X + 1), dz = zi - pk(j, PK_X + 2);
      near[m] = j;    // kept when in reach: no branch
      m += (dx * dx + dy * dy + dz * dz < cut2) ? 1 : 0;
    }
    for (int k = m; k < sph_row_end<T>(m); k++) near[k] = i;
    return m;
  }

  /// How many of i's jnum neighbours neigh(jj) are within the support (rsq < cut2, as sph_in_reach
  /// decides): the pairs of its row that interact (pair sphlsm/fluid's second extra value, both forms).
  template <class Neigh, class Packed, class T>
  SPHLSM_INLINE int sph_count_in_reach(int i, int jnum, const Neigh neigh, const Packed pk, T cut2)
  {
    const T xi = pk(i, PK_X), yi = pk(i, PK_X + 1), zi = pk(i, PK_X + 2);
    int m = 0;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = neigh(jj);
      const T dx = xi - pk(j, PK_X), dy = yi - pk(j, PK_X + 1), dz = zi - pk(j, PK_X + 2);
      m += (dx * dx + dy * dy + dz * dz < cut2) ? 1 : 0;
    }
    return m;
  }

  /// The pair loop of pair sphlsm/fluid, both forms: particle i over its jnum
  /// neighbours j = neigh(jj), pk(j, k) their packed values (sph_pack,
  /// sph_packed_index).  Of a full list (scatter an SPHNoScatter): i's sums
  /// only; of a half list (each pair once, Newton's third law), also what
  /// each pair gives j, added by sph_scatter_add (SPHScatter); a half list's row
  /// is read up to sph_row_end<T>(jnum), its padding any atom (sph_in_reach
  /// pads with i), dropped as below.  One SIMD loop on
  /// CPUs, without branches (a pair out of reach or without SPH contributes
  /// zero: its kernel is taken beyond the support).  T = double or float; COMP: Neumaier-compensated sums
  /// of i's terms, kept per lane in SPHLSM_LANES(T) lanes (plain sums use the
  /// loop's reduction clause; j's terms are added in double).  Returned in
  /// double.  Var: the SPHVariant (sph_dispatch); VIRIAL: sum the virial too.
  template <class Var, int VIRIAL, class Neigh, class Packed, class Scatter = SPHNoScatter,
            class T = typename Var::real>
  SPHLSM_INLINE FluidRowSums sph_fluid_row(const FluidParams<T> &prm_in, const SPHPairTable<T> &table, int i, int jnum,
                                           const Neigh neigh, const Packed pk, const Scatter scatter = Scatter())
  {
    // the parameters by value: the loop's stores (of doubles) might alias a reference's fields, so that the
    // compiler would load them, and recompute their products, for every vector of pairs
    const FluidParams<T> prm = prm_in;
    constexpr bool HALF = !std::is_same_v<Scatter, SPHNoScatter>;
    constexpr bool COMP = Var::comp;
    constexpr int KERNEL = Var::kernel, VISC = Var::visc, DIFF = Var::diff, XSPH = Var::xsph, REPEL = Var::repel;
    // a term left to run time (SPH_RUNTIME) is staged and summed as if on: it adds zeros when off
    constexpr int NQ = 7 + (VIRIAL ? 6 : 0);    // f, drho, xsph, virial
    const int ri = int(pk(i, PK_ROLE));
    const SPHRoleRow<T> interacts = sph_role_row(table.interacts, ri), diffuses = sph_role_row(table.diffuses, ri),
                        repels = sph_role_row(table.repels, ri);
    const FluidParticle<T> a = {pk(i, PK_RHO), pk(i, PK_PRHO2), pk(i, PK_CS), pk(i, PK_MASS),
                                pk(i, PK_V), pk(i, PK_V + 1), pk(i, PK_V + 2)};
    const T xi = pk(i, PK_X), yi = pk(i, PK_X + 1), zi = pk(i, PK_X + 2);
    const T cut2 = T(4) * prm.h * prm.h;
    const int jend = HALF && !COMP ? sph_row_end<T>(jnum) : jnum;

    // a half row (not compensated) with AVX reads its neighbours' values from the stage (sph_stage_load4,
    // doubles; load8, floats), others from the packed array; a staged row keeps its neighbours' shares in T
    // (S), others in double
#ifdef SPHLSM_AVX_ADD
    constexpr bool STAGED = HALF && !COMP;
#else
    constexpr bool STAGED = false;
#endif
    using S = std::conditional_t<STAGED, T, double>;
    const T *staged = nullptr;
    long ins = 0;
    if constexpr (STAGED) {
      constexpr bool CS = VISC == VISC_ARTIFICIAL || VISC == SPH_RUNTIME || DIFF != DIFF_NONE;
      if constexpr (std::is_same_v<T, double>)
        sph_stage_load4<CS>(scatter, jnum, jend, neigh, pk, interacts, xi + T(4) * prm.h);
      else
        sph_stage_load8<CS>(scatter, jnum, jend, neigh, pk, interacts, xi + T(4) * prm.h);
      staged = scatter.template stage_as<T>() + SPH_NSTAGE_OUT * scatter.stride;
      ins = scatter.stride;
    }
    const auto value = [&](int jj, int j, int k) SPHLSM_ALWAYS_INLINE -> T {
      if constexpr (STAGED) return staged[k * ins + jj];
      else return pk(j, k);
    };

    // neighbour jj (valid: jj < jnum; others add nothing: a half list's padding, read as it is, or in the
    // compensated loop the last neighbour again, loaded for every lane; a staged row ignores valid: load4
    // or load8 put its padding beyond the support)
    const auto term = [&](int jj, bool valid) SPHLSM_ALWAYS_INLINE {
      const int j = STAGED ? 0 : neigh((HALF && !COMP) || valid ? jj : jnum - 1);
      const T delx = xi - value(jj, j, PK_X), dely = yi - value(jj, j, PK_X + 1), delz = zi - value(jj, j, PK_X + 2);
      const T rsq = delx * delx + dely * dely + delz * delz;
      // staged: the role and the padding are in the staged position already (load4, load8)
      const T rj = STAGED && DIFF == DIFF_NONE && !REPEL ? T(0) : value(jj, j, PK_ROLE);
      const bool in = STAGED ? rsq < cut2 : valid & (rsq < cut2) & (sph_role_pick(interacts, rj) > T(0.5));
      const FluidParticle<T> b = {value(jj, j, PK_RHO), value(jj, j, PK_PRHO2), value(jj, j, PK_CS),
                                  value(jj, j, PK_MASS), value(jj, j, PK_V), value(jj, j, PK_V + 1),
                                  value(jj, j, PK_V + 2)};
      // a pair that is not `in` is taken at twice the support radius, where both kernels and their
      // gradients are 0 (clamped) and so is the repulsion (its range is at most the support): all it gives
      // is 0 times finite values, without a select per term (only the viscous rate takes one)
      const auto out = sph_fluid_pair<T, KERNEL, VISC, DIFF, XSPH, REPEL>(
          prm, a, b, delx, dely, delz, in ? rsq : T(4) * cut2, sph_role_pick(diffuses, rj) > T(0.5),
          sph_role_pick(repels, rj) > T(0.5));
      FluidRowTerm<T> t;
      t.q[0] = out.fx;
      t.q[1] = out.fy;
      t.q[2] = out.fz;
      t.q[3] = out.drho_a;
      const T dvx = a.vx - b.vx, dvy = a.vy - b.vy, dvz = a.vz - b.vz;
      const T nxw = XSPH ? -out.xw_a : T(0);
      t.q[4] = nxw * dvx;
      t.q[5] = nxw * dvy;
      t.q[6] = nxw * dvz;
      t.q[7] = delx * t.q[0];
      t.q[8] = dely * t.q[1];
      t.q[9] = delz * t.q[2];
      t.q[10] = delx * t.q[1];
      t.q[11] = delx * t.q[2];
      t.q[12] = dely * t.q[2];
      t.visc_rate = in ? out.visc_rate : T(0);
      if constexpr (HALF) {    // j's share: the opposite force, its density rate and XSPH sum, the same virial
        FluidRowTerm<T> u;
        for (int d = 0; d < 3; d++) u.q[d] = -t.q[d];
        u.q[3] = out.drho_b;
        const T xwb = XSPH ? out.xw_b : T(0);
        u.q[4] = xwb * dvx;
        u.q[5] = xwb * dvy;
        u.q[6] = xwb * dvz;
        for (int k = 7; k < 13; k++) u.q[k] = t.q[k];
        u.visc_rate = t.visc_rate;
        scatter.template put<XSPH, VIRIAL, S>(jj, u);    // padding lanes (COMP) write past the row: never added
      }
      return t;
    };

    double tot[13] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double vmax = 0.0;
    if constexpr (!COMP) {
      T s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0, s8 = 0, s9 = 0, s10 = 0, s11 = 0, s12 = 0;
      T vm = 0;
      SPHLSM_SIMD(reduction(+ : s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12) reduction(max : vm))
      for (int jj = 0; jj < jend; jj++) {
        const FluidRowTerm<T> t = term(jj, !HALF || jj < jnum);
        if (!HALF) {    // a half row's force and viscous rate: from what its neighbours took (sph_scatter_add)
          s0 += t.q[0];
          s1 += t.q[1];
          s2 += t.q[2];
          vm = t.visc_rate > vm ? t.visc_rate : vm;
        }
        s3 += t.q[3];
        if (XSPH) {
          s4 += t.q[4];
          s5 += t.q[5];
          s6 += t.q[6];
        }
        if (VIRIAL) {
          s7 += t.q[7];
          s8 += t.q[8];
          s9 += t.q[9];
          s10 += t.q[10];
          s11 += t.q[11];
          s12 += t.q[12];
        }
      }
      const T sum[13] = {s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12};
      for (int q = 0; q < 13; q++) tot[q] = double(sum[q]);
      vmax = double(vm);
    } else {
      constexpr int W = SPHLSM_LANES(T);
      T s[NQ][W], c[NQ][W], vm[W];
      for (int k = 0; k < W; k++) {
        for (int q = 0; q < NQ; q++) s[q][k] = c[q][k] = T(0);
        vm[k] = T(0);
      }
      for (int j0 = 0; j0 < jnum; j0 += W) {
        SPHLSM_SIMD()
        for (int k = 0; k < W; k++) {
          const FluidRowTerm<T> t = term(j0 + k, j0 + k < jnum);
          SPHLSM_UNROLL
          for (int q = 0; q < NQ; q++) sum_add<T, true>(s[q][k], c[q][k], t.q[q]);
          vm[k] = t.visc_rate > vm[k] ? t.visc_rate : vm[k];
        }
      }
      for (int k = 0; k < W; k++) {
        for (int q = 0; q < NQ; q++) tot[q] += double(s[q][k]) + double(c[q][k]);
        vmax = double(vm[k]) > vmax ? double(vm[k]) : vmax;
      }
    }
    if constexpr (HALF) {
      const SPHRowShares own = sph_scatter_add<XSPH, VIRIAL, S>(scatter, jnum, neigh);
      if (!COMP) {
        for (int d = 0; d < 3; d++) tot[d] = own.f[d];
        vmax = own.vmax;
      }
    }
    FluidRowSums r;
    for (int d = 0; d < 3; d++) {
      r.f[d] = tot[d];
      r.xsph[d] = tot[4 + d];
    }
    r.drho = tot[3];
    r.viscmax = vmax;
    for (int q = 0; q < 6; q++) r.virial[q] = tot[7 + q];
    return r;
  }

  /// Density of an SPH-LSM particle i with the pressure extrapolated from the
  /// fluid around it (pair_style sphlsm/fluid interface extrapolate; Adami,
  /// Hu & Adams 2012, their Eq. 27, without the body's own acceleration):
  ///   P_i = sum_f W_if (P_f + rho_f g.(x_i - x_f)) / sum_f W_if
  /// over the fluid particles f in reach, g the gravity vector, held at or
  /// above 0 (no suction at a body's face, as DualSPHysics' density floor for
  /// boundaries), and turned into a density by the inverse Tait equation with
  /// the type's rho0, c0, gamma.  With no fluid in reach: rho_old.  pk(j, k):
  /// the packed values (sph_pack), neigh(jj): the neighbours.
  template <class Neigh, class Packed>
  SPHLSM_INLINE double sph_extrapolated_density(int kernel, int dim, double h, const double g[3], int i, int jnum,
                                                const Neigh neigh, const Packed pk, double rho_old, double rho0,
                                                double c0, double gamma)
  {
    const double a = sph_kernel_norm(kernel, dim, h), hinv = 1.0 / h, cut2 = 4.0 * h * h;
    const double xi = double(pk(i, PK_X)), yi = double(pk(i, PK_X + 1)), zi = double(pk(i, PK_X + 2));
    double sw = 0.0, swp = 0.0;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = neigh(jj);
      if (int(pk(j, PK_ROLE)) != ROLE_FLUID) continue;
      const double dx = xi - double(pk(j, PK_X)), dy = yi - double(pk(j, PK_X + 1)), dz = zi - double(pk(j, PK_X + 2));
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cut2) continue;
      const double q = math::sqrt(rsq) * hinv;
      const double w = kernel == KERNEL_WENDLAND ? sph_kernel_q<double, KERNEL_WENDLAND>(q, a, hinv).w
                                                 : sph_kernel_q<double, KERNEL_CUBIC>(q, a, hinv).w;
      const double rho = double(pk(j, PK_RHO)), p = double(pk(j, PK_PRHO2)) * rho * rho;
      sw += w;
      swp += w * (p + rho * (g[0] * dx + g[1] * dy + g[2] * dz));
    }
    if (!(sw > 0.0)) return rho_old;
    const double p = swp / sw;
    return tait_density(p > 0.0 ? p : 0.0, rho0, c0, gamma);
  }

  /// Whether a boundary particle takes its density from its ghost node under boundary mdbc: its vector n is
  /// not zero and shorter than 4h.  Deeper than the kernel support (|n|/2 >= 2h: DualSPHysics' limit of
  /// normals) no fluid particle reaches it, and the longest vector sets the boundary-fluid cutoff.
  template <class V> SPHLSM_INLINE bool mdbc_active(const V &n, double h)
  {
    const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    return nn > 0.0 && nn < 16.0 * h * h;
  }

  /// Below this |det A| the ghost node's linear fit is ill-posed and mDBC takes the Shepard mean
  /// (DualSPHysics' determinant limit; A's entries are dimensionless sums of order 1).
  constexpr double MDBC_DET_MIN = 1.0e-3;

  /// mDBC (English, Dominguez, Vacondio et al. 2022, Comp. Part. Mech. 9,
  /// Eqs. 12-15): the density of boundary particle i from its ghost node
  /// g = x_i + n, n its vector to the node mirrored across the wall into the
  /// fluid.  Over the fluid particles f within 2h of g, with V_f = m_f/rho_f,
  /// the first-order corrected interpolation solves
  ///   [sum V W           sum V (x_f - g)^T W       ] [rho_g     ]   [sum m W     ]
  ///   [sum V grad W      sum V grad W (x_f - g)^T  ] [grad rho_g] = [sum m grad W]
  /// (W = W(x_f - g), grad with respect to x_f; dim + 1 unknowns) and gives
  /// rho_i = rho_g - n . grad rho_g; where |det| < MDBC_DET_MIN the Shepard
  /// mean sum m W / sum V W; with no fluid in reach rho_dry (a dry wall).  The
  /// result is held at or above rho_floor (no suction on the wall, as DBC's).
  template <class Neigh, class Packed>
  SPHLSM_INLINE double sph_mdbc_density(int kernel, int dim, double h, int i, const double n[3], int jnum,
                                        const Neigh neigh, const Packed pk, double rho_dry, double rho_floor)
  {
    const double a = sph_kernel_norm(kernel, dim, h), hinv = 1.0 / h, cut2 = 4.0 * h * h;
    const double g[3] = {double(pk(i, PK_X)) + n[0], double(pk(i, PK_X + 1)) + n[1], double(pk(i, PK_X + 2)) + n[2]};
    const int m = dim + 1;
    double A[4][4] = {}, b[4] = {};
    for (int jj = 0; jj < jnum; jj++) {
      const int j = neigh(jj);
      if (int(pk(j, PK_ROLE)) != ROLE_FLUID) continue;
      const double d[3] = {double(pk(j, PK_X)) - g[0], double(pk(j, PK_X + 1)) - g[1], double(pk(j, PK_X + 2)) - g[2]};
      const double rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (rsq >= cut2) continue;
      const double q = math::sqrt(rsq) * hinv;
      const KernelOut<double> k = kernel == KERNEL_WENDLAND ? sph_kernel_q<double, KERNEL_WENDLAND>(q, a, hinv)
                                                            : sph_kernel_q<double, KERNEL_CUBIC>(q, a, hinv);
      const double mass = double(pk(j, PK_MASS)), vol = mass / double(pk(j, PK_RHO));
      const double row[4] = {k.w, k.fac * d[0], k.fac * d[1], k.fac * d[2]};    // W, then grad W
      for (int r = 0; r < m; r++) {
        A[r][0] += vol * row[r];
        for (int c = 1; c < m; c++) A[r][c] += vol * row[r] * d[c - 1];
        b[r] += mass * row[r];
      }
    }
    if (!(A[0][0] > 0.0)) return rho_dry;
    const double shepard = b[0] / A[0][0];
    // Gaussian elimination with partial pivoting; det = the pivots' product
    double det = 1.0;
    for (int c = 0; c < m; c++) {
      int p = c;
      for (int r = c + 1; r < m; r++)
        if (math::fabs(A[r][c]) > math::fabs(A[p][c])) p = r;
      if (p != c) {
        for (int k = 0; k < m; k++) {
          const double t = A[c][k];
          A[c][k] = A[p][k];
          A[p][k] = t;
        }
        const double t = b[c];
        b[c] = b[p];
        b[p] = t;
        det = -det;
      }
      det *= A[c][c];
      if (A[c][c] == 0.0) break;
      for (int r = c + 1; r < m; r++) {
        const double s = A[r][c] / A[c][c];
        for (int k = c; k < m; k++) A[r][k] -= s * A[c][k];
        b[r] -= s * b[c];
      }
    }
    double rho = shepard;
    if (math::fabs(det) >= MDBC_DET_MIN) {
      double sol[4] = {};
      for (int r = m - 1; r >= 0; r--) {
        double s = b[r];
        for (int k = r + 1; k < m; k++) s -= A[r][k] * sol[k];
        sol[r] = s / A[r][r];
      }
      rho = sol[0];
      for (int c = 1; c < m; c++) rho -= n[c - 1] * sol[c];
    }
    return rho > rho_floor ? rho : rho_floor;
  }

}    // namespace phys
}    // namespace SPHLSM_NS

#endif

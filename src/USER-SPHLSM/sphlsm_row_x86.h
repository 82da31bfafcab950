/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Host-only x86 (AVX) code of the pair loop's half rows: the neighbours
   in reach four at a time, the staging of a row's neighbours' values and
   the scatter of their shares by 4 x 4 and 8 x 8 transposes.  Included by
   sphlsm_row.h on CPUs with AVX when no GPU compiler compiles: nothing
   here is device code (intrinsics, GCC vector extensions).
------------------------------------------------------------------------- */

#ifndef LMP_SPHLSM_ROW_X86_H
#define LMP_SPHLSM_ROW_X86_H

#ifdef SPHLSM_DEVICE_COMPILER
#error "sphlsm_row_x86.h is host-only x86 code: a GPU compiler must not include it (sphlsm_row.h)"
#endif
#ifndef LMP_SPHLSM_ROW_H
#error "sphlsm_row_x86.h is part of sphlsm_row.h: include that"
#endif

#include <immintrin.h>

namespace SPHLSM_NS {
namespace phys {

  /// For each mask of four lanes, the byte shuffle that moves the set lanes' ints to the front, in order.
  struct SPHCompactLUT {
    alignas(16) unsigned char b[16][16];
  };
  constexpr SPHCompactLUT sph_compact_lut()
  {
    SPHCompactLUT t{};
    for (int mask = 0; mask < 16; mask++) {
      int o = 0;
      for (int k = 0; k < 4; k++)
        if ((mask >> k) & 1) {
          for (int c = 0; c < 4; c++) t.b[mask][4 * o + c] = (unsigned char) (4 * k + c);
          o++;
        }
      for (; o < 4; o++)
        for (int c = 0; c < 4; c++) t.b[mask][4 * o + c] = 0x80;    // zero
    }
    return t;
  }
  inline constexpr SPHCompactLUT SPH_COMPACT_LUT = sph_compact_lut();
  /// A 4 x 4 block of doubles transposed: r_k lane l to c[l] lane k (rows of four neighbours' values to
  /// each neighbour's four values, or back).
  inline void sph_transpose4(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d c[4])
  {
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    c[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
    c[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
    c[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    c[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
  }
  /// An 8 x 8 block of floats transposed: r[k] lane l to c[l] lane k.
  inline void sph_transpose8(const __m256 r[8], __m256 c[8])
  {
    __m256 t[8], u[8];
    for (int k = 0; k < 8; k += 2) {
      t[k] = _mm256_unpacklo_ps(r[k], r[k + 1]);
      t[k + 1] = _mm256_unpackhi_ps(r[k], r[k + 1]);
    }
    for (int k = 0; k < 8; k += 4) {
      u[k] = _mm256_shuffle_ps(t[k], t[k + 2], 0x44);
      u[k + 1] = _mm256_shuffle_ps(t[k], t[k + 2], 0xEE);
      u[k + 2] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0x44);
      u[k + 3] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0xEE);
    }
    for (int k = 0; k < 4; k++) {
      c[k] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x20);
      c[k + 4] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x31);
    }
  }

  /// The four neighbours j0-j3 of an in-reach test whose bits are set in mask, moved to the front of a
  /// vector by a byte shuffle (SPH_COMPACT_LUT) and stored at near + m; returns m plus their number.
  inline int sph_compact4(int *near, int m, int j0, int j1, int j2, int j3, int mask)
  {
    const __m128i idx = _mm_set_epi32(j3, j2, j1, j0);
    const __m128i lut = _mm_load_si128(reinterpret_cast<const __m128i *>(SPH_COMPACT_LUT.b[mask]));
    _mm_storeu_si128(reinterpret_cast<__m128i *>(near + m), _mm_shuffle_epi8(idx, lut));
    return m + __builtin_popcount(unsigned(mask));
  }

  /// The staged x of four or eight neighbours (V, a GCC vector of T: sph_stage_load4, load8): x where the
  /// neighbour interacts with the row's particle (its role's entry of the row's `interacts`) and is not
  /// padding (its lane's index below the row's jnum), else xfar, beyond the support.
  template <class V, class T>
  inline V sph_staged_x(V x, V role, V lane, const SPHRoleRow<T> interacts, T jnum, T xfar)
  {
    return ((sph_role_pick(interacts, role) > T(0.5)) & (lane < jnum - T(0.5))) ? x : sph_splat<V>(xfar);
  }

  /// The first 4 floor(jnum/4) neighbours of sph_in_reach, four at a time: their positions by one vector load
  /// each (4 doubles or floats: x, y, z, vx), the four squared distances by a 4 x 4 transpose, the indices of
  /// those in reach moved to the front (sph_compact4) of near, from near + m; m counts them.  Returns where it
  /// stopped.
  template <class Neigh, class Packed, class T>
  inline int sph_in_reach4(int i, int jnum, const Neigh neigh, const Packed pk, T cut2, int *near, int &m)
  {
    int jj = 0;
    if constexpr (std::is_same_v<T, double>) {
      const __m256d ri = _mm256_loadu_pd(&pk(i, PK_X)), c2 = _mm256_set1_pd(cut2);
      for (; jj + 4 <= jnum; jj += 4) {
        const int j0 = neigh(jj), j1 = neigh(jj + 1), j2 = neigh(jj + 2), j3 = neigh(jj + 3);
        const __m256d d0 = _mm256_sub_pd(ri, _mm256_loadu_pd(&pk(j0, PK_X)));    // dx, dy, dz, (v)
        const __m256d d1 = _mm256_sub_pd(ri, _mm256_loadu_pd(&pk(j1, PK_X)));
        const __m256d d2 = _mm256_sub_pd(ri, _mm256_loadu_pd(&pk(j2, PK_X)));
        const __m256d d3 = _mm256_sub_pd(ri, _mm256_loadu_pd(&pk(j3, PK_X)));
        __m256d c[4];
        sph_transpose4(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1), _mm256_mul_pd(d2, d2), _mm256_mul_pd(d3, d3),
                       c);
        const __m256d rsq = _mm256_add_pd(_mm256_add_pd(c[0], c[1]), c[2]);
        m = sph_compact4(near, m, j0, j1, j2, j3, _mm256_movemask_pd(_mm256_cmp_pd(rsq, c2, _CMP_LT_OQ)));
      }
    } else if constexpr (std::is_same_v<T, float>) {
      const __m128 ri = _mm_loadu_ps(&pk(i, PK_X)), c2 = _mm_set1_ps(cut2);
      for (; jj + 4 <= jnum; jj += 4) {
        const int j0 = neigh(jj), j1 = neigh(jj + 1), j2 = neigh(jj + 2), j3 = neigh(jj + 3);
        __m128 d0 = _mm_sub_ps(ri, _mm_loadu_ps(&pk(j0, PK_X))), d1 = _mm_sub_ps(ri, _mm_loadu_ps(&pk(j1, PK_X)));
        __m128 d2 = _mm_sub_ps(ri, _mm_loadu_ps(&pk(j2, PK_X))), d3 = _mm_sub_ps(ri, _mm_loadu_ps(&pk(j3, PK_X)));
        d0 = _mm_mul_ps(d0, d0);
        d1 = _mm_mul_ps(d1, d1);
        d2 = _mm_mul_ps(d2, d2);
        d3 = _mm_mul_ps(d3, d3);
        _MM_TRANSPOSE4_PS(d0, d1, d2, d3);
        const __m128 rsq = _mm_add_ps(_mm_add_ps(d0, d1), d2);
        m = sph_compact4(near, m, j0, j1, j2, j3, _mm_movemask_ps(_mm_cmplt_ps(rsq, c2)));
      }
    }
    return jj;
  }

  /// The packed values (PK_X to PK_ROLE) of neighbours 0 to jend - 1 (jend a multiple of 4) into the
  /// stage's input rows, four neighbours at a time: each neighbour's first block (one cache line, two
  /// vector loads) and its sound speed, mass and role (one), by three 4 x 4 transposes; CS: the sound
  /// speed is read (artificial viscosity, delta-SPH).  A neighbour that does not interact with the row's
  /// particle (its role's entry of `interacts`, the row's particle's row of SPHPairTable::interacts, is 0)
  /// and the padding (jj >= jnum) are staged at x = xfar, beyond the support from the row's particle: the
  /// SIMD loop then takes a pair as in reach when rsq < cut2, with no test of role or padding.  Each
  /// neighbour's line of sums (acc) is prefetched for writing, so that sph_scatter_add4's stores to it, after the
  /// SIMD loop, find it in the L1 cache (measured: doc/dev/log.md).  sph_stage_load8 does the same.
  template <bool CS, class Neigh, class Packed>
  inline void sph_stage_load4(const SPHScatter &sc, int jnum, int jend, const Neigh neigh, const Packed pk,
                              const SPHRoleRow<double> interacts, double xfar)
  {
    double *const acc = sc.acc;
    const long stride = sc.stride;
    double *const in = sc.stage + SPH_NSTAGE_OUT * stride;
    const __m256d lanes = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
    for (int jj = 0; jj < jend; jj += 4) {
      __m256d lo[4], hi[4], b[4], c[4];
      for (int k = 0; k < 4; k++) {
        const int j = neigh(jj + k);
        const double *const p = &pk(j, PK_X);
        lo[k] = _mm256_loadu_pd(p);
        hi[k] = _mm256_loadu_pd(p + 4);
        b[k] = _mm256_loadu_pd(&pk(j, PK_CS));
        __builtin_prefetch(acc + long(SPH_NACC) * j, 1, 3);    // its sums' line, for add4 (below)
      }
      sph_transpose4(b[0], b[1], b[2], b[3], c);        // sound speed, mass, role, pad
      if (CS) _mm256_storeu_pd(in + PK_CS * stride + jj, c[0]);
      _mm256_storeu_pd(in + PK_MASS * stride + jj, c[1]);
      _mm256_storeu_pd(in + PK_ROLE * stride + jj, c[2]);
      const __m256d role = c[2];
      sph_transpose4(lo[0], lo[1], lo[2], lo[3], c);    // x, y, z, vx
      c[0] = sph_staged_x(c[0], role, lanes + double(jj), interacts, double(jnum), xfar);
      for (int q = 0; q < 4; q++) _mm256_storeu_pd(in + (PK_X + q) * stride + jj, c[q]);
      sph_transpose4(hi[0], hi[1], hi[2], hi[3], c);    // vy, vz, rho, P/rho^2
      for (int q = 0; q < 4; q++) _mm256_storeu_pd(in + (PK_X + 4 + q) * stride + jj, c[q]);
    }
  }
  /// sph_scatter_add's neighbours 0 to 4 floor(jnum/4) - 1, four at a time; returns where it stopped.
  template <int XSPH, class Neigh>
  inline int sph_scatter_add4(const SPHScatter &sc, int jnum, const Neigh neigh, SPHRowShares &own)
  {
    const long stride = sc.stride;
    const __m256d zero = _mm256_setzero_pd();
    __m256d fx = zero, fy = zero, fz = zero, vm = zero;
    int jj = 0;
    for (; jj + 4 <= jnum; jj += 4) {
      const double *const s = sc.stage + jj;
      const __m256d r0 = _mm256_loadu_pd(s), r1 = _mm256_loadu_pd(s + stride), r2 = _mm256_loadu_pd(s + 2 * stride);
      const __m256d r3 = _mm256_loadu_pd(s + 3 * stride), r7 = _mm256_loadu_pd(s + 13 * stride);
      const __m256d r4 = XSPH ? _mm256_loadu_pd(s + 4 * stride) : zero;    // not staged without XSPH
      const __m256d r5 = XSPH ? _mm256_loadu_pd(s + 5 * stride) : zero;
      const __m256d r6 = XSPH ? _mm256_loadu_pd(s + 6 * stride) : zero;
      fx = _mm256_add_pd(fx, r0);
      fy = _mm256_add_pd(fy, r1);
      fz = _mm256_add_pd(fz, r2);
      vm = _mm256_max_pd(vm, r7);
      __m256d lo[4], hi[4];    // per neighbour: force and density rate; XSPH sum and viscous rate
      sph_transpose4(r0, r1, r2, r3, lo);
      sph_transpose4(r4, r5, r6, r7, hi);
      for (int k = 0; k < 4; k++) {
        double *const a = sc.acc + long(SPH_NACC) * neigh(jj + k);
        _mm256_storeu_pd(a, _mm256_add_pd(_mm256_loadu_pd(a), lo[k]));
        const __m256d h = _mm256_loadu_pd(a + 4);
        _mm256_storeu_pd(a + 4, _mm256_blend_pd(_mm256_add_pd(h, hi[k]), _mm256_max_pd(hi[k], h), 0x8));
      }
    }
    double v[4];
    const __m256d sums[3] = {fx, fy, fz};
    for (int d = 0; d < 3; d++) {
      _mm256_storeu_pd(v, sums[d]);
      own.f[d] = -((v[0] + v[1]) + (v[2] + v[3]));
    }
    _mm256_storeu_pd(v, vm);
    for (int k = 0; k < 4; k++) own.vmax = v[k] > own.vmax ? v[k] : own.vmax;
    return jj;
  }
  /// sph_stage_load4 for a half row of floats (stage_f), eight neighbours at a time: each neighbour's first block
  /// (8 floats: one vector load) by an 8 x 8 transpose, its sound speed, mass and role (4 floats) by a 4 x 4
  /// transpose in each half of a vector.
  template <bool CS, class Neigh, class Packed>
  inline void sph_stage_load8(const SPHScatter &sc, int jnum, int jend, const Neigh neigh, const Packed pk,
                              const SPHRoleRow<float> interacts, float xfar)
  {
    double *const acc = sc.acc;
    const long stride = sc.stride;
    float *const in = sc.stage_f + SPH_NSTAGE_OUT * stride;
    const __m256 lanes = _mm256_set_ps(7.0f, 6.0f, 5.0f, 4.0f, 3.0f, 2.0f, 1.0f, 0.0f);
    for (int jj = 0; jj < jend; jj += 8) {
      __m256 a[8], c[8], m[4];
      __m128 b[8];
      for (int k = 0; k < 8; k++) {
        const int j = neigh(jj + k);
        a[k] = _mm256_loadu_ps(&pk(j, PK_X));
        b[k] = _mm_loadu_ps(&pk(j, PK_CS));
        __builtin_prefetch(acc + long(SPH_NACC) * j, 1, 3);
      }
      for (int k = 0; k < 4; k++) m[k] = _mm256_insertf128_ps(_mm256_castps128_ps256(b[k]), b[k + 4], 1);
      const __m256 u0 = _mm256_unpacklo_ps(m[0], m[1]), u1 = _mm256_unpackhi_ps(m[0], m[1]);
      const __m256 u2 = _mm256_unpacklo_ps(m[2], m[3]), u3 = _mm256_unpackhi_ps(m[2], m[3]);
      const __m256 role = _mm256_shuffle_ps(u1, u3, 0x44);    // and sound speed, mass: lanes in order
      if (CS) _mm256_storeu_ps(in + PK_CS * stride + jj, _mm256_shuffle_ps(u0, u2, 0x44));
      _mm256_storeu_ps(in + PK_MASS * stride + jj, _mm256_shuffle_ps(u0, u2, 0xEE));
      _mm256_storeu_ps(in + PK_ROLE * stride + jj, role);
      sph_transpose8(a, c);    // x, y, z, vx, vy, vz, rho, P/rho^2
      c[0] = sph_staged_x(c[0], role, lanes + float(jj), interacts, float(jnum), xfar);
      for (int q = 0; q < 8; q++) _mm256_storeu_ps(in + (PK_X + q) * stride + jj, c[q]);
    }
  }
  /// sph_scatter_add4 for a half row of floats (stage_f), eight neighbours at a time: their shares by an 8 x 8
  /// transpose, each neighbour's converted to doubles and added to its cache line by two vector adds.
  template <int XSPH, class Neigh>
  inline int sph_scatter_add8(const SPHScatter &sc, int jnum, const Neigh neigh, SPHRowShares &own)
  {
    const long stride = sc.stride;
    const __m256 zero = _mm256_setzero_ps();
    __m256d f = _mm256_setzero_pd(), vm = _mm256_setzero_pd();
    int jj = 0;
    for (; jj + 8 <= jnum; jj += 8) {
      const float *const s = sc.stage_f + jj;
      __m256 r[8], c[8];
      for (int q = 0; q < 4; q++) r[q] = _mm256_loadu_ps(s + q * stride);    // force, density rate
      for (int q = 4; q < 7; q++) r[q] = XSPH ? _mm256_loadu_ps(s + q * stride) : zero;    // XSPH sum
      r[7] = _mm256_loadu_ps(s + 13 * stride);    // viscous rate
      sph_transpose8(r, c);
      for (int k = 0; k < 8; k++) {
        double *const a = sc.acc + long(SPH_NACC) * neigh(jj + k);
        const __m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(c[k]));
        const __m256d hi = _mm256_cvtps_pd(_mm256_extractf128_ps(c[k], 1));
        _mm256_storeu_pd(a, _mm256_add_pd(_mm256_loadu_pd(a), lo));
        const __m256d h = _mm256_loadu_pd(a + 4);
        _mm256_storeu_pd(a + 4, _mm256_blend_pd(_mm256_add_pd(h, hi), _mm256_max_pd(hi, h), 0x8));
        f = _mm256_add_pd(f, lo);
        vm = _mm256_max_pd(vm, hi);
      }
    }
    double v[4];
    _mm256_storeu_pd(v, f);
    for (int d = 0; d < 3; d++) own.f[d] = -v[d];
    _mm256_storeu_pd(v, vm);
    own.vmax = v[3] > own.vmax ? v[3] : own.vmax;
    return jj;
  }

}    // namespace phys
}    // namespace SPHLSM_NS

#endif

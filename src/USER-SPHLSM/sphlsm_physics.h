/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM: smoothed particle hydrodynamics coupled to a lattice spring
   model, as a LAMMPS plugin.

   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Every formula of SPH-LSM, callable from plain loops and Kokkos kernels.
   Stateless free functions, templated on the scalar type, no neighbour
   loops, no LAMMPS includes.  Equation numbers refer to the SPH-LSM paper
   of the 9th SPHERIC workshop (Paris, June 2014), below "the seed";
   doc/sphlsm_model.rst documents every reading of its garbled equations.
------------------------------------------------------------------------- */

#ifndef LMP_SPHLSM_PHYSICS_H
#define LMP_SPHLSM_PHYSICS_H

#ifdef LMP_KOKKOS
#include <Kokkos_Macros.hpp>
#define SPHLSM_INLINE KOKKOS_INLINE_FUNCTION
#else
#define SPHLSM_INLINE inline
#endif

#include <cmath>

namespace SPHLSM_NS {
namespace phys {

  template <class T> struct Vec3 {
    T x, y, z;
  };

  /* ======================================================================
     Lattice spring model: global constants (seed section III-C)
  ====================================================================== */

  /// Spring-density correction of the face diagonals, Eq. 12:
  /// eps = L / (x sqrt(2) L) with x = n_diag / (12 n_p).
  template <class T> SPHLSM_INLINE T lsm_epsilon(T n_diag, T n_particles)
  {
    const T x = n_diag / (T(12) * n_particles);
    return T(1) / (x * T(M_SQRT2));
  }

  /// Initial (single-cube) normal spring constant, Eqs. 11 and 13:
  /// k = lambda 3 E / (alpha (1 - 2 nu)), alpha = sum(l_ab^2) / (eps V).  [force/length]
  template <class T> SPHLSM_INLINE T lsm_k_initial(T E, T nu, T sum_l2, T eps, T volume, T lambda)
  {
    return lambda * T(3) * E * eps * volume / (sum_l2 * (T(1) - T(2) * nu));
  }

  /// Per-direction global constant from the bounding-box cube counts nv, Eqs. 14-16:
  /// (k_global)_x = (1/2) ((nv)_x k / (nv)_z + (nv)_x k / (nv)_y), and cyclic.
  template <class T> SPHLSM_INLINE Vec3<T> lsm_k_global(T k_initial, const Vec3<T> &nv)
  {
    return {T(0.5) * (nv.x * k_initial / nv.z + nv.x * k_initial / nv.y),
            T(0.5) * (nv.y * k_initial / nv.x + nv.y * k_initial / nv.z),
            T(0.5) * (nv.z * k_initial / nv.x + nv.z * k_initial / nv.y)};
  }

  /// Damping constant of one connection for a damping ratio zeta of the
  /// two-body oscillator of two particles of mass m joined by a spring k:
  /// b = zeta * 2 sqrt(k m / 2).  (Our definition: the seed gives none.)
  template <class T> SPHLSM_INLINE T lsm_b_initial(T zeta, T k_initial, T m_ref)
  {
    return zeta * T(2) * sqrt(k_initial * m_ref / T(2));
  }

  /* ======================================================================
     Lattice spring model: local correction and force (III-A, III-B)
  ====================================================================== */

  /// Direction cosine magnitudes |cos(theta_ab)_d| of one connection, the
  /// summand of Eqs. 8-10, clamped to [0,1] against rounding (seed III-B).
  template <class T> SPHLSM_INLINE Vec3<T> lsm_abs_cosines(T delx, T dely, T delz, T r)
  {
    const T rinv = r > T(0) ? T(1) / r : T(0);
    const T cx = fabs(delx) * rinv, cy = fabs(dely) * rinv, cz = fabs(delz) * rinv;
    return {cx < T(1) ? cx : T(1), cy < T(1) ? cy : T(1), cz < T(1) ? cz : T(1)};
  }

  /// Constants of one connection, per direction d: the two particles' locally
  /// corrected constants (k_local)_d = (k_global)_d sum_b |cos(theta_ab)_d|
  /// (Eqs. 8-10; s = the cosine sum, or 1 without correction), averaged over
  /// the connection (seed III-A), times a per-connection-type weight.
  template <class T>
  SPHLSM_INLINE Vec3<T> lsm_connection_constants(T weight, const Vec3<T> &kg_a, const Vec3<T> &s_a,
                                                 const Vec3<T> &kg_b, const Vec3<T> &s_b)
  {
    const T w = T(0.5) * weight;
    return {w * (kg_a.x * s_a.x + kg_b.x * s_b.x), w * (kg_a.y * s_a.y + kg_b.y * s_b.y),
            w * (kg_a.z * s_a.z + kg_b.z * s_b.z)};
  }

  template <class T> struct SpringOut {
    Vec3<T> f;      ///< force on particle a (the one at x_a, del = x_a - x_b)
    T energy;       ///< (1/2) sum_d K_d (dl n_d)^2, elastic energy of the spring
  };

  /// Force of one lattice connection on particle a, Eq. 5 with Eqs. 6-7:
  /// F_a = -[K] (dl n) - [B] (dv . n) n, n = (x_a - x_b)/r, dl = r - r0,
  /// dv = v_a - v_b; [K], [B] diagonal.  Equal and opposite on b.
  template <class T>
  SPHLSM_INLINE SpringOut<T> lsm_spring_force(const Vec3<T> &K, const Vec3<T> &B, T delx, T dely,
                                              T delz, T r, T r0, T dvx, T dvy, T dvz)
  {
    const T rinv = r > T(0) ? T(1) / r : T(0);    // coincident particles: no direction, no force
    const T nx = delx * rinv, ny = dely * rinv, nz = delz * rinv;
    const T dl = r - r0;
    const T vn = dvx * nx + dvy * ny + dvz * nz;
    SpringOut<T> out;
    out.f.x = -(K.x * dl + B.x * vn) * nx;
    out.f.y = -(K.y * dl + B.y * vn) * ny;
    out.f.z = -(K.z * dl + B.z * vn) * nz;
    out.energy = T(0.5) * dl * dl * (K.x * nx * nx + K.y * ny * ny + K.z * nz * nz);
    return out;
  }

  /// Squared oscillation time of one connection, the argument of Eq. 25:
  /// m_ab / max_d K_d, m_ab read as the two-body reduced mass m_a m_b/(m_a + m_b).
  template <class T> SPHLSM_INLINE T lsm_dt_squared(T m_a, T m_b, const Vec3<T> &K)
  {
    T kmax = K.x > K.y ? K.x : K.y;
    kmax = kmax > K.z ? kmax : K.z;
    return m_a * m_b / ((m_a + m_b) * kmax);
  }

}    // namespace phys
}    // namespace SPHLSM_NS

#endif

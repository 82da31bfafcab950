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

  /// A running sum in T, optionally compensated (Neumaier's variant of Kahan
  /// summation): the seed accumulates its single-precision forces this way
  /// (section III, its ref. [19]).  Exact in double when T is double and
  /// COMPENSATED is false.
  template <class T, bool COMPENSATED> struct Sum {
    T s, c;
    SPHLSM_INLINE Sum() : s(T(0)), c(T(0)) {}
    SPHLSM_INLINE void add(T v)
    {
      if (COMPENSATED) {
        const T t = s + v;
        c += (fabs(s) >= fabs(v)) ? (s - t) + v : (v - t) + s;    // the part of v (or s) lost in t
        s = t;
      } else
        s += v;
    }
    SPHLSM_INLINE T value() const { return COMPENSATED ? s + c : s; }
  };

  template <class T, bool COMPENSATED> struct Sum3 {
    Sum<T, COMPENSATED> x, y, z;
    SPHLSM_INLINE void add(T a, T b, T cc)
    {
      x.add(a);
      y.add(b);
      z.add(cc);
    }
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


  /* ======================================================================
     Calibrated lattice model: per-cell assembly with a volumetric term
     (the beam issue, doc/sphlsm_model.rst).  A cell is a lattice cube (3-D)
     or square (2-D, per unit thickness) with 2^DIM corners; corner c sits
     at the owner (corner 0) plus L times the bits of c (bit 0 = +x, 1 = +y,
     2 = +z).  Each cell adds its share to its axial edges (corners one bit
     apart) and face diagonals (two bits apart), and a volumetric energy
     (1/2) K_v L^DIM theta^2, theta = sum_axial (r_e - L) / (2^(DIM-1) L).
  ====================================================================== */

  template <class T> struct CellConstants {
    T k_axial;    ///< spring constant one cell gives each of its axial edges
    T k_diag;     ///< ... each of its face diagonals
    T k_vol;      ///< volumetric modulus K_v (pressure units; may be < 0)
  };

  /// Constants of one cell that make a Cubic-II lattice isotropic with the
  /// requested E and nu.  Equal springs on both connection types give Lame
  /// lambda = mu = k/L (3-D); a square lattice needs k_axial = 2 k_diag, then
  /// lambda = mu = k_diag (2-D, plane strain, per unit thickness).  The
  /// volumetric term adds K_v to lambda: K_v = E (4 nu - 1)/(2 (1 + nu)(1 - 2 nu)).
  /// Cells share an interior axial edge 4 times (2 in 2-D), a face diagonal
  /// twice (once in 2-D).
  template <class T> SPHLSM_INLINE CellConstants<T> lsm_cell_constants(T E, T nu, T L, int dim)
  {
    const T mu = E / (T(2) * (T(1) + nu));
    const T kv = E * (T(4) * nu - T(1)) / (T(2) * (T(1) + nu) * (T(1) - T(2) * nu));
    if (dim == 3) return {mu * L / T(4), mu * L / T(2), kv};
    return {mu, mu, kv};    // 2-D: (2 mu)/2 per cell on axial edges, mu on diagonals
  }

  template <class T> struct CellOut {
    T energy;      ///< springs + volumetric term of the cell
    T virial[6];   ///< sum over its springs of del (x) f: xx yy zz xy xz yz
  };

  /// Forces on the 2^DIM corners of one cell (positions x, velocities v),
  /// rest lengths L and sqrt(2) L, damping b_axial, b_diag on the relative
  /// normal velocity of each spring.  VOL = false drops the volumetric term
  /// (K_v = 0, nu = 1/4) at compile time.
  template <class T, int DIM, bool VOL = true>
  SPHLSM_INLINE CellOut<T> lsm_cell_forces(const Vec3<T> *x, const Vec3<T> *v, const CellConstants<T> &c,
                                           T b_axial, T b_diag, T L, Vec3<T> *f)
  {
    constexpr int NC = 1 << DIM;
    constexpr int NP = NC * (NC - 1) / 2;     // corner pairs
    constexpr T SHARE = T(1 << (DIM - 1));    // cells around an interior axial edge
    CellOut<T> out = {T(0), {T(0), T(0), T(0), T(0), T(0), T(0)}};
    for (int a = 0; a < NC; a++) f[a] = {T(0), T(0), T(0)};

    // pass 1: lengths of the springs (corner pairs one or two bits apart) and,
    // from the axial ones, the volumetric strain of the cell
    T rr[NP];
    T theta = T(0);
    for (int a = 0, p = 0; a < NC; a++)
      for (int b = a + 1; b < NC; b++, p++) {
        const int diff = a ^ b;
        const int nbits = (diff & 1) + ((diff >> 1) & 1) + ((diff >> 2) & 1);
        if (nbits > 2) continue;
        const T dx = x[a].x - x[b].x, dy = x[a].y - x[b].y, dz = x[a].z - x[b].z;
        rr[p] = sqrt(dx * dx + dy * dy + dz * dz);
        if (VOL && nbits == 1) theta += rr[p] - L;
      }
    T fvol = T(0);    // tension along every axial edge
    if (VOL) {
      theta /= SHARE * L;
      T lpow = L;
      for (int d = 1; d < DIM; d++) lpow *= L;
      out.energy = T(0.5) * c.k_vol * lpow * theta * theta;
      fvol = c.k_vol * lpow * theta / (SHARE * L);
    }

    // pass 2: spring, damping and volumetric forces along each spring
    for (int a = 0, p = 0; a < NC; a++)
      for (int b = a + 1; b < NC; b++, p++) {
        const int diff = a ^ b;
        const int nbits = (diff & 1) + ((diff >> 1) & 1) + ((diff >> 2) & 1);
        if (nbits > 2) continue;
        const bool axial = nbits == 1;
        const T dx = x[a].x - x[b].x, dy = x[a].y - x[b].y, dz = x[a].z - x[b].z;
        const T r = rr[p];
        const T rinv = r > T(0) ? T(1) / r : T(0);
        const T nx = dx * rinv, ny = dy * rinv, nz = dz * rinv;
        const T dl = r - (axial ? L : T(M_SQRT2) * L);
        const T k = axial ? c.k_axial : c.k_diag;
        const T vn = (v[a].x - v[b].x) * nx + (v[a].y - v[b].y) * ny + (v[a].z - v[b].z) * nz;
        const T fmag = -(k * dl + (axial ? b_axial : b_diag) * vn + (axial ? fvol : T(0)));
        const T fx = fmag * nx, fy = fmag * ny, fz = fmag * nz;
        f[a].x += fx; f[a].y += fy; f[a].z += fz;
        f[b].x -= fx; f[b].y -= fy; f[b].z -= fz;
        out.energy += T(0.5) * k * dl * dl;
        out.virial[0] += dx * fx; out.virial[1] += dy * fy; out.virial[2] += dz * fz;
        out.virial[3] += dx * fy; out.virial[4] += dx * fz; out.virial[5] += dy * fz;
      }
    return out;
  }

  /// Stiffness that stands for one connection of a cell-model body in the
  /// time step of Eq. 25: the bulk axial constant, scaled by how much the
  /// volumetric term raises a bulk particle's largest diagonal stiffness
  /// (springs 6 k_bulk; 8 cubes add 3 |K_v| L / 2 in 3-D, 4 squares add
  /// 2 |K_v| in 2-D).  With K_v = 0 it is the paper's per-connection k.
  template <class T> SPHLSM_INLINE T lsm_cell_stiffness_bound(const CellConstants<T> &c, T L, int dim)
  {
    if (dim == 3) return T(4) * c.k_axial + fabs(c.k_vol) * L / T(4);
    return T(2) * c.k_axial + T(2) * fabs(c.k_vol) / T(3);
  }

}    // namespace phys
}    // namespace SPHLSM_NS

#endif

/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM: smoothed particle hydrodynamics coupled to a lattice spring
   model, as a LAMMPS plugin.

   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Every formula of SPH-LSM, callable from plain loops and Kokkos kernels
   on CPUs and GPUs.  Stateless free functions, templated on the scalar
   type, no neighbour loops, no LAMMPS includes, nothing a device compiler
   cannot compile.  The pair loop over a particle's neighbours is
   sphlsm_row.h (with its host-only x86 part, sphlsm_row_x86.h), its
   compiled variants sphlsm_dispatch.h.  Equation numbers refer to the
   SPH-LSM paper of the 9th SPHERIC workshop (Paris, June 2014), below
   "the seed"; doc/sphlsm_model.rst documents every reading of its
   garbled equations.
------------------------------------------------------------------------- */

#ifndef LMP_SPHLSM_PHYSICS_H
#define LMP_SPHLSM_PHYSICS_H

#ifdef LMP_KOKKOS
#include <Kokkos_Macros.hpp>
#include <Kokkos_MathematicalFunctions.hpp>
#define SPHLSM_INLINE KOKKOS_INLINE_FUNCTION
#else
#define SPHLSM_INLINE inline
#endif

#include "sphlsm_params.h"

#include <cmath>
#include <type_traits>

/// SPHLSM_DEVICE_PASS: this is the device pass of a GPU compiler (the code being compiled runs on the GPU);
/// SPHLSM_DEVICE_COMPILER: a GPU compiler (nvcc, hipcc, a SYCL compiler) compiles this file, either pass.
/// Code for the device's pass only keys on the first; what a GPU compiler must not see at all (x86
/// intrinsics, GCC vector extensions: sphlsm_row_x86.h) on the second.
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__) || defined(__SYCL_DEVICE_ONLY__)
#define SPHLSM_DEVICE_PASS 1
#endif
#if defined(__CUDACC__) || defined(__HIPCC__) || defined(SYCL_LANGUAGE_VERSION)
#define SPHLSM_DEVICE_COMPILER 1
#endif

/// SPHLSM_ALWAYS_INLINE: on a lambda, inline it whatever its size (one in a SIMD loop must be).
#if defined(__GNUC__) || defined(__clang__)
#define SPHLSM_ALWAYS_INLINE __attribute__((always_inline))
#else
#define SPHLSM_ALWAYS_INLINE
#endif
/// SPHLSM_FORCEINLINE: a function that a SIMD loop calls, inlined whatever its size, as a lambda with
/// SPHLSM_ALWAYS_INLINE is (a call in the loop keeps it scalar; Clang left sph_fluid_pair out of line in some
/// half rows: doc/dev/log.md).
#ifdef LMP_KOKKOS
#define SPHLSM_FORCEINLINE KOKKOS_FORCEINLINE_FUNCTION
#else
#define SPHLSM_FORCEINLINE inline SPHLSM_ALWAYS_INLINE
#endif

namespace SPHLSM_NS {
namespace phys {

  /// The mathematical functions of the formulas: Kokkos' where the plugin has Kokkos (callable on every
  /// device; on CPUs the same inline calls as std's), else std's.
#ifdef LMP_KOKKOS
  namespace math = Kokkos;
#else
  namespace math = std;
#endif

  template <class T> struct Vec3 {
    T x, y, z;
  };

  /// One step of a running sum s (with its compensation c): s += v, and the
  /// part of v (or s) lost in the new s added to c if COMPENSATED (no branch:
  /// SIMD loops keep one (s, c) per lane).
  template <class T, bool COMPENSATED> SPHLSM_INLINE void sum_add(T &s, T &c, T v)
  {
    if (COMPENSATED) {
      const T t = s + v;
      c += (math::fabs(s) >= math::fabs(v)) ? (s - t) + v : (v - t) + s;
      s = t;
    } else
      s += v;
  }

  /// A running sum in T, optionally compensated (Neumaier's variant of Kahan
  /// summation): the seed accumulates its single-precision forces this way
  /// (section III, its ref. [19]).  Exact in double when T is double and
  /// COMPENSATED is false.
  template <class T, bool COMPENSATED> struct Sum {
    T s, c;
    SPHLSM_INLINE Sum() : s(T(0)), c(T(0)) {}
    SPHLSM_INLINE void add(T v) { sum_add<T, COMPENSATED>(s, c, v); }
    SPHLSM_INLINE T value() const { return COMPENSATED ? s + c : s; }
  };
  /// Uncompensated: the sum alone (arrays of per-atom sums hold no unused compensation).
  template <class T> struct Sum<T, false> {
    T s;
    SPHLSM_INLINE Sum() : s(T(0)) {}
    SPHLSM_INLINE void add(T v) { s += v; }
    SPHLSM_INLINE T value() const { return s; }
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
    return zeta * T(2) * math::sqrt(k_initial * m_ref / T(2));
  }

  /* ======================================================================
     Lattice spring model: local correction and force (III-A, III-B)
  ====================================================================== */

  /// Direction cosine magnitudes |cos(theta_ab)_d| of one connection, the
  /// summand of Eqs. 8-10, clamped to [0,1] against rounding (seed III-B).
  template <class T> SPHLSM_INLINE Vec3<T> lsm_abs_cosines(T delx, T dely, T delz, T r)
  {
    const T rinv = r > T(0) ? T(1) / r : T(0);
    const T cx = math::fabs(delx) * rinv, cy = math::fabs(dely) * rinv, cz = math::fabs(delz) * rinv;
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

  /// How many lattice directions corners a and b of a cell differ in: 1 an axial edge, 2 a face diagonal
  /// (both springs), 3 a body diagonal (none).
  SPHLSM_INLINE constexpr int lsm_cell_pair_kind(int a, int b)
  {
    const int diff = a ^ b;
    return (diff & 1) + ((diff >> 1) & 1) + ((diff >> 2) & 1);
  }

  /// Bit of the corner pair (a, b), a < b, in a cell's mask of broken springs: the pairs in the order of
  /// lsm_cell_forces' loops (a, then b > a), whether or not they are springs.
  SPHLSM_INLINE constexpr int lsm_cell_pair_bit(int a, int b, int nc)
  {
    return a * nc - a * (a + 1) / 2 + (b - a - 1);
  }

  /// The corner pairs (lsm_cell_pair_bit) of a cell's axial edges in the order of the pair loop: 12 of a
  /// cube, 4 of a square (a table, so that the sums over them run without testing all 28 or 6 pairs).
  template <int DIM> struct CellAxialPairs {
    static constexpr int N = DIM << (DIM - 1);
    int p[N];
    SPHLSM_INLINE constexpr CellAxialPairs() : p()
    {
      int k = 0;
      for (int a = 0; a < (1 << DIM); a++)
        for (int b = a + 1; b < (1 << DIM); b++)
          if (lsm_cell_pair_kind(a, b) == 1) p[k++] = lsm_cell_pair_bit(a, b, 1 << DIM);
    }
  };

  /// The sum of a cell's axial edges' extensions r_e - L (length(p): corner pair p's length), in the pair
  /// loop's order: the strain of the volumetric term (lsm_cell_volume_tension).
  template <class T, int DIM, class Length> SPHLSM_INLINE T lsm_cell_axial_extension(const Length &length, T L)
  {
    constexpr CellAxialPairs<DIM> axial{};
    T ext = T(0);
    for (int k = 0; k < CellAxialPairs<DIM>::N; k++) ext += length(axial.p[k]) - L;
    return ext;
  }

  /// True if the springs of a cell (corner pairs one or two bits apart) not set in `broken` no longer join
  /// all its corners: the cell is torn in two (or more).
  SPHLSM_INLINE bool lsm_cell_split(unsigned broken, int nc)
  {
    unsigned reached = 1u, last = 0u;    // corners reached from corner 0
    while (reached != last) {
      last = reached;
      for (int a = 0; a < nc; a++)
        for (int b = a + 1; b < nc; b++) {
          if (lsm_cell_pair_kind(a, b) > 2 || (broken >> lsm_cell_pair_bit(a, b, nc) & 1u)) continue;
          if ((reached >> a & 1u) || (reached >> b & 1u)) reached |= (1u << a) | (1u << b);
        }
    }
    return reached != (1u << nc) - 1u;
  }

  /// The mask with every spring of a cell set.
  SPHLSM_INLINE unsigned lsm_cell_all_springs(int nc)
  {
    unsigned all = 0u;
    for (int a = 0; a < nc; a++)
      for (int b = a + 1; b < nc; b++) {
        if (lsm_cell_pair_kind(a, b) <= 2) all |= 1u << lsm_cell_pair_bit(a, b, nc);
      }
    return all;
  }

  /// True if every spring of a cell (corner pairs one or two bits apart) between corner c and the others is
  /// set in `broken`: the corner no longer takes part in the cell.
  SPHLSM_INLINE bool lsm_cell_corner_torn(unsigned broken, int c, int nc)
  {
    for (int o = 0; o < nc; o++) {
      if (o == c || lsm_cell_pair_kind(o, c) > 2) continue;
      const int bit = o < c ? lsm_cell_pair_bit(o, c, nc) : lsm_cell_pair_bit(c, o, nc);
      if (!(broken >> bit & 1u)) return false;
    }
    return true;
  }

  /// A cell's breaking rule: each spring (corner pairs one or two bits apart) whose strain r/r0 - 1, r =
  /// length(p) of corner pair p, exceeds `failure` (> 0) breaks, its bit set; a cell torn in two loses all
  /// its springs (it is no longer a cell: the torn faces become free surfaces, with the other cells'
  /// shares).  Bits are only ever set: breaking is irreversible.
  template <class T, int DIM, class Length>
  SPHLSM_INLINE unsigned lsm_cell_breaks(unsigned broken, const Length &length, T L, T failure)
  {
    constexpr int NC = 1 << DIM;
    if (failure > T(0))
      for (int a = 0, p = 0; a < NC; a++)
        for (int b = a + 1; b < NC; b++, p++) {
          const int nbits = lsm_cell_pair_kind(a, b);
          if (nbits <= 2 && length(p) > (nbits == 1 ? L : T(M_SQRT2) * L) * (T(1) + failure)) broken |= 1u << p;
        }
    if (broken && lsm_cell_split(broken, NC)) broken = lsm_cell_all_springs(NC);
    return broken;
  }

  /// The volumetric term of an intact cell from the sum of its axial edges' extensions (r_e - L):
  /// theta = sum/(2^(DIM-1) L), energy (1/2) K_v L^DIM theta^2, returned the tension it puts along every
  /// axial edge, K_v L^DIM theta/(2^(DIM-1) L).
  template <class T, int DIM> SPHLSM_INLINE T lsm_cell_volume_tension(T k_vol, T L, T extension_sum, T &energy)
  {
    constexpr T SHARE = T(1 << (DIM - 1));    // cells around an interior axial edge
    const T theta = extension_sum / (SHARE * L);
    T lpow = L;
    for (int d = 1; d < DIM; d++) lpow *= L;
    energy = T(0.5) * k_vol * lpow * theta * theta;
    return k_vol * lpow * theta / (SHARE * L);
  }

  /// Force on end a of one cell-model connection (del = x_a - x_b, length r, rest length r0): spring k,
  /// damping b on the relative normal velocity, and a tension (the cells' volumetric terms) along it,
  /// F_a = -(k (r - r0) + b (dv . n) + tension) n.  Energy (1/2) k (r - r0)^2.
  template <class T>
  SPHLSM_INLINE SpringOut<T> lsm_connection_force(T k, T b, T tension, T delx, T dely, T delz, T r, T r0, T dvx,
                                                  T dvy, T dvz)
  {
    const T rinv = r > T(0) ? T(1) / r : T(0);
    const T nx = delx * rinv, ny = dely * rinv, nz = delz * rinv;
    const T dl = r - r0;
    const T vn = dvx * nx + dvy * ny + dvz * nz;
    const T fmag = -(k * dl + b * vn + tension);
    return {{fmag * nx, fmag * ny, fmag * nz}, T(0.5) * k * dl * dl};
  }

  /// Forces on the 2^DIM corners of one cell (positions x, velocities v),
  /// rest lengths L and sqrt(2) L, damping b_axial, b_diag on the relative
  /// normal velocity of each spring.  VOL = false drops the volumetric term
  /// (K_v = 0, nu = 1/4) at compile time.  Damage: the springs whose bits
  /// (lsm_cell_pair_bit) are set in `broken` are gone; with failure > 0 the
  /// springs break by lsm_cell_breaks, before their forces.  A cell with
  /// any spring broken has no volumetric term (its volume is no longer
  /// held).  Breaking removes energy, adds none.
  template <class T, int DIM, bool VOL = true>
  SPHLSM_INLINE CellOut<T> lsm_cell_forces(const Vec3<T> *x, const Vec3<T> *v, const CellConstants<T> &c,
                                           T b_axial, T b_diag, T L, Vec3<T> *f, unsigned &broken,
                                           T failure = T(0))
  {
    constexpr int NC = 1 << DIM;
    constexpr int NP = NC * (NC - 1) / 2;     // corner pairs
    CellOut<T> out = {T(0), {T(0), T(0), T(0), T(0), T(0), T(0)}};
    for (int a = 0; a < NC; a++) f[a] = {T(0), T(0), T(0)};

    // pass 1: lengths of the springs (corner pairs one or two bits apart) and,
    // from the axial ones, the volumetric strain of the cell
    T rr[NP];
    for (int a = 0, p = 0; a < NC; a++)
      for (int b = a + 1; b < NC; b++, p++) {
        if (lsm_cell_pair_kind(a, b) > 2) continue;
        const T dx = x[a].x - x[b].x, dy = x[a].y - x[b].y, dz = x[a].z - x[b].z;
        rr[p] = math::sqrt(dx * dx + dy * dy + dz * dz);
      }
    const auto length = [&](int p) { return rr[p]; };
    broken = lsm_cell_breaks<T, DIM>(broken, length, L, failure);
    T fvol = T(0);    // tension along every axial edge
    if (VOL && !broken)
      fvol = lsm_cell_volume_tension<T, DIM>(c.k_vol, L, lsm_cell_axial_extension<T, DIM>(length, L), out.energy);

    // pass 2: spring, damping and volumetric forces along each spring
    for (int a = 0, p = 0; a < NC; a++)
      for (int b = a + 1; b < NC; b++, p++) {
        const int nbits = lsm_cell_pair_kind(a, b);
        if (nbits > 2 || (broken >> p & 1u)) continue;
        const bool axial = nbits == 1;
        const T dx = x[a].x - x[b].x, dy = x[a].y - x[b].y, dz = x[a].z - x[b].z;
        const auto s = lsm_connection_force<T>(axial ? c.k_axial : c.k_diag, axial ? b_axial : b_diag,
                                               axial ? fvol : T(0), dx, dy, dz, rr[p],
                                               axial ? L : T(M_SQRT2) * L, v[a].x - v[b].x, v[a].y - v[b].y,
                                               v[a].z - v[b].z);
        f[a].x += s.f.x; f[a].y += s.f.y; f[a].z += s.f.z;
        f[b].x -= s.f.x; f[b].y -= s.f.y; f[b].z -= s.f.z;
        out.energy += s.energy;
        out.virial[0] += dx * s.f.x; out.virial[1] += dy * s.f.y; out.virial[2] += dz * s.f.z;
        out.virial[3] += dx * s.f.y; out.virial[4] += dx * s.f.z; out.virial[5] += dy * s.f.z;
      }
    return out;
  }

  /// An intact cell that breaks nothing (no damage).
  template <class T, int DIM, bool VOL = true>
  SPHLSM_INLINE CellOut<T> lsm_cell_forces(const Vec3<T> *x, const Vec3<T> *v, const CellConstants<T> &c,
                                           T b_axial, T b_diag, T L, Vec3<T> *f)
  {
    unsigned intact = 0u;
    return lsm_cell_forces<T, DIM, VOL>(x, v, c, b_axial, b_diag, L, f, intact);
  }

  /// Stiffness that stands for one connection of a cell-model body in the
  /// time step of Eq. 25: the bulk axial constant, scaled by how much the
  /// volumetric term raises a bulk particle's largest diagonal stiffness
  /// (springs 6 k_bulk; 8 cubes add 3 |K_v| L / 2 in 3-D, 4 squares add
  /// 2 |K_v| in 2-D).  With K_v = 0 it is the paper's per-connection k.
  template <class T> SPHLSM_INLINE T lsm_cell_stiffness_bound(const CellConstants<T> &c, T L, int dim)
  {
    if (dim == 3) return T(4) * c.k_axial + math::fabs(c.k_vol) * L / T(4);
    return T(2) * c.k_axial + T(2) * math::fabs(c.k_vol) / T(3);
  }

  /// A cell's constants and damping: the mean of its corners' materials (add_corner for each of its nc
  /// corners), and its time-step term of Eq. 25, the squared oscillation time of its stiffest connection
  /// between its lightest corner's mass and an equal one: (m_min/2) / lsm_cell_stiffness_bound.
  struct CellMaterial {
    CellConstants<double> k = {0.0, 0.0, 0.0};
    double b_axial = 0.0, b_diag = 0.0, mmin = BIG;
    double failure = 0.0;    // the weakest corner's failure strain (0: none breaks)
    SPHLSM_INLINE void add_corner(const LSMMaterial &m, double mass, int nc)
    {
      if (m.failure > 0.0 && (failure == 0.0 || m.failure < failure)) failure = m.failure;
      k.k_axial += m.cell_k[0] / nc;
      k.k_diag += m.cell_k[1] / nc;
      k.k_vol += m.cell_k[2] / nc;
      b_axial += m.cell_b[0] / nc;
      b_diag += m.cell_b[1] / nc;
      mmin = mass < mmin ? mass : mmin;
    }
    SPHLSM_INLINE double dt_squared(double L, int dim) const
    {
      return 0.5 * mmin / lsm_cell_stiffness_bound(k, L, dim);
    }
  };


  /// One connection's constants, summed over the cells holding it: ref(s) for s = 0..3 is cell << 5 | corner
  /// pair of each (-1 after the last), mat(n) a cell's CellMaterial, mask(n) its broken springs; a broken
  /// share adds nothing.  breaking: the weakest intact share's failure strain (0: none can break).
  struct ConnectionConstants {
    double k = 0.0, b = 0.0, failure = 0.0;
  };
  template <class Ref, class Mat, class Mask>
  SPHLSM_INLINE ConnectionConstants lsm_connection_constants(bool axial, const Ref &ref, const Mat &mat,
                                                             const Mask &mask)
  {
    ConnectionConstants out;
    for (int s = 0; s < 4 && ref(s) >= 0; s++) {
      const int n = ref(s) >> 5, p = ref(s) & 31;
      if (mask(n) >> p & 1u) continue;
      const CellMaterial &cm = mat(n);
      out.k += axial ? cm.k.k_axial : cm.k.k_diag;
      out.b += axial ? cm.b_axial : cm.b_diag;
      if (cm.failure > 0.0 && (out.failure == 0.0 || cm.failure < out.failure)) out.failure = cm.failure;
    }
    return out;
  }


  /* ======================================================================
     Weakly-compressible SPH (seed section II, as in DualSPHysics)
  ====================================================================== */

  enum SPHKernel { KERNEL_WENDLAND = 0, KERNEL_CUBIC = 1 };

  template <class T> struct KernelOut {
    T w;      ///< W(r, h)
    T fac;    ///< (dW/dr)/r, so that grad_a W_ab = fac * (x_a - x_b)
  };

  /// Normalisation alpha_D of the kernels below, per dimension.
  template <class T> SPHLSM_INLINE T sph_kernel_norm(int kernel, int dim, T h)
  {
    const T hd = dim == 3 ? h * h * h : h * h;
    if (kernel == KERNEL_WENDLAND) return (dim == 3 ? T(21.0 / (16.0 * M_PI)) : T(7.0 / (4.0 * M_PI))) / hd;
    return (dim == 3 ? T(1.0 / M_PI) : T(10.0 / (7.0 * M_PI))) / hd;
  }

  /// Smoothing kernel with support 2h at q = r/h, given alpha_D and 1/h.
  /// Wendland C2 ("quintic", Wendland 1995): W = a (1 - q/2)^4 (2q + 1),
  /// a = 7/(4 pi h^2) in 2-D, 21/(16 pi h^3) in 3-D; cubic spline
  /// (Monaghan & Lattanzio 1985): a = 10/(7 pi h^2), 1/(pi h^3).
  template <class T, int KERNEL> SPHLSM_INLINE KernelOut<T> sph_kernel_q(T q, T a, T hinv)
  {
    // no branches, only selects: zero beyond q = 2 by clamping, so SIMD loops vectorise
    if (KERNEL == KERNEL_WENDLAND) {
      const T u0 = T(1) - T(0.5) * q, u = u0 > T(0) ? u0 : T(0), u3 = u * u * u;
      // dW/dr = -5 a q u^3 / h, so (dW/dr)/r = -5 a u^3 / h^2 (the constant factors grouped: computed once
      // in a pair loop, where a and h are the same for every pair)
      return {u3 * u * (T(2) * a * q + a), u3 * (T(-5) * a * hinv * hinv)};
    }
    const T u0 = T(2) - q, u = u0 > T(0) ? u0 : T(0);
    const T w_in = a * (T(1) - T(1.5) * q * q + T(0.75) * q * q * q), fac_in = a * (T(-3) + T(2.25) * q) * hinv * hinv;
    const T w_out = a * T(0.25) * u * u * u, fac_out = q > T(0) ? a * T(-0.75) * u * u * hinv * hinv / q : T(0);
    return {q < T(1) ? w_in : w_out, q < T(1) ? fac_in : fac_out};
  }

  /// The kernel at distance r (any kernel, for probes and tests).
  template <class T> SPHLSM_INLINE KernelOut<T> sph_kernel(int kernel, int dim, T r, T h)
  {
    const T a = sph_kernel_norm(kernel, dim, h);
    return kernel == KERNEL_WENDLAND ? sph_kernel_q<T, KERNEL_WENDLAND>(r / h, a, T(1) / h)
                                     : sph_kernel_q<T, KERNEL_CUBIC>(r / h, a, T(1) / h);
  }

  /// Tait equation of state, Eq. 4: P = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma.
  /// gamma = 7, the usual value, by multiplication (a general pow costs ten times as much).
  template <class T> SPHLSM_INLINE T tait_pressure(T rho, T rho0, T c0, T gamma)
  {
    const T q = rho / rho0;
    T qg;
    if (gamma == T(7)) {
      const T q3 = q * q * q;
      qg = q3 * q3 * q;
    } else
      qg = math::pow(q, gamma);
    return c0 * c0 * rho0 / gamma * (qg - T(1));
  }

  /// Speed of sound of the Tait fluid at density rho: c0 (rho/rho0)^((gamma-1)/2).
  template <class T> SPHLSM_INLINE T tait_sound_speed(T rho, T rho0, T c0, T gamma)
  {
    const T q = rho / rho0;
    return gamma == T(7) ? c0 * q * q * q : c0 * math::pow(q, T(0.5) * (gamma - T(1)));
  }

  /// What an atom type is to the SPH pair: nothing (an LSM particle, say), fluid,
  /// a dynamic boundary particle, or an SPH-LSM particle (a solid particle in
  /// reach of the fluid, seed III-D).
  enum SPHRole { ROLE_NONE = 0, ROLE_FLUID = 1, ROLE_BOUNDARY = 2, ROLE_SOLID = 3 };

  /// Which pairs interact through SPH: any two SPH particles except two
  /// boundary particles (DualSPHysics' DBC) and two SPH-LSM particles (seed
  /// III-D: "SPH interactions only occur between SPH and SPH-LSM particles
  /// and not between SPH-LSM particles"; between them the lattice acts).
  SPHLSM_INLINE bool sph_interacts(int role_a, int role_b)
  {
    if (role_a == ROLE_NONE || role_b == ROLE_NONE) return false;
    if (role_a == role_b && role_a != ROLE_FLUID) return false;
    return true;
  }

  /// Which interacting pairs take delta-SPH density diffusion: none with an
  /// SPH-LSM particle (as DualSPHysics applies it between fluid particles, not
  /// with floating bodies).  Its density is the pressure with which a body holds
  /// the fluid or a wall off.  Diffused across a body and a wall, the contact
  /// pressure under a body resting on the floor leaks away and the body sinks
  /// into the wall (examples/boxdrop, rho_s = 1500: 1.1 cm in 1.4 s); diffused
  /// across the body and the fluid, the water film under that box was drawn
  /// into it (17 fluid particles inside after 4 s).  With `ghost_walls`
  /// (boundary mdbc) none with a boundary particle either, as DualSPHysics'
  /// diffusion term: such a wall's density is the fluid's, extrapolated with
  /// its hydrostatic gradient, and Molteni's term, which has no hydrostatic
  /// correction, would feed that gradient into the fluid with nothing to
  /// balance it (the 2-D hydrostatic tank's pressure rose 3 % in 3 s).
  SPHLSM_INLINE bool sph_diffuses(int role_a, int role_b, bool ghost_walls = false)
  {
    if (ghost_walls && (role_a == ROLE_BOUNDARY || role_b == ROLE_BOUNDARY)) return false;
    return role_a != ROLE_SOLID && role_b != ROLE_SOLID;
  }

  /// Which pairs take the optional wall repulsion: a fluid and a boundary
  /// particle, and with `solid_walls` (pair_style ... interface extrapolate,
  /// where SPH-LSM particles are walls to the fluid, as Adami's are) also an
  /// SPH-LSM particle and a fluid or boundary particle.  With the body's
  /// pressure extrapolated nothing else keeps a body that lands on the floor
  /// out of it (the kernel gradient vanishes as two particles meet: in
  /// examples/boxdrop, 2-D, 9 x 9, rho_s = 1500, the body's bottom row sank to
  /// 0.08 spacings from the floor's top row), nor the fluid out of the body (21
  /// fluid particles entered that box through its leading face as it sank).
  /// Without `solid_walls` (the seed's continuity) the body's own density
  /// holds both off, and its pairs take no repulsion.
  SPHLSM_INLINE bool sph_repels(int role_a, int role_b, bool solid_walls)
  {
    const auto one_way = [solid_walls](int a, int b) {
      if (a == ROLE_BOUNDARY) return b == ROLE_FLUID || (solid_walls && b == ROLE_SOLID);
      return solid_walls && a == ROLE_SOLID && b == ROLE_FLUID;
    };
    return one_way(role_a, role_b) || one_way(role_b, role_a);
  }

  /// The three pair rules above as tables indexed by SPH_NROLES role_a + role_b,
  /// 1 or 0 in the loop's scalar type.  The pair loop picks a neighbour's entry
  /// of its particle's row with selects (sph_role_pick), not by indexing: a
  /// SIMD loop would gather it.
  constexpr int SPH_NROLES = 4;

  template <class T> struct SPHPairTable {
    T interacts[SPH_NROLES * SPH_NROLES], diffuses[SPH_NROLES * SPH_NROLES], repels[SPH_NROLES * SPH_NROLES];
  };

  template <class T> inline SPHPairTable<T> sph_pair_table(bool solid_walls, bool ghost_walls = false)
  {
    SPHPairTable<T> t;
    for (int a = 0; a < SPH_NROLES; a++)
      for (int b = 0; b < SPH_NROLES; b++) {
        t.interacts[SPH_NROLES * a + b] = sph_interacts(a, b) ? T(1) : T(0);
        t.diffuses[SPH_NROLES * a + b] = sph_diffuses(a, b, ghost_walls) ? T(1) : T(0);
        t.repels[SPH_NROLES * a + b] = sph_repels(a, b, solid_walls) ? T(1) : T(0);
      }
    return t;
  }

  /// Row a of a table (a particle's rules against every role), held by value.
  template <class T> struct SPHRoleRow {
    T e0, e1, e2, e3;
  };
  template <class T> SPHLSM_INLINE SPHRoleRow<T> sph_role_row(const T *table, int role_a)
  {
    const T *r = table + SPH_NROLES * role_a;
    return {r[0], r[1], r[2], r[3]};
  }


  /// Monaghan's (1994) repulsive boundary force, here beside the dynamic
  /// boundary's pressure: the force on a is c (x_a - x_b) with
  ///   c = mu D ((r0/r)^12 - (r0/r)^4) / r^2  for r < r0, else 0,
  /// mu = 2 m_a m_b/(m_a + m_b) (m for equal masses: then D is the strength
  /// per unit mass of Monaghan's paper, m^2/s^2, about 5 g H or the square of
  /// the largest speed).  Zero at r0 and continuous there; only the 1/r^12
  /// part matters at contact, so a particle cannot be pressed between wall
  /// particles (DBC alone lets it in: the pressure sum of a regular wall
  /// lattice has no minimum at its surface).  Below r0/10 the coefficient is
  /// that of r0/10 (10^12 times D): finite for coincident particles (r = 0),
  /// since the pair loop multiplies it by 0 for pairs that do not repel, and
  /// 0 times inf is NaN.  (Two fluid particles pressed into the film under a
  /// sinking box merge to the last bit: doc/validation.md.)
  template <class T> SPHLSM_INLINE T sph_repulsion(T rsq, T d, T r0sq, T ma, T mb)
  {
    const T r2 = rsq > T(0.01) * r0sq ? rsq : T(0.01) * r0sq;
    const T s2 = r0sq / r2, s4 = s2 * s2;
    return rsq < r0sq ? T(2) * ma * mb / (ma + mb) * d * (s4 * s4 * s4 - s4) / r2 : T(0);
  }

  /// The mass a particle has in SPH sums: `fixed` (rho0 times the volume it
  /// stands for, pair_coeff ... volume V) if set, else its mass times `scale`
  /// (rho0/rho_s for an SPH-LSM type: the fluid its volume m/rho_s holds; 1 for fluid).
  template <class T> SPHLSM_INLINE T sph_mass(T m, T scale, T fixed)
  {
    return fixed > T(0) ? fixed : m * scale;
  }

  enum SPHViscosity { VISC_NONE = 0, VISC_LAMINAR = 1, VISC_ARTIFICIAL = 2 };
  enum SPHDiffusion { DIFF_NONE = 0, DIFF_MOLTENI = 1 };

  template <class T> struct FluidParams {
    int kernel, dim, viscosity, diffusion;
    int xsph;       ///< 1: sum the XSPH correction (the integrator uses it)
    T h, nu0;       ///< smoothing length; kinematic viscosity (laminar)
    T alpha;        ///< artificial viscosity coefficient (Monaghan)
    T delta;        ///< delta-SPH coefficient (Molteni & Colagrossi)
    T eta2;         ///< 0.01 h^2, keeps 1/r^2 finite
    T hinv, norm;   ///< 1/h and the kernel's alpha_D
    int repulsion;  ///< 1: wall repulsion between fluid and boundary particles (sph_repulsion)
    T rep_d, rep_r0sq;  ///< its strength D (m^2/s^2) and range r0^2
    int precision;  ///< Precision (sphlsm_params.h): the pair loop's arithmetic (sph_fluid_row)
    T ghyd[3];      ///< gravity of delta-SPH's hydrostatic correction (Fourtakas et al. 2019); 0: Molteni's term
  };


  /// The same parameters in another scalar type (the float pair loops).
  template <class U, class T> inline FluidParams<U> fluid_params_as(const FluidParams<T> &p)
  {
    return {p.kernel, p.dim, p.viscosity, p.diffusion, p.xsph, U(p.h), U(p.nu0), U(p.alpha), U(p.delta), U(p.eta2),
            U(p.hinv), U(p.norm), p.repulsion, U(p.rep_d), U(p.rep_r0sq), p.precision,
            {U(p.ghyd[0]), U(p.ghyd[1]), U(p.ghyd[2])}};
  }

  /// The value of a template parameter of the pair terms (sph_fluid_pair) and loop (sph_fluid_row) that
  /// stands for a setting not compiled in: the term is decided by the parameters at run time, as a branch
  /// that every particle of a loop takes the same way (GPU kernels: phys::SPHDeviceTerms, sphlsm_dispatch.h).
  constexpr int SPH_RUNTIME = -1;
  /// A setting as a variant has it: its compiled value, or with SPH_RUNTIME the run-time one.
  SPHLSM_INLINE constexpr int sph_setting(int compiled, int runtime)
  {
    return compiled == SPH_RUNTIME ? runtime : compiled;
  }

  /// A particle as the pair sees it; prho2 = P/rho^2, computed once per particle.
  template <class T> struct FluidParticle {
    T rho, prho2, cs, mass, vx, vy, vz;
  };

  template <class T> struct FluidPairOut {
    T fx, fy, fz;       ///< force on a (mass times acceleration), minus on b
    T drho_a, drho_b;   ///< density rates of a and b (continuity + diffusion)
    T xw_a, xw_b;       ///< XSPH weights: a's correction gains xw_a (v_b - v_a), b's xw_b (v_a - v_b)
    T visc_rate;        ///< |h v_ab.r_ab/(r^2 + eta^2)| for the time step of Eq. 24
  };

  /// Everything one pair a, b (x_a - x_b = del) contributes:
  /// momentum, Eq. 1: -m_a m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab;
  /// laminar viscosity of Lo & Shao (2002), Eq. 2:
  ///   m_a m_b 4 nu0 (r_ab . grad_a W_ab) / ((rho_a + rho_b)(r^2 + eta^2)) v_ab;
  /// or Monaghan's artificial viscosity, -m_a m_b Pi_ab grad_a W_ab with
  ///   Pi_ab = -alpha cbar mu_ab / rhobar, mu_ab = h v_ab.r_ab/(r^2 + eta^2) (approaching pairs);
  /// continuity, Eq. 3: drho_a/dt = m_b v_ab . grad_a W_ab (and a <-> b);
  /// XSPH (Monaghan 1989): a's velocity correction gains m_b/rhobar_ab (v_b - v_a) W_ab;
  /// delta-SPH (Molteni & Colagrossi 2009): + 2 delta h cbar (m_b/rho_b) (rho_b - rho_a - rho^H_ba)
  ///   (r_ba . grad_a W_ab)/(r^2 + eta^2), with r_ba = -del and, with prm.ghyd = g, Fourtakas et al.'s
  ///   (2019) hydrostatic part rho^H_ba = rhobar g.(x_b - x_a)/cbar^2 (linear in the depth difference; 0
  ///   without g): the term then leaves a fluid at rest in hydrostatic balance as it is.
  /// Forces are equal and opposite; mass and momentum are conserved.
  /// With REPEL, pairs that `repel` (sph_repels) add the wall repulsion, sph_repulsion.
  /// KERNEL, VISC, DIFF, XSPH and REPEL are compile-time copies of prm.kernel,
  /// prm.viscosity, prm.diffusion, prm.xsph and prm.repulsion: a term a scene
  /// does not use is not in its loop.  VISC, DIFF, XSPH and REPEL may be
  /// SPH_RUNTIME instead: the term is then decided by prm at run time.
  template <class T, int KERNEL, int VISC, int DIFF, int XSPH, int REPEL = 0>
  SPHLSM_FORCEINLINE FluidPairOut<T> sph_fluid_pair(const FluidParams<T> &prm, const FluidParticle<T> &a,
                                                    const FluidParticle<T> &b, T delx, T dely, T delz, T rsq,
                                                    bool diffuse = true, bool repel = false)
  {
    const int visc = sph_setting(VISC, prm.viscosity), diff = sph_setting(DIFF, prm.diffusion);
    const int xsph = sph_setting(XSPH, prm.xsph), repulsion = sph_setting(REPEL, prm.repulsion);
    const T r = math::sqrt(rsq);
    const auto k = sph_kernel_q<T, KERNEL>(r * prm.hinv, prm.norm, prm.hinv);
    const T dvx = a.vx - b.vx, dvy = a.vy - b.vy, dvz = a.vz - b.vz;
    const T vr = dvx * delx + dvy * dely + dvz * delz;    // v_ab . r_ab
    const T rdw = k.fac * rsq;                             // r_ab . grad_a W_ab
    const T r2e = rsq + prm.eta2, rhosum = a.rho + b.rho;
    const T inv_both = T(1) / (r2e * rhosum);    // one division for 1/(r^2 + eta^2) and 1/(rho_a + rho_b)
    const T inv_r2 = inv_both * rhosum;
    const T inv_rhosum = inv_both * r2e;
    // factors of a first: in a pair loop, where a is the row's particle, computed once a row
    const T mm_neg = (-a.mass) * b.mass, mm = a.mass * b.mass;
    FluidPairOut<T> out;
    // pressure (and artificial viscosity) act along grad W
    T coef = mm_neg * (a.prho2 + b.prho2);
    const T mu = prm.h * vr * inv_r2;
    // optional terms: computed, then multiplied by 1 or 0 (a select would let the compiler load their
    // operands under a mask, which stops SIMD loops from vectorising)
    if (visc == VISC_ARTIFICIAL) coef += (vr < T(0) ? T(1) : T(0)) * mm * prm.alpha * (a.cs + b.cs) * mu * inv_rhosum;
    T cdel = coef * k.fac;    // the force is cdel (x_a - x_b)
    if (repulsion) cdel += (repel ? T(1) : T(0)) * sph_repulsion(rsq, prm.rep_d, prm.rep_r0sq, a.mass, b.mass);
    out.fx = cdel * delx;
    out.fy = cdel * dely;
    out.fz = cdel * delz;
    if (visc == VISC_LAMINAR) {    // 1/((rho_a + rho_b)(r^2 + eta^2)) is inv_both
      const T lam = mm_neg * (rdw * inv_both) * (T(-4) * prm.nu0);
      out.fx += lam * dvx;
      out.fy += lam * dvy;
      out.fz += lam * dvz;
    }
    const T vdw = vr * k.fac;    // v_ab . grad_a W_ab (= v_ba . grad_b W_ba)
    out.drho_a = b.mass * vdw;
    out.drho_b = a.mass * vdw;
    if (diff == DIFF_MOLTENI) {
      const T csum = a.cs + b.cs, gdel = prm.ghyd[0] * delx + prm.ghyd[1] * dely + prm.ghyd[2] * delz;
      const T hyd = gdel * T(2) * rhosum / (csum * csum);    // rho_b^H - rho_a^H = -rhobar g.del / cbar^2
      const T d = prm.delta * prm.h * csum * (b.rho - a.rho + hyd) * (-rdw) * inv_r2;
      const T on = diffuse ? T(1) : T(0);
      out.drho_a += on * d * b.mass / b.rho;
      out.drho_b -= on * d * a.mass / a.rho;
    }
    if (xsph) {
      const T w2 = T(2) * k.w * inv_rhosum;
      out.xw_a = b.mass * w2;
      out.xw_b = a.mass * w2;
    } else
      out.xw_a = out.xw_b = T(0);
    out.visc_rate = math::fabs(mu);
    return out;
  }

  /// What the pair loop reads of a particle: SPH_NPACK values, stored in two
  /// blocks of an array for n atoms (sph_packed_index): the first
  /// SPH_NPACK_A of every atom side by side (x, v, density, P/rho^2: one
  /// cache line of doubles), then the other SPH_NPACK_B of every atom
  /// (sound speed, SPH mass, role, pad).  Measured back to back on the fluid
  /// bench's block: 2.5 s with the two blocks against 3.15 s with rows of 12.
  enum SPHPacked { PK_X = 0, PK_V = 3, PK_RHO = 6, PK_PRHO2 = 7, PK_CS = 8, PK_MASS = 9, PK_ROLE = 10 };
  constexpr int SPH_NPACK_A = 8, SPH_NPACK_B = 4, SPH_NPACK = SPH_NPACK_A + SPH_NPACK_B;

  /// Where value k of atom j is in a packed array for n atoms, in the index type I of n.  The pair loops
  /// read floats by int (n at most SPH_NPACK_MAX_ATOMS, checked where the arrays grow) and doubles by long,
  /// sph_index_t: with 64-bit offsets GCC cannot emulate a float loop's gathers without AVX-512 and leaves
  /// it scalar; the double loop is faster by long (doc/dev/log.md).
  constexpr int SPH_NPACK_MAX_ATOMS = 2147483647 / SPH_NPACK;
  template <class T> using sph_index_t = std::conditional_t<std::is_same_v<T, float>, int, long>;
  template <class I> SPHLSM_INLINE I sph_packed_index(I n, int j, int k)
  {
    return k < SPH_NPACK_A ? I(SPH_NPACK_A) * j + k : I(SPH_NPACK_A) * n + I(SPH_NPACK_B) * j + (k - SPH_NPACK_A);
  }

  /// A packed array of atoms (sph_pack, sph_packed_index) as the pair loops read it: pk(j, k), value k of
  /// atom j, by reference (sph_stage_load4 takes the address of an atom's block).  n: the array's atoms.
  template <class T> struct SPHPackedView {
    const T *p;
    sph_index_t<T> n;
    SPHLSM_INLINE const T &operator()(int j, int k) const { return p[sph_packed_index(n, j, k)]; }
  };

  /// The SPH_NPACK values p of a particle (x, v, density, P/rho^2, sound
  /// speed, SPH mass, role) from its state and its type's coefficients
  /// (rho0, c0, gamma; mass m, scaled as sph_mass does); returns the sound
  /// speed.  A particle without SPH (role ROLE_NONE) gets zeros, and the
  /// density 1: the pair loop drops it (its kernel taken beyond the support), but must not divide by 0.
  template <class T>
  SPHLSM_INLINE double sph_pack(T *p, const double x[3], const double v[3], double rho, int role, double rho0,
                                double c0, double gamma, double m, double mass_scale, double fixed_mass)
  {
    const bool sph = role != ROLE_NONE;
    const double cs = sph ? tait_sound_speed(rho, rho0, c0, gamma) : 0.0;
    for (int d = 0; d < 3; d++) {
      p[PK_X + d] = T(x[d]);
      p[PK_V + d] = T(v[d]);
    }
    p[PK_RHO] = T(sph ? rho : 1.0);
    p[PK_PRHO2] = T(sph ? tait_pressure(rho, rho0, c0, gamma) / (rho * rho) : 0.0);
    p[PK_CS] = T(cs);
    p[PK_MASS] = T(sph ? sph_mass(m, mass_scale, fixed_mass) : 0.0);
    p[PK_ROLE] = T(role);
    p[SPH_NPACK - 1] = T(0);
    return cs;
  }

  /// Prescribed rotation of a boundary particle (a rotor): about the axis
  /// through p with unit direction a, by the angle theta (right hand) from
  /// its position r0 (Rodrigues: r = c d + s (a x d) + (1 - c)(a . d) a,
  /// d = r0 - p, c = cos theta, s = sin theta), turning at the angular
  /// velocity w: v = w a x (r - p).
  template <class T> SPHLSM_INLINE void rotate_about(const T p[3], const T a[3], T theta, T w, const T r0[3],
                                                    T r[3], T v[3])
  {
    const T d[3] = {r0[0] - p[0], r0[1] - p[1], r0[2] - p[2]};
    const T c = math::cos(theta), s = math::sin(theta), ad = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
    const T axd[3] = {a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0]};
    T e[3];
    for (int k = 0; k < 3; k++) {
      e[k] = c * d[k] + s * axd[k] + (T(1) - c) * ad * a[k];
      r[k] = p[k] + e[k];
    }
    v[0] = w * (a[1] * e[2] - a[2] * e[1]);
    v[1] = w * (a[2] * e[0] - a[0] * e[2]);
    v[2] = w * (a[0] * e[1] - a[1] * e[0]);
  }

  /// The angle theta and angular velocity w of a rotation at omega, t after
  /// its origin: omega t; with a spin-up over ts > 0 (omega ramped linearly
  /// from 0, so that a rotor does not start impulsively in water)
  /// omega t^2 / (2 ts) and omega t / ts up to ts, omega (t - ts / 2) after.
  template <class T> SPHLSM_INLINE void rotation_angle(T omega, T ts, T t, T &theta, T &w)
  {
    if (ts > T(0) && t < ts) {
      theta = T(0.5) * omega * t * t / ts;
      w = omega * t / ts;
    } else {
      theta = omega * (ts > T(0) ? t - T(0.5) * ts : t);
      w = omega;
    }
  }

  /// The vector n turned by the angle theta about the unit axis a (a wall's ghost-node vector on a rotor).
  template <class T, class V> SPHLSM_INLINE void rotate_vector(const T a[3], T theta, V &&n)
  {
    const T zero[3] = {T(0), T(0), T(0)}, n0[3] = {T(n[0]), T(n[1]), T(n[2])};
    T r[3], w[3];
    rotate_about(zero, a, theta, T(0), n0, r, w);
    for (int k = 0; k < 3; k++) n[k] = r[k];
  }

  /// A prescribed motion of boundary particles (fix sphlsm/integrate rotate,
  /// linear, wiggle): a rotation about the axis through p along the unit
  /// vector a at omega (reached after a spin-up over spinup, 0: none), then
  /// a translation at vel and an oscillation of amplitude amp at angular
  /// frequency wfreq (2 pi / period; 0: none).
  template <class T> struct Motion {
    T p[3], a[3], omega, vel[3], amp[3], wfreq, spinup;
  };

  /// Position r and velocity v, t after the origin, of the particle that
  /// started at r0: r = p + R(theta(t))(r0 - p) + vel t + amp sin(wfreq t),
  /// v = theta'(t) a x (R(theta(t))(r0 - p)) + vel + amp wfreq cos(wfreq t),
  /// theta of rotation_angle.
  template <class T> SPHLSM_INLINE void prescribed_motion(const Motion<T> &m, T t, const T r0[3], T r[3], T v[3])
  {
    T theta, w;
    rotation_angle(m.omega, m.spinup, t, theta, w);
    rotate_about(m.p, m.a, theta, w, r0, r, v);
    const T s = math::sin(m.wfreq * t), c = math::cos(m.wfreq * t);
    for (int k = 0; k < 3; k++) {
      r[k] += m.vel[k] * t + m.amp[k] * s;
      v[k] += m.vel[k] + m.amp[k] * m.wfreq * c;
    }
  }

  /// Symplectic predictor of DualSPHysics for one component of one particle:
  /// x^{n+1/2} = x^n + dt/2 (v^n + eps xsph^n), v^{n+1/2} = v^n + dt/2 a^n.
  template <class T, class R> SPHLSM_INLINE void sph_predict(R &&x, R &&v, T a, T xsph, T eps, T dt)
  {
    x += T(0.5) * dt * (v + eps * xsph);
    v += T(0.5) * dt * a;
  }

  /// Symplectic corrector for one component: v^{n+1} = v^n + dt a^{n+1/2},
  /// x^{n+1} = x^{n+1/2} + dt/2 (v^{n+1} + eps xsph^{n+1/2}).
  template <class T, class R> SPHLSM_INLINE void sph_correct(R &&x, R &&v, T v_n, T a, T xsph, T eps, T dt)
  {
    v = v_n + dt * a;
    x += T(0.5) * dt * (v + eps * xsph);
  }

  /// Solid sub-cycling (multiple time stepping): which atoms take the
  /// sub-steps: those of the integrator's group that belong to a sphlsm/solid
  /// group and are not boundary particles (a clamp does not move).
  SPHLSM_INLINE bool lsm_substepped(int mask, int groupbit, int solidbit, bool boundary)
  {
    return (mask & groupbit) && (mask & solidbit) && !boundary;
  }

  /// One component of one particle: the kick v += c (f_slow + f_fast)/m of a
  /// velocity-Verlet sub-step, with the fluid's (slow) force held over the
  /// fluid step.
  template <class T, class R> SPHLSM_INLINE void lsm_kick(R &&v, T f_slow, T f_fast, T minv, T c)
  {
    v += c * (f_slow + f_fast) * minv;
  }

  /// The drift x += ds v; track 1 adds it to the predictor's displacement dx,
  /// -1 starts dx with it, 0 leaves dx.
  template <class T, class R, class D> SPHLSM_INLINE void lsm_drift(R &&x, D &&dx, T v, T ds, int track)
  {
    x += ds * v;
    if (track) dx = (track > 0 ? T(dx) : T(0)) + ds * v;
  }

  /// The corrector starts again from step n: x^n = x^{n+1/2} - dx, v = v^n.
  template <class T, class R, class S> SPHLSM_INLINE void lsm_restart(R &&x, S &&v, T dx, T v_n)
  {
    x -= dx;
    v = v_n;
  }

  /// Sub-steps for an interval dt with a stable sub-step dt_stable (at least 1).
  template <class T> SPHLSM_INLINE int lsm_substeps(T dt, T dt_stable)
  {
    if (!(dt_stable > T(0)) || dt <= dt_stable) return 1;
    const T n = math::ceil(dt / dt_stable * T(1.0 - 1.0e-12));
    return n > T(1.0e6) ? 1000000 : int(n);
  }

  /// The lowest density of a type (pair_coeff ambient): a liquid whose surroundings are at the
  /// absolute pressure Pa (P = 0 in the Tait gauge) cavitates rather than be pulled below
  /// P = -Pa, so its density stays at or above rho_min = rho0 (1 - Pa/B)^(1/gamma), B = c0^2 rho0/gamma
  /// (Pa < B).  Computed once per type, on the host.
  template <class T> inline T sph_cavitation_density(T rho0, T c0, T gamma, T pa)
  {
    return rho0 * math::pow(T(1) - pa * gamma / (c0 * c0 * rho0), T(1) / gamma);
  }

  /// Tait density at pressure P, the inverse of tait_pressure: rho0 (1 + P/B)^(1/gamma).
  template <class T> SPHLSM_INLINE T tait_density(T p, T rho0, T c0, T gamma)
  {
    return rho0 * math::pow(T(1) + p * gamma / (c0 * c0 * rho0), T(1) / gamma);
  }

  /// A density held at or above its type's floor: rho0 for DualSPHysics' dynamic boundary particles
  /// (no suction), rho_min of sph_cavitation_density for a liquid with an ambient pressure, 0 (none) else.
  template <class T> SPHLSM_INLINE T sph_density_floor(T rho, T floor)
  {
    return rho < floor ? floor : rho;
  }

  /// Symplectic density update of DualSPHysics' corrector:
  /// rho^{n+1} = rho^n (2 - eps)/(2 + eps), eps = -(drho/rho)^{n+1/2} dt.
  template <class T> SPHLSM_INLINE T sph_density_corrector(T rho_n, T drho_half, T rho_half, T dt)
  {
    const T eps = -drho_half / rho_half * dt;
    return rho_n * (T(2) - eps) / (T(2) + eps);
  }

  /// Time-step limits, Eqs. 23-24 (DualSPHysics): force dt_f = sqrt(h/|a|),
  /// acoustic + viscous dt_cv = h/(c_s + max_b |mu_ab|), laminar diffusion
  /// dt_nu = 0.125 h^2/nu0.
  template <class T> SPHLSM_INLINE T sph_dt_force(T h, T acc)
  {
    return acc > T(0) ? math::sqrt(h / acc) : T(1e300);
  }
  template <class T> SPHLSM_INLINE T sph_dt_acoustic(T h, T cs, T visc_rate_max)
  {
    return h / (cs + visc_rate_max);
  }

}    // namespace phys
}    // namespace SPHLSM_NS

#endif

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
#include <type_traits>

/// SPHLSM_AVX_ADD: on CPUs with AVX a half list's row of doubles or floats (not compensated) picks its
/// neighbours in reach (sph_in_reach, four at a time), stages their values (SPHScatter::load4, load8) and adds
/// their shares to their sums (SPHScatter::add) by AVX vector code, four (floats: eight) neighbours at a time;
/// elsewhere (and in GPU code) scalar loops do it, and the SIMD loop reads the neighbours' values from the
/// packed array.
#if defined(__AVX__) && !defined(__CUDA_ARCH__) && !defined(__HIP_DEVICE_COMPILE__) && !defined(__SYCL_DEVICE_ONLY__)
#define SPHLSM_AVX_ADD 1
#include <immintrin.h>
#endif

/// SPHLSM_SIMD(clauses): `#pragma omp simd clauses` before a pair loop on CPUs
/// (the loops are branch-free for it; -fopenmp-simd enables it); nothing in
/// GPU code, where one thread takes one particle.
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__) || defined(__SYCL_DEVICE_ONLY__)
#define SPHLSM_SIMD(clauses)
#else
#define SPHLSM_PRAGMA(x) _Pragma(#x)
#define SPHLSM_SIMD(clauses) SPHLSM_PRAGMA(omp simd clauses)
#endif
/// SPHLSM_ALWAYS_INLINE: on a lambda, inline it whatever its size (one in a SIMD loop must be).
#if defined(__GNUC__) || defined(__clang__)
#define SPHLSM_ALWAYS_INLINE __attribute__((always_inline))
#else
#define SPHLSM_ALWAYS_INLINE
#endif
/// SPHLSM_FORCEINLINE: a function that a SIMD loop calls, inlined whatever its size, as a lambda with
/// SPHLSM_ALWAYS_INLINE is (a call in the loop keeps it scalar).  GCC inlines sph_fluid_pair anyway; Clang 19
/// left it out of line in half rows with the repulsion, and with the cubic kernel and delta-SPH or artificial
/// viscosity and XSPH (doc/benchmarks.md, 2026-12-18).
#ifdef LMP_KOKKOS
#define SPHLSM_FORCEINLINE KOKKOS_FORCEINLINE_FUNCTION
#else
#define SPHLSM_FORCEINLINE inline SPHLSM_ALWAYS_INLINE
#endif
/// SPHLSM_UNROLL: unroll the short loop that follows completely (inside a SIMD loop).
#if defined(__clang__) || defined(__CUDACC__)
#define SPHLSM_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define SPHLSM_UNROLL _Pragma("GCC unroll 16")
#else
#define SPHLSM_UNROLL
#endif

namespace SPHLSM_NS {
namespace phys {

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
      c += (fabs(s) >= fabs(v)) ? (s - t) + v : (v - t) + s;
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
      qg = pow(q, gamma);
    return c0 * c0 * rho0 / gamma * (qg - T(1));
  }

  /// Speed of sound of the Tait fluid at density rho: c0 (rho/rho0)^((gamma-1)/2).
  template <class T> SPHLSM_INLINE T tait_sound_speed(T rho, T rho0, T c0, T gamma)
  {
    const T q = rho / rho0;
    return gamma == T(7) ? c0 * q * q * q : c0 * pow(q, T(0.5) * (gamma - T(1)));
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
  /// into it (17 fluid particles inside after 4 s).
  SPHLSM_INLINE bool sph_diffuses(int role_a, int role_b)
  {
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

  template <class T> inline SPHPairTable<T> sph_pair_table(bool solid_walls)
  {
    SPHPairTable<T> t;
    for (int a = 0; a < SPH_NROLES; a++)
      for (int b = 0; b < SPH_NROLES; b++) {
        t.interacts[SPH_NROLES * a + b] = sph_interacts(a, b) ? T(1) : T(0);
        t.diffuses[SPH_NROLES * a + b] = sph_diffuses(a, b) ? T(1) : T(0);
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

  /// Entry `role` (0 to SPH_NROLES - 1, held as a T) of a row: three compares and selects of values in
  /// registers (vector masks in a SIMD loop, no gather).  With the one division of sph_fluid_pair, measured
  /// on the fluid bench's block (1 rank, 40 steps, pair time): 2.94 s indexed (a gather), 2.69 s so.  (A
  /// select between values loaded from memory, or a shift of a bit mask, stopped GCC 14 from vectorising
  /// the loop: unittest/test_plugin.py::test_pair_loop_vectorised checks for vector gathers.)
  /// V: T, or a vector of T (GCC vector extensions: SPHScatter::load4 and load8 pick for four or eight
  /// neighbours at once; sph_splat broadcasts the row's entries).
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
    int precision;  ///< PREC_DOUBLE, PREC_FLOAT or PREC_KAHAN: the pair loop's arithmetic (sph_fluid_row)
  };

  enum SPHPrecision { PREC_DOUBLE = 0, PREC_FLOAT = 1, PREC_KAHAN = 2 };

  /// The same parameters in another scalar type (the float pair loops).
  template <class U, class T> inline FluidParams<U> fluid_params_as(const FluidParams<T> &p)
  {
    return {p.kernel, p.dim, p.viscosity, p.diffusion, p.xsph, U(p.h), U(p.nu0), U(p.alpha), U(p.delta), U(p.eta2),
            U(p.hinv), U(p.norm), p.repulsion, U(p.rep_d), U(p.rep_r0sq), p.precision};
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
  /// delta-SPH (Molteni & Colagrossi 2009): + 2 delta h cbar (m_b/rho_b) (rho_b - rho_a)
  ///   (r_ba . grad_a W_ab)/(r^2 + eta^2), with r_ba = -del.
  /// Forces are equal and opposite; mass and momentum are conserved.
  /// With REPEL, pairs that `repel` (sph_repels) add the wall repulsion, sph_repulsion.
  /// KERNEL, VISC, DIFF, XSPH and REPEL are compile-time copies of prm.kernel,
  /// prm.viscosity, prm.diffusion, prm.xsph and prm.repulsion: a term a scene
  /// does not use is not in its loop.
  template <class T, int KERNEL, int VISC, int DIFF, int XSPH, int REPEL = 0>
  SPHLSM_FORCEINLINE FluidPairOut<T> sph_fluid_pair(const FluidParams<T> &prm, const FluidParticle<T> &a,
                                                    const FluidParticle<T> &b, T delx, T dely, T delz, T rsq,
                                                    bool diffuse = true, bool repel = false)
  {
    const T r = sqrt(rsq);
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
    if (VISC == VISC_ARTIFICIAL) coef += (vr < T(0) ? T(1) : T(0)) * mm * prm.alpha * (a.cs + b.cs) * mu * inv_rhosum;
    T cdel = coef * k.fac;    // the force is cdel (x_a - x_b)
    if (REPEL) cdel += (repel ? T(1) : T(0)) * sph_repulsion(rsq, prm.rep_d, prm.rep_r0sq, a.mass, b.mass);
    out.fx = cdel * delx;
    out.fy = cdel * dely;
    out.fz = cdel * delz;
    if (VISC == VISC_LAMINAR) {    // 1/((rho_a + rho_b)(r^2 + eta^2)) is inv_both
      const T lam = mm_neg * (rdw * inv_both) * (T(-4) * prm.nu0);
      out.fx += lam * dvx;
      out.fy += lam * dvy;
      out.fz += lam * dvz;
    }
    const T vdw = vr * k.fac;    // v_ab . grad_a W_ab (= v_ba . grad_b W_ba)
    out.drho_a = b.mass * vdw;
    out.drho_b = a.mass * vdw;
    if (DIFF == DIFF_MOLTENI) {
      const T d = prm.delta * prm.h * (a.cs + b.cs) * (b.rho - a.rho) * (-rdw) * inv_r2;
      const T on = diffuse ? T(1) : T(0);
      out.drho_a += on * d * b.mass / b.rho;
      out.drho_b -= on * d * a.mass / a.rho;
    }
    if (XSPH) {
      const T w2 = T(2) * k.w * inv_rhosum;
      out.xw_a = b.mass * w2;
      out.xw_b = a.mass * w2;
    } else
      out.xw_a = out.xw_b = T(0);
    out.visc_rate = fabs(mu);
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
  /// sph_index_t: with 64-bit offsets GCC 14 cannot emulate a float loop's gathers on AVX2 CPUs and leaves
  /// it scalar (AMD Zen 2, the fluid bench's block: float 6.65 s by long, 3.92 s by int); the double loop is
  /// faster by long (4.08 s against 4.48 s).
  constexpr int SPH_NPACK_MAX_ATOMS = 2147483647 / SPH_NPACK;
  template <class T> using sph_index_t = std::conditional_t<std::is_same_v<T, float>, int, long>;
  template <class I> SPHLSM_INLINE I sph_packed_index(I n, int j, int k)
  {
    return k < SPH_NPACK_A ? I(SPH_NPACK_A) * j + k : I(SPH_NPACK_A) * n + I(SPH_NPACK_B) * j + (k - SPH_NPACK_A);
  }

  /// A packed array of atoms (sph_pack, sph_packed_index) as the pair loops read it: pk(j, k), value k of
  /// atom j, by reference (SPHScatter::load4 takes the address of an atom's block).  n: the array's atoms.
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

/// Lanes of the compensated pair loop's SIMD sums: two 64-byte vectors of T on CPUs, 1 on a GPU.
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__) || defined(__SYCL_DEVICE_ONLY__)
#define SPHLSM_LANES(T) 1
#else
#define SPHLSM_LANES(T) int(128 / sizeof(T))
#endif

/// Lanes a pair loop in T runs at once on CPUs: GCC sizes its vectors by the loop's narrowest type
/// (512-bit with AVX-512, see CMakeLists.txt, 256-bit with AVX, else 128-bit; 1 on a GPU).  A loop that
/// reads the packed array has the int neighbour index, so one vector of ints: 8 doubles (two vectors) or
/// 8 floats with AVX2.  A half row with AVX reads its neighbours' values from the stage
/// (SPHScatter::load4, load8) and has no int: one vector, 4 doubles or 8 floats with AVX2 (8 doubles
/// forced by simdlen(8) took 6 % longer, doc/benchmarks.md).  A half list's rows are padded to it.
#define SPHLSM_MIN_SIZE(T) (sizeof(T) < sizeof(int) ? sizeof(T) : sizeof(int))
#ifdef SPHLSM_AVX_ADD
#define SPHLSM_LANE_SIZE(T) (sizeof(T) == sizeof(double) ? sizeof(T) : SPHLSM_MIN_SIZE(T))
#else
#define SPHLSM_LANE_SIZE(T) SPHLSM_MIN_SIZE(T)
#endif
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__) || defined(__SYCL_DEVICE_ONLY__)
#define SPHLSM_VLEN(T) 1
#elif defined(SPHLSM_HW_GATHERS) && defined(__AVX512F__)
#define SPHLSM_VLEN(T) int(64 / SPHLSM_LANE_SIZE(T))
#elif defined(__AVX__)
#define SPHLSM_VLEN(T) int(32 / SPHLSM_LANE_SIZE(T))
#else
#define SPHLSM_VLEN(T) int(16 / SPHLSM_LANE_SIZE(T))
#endif

  /// How far a half list's row of jnum neighbours is read: jnum rounded up to the SIMD width, so
  /// that the SIMD loop has no scalar remainder (measured on AMD Zen 2: the remainder of rows of
  /// about 46 took 10 % of the row's time).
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

#ifdef SPHLSM_AVX_ADD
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
#endif

#ifdef SPHLSM_AVX_ADD
  /// The four neighbours j0-j3 of an in-reach test whose bits are set in mask, moved to the front of a
  /// vector by a byte shuffle (SPH_COMPACT_LUT) and stored at near + m; returns m plus their number.
  inline int sph_compact4(int *near, int m, int j0, int j1, int j2, int j3, int mask)
  {
    const __m128i idx = _mm_set_epi32(j3, j2, j1, j0);
    const __m128i lut = _mm_load_si128(reinterpret_cast<const __m128i *>(SPH_COMPACT_LUT.b[mask]));
    _mm_storeu_si128(reinterpret_cast<__m128i *>(near + m), _mm_shuffle_epi8(idx, lut));
    return m + __builtin_popcount(unsigned(mask));
  }
#endif

  /// The neighbours of i within the support (rsq < cut2, as sph_fluid_row decides) among its jnum
  /// neighbours neigh(jj), written to near; returns how many, m.  A row of the pair loop over
  /// them alone computes what it computes over the whole list (those beyond add zero) without the
  /// list's skin: about a third of its pairs.  near[m] to near[sph_row_end<T>(m) - 1] are set to i
  /// (the padding a half list's row reads and drops): near holds at least jnum + SPHLSM_VLEN(T).
  /// With AVX, four neighbours at a time: their positions by one vector load each (4 doubles or floats:
  /// x, y, z, vx), the four squared distances by a 4 x 4 transpose, the indices of those in reach moved
  /// to the front (sph_compact4).
  template <class Neigh, class Packed, class T>
  SPHLSM_INLINE int sph_in_reach(int i, int jnum, const Neigh neigh, const Packed pk, T cut2, int *near)
  {
    const T xi = pk(i, PK_X), yi = pk(i, PK_X + 1), zi = pk(i, PK_X + 2);
    int m = 0, jj = 0;
#ifdef SPHLSM_AVX_ADD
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
  /// vector stores), then add() adds them one neighbour at a time and returns their sums the row
  /// itself needs (SPHRowShares): so the SIMD loop keeps 4 sums fewer in registers.  With AVX,
  /// add() takes four neighbours at a time (add4): their shares out of the stage's rows by 4 x 4
  /// transposes, into each neighbour's cache line by two vector adds (the viscous rate by a max):
  /// two stores a neighbour instead of eight.  Each neighbour's sums take the same additions in the
  /// same order either way; the row's own force is summed in four partial sums.
  ///
  /// With AVX the stage has SPH_NSTAGE_IN rows more, after the SPH_NSTAGE_OUT rows of the shares: the values
  /// a staged row reads of its neighbours (row SPH_NSTAGE_OUT + k holds packed value k, PK_X to PK_ROLE),
  /// copied there by load4 (doubles; load8 into stage_f, floats) before the SIMD loop, so that the loop reads
  /// them by contiguous vector loads instead of one scalar load per value and lane (GCC's gathers on AVX2).
  constexpr int SPH_NSTAGE_OUT = 14, SPH_NSTAGE_IN = PK_ROLE + 1, SPH_NSTAGE = SPH_NSTAGE_OUT + SPH_NSTAGE_IN;
  constexpr int SPH_NACC = 8;
  /// The stage's row stride (doubles) for rows of up to n values: an odd number of 64-byte lines, so that no
  /// two rows start at the same offset modulo 4 KiB (a load from one row would wait for stores to another
  /// that match it in the address bits below 4 KiB).
  SPHLSM_INLINE long sph_stage_stride(long n) { return ((n + 7) / 8 | 1) * 8; }
  /// The staged x of four or eight neighbours (V, a GCC vector of T: SPHScatter::load4, load8): x where the
  /// neighbour interacts with the row's particle (its role's entry of the row's `interacts`) and is not
  /// padding (its lane's index below the row's jnum), else xfar, beyond the support.
  template <class V, class T>
  SPHLSM_INLINE V sph_staged_x(V x, V role, V lane, const SPHRoleRow<T> interacts, T jnum, T xfar)
  {
    return ((sph_role_pick(interacts, role) > T(0.5)) & (lane < jnum - T(0.5))) ? x : sph_splat<V>(xfar);
  }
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
    template <int XSPH, int VIRIAL, class S, class Neigh>
    SPHLSM_INLINE SPHRowShares add(int jnum, const Neigh neigh) const
    {
      SPHRowShares own = {{0.0, 0.0, 0.0}, 0.0};
      const S *const st = stage_as<S>();
      int jj = 0;
#ifdef SPHLSM_AVX_ADD
      if constexpr (std::is_same_v<S, float>) jj = add8<XSPH>(jnum, neigh, own);
      else jj = add4<XSPH>(jnum, neigh, own);
#endif
      for (; jj < jnum; jj++) {
        double *const a = acc + long(SPH_NACC) * neigh(jj);
        for (int q = 0; q < (XSPH ? 7 : 4); q++) a[q] += double(st[q * stride + jj]);
        for (int d = 0; d < 3; d++) own.f[d] -= double(st[d * stride + jj]);
        const double vr = double(st[13 * stride + jj]);
        a[7] = vr > a[7] ? vr : a[7];
        own.vmax = vr > own.vmax ? vr : own.vmax;
      }
      if (VIRIAL)
        for (jj = 0; jj < jnum; jj++)
          for (int k = 0; k < 6; k++) vhalf[6 * neigh(jj) + k] += 0.5 * double(st[(7 + k) * stride + jj]);
      return own;
    }
#ifdef SPHLSM_AVX_ADD
    /// The packed values (PK_X to PK_ROLE) of neighbours 0 to jend - 1 (jend a multiple of 4) into the
    /// stage's input rows, four neighbours at a time: each neighbour's first block (one cache line, two
    /// vector loads) and its sound speed, mass and role (one), by three 4 x 4 transposes; CS: the sound
    /// speed is read (artificial viscosity, delta-SPH).  A neighbour that does not interact with the row's
    /// particle (its role's entry of `interacts`, the row's particle's row of SPHPairTable::interacts, is 0)
    /// and the padding (jj >= jnum) are staged at x = xfar, beyond the support from the row's particle: the
    /// SIMD loop then takes a pair as in reach when rsq < cut2, with no test of role or padding.  Each
    /// neighbour's line of sums (acc) is prefetched for writing, so that add4's stores to it, after the SIMD
    /// loop, find it in the L1 cache (fluid bench block, Zen 2, paired, pair time: double 0.95 of the
    /// build without, 56 rounds; float 0.96, /kk 1.00: doc/benchmarks.md).  load8 does the same.
    template <bool CS, class Neigh, class Packed>
    SPHLSM_INLINE void load4(int jnum, int jend, const Neigh neigh, const Packed pk,
                             const SPHRoleRow<double> interacts, double xfar) const
    {
      double *const in = stage + SPH_NSTAGE_OUT * stride;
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
    /// add()'s neighbours 0 to 4 floor(jnum/4) - 1, four at a time; returns where it stopped.
    template <int XSPH, class Neigh> SPHLSM_INLINE int add4(int jnum, const Neigh neigh, SPHRowShares &own) const
    {
      const __m256d zero = _mm256_setzero_pd();
      __m256d fx = zero, fy = zero, fz = zero, vm = zero;
      int jj = 0;
      for (; jj + 4 <= jnum; jj += 4) {
        const double *const s = stage + jj;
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
          double *const a = acc + long(SPH_NACC) * neigh(jj + k);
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
    /// load4 for a half row of floats (stage_f), eight neighbours at a time: each neighbour's first block
    /// (8 floats: one vector load) by an 8 x 8 transpose, its sound speed, mass and role (4 floats) by a 4 x 4
    /// transpose in each half of a vector.
    template <bool CS, class Neigh, class Packed>
    SPHLSM_INLINE void load8(int jnum, int jend, const Neigh neigh, const Packed pk, const SPHRoleRow<float> interacts,
                             float xfar) const
    {
      float *const in = stage_f + SPH_NSTAGE_OUT * stride;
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
    /// add4 for a half row of floats (stage_f), eight neighbours at a time: their shares by an 8 x 8
    /// transpose, each neighbour's converted to doubles and added to its cache line by two vector adds.
    template <int XSPH, class Neigh> SPHLSM_INLINE int add8(int jnum, const Neigh neigh, SPHRowShares &own) const
    {
      const __m256 zero = _mm256_setzero_ps();
      __m256d f = _mm256_setzero_pd(), vm = _mm256_setzero_pd();
      int jj = 0;
      for (; jj + 8 <= jnum; jj += 8) {
        const float *const s = stage_f + jj;
        __m256 r[8], c[8];
        for (int q = 0; q < 4; q++) r[q] = _mm256_loadu_ps(s + q * stride);    // force, density rate
        for (int q = 4; q < 7; q++) r[q] = XSPH ? _mm256_loadu_ps(s + q * stride) : zero;    // XSPH sum
        r[7] = _mm256_loadu_ps(s + 13 * stride);    // viscous rate
        sph_transpose8(r, c);
        for (int k = 0; k < 8; k++) {
          double *const a = acc + long(SPH_NACC) * neigh(jj + k);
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
#endif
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

  /// The pair loop of pair sphlsm/fluid, both forms: particle i over its jnum
  /// neighbours j = neigh(jj), pk(j, k) their packed values (sph_pack,
  /// sph_packed_index).  Of a full list (scatter an SPHNoScatter): i's sums
  /// only; of a half list (each pair once, Newton's third law), also what
  /// each pair gives j, added by scatter.add (SPHScatter); a half list's row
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
    constexpr int NQ = 7 + (VIRIAL ? 6 : 0);    // f, drho, xsph, virial
    const int ri = int(pk(i, PK_ROLE));
    const SPHRoleRow<T> interacts = sph_role_row(table.interacts, ri), diffuses = sph_role_row(table.diffuses, ri),
                        repels = sph_role_row(table.repels, ri);
    const FluidParticle<T> a = {pk(i, PK_RHO), pk(i, PK_PRHO2), pk(i, PK_CS), pk(i, PK_MASS),
                                pk(i, PK_V), pk(i, PK_V + 1), pk(i, PK_V + 2)};
    const T xi = pk(i, PK_X), yi = pk(i, PK_X + 1), zi = pk(i, PK_X + 2);
    const T cut2 = T(4) * prm.h * prm.h;
    const int jend = HALF && !COMP ? sph_row_end<T>(jnum) : jnum;

    // a half row (not compensated) with AVX reads its neighbours' values from the stage (SPHScatter::load4,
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
      constexpr bool CS = VISC == VISC_ARTIFICIAL || DIFF != DIFF_NONE;
      if constexpr (std::is_same_v<T, double>)
        scatter.template load4<CS>(jnum, jend, neigh, pk, interacts, xi + T(4) * prm.h);
      else
        scatter.template load8<CS>(jnum, jend, neigh, pk, interacts, xi + T(4) * prm.h);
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
        if (!HALF) {    // a half row's force and viscous rate: from what its neighbours took (scatter.add)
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
      const SPHRowShares own = scatter.template add<XSPH, VIRIAL, S>(jnum, neigh);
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

  template <int V> struct IntC {
    static constexpr int value = V;
  };

  /// One compiled variant of the pair loop: its arithmetic and terms.
  template <class T, bool COMP, int KERNEL, int VISC, int DIFF, int XSPH, int REPEL> struct SPHVariant {
    using real = T;
    static constexpr bool comp = COMP;
    static constexpr int kernel = KERNEL, visc = VISC, diff = DIFF, xsph = XSPH, repel = REPEL;
  };

  /// Calls f(SPHVariant<...>()) for the variant prm selects (precision,
  /// kernel, viscosity, diffusion, XSPH, repulsion): the one switch between
  /// run-time settings and compiled variants.
  template <class T, class F> inline void sph_dispatch(const FluidParams<T> &prm, F &&f)
  {
    auto kernel = [&](auto real, auto comp) {
      auto visc = [&](auto k) {
        auto diff = [&](auto v) {
          auto xsph = [&](auto d) {
            auto repel = [&](auto x) {
              using R = decltype(real);
              constexpr bool C = decltype(comp)::value;
              constexpr int K = decltype(k)::value, V = decltype(v)::value, D = decltype(d)::value;
              constexpr int X = decltype(x)::value;
              if (prm.repulsion) f(SPHVariant<R, C, K, V, D, X, 1>());
              else f(SPHVariant<R, C, K, V, D, X, 0>());
            };
            if (prm.xsph) repel(IntC<1>());
            else repel(IntC<0>());
          };
          if (prm.diffusion == DIFF_MOLTENI) xsph(IntC<DIFF_MOLTENI>());
          else xsph(IntC<DIFF_NONE>());
        };
        if (prm.viscosity == VISC_LAMINAR) diff(IntC<VISC_LAMINAR>());
        else if (prm.viscosity == VISC_ARTIFICIAL) diff(IntC<VISC_ARTIFICIAL>());
        else diff(IntC<VISC_NONE>());
      };
      if (prm.kernel == KERNEL_CUBIC) visc(IntC<KERNEL_CUBIC>());
      else visc(IntC<KERNEL_WENDLAND>());
    };
    if (prm.precision == PREC_FLOAT) kernel(float(0), IntC<0>());
    else if (prm.precision == PREC_KAHAN) kernel(float(0), IntC<1>());
    else kernel(double(0), IntC<0>());
  }

  /// Prescribed rotation of a boundary particle (a rotor): about the axis
  /// through p with unit direction a at angular velocity omega (rad/s, right
  /// hand), from its position r0 at the time origin to time t after it
  /// (Rodrigues: r = c d + s (a x d) + (1 - c)(a . d) a, d = r0 - p,
  /// c = cos(omega t), s = sin(omega t)); velocity omega a x (r - p).
  template <class T> SPHLSM_INLINE void rotate_about(const T p[3], const T a[3], T omega, T t, const T r0[3],
                                                    T r[3], T v[3])
  {
    const T d[3] = {r0[0] - p[0], r0[1] - p[1], r0[2] - p[2]};
    const T c = cos(omega * t), s = sin(omega * t), ad = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
    const T axd[3] = {a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0]};
    T e[3];
    for (int k = 0; k < 3; k++) {
      e[k] = c * d[k] + s * axd[k] + (T(1) - c) * ad * a[k];
      r[k] = p[k] + e[k];
    }
    v[0] = omega * (a[1] * e[2] - a[2] * e[1]);
    v[1] = omega * (a[2] * e[0] - a[0] * e[2]);
    v[2] = omega * (a[0] * e[1] - a[1] * e[0]);
  }

  /// A prescribed motion of boundary particles (fix sphlsm/integrate rotate,
  /// linear, wiggle): a rotation about the axis through p along the unit
  /// vector a at omega, then a translation at vel and an oscillation of
  /// amplitude amp at angular frequency wfreq (2 pi / period; 0: none).
  template <class T> struct Motion {
    T p[3], a[3], omega, vel[3], amp[3], wfreq;
  };

  /// Position r and velocity v, t after the origin, of the particle that
  /// started at r0: r = p + R(omega t)(r0 - p) + vel t + amp sin(wfreq t),
  /// v = omega a x (R(omega t)(r0 - p)) + vel + amp wfreq cos(wfreq t).
  template <class T> SPHLSM_INLINE void prescribed_motion(const Motion<T> &m, T t, const T r0[3], T r[3], T v[3])
  {
    rotate_about(m.p, m.a, m.omega, t, r0, r, v);
    const T s = sin(m.wfreq * t), c = cos(m.wfreq * t);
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
    const T n = ceil(dt / dt_stable * T(1.0 - 1.0e-12));
    return n > T(1.0e6) ? 1000000 : int(n);
  }

  /// The lowest density of a type (pair_coeff ambient): a liquid whose surroundings are at the
  /// absolute pressure Pa (P = 0 in the Tait gauge) cavitates rather than be pulled below
  /// P = -Pa, so its density stays at or above rho_min = rho0 (1 - Pa/B)^(1/gamma), B = c0^2 rho0/gamma
  /// (Pa < B).  Computed once per type, on the host.
  template <class T> inline T sph_cavitation_density(T rho0, T c0, T gamma, T pa)
  {
    return rho0 * pow(T(1) - pa * gamma / (c0 * c0 * rho0), T(1) / gamma);
  }

  /// Tait density at pressure P, the inverse of tait_pressure: rho0 (1 + P/B)^(1/gamma).
  template <class T> SPHLSM_INLINE T tait_density(T p, T rho0, T c0, T gamma)
  {
    return rho0 * pow(T(1) + p * gamma / (c0 * c0 * rho0), T(1) / gamma);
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
      const double q = sqrt(rsq) * hinv;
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
    return acc > T(0) ? sqrt(h / acc) : T(1e300);
  }
  template <class T> SPHLSM_INLINE T sph_dt_acoustic(T h, T cs, T visc_rate_max)
  {
    return h / (cs + visc_rate_max);
  }

}    // namespace phys
}    // namespace SPHLSM_NS

#endif

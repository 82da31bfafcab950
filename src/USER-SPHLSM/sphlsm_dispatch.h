/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The compiled variants of the pair loop (sphlsm_row.h): which run-time
   settings of pair sphlsm/fluid become compile-time template parameters,
   and the one switch from the settings to a variant.
------------------------------------------------------------------------- */

#ifndef LMP_SPHLSM_DISPATCH_H
#define LMP_SPHLSM_DISPATCH_H

#include "sphlsm_physics.h"

namespace SPHLSM_NS {
namespace phys {

  template <int V> struct IntC {
    static constexpr int value = V;
  };

  /// One compiled variant of the pair loop: its arithmetic and terms (VISC, DIFF, XSPH, REPEL: a setting's
  /// value, or SPH_RUNTIME: read at run time).
  template <class T, bool COMP, int KERNEL, int VISC, int DIFF, int XSPH, int REPEL> struct SPHVariant {
    using real = T;
    static constexpr bool comp = COMP;
    static constexpr int kernel = KERNEL, visc = VISC, diff = DIFF, xsph = XSPH, repel = REPEL;
  };

  /// The terms a variant may leave to run time (sph_dispatch's RUNTIME, a sum of these): on a CPU every
  /// term is compiled in or out, since there the run-time form of each costs time in the SIMD loop
  /// (more than twice the pair time: doc/benchmarks.md); a GPU kernel takes them all at run time (SPH_DEVICE_TERMS), one kernel per
  /// precision and smoothing kernel, since there a branch that every thread takes the same way costs next to
  /// nothing, and each kernel less costs minutes of compile time.
  enum SPHTerms { TERMS_VISC = 1, TERMS_DIFF = 2, TERMS_XSPH = 4, TERMS_REPEL = 8 };
#ifdef SPHLSM_HOST_TERMS
  constexpr int SPH_HOST_TERMS = SPHLSM_HOST_TERMS;    // to measure a term's run-time form on a CPU
#else
  constexpr int SPH_HOST_TERMS = 0;
#endif
  constexpr int SPH_DEVICE_TERMS = TERMS_VISC | TERMS_DIFF | TERMS_XSPH | TERMS_REPEL;

  /// Calls f(SPHVariant<...>()) for the variant prm selects (precision,
  /// kernel, viscosity, diffusion, XSPH, repulsion): the one switch between
  /// run-time settings and compiled variants.  The terms in RUNTIME are
  /// not compiled in: the variant reads them from prm (SPH_RUNTIME).
  template <int RUNTIME, class T, class F> inline void sph_dispatch(const FluidParams<T> &prm, F &&f)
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
              if constexpr ((RUNTIME & TERMS_REPEL) != 0) f(SPHVariant<R, C, K, V, D, X, SPH_RUNTIME>());
              else if (prm.repulsion) f(SPHVariant<R, C, K, V, D, X, 1>());
              else f(SPHVariant<R, C, K, V, D, X, 0>());
            };
            if constexpr ((RUNTIME & TERMS_XSPH) != 0) repel(IntC<SPH_RUNTIME>());
            else if (prm.xsph) repel(IntC<1>());
            else repel(IntC<0>());
          };
          if constexpr ((RUNTIME & TERMS_DIFF) != 0) xsph(IntC<SPH_RUNTIME>());
          else if (prm.diffusion == DIFF_MOLTENI) xsph(IntC<DIFF_MOLTENI>());
          else xsph(IntC<DIFF_NONE>());
        };
        if constexpr ((RUNTIME & TERMS_VISC) != 0) diff(IntC<SPH_RUNTIME>());
        else if (prm.viscosity == VISC_LAMINAR) diff(IntC<VISC_LAMINAR>());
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

}    // namespace phys
}    // namespace SPHLSM_NS

#endif

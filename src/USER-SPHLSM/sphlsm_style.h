/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

// What every SPH-LSM style checks alike (host code, not device formulas).

#ifndef LMP_SPHLSM_STYLE_H
#define LMP_SPHLSM_STYLE_H

#include "error.h"
#include "lammps.h"

#include <string>

namespace SPHLSM_NS {

/// The plain form of a style in a run with Kokkos on is an error, not a
/// crash: Kokkos owns the per-atom arrays and topology lists it would use.
inline void require_kokkos_form(LAMMPS_NS::LAMMPS *lmp, int kokkosable, const std::string &style)
{
  if (lmp->kokkos && !kokkosable)
    lmp->error->all(FLERR, "{} is the plain form, but Kokkos is on: use {}/kk ('-sf kk' on the command line, or "
                    "'suffix kk' before it), or run without '-k on'", style, style.substr(style.rfind(' ') + 1));
}

}    // namespace SPHLSM_NS

#endif

/* -*- c++ -*- ----------------------------------------------------------
   SPH-LSM plugin for LAMMPS.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Versioned restart records of the SPH-LSM styles: a magic number and the
   style's format version come first, then each field by itself, so that a
   file of another format is refused with a message naming both formats,
   never misread.  Format 1 is the unversioned layout of the first plugins
   (no magic number): a pair style's raw parameter struct, a fix's list of
   values without a header.
------------------------------------------------------------------------- */

#ifndef LMP_SPHLSM_RESTART_H
#define LMP_SPHLSM_RESTART_H

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <cstdio>
#include <mpi.h>
#include <string>

namespace SPHLSM_NS {

constexpr int RESTART_MAGIC = 0x4D534C53;    // "SLSM" in a little-endian file

/// What to tell the user whose restart file has another format.
inline std::string restart_advice(int found, int want, int oldest = 0)
{
  const std::string reads = oldest > 0 && oldest < want ? fmt::format("formats {} to {}", oldest, want)
                                                        : fmt::format("format {}", want);
  return fmt::format("holds SPH-LSM restart format {}, this plugin reads {}: restart it with the plugin that "
                     "wrote it, or start from the input script (or a data file written by that plugin)",
                     found == 0 ? std::string("1 (unversioned)") : std::to_string(found), reads);
}

/// A binary restart section (pair and bond styles): magic number and version, then the fields (write_field).
inline void write_restart_header(FILE *fp, int version)
{
  const int header[2] = {RESTART_MAGIC, version};
  fwrite(header, sizeof(int), 2, fp);
}

template <class T> inline void write_field(FILE *fp, const T &value)
{
  fwrite(&value, sizeof(T), 1, fp);
}

/// Rank 0 reads the header, every rank checks it: an error for a format other than oldest..version (oldest 0:
/// version alone).  Returns the file's format.
inline int read_restart_header(LAMMPS_NS::LAMMPS *lmp, FILE *fp, int version, const std::string &style,
                               int oldest = 0)
{
  int header[2] = {0, 0};
  if (lmp->comm->me == 0) LAMMPS_NS::utils::sfread(FLERR, header, sizeof(int), 2, fp, nullptr, lmp->error);
  MPI_Bcast(header, 2, MPI_INT, 0, lmp->world);
  const int lowest = oldest > 0 ? oldest : version;
  if (header[0] != RESTART_MAGIC || header[1] < lowest || header[1] > version)
    lmp->error->all(FLERR, "{}: the restart file {}", style,
                    restart_advice(header[0] == RESTART_MAGIC ? header[1] : 0, version, oldest));
  return header[1];
}

/// A field written by write_field: read on rank 0, broadcast.
template <class T> inline void read_field(LAMMPS_NS::LAMMPS *lmp, FILE *fp, T &value)
{
  if (lmp->comm->me == 0) LAMMPS_NS::utils::sfread(FLERR, &value, sizeof(T), 1, fp, nullptr, lmp->error);
  MPI_Bcast(&value, sizeof(T), MPI_BYTE, 0, lmp->world);
}

/// A fix's global restart list of doubles begins with the magic number and the version (check_restart_list).
inline void restart_list_header(double *list, int version)
{
  list[0] = RESTART_MAGIC;
  list[1] = version;
}

/// The list of Fix::restart(buf), at least two values long in every format: an error for another format.
inline void check_restart_list(LAMMPS_NS::Error *error, const double *list, int version, const std::string &style)
{
  const int found = list[0] == RESTART_MAGIC ? static_cast<int>(list[1]) : 0;
  if (found != version) error->all(FLERR, "{}: the restart file {}", style, restart_advice(found, version));
}

}    // namespace SPHLSM_NS

#endif

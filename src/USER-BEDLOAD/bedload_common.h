/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: what every style of the package does alike when it is created:
   cite the model paper and require grains with radius and mass.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_COMMON_H
#define BEDLOAD_COMMON_H

#include "atom.h"
#include "citeme.h"
#include "error.h"
#include "lammps.h"

#include <mpi.h>

#include <algorithm>
#include <initializer_list>
#include <new>
#include <vector>

namespace BEDLOAD {

// a sub-model's citation (nullptr: none), once per LAMMPS instance (citeme keeps each text once)
inline void cite_once(LAMMPS_NS::LAMMPS *lmp, const char *citation)
{
  if (citation && lmp->citeme) lmp->citeme->add(citation);
}

inline void cite_model(LAMMPS_NS::LAMMPS *lmp)
{
  static const char cite[] =
      "BEDLOAD package (Gotoh, Tsujimoto & Nakagawa model):\n\n"
      "@Article{Gotoh94,\n"
      " author = {H. Gotoh and T. Tsujimoto and H. Nakagawa},\n"
      " title = {Role of inter-particle collision in bed-load transport},\n"
      " journal = {Proc. JSCE (J. Hydraulic, Coastal and Environmental Eng.)},\n"
      " year = 1994\n"
      "}\n\n";
  if (lmp->citeme) lmp->citeme->add(cite);
}

// Grains are spheres with per-atom radius and mass (atom_style sphere).
inline void require_sphere_grains(LAMMPS_NS::LAMMPS *lmp, const char *command)
{
  if (!lmp->atom->radius_flag || !lmp->atom->rmass_flag)
    lmp->error->all(FLERR,
                    "{} requires per-atom radius and mass (atom_style sphere), atom_style {} "
                    "has none",
                    command, lmp->atom->atom_style);
}

// Runs `allocate` (which may throw std::bad_alloc) on every rank; whether it worked on all
// (collective: a style that runs out of memory on one rank stops on all with an error).
template <class Allocate> bool allocated_everywhere(MPI_Comm world, Allocate allocate)
{
  int allocated = 1;
  try {
    allocate();
  } catch (std::bad_alloc &) {
    allocated = 0;
  }
  int everywhere = 0;
  MPI_Allreduce(&allocated, &everywhere, 1, MPI_INT, MPI_MIN, world);
  return everywhere != 0;
}

// Event rows (width doubles each) of every rank, gathered on rank 0 and sorted there by
// the given columns, so an event file does not depend on the number of ranks. Empties
// `rows`; returns the sorted rows on rank 0, nothing on the others.
inline std::vector<double> gather_sorted_rows(MPI_Comm world, std::vector<double> &rows, int width,
                                              std::initializer_list<int> keys)
{
  int me = 0, nprocs = 1;
  MPI_Comm_rank(world, &me);
  MPI_Comm_size(world, &nprocs);
  const int nvalues = static_cast<int>(rows.size());
  std::vector<int> sizes(nprocs), displs(nprocs);
  MPI_Gather(&nvalues, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (me == 0) {
    int total = 0;
    for (int p = 0; p < nprocs; p++) {
      displs[p] = total;
      total += sizes[p];
    }
    all.resize(total);
  }
  MPI_Gatherv(rows.data(), nvalues, MPI_DOUBLE, all.data(), sizes.data(), displs.data(), MPI_DOUBLE,
              0, world);
  rows.clear();
  if (me != 0) return {};
  const size_t count = all.size() / width;
  std::vector<size_t> order(count);
  for (size_t r = 0; r < count; r++) order[r] = r;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    for (int k : keys)
      if (all[a * width + k] != all[b * width + k]) return all[a * width + k] < all[b * width + k];
    return false;
  });
  std::vector<double> sorted;
  sorted.reserve(all.size());
  for (size_t r : order) sorted.insert(sorted.end(), &all[r * width], &all[r * width] + width);
  return sorted;
}

}    // namespace BEDLOAD

#endif

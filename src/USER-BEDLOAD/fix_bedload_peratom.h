/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.

   Base of the BEDLOAD fixes that keep per-atom values: a per-atom array
   of a fixed number of columns that grows with the atoms, moves with them
   between processors and is written to and read from restart files. It is
   the per-atom output of the fix (a vector when it has one column).
   Not a style of its own.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_BEDLOAD_PERATOM_H
#define LMP_FIX_BEDLOAD_PERATOM_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBedloadPerAtom : public Fix {
 public:
  FixBedloadPerAtom(class LAMMPS *, int, char **, int columns);
  ~FixBedloadPerAtom() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

 protected:
  double **peratom;    // nmax x ncolumns
  int ncolumns;
  int nmax_peratom;

  double peratom_memory() const;
};

}    // namespace LAMMPS_NS

#endif

/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   BEDLOAD/CONTACT_MEMORY: an internal fix that pair bedload/restitution
   creates for the walton law (not for input scripts): each grain's resting
   contacts of the last step, by partner, with their impulses, the contact
   solve's warm start. It moves with the grains between processors and is
   written to restart files (FixBedloadPerAtom), so a warm start survives
   neighbor list rebuilds, new runs and restarts, on any number of ranks.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(BEDLOAD/CONTACT_MEMORY,FixBedloadContactMemory);
// clang-format on
#else

#ifndef LMP_FIX_BEDLOAD_CONTACT_MEMORY_H
#define LMP_FIX_BEDLOAD_CONTACT_MEMORY_H

#include "fix_bedload_peratom.h"

namespace LAMMPS_NS {

class FixBedloadContactMemory : public FixBedloadPerAtom {
 public:
  // a row: the number of contacts kept, then per contact the partner (its atom ID, or
  // -1 - the bed grain's index for the bed) and the impulse (P_n, then P_t x y z)
  static constexpr int kSlots = 16;    // more than any sphere's touching neighbours (12)
  static constexpr int kSlotSize = 5;
  static constexpr int kColumns = 1 + kSlots * kSlotSize;

  FixBedloadContactMemory(class LAMMPS *, int, char **);
  int setmask() override { return 0; }
  void set_arrays(int) override;
  double memory_usage() override { return peratom_memory(); }

  double *row(int i) { return peratom[i]; }
  // the impulse grain i kept for `partner`, nullptr if none (4 values)
  const double *find(int i, double partner) const;
  void clear(int i) { peratom[i][0] = 0.0; }
  // adds a contact of grain i; false when its row is full
  bool add(int i, double partner, double impulse_n, const double *impulse_t);
};

}    // namespace LAMMPS_NS

#endif
#endif

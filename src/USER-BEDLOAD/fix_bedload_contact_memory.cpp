/* ----------------------------------------------------------------------
   BEDLOAD: the walton law's warm starts, per grain (internal fix)
------------------------------------------------------------------------- */

#include "fix_bedload_contact_memory.h"

#include "atom.h"
#include "error.h"

#include <cstddef>

using namespace LAMMPS_NS;

FixBedloadContactMemory::FixBedloadContactMemory(LAMMPS *lmp, int narg, char **arg) :
    FixBedloadPerAtom(lmp, narg, arg, kColumns)
{
  if (narg != 3)
    error->all(FLERR,
               "fix BEDLOAD/CONTACT_MEMORY is internal to pair bedload/restitution and "
               "takes no arguments");
  create_attribute = 1;
  // grains created later start with an empty row (set_arrays); these start empty too,
  // unless a restart file gives theirs
  for (int i = 0; i < atom->nlocal; i++) clear(i);
}

void FixBedloadContactMemory::set_arrays(int i)
{
  clear(i);
}

const double *FixBedloadContactMemory::find(int i, double partner) const
{
  const double *r = peratom[i];
  const int count = static_cast<int>(r[0]);
  for (int k = 0; k < count; k++) {
    const double *slot = r + 1 + static_cast<std::ptrdiff_t>(kSlotSize) * k;
    if (slot[0] == partner) return slot + 1;
  }
  return nullptr;
}

bool FixBedloadContactMemory::add(int i, double partner, double impulse_n, const double *impulse_t)
{
  double *r = peratom[i];
  const int count = static_cast<int>(r[0]);
  if (count >= kSlots) return false;
  double *slot = r + 1 + static_cast<std::ptrdiff_t>(kSlotSize) * count;
  slot[0] = partner;
  slot[1] = impulse_n;
  for (int d = 0; d < 3; d++) slot[2 + d] = impulse_t[d];
  r[0] = count + 1;
  return true;
}

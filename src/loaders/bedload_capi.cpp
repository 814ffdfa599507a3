/* ----------------------------------------------------------------------
   BEDLOAD: C interface of libbedload.so, for the Python module (ctypes)
------------------------------------------------------------------------- */

#include "bedload_register.h"

#include "lammps.h"

extern "C" {

// Registers all BEDLOAD styles in the LAMMPS instance behind handle, the pointer
// that lammps.lammps().lmp holds. Returns the number of styles registered.
int bedload_register(void *handle)
{
  if (!handle) return -1;
  BEDLOAD::register_styles(static_cast<LAMMPS_NS::LAMMPS *>(handle));
  return BEDLOAD::style_count();
}

int bedload_style_count()
{
  return BEDLOAD::style_count();
}

int bedload_lammps_version()
{
  return BEDLOAD_LAMMPS_VERSION;
}
}

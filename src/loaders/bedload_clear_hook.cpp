/* ----------------------------------------------------------------------
   BEDLOAD: keep the styles registered across the `clear` command.

   `clear` destroys Modify and Force and builds them anew, with style maps
   that hold only the styles compiled into liblammps. Debian's liblammps
   calls Input::clear() through its PLT, so a definition in a library loaded
   before liblammps (libbedload.so: lmp_bedload links it first, and the Python
   module loads it before `lammps`) takes its place. It does what LAMMPS's own
   Input::clear() does (input.cpp of 29Sep2021) and then registers the BEDLOAD
   styles again.
------------------------------------------------------------------------- */

#include "bedload_compat.h"
#include "bedload_register.h"

#include "error.h"
#include "input.h"
#include "lammps.h"

#if BEDLOAD_LAMMPS_VERSION != 20210929
#error "bedload_clear_hook.cpp replaces Input::clear() of LAMMPS 29Sep2021 only"
#endif

namespace {
int clear_count = 0;
}

namespace LAMMPS_NS {

void Input::clear()
{
  if (narg > 0) error->all(FLERR, "Illegal clear command");
  lmp->destroy();
  lmp->create();
  lmp->post_create();
  BEDLOAD::register_styles(lmp);
  ++clear_count;
}

}    // namespace LAMMPS_NS

// How often the hook ran in this process: lets tests tell that it is active.
extern "C" int bedload_clear_hook_count()
{
  return clear_count;
}

/* ----------------------------------------------------------------------
   BEDLOAD: style registration for lmp_bedload and the Python module
------------------------------------------------------------------------- */

#include "bedload_register.h"

#include "bedload_style_headers.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"

using namespace LAMMPS_NS;

namespace {
template <class T> Fix *fix_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}

template <class T> Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}
}    // namespace

#define BEDLOAD_FIX(name, Class, info) +1
#define BEDLOAD_PAIR(name, Class, info) +1
static constexpr int kStyleCount = 0
#include "bedload_style_list.h"
    ;
#undef BEDLOAD_FIX
#undef BEDLOAD_PAIR

namespace BEDLOAD {

void register_styles(LAMMPS *lmp)
{
#define BEDLOAD_FIX(name, Class, info) (*lmp->modify->fix_map)[name] = &fix_creator<Class>;
#define BEDLOAD_INTERNAL_FIX(name, Class, info) BEDLOAD_FIX(name, Class, info)
#define BEDLOAD_PAIR(name, Class, info) (*lmp->force->pair_map)[name] = &pair_creator<Class>;
#include "bedload_style_list.h"
#undef BEDLOAD_FIX
#undef BEDLOAD_INTERNAL_FIX
#undef BEDLOAD_PAIR
}

int style_count()
{
  return kStyleCount;
}

}    // namespace BEDLOAD

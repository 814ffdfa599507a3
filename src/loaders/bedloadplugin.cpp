/* ----------------------------------------------------------------------
   BEDLOAD: plugin entry point, for a LAMMPS built with the PLUGIN package:
     plugin load bedloadplugin.so
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "version.h"

#include "bedload_style_headers.h"
#include "lammps.h"

using namespace LAMMPS_NS;

namespace {
template <class T> void *fix_creator(void *lmp, int narg, char **arg)
{
  return new T(static_cast<LAMMPS *>(lmp), narg, arg);
}

template <class T> void *pair_creator(void *lmp)
{
  return new T(static_cast<LAMMPS *>(lmp));
}
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "BEDLOAD developers";
  plugin.handle = handle;

#define BEDLOAD_FIX(style_name, Class, description) \
  plugin.style = "fix";                             \
  plugin.name = style_name;                         \
  plugin.info = description;                        \
  plugin.creator.v2 = &fix_creator<Class>;          \
  (*register_plugin)(&plugin, lmp);
#define BEDLOAD_INTERNAL_FIX(style_name, Class, description) \
  BEDLOAD_FIX(style_name, Class, description)
#define BEDLOAD_PAIR(style_name, Class, description) \
  plugin.style = "pair";                             \
  plugin.name = style_name;                          \
  plugin.info = description;                         \
  plugin.creator.v1 = &pair_creator<Class>;          \
  (*register_plugin)(&plugin, lmp);
#include "bedload_style_list.h"
#undef BEDLOAD_FIX
#undef BEDLOAD_INTERNAL_FIX
#undef BEDLOAD_PAIR
}

/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.

   One place for the LAMMPS API differences between the 29Sep2021 stable
   release (Debian 12) and current releases (4Feb2025 in Debian 13), so the
   same style sources build against both.

   BEDLOAD_LAMMPS_VERSION is the LAMMPS version as yyyymmdd. The BEDLOAD
   CMake build passes it from the version.h of the LAMMPS it builds against.
   An in-tree build (sources copied into a LAMMPS src/ folder) that does not
   define it is taken as 29Sep2021 when the tree has no label_map.h (type
   labels arrived in 2022), and as a current release otherwise.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_COMPAT_H
#define BEDLOAD_COMPAT_H

#ifndef BEDLOAD_LAMMPS_VERSION
#if defined(__has_include)
#if __has_include("label_map.h")
#define BEDLOAD_LAMMPS_VERSION 20250204
#else
#define BEDLOAD_LAMMPS_VERSION 20210929
#endif
#else
#define BEDLOAD_LAMMPS_VERSION 20210929
#endif
#endif

// Releases from the June 2022 stable release on have Modify::get_fix_by_id(),
// Neighbor::add_request() and Comm::forward_comm(Pair *) in place of find_fix(),
// request() and forward_comm_pair(). Development snapshots between 29Sep2021 and
// then are not supported.
#define BEDLOAD_LAMMPS_NEW_API (BEDLOAD_LAMMPS_VERSION >= 20220623)

#include "modify.h"

#include <string>

namespace BEDLOAD {

// The fix with this ID, or nullptr.
inline LAMMPS_NS::Fix *find_fix_by_id(LAMMPS_NS::Modify *modify, const std::string &id)
{
#if BEDLOAD_LAMMPS_NEW_API
  return modify->get_fix_by_id(id);
#else
  const int index = modify->find_fix(id);
  return index < 0 ? nullptr : modify->fix[index];
#endif
}

}    // namespace BEDLOAD

#endif

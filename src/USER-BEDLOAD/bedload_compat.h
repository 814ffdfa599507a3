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

#include "comm.h"
#include "modify.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"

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

// A half neighbor list with newton off: a pair of two owned atoms appears once (in the
// list of the one with the lower index), a pair of an owned and a ghost atom in the owned
// atom's list, on both ranks that hold it; instance is the pair's instance_me (used by
// the old API only).
inline void request_half_newtoff_neighbor_list(LAMMPS_NS::Neighbor *neighbor, LAMMPS_NS::Pair *pair,
                                               int instance)
{
#if BEDLOAD_LAMMPS_NEW_API
  (void) instance;
  neighbor->add_request(pair, LAMMPS_NS::NeighConst::REQ_NEWTON_OFF);
#else
  const int request = neighbor->request(pair, instance);
  neighbor->requests[request]->half = 1;
  neighbor->requests[request]->full = 0;
  neighbor->requests[request]->newton = 2;
#endif
}

// Forward communication of a pair style's per-atom data to the ghost atoms.
inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if BEDLOAD_LAMMPS_NEW_API
  comm->forward_comm(pair);
#else
  comm->forward_comm_pair(pair);
#endif
}

}    // namespace BEDLOAD

#endif

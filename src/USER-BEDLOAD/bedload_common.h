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

namespace BEDLOAD {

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

}    // namespace BEDLOAD

#endif

/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: register every style in a LAMMPS instance linked to a shared
   liblammps without the PLUGIN package (lmp_bedload, Python).
------------------------------------------------------------------------- */

#ifndef BEDLOAD_REGISTER_H
#define BEDLOAD_REGISTER_H

namespace LAMMPS_NS {
class LAMMPS;
}

namespace BEDLOAD {

// Inserts the creators of all BEDLOAD styles into the style maps of lmp.
// Safe to call again (after `clear` rebuilt the maps, or twice).
void register_styles(LAMMPS_NS::LAMMPS *lmp);

// Number of styles register_styles() adds.
int style_count();

}    // namespace BEDLOAD

#endif

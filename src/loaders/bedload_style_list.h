/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the one list of the package's styles. Every way of loading the
   package (lmp_bedload, the Python module, the plugin) expands this list
   with its own BEDLOAD_FIX; an in-tree build finds the same styles through
   the FixStyle lines in their headers. Include bedload_style_headers.h first.

   BEDLOAD_FIX(name, Class, "one-line description")
   BEDLOAD_PAIR(name, Class, "one-line description")
   BEDLOAD_INTERNAL_FIX(name, Class, "one-line description"): a fix the styles create
   for themselves, not for input scripts (no doc page, not in the help); registered
   where the includer defines the macro
------------------------------------------------------------------------- */

BEDLOAD_FIX("bedload/drag", FixBedloadDrag,
            "fluid drag, added mass, submerged weight and mean flow (doc/model.md, Eq. 1)")
BEDLOAD_FIX("bedload/wall", FixBedloadWall,
            "rough bed of fixed grains with the rebound matrix of Eq. 3, rest/rolling, hop "
            "statistics (doc/model.md, section 2)")
BEDLOAD_FIX("bedload/collisions", FixBedloadCollisions,
            "grain-grain collision statistics: per-atom counts, collision height PDF, events")
BEDLOAD_FIX("bedload/converge", FixBedloadConverge,
            "block-by-block convergence of binned running statistics, optional stop")
BEDLOAD_PAIR("bedload/restitution", PairBedloadRestitution,
             "hard-sphere grain-grain collisions with restitution e_p, f_p (doc/model.md Eqs. 4-6)")

#ifdef BEDLOAD_INTERNAL_FIX
BEDLOAD_INTERNAL_FIX("BEDLOAD/CONTACT_MEMORY", FixBedloadContactMemory,
                     "internal: the walton law's warm starts, per grain")
#endif

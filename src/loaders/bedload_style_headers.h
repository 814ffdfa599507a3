/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the headers of the styles named in bedload_style_list.h
------------------------------------------------------------------------- */

#ifndef BEDLOAD_STYLE_HEADERS_H
#define BEDLOAD_STYLE_HEADERS_H

#include "fix_bedload_collisions.h"
#include "fix_bedload_contact_memory.h"
#include "fix_bedload_converge.h"
#include "fix_bedload_drag.h"
#include "fix_bedload_wall.h"
#include "pair_bedload_restitution.h"

#endif

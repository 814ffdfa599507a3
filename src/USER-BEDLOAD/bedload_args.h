/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: reading and checking the numbers every style is given, the same
   way in every style: a number must be finite and within its range, an
   integer must fit, and the message names the style, the keyword, the value
   and what is valid. Values that reach a style through a variable are
   checked where they are evaluated (check_finite). C++11, as the in-tree
   build of LAMMPS 29Sep2021 compiles the styles.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_ARGS_H
#define BEDLOAD_ARGS_H

#include "error.h"
#include "lammps.h"

#include "bedload_range.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace BEDLOAD {

// The number `text` given to `keyword` of `style` (e.g. "fix bedload/drag", "fluid rho"):
// the whole text a number, finite, within `range`; else an error naming all of them.
inline double number_arg(LAMMPS_NS::LAMMPS *lmp, const char *style, const std::string &keyword,
                         const char *text, const Range &range)
{
  double value = 0.0;
  if (!parse_number(text, range, value))
    lmp->error->all(FLERR, "{}: {} must be {}, got '{}'", style, keyword, range.text(), text);
  return value;
}

// An integer from lo to hi (inclusive) given to `keyword`: no fraction, no overflow.
inline long long integer_arg(LAMMPS_NS::LAMMPS *lmp, const char *style, const std::string &keyword,
                             const char *text, long long lo, long long hi)
{
  char *end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || value < lo || value > hi)
    lmp->error->all(FLERR, "{}: {} must be an integer from {} to {}, got '{}'", style, keyword, lo,
                    hi, text);
  return value;
}

// A value computed from the input (a variable, a product of settings) that must be finite
// and in range: `collective` when every rank evaluates it alike (error->all), else only
// the rank that found it stops (error->one).
inline double check_value(LAMMPS_NS::LAMMPS *lmp, const char *style, const std::string &what,
                          double value, const Range &range, bool collective = true)
{
  if (!std::isfinite(value) || !range.holds(value)) {
    if (collective)
      lmp->error->all(FLERR, "{}: {} must be {}, got {}", style, what, range.text(), value);
    else
      lmp->error->one(FLERR, "{}: {} must be {}, got {}", style, what, range.text(), value);
  }
  return value;
}

// Upper bound of a table a keyword sizes (histogram bins, ...): enough for any use, and
// small enough to allocate without running out of memory (1e7 doubles = 80 MB per column).
constexpr long long kMaxBins = 10000000;

}    // namespace BEDLOAD

#endif

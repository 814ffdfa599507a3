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

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace BEDLOAD {

// A range of valid values: [lo, hi], either end open or unbounded (+-infinity).
struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  std::string text() const;
  bool holds(double value) const
  {
    return (lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi);
  }
};

constexpr double kUnbounded = std::numeric_limits<double>::infinity();

inline Range positive()
{
  return {0.0, kUnbounded, true, true};
}
inline Range non_negative()
{
  return {0.0, kUnbounded, false, true};
}
inline Range any_finite()
{
  return {-kUnbounded, kUnbounded, true, true};
}
inline Range between(double lo, double hi)
{
  return {lo, hi, false, false};
}
inline Range above(double lo)
{
  return {lo, kUnbounded, true, true};
}
inline Range at_least(double lo)
{
  return {lo, kUnbounded, false, true};
}
inline Range up_to(double lo, double hi)
{
  return {lo, hi, true, false};
}    // (lo, hi]

inline std::string Range::text() const
{
  const bool lo_free = std::isinf(lo), hi_free = std::isinf(hi);
  auto number = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return std::string(buffer);
  };
  if (lo_free && hi_free) return "a finite number";
  if (hi_free) return std::string("a finite number ") + (lo_open ? "> " : ">= ") + number(lo);
  if (lo_free) return std::string("a number ") + (hi_open ? "< " : "<= ") + number(hi);
  if (!lo_open && !hi_open) return "a number from " + number(lo) + " to " + number(hi);
  return std::string("a number ") + (lo_open ? "> " : ">= ") + number(lo) + " and " +
      (hi_open ? "< " : "<= ") + number(hi);
}

// The number `text` given to `keyword` of `style` (e.g. "fix bedload/drag", "fluid rho"):
// the whole text a number, finite, within `range`; else an error naming all of them.
inline double number_arg(LAMMPS_NS::LAMMPS *lmp, const char *style, const std::string &keyword,
                         const char *text, const Range &range)
{
  char *end = nullptr;
  errno = 0;
  const double value = std::strtod(text, &end);
  const bool parsed = end != text && *end == '\0';
  if (!parsed || !std::isfinite(value) || errno == ERANGE || !range.holds(value))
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

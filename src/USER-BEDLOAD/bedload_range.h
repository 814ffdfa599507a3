/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: ranges of valid values, for the keywords of every style and the
   coefficients of every sub-model (bedload_submodel.h). No LAMMPS headers,
   so the C++ unit tests check the same ranges the styles enforce. C++11.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_RANGE_H
#define BEDLOAD_RANGE_H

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

// The whole of `text` a finite number within `range` (the test of number_arg in
// bedload_args.h, for callers that report the problem themselves).
inline bool parse_number(const char *text, const Range &range, double &value)
{
  char *end = nullptr;
  errno = 0;
  value = std::strtod(text, &end);
  return end != text && *end == '\0' && errno != ERANGE && std::isfinite(value) &&
      range.holds(value);
}

}    // namespace BEDLOAD

#endif

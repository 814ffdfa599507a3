/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.

   Text rows for the event files of fix bedload/wall and fix bedload/collisions.
   No LAMMPS headers, so the C++ tests check it against printf.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_TEXT_H
#define BEDLOAD_TEXT_H

#include <cstdio>
#include <string>

// std::to_chars for doubles is C++17 (libstdc++ 11 on); LAMMPS 29Sep2021 builds its
// in-tree styles as C++11, where the rows are written with snprintf (same text, slower)
#if __cplusplus >= 201703L
#include <charconv>
#endif
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
#define BEDLOAD_HAVE_TO_CHARS 1
#else
#define BEDLOAD_HAVE_TO_CHARS 0
#endif

namespace BEDLOAD {

// Rows of text for the event files, written in one block. std::to_chars writes exactly
// what printf's %.{precision}g writes (C locale), so the files are the same to the byte,
// at a fraction of the cost of fmt::print with a format parsed at run time (measured:
// about 20000 instructions per wall event line with fmt::print, which in the bench scene
// of doc/performance.md, one contact per 120 particle-steps, added 23% to a step).
class TextRows {
 public:
  TextRows &field(const char *text)
  {
    separate();
    buffer += text;
    return *this;
  }
  TextRows &field(long long value)
  {
    separate();
    char digits[24];
#if BEDLOAD_HAVE_TO_CHARS
    const auto result = std::to_chars(digits, digits + sizeof(digits), value);
    buffer.append(digits, result.ptr);
#else
    const int length = std::snprintf(digits, sizeof(digits), "%lld", value);
    buffer.append(digits, static_cast<size_t>(length));
#endif
    return *this;
  }
  TextRows &field(double value, int precision)
  {
    separate();
    char digits[48];
#if BEDLOAD_HAVE_TO_CHARS
    const auto result = std::to_chars(digits, digits + sizeof(digits), value,
                                      std::chars_format::general, precision);
    buffer.append(digits, result.ptr);
#else
    const int length = std::snprintf(digits, sizeof(digits), "%.*g", precision, value);
    buffer.append(digits, static_cast<size_t>(length));
#endif
    return *this;
  }
  void end_row()
  {
    buffer += '\n';
    row_started = false;
  }
  // writes what was built and starts again
  void write(FILE *fp)
  {
    if (!buffer.empty()) fwrite(buffer.data(), 1, buffer.size(), fp);
    buffer.clear();
  }
  const std::string &str() const
  {
    return buffer;
  }

 private:
  void separate()
  {
    if (row_started) buffer += ' ';
    row_started = true;
  }
  std::string buffer;
  bool row_started = false;
};

}    // namespace BEDLOAD

#endif

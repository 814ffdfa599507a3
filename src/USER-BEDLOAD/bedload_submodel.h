/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: sub-models, the way LAMMPS's GRANULAR package has them. A style's
   physics that comes in variants (the flow profile and the drag law of fix
   bedload/drag, the bed geometry of fix bedload/wall) is a set of sub-models
   chosen by keyword. Each sub-model is one struct:

     struct FlowLog {
       static SubModelInfo info();     // keyword, coefficients (name, range), usage
       static std::string check(const CoeffValues &, const ModelContext &);
                                       // combinations of coefficients: the problem, "" if none,
                                       // worded to follow "keyword '<keyword>' " in a message
       static FlowLog make(const CoeffValues &);    // from checked coefficients
       ... inline kernel(s) the style's templated loops call ...
     };

   listed once in bedload_submodel_list.h. The style reads the coefficients
   with read_coeffs() (one validation point, one message format), picks the
   sub-model by its keyword, and selects the loop compiled for it once per
   run. No LAMMPS headers, so the unit tests check the same tables and
   kernels. C++11, as the in-tree build of LAMMPS 29Sep2021 compiles it.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_SUBMODEL_H
#define BEDLOAD_SUBMODEL_H

#include "bedload_range.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace BEDLOAD {

constexpr int kMaxCoeffs = 8;    // coefficients of one sub-model at most

// One coefficient: its name in messages ("roughness ks") and its valid numbers; with
// `integer`, whole numbers written as such (digits, an optional sign); with `variable`, a
// reference to a LAMMPS variable (v_NAME) or NULL instead of a number.
struct Coeff {
  const char *name;
  Range range;
  bool variable;
  bool integer;
};

inline Coeff number_coeff(const char *name, const Range &range)
{
  return {name, range, false, false};
}

inline Coeff integer_coeff(const char *name, double lo, double hi)
{
  return {name, between(lo, hi), false, true};
}

inline Coeff variable_coeff(const char *name)
{
  return {name, any_finite(), true, false};
}

// An integer written as one (an optional sign and digits), whatever its size.
inline bool looks_like_integer(const char *text)
{
  if (*text == '+' || *text == '-') text++;
  if (!*text) return false;
  for (; *text; text++)
    if (*text < '0' || *text > '9') return false;
  return true;
}

// The coefficients given to a sub-model, in the order of its table.
struct CoeffValues {
  double number[kMaxCoeffs] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::string variable[kMaxCoeffs];    // variable names without v_; empty: NULL
};

// What a sub-model is, for the style that selects it.
struct SubModelInfo {
  const char *name;       // the keyword that selects it ("log")
  int num_coeffs;         // values after the keyword
  const Coeff *coeffs;    // num_coeffs entries
  const char *usage;      // the values, for messages ("ustar kappa ks datum")
};

// What a sub-model's check may depend on besides its coefficients.
struct ModelContext {
  int dimension = 3;
};

// Reads the coefficients of `model`, given to `keyword` (as messages name it: "flow log"),
// from words[0 .. available): every number finite and within its range, every variable
// v_NAME or NULL. Returns the problem (for "style: <problem>"), empty when there is none.
inline std::string read_coeffs(const std::string &keyword, const SubModelInfo &model,
                               const char *const *words, int available, CoeffValues &values)
{
  if (available < model.num_coeffs)
    return "keyword '" + keyword + "' needs " + std::to_string(model.num_coeffs) +
        " value(s): " + model.usage;
  for (int k = 0; k < model.num_coeffs; k++) {
    const Coeff &coeff = model.coeffs[k];
    const char *word = words[k];
    if (coeff.variable) {
      if (std::strcmp(word, "NULL") == 0)
        values.variable[k].clear();
      else if (std::strncmp(word, "v_", 2) == 0 && word[2] != '\0')
        values.variable[k] = word + 2;
      else
        return "keyword '" + keyword + "' needs v_name or NULL for each component, got " + word;
    } else if (coeff.integer && !looks_like_integer(word)) {
      return "keyword '" + keyword + "' " + coeff.name + " must be an integer, got '" + word + "'";
    } else if (!parse_number(word, coeff.range, values.number[k])) {
      return "keyword '" + keyword + "' " + coeff.name + " must be " + coeff.range.text() +
          ", got '" + word + "'";
    }
  }
  return std::string();
}

// The index of the sub-model called `name` among `count` (-1: none).
inline int find_model(const SubModelInfo *models, int count, const char *name)
{
  for (int k = 0; k < count; k++)
    if (std::strcmp(models[k].name, name) == 0) return k;
  return -1;
}

// "a, b or c": the keywords of `count` sub-models, for messages.
inline std::string model_names(const SubModelInfo *models, int count)
{
  std::string text;
  for (int k = 0; k < count; k++) {
    if (k > 0) text += (k == count - 1) ? " or " : ", ";
    text += models[k].name;
  }
  return text;
}

// `value` in a message, as LAMMPS's fmt writes a double: the fewest digits that read back
// as the same number, fixed-point from 1e-4 to 1e16 ("20", "0.1", "-0.25"), else with an
// exponent ("1e+200"), and "inf", "nan".
inline std::string number_text(double value)
{
  char buffer[64];
  if (!std::isfinite(value)) {
    std::snprintf(buffer, sizeof buffer, "%g", value);
    return buffer;
  }
  int digits = 1;
  for (; digits < 17; digits++) {
    std::snprintf(buffer, sizeof buffer, "%.*e", digits - 1, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  std::snprintf(buffer, sizeof buffer, "%.*e", digits - 1, value);
  const int exponent = std::atoi(std::strchr(buffer, 'e') + 1);
  if (exponent >= -4 && exponent < 16 && exponent + 1 > digits) digits = exponent + 1;
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

// A value a sub-model derives from its coefficients (a product, a folded constant) that must
// be finite and within `range`: the problem ("<what> must be <range>, got <value>"), empty
// when there is none.
inline std::string value_problem(const std::string &what, double value, const Range &range)
{
  if (std::isfinite(value) && range.holds(value)) return std::string();
  return what + " must be " + range.text() + ", got " + number_text(value);
}

}    // namespace BEDLOAD

#endif

/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the drag laws of fix bedload/drag (keyword drag), as sub-models
   (bedload_submodel.h), listed in bedload_submodel_list.h with
   BEDLOAD_DRAG_LAW lines. A law gives the drag force per unit slip velocity,
   F_drag = beta (U - u_p), beta = 0.5 rho (pi/4) d^2 C_D(Re) |w|, written so
   that it stays finite as |w| -> 0. Besides info(), check() and make(), a
   drag law has:

     static const char *citation();         // BibTeX of the law's paper for LAMMPS's
                                            // citeme, nullptr if none
     void fold(double rho, double nu);      // the fluid's and the law's constants, folded
                                            // once per run
     std::string check_folded() const;      // the problem with the folded constants (a
                                            // complete message after "style: "), "" if none
     double beta(double slip_speed, double diameter) const;
                                            // per grain, from the folded constants

   No LAMMPS headers: the unit tests call the same kernels. C++11.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_DRAG_LAW_H
#define BEDLOAD_DRAG_LAW_H

#include "bedload_kernels.h"
#include "bedload_submodel.h"

#include <cmath>
#include <string>
#include <type_traits>

namespace BEDLOAD {

// The check of a law of two coefficients >= 0 that drags unless both are 0.
inline std::string both_zero_problem(const SubModelInfo &law, const CoeffValues &values)
{
  if (values.number[0] != 0.0 || values.number[1] != 0.0) return std::string();
  const std::string first = law.coeffs[0].name, second = law.coeffs[1].name;
  return "needs " + first + " >= 0 and " + second + " >= 0, not both 0 (use 'drag off'), got " +
      number_text(values.number[0]) + " " + number_text(values.number[1]);
}

// drag linear CDinf cRe (and the bare `drag CDinf cRe`): C_D = CDinf + cRe/Re, doc/model.md,
// Eq. 2 (drag_beta of bedload_kernels.h).
struct DragLinear {
  DragLaw law;              // CDinf, cRe (default 0.4, 24)
  DragBetaCoeffs folded;    // fold()

  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {number_coeff("CDinf", non_negative()),
                                   number_coeff("cRe", non_negative())};
    return {"linear", 2, coeffs, "CDinf cRe"};
  }
  static std::string check(const CoeffValues &values, const ModelContext &)
  {
    return both_zero_problem(info(), values);
  }
  static DragLinear make(const CoeffValues &values)
  {
    DragLinear drag;
    drag.law.cd_inf = values.number[0];
    drag.law.c_re = values.number[1];
    return drag;
  }
  static const char *citation() { return nullptr; }

  void fold(double rho, double nu) { folded = drag_beta_coeffs(rho, nu, law); }
  std::string check_folded() const
  {
    std::string problem =
        value_problem("the drag constant rho (pi/8) CDinf (keywords 'fluid' rho and 'drag' CDinf)",
                      folded.per_speed_d2, non_negative());
    if (problem.empty())
      problem = value_problem(
          "the drag constant rho (pi/8) cRe nu (keywords 'fluid' rho nu and 'drag' cRe)",
          folded.constant_d, non_negative());
    return problem;
  }

  BEDLOAD_ALWAYS_INLINE double beta(double slip_speed, double diameter) const
  {
    return drag_beta(slip_speed, diameter, folded);
  }
};

// drag dallavalle a b: C_D = (a + b / sqrt(Re))^2 (Dallavalle 1948; a = 0.63, b = 4.8).
// C_D |w| = (a sqrt|w| + b sqrt(nu/d))^2, so beta = d (p sqrt(|w| d) + q)^2 with
// p = sqrt(rho pi/8) a and q = sqrt(rho pi/8) b sqrt(nu): one square root per grain, and
// the Stokes-like limit beta -> (rho pi/8) b^2 nu d as |w| -> 0.
struct DragDallavalle {
  double a = 0.63, b = 4.8;
  double p = 0.0, q = 0.0;    // fold(): sqrt(rho pi/8) a (sqrt(mass)/length^(3/2)) and
                              // sqrt(rho pi/8) b sqrt(nu) (sqrt(mass/time)/length^(1/2))

  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {number_coeff("a", non_negative()),
                                   number_coeff("b", non_negative())};
    return {"dallavalle", 2, coeffs, "a b"};
  }
  static std::string check(const CoeffValues &values, const ModelContext &)
  {
    return both_zero_problem(info(), values);
  }
  static DragDallavalle make(const CoeffValues &values)
  {
    DragDallavalle drag;
    drag.a = values.number[0];
    drag.b = values.number[1];
    return drag;
  }
  static const char *citation()
  {
    return "fix bedload/drag, drag dallavalle:\n\n"
           "@Book{Dallavalle48,\n"
           " author = {J. M. Dallavalle},\n"
           " title = {Micromeritics: The Technology of Fine Particles},\n"
           " publisher = {Pitman},\n"
           " address = {New York},\n"
           " edition = {2nd},\n"
           " year = 1948\n"
           "}\n\n";
  }

  void fold(double rho, double nu)
  {
    const double root = std::sqrt(0.5 * rho * 0.25 * kPi);
    p = root * a;
    q = root * b * std::sqrt(nu);
  }
  std::string check_folded() const
  {
    std::string problem = value_problem(
        "the drag constant sqrt(rho pi/8) a (keywords 'fluid' rho and 'drag dallavalle' a)", p,
        non_negative());
    if (problem.empty())
      problem = value_problem("the drag constant sqrt(rho pi/8) b sqrt(nu) (keywords 'fluid' rho "
                              "nu and 'drag dallavalle' b)",
                              q, non_negative());
    return problem;
  }

  BEDLOAD_ALWAYS_INLINE double beta(double slip_speed, double diameter) const
  {
    const double root_cd_speed = p * std::sqrt(slip_speed * diameter) + q;
    return diameter * root_cd_speed * root_cd_speed;
  }
};

// drag off: no drag. Not a table entry: the fix's keyword value 'off' selects it.
struct DragOff {
  void fold(double, double) {}
  std::string check_folded() const { return std::string(); }
  BEDLOAD_ALWAYS_INLINE double beta(double, double) const { return 0.0; }
};

// does Law drag? (the loops of 'drag off' leave the drag out at compile time)
template <class Law> constexpr bool drags()
{
  return !std::is_same<Law, DragOff>::value;
}

// The laws of bedload_submodel_list.h: an id each (DragLinearId, ...), in list order, and
// their table.
enum DragLawId {
#define BEDLOAD_DRAG_LAW(S) S##Id,
#include "bedload_submodel_list.h"
#undef BEDLOAD_DRAG_LAW
  kNumDragLaws
};

inline const SubModelInfo *drag_laws()
{
  static const SubModelInfo table[] = {
#define BEDLOAD_DRAG_LAW(S) S::info(),
#include "bedload_submodel_list.h"
#undef BEDLOAD_DRAG_LAW
  };
  return table;
}

}    // namespace BEDLOAD

#endif

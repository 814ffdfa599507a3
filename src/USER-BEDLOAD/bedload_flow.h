/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the mean-flow profiles of fix bedload/drag (keyword flow), as
   sub-models (bedload_submodel.h), listed in bedload_submodel_list.h with
   BEDLOAD_FLOW_PROFILE lines. Besides info(), check() and make(), a flow
   profile has:

     static constexpr bool kUsesAxes;          // keyword 'axes' orients it
     static constexpr bool kReuseAtSameHeight; // the flow at a grain depends on its
                                               // height alone: the start of a step reuses
                                               // the flow the end of the previous step
                                               // computed at the same height
     static constexpr int kNumVariables;       // coefficients that are LAMMPS variables
                                               // (at most kMaxFlowVariables)
     std::string check_box(const std::string &keyword, double top, int vertical) const;
                                               // the problem in a box whose top along the
                                               // vertical axis is `top` (a complete message
                                               // after "style: "), "" if none
     Vec3 velocity(const double *x, const FlowAxes &axes, const Vec3 &variables) const;
                                               // the flow at a grain centre x; `variables`
                                               // holds the values of its variable
                                               // coefficients at that grain, in table order
     static constexpr bool kKnowsRotation;     // rotation() gives the fluid's rotation
     Vec3 rotation(const double *x, const FlowAxes &axes) const;
                                               // half the flow's vorticity at x (1/time):
                                               // what keyword 'spin' relaxes spins towards

   No LAMMPS headers: the fix evaluates the variables and the unit tests call
   the same kernels. C++11.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_FLOW_H
#define BEDLOAD_FLOW_H

#include "bedload_kernels.h"
#include "bedload_submodel.h"

#include <Eigen/Geometry>    // cross product

#include <string>

namespace BEDLOAD {

constexpr int kMaxFlowVariables = 3;    // variable coefficients of one flow profile at most

// The axes of keyword 'axes': the streamwise one and the one height is measured along.
struct FlowAxes {
  int streamwise = 0;
  int vertical = 1;
};

// flow none: still fluid.
struct FlowNone {
  static constexpr bool kUsesAxes = false;
  static constexpr bool kReuseAtSameHeight = false;
  static constexpr int kNumVariables = 0;

  static SubModelInfo info() { return {"none", 0, nullptr, ""}; }
  static std::string check(const CoeffValues &, const ModelContext &) { return std::string(); }
  static FlowNone make(const CoeffValues &) { return FlowNone(); }
  std::string check_box(const std::string &, double, int) const { return std::string(); }

  BEDLOAD_ALWAYS_INLINE Vec3 velocity(const double *, const FlowAxes &, const Vec3 &) const
  {
    return Vec3::Zero();
  }
  static constexpr bool kKnowsRotation = true;
  Vec3 rotation(const double *, const FlowAxes &) const { return Vec3::Zero(); }
};

// flow uniform Ux Uy Uz: one velocity everywhere.
struct FlowUniform {
  static constexpr bool kUsesAxes = false;
  static constexpr bool kReuseAtSameHeight = false;
  static constexpr int kNumVariables = 0;
  Vec3 u = Vec3::Zero();

  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {number_coeff("Ux", any_finite()),
                                   number_coeff("Uy", any_finite()),
                                   number_coeff("Uz", any_finite())};
    return {"uniform", 3, coeffs, "Ux Uy Uz"};
  }
  static std::string check(const CoeffValues &values, const ModelContext &context)
  {
    if (context.dimension == 2 && values.number[2] != 0.0)
      return "needs Uz = 0 in 2d, got " + number_text(values.number[2]);
    return value_problem("speed |(Ux, Uy, Uz)|", make(values).u.norm(), non_negative());
  }
  static FlowUniform make(const CoeffValues &values)
  {
    FlowUniform flow;
    flow.u = Vec3(values.number[0], values.number[1], values.number[2]);
    return flow;
  }
  std::string check_box(const std::string &, double, int) const { return std::string(); }

  BEDLOAD_ALWAYS_INLINE Vec3 velocity(const double *, const FlowAxes &, const Vec3 &) const
  {
    return u;
  }
  static constexpr bool kKnowsRotation = true;
  Vec3 rotation(const double *, const FlowAxes &) const { return Vec3::Zero(); }
};

// flow log ustar kappa ks datum: the log law over a rough bed (log_law_velocity) along the
// streamwise axis, of the height along the vertical one.
struct FlowLog {
  static constexpr bool kUsesAxes = true;
  static constexpr bool kReuseAtSameHeight = true;
  static constexpr int kNumVariables = 0;
  LogLaw law;
  double scale = 0.0;    // u*/kappa (length/time), folded by make()

  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {
        number_coeff("ustar", non_negative()), number_coeff("kappa", positive()),
        number_coeff("roughness ks", positive()), number_coeff("datum", any_finite())};
    return {"log", 4, coeffs, "ustar kappa ks datum"};
  }
  static std::string check(const CoeffValues &values, const ModelContext &)
  {
    return value_problem("ustar/kappa", values.number[0] / values.number[1], non_negative());
  }
  static FlowLog make(const CoeffValues &values)
  {
    FlowLog flow;
    flow.law.ustar = values.number[0];
    flow.law.kappa = values.number[1];
    flow.law.ks = values.number[2];
    flow.law.datum = values.number[3];
    flow.scale = flow.law.ustar / flow.law.kappa;
    return flow;
  }
  // the law must start below the top, and U, which grows with height, be finite there
  std::string check_box(const std::string &keyword, double top, int vertical) const
  {
    if (law.datum + law.ks / 30.0 >= top)
      return "keyword '" + keyword + "' needs datum + ks/30 below the top of the box (" +
          number_text(top) + "), got datum " + number_text(law.datum);
    return value_problem("the log-law flow speed at the top of the box (" +
                             std::string(1, "xyz"[vertical]) + " = " + number_text(top) +
                             ") of keyword '" + keyword + "'",
                         log_law_velocity(top, law), non_negative());
  }

  BEDLOAD_ALWAYS_INLINE Vec3 velocity(const double *x, const FlowAxes &axes, const Vec3 &) const
  {
    Vec3 flow = Vec3::Zero();
    flow[axes.streamwise] = log_law_velocity(x[axes.vertical], law, scale);
    return flow;
  }
  // U = U(h) e_s with h along e_v: curl U = U'(h) e_v x e_s, U' = (u*/kappa) / (h - datum)
  // where the law holds (zero below k_s/30, where U is zero)
  static constexpr bool kKnowsRotation = true;
  Vec3 rotation(const double *x, const FlowAxes &axes) const
  {
    const double above_bed = x[axes.vertical] - law.datum;
    Vec3 spin = Vec3::Zero();
    if (above_bed * 30.0 <= law.ks) return spin;
    const Vec3 streamwise = Vec3::Unit(axes.streamwise), vertical = Vec3::Unit(axes.vertical);
    return (0.5 * scale / above_bed) * vertical.cross(streamwise);
  }
};

// flow variable v_Ux v_Uy v_Uz: each component an equal- or atom-style variable, or NULL
// for 0; the fix evaluates them, the kernel returns them.
struct FlowVariable {
  static constexpr bool kUsesAxes = false;
  static constexpr bool kReuseAtSameHeight = false;
  static constexpr int kNumVariables = 3;

  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {variable_coeff("Ux"), variable_coeff("Uy"),
                                   variable_coeff("Uz")};
    return {"variable", 3, coeffs, "v_Ux v_Uy v_Uz (each v_name or NULL)"};
  }
  static std::string check(const CoeffValues &values, const ModelContext &context)
  {
    if (context.dimension == 2 && !values.variable[2].empty()) return "needs NULL for Uz in 2d";
    return std::string();
  }
  static FlowVariable make(const CoeffValues &) { return FlowVariable(); }
  std::string check_box(const std::string &, double, int) const { return std::string(); }

  BEDLOAD_ALWAYS_INLINE Vec3 velocity(const double *, const FlowAxes &, const Vec3 &variables) const
  {
    return variables;
  }
  // the variables give the velocity at a grain, not its gradient
  static constexpr bool kKnowsRotation = false;
  Vec3 rotation(const double *, const FlowAxes &) const { return Vec3::Zero(); }
};

// The profiles of bedload_submodel_list.h: an id each (FlowLogId, ...), in list order, and
// their table.
enum FlowProfileId {
#define BEDLOAD_FLOW_PROFILE(S) S##Id,
#include "bedload_submodel_list.h"
#undef BEDLOAD_FLOW_PROFILE
  kNumFlowProfiles
};

#define BEDLOAD_FLOW_PROFILE(S) \
  static_assert(S::kNumVariables <= kMaxFlowVariables, #S ": too many variable coefficients");
#include "bedload_submodel_list.h"
#undef BEDLOAD_FLOW_PROFILE

inline const SubModelInfo *flow_profiles()
{
  static const SubModelInfo table[] = {
#define BEDLOAD_FLOW_PROFILE(S) S::info(),
#include "bedload_submodel_list.h"
#undef BEDLOAD_FLOW_PROFILE
  };
  return table;
}

}    // namespace BEDLOAD

#endif

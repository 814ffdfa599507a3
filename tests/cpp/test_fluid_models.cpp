// Unit tests of the sub-models of fix bedload/drag: the flow profiles (bedload_flow.h) and the
// drag laws (bedload_drag_law.h), their tables, their checks and their kernels, the same
// code the fix runs. Tolerances are stated per test.
#include "bedload_drag_law.h"
#include "bedload_flow.h"
#include "bedload_kernels.h"
#include "bedload_submodel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

using BEDLOAD::CoeffValues;
using BEDLOAD::ModelContext;
using BEDLOAD::SubModelInfo;
using BEDLOAD::Vec3;

namespace {
constexpr double kRoundoff = 1e-13;    // relative, for closed forms evaluated two ways

// reference material (doc/model.md, section 5, CGS)
constexpr double kD = 0.5, kRho = 1.0, kNu = 0.01;

const double kInf = std::numeric_limits<double>::infinity();

ModelContext context(int dimension)
{
  ModelContext c;
  c.dimension = dimension;
  return c;
}

CoeffValues numbers(std::initializer_list<double> list)
{
  CoeffValues values;
  int k = 0;
  for (double x : list) values.number[k++] = x;
  return values;
}

// read_coeffs of `words` for `model`, as keyword `keyword`: the problem ("" if none)
std::string read(const std::string &keyword, const SubModelInfo &model,
                 std::vector<const char *> words, CoeffValues &values)
{
  return BEDLOAD::read_coeffs(keyword, model, words.data(), static_cast<int>(words.size()), values);
}

std::vector<std::string> names(const SubModelInfo *table, int count)
{
  std::vector<std::string> found;
  found.reserve(count);
  for (int k = 0; k < count; k++) found.emplace_back(table[k].name);
  return found;
}

// C_D of the Dallavalle law from Re directly
double dallavalle_cd(double reynolds, double a, double b)
{
  const double root = a + b / std::sqrt(reynolds);
  return root * root;
}
}    // namespace

// ---------------------------------------------------------------------------------------
// tables
// ---------------------------------------------------------------------------------------

TEST(FluidModelTables, FlowProfilesInListOrder)
{
  const SubModelInfo *table = BEDLOAD::flow_profiles();
  ASSERT_EQ(BEDLOAD::kNumFlowProfiles, 4);
  EXPECT_EQ(names(table, 4), (std::vector<std::string>{"none", "uniform", "log", "variable"}));
  EXPECT_EQ(table[BEDLOAD::FlowNoneId].num_coeffs, 0);
  EXPECT_EQ(table[BEDLOAD::FlowUniformId].num_coeffs, 3);
  EXPECT_EQ(table[BEDLOAD::FlowLogId].num_coeffs, 4);
  EXPECT_EQ(table[BEDLOAD::FlowVariableId].num_coeffs, 3);
  EXPECT_EQ(BEDLOAD::model_names(table, 4), "none, uniform, log or variable");
  EXPECT_EQ(BEDLOAD::find_model(table, 4, "log"), BEDLOAD::FlowLogId);
  EXPECT_EQ(BEDLOAD::find_model(table, 4, "parabolic"), -1);
}

TEST(FluidModelTables, DragLawsInListOrder)
{
  const SubModelInfo *table = BEDLOAD::drag_laws();
  ASSERT_EQ(BEDLOAD::kNumDragLaws, 2);
  EXPECT_EQ(names(table, 2), (std::vector<std::string>{"linear", "dallavalle"}));
  EXPECT_EQ(table[BEDLOAD::DragLinearId].num_coeffs, 2);
  EXPECT_EQ(table[BEDLOAD::DragDallavalleId].num_coeffs, 2);
  EXPECT_STREQ(table[BEDLOAD::DragLinearId].usage, "CDinf cRe");
  EXPECT_STREQ(table[BEDLOAD::DragDallavalleId].usage, "a b");
  EXPECT_EQ(BEDLOAD::model_names(table, 2), "linear or dallavalle");
  EXPECT_EQ(BEDLOAD::find_model(table, 2, "dallavalle"), BEDLOAD::DragDallavalleId);
  EXPECT_EQ(BEDLOAD::find_model(table, 2, "off"), -1);    // the fix's own value, not a law
}

// every entry of both lists, new ones included: a keyword of its own, coefficients that fit,
// each with a name, and a flow profile's kNumVariables that counts its variable coefficients
namespace {
void expect_well_formed(const SubModelInfo &info, int num_variables)
{
  SCOPED_TRACE(info.name);
  EXPECT_GE(info.num_coeffs, 0);
  EXPECT_LE(info.num_coeffs, BEDLOAD::kMaxCoeffs);
  EXPECT_TRUE(info.usage != nullptr);
  EXPECT_TRUE(info.num_coeffs == 0 || info.coeffs != nullptr);
  int variables = 0;
  for (int k = 0; k < info.num_coeffs; k++) {
    EXPECT_GT(std::string(info.coeffs[k].name).size(), 0u);
    variables += info.coeffs[k].variable ? 1 : 0;
  }
  if (num_variables >= 0) { EXPECT_EQ(variables, num_variables); }
}
}    // namespace

TEST(FluidModelTables, EveryEntryIsWellFormed)
{
  std::set<std::string> flows, laws;
#define BEDLOAD_FLOW_PROFILE(S)                                      \
  expect_well_formed(BEDLOAD::S::info(), BEDLOAD::S::kNumVariables); \
  flows.insert(BEDLOAD::S::info().name);
#define BEDLOAD_DRAG_LAW(S)                   \
  expect_well_formed(BEDLOAD::S::info(), -1); \
  laws.insert(BEDLOAD::S::info().name);
#include "bedload_submodel_list.h"
#undef BEDLOAD_DRAG_LAW
#undef BEDLOAD_FLOW_PROFILE
  EXPECT_EQ(static_cast<int>(flows.size()), BEDLOAD::kNumFlowProfiles);
  EXPECT_EQ(static_cast<int>(laws.size()), BEDLOAD::kNumDragLaws);
  EXPECT_EQ(laws.count("off"), 0u);    // 'drag off' stays the fix's
}

TEST(FluidModelTables, CoefficientRanges)
{
  const SubModelInfo log = BEDLOAD::FlowLog::info();
  EXPECT_TRUE(log.coeffs[0].range.holds(0.0));    // ustar >= 0
  EXPECT_FALSE(log.coeffs[0].range.holds(-1e-3));
  EXPECT_FALSE(log.coeffs[1].range.holds(0.0));      // kappa > 0
  EXPECT_FALSE(log.coeffs[2].range.holds(0.0));      // ks > 0
  EXPECT_TRUE(log.coeffs[3].range.holds(-1e300));    // any datum
  EXPECT_STREQ(log.coeffs[2].name, "roughness ks");
  const SubModelInfo uniform = BEDLOAD::FlowUniform::info();
  for (int k = 0; k < 3; k++) EXPECT_TRUE(uniform.coeffs[k].range.holds(-5.0));
  for (const SubModelInfo &law : {BEDLOAD::DragLinear::info(), BEDLOAD::DragDallavalle::info()})
    for (int k = 0; k < 2; k++) {
      EXPECT_TRUE(law.coeffs[k].range.holds(0.0));
      EXPECT_FALSE(law.coeffs[k].range.holds(-1e-9));
      EXPECT_FALSE(law.coeffs[k].variable);
    }
  const SubModelInfo variable = BEDLOAD::FlowVariable::info();
  for (int k = 0; k < 3; k++) EXPECT_TRUE(variable.coeffs[k].variable);
}

// ---------------------------------------------------------------------------------------
// read_coeffs through the tables: the messages fix bedload/drag prints after "style: "
// ---------------------------------------------------------------------------------------

TEST(FluidModelRead, TooFewValues)
{
  CoeffValues values;
  EXPECT_EQ(read("flow log", BEDLOAD::FlowLog::info(), {"9.4", "0.4"}, values),
            "keyword 'flow log' needs 4 value(s): ustar kappa ks datum");
  EXPECT_EQ(read("drag dallavalle", BEDLOAD::DragDallavalle::info(), {"0.63"}, values),
            "keyword 'drag dallavalle' needs 2 value(s): a b");
  EXPECT_EQ(read("flow variable", BEDLOAD::FlowVariable::info(), {}, values),
            "keyword 'flow variable' needs 3 value(s): v_Ux v_Uy v_Uz (each v_name or NULL)");
  EXPECT_EQ(read("flow none", BEDLOAD::FlowNone::info(), {}, values), "");
}

TEST(FluidModelRead, BadNumbers)
{
  CoeffValues values;
  EXPECT_EQ(read("flow log", BEDLOAD::FlowLog::info(), {"9.4", "0", "0.5", "0"}, values),
            "keyword 'flow log' kappa must be a finite number > 0, got '0'");
  EXPECT_EQ(read("flow log", BEDLOAD::FlowLog::info(), {"9.4", "0.4", "1e-320", "0"}, values),
            "keyword 'flow log' roughness ks must be a finite number > 0, got '1e-320'");
  EXPECT_EQ(read("flow uniform", BEDLOAD::FlowUniform::info(), {"1e400", "0", "0"}, values),
            "keyword 'flow uniform' Ux must be a finite number, got '1e400'");
  EXPECT_EQ(read("drag", BEDLOAD::DragLinear::info(), {"-0.4", "24"}, values),
            "keyword 'drag' CDinf must be a finite number >= 0, got '-0.4'");
  EXPECT_EQ(read("drag", BEDLOAD::DragLinear::info(), {"0.4", "nan"}, values),
            "keyword 'drag' cRe must be a finite number >= 0, got 'nan'");
  EXPECT_EQ(read("drag dallavalle", BEDLOAD::DragDallavalle::info(), {"0.63", "4.8x"}, values),
            "keyword 'drag dallavalle' b must be a finite number >= 0, got '4.8x'");
  EXPECT_EQ(read("drag dallavalle", BEDLOAD::DragDallavalle::info(), {"0.63", "4.8"}, values), "");
  EXPECT_EQ(values.number[0], 0.63);
  EXPECT_EQ(values.number[1], 4.8);
}

TEST(FluidModelRead, VariableTokens)
{
  CoeffValues values;
  EXPECT_EQ(read("flow variable", BEDLOAD::FlowVariable::info(), {"U", "NULL", "NULL"}, values),
            "keyword 'flow variable' needs v_name or NULL for each component, got U");
  EXPECT_EQ(read("flow variable", BEDLOAD::FlowVariable::info(), {"v_", "NULL", "NULL"}, values),
            "keyword 'flow variable' needs v_name or NULL for each component, got v_");
  EXPECT_EQ(read("flow variable", BEDLOAD::FlowVariable::info(), {"v_U", "NULL", "v_w"}, values),
            "");
  EXPECT_EQ(values.variable[0], "U");
  EXPECT_EQ(values.variable[1], "");
  EXPECT_EQ(values.variable[2], "w");
}

// ---------------------------------------------------------------------------------------
// check(): combinations of coefficients
// ---------------------------------------------------------------------------------------

TEST(FluidModelCheck, FlowNoneAndLog)
{
  EXPECT_EQ(BEDLOAD::FlowNone::check(CoeffValues(), context(2)), "");
  EXPECT_EQ(BEDLOAD::FlowLog::check(numbers({9.4, 0.4, 0.5, 0.0}), context(2)), "");
  EXPECT_EQ(BEDLOAD::FlowLog::check(numbers({1e308, 0.1, 0.5, 0.0}), context(3)),
            "ustar/kappa must be a finite number >= 0, got inf");
}

TEST(FluidModelCheck, FlowUniform)
{
  EXPECT_EQ(BEDLOAD::FlowUniform::check(numbers({1, 0, 1}), context(3)), "");
  EXPECT_EQ(BEDLOAD::FlowUniform::check(numbers({1, 0, 1}), context(2)),
            "needs Uz = 0 in 2d, got 1");
  EXPECT_EQ(BEDLOAD::FlowUniform::check(numbers({1, 0, -0.25}), context(2)),
            "needs Uz = 0 in 2d, got -0.25");
  EXPECT_EQ(BEDLOAD::FlowUniform::check(numbers({1e200, 1e200, 0}), context(2)),
            "speed |(Ux, Uy, Uz)| must be a finite number >= 0, got inf");
}

TEST(FluidModelCheck, FlowVariable)
{
  CoeffValues values;
  values.variable[0] = "U";
  EXPECT_EQ(BEDLOAD::FlowVariable::check(values, context(2)), "");
  values.variable[2] = "w";
  EXPECT_EQ(BEDLOAD::FlowVariable::check(values, context(3)), "");
  EXPECT_EQ(BEDLOAD::FlowVariable::check(values, context(2)), "needs NULL for Uz in 2d");
}

TEST(FluidModelCheck, DragLawsNeedSomeDrag)
{
  EXPECT_EQ(BEDLOAD::DragLinear::check(numbers({0, 0}), context(2)),
            "needs CDinf >= 0 and cRe >= 0, not both 0 (use 'drag off'), got 0 0");
  EXPECT_EQ(BEDLOAD::DragLinear::check(numbers({0, 24}), context(2)), "");
  EXPECT_EQ(BEDLOAD::DragLinear::check(numbers({0.4, 0}), context(2)), "");
  EXPECT_EQ(BEDLOAD::DragDallavalle::check(numbers({0, 0}), context(3)),
            "needs a >= 0 and b >= 0, not both 0 (use 'drag off'), got 0 0");
  EXPECT_EQ(BEDLOAD::DragDallavalle::check(numbers({0.63, 0}), context(3)), "");
}

TEST(FluidModelCheck, LogLawInTheBox)
{
  const BEDLOAD::FlowLog flow = BEDLOAD::FlowLog::make(numbers({9.4, 0.4, 0.5, 0.0}));
  EXPECT_EQ(flow.check_box("flow log", 20.0, 1), "");
  const BEDLOAD::FlowLog high = BEDLOAD::FlowLog::make(numbers({9.4, 0.4, 0.5, 25.0}));
  EXPECT_EQ(high.check_box("flow log", 20.0, 1),
            "keyword 'flow log' needs datum + ks/30 below the top of the box (20), got datum 25");
  const BEDLOAD::FlowLog rough = BEDLOAD::FlowLog::make(numbers({9.4, 0.4, 1e-307, 0.0}));
  EXPECT_EQ(rough.check_box("flow log", 20.0, 2),
            "the log-law flow speed at the top of the box (z = 20) of keyword 'flow log' must "
            "be a finite number >= 0, got inf");
  EXPECT_EQ(BEDLOAD::FlowUniform().check_box("flow uniform", 20.0, 1), "");
}

TEST(FluidModelCheck, FoldedDragConstants)
{
  BEDLOAD::DragLinear linear = BEDLOAD::DragLinear::make(numbers({0.4, 24}));
  linear.fold(kRho, kNu);
  EXPECT_EQ(linear.check_folded(), "");
  linear.fold(1e300, 1e300);
  EXPECT_EQ(linear.check_folded(),
            "the drag constant rho (pi/8) cRe nu (keywords 'fluid' rho nu and 'drag' cRe) must be "
            "a finite number >= 0, got inf");
  BEDLOAD::DragDallavalle dallavalle = BEDLOAD::DragDallavalle::make(numbers({1e300, 4.8}));
  dallavalle.fold(1e300, kNu);
  EXPECT_EQ(dallavalle.check_folded().find("the drag constant sqrt(rho pi/8) a"), 0u);
  BEDLOAD::DragOff off;
  off.fold(1e300, 1e300);
  EXPECT_EQ(off.check_folded(), "");
  EXPECT_EQ(off.beta(3.0, kD), 0.0);
}

TEST(FluidModelCheck, NumberText)
{
  EXPECT_EQ(BEDLOAD::number_text(1.0), "1");
  EXPECT_EQ(BEDLOAD::number_text(0.1), "0.1");
  EXPECT_EQ(BEDLOAD::number_text(-0.4), "-0.4");
  EXPECT_EQ(BEDLOAD::number_text(1e200), "1e+200");
  EXPECT_EQ(BEDLOAD::number_text(20.0), "20");
  EXPECT_EQ(BEDLOAD::number_text(123456.7), "123456.7");
  EXPECT_EQ(BEDLOAD::number_text(0.0), "0");
  EXPECT_EQ(BEDLOAD::number_text(1e-5), "1e-05");
  EXPECT_EQ(BEDLOAD::number_text(kInf), "inf");
  EXPECT_EQ(std::strtod(BEDLOAD::number_text(M_PI).c_str(), nullptr), M_PI);    // all digits
  EXPECT_EQ(BEDLOAD::value_problem("x", 2.0, BEDLOAD::positive()), "");
  EXPECT_EQ(BEDLOAD::value_problem("x", -2.0, BEDLOAD::positive()),
            "x must be a finite number > 0, got -2");
}

// ---------------------------------------------------------------------------------------
// flow kernels against their profiles
// ---------------------------------------------------------------------------------------

TEST(FlowKernels, NoneAndUniform)
{
  const double x[3] = {1.0, 2.0, 3.0};
  const BEDLOAD::FlowAxes axes;
  const Vec3 ignored(7.0, 8.0, 9.0);
  EXPECT_EQ(BEDLOAD::FlowNone().velocity(x, axes, ignored), Vec3::Zero());
  const BEDLOAD::FlowUniform uniform = BEDLOAD::FlowUniform::make(numbers({30.0, -2.0, 0.5}));
  EXPECT_EQ(uniform.velocity(x, axes, ignored), Vec3(30.0, -2.0, 0.5));
}

TEST(FlowKernels, LogLawProfile)
{
  // U(y) = (u*/kappa) ln(30 (y - datum)/ks) above datum + ks/30, zero below
  const double ustar = 9.4, kappa = 0.4, ks = kD, datum = -0.3;
  const BEDLOAD::FlowLog flow = BEDLOAD::FlowLog::make(numbers({ustar, kappa, ks, datum}));
  BEDLOAD::FlowAxes axes;
  for (double y : {-1.0, datum, datum + ks / 60, datum + ks / 30, 0.05, 0.5, 3.0, 40.0}) {
    const double x[3] = {5.0, y, 0.0};
    const double expected =
        (y - datum) * 30.0 > ks ? ustar / kappa * std::log(30 * (y - datum) / ks) : 0.0;
    const Vec3 u = flow.velocity(x, axes, Vec3::Zero());
    EXPECT_NEAR(u[0], expected, kRoundoff * std::abs(expected)) << "y = " << y;
    EXPECT_EQ(u[1], 0.0);
    EXPECT_EQ(u[2], 0.0);
  }
  // axes z x: the flow along z, of the height along x
  axes.streamwise = 2;
  axes.vertical = 0;
  const double x[3] = {2.0, 100.0, -4.0};
  const Vec3 u = flow.velocity(x, axes, Vec3::Zero());
  EXPECT_EQ(u[2], BEDLOAD::log_law_velocity(2.0, flow.law));
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
  EXPECT_TRUE(BEDLOAD::FlowLog::kReuseAtSameHeight);
  EXPECT_TRUE(BEDLOAD::FlowLog::kUsesAxes);
  EXPECT_FALSE(BEDLOAD::FlowUniform::kReuseAtSameHeight);
}

TEST(FlowKernels, VariableReturnsTheGrainsValues)
{
  const double x[3] = {1.0, 2.0, 3.0};
  const Vec3 values(12.5, -0.25, 0.0);
  EXPECT_EQ(BEDLOAD::FlowVariable().velocity(x, BEDLOAD::FlowAxes(), values), values);
  EXPECT_EQ(BEDLOAD::FlowVariable::kNumVariables, 3);
}

// half the vorticity, (1/2) curl U, by central differences of the profile's velocity
Vec3 half_curl(const BEDLOAD::FlowLog &flow, const BEDLOAD::FlowAxes &axes, const double *x,
               double step)
{
  double grad[3][3];    // grad[j][i] = dU_i / dx_j
  for (int j = 0; j < 3; j++) {
    double up[3] = {x[0], x[1], x[2]}, down[3] = {x[0], x[1], x[2]};
    up[j] += step;
    down[j] -= step;
    const Vec3 du = flow.velocity(up, axes, Vec3::Zero()) - flow.velocity(down, axes, Vec3::Zero());
    for (int i = 0; i < 3; i++) grad[j][i] = du[i] / (2.0 * step);
  }
  return 0.5 * Vec3(grad[1][2] - grad[2][1], grad[2][0] - grad[0][2], grad[0][1] - grad[1][0]);
}

TEST(FlowKernels, RotationIsHalfTheVorticity)
{
  // the log law's rotation against central differences of its velocity (error of order
  // (step / height)^2 U' ~ 1e-9 relative), on two orientations; none and uniform: zero
  const BEDLOAD::FlowLog flow = BEDLOAD::FlowLog::make(numbers({9.4, 0.4, kD, -0.3}));
  const BEDLOAD::FlowAxes upright;
  BEDLOAD::FlowAxes sideways;
  sideways.streamwise = 2;
  sideways.vertical = 0;
  for (const BEDLOAD::FlowAxes &axes : {upright, sideways})
    for (double height : {0.05, 0.5, 3.0, 40.0}) {
      double x[3] = {1.5, 2.5, -0.5};
      x[axes.vertical] = height;
      const Vec3 expected = half_curl(flow, axes, x, 1e-5 * (height + 0.3));
      const Vec3 rotation = flow.rotation(x, axes);
      EXPECT_LT((rotation - expected).norm(), 1e-8 * expected.norm()) << "height " << height;
      // (1/2) U' along e_v x e_s, U' = (u*/kappa) / (h - datum)
      const double half_shear = 0.5 * 9.4 / 0.4 / (height + 0.3);
      EXPECT_NEAR(rotation.norm(), half_shear, kRoundoff * half_shear);
    }
  // below datum + ks/30 the law gives U = 0: no rotation
  const double low[3] = {0.0, -0.3 + kD / 60.0, 0.0};
  EXPECT_EQ(flow.rotation(low, upright), Vec3::Zero());
  const double x[3] = {1.0, 2.0, 3.0};
  EXPECT_EQ(BEDLOAD::FlowNone().rotation(x, upright), Vec3::Zero());
  EXPECT_EQ(BEDLOAD::FlowUniform::make(numbers({30.0, -2.0, 0.5})).rotation(x, upright),
            Vec3::Zero());
  EXPECT_TRUE(BEDLOAD::FlowLog::kKnowsRotation);
  EXPECT_FALSE(BEDLOAD::FlowVariable::kKnowsRotation);
}

TEST(SpinKernels, StokesTorqueOverTheGrainsInertia)
{
  // k = pi rho nu d^3 / (m d^2 / 10); integrated exactly by relaxed_velocity: the spin's
  // exponential decay towards the fluid's rotation, and the steady state Omega + T / (I k)
  const double mass = 2.65 * BEDLOAD::kPi / 6.0 * kD * kD * kD;
  const double rate = BEDLOAD::stokes_spin_rate(mass, kD, kRho, kNu);
  const double torque_coeff = BEDLOAD::kPi * kRho * kNu * kD * kD * kD,
               inertia = 0.1 * mass * kD * kD;
  EXPECT_NEAR(rate, torque_coeff / inertia, kRoundoff * rate);
  const Vec3 omega0(30.0, -5.0, 2.0), fluid(0.0, 0.0, -4.0), accel(1.0, 2.0, -3.0);
  for (double h : {1e-6, 1e-3, 0.5, 20.0}) {
    const Vec3 free = BEDLOAD::relaxed_velocity(omega0, Vec3::Zero(), fluid, rate, h);
    const Vec3 expected = fluid + (omega0 - fluid) * std::exp(-rate * h);
    EXPECT_LT((free - expected).norm(), 1e-13 * omega0.norm()) << "h " << h;
  }
  const Vec3 steady = BEDLOAD::relaxed_velocity(omega0, accel, fluid, rate, 1e4 / rate);
  EXPECT_LT((steady - (fluid + accel / rate)).norm(), 1e-12 * omega0.norm());
}

// ---------------------------------------------------------------------------------------
// drag kernels
// ---------------------------------------------------------------------------------------

TEST(DragKernels, LinearIsBitwiseTheKernelOfModelEq2)
{
  for (const BEDLOAD::DragLaw law :
       {BEDLOAD::DragLaw(), BEDLOAD::DragLaw{0.0, 24.0}, BEDLOAD::DragLaw{1.1, 0.0}}) {
    CoeffValues values = numbers({law.cd_inf, law.c_re});
    BEDLOAD::DragLinear drag = BEDLOAD::DragLinear::make(values);
    drag.fold(kRho, kNu);
    for (double speed : {0.0, 1e-12, 1e-4, 0.1, 3.0, 47.3, 400.0})
      for (double d : {0.01, kD, 2.7}) {
        EXPECT_EQ(drag.beta(speed, d), BEDLOAD::drag_beta(speed, d, kRho, kNu, law));
        EXPECT_EQ(drag.beta(speed, d) * Vec3(speed, 0, 0),
                  BEDLOAD::drag_force(Vec3(speed, 0, 0), d, kRho, kNu, law));
      }
  }
  // the default law is the fix's default: 0.4 + 24/Re
  EXPECT_EQ(BEDLOAD::DragLinear().law.cd_inf, 0.4);
  EXPECT_EQ(BEDLOAD::DragLinear().law.c_re, 24.0);
}

TEST(DragKernels, DallavalleAgainstClosedForm)
{
  // beta = 0.5 rho (pi/4) d^2 C_D(Re) |w|, C_D = (a + b/sqrt(Re))^2 from Re directly
  for (double a : {0.63, 0.0, 1.2})
    for (double b : {4.8, 0.0, 24.0}) {
      if (a == 0.0 && b == 0.0) continue;
      BEDLOAD::DragDallavalle drag = BEDLOAD::DragDallavalle::make(numbers({a, b}));
      for (double rho : {kRho, 1.2e-3})
        for (double nu : {kNu, 0.15}) {
          drag.fold(rho, nu);
          for (double speed : {1e-6, 1e-3, 0.1, 3.0, 47.3, 400.0})
            for (double d : {0.01, kD, 2.7}) {
              const double re = BEDLOAD::particle_reynolds(speed, d, nu);
              const double expected =
                  0.5 * rho * (M_PI / 4) * d * d * dallavalle_cd(re, a, b) * speed;
              EXPECT_NEAR(drag.beta(speed, d), expected, kRoundoff * expected)
                  << "a " << a << " b " << b << " |w| " << speed << " d " << d;
            }
        }
    }
}

TEST(DragKernels, DallavalleIsFiniteAtZeroSlip)
{
  // C_D |w| -> b^2 nu / d as |w| -> 0: beta -> 0.5 rho (pi/4) d^2 b^2 nu / d = (rho pi/8) b^2 nu d
  BEDLOAD::DragDallavalle drag;    // a = 0.63, b = 4.8
  EXPECT_EQ(drag.a, 0.63);
  EXPECT_EQ(drag.b, 4.8);
  drag.fold(kRho, kNu);
  for (double d : {0.01, kD, 2.7}) {
    const double stokes_like = kRho * M_PI / 8 * 4.8 * 4.8 * kNu * d;
    EXPECT_NEAR(drag.beta(0.0, d), stokes_like, kRoundoff * stokes_like);
    EXPECT_NEAR(drag.beta(1e-300, d), stokes_like, kRoundoff * stokes_like);
    EXPECT_TRUE(std::isfinite(drag.beta(0.0, d)));
    // the force vanishes with the slip, continuously
    EXPECT_LT(drag.beta(1e-8, d) - stokes_like, 1e-3 * stokes_like);
  }
}

TEST(DragKernels, DallavalleGrowsWithSlip)
{
  BEDLOAD::DragDallavalle drag;
  drag.fold(kRho, kNu);
  double previous = drag.beta(0.0, kD);
  for (double speed = 1e-3; speed < 1e3; speed *= 3.0) {
    const double beta = drag.beta(speed, kD);
    EXPECT_GT(beta, previous);
    previous = beta;
  }
}

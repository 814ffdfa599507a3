// Unit tests of the kernels the styles share: the collision with inertial masses and frozen
// grains (pair bedload/restitution), the inertial mass (every style), the histogram (fix
// bedload/wall and fix bedload/collisions) and the sub-model tables (bedload_submodel.h).
#include "bedload_histogram.h"
#include "bedload_kernels.h"
#include "bedload_submodel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using BEDLOAD::Vec3;

namespace {
constexpr double kRoundoff = 1e-13;    // relative
}

TEST(Collide, ConservesMomentumAndGivesEq4RatiosForUnequalMasses)
{
  const Vec3 n = Vec3(0.6, 0.8, 0.0);
  const Vec3 v1(10.0, -20.0, 3.0), v2(-5.0, 4.0, 1.0);
  for (double m2 : {0.3, 1.0, 7.5}) {
    const double m1 = 2.0, e_p = 0.8, f_p = 0.6;
    Vec3 dv1, dv2;
    BEDLOAD::collide(v1, v2, n, m1, m2, false, false, e_p, f_p, dv1, dv2);
    EXPECT_LT((m1 * dv1 + m2 * dv2).norm(), kRoundoff * m1 * v1.norm()) << m2;
    const Vec3 w = v1 - v2, w_out = (v1 + dv1) - (v2 + dv2);
    EXPECT_NEAR(w_out.dot(n), -f_p * w.dot(n), kRoundoff * w.norm()) << m2;
    const Vec3 wt = w - w.dot(n) * n, wt_out = w_out - w_out.dot(n) * n;
    EXPECT_LT((wt_out - e_p * wt).norm(), kRoundoff * w.norm()) << m2;
    // the same change as the two-mass form of Eq. 4-6
    EXPECT_LT((dv1 - BEDLOAD::collision_dv1(w, n, m1, m2, e_p, f_p)).norm(), kRoundoff * w.norm());
  }
}

TEST(Collide, FrozenGrainTakesNothingAndItsPartnerAll)
{
  const Vec3 n(0.0, 1.0, 0.0);
  const Vec3 v1(3.0, -10.0, 0.0), v2 = Vec3::Zero();
  Vec3 dv1, dv2;
  BEDLOAD::collide(v1, v2, n, 1.7, 1.0, false, true, 0.5, 0.4, dv1, dv2);
  EXPECT_EQ(dv2, Vec3::Zero());
  // the rebound of a grain off a fixed sphere: Eq. 3 with e_p, f_p
  EXPECT_LT(((v1 + dv1) - BEDLOAD::rebound(v1, n, 0.5, 0.4)).norm(), kRoundoff * v1.norm());
  // the other way round: grain 1 frozen
  BEDLOAD::collide(v2, v1, -n, 1.0, 1.7, true, false, 0.5, 0.4, dv2, dv1);
  EXPECT_EQ(dv2, Vec3::Zero());
  EXPECT_LT(((v1 + dv1) - BEDLOAD::rebound(v1, n, 0.5, 0.4)).norm(), kRoundoff * v1.norm());
  BEDLOAD::collide(v1, v2, n, 1.0, 1.0, true, true, 0.5, 0.4, dv1, dv2);
  EXPECT_EQ(dv1, Vec3::Zero());
  EXPECT_EQ(dv2, Vec3::Zero());
}

TEST(Collide, EqualGrainsShareExactlyHalfAndNeverGainEnergy)
{
  for (double phi = 0.0; phi < 6.3; phi += 0.37) {
    const Vec3 n(std::cos(phi), std::sin(phi), 0.0);
    const Vec3 v1(4.0, -7.0, 0.0), v2(-3.0, 2.0, 0.0);
    if ((v1 - v2).dot(n) >= 0.0) continue;    // only approaching pairs collide
    Vec3 dv1, dv2;
    BEDLOAD::collide(v1, v2, n, 2.5, 2.5, false, false, 0.8, 0.8, dv1, dv2);
    EXPECT_EQ(dv1, -dv2);
    const double before = (v1.squaredNorm() + v2.squaredNorm());
    const double after = ((v1 + dv1).squaredNorm() + (v2 + dv2).squaredNorm());
    EXPECT_LE(after, before * (1.0 + kRoundoff)) << phi;
  }
}

TEST(FluidInertia, InertialAndSubmergedMassOfASphere)
{
  const BEDLOAD::FluidInertia fluid = BEDLOAD::fluid_inertia(1.0, 0.5, 980.0);
  const double d = 0.5, volume = BEDLOAD::sphere_volume(d), mass = 2.6 * volume;
  EXPECT_NEAR(BEDLOAD::inertial_mass(mass, d, fluid), mass + 0.5 * 1.0 * volume, kRoundoff * mass);
  EXPECT_NEAR(BEDLOAD::submerged_mass(mass, d, fluid), mass - volume, kRoundoff * mass);
  EXPECT_EQ(BEDLOAD::inertial_mass(mass, d, BEDLOAD::fluid_inertia(1.0, 0.0, 0.0)), mass);
}

TEST(UniformBins, BinsEdgesCentresAndDensity)
{
  BEDLOAD::UniformBins bins;
  bins.low = -1.0;
  bins.high = 3.0;
  bins.nbins = 4;
  EXPECT_EQ(bins.bin(-1.0), 0);
  EXPECT_EQ(bins.bin(2.999), 3);
  EXPECT_EQ(bins.bin(3.0), -1);    // [low, high)
  EXPECT_EQ(bins.bin(-1.001), -1);
  EXPECT_EQ(bins.bin(std::numeric_limits<double>::quiet_NaN()), -1);
  EXPECT_DOUBLE_EQ(bins.centre(0), -0.5);
  EXPECT_DOUBLE_EQ(bins.width(), 1.0);
  double counts[4] = {0, 0, 0, 0};
  EXPECT_EQ(bins.density(counts, 1), 0.0);    // no samples yet
  for (double value : {-0.5, 0.5, 0.7, 2.2}) EXPECT_TRUE(bins.add(counts, value));
  EXPECT_FALSE(bins.add(counts, 5.0));
  double integral = 0.0;
  for (int b = 0; b < 4; b++) integral += bins.density(counts, b) * bins.width();
  EXPECT_NEAR(integral, 1.0, kRoundoff);
  EXPECT_DOUBLE_EQ(bins.density(counts, 1), 0.5);
}

TEST(SubModels, ReadCoeffsChecksCountRangesIntegersAndVariables)
{
  static const BEDLOAD::Coeff coeffs[] = {BEDLOAD::number_coeff("kappa", BEDLOAD::positive()),
                                          BEDLOAD::integer_coeff("seed", 1, 100),
                                          BEDLOAD::variable_coeff("v_U")};
  const BEDLOAD::SubModelInfo model = {"test", 3, coeffs, "kappa seed v_U"};
  BEDLOAD::CoeffValues values;
  const char *good[] = {"0.4", "7", "v_speed"};
  EXPECT_EQ(BEDLOAD::read_coeffs("flow test", model, good, 3, values), "");
  EXPECT_EQ(values.number[0], 0.4);
  EXPECT_EQ(values.number[1], 7.0);
  EXPECT_EQ(values.variable[2], "speed");
  const char *null_variable[] = {"0.4", "7", "NULL"};
  EXPECT_EQ(BEDLOAD::read_coeffs("flow test", model, null_variable, 3, values), "");
  EXPECT_EQ(values.variable[2], "");
  EXPECT_EQ(BEDLOAD::read_coeffs("flow test", model, good, 2, values),
            "keyword 'flow test' needs 3 value(s): kappa seed v_U");
  const char *bad_number[] = {"0", "7", "NULL"};
  EXPECT_EQ(BEDLOAD::read_coeffs("flow test", model, bad_number, 3, values),
            "keyword 'flow test' kappa must be a finite number > 0, got '0'");
  const char *fraction[] = {"1", "7.5", "NULL"};
  EXPECT_EQ(BEDLOAD::read_coeffs("flow test", model, fraction, 3, values),
            "keyword 'flow test' seed must be an integer, got '7.5'");
  const char *out_of_range[] = {"1", "101", "NULL"};
  EXPECT_EQ(BEDLOAD::read_coeffs("flow test", model, out_of_range, 3, values),
            "keyword 'flow test' seed must be a number from 1 to 100, got '101'");
  const char *bad_variable[] = {"1", "5", "U"};
  EXPECT_EQ(BEDLOAD::read_coeffs("flow test", model, bad_variable, 3, values),
            "keyword 'flow test' needs v_name or NULL for each component, got U");
}

TEST(SubModels, LooksLikeIntegerAcceptsDigitsWithASignOnly)
{
  for (const char *yes : {"0", "+12", "-3", "99999999999999999999"})
    EXPECT_TRUE(BEDLOAD::looks_like_integer(yes)) << yes;
  for (const char *no : {"", "+", "1.0", "1e3", "nan", " 1", "0x10"})
    EXPECT_FALSE(BEDLOAD::looks_like_integer(no)) << no;
}

// Unit tests of the BEDLOAD physics kernels (src/USER-BEDLOAD/bedload_kernels.h): the same
// inline functions fix bedload/drag calls. Tolerances are stated per test.
#include "bedload_kernels.h"

#include <gtest/gtest.h>

#include <cmath>

using BEDLOAD::Vec3;

namespace {
constexpr double kRoundoff = 1e-13;    // relative, for closed forms evaluated two ways

// reference material (doc/model.md, section 5, CGS)
constexpr double kD = 0.5, kRho = 1.0, kNu = 0.01;

// phi_n(z) = sum_k (-z)^k / (k+n)!, summed in long double below z = 1 (no cancellation),
// closed form above
long double phi_series(long double z, int n)
{
  long double term = 1.0L, sum = 0.0L;
  for (int k = 1; k <= n; k++) term /= k;
  for (int k = 0; k < 40; k++) {
    sum += term;
    term *= -z / (k + n + 1);
  }
  return sum;
}
long double phi1_reference(long double z)
{
  return z < 1 ? phi_series(z, 1) : (1.0L - expl(-z)) / z;
}
long double phi2_reference(long double z)
{
  return z < 1 ? phi_series(z, 2) : (z - 1.0L + expl(-z)) / (z * z);
}
}    // namespace

TEST(SphereGeometry, VolumeAndArea)
{
  EXPECT_NEAR(BEDLOAD::sphere_volume(2.0), 4.0 / 3.0 * M_PI, kRoundoff);
  EXPECT_NEAR(BEDLOAD::sphere_projected_area(2.0), M_PI, kRoundoff);
}

TEST(DragLaw, StokesLimitIsThreePiRhoNuD)
{
  const BEDLOAD::DragLaw stokes{0.0, 24.0};
  for (double speed : {0.0, 1e-3, 1.0, 100.0})
    EXPECT_NEAR(BEDLOAD::drag_beta(speed, kD, kRho, kNu, stokes), 3.0 * M_PI * kRho * kNu * kD,
                kRoundoff);
}

TEST(DragLaw, BetaTimesSlipEqualsHalfRhoACdSlipSquared)
{
  const BEDLOAD::DragLaw law;    // 0.4 + 24/Re
  for (double speed : {1e-4, 0.1, 3.0, 50.0, 400.0}) {
    const double re = BEDLOAD::particle_reynolds(speed, kD, kNu);
    const double cd = BEDLOAD::drag_coefficient_cd(re, law);
    const double expected = 0.5 * kRho * M_PI / 4 * kD * kD * cd * speed * speed;
    EXPECT_NEAR(BEDLOAD::drag_beta(speed, kD, kRho, kNu, law) * speed, expected, 1e-12 * expected);
  }
}

TEST(DragLaw, ForceIsAlongSlipAndFiniteAtZeroSlip)
{
  const BEDLOAD::DragLaw law;
  const Vec3 slip(3.0, -4.0, 0.0);
  const Vec3 force = BEDLOAD::drag_force(slip, kD, kRho, kNu, law);
  EXPECT_NEAR(force.normalized().dot(slip.normalized()), 1.0, kRoundoff);
  EXPECT_EQ(BEDLOAD::drag_force(Vec3::Zero(), kD, kRho, kNu, law), Vec3::Zero());
  EXPECT_GT(BEDLOAD::drag_beta(0.0, kD, kRho, kNu, law), 0.0);
}

TEST(DragLaw, FoldedCoefficientsGiveHalfRhoACdSpeed)
{
  // the per-run folded form fix bedload/drag loops with, against 0.5 rho (pi/4) d^2 C_D |w|
  for (const BEDLOAD::DragLaw law :
       {BEDLOAD::DragLaw{}, BEDLOAD::DragLaw{0.0, 24.0}, BEDLOAD::DragLaw{1.1, 0.0}}) {
    const BEDLOAD::DragBetaCoeffs coeffs = BEDLOAD::drag_beta_coeffs(kRho, kNu, law);
    for (double d : {0.01, kD, 3.0})
      for (double speed : {0.0, 1e-3, 2.0, 300.0}) {
        const double expected =
            0.5 * kRho * M_PI / 4 * d * d * (law.cd_inf * speed + law.c_re * kNu / d);
        EXPECT_NEAR(BEDLOAD::drag_beta(speed, d, coeffs), expected, 1e-14 * expected)
            << "d = " << d << ", |w| = " << speed;
      }
  }
}

TEST(DragLaw, NewtonRegimeCoefficientTendsToCdInf)
{
  const BEDLOAD::DragLaw law;
  EXPECT_NEAR(BEDLOAD::drag_coefficient_cd(1e9, law), 0.4, 1e-7);
}

TEST(LogLaw, MatchesRoughWallFormAndVanishesBelowKs30)
{
  BEDLOAD::LogLaw law;
  law.ustar = 9.4;
  law.ks = kD;
  law.datum = 1.0;
  // U/u* = 8.5 + ln(y/ks)/kappa  (doc/model.md: the same law; 8.5 stands for ln(30)/0.4 = 8.503)
  for (double y : {0.05, 0.5, 2.0, 10.0}) {
    const double expected = law.ustar * (std::log(30.0) / 0.4 + std::log(y / law.ks) / 0.4);
    EXPECT_NEAR(BEDLOAD::log_law_velocity(law.datum + y, law), expected, 1e-12 * expected);
  }
  EXPECT_NEAR(BEDLOAD::log_law_velocity(law.datum + law.ks, law) / law.ustar, 8.5, 0.01);
  EXPECT_EQ(BEDLOAD::log_law_velocity(law.datum + law.ks / 30.0, law), 0.0);
  EXPECT_EQ(BEDLOAD::log_law_velocity(law.datum, law), 0.0);
  EXPECT_EQ(BEDLOAD::log_law_velocity(law.datum - 3.0, law), 0.0);
  // continuous at ks/30: U -> 0 from above
  EXPECT_LT(BEDLOAD::log_law_velocity(law.datum + law.ks / 30.0 * (1 + 1e-9), law), 1e-7);
}

TEST(ExponentialIntegrator, PhiFunctionsMatchLongDoubleAcrossSeriesSwitch)
{
  for (double z : {1e-12, 1e-6, 1e-3, 9.999e-3, 1e-2, 1.0001e-2, 0.1, 1.0, 10.0, 1e3, 1e8}) {
    // the closed form just above the switch loses ~2 digits to cancellation: 1e-14 relative
    EXPECT_NEAR(BEDLOAD::phi1(z), (double) phi1_reference(z), 1e-14) << "z = " << z;
    EXPECT_NEAR(BEDLOAD::phi2(z), (double) phi2_reference(z), 1e-14) << "z = " << z;
  }
  EXPECT_EQ(BEDLOAD::phi1(0.0), 1.0);
  EXPECT_EQ(BEDLOAD::phi2(0.0), 0.5);
}

TEST(ExponentialIntegrator, ExactSolutionOfLinearRelaxation)
{
  // du/dt = a + lambda (U - u): u(t) = u_eq + (u0 - u_eq) exp(-lambda t), u_eq = U + a/lambda
  const Vec3 u0(1.0, -2.0, 0.5), accel(0.0, -600.0, 0.0), flow(120.0, 0.0, 0.0);
  for (double lambda : {1e-3, 0.7, 25.0, 4e3}) {
    for (double t : {1e-4, 0.01, 0.3}) {
      const Vec3 u_eq = flow + accel / lambda;
      const Vec3 expected_u = u_eq + (u0 - u_eq) * std::exp(-lambda * t);
      const Vec3 expected_x = u_eq * t + (u0 - u_eq) * (-std::expm1(-lambda * t) / lambda);
      const Vec3 u = BEDLOAD::relaxed_velocity(u0, accel, flow, lambda, t);
      const Vec3 x = BEDLOAD::relaxed_displacement(u0, accel, flow, lambda, t);
      // the reference itself cancels when u_eq is large: scale by |u_eq|
      EXPECT_LT((u - expected_u).norm(), 1e-13 * (1.0 + u_eq.norm()));
      EXPECT_LT((x - expected_x).norm(), 1e-13 * (1.0 + u_eq.norm() * t));
    }
  }
}

TEST(ExponentialIntegrator, TwoHalfStepsEqualOneFullStep)
{
  // constant coefficients: the update is the exact flow, so it composes
  const Vec3 u0(5.0, 3.0, -1.0), accel(0.0, -588.0, 0.0), flow(90.0, 0.0, 0.0);
  const double lambda = 37.0, dt = 0.02;
  const Vec3 full = BEDLOAD::relaxed_velocity(u0, accel, flow, lambda, dt);
  const Vec3 half = BEDLOAD::relaxed_velocity(u0, accel, flow, lambda, dt / 2);
  const Vec3 twice = BEDLOAD::relaxed_velocity(half, accel, flow, lambda, dt / 2);
  EXPECT_LT((full - twice).norm(), kRoundoff * full.norm());
}

TEST(ExponentialIntegrator, DisplacementIsIntegralOfVelocity)
{
  const Vec3 u0(2.0, 1.0, 0.0), accel(0.0, -100.0, 0.0), flow(30.0, 0.0, 0.0);
  const double lambda = 12.0, t = 0.05, eps = 1e-6;
  const Vec3 derivative = (BEDLOAD::relaxed_displacement(u0, accel, flow, lambda, t + eps) -
                           BEDLOAD::relaxed_displacement(u0, accel, flow, lambda, t - eps)) /
      (2 * eps);
  const Vec3 velocity = BEDLOAD::relaxed_velocity(u0, accel, flow, lambda, t);
  EXPECT_LT((derivative - velocity).norm(), 1e-6 * velocity.norm());
}

TEST(ExponentialIntegrator, StiffLimitGivesTerminalVelocityWithoutOvershoot)
{
  // response time 1/lambda = 1e-4 h: the update lands on u_eq, never beyond it
  const Vec3 u0(0.0, 0.0, 0.0), accel(0.0, -500.0, 0.0), flow(10.0, 0.0, 0.0);
  const double lambda = 1e4, h = 1.0;
  const Vec3 u_eq = flow + accel / lambda;
  const Vec3 u = BEDLOAD::relaxed_velocity(u0, accel, flow, lambda, h);
  EXPECT_LT((u - u_eq).norm(), 1e-12 * u_eq.norm());
  const Vec3 x = BEDLOAD::relaxed_displacement(u0, accel, flow, lambda, h);
  EXPECT_LT((x - (u_eq * h - (u_eq - u0) / lambda)).norm(), 1e-12 * x.norm());
}

TEST(ExponentialIntegrator, NoDragIsConstantAccelerationMotion)
{
  const Vec3 u0(1.0, 2.0, 3.0), accel(0.0, -980.0, 0.0), flow(50.0, 0.0, 0.0);
  const double h = 0.01;
  EXPECT_LT((BEDLOAD::relaxed_velocity(u0, accel, flow, 0.0, h) - (u0 + accel * h)).norm(),
            kRoundoff);
  EXPECT_LT(
      (BEDLOAD::relaxed_displacement(u0, accel, flow, 0.0, h) - (u0 * h + 0.5 * accel * h * h))
          .norm(),
      kRoundoff);
}

TEST(ExponentialIntegrator, SharedExponentialMatchesSeparatePhiFunctions)
{
  // phi1(z/2) and phi2(z) from one expm1(-z/2), on both sides of the series switch
  for (double z : {0.0, 1e-8, 1e-3, 9.999e-3, 1e-2, 1.0001e-2, 1.9999e-2, 2e-2, 0.3, 1.0, 7.0, 60.0,
                   1e3, 1e8}) {
    double phi1_half, phi2_full;
    BEDLOAD::phi1_half_phi2(z, phi1_half, phi2_full);
    EXPECT_NEAR(phi1_half, (double) phi1_reference(0.5L * z), 1e-15) << "z = " << z;
    // e (2 + e) rounds once more than expm1(-z) where z + expm1(-z) cancels (z just
    // above the switch): 3e-14 there, against 1e-14 for phi2 alone
    EXPECT_NEAR(phi2_full, (double) phi2_reference(z), 3e-14) << "z = " << z;
  }
}

TEST(ExponentialIntegrator, FirstHalfStepIsDisplacementOverHAndVelocityOverHalfH)
{
  const Vec3 u0(4.0, -1.5, 0.25), accel(0.0, -588.0, 0.0), flow(80.0, 0.0, 0.0);
  for (double lambda : {0.0, 1e-3, 0.4, 30.0, 2e3, 1e6}) {
    const double h = 0.004;
    Vec3 displacement, half_velocity;
    BEDLOAD::relaxed_first_half(u0, accel, flow, lambda, h, displacement, half_velocity);
    const Vec3 x = BEDLOAD::relaxed_displacement(u0, accel, flow, lambda, h);
    const Vec3 u = BEDLOAD::relaxed_velocity(u0, accel, flow, lambda, h / 2);
    EXPECT_LT((displacement - x).norm(), kRoundoff * (1.0 + x.norm())) << "lambda = " << lambda;
    EXPECT_LT((half_velocity - u).norm(), kRoundoff * (1.0 + u.norm())) << "lambda = " << lambda;
  }
}

// Unit tests of the bed kernels (rebound, swept contact, bed geometry) that
// fix bedload/wall calls. Tolerances are stated per test.
#include "bedload_bed.h"
#include "bedload_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using BEDLOAD::Vec3;

namespace {
constexpr double kRoundoff = 1e-14;
}

TEST(Rebound, FlatBedIsExactlyEuMinusFv)
{
  const Vec3 up(0.0, 1.0, 0.0);
  for (double e : {0.0, 0.55, 0.7, 1.0})
    for (double f : {0.0, 0.4, 1.0}) {
      const Vec3 out = BEDLOAD::rebound(Vec3(31.0, -17.0, 0.0), up, e, f);
      EXPECT_EQ(out[0], e * 31.0);
      EXPECT_EQ(out[1], f * 17.0);
      EXPECT_EQ(out[2], 0.0);
    }
}

TEST(Rebound, VectorKernelEqualsMatrixOfEq3OverAngles)
{
  const double e = 0.7, f = 0.4;
  for (int i = -89; i <= 89; i += 2) {
    const double alpha = i * M_PI / 180.0;
    const Vec3 n(-std::sin(alpha), std::cos(alpha), 0.0);    // normal of a plane at alpha
    const Eigen::Matrix2d xi = BEDLOAD::rebound_matrix(alpha, e, f);
    for (const Eigen::Vector2d &v : {Eigen::Vector2d(50.0, -20.0), Eigen::Vector2d(-3.0, -40.0)}) {
      const Vec3 out = BEDLOAD::rebound(Vec3(v[0], v[1], 0.0), n, e, f);
      const Eigen::Vector2d expected = xi * v;
      EXPECT_NEAR(out[0], expected[0], kRoundoff * 100) << "alpha " << i;
      EXPECT_NEAR(out[1], expected[1], kRoundoff * 100) << "alpha " << i;
    }
  }
}

TEST(Rebound, KineticEnergyNeverIncreases)
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), coeff(0.0, 1.0);
  for (int trial = 0; trial < 10000; trial++) {
    const Vec3 v(100 * unit(rng), 100 * unit(rng), 100 * unit(rng));
    const Vec3 n = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    const Vec3 out = BEDLOAD::rebound(v, n, coeff(rng), coeff(rng));
    EXPECT_LE(out.squaredNorm(), v.squaredNorm() * (1 + 1e-15));
  }
}

TEST(SweptContact, MatchesExactLinearMotionContact)
{
  // a grain on a straight line; the contact point is where |x(tau) - c| = R exactly
  const Vec3 centre(0.0, 0.0, 0.0);
  const double reach = 0.5;
  for (double offset : {-0.45, -0.2, 0.0, 0.1, 0.3, 0.49}) {
    const Vec3 x0(offset - 0.3, 1.2, 0.0), x1(0.5 * offset, 0.2, 0.0);    // x1 inside
    const double tau = BEDLOAD::swept_sphere_contact(x0, x1, centre, reach);
    ASSERT_GT(tau, 0.0);
    ASSERT_LE(tau, 1.0);
    const Vec3 at = x0 + tau * (x1 - x0);
    EXPECT_NEAR((at - centre).norm(), reach, kRoundoff);
    // and it is the first crossing: just before, the grain is outside
    EXPECT_GT((x0 + (tau - 1e-6) * (x1 - x0) - centre).norm(), reach);
  }
}

TEST(SweptContact, StartInsideSeparatingAndMissing)
{
  const Vec3 c = Vec3::Zero();
  EXPECT_EQ(BEDLOAD::swept_sphere_contact(Vec3(0, 0.4, 0), Vec3(0, 0.3, 0), c, 0.5), 0.0);
  EXPECT_LT(BEDLOAD::swept_sphere_contact(Vec3(0, 0.4, 0), Vec3(0, 0.45, 0), c, 0.5), 0.0);
  EXPECT_LT(BEDLOAD::swept_sphere_contact(Vec3(-2, 0.6, 0), Vec3(2, 0.6, 0), c, 0.5), 0.0);
  EXPECT_LT(BEDLOAD::swept_sphere_contact(Vec3(0, 2, 0), Vec3(0, 1, 0), c, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(BEDLOAD::swept_plane_contact(1.0, -1.0, 0.0), 0.5);
  EXPECT_EQ(BEDLOAD::swept_plane_contact(-0.1, -0.2, 0.0), 0.0);
  EXPECT_LT(BEDLOAD::swept_plane_contact(1.0, 2.0, 0.0), 0.0);
}

TEST(BedRow, FastGrainFindsItsFirstContactAcrossSeveralSpacings)
{
  const double d = 0.5;
  BEDLOAD::BedRow row(0.0, d, 0.0, d / 2, std::vector<double>(40, 0.0));
  // moves 6 spacings in one step along a line that dips into the bed
  const Vec3 x0(0.1, 0.9, 0.0), x1(3.1, 0.2, 0.0);
  const BEDLOAD::BedContact contact = row.first_contact(x0, x1, d / 2);
  ASSERT_TRUE(contact.found());
  const Vec3 at = x0 + contact.tau * (x1 - x0);
  EXPECT_NEAR((at - contact.centre).norm(), d, kRoundoff);
  // no bed grain is touched earlier along the chord
  for (long k = -2; k < 12; k++) {
    const double tau = BEDLOAD::swept_sphere_contact(x0, x1, row.centre(k), d);
    if (tau >= 0.0) { EXPECT_GE(tau, contact.tau); }
  }
  EXPECT_NEAR(contact.normal.norm(), 1.0, kRoundoff);
}

TEST(BedRow, PeriodicCentresAndEnvelope)
{
  const double d = 0.5;
  BEDLOAD::BedRow row(0.0, d, 1.0, d / 2, {0.0, 0.1, -0.2, 0.05});
  EXPECT_EQ(row.centre(4)[1], row.centre(0)[1]);
  EXPECT_EQ(row.centre(-1)[1], row.centre(3)[1]);
  EXPECT_DOUBLE_EQ(row.centre(-1)[0], -d);
  BEDLOAD::BedRow regular(0.0, d, 0.0, d / 2, std::vector<double>(8, 0.0));
  // on top of a bed grain the centre of a resting equal grain is d above its centre
  EXPECT_NEAR(regular.surface(1.0, d / 2).height, d, kRoundoff);
  // in the pocket between two touching grains: sqrt(d^2 - (d/2)^2) = 0.866 d
  EXPECT_NEAR(regular.surface(0.25, d / 2).height, std::sqrt(0.75) * d, kRoundoff);
  const BEDLOAD::BedSurface side = regular.surface(0.1, d / 2);
  EXPECT_NEAR(side.normal.norm(), 1.0, kRoundoff);
  EXPECT_GT(side.normal[0], 0.0);    // right of the grain at x = 0: normal leans downstream
}

TEST(RandomBed, ReproducibleWithStandardDeviationSigma)
{
  const long n = 20000;
  const double sigma = 0.5 / 3.0;
  const std::vector<double> a = BEDLOAD::random_bed_heights(n, sigma, 2024);
  const std::vector<double> b = BEDLOAD::random_bed_heights(n, sigma, 2024);
  const std::vector<double> other = BEDLOAD::random_bed_heights(n, sigma, 2025);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  double mean = 0.0, var = 0.0;
  for (double h : a) mean += h / n;
  for (double h : a) var += (h - mean) * (h - mean) / (n - 1);
  // sampling errors: mean sigma/sqrt(n), standard deviation sigma/sqrt(2n); 4 of them
  EXPECT_LT(std::fabs(mean), 4 * sigma / std::sqrt(n));
  EXPECT_LT(std::fabs(std::sqrt(var) - sigma), 4 * sigma / std::sqrt(2.0 * n));
}

TEST(Collision, VectorFormEqualsMatrixOfEq4ForEqualGrainsOverAngles)
{
  const double e_p = 0.8, f_p = 0.8;
  for (int k = -80; k <= 80; k += 4) {
    const double phi = k * M_PI / 180.0;
    // contact plane inclined at phi: normal n = (-sin phi, cos phi) from grain 2 to grain 1
    const Vec3 n(-std::sin(phi), std::cos(phi), 0.0);
    const Eigen::Vector4d before(30.0, -5.0, -10.0, 12.0);    // u1 v1 u2 v2
    const Vec3 v1(before[0], before[1], 0.0), v2(before[2], before[3], 0.0);
    const Vec3 dv1 = BEDLOAD::collision_dv1(v1 - v2, n, 1.0, 1.0, e_p, f_p);
    const Eigen::Vector4d expected = BEDLOAD::collision_matrix(phi, e_p, f_p) * before;
    EXPECT_NEAR(v1[0] + dv1[0], expected[0], 1e-12) << k;
    EXPECT_NEAR(v1[1] + dv1[1], expected[1], 1e-12) << k;
    EXPECT_NEAR(v2[0] - dv1[0], expected[2], 1e-12) << k;
    EXPECT_NEAR(v2[1] - dv1[1], expected[3], 1e-12) << k;
  }
}

TEST(Collision, RestitutionRatiosMomentumAndEnergyWithUnequalMasses)
{
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), coeff(0.0, 1.0), mass(0.1, 10.0);
  for (int trial = 0; trial < 2000; trial++) {
    const double m1 = mass(rng), m2 = mass(rng), e_p = coeff(rng), f_p = coeff(rng);
    const Vec3 v1(50 * unit(rng), 50 * unit(rng), 50 * unit(rng));
    const Vec3 v2(50 * unit(rng), 50 * unit(rng), 50 * unit(rng));
    const Vec3 n = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    const Vec3 dv1 = BEDLOAD::collision_dv1(v1 - v2, n, m1, m2, e_p, f_p);
    const Vec3 v1p = v1 + dv1, v2p = v2 - (m1 / m2) * dv1;
    const Vec3 w = v1 - v2, wp = v1p - v2p;
    const double wn = w.dot(n), wpn = wp.dot(n);
    EXPECT_NEAR(wpn, -f_p * wn, 1e-11 * (1 + std::fabs(wn)));
    EXPECT_LT((wp - wpn * n - e_p * (w - wn * n)).norm(), 1e-11 * (1 + w.norm()));
    EXPECT_LT((m1 * v1p + m2 * v2p - m1 * v1 - m2 * v2).norm(), 1e-11 * (m1 + m2) * 50);
    const double ke = m1 * v1.squaredNorm() + m2 * v2.squaredNorm();
    EXPECT_LE(m1 * v1p.squaredNorm() + m2 * v2p.squaredNorm(), ke * (1 + 1e-12));
  }
}

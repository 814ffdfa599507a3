// Unit tests of the convergence measures fix bedload/converge applies to block
// estimates of p(y) and u_p(y). Hand-computed values; tolerance 1e-14 (round-off).
#include "bedload_convergence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {
constexpr double kRoundoff = 1e-14;
}

TEST(PdfChange, IsTheL1DistanceOfTheNormalisedHistograms)
{
  const std::vector<double> a{1.0, 2.0, 1.0, 0.0};    // 1/4 1/2 1/4 0
  const std::vector<double> b{0.0, 4.0, 2.0, 2.0};    // 0 1/2 1/4 1/4
  EXPECT_NEAR(BEDLOAD::pdf_l1_change(a.data(), b.data(), 4), 0.5, kRoundoff);
  EXPECT_NEAR(BEDLOAD::pdf_l1_change(b.data(), a.data(), 4), 0.5, kRoundoff);
}

TEST(PdfChange, IgnoresTheScaleOfTheCounts)
{
  const std::vector<double> a{3.0, 1.0, 0.5};
  const std::vector<double> scaled{30.0, 10.0, 5.0};
  EXPECT_NEAR(BEDLOAD::pdf_l1_change(a.data(), scaled.data(), 3), 0.0, kRoundoff);
}

TEST(PdfChange, DisjointIsTwoAndEmptyCasesAreDefined)
{
  const std::vector<double> a{1.0, 0.0}, b{0.0, 5.0}, empty{0.0, 0.0};
  EXPECT_NEAR(BEDLOAD::pdf_l1_change(a.data(), b.data(), 2), 2.0, kRoundoff);
  EXPECT_EQ(BEDLOAD::pdf_l1_change(empty.data(), empty.data(), 2), 0.0);
  EXPECT_EQ(BEDLOAD::pdf_l1_change(a.data(), empty.data(), 2), 2.0);
}

TEST(ProfileChange, IsWeightedByWhereTheGrainsAre)
{
  // bins 0 and 1 hold grains (weights 3 and 1); bin 2 has none and must not count
  const std::vector<double> u_new{10.0, 20.0, 999.0}, u_old{9.0, 22.0, -5.0};
  const std::vector<double> weight{3.0, 1.0, 0.0};
  // (3*1 + 1*2) / (3*10 + 1*20) = 5/50
  EXPECT_NEAR(BEDLOAD::weighted_profile_change(u_new.data(), u_old.data(), weight.data(), 3), 0.1,
              kRoundoff);
}

TEST(ProfileChange, UnchangedIsZeroAndZeroProfileThatChangedIsInfinite)
{
  const std::vector<double> u{1.0, -2.0}, w{1.0, 1.0}, zero{0.0, 0.0};
  EXPECT_EQ(BEDLOAD::weighted_profile_change(u.data(), u.data(), w.data(), 2), 0.0);
  EXPECT_EQ(BEDLOAD::weighted_profile_change(zero.data(), zero.data(), w.data(), 2), 0.0);
  EXPECT_TRUE(std::isinf(BEDLOAD::weighted_profile_change(zero.data(), u.data(), w.data(), 2)));
  EXPECT_EQ(BEDLOAD::weighted_profile_change(u.data(), zero.data(), zero.data(), 2), 0.0);
}

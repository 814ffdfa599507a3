// Unit tests of the bed's step kernel (bedload_wall_step.h) that fix bedload/wall calls for
// every grain, over the flat and the regular bed. Tolerances are stated per test.
#include "bedload_bed_models.h"
#include "bedload_wall_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using BEDLOAD::Vec3;

namespace {
constexpr double kRoundoff = 1e-13;    // relative, for a few operations in double precision

// Records the kernel's calls out, as fix bedload/wall's statistics would.
struct Recorder {
  double rest = 0.0;
  struct Contact {
    double time;
    Vec3 at, normal, v_in, v_out;
  };
  struct Hop {
    double time, x_start, length, height, duration;
  };
  std::vector<Contact> contacts;
  std::vector<Hop> hops;
  double rest_speed() const { return rest; }
  double unwrapped(double x) const { return x; }
  void contact(double time, const Vec3 &at, const Vec3 &n, const Vec3 &v_in, const Vec3 &v_out)
  {
    contacts.push_back({time, at, n, v_in, v_out});
  }
  void hop(double time, double x_start, double length, double height, double duration)
  {
    hops.push_back({time, x_start, length, height, duration});
  }
};

BEDLOAD::BedRules rules(double e, double f)
{
  BEDLOAD::BedRules r;
  r.e = e;
  r.f = f;
  r.plane = 0.0;
  r.max_contacts = 10;
  return r;
}

// a grain moving with constant velocity v from x0 over dt (no smooth forces: delta = 0)
BEDLOAD::BedGrain grain(const Vec3 &x0, const Vec3 &v, double dt, double radius, int state)
{
  BEDLOAD::BedGrain g;
  g.radius = radius;
  g.x0 = x0;
  g.v0 = v;
  g.x1 = x0 + dt * v;
  g.vh = v;
  g.state = state;
  return g;
}
}    // namespace

TEST(BedStep, FlatBedImpactIsTheReboundOfEq3AtTheContactTime)
{
  const BEDLOAD::BedPlane bed(0.0);
  const double r = 0.25, dt = 0.01;
  const Vec3 v(30.0, -40.0, 0.0);
  // centre 0.1 above touching height: contact after 0.1 / 40 s = 0.25 dt
  BEDLOAD::BedGrain g = grain(Vec3(1.0, r + 0.1, 0.0), v, dt, r, BEDLOAD::GRAIN_HOPPING);
  g.hop_x = 0.2;
  g.hop_time = -0.5;
  g.hop_max = 0.8;
  Recorder rec;
  BEDLOAD::bed_step(bed, rules(0.7, 0.4), 0.0, dt, g, rec);
  ASSERT_EQ(rec.contacts.size(), 1u);
  const double s = 0.25;
  EXPECT_NEAR(rec.contacts[0].time, s * dt, kRoundoff * dt);
  EXPECT_NEAR(rec.contacts[0].at[1], r, kRoundoff);
  const Vec3 out(0.7 * 30.0, 0.4 * 40.0, 0.0);
  EXPECT_LT((rec.contacts[0].v_out - out).norm(), kRoundoff * out.norm());
  // the hop that ended: from x 0.2 at t -0.5, as high as 0.8
  ASSERT_EQ(rec.hops.size(), 1u);
  EXPECT_NEAR(rec.hops[0].length, 1.0 + s * dt * 30.0 - 0.2, kRoundoff);
  EXPECT_DOUBLE_EQ(rec.hops[0].height, 0.8);
  EXPECT_NEAR(rec.hops[0].duration, s * dt + 0.5, kRoundoff);
  // the rest of the step with the rebound velocity, a new hop from the contact
  const Vec3 end = rec.contacts[0].at + (1.0 - s) * dt * out;
  EXPECT_LT((g.x1 - end).norm(), kRoundoff);
  EXPECT_LT((g.vh - out).norm(), kRoundoff * out.norm());
  EXPECT_EQ(g.state, BEDLOAD::GRAIN_HOPPING);
  EXPECT_EQ(g.contacts, 1);
  EXPECT_NEAR(g.hop_time, s * dt, kRoundoff * dt);
  EXPECT_NEAR(g.hop_x, rec.contacts[0].at[0], kRoundoff);
  EXPECT_NEAR(g.hop_max, end[1], kRoundoff);
  EXPECT_FALSE(g.projected);
}

TEST(BedStep, GrainClearOfTheBedIsLeftAsTheDragFixLeftIt)
{
  const BEDLOAD::BedRow bed(0.25, 0.5, 0.0, 0.25, std::vector<double>(20, 0.0));
  BEDLOAD::BedGrain g =
      grain(Vec3(2.0, 3.0, 0.0), Vec3(10.0, 5.0, 0.0), 0.01, 0.25, BEDLOAD::GRAIN_HOPPING);
  g.hop_max = 1.0;
  const Vec3 x1 = g.x1, vh = g.vh;
  Recorder rec;
  BEDLOAD::bed_step(bed, rules(0.7, 0.4), 0.0, 0.01, g, rec);
  EXPECT_FALSE(g.moved);
  EXPECT_EQ(g.x1, x1);
  EXPECT_EQ(g.vh, vh);
  EXPECT_TRUE(rec.contacts.empty());
  EXPECT_DOUBLE_EQ(g.hop_max, x1[1]);    // higher than the hop's 1.0 so far
}

TEST(BedStep, SlowImpactRestsOnTheSurfaceWithoutNormalVelocity)
{
  const BEDLOAD::BedPlane bed(0.0);
  const double r = 0.25, dt = 0.01;
  BEDLOAD::BedGrain g =
      grain(Vec3(0.0, r + 0.001, 0.0), Vec3(5.0, -0.2, 0.0), dt, r, BEDLOAD::GRAIN_HOPPING);
  Recorder rec;
  rec.rest = 1.0;    // f |v_n| = 0.08 < 1: rests
  BEDLOAD::bed_step(bed, rules(0.7, 0.4), 0.0, dt, g, rec);
  EXPECT_EQ(g.state, BEDLOAD::GRAIN_RESTING);
  EXPECT_NEAR(g.x1[1], r, kRoundoff);
  EXPECT_DOUBLE_EQ(g.vh[1], 0.0);
  EXPECT_GT(g.vh[0], 0.0);    // slides on with its tangential rebound
  EXPECT_EQ(rec.contacts.size(), 1u);
}

TEST(BedStep, RestingGrainLiftsOffWhenItsMotionLeavesTheBed)
{
  const BEDLOAD::BedPlane bed(0.0);
  const double r = 0.25, dt = 0.01;
  BEDLOAD::BedGrain g =
      grain(Vec3(1.5, r, 0.0), Vec3(2.0, 3.0, 0.0), dt, r, BEDLOAD::GRAIN_RESTING);
  Recorder rec;
  BEDLOAD::bed_step(bed, rules(0.7, 0.4), 4.0, dt, g, rec);
  EXPECT_EQ(g.state, BEDLOAD::GRAIN_HOPPING);
  EXPECT_DOUBLE_EQ(g.hop_x, 1.5);
  EXPECT_DOUBLE_EQ(g.hop_time, 4.0);
  EXPECT_TRUE(rec.contacts.empty());
}

TEST(BedStep, ReboundOffABedGrainUsesTheNormalFromItsCentre)
{
  // bed grains of diameter 0.5 at x = 0.25 + 0.5 k on the plane y = 0; a grain of the same
  // size falls onto the crest of the grain at x = 2.75 (normal straight up) and one falls
  // beside it, onto its flank
  const BEDLOAD::BedRow bed(0.25, 0.5, 0.0, 0.25, std::vector<double>(20, 0.0));
  const double dt = 0.01;
  for (double offset : {0.0, 0.2}) {
    BEDLOAD::BedGrain g = grain(Vec3(2.75 + offset, 0.6, 0.0), Vec3(0.0, -50.0, 0.0), dt, 0.25,
                                BEDLOAD::GRAIN_AIRBORNE);
    Recorder rec;
    BEDLOAD::bed_step(bed, rules(0.7, 0.4), 0.0, dt, g, rec);
    ASSERT_GE(rec.contacts.size(), 1u) << offset;
    const Recorder::Contact &c = rec.contacts[0];
    const Vec3 expected_normal = (c.at - Vec3(2.75, 0.0, 0.0)).normalized();
    EXPECT_LT((c.normal - expected_normal).norm(), 1e-12) << offset;
    EXPECT_NEAR((c.at - Vec3(2.75, 0.0, 0.0)).norm(), 0.5, 1e-12) << offset;
    EXPECT_LT((c.v_out - BEDLOAD::rebound(c.v_in, c.normal, 0.7, 0.4)).norm(), 1e-12) << offset;
    // never inside a bed grain at the end of the step
    for (long k = 0; k < 20; k++)
      EXPECT_GE((g.x1 - bed.centre(k)).norm(), 0.5 * (1.0 - 1e-9)) << offset;
  }
}

TEST(BedStep, ContactsPerStepAreBoundedAndTheGrainEndsOnTheBed)
{
  // a fast grain skimming a regular bed: at most max_contacts rebounds, never inside
  const BEDLOAD::BedRow bed(0.25, 0.5, 0.0, 0.25, std::vector<double>(40, 0.0));
  BEDLOAD::BedRules few = rules(1.0, 1.0);
  few.max_contacts = 2;
  BEDLOAD::BedGrain g =
      grain(Vec3(1.0, 0.52, 0.0), Vec3(800.0, -30.0, 0.0), 0.01, 0.25, BEDLOAD::GRAIN_HOPPING);
  Recorder rec;
  BEDLOAD::bed_step(bed, few, 0.0, 0.01, g, rec);
  EXPECT_LE(g.contacts, 2);
  EXPECT_EQ(static_cast<int>(rec.contacts.size()), g.contacts);
  const BEDLOAD::BedSurface surface = bed.surface(g.x1[0], 0.25);
  EXPECT_GE(g.x1[1], surface.height - 1e-9);
}

TEST(BedStep, EveryReboundKeepsOrLosesKineticEnergy)
{
  const BEDLOAD::BedRow bed(0.25, 0.5, 0.0, 0.25, std::vector<double>(40, 0.0));
  for (double angle = -80.0; angle <= -10.0; angle += 7.0) {
    const double a = angle * BEDLOAD::kPi / 180.0;
    BEDLOAD::BedGrain g = grain(Vec3(3.1, 0.55, 0.0), 60.0 * Vec3(std::cos(a), std::sin(a), 0.0),
                                0.01, 0.25, BEDLOAD::GRAIN_HOPPING);
    Recorder rec;
    BEDLOAD::bed_step(bed, rules(0.7, 0.4), 0.0, 0.01, g, rec);
    for (const Recorder::Contact &c : rec.contacts)
      EXPECT_LE(c.v_out.squaredNorm(), c.v_in.squaredNorm() * (1.0 + kRoundoff)) << angle;
  }
}

TEST(BedModels, TableNamesCoefficientsAndTraits)
{
  const BEDLOAD::SubModelInfo *models = BEDLOAD::bed_models();
  ASSERT_EQ(BEDLOAD::BED_MODEL_COUNT, 3);
  EXPECT_EQ(BEDLOAD::model_names(models, BEDLOAD::BED_MODEL_COUNT), "flat, regular or random");
  EXPECT_EQ(BEDLOAD::find_model(models, BEDLOAD::BED_MODEL_COUNT, "random"),
            BEDLOAD::BED_BedRandom);
  EXPECT_EQ(BEDLOAD::find_model(models, BEDLOAD::BED_MODEL_COUNT, "wavy"), -1);
  EXPECT_EQ(models[BEDLOAD::BED_BedRandom].num_coeffs, 1);
  EXPECT_TRUE(models[BEDLOAD::BED_BedRandom].coeffs[0].integer);
  EXPECT_EQ(BEDLOAD::bed_model_names(&BEDLOAD::BedModelTraits::has_grains), "regular and random");
  EXPECT_EQ(BEDLOAD::bed_model_names(&BEDLOAD::BedModelTraits::random_heights), "random");
  EXPECT_FALSE(BEDLOAD::bed_model_traits(BEDLOAD::BED_BedFlat).has_grains);
}

TEST(BedModels, RegularAndRandomBuildTheRowOfTheirSpec)
{
  BEDLOAD::BedSpec spec;
  spec.plane = 0.1;
  spec.diameter = 0.5;
  spec.origin = 0.25;
  spec.length = 10.0;
  spec.count = 20;
  spec.sigma = 0.5 / 3.0;
  spec.coeffs.number[0] = 7;
  const BEDLOAD::BedRow regular =
      BEDLOAD::BedRegular::make(spec, BEDLOAD::BedRegular::heights(spec));
  EXPECT_EQ(regular.count(), 20);
  EXPECT_EQ(regular.centre(3), Vec3(0.25 + 3 * 0.5, 0.1, 0.0));
  const std::vector<double> heights = BEDLOAD::BedRandom::heights(spec);
  EXPECT_EQ(heights, BEDLOAD::random_bed_heights(20, spec.sigma, 7));
  const BEDLOAD::BedRow random = BEDLOAD::BedRandom::make(spec, heights);
  for (long k = 0; k < 20; k++) EXPECT_EQ(random.centre(k)[1], 0.1 + heights[k]);
  EXPECT_EQ(BEDLOAD::BedFlat::make(spec, {}).clear_height(0.25),
            BEDLOAD::BedPlane(0.1).clear_height(0.25));
}

// Unit tests of the blocked half steps of fix bedload/drag (bedload_drag_lanes.h): every
// lane gives bitwise the result of the grain-by-grain kernels (relaxed_first_half, the
// predictor and final passes of relaxed_velocity, Vec3::norm), for every drag law, on
// both sides of the series threshold of phi1 and phi2, in full and partial blocks.
#include "bedload_drag_lanes.h"
#include "bedload_drag_law.h"
#include "bedload_kernels.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>

using BEDLOAD::DragLanes;
using BEDLOAD::kDragLanes;
using BEDLOAD::Vec3;

namespace {

// same bits (so NaN equals NaN of the same payload, and 0.0 differs from -0.0)
bool same_bits(double a, double b)
{
  std::uint64_t bits_a = 0, bits_b = 0;
  std::memcpy(&bits_a, &a, sizeof a);
  std::memcpy(&bits_b, &b, sizeof b);
  return bits_a == bits_b;
}

struct Grain {
  double diameter = 0.0, inv_inertia = 0.0;
  Vec3 accel, u, flow;
};

// grains whose lambda h spans 1e-5 to 1e2: the series, the threshold, the stiff limit
Grain random_grain(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> unit(-1.0, 1.0), log_mass(-6.0, 1.0);
  Grain g;
  g.diameter = 0.5 * (1.0 + 0.9 * unit(rng));
  g.inv_inertia = std::pow(10.0, -log_mass(rng));
  g.accel = Vec3(100.0 * unit(rng), -980.0 + 50.0 * unit(rng), 10.0 * unit(rng));
  g.u = Vec3(40.0 * unit(rng), 20.0 * unit(rng), 5.0 * unit(rng));
  g.flow = Vec3(60.0 * (1.0 + unit(rng)), 0.0, 0.0);
  return g;
}

void load(DragLanes &lanes, int l, const Grain &g)
{
  lanes.diameter[l] = g.diameter;
  lanes.inv_inertia[l] = g.inv_inertia;
  for (int k = 0; k < 3; k++) {
    lanes.accel[k][l] = g.accel[k];
    lanes.u[k][l] = g.u[k];
    lanes.flow[k][l] = g.flow[k];
  }
}

template <class Law> void expect_first_half_bitwise(const Law &law, int n, unsigned seed)
{
  std::mt19937 rng(seed);
  const double h = 7.3e-4;
  Grain grains[kDragLanes];
  DragLanes lanes;
  for (int l = 0; l < n; l++) {
    grains[l] = random_grain(rng);
    load(lanes, l, grains[l]);
  }
  BEDLOAD::first_half_lanes<BEDLOAD::drags<Law>()>(lanes, law, h, n);
  for (int l = 0; l < n; l++) {
    const Grain &g = grains[l];
    const double lambda =
        BEDLOAD::drags<Law>() ? law.beta((g.flow - g.u).norm(), g.diameter) * g.inv_inertia : 0.0;
    Vec3 dx, uh;
    BEDLOAD::relaxed_first_half(g.u, g.accel, g.flow, lambda, h, dx, uh);
    for (int k = 0; k < 3; k++) {
      EXPECT_TRUE(same_bits(lanes.dx[k][l], dx[k])) << "lane " << l << " k " << k;
      EXPECT_TRUE(same_bits(lanes.u[k][l], uh[k])) << "lane " << l << " k " << k;
    }
  }
}

template <class Law> void expect_second_half_bitwise(const Law &law, int n, unsigned seed)
{
  std::mt19937 rng(seed);
  const double h = 0.5 * 7.3e-4;
  Grain grains[kDragLanes];
  DragLanes lanes;
  for (int l = 0; l < n; l++) {
    grains[l] = random_grain(rng);
    load(lanes, l, grains[l]);
  }
  BEDLOAD::second_half_lanes<BEDLOAD::drags<Law>()>(lanes, law, h, n);
  for (int l = 0; l < n; l++) {
    const Grain &g = grains[l];
    Vec3 u1;
    double beta = 0.0;
    if (BEDLOAD::drags<Law>()) {
      beta = law.beta((g.flow - g.u).norm(), g.diameter);
      const Vec3 predicted =
          BEDLOAD::relaxed_velocity(g.u, g.accel, g.flow, beta * g.inv_inertia, h);
      beta = law.beta((g.flow - predicted).norm(), g.diameter);
      u1 = BEDLOAD::relaxed_velocity(g.u, g.accel, g.flow, beta * g.inv_inertia, h);
    } else {
      u1 = g.u + h * g.accel;
    }
    for (int k = 0; k < 3; k++) EXPECT_TRUE(same_bits(lanes.u[k][l], u1[k])) << "lane " << l;
    EXPECT_TRUE(same_bits(lanes.beta[l], beta)) << "lane " << l;
    EXPECT_TRUE(same_bits(lanes.slip_speed[l], (g.flow - u1).norm())) << "lane " << l;
  }
}

BEDLOAD::DragLinear linear_law()
{
  BEDLOAD::DragLinear law;
  law.fold(1.0, 0.01);
  return law;
}

BEDLOAD::DragDallavalle dallavalle_law()
{
  BEDLOAD::DragDallavalle law;
  law.a = 0.63;
  law.b = 4.8;
  law.fold(1.0, 0.01);
  return law;
}

}    // namespace

TEST(DragLanes, BothHalvesAreBitwiseTheGrainByGrainKernels)
{
  for (int n : {1, 3, kDragLanes})
    for (unsigned seed = 1; seed <= 40; seed++) {
      expect_first_half_bitwise(linear_law(), n, seed);
      expect_first_half_bitwise(dallavalle_law(), n, seed);
      expect_first_half_bitwise(BEDLOAD::DragOff(), n, seed);
      expect_second_half_bitwise(linear_law(), n, seed);
      expect_second_half_bitwise(dallavalle_law(), n, seed);
      expect_second_half_bitwise(BEDLOAD::DragOff(), n, seed);
    }
}

TEST(DragLanes, Phi1LanesChooseSeriesOrExponentialAsPhi1)
{
  const double z[kDragLanes] = {0.0, 1e-8, 9.999999e-3, 1e-2, 1.0000001e-2, 0.5, 30.0, 1e3};
  double phi[kDragLanes];
  BEDLOAD::phi1_lanes(z, phi, kDragLanes);
  for (int l = 0; l < kDragLanes; l++)
    EXPECT_TRUE(same_bits(phi[l], BEDLOAD::phi1(z[l]))) << "z = " << z[l];
}

TEST(DragLanes, InertiaLanesGiveTheInertialMassAndSubmergedWeightOfEveryStyle)
{
  const BEDLOAD::FluidInertia fluid = BEDLOAD::fluid_inertia(1.0, 0.5, 980.0);
  const Vec3 weight_accel(0.0, -980.0, 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.1, 1.0);
  DragLanes lanes;
  Vec3 force[kDragLanes];
  for (int l = 0; l < kDragLanes; l++) {
    lanes.diameter[l] = unit(rng);
    lanes.mass[l] = 2.65 * BEDLOAD::sphere_volume(lanes.diameter[l]) * unit(rng);
    force[l] = Vec3(unit(rng), -unit(rng), 0.0);
    for (int k = 0; k < 3; k++) lanes.accel[k][l] = force[l][k];
  }
  BEDLOAD::inertia_lanes<true>(lanes, fluid, weight_accel, kDragLanes);
  for (int l = 0; l < kDragLanes; l++) {
    const double d = lanes.diameter[l], m = lanes.mass[l];
    const double inv = 1.0 / BEDLOAD::inertial_mass(m, d, fluid);
    const Vec3 weight = BEDLOAD::submerged_mass(m, d, fluid) * weight_accel;
    const Vec3 accel = (force[l] + weight) * inv;
    EXPECT_TRUE(same_bits(lanes.inv_inertia[l], inv)) << "lane " << l;
    for (int k = 0; k < 3; k++) {
      EXPECT_TRUE(same_bits(lanes.weight[k][l], weight[k])) << "lane " << l;
      EXPECT_TRUE(same_bits(lanes.accel[k][l], accel[k])) << "lane " << l;
    }
    // the weight is the submerged one: (m - rho V) g, less than m g by the buoyancy
    EXPECT_NEAR(-weight[1], (m - fluid.rho * BEDLOAD::sphere_volume(d)) * 980.0, 1e-12 * m * 980.0);
  }
}

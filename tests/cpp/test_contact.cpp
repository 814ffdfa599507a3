// Unit tests of the contact-solve kernels (src/USER-BEDLOAD/bedload_contact.h) that pair
// bedload/restitution iterates: an isolated pair against Eq. 4, a column resting on a fixed
// grain, the energy of restitution-free iterations, and the rest rule. The Jacobi loop
// below is the style's (apply every contact's increment from the same velocities, masses
// split by contact count), on a handful of grains without LAMMPS.
#include "bedload_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using BEDLOAD::SolveContact;
using BEDLOAD::Vec3;

namespace {
constexpr double kRoundoff = 1e-12;

struct Body {
  Vec3 v;
  double inverse_mass;    // 0: fixed (a frozen grain)
};

struct Link {
  int a, b;
  SolveContact c;
};

double kinetic(const std::vector<Body> &bodies)
{
  double e = 0.0;
  for (const Body &body : bodies)
    if (body.inverse_mass > 0.0) e += 0.5 * body.v.squaredNorm() / body.inverse_mass;
  return e;
}

// set targets and split masses, as the style does before iterating
void prepare(std::vector<Body> &bodies, std::vector<Link> &links, double e_p, double f_p,
             bool restitution)
{
  std::vector<int> count(bodies.size(), 0);
  for (const Link &l : links) {
    count[l.a]++;
    count[l.b]++;
  }
  for (Link &l : links) {
    l.c.split_mass = BEDLOAD::split_mass(bodies[l.a].inverse_mass, count[l.a],
                                         bodies[l.b].inverse_mass, count[l.b]);
    const Vec3 w0 = bodies[l.a].v - bodies[l.b].v;
    BEDLOAD::set_contact_targets(l.c, w0, e_p, f_p, w0.dot(l.c.normal) < 0.0, restitution);
  }
}

// the start of the solve: every contact's tangential impulse
void start(std::vector<Body> &bodies, const std::vector<Link> &links)
{
  std::vector<Vec3> dv(bodies.size(), Vec3::Zero());
  for (const Link &l : links) {
    dv[l.a] += l.c.tangential_impulse;
    dv[l.b] -= l.c.tangential_impulse;
  }
  for (size_t i = 0; i < bodies.size(); i++) bodies[i].v += bodies[i].inverse_mass * dv[i];
}

// one Jacobi sweep; returns the largest target miss before it
double sweep(std::vector<Body> &bodies, std::vector<Link> &links)
{
  std::vector<Vec3> dv(bodies.size(), Vec3::Zero());
  double residual = 0.0;
  for (Link &l : links) {
    double miss = 0.0;
    const Vec3 j = BEDLOAD::contact_impulse_step(l.c, bodies[l.a].v - bodies[l.b].v, miss);
    residual = std::max(residual, miss);
    dv[l.a] += j;
    dv[l.b] -= j;
  }
  for (size_t i = 0; i < bodies.size(); i++) bodies[i].v += bodies[i].inverse_mass * dv[i];
  return residual;
}
}    // namespace

TEST(ContactSolve, IsolatedPairIsTheBinaryCollisionOfEq4)
{
  // unequal masses, oblique: one update gives exactly collision_dv1 (the rounds' kernel)
  const double m1 = 2.0, m2 = 0.5, e_p = 0.7, f_p = 0.4;
  std::vector<Body> bodies = {{Vec3(30.0, -12.0, 4.0), 1.0 / m1}, {Vec3(-5.0, 8.0, 0.0), 1.0 / m2}};
  const Vec3 n = Vec3(-1.0, 0.4, 0.2).normalized();
  std::vector<Link> links = {{0, 1, {}}};
  links[0].c.normal = n;
  const Vec3 w = bodies[0].v - bodies[1].v;
  ASSERT_LT(w.dot(n), 0.0);
  const Vec3 expected = bodies[0].v + BEDLOAD::collision_dv1(w, n, m1, m2, e_p, f_p);
  prepare(bodies, links, e_p, f_p, true);
  start(bodies, links);
  sweep(bodies, links);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(bodies[0].v[k], expected[k], kRoundoff * 30.0);
  // and it stays there: the next sweep finds nothing to change
  EXPECT_LT(sweep(bodies, links), kRoundoff * 30.0);
  const Vec3 w_after = bodies[0].v - bodies[1].v;
  EXPECT_NEAR(w_after.dot(n), -f_p * w.dot(n), kRoundoff * 30.0);
}

TEST(ContactSolve, ColumnOnAFixedGrainComesToRest)
{
  // ten grains stacked on a fixed grain, every one falling at g dt = 1 cm/s relative to
  // the one below after a step of gravity: the solve stops the whole column (resting
  // contacts, no restitution), each contact carrying the weight above it
  const int n = 10;
  std::vector<Body> bodies = {{Vec3::Zero(), 0.0}};
  for (int k = 0; k < n; k++) bodies.push_back({Vec3(0.0, -1.0, 0.0), 1.0});
  std::vector<Link> links;
  for (int k = 0; k < n; k++) {
    Link l{k + 1, k, {}};
    l.c.normal = Vec3(0.0, 1.0, 0.0);
    links.push_back(l);
  }
  prepare(bodies, links, 0.8, 0.8, false);
  const double e0 = kinetic(bodies);
  double residual = 1.0, previous = e0;
  int iterations = 0;
  while (residual > 1e-6 && iterations < 5000) {
    residual = sweep(bodies, links);
    // restitution-free Jacobi with mass splitting never gains energy, sweep by sweep
    const double e = kinetic(bodies);
    EXPECT_LE(e, previous * (1.0 + kRoundoff));
    previous = e;
    iterations++;
  }
  EXPECT_LT(iterations, 5000);
  for (int k = 1; k <= n; k++) EXPECT_NEAR(bodies[k].v[1], 0.0, 1e-5);
  // impulse of contact k (below grain k+1): the momentum of the n - k grains above it
  for (int k = 0; k < n; k++) EXPECT_NEAR(links[k].c.normal_impulse, n - k, 1e-4);
}

TEST(ContactSolve, MomentumOfMobileGrainsIsConservedByEverySweep)
{
  // a cluster of five mobile grains pressed together (no fixed grain): every increment acts
  // on two grains with opposite signs
  std::vector<Body> bodies = {{Vec3(10.0, 0.0, 0.0), 1.0},
                              {Vec3(-4.0, 3.0, 0.0), 0.5},
                              {Vec3(0.0, -9.0, 1.0), 2.0},
                              {Vec3(2.0, 2.0, -2.0), 1.0},
                              {Vec3(-6.0, 1.0, 0.0), 0.25}};
  std::vector<Link> links;
  const int pairs[][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}, {4, 1}, {4, 3}};
  for (const auto &p : pairs) {
    Link l{p[0], p[1], {}};
    l.c.normal = Vec3(1.0 + p[0], 0.5 - p[1], 0.3 * p[0] * p[1]).normalized();
    links.push_back(l);
  }
  auto momentum = [&]() {
    Vec3 p = Vec3::Zero();
    for (const Body &b : bodies) p += b.v / b.inverse_mass;
    return p;
  };
  const Vec3 p0 = momentum();
  prepare(bodies, links, 0.8, 0.8, true);
  start(bodies, links);
  double residual = 1.0;
  for (int it = 0; it < 5000 && residual > 1e-9; it++) residual = sweep(bodies, links);
  EXPECT_LE(residual, 1e-9);
  EXPECT_LT((momentum() - p0).norm(), 1e-12 * p0.norm() + 1e-12);
  // at convergence no contact approaches faster than its target allows
  for (const Link &l : links) {
    const double wn = (bodies[l.a].v - bodies[l.b].v).dot(l.c.normal);
    EXPECT_GE(wn, l.c.normal_target - 1e-6);
    EXPECT_GE(l.c.normal_impulse, 0.0);
  }
}

TEST(ContactSolve, RestRuleFollowsTheBedAndTheStep)
{
  // reference grains (doc/model.md, section 5): g' = g (s - 1) / (s + C_M), s = 2.65, C_M = 0.5
  const double g = 980.0, d = 0.5, rho = 1.0, cm = 0.5;
  const double volume = BEDLOAD::sphere_volume(d), mass = 2.65 * volume;
  const double g_eff = BEDLOAD::submerged_gravity(mass, d, BEDLOAD::fluid_inertia(rho, cm, g));
  EXPECT_NEAR(g_eff, g * 1.65 / 3.15, 1e-12 * g);
  // the bed's rule sqrt(2 g' 0.01 d); the pair's g' dt (vanishing with the step)
  EXPECT_NEAR(BEDLOAD::hop_rest_speed(g_eff, d), std::sqrt(2.0 * g_eff * 0.01 * d), 1e-12);
  EXPECT_NEAR(BEDLOAD::rest_speed(g_eff, 0.05), g_eff * 0.05, 1e-12);
  EXPECT_NEAR(BEDLOAD::rest_speed(g_eff, 1e-4), g_eff * 1e-4, 1e-12);
  EXPECT_EQ(BEDLOAD::rest_speed(0.0, 0.05), 0.0);    // no weight: nothing rests
  EXPECT_EQ(BEDLOAD::hop_rest_speed(0.0, d), 0.0);
}

TEST(ContactSolve, NearPairKeepsAnApproachThatRebounds)
{
  const double gap_speed = 0.2, f_p = 0.8, rest = 0.5;    // cm/s
  // fast enough to rebound (0.8 * 10 > 0.5): the approach stays for the next step's
  // collision, only the solve's own change may close the gap
  EXPECT_DOUBLE_EQ(BEDLOAD::near_pair_target(-10.0, gap_speed, f_p, rest), -10.2);
  // too slow to rebound (0.8 * 0.5 < 0.5) or separating: a resting contact, closing at
  // most the gap in the step
  EXPECT_DOUBLE_EQ(BEDLOAD::near_pair_target(-0.5, gap_speed, f_p, rest), -gap_speed);
  EXPECT_DOUBLE_EQ(BEDLOAD::near_pair_target(3.0, gap_speed, f_p, rest), -gap_speed);
  // no rest speed (small-step limit, or no weight): every approach is kept
  EXPECT_DOUBLE_EQ(BEDLOAD::near_pair_target(-1e-6, gap_speed, f_p, 0.0), -1e-6 - gap_speed);
  // a target never asks more than non-penetration: the solve stays dissipative
  for (const double wn : {-10.0, -0.5, 0.0, 3.0})
    EXPECT_LE(BEDLOAD::near_pair_target(wn, gap_speed, f_p, rest), 0.0);
}

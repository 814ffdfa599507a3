// Unit tests of the contact laws (src/USER-BEDLOAD/bedload_contact_law.h) and of the
// frictional contact solve (bedload_friction_solve.h), the code pair bedload/restitution
// runs with the walton law: Walton's two branches exactly, conservation of momentum and of
// angular momentum about the contact point, energy, and the solve's statics against the
// closed forms of a sphere on an incline (FLUME.md's checks as the doc page states them).
#include "bedload_contact_law.h"
#include "bedload_friction_solve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using BEDLOAD::ContactBodies;
using BEDLOAD::ContactWalton;
using BEDLOAD::FrictionContact;
using BEDLOAD::Vec3;

namespace {
constexpr double kExact = 1e-12;

ContactWalton walton(double e_n, double mu, double beta0)
{
  ContactWalton law;
  law.e_n = e_n;
  law.mu = mu;
  law.beta0 = beta0;
  return law;
}

// A sphere of mass m, radius r (inertial mass m_i >= m with added mass).
struct Sphere {
  double mass, inertial_mass, radius;
  double inv_mass() const { return 1.0 / inertial_mass; }
  double inv_inertia() const { return 1.0 / BEDLOAD::sphere_inertia(mass, radius); }
};

ContactBodies bodies_of(const Sphere &a, const Sphere *b)
{
  ContactBodies bodies;
  bodies.inv_mass_a = a.inv_mass();
  bodies.inv_inertia_a = a.inv_inertia();
  bodies.lever_a = a.radius;
  if (b) {
    bodies.inv_mass_b = b->inv_mass();
    bodies.inv_inertia_b = b->inv_inertia();
    bodies.lever_b = b->radius;
  }
  return bodies;
}

// Walton's beta for the impact: min(beta0, -1 + mu (1 + e_n) (B/A) / psi1)
double walton_beta(double psi1, double ratio, const ContactWalton &law)
{
  if (psi1 == 0.0) return law.beta0;
  return std::min(law.beta0, -1.0 + law.mu * (1.0 + law.e_n) * ratio / psi1);
}

struct ImpactCase {
  const char *name;
  bool fixed_partner;
  double mass_b, radius_b;    // partner (ignored when fixed)
  double added_mass;          // C_M rho V / m
};

class WaltonImpact : public ::testing::TestWithParam<ImpactCase> {};

// Oblique impacts over both branches (psi1 from 0 to 10), with and without spin: the
// post-impact contact-point velocity is Walton's, u_n' = -e_n u_n, u_t' = -beta u_t.
TEST_P(WaltonImpact, TwoBranchesExactly)
{
  const ImpactCase p = GetParam();
  const Sphere a{1.3, 1.3 * (1.0 + p.added_mass), 0.7};
  const Sphere b{p.mass_b, p.mass_b * (1.0 + p.added_mass), p.radius_b};
  const ContactBodies bodies = bodies_of(a, p.fixed_partner ? nullptr : &b);
  const double ratio = bodies.tangential_compliance() / bodies.normal_compliance();
  const Vec3 n = Vec3(0.3, 1.0, -0.2).normalized();    // an inclined normal (a bed grain)
  const Vec3 t = n.cross(Vec3(0.0, 0.0, 1.0)).normalized();
  for (const double mu : {0.0, 0.1, 0.4})
    for (const double beta0 : {-1.0, -0.3, 0.0, 0.4, 1.0})
      for (const double spin : {0.0, 2.5}) {
        const ContactWalton law = walton(0.6, mu, beta0);
        for (int k = 0; k <= 40; k++) {
          const double psi1 = 0.25 * k;
          // velocities that give u = -1 n + psi1 t, with spins shifting the centres' part
          const Vec3 wa = spin * Vec3(0.2, -0.5, 1.0),
                     wb = p.fixed_partner ? Vec3::Zero() : Vec3(-spin, 0.3, 0.1);
          const Vec3 u_target = -n + psi1 * t;
          const Vec3 spin_part =
              -(a.radius * wa + (p.fixed_partner ? 0.0 : b.radius) * wb).cross(n);
          const Vec3 vb = p.fixed_partner ? Vec3::Zero() : Vec3(0.1, -0.2, 0.3);
          const Vec3 va = u_target - spin_part + vb;
          const Vec3 u = BEDLOAD::contact_velocity(n, va, wa, vb, wb, bodies);
          ASSERT_NEAR((u - u_target).norm(), 0.0, kExact);
          const Vec3 impulse = BEDLOAD::walton_impulse(n, u, bodies, law);
          Vec3 dva, dwa, dvb, dwb;
          BEDLOAD::apply_contact_impulse(n, impulse, bodies, dva, dwa, dvb, dwb);
          const Vec3 u2 =
              BEDLOAD::contact_velocity(n, va + dva, wa + dwa, vb + dvb, wb + dwb, bodies);
          const double beta = walton_beta(psi1, ratio, law);
          EXPECT_NEAR(u2.dot(n), 0.6, kExact) << p.name;
          EXPECT_NEAR((u2 - u2.dot(n) * n - (-beta * psi1) * t).norm(), 0.0, kExact)
              << p.name << " psi1 " << psi1 << " mu " << mu << " beta0 " << beta0;
          // linear momentum, and each body's angular momentum about the contact point
          if (!p.fixed_partner) {
            EXPECT_NEAR((a.inertial_mass * dva + b.inertial_mass * dvb).norm(), 0.0, kExact);
          }
          const double ia = BEDLOAD::sphere_inertia(a.mass, a.radius);
          EXPECT_NEAR((ia * dwa + a.inertial_mass * (a.radius * n).cross(dva)).norm(), 0.0, kExact);
          if (!p.fixed_partner) {
            const double ib = BEDLOAD::sphere_inertia(b.mass, b.radius);
            EXPECT_NEAR((ib * dwb + b.inertial_mass * (-b.radius * n).cross(dvb)).norm(), 0.0,
                        kExact);
          }
          // kinetic energy is never gained
          auto energy = [&](const Vec3 &v1, const Vec3 &w1, const Vec3 &v2, const Vec3 &w2) {
            double e = 0.5 * a.inertial_mass * v1.squaredNorm() +
                0.5 * BEDLOAD::sphere_inertia(a.mass, a.radius) * w1.squaredNorm();
            if (!p.fixed_partner)
              e += 0.5 * b.inertial_mass * v2.squaredNorm() +
                  0.5 * BEDLOAD::sphere_inertia(b.mass, b.radius) * w2.squaredNorm();
            return e;
          };
          const double before = energy(va, wa, vb, wb);
          EXPECT_LE(energy(va + dva, wa + dwa, vb + dvb, wb + dwb), before * (1.0 + kExact));
        }
      }
}

INSTANTIATE_TEST_SUITE_P(Contacts, WaltonImpact,
                         ::testing::Values(ImpactCase{"flat or bed grain", true, 0.0, 0.0, 0.0},
                                           ImpactCase{"equal grains", false, 1.3, 0.7, 0.0},
                                           ImpactCase{"unequal grains", false, 0.4, 0.35, 0.0},
                                           ImpactCase{"bed, added mass", true, 0.0, 0.0, 0.19},
                                           ImpactCase{"grains, added mass", false, 0.4, 0.35,
                                                      0.19}),
                         [](const ::testing::TestParamInfo<ImpactCase> &info) {
                           std::string name = info.param.name;
                           for (char &c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// The seed mapping: a sticking impact without spin changes the centres' tangential
// velocity by e with beta0 = B/A (1 - e) - 1: (5 - 7e)/2 on the bed without added mass.
TEST(WaltonLaw, SeedMapping)
{
  const Sphere a{1.0, 1.0, 0.5};
  const ContactBodies bed = bodies_of(a, nullptr);
  EXPECT_NEAR(BEDLOAD::seed_beta0(0.7, bed), 0.05, kExact);
  EXPECT_NEAR(BEDLOAD::seed_beta0(0.55, bed), 0.575, kExact);
  const ContactBodies pair = bodies_of(a, &a);
  EXPECT_NEAR(BEDLOAD::seed_beta0(0.8, pair), -0.3, kExact);
  // with added mass 0.5 rho V, sigma/rho = 2.6: B/A = 1 + (5/2)(m + m_a)/m
  const double added = 0.5 / 2.6;
  const Sphere wet{1.0, 1.0 + added, 0.5};
  const ContactBodies wet_bed = bodies_of(wet, nullptr);
  EXPECT_NEAR(wet_bed.tangential_compliance() / wet_bed.normal_compliance(),
              1.0 + 2.5 * (1.0 + added), kExact);
  const double e = 0.7, beta0 = BEDLOAD::seed_beta0(e, wet_bed);
  const Vec3 n(0.0, 1.0, 0.0), v(2.0, -1.0, 0.0);
  const Vec3 impulse = BEDLOAD::walton_impulse(n, v, wet_bed, walton(0.6, 10.0, beta0));
  EXPECT_NEAR(v[0] + impulse[0] * wet_bed.inv_mass_a, e * v[0], kExact);
}

// ---------------------------------------------------------------------
// The solve
// ---------------------------------------------------------------------

// A small world of spheres for the solve, as the pair keeps them.
struct World {
  std::vector<Vec3> x, v, w;
  std::vector<double> inv_mass, inv_inertia, radius, count, colour_count;
  std::vector<double *> vrows, wrows;
  BEDLOAD::SolveBodies bodies()
  {
    vrows.clear();
    wrows.clear();
    for (size_t i = 0; i < v.size(); i++) {
      vrows.push_back(v[i].data());
      wrows.push_back(w[i].data());
    }
    BEDLOAD::SolveBodies s;
    s.v = vrows.data();
    s.omega = wrows.data();
    s.inv_mass = inv_mass.data();
    s.inv_inertia = inv_inertia.data();
    s.count = count.data();
    s.colour_count = colour_count.data();
    s.nlocal = static_cast<int>(v.size());
    return s;
  }
  int add(const Vec3 &position, double mass, double r, bool fixed)
  {
    x.push_back(position);
    v.emplace_back(Vec3::Zero());
    w.emplace_back(Vec3::Zero());
    inv_mass.push_back(fixed ? 0.0 : 1.0 / mass);
    inv_inertia.push_back(fixed ? 0.0 : 1.0 / BEDLOAD::sphere_inertia(mass, r));
    radius.push_back(r);
    count.push_back(0.0);
    return static_cast<int>(x.size()) - 1;
  }
};

// The sweeps of the solve tests: Jacobi (false) or Gauss-Seidel over colours (true).
bool g_coloured = false;
// the contacts the coloured sweeps solve (the impact stage's subset; nullptr: all)
const char *g_include = nullptr;

class FrictionSolve : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { g_coloured = GetParam(); }
};

// One solve of `contacts` over the world (no ranks: exchange and reduction are no-ops).
int solve(World &world, std::vector<FrictionContact> &contacts, double tolerance, int cap = 10000)
{
  for (double &c : world.count) c = 0.0;
  for (const FrictionContact &c : contacts) {
    world.count[c.a] += 1.0;
    if (c.b >= 0) world.count[c.b] += 1.0;
  }
  BEDLOAD::SolveAdjacency adj;
  const int n = static_cast<int>(world.v.size());
  BEDLOAD::build_solve_adjacency(contacts, n, adj, [&](int body, int ci) {
    const FrictionContact &c = contacts[ci];
    return c.a == body ? c.b : c.a;
  });
  BEDLOAD::build_colour_order(contacts, n, n, adj, world.colour_count, [](int ci) {
    return ci;
  });
  BEDLOAD::SolveBodies s = world.bodies();
  for (FrictionContact &c : contacts) {
    if (g_coloured)
      BEDLOAD::set_colour_masses(c, s);
    else
      BEDLOAD::set_split_masses(c, s);
  }
  BEDLOAD::apply_accumulated(contacts, adj, s);
  double residual = 0.0;
  bool converged = false;
  bool active[BEDLOAD::kSolveColours];
  for (bool &a : active) a = true;
  auto exchange = [] {
  };
  auto exchange_colour = [](int) {
  };
  auto reduce = [](double r) {
    return r;
  };
  BEDLOAD::SweepMemory memory;
  const int sweeps = g_coloured
      ? BEDLOAD::coloured_sweeps(contacts, adj, s, active, cap, tolerance, exchange_colour, reduce,
                                 residual, converged, g_include)
      : BEDLOAD::friction_sweeps(contacts, adj, s, n, cap, tolerance, memory, exchange, reduce,
                                 residual, converged);
  EXPECT_TRUE(converged);
  return sweeps;
}

// An isolated contact in the solve, with Walton's targets, is Walton's law exactly.
TEST_P(FrictionSolve, IsolatedContactIsWalton)
{
  World world;
  const int a = world.add(Vec3(0.0, 1.0, 0.0), 1.0, 0.5, false);
  const int b = world.add(Vec3(0.1, 0.0, 0.0), 0.7, 0.5, false);
  world.v[a] = Vec3(1.5, -2.0, 0.3);
  world.w[a] = Vec3(0.0, 0.4, -1.2);
  world.v[b] = Vec3(-0.2, 0.5, 0.0);
  const Vec3 n = (world.x[a] - world.x[b]).normalized();
  for (const double mu : {0.05, 0.5}) {
    World copy = world;
    FrictionContact c;
    c.a = a;
    c.b = b;
    c.normal = n;
    c.lever_a = 0.5;
    c.lever_b = 0.5;
    c.mu = mu;
    const ContactWalton law = walton(0.5, mu, 0.35);
    BEDLOAD::SolveBodies s = copy.bodies();
    const ContactBodies cb = BEDLOAD::solve_contact_bodies(c, s, false);
    const Vec3 u = BEDLOAD::solve_contact_velocity(c, s);
    const Vec3 expected = BEDLOAD::walton_impulse(n, u, cb, law);
    c.target_n = -law.e_n * u.dot(n);
    c.target_t = -law.beta0 * (u - u.dot(n) * n);
    std::vector<FrictionContact> contacts{c};
    solve(copy, contacts, 1e-12);
    EXPECT_NEAR((contacts[0].impulse_n * n + contacts[0].impulse_t - expected).norm(), 0.0,
                kExact * expected.norm());
  }
}

// The coloured sweeps over a subset of the contacts (the impact stage of impact_depth): two
// head-on impacts of equal grains, only the first included. It is Walton's law (e_n = 0.5:
// the pair exchanges its velocities' halves); the second pair passes through untouched.
TEST(FrictionSolveSubset, OnlyTheIncludedContactsAct)
{
  World world;
  const int a = world.add(Vec3(0.0, 0.0, 0.0), 1.0, 0.5, false);
  const int b = world.add(Vec3(1.0, 0.0, 0.0), 1.0, 0.5, false);
  const int c = world.add(Vec3(5.0, 0.0, 0.0), 1.0, 0.5, false);
  const int d = world.add(Vec3(6.0, 0.0, 0.0), 1.0, 0.5, false);
  world.v[a] = Vec3(2.0, 0.0, 0.0);
  world.v[c] = Vec3(2.0, 0.0, 0.0);
  std::vector<FrictionContact> contacts(2);
  for (int k = 0; k < 2; k++) {
    FrictionContact &contact = contacts[k];
    contact.a = k == 0 ? b : d;
    contact.b = k == 0 ? a : c;
    contact.normal = Vec3(1.0, 0.0, 0.0);
    contact.lever_a = contact.lever_b = 0.5;
    contact.target_n = 0.5 * 2.0;    // -e_n u_n0, u_n0 = -2
  }
  const char include[2] = {1, 0};
  g_coloured = true;
  g_include = include;
  solve(world, contacts, 1e-13);
  g_include = nullptr;
  g_coloured = false;
  EXPECT_NEAR(world.v[a][0], 0.5, kExact);
  EXPECT_NEAR(world.v[b][0], 1.5, kExact);
  EXPECT_EQ(world.v[c][0], 2.0);
  EXPECT_EQ(world.v[d][0], 0.0);
  EXPECT_EQ(contacts[1].impulse_n, 0.0);
}

// A sphere on an incline (the bed: a partner of infinite mass), fluid forces off: the solve
// of every step gives the rolling acceleration (5/7) g sin(theta) while
// tan(theta) <= (7/2) mu, sliding at g (sin - mu cos) above, g sin without friction.
TEST_P(FrictionSolve, SphereOnIncline)
{
  const double g = 981.0, h = 1e-4, r = 0.25;
  for (const double mu : {0.0, 0.1, 0.4})
    for (const double theta_deg : {5.0, 15.0, 19.0, 25.0, 40.0}) {
      const double theta = theta_deg * BEDLOAD::kPi / 180.0;
      const Vec3 gravity = g * Vec3(std::sin(theta), -std::cos(theta), 0.0);
      World world;
      const int a = world.add(Vec3(0.0, r, 0.0), 2.0, r, false);
      std::vector<double> speeds;
      for (int step = 0; step < 200; step++) {
        world.v[a] += h * gravity;
        FrictionContact c;
        c.a = a;
        c.b = -1;
        c.normal = Vec3(0.0, 1.0, 0.0);
        c.lever_a = r;
        c.mu = mu;
        std::vector<FrictionContact> contacts{c};
        solve(world, contacts, 1e-14);
        speeds.push_back(world.v[a][0]);
        EXPECT_NEAR(world.v[a][1], 0.0, 1e-12);
      }
      const double slope = (speeds.back() - speeds.front()) / (h * (speeds.size() - 1));
      const bool rolls = std::tan(theta) <= 3.5 * mu;
      const double expected = rolls ? 5.0 / 7.0 * g * std::sin(theta)
                                    : g * (std::sin(theta) - mu * std::cos(theta));
      EXPECT_NEAR(slope / expected, 1.0, 1e-6) << "mu " << mu << " theta " << theta_deg;
      if (mu == 0.0) { EXPECT_EQ(world.w[a].norm(), 0.0); }
      if (rolls) {    // rolling without slip: v = -omega_z r
        EXPECT_NEAR(world.v[a][0] + world.w[a][2] * r, 0.0, 1e-9 * std::fabs(world.v[a][0]));
      }
    }
}

// A sphere launched sliding (v0, no spin) on a flat bed turns to rolling at (5/7) v0 at
// t* = 2 v0 / (7 mu g), after 12 v0^2 / (49 mu g) (to one step).
TEST_P(FrictionSolve, SlideToRoll)
{
  const double g = 981.0, h = 1e-5, r = 0.3, mu = 0.3, v0 = 50.0;
  World world;
  const int a = world.add(Vec3(0.0, r, 0.0), 1.0, r, false);
  world.v[a] = Vec3(v0, 0.0, 0.0);
  double t = 0.0, distance = 0.0, t_roll = -1.0, x_roll = 0.0;
  for (int step = 0; step < 100000 && t_roll < 0.0; step++) {
    world.v[a] += h * Vec3(0.0, -g, 0.0);
    FrictionContact c;
    c.a = a;
    c.normal = Vec3(0.0, 1.0, 0.0);
    c.lever_a = r;
    c.mu = mu;
    std::vector<FrictionContact> contacts{c};
    solve(world, contacts, 1e-14);
    t += h;
    distance += h * world.v[a][0];
    if (std::fabs(world.v[a][0] + world.w[a][2] * r) < 1e-9 * v0) {
      t_roll = t;
      x_roll = distance;
    }
  }
  ASSERT_GT(t_roll, 0.0);
  EXPECT_NEAR(world.v[a][0] / (5.0 / 7.0 * v0), 1.0, 1e-6);
  EXPECT_NEAR(t_roll, 2.0 * v0 / (7.0 * mu * g), h);
  EXPECT_NEAR(x_roll, 12.0 * v0 * v0 / (49.0 * mu * g), h * v0);
}

// A grain in the pocket of two fixed grains, tilted below the pocket's angle, and a grain
// on two grains resting in pockets: positions integrated with the post-contact velocities
// (Moreau-Jean), no creep over 1e4 steps whatever mu.
TEST_P(FrictionSolve, NoCreepInPockets)
{
  const double g = 981.0, h = 1e-4, d = 0.2, r = 0.5 * d, tilt = 10.0 * BEDLOAD::kPi / 180.0;
  const Vec3 gravity = g * Vec3(std::sin(tilt), -std::cos(tilt), 0.0);
  for (const double mu : {0.0, 0.4}) {
    World world;
    // fixed row: 0, 1, 2 at x = 0, d, 2d; mobile 3 and 4 in pockets (0,1), (1,2); 5 on top
    for (int k = 0; k < 3; k++) world.add(Vec3(k * d, 0.0, 0.0), 1.0, r, true);
    const double up = d * std::sqrt(3.0) / 2.0;
    world.add(Vec3(0.5 * d, up, 0.0), 1.0, r, false);
    world.add(Vec3(1.5 * d, up, 0.0), 1.0, r, false);
    world.add(Vec3(d, 2.0 * up, 0.0), 1.0, r, false);
    const std::vector<Vec3> start = world.x;
    const int pairs[][2] = {{3, 0}, {3, 1}, {4, 1}, {4, 2}, {5, 3}, {5, 4}, {4, 3}};
    std::vector<FrictionContact> contacts;
    for (const auto &p : pairs) {
      FrictionContact c;
      c.a = p[0];
      c.b = p[1];
      c.lever_a = c.lever_b = r;
      c.mu = mu;
      contacts.push_back(c);
    }
    for (int step = 0; step < 10000; step++) {
      for (size_t i = 0; i < world.x.size(); i++)
        if (world.inv_mass[i] > 0.0) world.v[i] += h * gravity;
      for (FrictionContact &c : contacts) {
        const Vec3 dx = world.x[c.a] - world.x[c.b];
        c.normal = dx.normalized();
        c.target_n = -(dx.norm() - 2.0 * r) / h;    // may close the gap, never overlap
        c.target_t = Vec3::Zero();
      }
      solve(world, contacts, 1e-9 * g * h);    // the pair's tolerance at rest
      for (size_t i = 0; i < world.x.size(); i++) world.x[i] += h * world.v[i];
    }
    for (size_t i = 3; i < world.x.size(); i++)
      EXPECT_LT((world.x[i] - start[i]).norm(), 1e-6 * d) << "mu " << mu << " grain " << i;
  }
}

// Momentum among mobile grains is conserved by the solve (no fixed partner), and without
// restitution a solve never gains energy.
TEST_P(FrictionSolve, MomentumAndEnergy)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 20; trial++) {
    World world;
    for (int k = 0; k < 6; k++)
      world.add(Vec3(k * 0.99, 0.1 * uniform(random), 0.0), 1.0 + 0.5 * k, 0.5, false);
    for (int k = 0; k < 6; k++) {
      world.v[k] = Vec3(uniform(random), uniform(random), uniform(random));
      world.w[k] = Vec3(uniform(random), uniform(random), uniform(random));
    }
    std::vector<FrictionContact> contacts;
    for (int k = 0; k + 1 < 6; k++) {
      FrictionContact c;
      c.a = k;
      c.b = k + 1;
      c.normal = (world.x[k] - world.x[k + 1]).normalized();
      c.lever_a = c.lever_b = 0.5;
      c.mu = 0.4;
      contacts.push_back(c);
    }
    auto momentum = [&] {
      Vec3 p = Vec3::Zero();
      for (int k = 0; k < 6; k++) p += world.v[k] / world.inv_mass[k];
      return p;
    };
    auto energy = [&] {
      double e = 0.0;
      BEDLOAD::SolveBodies s = world.bodies();
      for (int k = 0; k < 6; k++) e += BEDLOAD::body_kinetic_energy(s, k);
      return e;
    };
    const Vec3 p0 = momentum();
    const double e0 = energy();
    solve(world, contacts, 1e-12);
    EXPECT_NEAR((momentum() - p0).norm(), 0.0, 1e-12 * (1.0 + p0.norm()));
    EXPECT_LE(energy(), e0 * (1.0 + 1e-12));
    for (const FrictionContact &c : contacts) {
      const Vec3 u = BEDLOAD::solve_contact_velocity(c, world.bodies());
      EXPECT_GE(u.dot(c.normal), -1e-10);
      EXPECT_LE(c.impulse_t.norm(), c.mu * c.impulse_n * (1.0 + 1e-12) + 1e-15);
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Sweeps, FrictionSolve, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool> &info) {
                           return std::string(info.param ? "colours" : "jacobi");
                         });

// The colours of the Gauss-Seidel sweeps: a function of the normal's direction alone, all 24
// reached, and a contact's opposite never in its colour (a grain between two partners on
// one line, the chain of a stack, has its two contacts in different colours).
TEST(FrictionColours, CubeMapCells)
{
  std::mt19937 random(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<int> seen(BEDLOAD::kSolveColours, 0);
  for (int k = 0; k < 20000; k++) {
    const Vec3 n = Vec3(normal(random), normal(random), normal(random)).normalized();
    const int colour = BEDLOAD::normal_colour(n);
    ASSERT_GE(colour, 0);
    ASSERT_LT(colour, BEDLOAD::kSolveColours);
    seen[colour]++;
    EXPECT_EQ(BEDLOAD::normal_colour(3.0 * n), colour);
    EXPECT_NE(BEDLOAD::normal_colour(-n), colour);
  }
  for (int k = 0; k < BEDLOAD::kSolveColours; k++) EXPECT_GT(seen[k], 0) << "colour " << k;
}
}    // namespace

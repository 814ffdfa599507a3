/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.

   Kernels of the contact solve of pair bedload/restitution (doc page,
   "Enduring contacts"): the rest rule for a grain-grain contact and one
   projected-Jacobi update of a contact's impulse (non-smooth contact
   dynamics, Moreau-Jean, with mass splitting). Stateless apart from the
   contact's own accumulated impulse; no LAMMPS headers, so the C++ unit
   tests call the same code as the style.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_CONTACT_H
#define BEDLOAD_CONTACT_H

#include "bedload_kernels.h"

#include <algorithm>
#include <cmath>

namespace BEDLOAD {

// The bed's rest rule (fix bedload/wall): a rebound that would lift a grain by less than
// 1% of its diameter against its submerged weight, sqrt(2 g' 0.01 d), rests (velocity).
constexpr double kRestHopFraction = 0.01;

inline double hop_rest_speed(double g_eff, double diameter)
{
  return g_eff > 0.0 ? std::sqrt(2.0 * g_eff * kRestHopFraction * diameter) : 0.0;
}

// The pair's rest rule: a grain-grain rebound slower than the speed the submerged weight
// takes away in one step, g' dt, is a resting contact (zero normal restitution, no
// collision counted). It vanishes as dt -> 0, so the small-step limit is the exact
// sequence of binary collisions; a fixed threshold (the bed's) would not: it made about
// 60% of run 3's grain-grain collisions plastic at 1/8 of the Eq. 7 step.
inline double rest_speed(double g_eff, double dt)
{
  return g_eff > 0.0 ? g_eff * dt : 0.0;
}

// Normal target of a near pair (closer than 1.01 (r_a + r_b), no contact within the step)
// whose gap the solve may close by at most `allowed_approach` = gap / dt (velocity). A pair
// approaching fast enough to rebound (f_p |w0.n| >= the rest speed) keeps its approach,
// which the next step's rounds resolve as a collision with restitution: limiting it would
// make that collision plastic (a speculative contact; at small steps a pair spends many
// steps in the near band, so most collisions would be). A slower or separating pair is
// treated as a resting contact: its approach is limited to the gap, which keeps resting
// layers from closing on each other (velocity).
inline double near_pair_target(double wn0, double allowed_approach, double f_p, double rest_speed)
{
  const bool rebounds = wn0 < 0.0 && -f_p * wn0 >= rest_speed;
  return rebounds ? wn0 - allowed_approach : -allowed_approach;
}

// Submerged weight per inertial mass of a grain of mass m and diameter d in the fluid:
// g' = g (m - rho V) / (m + C_M rho V), with the inertial mass every style uses (0 when the
// fluid's weight is off).
inline double submerged_gravity(double mass, double diameter, const FluidInertia &fluid)
{
  return fluid.gravity * submerged_mass(mass, diameter, fluid) /
      inertial_mass(mass, diameter, fluid);
}

// One contact of the solve between grains a and b (normal n from b to a), with w0 the
// relative velocity before the solve. Normal: the Newton impact law of Eq. 4, an impacting
// contact leaves with w.n >= -f_p w0.n, a resting one with w.n >= 0; the impulse is
// iterated. Tangential (impacting contacts only): the impulse that leaves e_p w0_t where
// the contact is alone, (e_p - 1) w0_t times the split mass, applied once at the start
// (tangential targets of several contacts of a cluster are in general inconsistent, so
// they are not iterated); resting contacts are frictionless, as the bed.
struct SolveContact {
  Vec3 normal = Vec3(0.0, 1.0, 0.0);
  Vec3 tangential_impulse = Vec3::Zero();    // on grain a (mass velocity)
  double normal_target = 0.0;                // -f_p w0.n, or 0 at rest (velocity)
  double normal_impulse = 0.0;               // accumulated, >= 0 (mass velocity)
  double split_mass = 0.0;                   // 1 / (k_a / M_a + k_b / M_b) (mass)
  bool impacting = false;
};

// Inverse masses k_a / M_a + k_b / M_b with k the grain's number of contacts (mass
// splitting: each grain's mass is shared among its contacts, so the simultaneous (Jacobi)
// updates of all contacts never overshoot and the iteration converges). A frozen grain
// has inverse mass 0.
inline double split_mass(double inv_mass_a, int contacts_a, double inv_mass_b, int contacts_b)
{
  const double sum = contacts_a * inv_mass_a + contacts_b * inv_mass_b;
  return sum > 0.0 ? 1.0 / sum : 0.0;
}

// Sets the targets and the tangential impulse of a contact (split_mass set first).
inline void set_contact_targets(SolveContact &c, const Vec3 &w0, double e_p, double f_p,
                                bool impacting, bool restitution)
{
  const double wn = w0.dot(c.normal);
  c.impacting = impacting && restitution;
  c.normal_target = c.impacting ? -f_p * wn : 0.0;
  c.tangential_impulse = c.impacting ? Vec3((c.split_mass * (e_p - 1.0)) * (w0 - wn * c.normal))
                                     : Vec3::Zero();
  c.normal_impulse = 0.0;
}

// One projected-Jacobi update from the current relative velocity w = v_a - v_b: the normal
// impulse moves to meet the target and is projected onto >= 0 (Signorini: contacts only
// push). Returns the impulse increment on a (b takes minus it); `residual` is the target's
// miss before the update (velocity).
BEDLOAD_ALWAYS_INLINE Vec3 contact_impulse_step(SolveContact &c, const Vec3 &w, double &residual)
{
  const double gap = c.normal_target - w.dot(c.normal);    // > 0: approaching too fast
  residual = c.normal_impulse > 0.0 ? std::fabs(gap) : std::max(gap, 0.0);
  const double updated = std::max(0.0, c.normal_impulse + c.split_mass * gap);
  Vec3 impulse = (updated - c.normal_impulse) * c.normal;
  c.normal_impulse = updated;
  return impulse;
}

}    // namespace BEDLOAD

#endif

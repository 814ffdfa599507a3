/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the frictional contact solve (pair bedload/restitution with the
   walton law, doc page "Friction and rotation"): every contact of a step,
   grain-grain, grain-frozen grain and grain-bed, solved together for its
   impulse in the exact Coulomb cone (non-smooth contact dynamics,
   Moreau-Jean), by projected sweeps of one of two kinds (pair keyword
   sweeps): Jacobi over all contacts at once with mass splitting (Tonge et
   al. 2012) and Nesterov's momentum, or Gauss-Seidel over colours of the
   contacts, a contact's colour the cube-map cell of its normal (24 cells),
   which depends on neither the ranks nor the atom order; two contacts of one
   grain seldom share a colour (the normals of equal touching spheres on a
   grain are 60 degrees apart or more) and those that do are solved together
   by Jacobi with mass splitting. LAMMPS-free: the pair and the C++ unit tests
   run this code; the caller supplies the exchange of ghost velocities (after
   each sweep, or each colour) and the reduction of the residual over ranks.

   Per contact, the local problem of a sweep is u = u_cur + A (P_n - P_n,cur) n
   + B (P_t - P_t,cur) with the split compliances A, B (bedload_contact_law.h,
   each body's 1/M and 1/I times its number of contacts, or of contacts of
   the colour). Normal and tangent
   decouple for spheres, so the exact local solution is: P_n the Signorini
   projection onto >= 0 of the impulse that meets the normal target, then P_t
   the impulse that meets the tangential target, projected radially onto the
   disc |P_t| <= mu P_n. At a fixed point a sliding contact's slip u_t is
   opposite to P_t (Coulomb's maximal dissipation) and its normal velocity
   meets its target: no dilation (the convexified cone would add mu |u_t|).
   The sums on a body run over its contacts in a fixed order (the caller's
   keys: partner atom IDs), so the result does not depend on neighbour order
   or on the decomposition. No allocation in the sweeps.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_FRICTION_SOLVE_H
#define BEDLOAD_FRICTION_SOLVE_H

#include "bedload_contact_law.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>

namespace BEDLOAD {

// colours of the Gauss-Seidel sweeps: 6 faces of a cube map x 4 quadrants
constexpr int kSolveColours = 24;
// over-relaxation of the sweeps where a contact has neighbours (measured: 1.5 halves the
// sweeps of plain Gauss-Seidel on dense settling beds, doc/performance.md)
constexpr double kOverRelaxation = 1.5;

// The colour of a contact from its unit normal: the dominant axis and its sign (a face
// of the cube map), then the signs of the other two components (a quadrant of the face).
inline int normal_colour(const Vec3 &n)
{
  int axis = 0;
  if (std::fabs(n[1]) > std::fabs(n[axis])) axis = 1;
  if (std::fabs(n[2]) > std::fabs(n[axis])) axis = 2;
  const int face = 2 * axis + (n[axis] < 0.0 ? 1 : 0);
  const double first = n[(axis + 1) % 3], second = n[(axis + 2) % 3];
  return 4 * face + 2 * (first >= 0.0 ? 1 : 0) + (second >= 0.0 ? 1 : 0);
}

// The bodies of the solve, as LAMMPS keeps them (rows of 3 doubles), indexed like the
// contacts' a and b: local bodies [0, nlocal), then ghosts. inv_mass and inv_inertia are 0
// for bodies of infinite mass (frozen grains); count is each body's number of contacts
// (ghosts' as their own rank counts them).
struct SolveBodies {
  double **v = nullptr;
  double **omega = nullptr;
  const double *inv_mass = nullptr;
  const double *inv_inertia = nullptr;
  const double *count = nullptr;
  // each body's contacts of each colour (kSolveColours per body), local and ghosts
  const double *colour_count = nullptr;
  int nlocal = 0;
};

// One contact. b < 0: the bed, a partner of infinite mass at rest.
struct FrictionContact {
  int a = -1, b = -1;
  Vec3 normal = Vec3(0.0, 1.0, 0.0);      // unit, from b to a
  double lever_a = 0.0, lever_b = 0.0;    // centre to contact point (length)
  double mu = 0.0;
  double target_n = 0.0;              // least u.n after the solve (velocity)
  Vec3 target_t = Vec3::Zero();       // u_t after the solve where it sticks (velocity)
  double impulse_n = 0.0;             // accumulated normal impulse, >= 0 (mass velocity)
  Vec3 impulse_t = Vec3::Zero();      // accumulated tangential impulse on a
  double normal_mass = 0.0;           // 1 / A_split
  double tangent_mass = 0.0;          // 1 / B_split
  double normal_compliance = 0.0;     // A_split
  double tangent_compliance = 0.0;    // B_split
  Vec3 step = Vec3::Zero();           // this sweep's impulse increment on a
  int colour = 0;                     // normal_colour(normal)
  double relaxation = 1.0;            // of the sweeps' updates: 1 for an isolated contact
};

// The bodies of a contact with the inverse masses split by `split`(body): 1, the body's
// contacts, or its contacts of the contact's colour.
template <class Split>
ContactBodies split_contact_bodies(const FrictionContact &c, const SolveBodies &s, Split split)
{
  ContactBodies bodies;
  const double ka = split(c.a);
  bodies.inv_mass_a = ka * s.inv_mass[c.a];
  bodies.inv_inertia_a = ka * s.inv_inertia[c.a];
  bodies.lever_a = c.lever_a;
  bodies.lever_b = c.lever_b;
  if (c.b >= 0) {
    const double kb = split(c.b);
    bodies.inv_mass_b = kb * s.inv_mass[c.b];
    bodies.inv_inertia_b = kb * s.inv_inertia[c.b];
  }
  return bodies;
}

inline ContactBodies solve_contact_bodies(const FrictionContact &c, const SolveBodies &s,
                                          bool split)
{
  return split_contact_bodies(c, s, [&](int body) {
    return split ? s.count[body] : 1.0;
  });
}

inline void set_masses_from(FrictionContact &c, const ContactBodies &bodies)
{
  c.normal_compliance = bodies.normal_compliance();
  c.tangent_compliance = bodies.tangential_compliance();
  c.normal_mass = c.normal_compliance > 0.0 ? 1.0 / c.normal_compliance : 0.0;
  c.tangent_mass = c.tangent_compliance > 0.0 ? 1.0 / c.tangent_compliance : 0.0;
}

// The split compliances and masses of a contact for Jacobi over all contacts (counts set
// first): the position phase.
inline void set_split_masses(FrictionContact &c, const SolveBodies &s)
{
  set_masses_from(c, solve_contact_bodies(c, s, true));
}

// The same for the coloured sweeps (colour counts set first), and the contact's
// relaxation: over-relaxed where either grain has another contact.
inline void set_colour_masses(FrictionContact &c, const SolveBodies &s)
{
  set_masses_from(c, split_contact_bodies(c, s, [&](int body) {
                    return s.colour_count[static_cast<size_t>(body) * kSolveColours + c.colour];
                  }));
  const bool crowded = (s.inv_mass[c.a] > 0.0 && s.count[c.a] > 1.0) ||
      (c.b >= 0 && s.inv_mass[c.b] > 0.0 && s.count[c.b] > 1.0);
  c.relaxation = crowded ? kOverRelaxation : 1.0;
}

BEDLOAD_ALWAYS_INLINE Vec3 row(double *const *array, int i)
{
  return Vec3(array[i][0], array[i][1], array[i][2]);
}

// The contact-point relative velocity of a contact from the bodies' current state.
BEDLOAD_ALWAYS_INLINE Vec3 solve_contact_velocity(const FrictionContact &c, const SolveBodies &s)
{
  const Vec3 va = row(s.v, c.a), wa = row(s.omega, c.a);
  Vec3 u = va - (c.lever_a * wa).cross(c.normal);
  if (c.b >= 0) u -= row(s.v, c.b) + (c.lever_b * row(s.omega, c.b)).cross(c.normal);
  return u;
}

// One local update from the current relative velocity u, over-relaxed by c.relaxation
// before the projections: sets c.step (the increment of the impulse on a) and returns the
// velocity change it makes at the contact (the residual).
BEDLOAD_ALWAYS_INLINE double friction_update(FrictionContact &c, const Vec3 &u)
{
  const double un = u.dot(c.normal);
  const Vec3 ut = u - un * c.normal;
  const double w = c.relaxation;
  const double pn = std::max(0.0, c.impulse_n + w * (c.normal_mass * (c.target_n - un)));
  Vec3 pt = c.impulse_t + w * (c.tangent_mass * (c.target_t - ut));
  const double limit = c.mu * pn, size = pt.norm();
  if (size > limit) pt = size > 0.0 ? Vec3(pt * (limit / size)) : Vec3::Zero();
  const double dn = pn - c.impulse_n;
  const Vec3 dt = pt - c.impulse_t;
  c.step = dn * c.normal + dt;
  c.impulse_n = pn;
  c.impulse_t = pt;
  return std::fabs(dn) * c.normal_compliance + dt.norm() * c.tangent_compliance;
}

// Each local body's contacts: entries[start[i] .. start[i + 1]), +(c + 1) where the body is
// a of contact c, -(c + 1) where it is b, in increasing order of key(body, c) (the partner's
// atom ID; bed contacts before the grains).
// by_colour: the contacts of colour k at [colour_start[k], colour_start[k + 1]), each colour in
// increasing order of the caller's contact key (so a grain's updates within a colour come in
// the same order on any ranks).
struct SolveAdjacency {
  std::vector<int> start, entries, fill;
  std::vector<int> colour_start, by_colour;
  // the sorts' work: (key, entry) and (key, contact)
  std::vector<std::pair<double, int>> keyed_entries;
  std::vector<std::pair<std::uint64_t, int>> keyed_contacts;
};

template <class Key>
void build_solve_adjacency(const std::vector<FrictionContact> &contacts, int nlocal,
                           SolveAdjacency &adj, Key key)
{
  adj.start.assign(static_cast<size_t>(nlocal) + 1, 0);
  for (const FrictionContact &c : contacts) {
    if (c.a < nlocal) adj.start[c.a + 1]++;
    if (c.b >= 0 && c.b < nlocal) adj.start[c.b + 1]++;
  }
  for (int i = 0; i < nlocal; i++) adj.start[i + 1] += adj.start[i];
  adj.entries.assign(adj.start[nlocal], 0);
  adj.fill.assign(adj.start.begin(), adj.start.end() - 1);
  for (int ci = 0; ci < static_cast<int>(contacts.size()); ci++) {
    const FrictionContact &c = contacts[ci];
    if (c.a < nlocal) adj.entries[adj.fill[c.a]++] = ci + 1;
    if (c.b >= 0 && c.b < nlocal) adj.entries[adj.fill[c.b]++] = -(ci + 1);
  }
  // each entry's key found once, then the entries of each body sorted by it (the keys of a
  // body's contacts are distinct, so the order is the one the keys define)
  std::vector<std::pair<double, int>> &keyed = adj.keyed_entries;
  keyed.resize(adj.entries.size());
  for (int i = 0; i < nlocal; i++) {
    const int first = adj.start[i], last = adj.start[i + 1];
    for (int e = first; e < last; e++)
      keyed[e] = {static_cast<double>(key(i, std::abs(adj.entries[e]) - 1)), adj.entries[e]};
    std::sort(keyed.begin() + first, keyed.begin() + last);
    for (int e = first; e < last; e++) adj.entries[e] = keyed[e].second;
  }
}

// Colours every contact by its normal, orders the contacts by colour then `key`(contact),
// and counts each local body's contacts of each colour into colour_count (nbodies x
// kSolveColours; the ghosts' rows are left zero, for the caller to bring from their owners).
template <class ContactKey>
void build_colour_order(std::vector<FrictionContact> &contacts, int nlocal, int nbodies,
                        SolveAdjacency &adj, std::vector<double> &colour_count, ContactKey key)
{
  adj.colour_start.assign(kSolveColours + 1, 0);
  colour_count.assign(static_cast<size_t>(nbodies) * kSolveColours, 0.0);
  for (FrictionContact &c : contacts) {
    c.colour = normal_colour(c.normal);
    adj.colour_start[c.colour + 1]++;
    if (c.a < nlocal) colour_count[static_cast<size_t>(c.a) * kSolveColours + c.colour] += 1.0;
    if (c.b >= 0 && c.b < nlocal)
      colour_count[static_cast<size_t>(c.b) * kSolveColours + c.colour] += 1.0;
  }
  for (int k = 0; k < kSolveColours; k++) adj.colour_start[k + 1] += adj.colour_start[k];
  adj.by_colour.resize(contacts.size());
  std::vector<int> &fill = adj.fill;
  fill.assign(adj.colour_start.begin(), adj.colour_start.end() - 1);
  // the contacts' keys found once, sorted with them (keys are distinct: the order is theirs)
  std::vector<std::pair<std::uint64_t, int>> &keyed = adj.keyed_contacts;
  keyed.resize(contacts.size());
  for (int ci = 0; ci < static_cast<int>(contacts.size()); ci++)
    keyed[fill[contacts[ci].colour]++] = {static_cast<std::uint64_t>(key(ci)), ci};
  for (int k = 0; k < kSolveColours; k++)
    std::sort(keyed.begin() + adj.colour_start[k], keyed.begin() + adj.colour_start[k + 1]);
  for (size_t e = 0; e < keyed.size(); e++) adj.by_colour[e] = keyed[e].second;
}

// The local bodies of contact c += the effect of its step.
BEDLOAD_ALWAYS_INLINE void apply_contact_step(const FrictionContact &c, SolveBodies &s)
{
  const Vec3 torque_dir = c.normal.cross(c.step);
  if (c.a < s.nlocal && s.inv_mass[c.a] > 0.0) {
    const double inv_m = s.inv_mass[c.a], turn = s.inv_inertia[c.a] * c.lever_a;
    for (int k = 0; k < 3; k++) {
      s.v[c.a][k] += inv_m * c.step[k];
      s.omega[c.a][k] -= turn * torque_dir[k];
    }
  }
  if (c.b >= 0 && c.b < s.nlocal && s.inv_mass[c.b] > 0.0) {
    const double inv_m = s.inv_mass[c.b], turn = s.inv_inertia[c.b] * c.lever_b;
    for (int k = 0; k < 3; k++) {
      s.v[c.b][k] -= inv_m * c.step[k];
      s.omega[c.b][k] -= turn * torque_dir[k];
    }
  }
}

// v and omega of every local body += the effect of its contacts' steps (in adjacency
// order). Bodies of infinite mass do not move.
inline void apply_solve_steps(const std::vector<FrictionContact> &contacts,
                              const SolveAdjacency &adj, SolveBodies &s)
{
  for (int i = 0; i < s.nlocal; i++) {
    const int first = adj.start[i], last = adj.start[i + 1];
    if (first == last || s.inv_mass[i] == 0.0) continue;
    Vec3 linear = Vec3::Zero(), angular = Vec3::Zero();
    for (int e = first; e < last; e++) {
      const int entry = adj.entries[e];
      const FrictionContact &c = contacts[std::abs(entry) - 1];
      const Vec3 torque_dir = c.normal.cross(c.step);
      if (entry > 0) {
        linear += c.step;
        angular -= c.lever_a * torque_dir;
      } else {
        linear -= c.step;
        angular -= c.lever_b * torque_dir;
      }
    }
    const double inv_m = s.inv_mass[i], inv_i = s.inv_inertia[i];
    for (int k = 0; k < 3; k++) {
      s.v[i][k] += inv_m * linear[k];
      s.omega[i][k] += inv_i * angular[k];
    }
  }
}

// Applies the contacts' accumulated impulses as steps (a warm start): c.step = P.
inline void apply_accumulated(std::vector<FrictionContact> &contacts, const SolveAdjacency &adj,
                              SolveBodies &s)
{
  for (FrictionContact &c : contacts) c.step = c.impulse_n * c.normal + c.impulse_t;
  apply_solve_steps(contacts, adj, s);
}

// Where the accelerated sweeps keep the last iterate: each contact's impulse, each body's
// v and omega (local and ghosts, 6 per body), so that no sweep allocates.
struct SweepMemory {
  std::vector<double> impulses;    // 4 per contact: P_n, P_t
  std::vector<double> bodies;      // 6 per body
};

// Projected Jacobi sweeps until no contact's update changes its velocity by more than
// `tolerance` (velocity) or `max_sweeps`; exchange() brings ghosts' v and omega up to date,
// reduce_max(x) returns the largest x over all ranks. Accelerated (Nesterov's momentum with
// adaptive restart, as APGD does): each sweep starts from the last projected iterate pushed
// on by beta_k times the last change, impulses and the velocities they make alike (they
// are linear in the impulses, so every body, ghosts too, extrapolates its own v and omega
// the same way on every rank); a sweep whose residual grows restarts the momentum. The
// iterate returned is a projected one (every impulse in its cone). `nbodies` counts local
// and ghost bodies. Returns the sweeps run; `residual` gets the last sweep's largest change,
// converged false when the cap came first.
template <class Exchange, class ReduceMax>
int friction_sweeps(std::vector<FrictionContact> &contacts, const SolveAdjacency &adj,
                    SolveBodies &s, int nbodies, int max_sweeps, double tolerance,
                    SweepMemory &memory, Exchange exchange, ReduceMax reduce_max, double &residual,
                    bool &converged)
{
  converged = true;
  const size_t nc = contacts.size();
  memory.impulses.resize(4 * nc);
  memory.bodies.resize(6 * static_cast<size_t>(nbodies));
  double t = 1.0, last_residual = std::numeric_limits<double>::infinity();
  for (int sweep = 1; sweep <= max_sweeps; sweep++) {
    // x_k: the projected iterate the momentum starts from (contacts hold y_k until now)
    double worst = 0.0;
    for (FrictionContact &c : contacts)
      worst = std::max(worst, friction_update(c, solve_contact_velocity(c, s)));
    residual = reduce_max(worst);
    apply_solve_steps(contacts, adj, s);
    exchange();
    if (residual <= tolerance) return sweep;
    if (sweep == max_sweeps) break;    // the last iterate stays the projected one
    // momentum: beta from Nesterov's sequence, none after a sweep whose residual grew
    double beta = 0.0;
    if (residual < last_residual && sweep > 1) {
      const double t_next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t * t));
      beta = (t - 1.0) / t_next;
      t = t_next;
    } else {
      t = 1.0;
    }
    last_residual = residual;
    for (size_t k = 0; k < nc; k++) {
      FrictionContact &c = contacts[k];
      double *last = &memory.impulses[4 * k];
      const Vec3 pt_last(last[1], last[2], last[3]);
      const double pn = c.impulse_n, pn_last = sweep > 1 ? last[0] : pn;
      const Vec3 pt = c.impulse_t, pt_prev = sweep > 1 ? pt_last : pt;
      last[0] = pn;
      last[1] = pt[0];
      last[2] = pt[1];
      last[3] = pt[2];
      c.impulse_n = pn + beta * (pn - pn_last);
      c.impulse_t = pt + beta * (pt - pt_prev);
    }
    for (int i = 0; i < nbodies; i++) {
      double *last = &memory.bodies[6 * static_cast<size_t>(i)];
      for (int d = 0; d < 3; d++) {
        const double v = s.v[i][d], w = s.omega[i][d];
        const double v_last = sweep > 1 ? last[d] : v, w_last = sweep > 1 ? last[3 + d] : w;
        last[d] = v;
        last[3 + d] = w;
        s.v[i][d] = v + beta * (v - v_last);
        s.omega[i][d] = w + beta * (w - w_last);
      }
    }
  }
  converged = false;
  return max_sweeps;
}

// Projected Gauss-Seidel sweeps over the colours until no contact's update changes its
// velocity by more than `tolerance` (velocity) or `max_sweeps`. Within a colour every
// contact is updated from the velocities before it (Jacobi, masses split by the colour
// counts), then the steps are applied in by_colour order and exchange(k) brings the v and
// omega of the ghosts that colour k changed up to date (the caller may bring all);
// `active`[k] (the same on every rank) skips colours no rank has. reduce_max(x) returns the
// largest x over all ranks. Returns the sweeps run; `residual` gets the last sweep's largest
// change, converged false when the cap came first.
template <class Exchange, class ReduceMax>
int coloured_sweeps(std::vector<FrictionContact> &contacts, const SolveAdjacency &adj,
                    SolveBodies &s, const bool *active, int max_sweeps, double tolerance,
                    Exchange exchange, ReduceMax reduce_max, double &residual, bool &converged,
                    const char *include = nullptr)
{
  converged = true;
  for (int sweep = 1; sweep <= max_sweeps; sweep++) {
    double worst = 0.0;
    for (int k = 0; k < kSolveColours; k++) {
      if (!active[k]) continue;
      const int first = adj.colour_start[k], last = adj.colour_start[k + 1];
      // with `include`, a subset of the contacts (the impact stage): the others are not there
      for (int e = first; e < last; e++) {
        const int ci = adj.by_colour[e];
        if (include && !include[ci]) continue;
        worst =
            std::max(worst, friction_update(contacts[ci], solve_contact_velocity(contacts[ci], s)));
      }
      for (int e = first; e < last; e++) {
        const int ci = adj.by_colour[e];
        if (include && !include[ci]) continue;
        apply_contact_step(contacts[ci], s);
      }
      exchange(k);
    }
    residual = reduce_max(worst);
    if (residual <= tolerance) return sweep;
  }
  converged = false;
  return max_sweeps;
}

// Kinetic energy, translational (inertial mass) and rotational, of local body i.
inline double body_kinetic_energy(const SolveBodies &s, int i)
{
  if (s.inv_mass[i] == 0.0) return 0.0;
  const Vec3 v = row(s.v, i), w = row(s.omega, i);
  double energy = 0.5 * v.squaredNorm() / s.inv_mass[i];
  if (s.inv_inertia[i] > 0.0) energy += 0.5 * w.squaredNorm() / s.inv_inertia[i];
  return energy;
}

}    // namespace BEDLOAD

#endif

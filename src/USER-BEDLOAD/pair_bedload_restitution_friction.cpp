/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   pair bedload/restitution with the walton law (doc page, "Friction and
   rotation"): one Moreau-Jean step of contact dynamics. fix bedload/drag
   has given every grain its free velocity of the step (all smooth forces,
   positions not yet moved); here every contact, grain-grain, grain-frozen
   grain and grain-bed (fix bedload/wall's geometry query), is solved
   together for its impulse in the exact Coulomb cone
   (bedload_friction_solve.h), with the spins; fix bedload/drag then moves
   the grains with these post-contact velocities. So a resting grain's
   velocity is zero at the end of every step and it does not creep.
------------------------------------------------------------------------- */

#include "pair_bedload_restitution.h"

#include "atom.h"
#include "bedload_common.h"
#include "bedload_compat.h"
#include "comm.h"
#include "error.h"
#include "fix_bedload_contact_memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

using namespace LAMMPS_NS;
using BEDLOAD::FrictionContact;
using BEDLOAD::Vec3;

namespace {
// pairs closer than this fraction of r_i + r_j (or than twice their relative speed closes in
// a step) are contacts
constexpr double kNearFraction = 0.01;
// the solve stops when no sweep changes a contact velocity by more than the larger of: this
// fraction of the fastest impact's approach (the accuracy of Walton's law in a collision) ...
constexpr double kImpactTolerance = 1e-6;
// ... and this fraction of the resting scale, the larger of g' dt and the fastest approach
// of any contact: an error of the solve's size, in the same direction every step, moves a
// resting grain by kRestTolerance g' dt^2 per step (1.5e-7 cm in 10^4 steps for the 0.5 cm
// grain in water at dt = 1e-3 s, 3e-7 d); at 1e-6 resting grains wandered by 1e-6 d
constexpr double kRestTolerance = 3e-8;
constexpr double kEnergyRoundOff = 1e-12;
// the position phase's passes at most, whatever the velocity phase's budget
constexpr int kMaxPositionPasses = 1000;
// bed contacts of one grain at most: bed grains, and the side walls
constexpr int kMaxBedNear = 6;
// post-stabilisation pushes overlaps above the tolerance back to this fraction of it
constexpr double kPushTarget = 0.5;
// scans of the neighbor list for pairs the push must take (the first finds what the
// velocities bring into overlap, the next what the pushes do)
constexpr int kPushScans = 3;
}    // namespace

/* ----------------------------------------------------------------------
   the walton law: on every type pair (a step is either event-driven or a
   contact solve), with the spins of atom_style sphere
------------------------------------------------------------------------- */

void PairBedloadRestitution::check_frictional()
{
  frictional = 0;
  const int n = atom->ntypes;
  int walton = 0, restitution = 0;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      if (!setflag[i][j]) continue;
      if (law_id[i][j] == BEDLOAD::ContactWaltonId)
        walton++;
      else
        restitution++;
    }
  if (walton == 0) return;
  if (restitution > 0)
    error->all(FLERR,
               "pair bedload/restitution: {} type pair(s) have the walton law and {} the "
               "restitution law; give every type pair the same law (the walton law's contact "
               "solve and the restitution law's rounds do not share a step)",
               walton, restitution);
  if (!atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "pair bedload/restitution: the walton law needs per-atom angular velocity and "
               "torque (atom_style sphere)");
  if (impact_depth >= 0 && !colour_sweeps)
    error->all(FLERR,
               "pair bedload/restitution: keyword 'impact_depth' needs 'sweeps colours' (the "
               "impact stage sweeps over the colours)");
  frictional = 1;
  BEDLOAD::cite_once(lmp, BEDLOAD::ContactWalton::citation());
}

/* ---------------------------------------------------------------------- */

void PairBedloadRestitution::friction_step()
{
  exit_residual = 0.0;
  grow_work();
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double dt = update->dt;
  f_inv_mass.resize(nall);
  f_inv_inertia.resize(nall);
  f_rest.resize(nall);
  f_speed.resize(nall);
  for (int i = 0; i < nall; i++) {
    const bool fixed = frozen(i);
    f_inv_mass[i] = fixed ? 0.0 : 1.0 / inertial_mass(i);
    f_inv_inertia[i] = fixed ? 0.0 : 1.0 / BEDLOAD::sphere_inertia(atom->rmass[i], atom->radius[i]);
    f_rest[i] = rest_speed(i, i);
    const double *vi = atom->v[i];
    f_speed[i] = std::sqrt(vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2]);
  }
  friction_contacts(kNearFraction);
  friction_targets(true);

  // velocity scales of the step: the fastest impact's approach; the resting scale, the
  // fastest approach of any contact or the submerged weight's g' dt
  double impact_scale = 0.0, rest_scale = 0.0, worst_overlap = 0.0;
  for (size_t k = 0; k < fcontacts.size(); k++) {
    const FrictionContact &c = fcontacts[k];
    const double approach = -finfo[k].u0.dot(c.normal);
    rest_scale = std::max(rest_scale, approach);
    if (finfo[k].impacting) impact_scale = std::max(impact_scale, approach);
    const double reach = atom->radius[c.a] + (c.b >= 0 ? atom->radius[c.b] : 0.0);
    worst_overlap = std::max(worst_overlap, -finfo[k].gap / reach);
  }
  for (int i = 0; i < nlocal; i++)
    if (solve_count[i] > 0.0 && !frozen(i) && fluid.gravity > 0.0)
      rest_scale =
          std::max(rest_scale,
                   BEDLOAD::submerged_gravity(atom->rmass[i], 2.0 * atom->radius[i], fluid) * dt);
  double local_max[3] = {impact_scale, rest_scale, worst_overlap}, global_max[3] = {0.0, 0.0, 0.0};
  MPI_Allreduce(local_max, global_max, 3, MPI_DOUBLE, MPI_MAX, world);
  const double tolerance =
      std::max(kImpactTolerance * global_max[0], kRestTolerance * global_max[1]);

  // v and omega before the solve (the energy check's restart point)
  double **v = atom->v;
  double **omega = atom->omega;
  f_before.resize(6 * static_cast<size_t>(nlocal));
  for (int i = 0; i < nlocal; i++)
    for (int k = 0; k < 3; k++) {
      f_before[6 * i + k] = v[i][k];
      f_before[6 * i + 3 + k] = omega[i][k];
    }
  const double energy_before = friction_energy();

  bool converged = true;
  int sweeps = 0;
  if (impact_depth >= 0) sweeps += friction_impact_stage(tolerance, converged);
  friction_warm_start();
  sweeps += friction_solve(tolerance, converged);
  if (friction_energy() > energy_before * (1.0 + kEnergyRoundOff)) {
    // simultaneous restitution gained energy: the step again without it (plastic impacts,
    // sticking tangential targets), from a cold start, which cannot gain energy
    friction_restore();
    friction_targets(false);
    sweeps += friction_solve(tolerance, converged);
    total_fallbacks += 1.0;
  }
  if (!converged) total_unconverged += 1.0;
  friction_keep_warm();
  double worst_end = 0.0;
  const int pushes = friction_positions(worst_end);

  // impacts resolved: grain-grain contacts that rebounded (the bed's are the bed's)
  double impacts = 0.0, contacts_here = 0.0;
  for (size_t k = 0; k < fcontacts.size(); k++) {
    const FrictionContact &c = fcontacts[k];
    if (c.a < nlocal) contacts_here += 1.0;
    const double impact_impulse = impact_depth >= 0 ? f_impact_impulse[k] : c.impulse_n;
    if (c.b < 0 || !finfo[k].impacting || impact_impulse <= 0.0) continue;
    if (c.a < nlocal) impacts += 1.0;
    if (observer) {
      for (const int g : {c.a, c.b})
        if (g < nlocal) observer->count(g);
      if (c.a < nlocal) {
        Vec3 point;
        for (int d = 0; d < 3; d++) point[d] = atom->x[c.a][d] - c.lever_a * c.normal[d];
        observer->record_point(point);
      }
    }
  }
  if (worst_end > overlap_tolerance * (1.0 + 1e-9)) {
    run_missed += 1.0;
    total_missed += 1.0;
  }
  total_collisions += impacts;
  const bool root = comm->me == 0;
  for (int k = 0; k < nextra; k++) pvector[k] = 0.0;
  pvector[OUT_COLLISIONS] = impacts;
  pvector[OUT_TOTAL] = total_collisions;
  pvector[OUT_CONTACTS] = contacts_here;
  pvector[OUT_VITER] = root ? sweeps : 0.0;
  pvector[OUT_PITER] = root ? pushes : 0.0;
  pvector[OUT_OVERLAP] = root ? std::max(global_max[2], worst_end) : 0.0;
  pvector[OUT_MISSED] = root ? total_missed : 0.0;
  pvector[OUT_UNCONVERGED] = root ? total_unconverged : 0.0;
  pvector[OUT_FALLBACKS] = root ? total_fallbacks : 0.0;
  pvector[OUT_SOLVED] = impacts;
  pvector[OUT_RESIDUAL] = root ? exit_residual : 0.0;
  if (update->ntimestep == update->laststep) warn_missed(true);
}

/* ----------------------------------------------------------------------
   the contacts of the step: grain pairs closer than margin_fraction (r_a + r_b)
   or closing within two steps, and what of the bed each local grain is that
   near; each grain's count, ghosts' from their owners
------------------------------------------------------------------------- */

void PairBedloadRestitution::friction_contacts(double margin_fraction)
{
  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  const double *radius = atom->radius;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double dt = update->dt;
  fcontacts.clear();
  finfo.clear();
  for (int i = 0; i < nall; i++) solve_count[i] = 0.0;
  auto velocity = [&](int i) {
    return Vec3(v[i][0], v[i][1], v[i][2]);
  };
  auto spin = [&](int i) {
    return Vec3(omega[i][0], omega[i][1], omega[i][2]);
  };

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      if (tag[j] == tag[i] || (frozen(i) && frozen(j))) continue;
      const int a = tag[i] < tag[j] ? i : j, b = tag[i] < tag[j] ? j : i;
      const Vec3 r(x[a][0] - x[b][0], x[a][1] - x[b][1], x[a][2] - x[b][2]);
      const double reach = radius[a] + radius[b];
      // most pairs of the list are far: rejected without roots, by a bound on the test
      // below (|v_a - v_b| <= |v_a| + |v_b|), with a margin for its rounding
      const double bound = (1.0 + margin_fraction) * reach + 2.0 * dt * (f_speed[a] + f_speed[b]);
      if (r.squaredNorm() > bound * bound * (1.0 + 1e-12)) continue;
      const double distance = r.norm();
      const Vec3 n = distance > 0.0 ? Vec3(r / distance) : Vec3(0.0, 1.0, 0.0);
      // the other contacts' impulses can turn the pair's relative motion into an approach
      // in any direction: twice its relative speed over the step bounds what the gap loses
      const double reach_in_step = 2.0 * dt * (velocity(a) - velocity(b)).norm();
      const double gap = distance - reach;
      if (gap >= margin_fraction * reach + reach_in_step) continue;
      FrictionContact c;
      c.a = a;
      c.b = b;
      c.normal = n;
      c.lever_a = radius[a];
      c.lever_b = radius[b];
      c.mu = mu[type[a]][type[b]];
      FrictionInfo info;
      info.key = pair_key(tag[a], tag[b]);
      info.partner_of_a = static_cast<double>(tag[b]);
      info.partner_of_b = static_cast<double>(tag[a]);
      info.gap = gap;
      info.e_n = f_p[type[a]][type[b]];
      info.beta0 = beta0[type[a]][type[b]];
      info.rest = std::max(f_rest[a], f_rest[b]);
      BEDLOAD::ContactBodies lever;
      lever.lever_a = c.lever_a;
      lever.lever_b = c.lever_b;
      info.u0 = BEDLOAD::contact_velocity(n, velocity(a), spin(a), velocity(b), spin(b), lever);
      info.impacting = false;
      fcontacts.push_back(c);
      finfo.push_back(info);
      if (a < nlocal) solve_count[a] += 1.0;
      if (b < nlocal) solve_count[b] += 1.0;
    }
  }

  // the bed and its side walls: partners of infinite mass at rest, with their own laws
  if (bed) {
    const BEDLOAD::ContactWalton laws[2] = {bed->bed_contact_law(0).walton,
                                            bed->bed_contact_law(1).walton};
    BEDLOAD::BedNear near[kMaxBedNear];
    for (int i = 0; i < nlocal; i++) {
      if (frozen(i)) continue;
      const double margin = margin_fraction * radius[i] + 2.0 * dt * velocity(i).norm();
      const int found = bed->bed_near(i, margin, near, kMaxBedNear);
      for (int k = 0; k < found; k++) {
        const BEDLOAD::ContactWalton &law = laws[near[k].surface];
        FrictionContact c;
        c.a = i;
        c.b = -1;
        c.normal = near[k].normal;
        c.lever_a = radius[i];
        c.mu = law.mu;
        FrictionInfo info;
        // the grain's ID and the bed grain's index (a key no pair of atom IDs has)
        info.key = (static_cast<std::uint64_t>(tag[i]) << 32) ^
            (0xFFFFFFFFULL - (static_cast<std::uint64_t>(near[k].key) & 0x7FFFFFFFULL));
        info.partner_of_a = bed_partner_id(info.key);
        info.partner_of_b = info.partner_of_a;
        info.gap = near[k].gap;
        info.e_n = law.e_n;
        info.beta0 = law.beta0;
        info.rest = f_rest[i];
        BEDLOAD::ContactBodies lever;
        lever.lever_a = c.lever_a;
        info.u0 = BEDLOAD::contact_velocity(c.normal, velocity(i), spin(i), Vec3::Zero(),
                                            Vec3::Zero(), lever);
        info.impacting = false;
        fcontacts.push_back(c);
        finfo.push_back(info);
        solve_count[i] += 1.0;
      }
    }
  }
  comm_mode = COMM_COUNT;
  BEDLOAD::forward_comm(comm, this);

  if (colour_sweeps) {
    build_friction_colours();
    store_in_colour_order();
    build_refresh_lists();
  }
  build_friction_adjacency();
}

// the contacts moved into the coloured sweeps' order (colour, then key: by_colour), so that
// the sweeps run through memory in sequence; every sum on a grain runs in its partners'
// order, so nothing else changes
void PairBedloadRestitution::store_in_colour_order()
{
  const size_t n = fcontacts.size();
  f_sorted_contacts.resize(n);
  f_sorted_info.resize(n);
  for (size_t e = 0; e < n; e++) {
    f_sorted_contacts[e] = fcontacts[fadj.by_colour[e]];
    f_sorted_info[e] = finfo[fadj.by_colour[e]];
    fadj.by_colour[e] = static_cast<int>(e);
  }
  fcontacts.swap(f_sorted_contacts);
  finfo.swap(f_sorted_info);
}

// the sweeps' colours: each contact's, ordered by its key; each grain's contacts of each
// colour, ghosts' from their owners; the colours of any rank
void PairBedloadRestitution::build_friction_colours()
{
  const int nlocal = atom->nlocal;
  BEDLOAD::build_colour_order(fcontacts, nlocal, nlocal + atom->nghost, fadj, f_colour_count,
                              [&](int k) {
                                return finfo[k].key;
                              });
  comm_mode = COMM_COLOUR_COUNT;
  BEDLOAD::forward_comm(comm, this);
  int here[BEDLOAD::kSolveColours], anywhere[BEDLOAD::kSolveColours];
  for (int k = 0; k < BEDLOAD::kSolveColours; k++)
    here[k] = fadj.colour_start[k + 1] > fadj.colour_start[k] ? 1 : 0;
  MPI_Allreduce(here, anywhere, BEDLOAD::kSolveColours, MPI_INT, MPI_MAX, world);
  for (int k = 0; k < BEDLOAD::kSolveColours; k++) f_colour_active[k] = anywhere[k] != 0;
}

// each local grain's contacts in the order of the partners' IDs (the bed's first, by the
// bed grain's index), so that its sums do not depend on neighbor or rank order
void PairBedloadRestitution::build_friction_adjacency()
{
  BEDLOAD::build_solve_adjacency(fcontacts, atom->nlocal, fadj, [&](int body, int ci) {
    return partner_id(ci, body);
  });
}

// contact k's other body as seen from `body` (one of its two): the partner's atom ID, or
// for the bed -1 - the bed grain's index (bed_partner_id), as friction_contacts set them
double PairBedloadRestitution::partner_id(int k, int body) const
{
  return body == fcontacts[k].a ? finfo[k].partner_of_a : finfo[k].partner_of_b;
}

// a bed contact's partner: -1 - the bed grain's index (as the low half of its key holds it)
double PairBedloadRestitution::bed_partner_id(std::uint64_t key)
{
  return static_cast<double>(-1 - static_cast<double>(key & 0xFFFFFFFFULL));
}

/* ----------------------------------------------------------------------
   the warm starts' fix (internal, BEDLOAD/CONTACT_MEMORY): found by its ID, or
   created. The ID is fixed, so that read_restart hands the fix its rows.
------------------------------------------------------------------------- */

std::string PairBedloadRestitution::contact_memory_id() const
{
  return "BEDLOAD_CONTACT_MEMORY";
}

void PairBedloadRestitution::find_contact_memory()
{
  Fix *fix = BEDLOAD::find_fix_by_id(modify, contact_memory_id());
  if (!fix) fix = modify->add_fix(contact_memory_id() + " all BEDLOAD/CONTACT_MEMORY");
  contact_memory = dynamic_cast<FixBedloadContactMemory *>(fix);
  if (!contact_memory)
    error->all(FLERR, "pair bedload/restitution: fix {} is not the style's own contact memory",
               contact_memory_id());
}

/* ----------------------------------------------------------------------
   the targets of each contact from the velocities before the solve. A contact
   that closes within the step and approaches fast enough to rebound (e_n times
   its approach at least the rest speed, g' dt) is an impact: Walton's law,
   u_n >= -e_n u_n0 and, where it sticks, u_t = -beta0 u_t0. Any other contact
   rests: it may close its gap in the step but not overlap, u_n >= -gap / dt,
   and sticks where the cone allows (u_t = 0). Without restitution every
   contact rests.
------------------------------------------------------------------------- */

// the grains as the solve kernels see them: LAMMPS's v and omega, the inverse masses and
// moments of inertia of this step, the contact counts
BEDLOAD::SolveBodies PairBedloadRestitution::solve_bodies()
{
  BEDLOAD::SolveBodies s;
  s.v = atom->v;
  s.omega = atom->omega;
  s.inv_mass = f_inv_mass.data();
  s.inv_inertia = f_inv_inertia.data();
  s.count = solve_count;
  s.colour_count = f_colour_count.data();
  s.nlocal = atom->nlocal;
  return s;
}

void PairBedloadRestitution::friction_targets(bool restitution)
{
  const double dt = update->dt;
  BEDLOAD::SolveBodies s = solve_bodies();
  for (size_t k = 0; k < fcontacts.size(); k++) {
    FrictionContact &c = fcontacts[k];
    FrictionInfo &info = finfo[k];
    if (colour_sweeps)
      BEDLOAD::set_colour_masses(c, s);
    else
      BEDLOAD::set_split_masses(c, s);
    const double un = info.u0.dot(c.normal);
    const bool closes = info.gap + dt * un <= 0.0;
    info.impacting = restitution && un < 0.0 && closes && info.e_n * -un >= info.rest;
    if (info.impacting) {
      c.target_n = -info.e_n * un;
      c.target_t = -info.beta0 * (info.u0 - un * c.normal);
    } else {
      c.target_n = -std::max(info.gap, 0.0) / dt;
      c.target_t = Vec3::Zero();
    }
    c.impulse_n = 0.0;
    c.impulse_t = Vec3::Zero();
  }
}

/* ----------------------------------------------------------------------
   warm start: a resting contact starts from its impulse of the last step (its
   tangential part in the new tangent plane, within the cone), as the grain
   that is local here (a, or else b) kept it. The rows move with the grains,
   so the start does not depend on the decomposition, on neighbor list
   rebuilds or on where a run starts.
------------------------------------------------------------------------- */

void PairBedloadRestitution::friction_warm_start()
{
  const int nlocal = atom->nlocal;
  for (size_t k = 0; k < fcontacts.size(); k++) {
    if (finfo[k].impacting) continue;
    FrictionContact &c = fcontacts[k];
    const int body = c.a < nlocal ? c.a : c.b;
    const double *last = contact_memory->find(body, partner_id(static_cast<int>(k), body));
    if (!last) continue;
    Vec3 pt(last[1], last[2], last[3]);
    pt -= pt.dot(c.normal) * c.normal;
    const double limit = c.mu * last[0], size = pt.norm();
    if (size > limit) pt *= size > 0.0 ? limit / size : 0.0;
    c.impulse_n = last[0];
    c.impulse_t = pt;
  }
  BEDLOAD::SolveBodies s = solve_bodies();
  BEDLOAD::apply_accumulated(fcontacts, fadj, s);
  comm_mode = COMM_VEL_OMEGA;
  BEDLOAD::forward_comm(comm, this);
}

/* ----------------------------------------------------------------------
   the impact stage (keyword impact_depth N): the step's impacts solved first
   over the contacts within N hops of an impact only (the grains an impact
   reaches while it lasts), the rest of the network absent; then every
   contact rests (plastic) in the solve that follows. Hops are counted over
   grains, the ghosts' from their owners, so the same contacts take part on
   any ranks. Returns the sweeps.
------------------------------------------------------------------------- */

int PairBedloadRestitution::friction_impact_stage(double tolerance, bool &converged)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const size_t n = fcontacts.size();
  f_impact_impulse.assign(n, 0.0);
  int here = 0, anywhere = 0;
  for (size_t k = 0; k < n; k++)
    if (finfo[k].impacting) here = 1;
  MPI_Allreduce(&here, &anywhere, 1, MPI_INT, MPI_MAX, world);
  if (!anywhere) return 0;
  constexpr double far = 1e30;
  f_level.assign(nall, far);
  for (size_t k = 0; k < n; k++) {
    if (!finfo[k].impacting) continue;
    const FrictionContact &c = fcontacts[k];
    if (c.a < nlocal) f_level[c.a] = 0.0;
    if (c.b >= 0 && c.b < nlocal) f_level[c.b] = 0.0;
  }
  comm_mode = COMM_LEVEL;
  BEDLOAD::forward_comm(comm, this);
  for (int hop = 1; hop <= impact_depth; hop++) {
    const double previous = hop - 1;
    for (size_t k = 0; k < n; k++) {
      const FrictionContact &c = fcontacts[k];
      if (c.b < 0) continue;
      if (f_level[c.a] == previous && c.b < nlocal && f_level[c.b] > hop) f_level[c.b] = hop;
      if (f_level[c.b] == previous && c.a < nlocal && f_level[c.a] > hop) f_level[c.a] = hop;
    }
    BEDLOAD::forward_comm(comm, this);
  }
  f_include.assign(n, 0);
  for (size_t k = 0; k < n; k++) {
    const FrictionContact &c = fcontacts[k];
    const double nearest = std::min(f_level[c.a], c.b >= 0 ? f_level[c.b] : far);
    f_include[k] = (finfo[k].impacting || nearest < impact_depth) ? 1 : 0;
  }
  const int sweeps = friction_solve(tolerance, converged, f_include.data());
  // then every contact rests: the impacts are in the velocities
  f_impacting.resize(n);
  for (size_t k = 0; k < n; k++) {
    f_impacting[k] = finfo[k].impacting ? 1 : 0;
    f_impact_impulse[k] = fcontacts[k].impulse_n;
  }
  friction_targets(false);
  for (size_t k = 0; k < n; k++) finfo[k].impacting = f_impacting[k] != 0;
  return sweeps;
}

int PairBedloadRestitution::friction_solve(double tolerance, bool &converged, const char *include)
{
  BEDLOAD::SolveBodies s = solve_bodies();
  double residual = 0.0;
  bool done = true;
  auto exchange = [&] {
    comm_mode = COMM_VEL_OMEGA;
    BEDLOAD::forward_comm(comm, this);
  };
  auto reduce_max = [&](double local) {
    double global = local;
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, world);
    return global;
  };
  // after colour k: on one rank, only the periodic images that k changed and contacts use
  // (copies of their owners' rows, as the forward communication would give them)
  double **v = atom->v;
  double **omega = atom->omega;
  auto exchange_colour = [&](int k) {
    if (!f_refresh_local) {
      exchange();
      return;
    }
    for (int e = f_refresh_start[k]; e < f_refresh_start[k + 1]; e += 2) {
      const int ghost = f_refresh[e], owner = f_refresh[e + 1];
      for (int d = 0; d < 3; d++) {
        v[ghost][d] = v[owner][d];
        omega[ghost][d] = omega[owner][d];
      }
    }
  };
  int sweeps = 0;
  if (colour_sweeps) {
    sweeps =
        BEDLOAD::coloured_sweeps(fcontacts, fadj, s, f_colour_active, max_iterations, tolerance,
                                 exchange_colour, reduce_max, residual, done, include);
    if (f_refresh_local) exchange();    // every ghost as the forward communication leaves it
  } else {
    sweeps =
        BEDLOAD::friction_sweeps(fcontacts, fadj, s, atom->nlocal + atom->nghost, max_iterations,
                                 tolerance, sweep_memory, exchange, reduce_max, residual, done);
  }
  converged = converged && done;
  exit_residual = residual;
  return sweeps;
}

/* ----------------------------------------------------------------------
   on one rank every ghost is a periodic image of a local grain: the ghosts each
   colour's updates change and the solve reads, with their owners, so that the
   coloured sweeps copy those rows instead of communicating every ghost after
   every colour (the same values: the forward communication copies them too)
------------------------------------------------------------------------- */

void PairBedloadRestitution::build_refresh_lists()
{
  f_refresh_local = false;
  if (comm->nprocs != 1 || atom->map_style == Atom::MAP_NONE) return;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  // each ghost a contact reads, with its owner, found once (-1: no contact reads it)
  f_ghost_owner.assign(static_cast<size_t>(nall - nlocal), -1);
  for (const FrictionContact &c : fcontacts)
    for (const int body : {c.a, c.b}) {
      if (body < nlocal || f_ghost_owner[body - nlocal] >= 0) continue;
      const int owner = atom->map(atom->tag[body]);
      if (owner < 0 || owner >= nlocal) return;    // not an image of a local grain
      f_ghost_owner[body - nlocal] = owner;
    }
  // counted, then filled: per colour, the ghosts in increasing index
  constexpr int colours = BEDLOAD::kSolveColours;
  f_refresh_start.assign(colours + 1, 0);
  for (int g = nlocal; g < nall; g++) {
    const int owner = f_ghost_owner[g - nlocal];
    if (owner < 0) continue;
    const double *count = &f_colour_count[static_cast<size_t>(owner) * colours];
    for (int k = 0; k < colours; k++)
      if (count[k] > 0.0) f_refresh_start[k + 1] += 2;
  }
  for (int k = 0; k < colours; k++) f_refresh_start[k + 1] += f_refresh_start[k];
  f_refresh.resize(f_refresh_start[colours]);
  f_refresh_fill.assign(f_refresh_start.begin(), f_refresh_start.end() - 1);
  for (int g = nlocal; g < nall; g++) {
    const int owner = f_ghost_owner[g - nlocal];
    if (owner < 0) continue;
    const double *count = &f_colour_count[static_cast<size_t>(owner) * colours];
    for (int k = 0; k < colours; k++)
      if (count[k] > 0.0) {
        f_refresh[f_refresh_fill[k]++] = g;
        f_refresh[f_refresh_fill[k]++] = owner;
      }
  }
  f_refresh_local = true;
}

// each local grain keeps its resting contacts' impulses, in the order of its partners' IDs
// (so which are kept, should a row fill, does not depend on the ranks either)
void PairBedloadRestitution::friction_keep_warm()
{
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    contact_memory->clear(i);
    for (int e = fadj.start[i]; e < fadj.start[i + 1]; e++) {
      const int k = std::abs(fadj.entries[e]) - 1;
      const FrictionContact &c = fcontacts[k];
      if (finfo[k].impacting || c.impulse_n <= 0.0) continue;
      if (!contact_memory->add(i, partner_id(k, i), c.impulse_n, c.impulse_t.data())) break;
    }
  }
}

// kinetic energy, translational (inertial mass) and rotational, of the mobile grains with
// contacts, all ranks
double PairBedloadRestitution::friction_energy()
{
  const BEDLOAD::SolveBodies s = solve_bodies();
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (solve_count[i] > 0.0) local += BEDLOAD::body_kinetic_energy(s, i);
  double total = local;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total;
}

void PairBedloadRestitution::friction_restore()
{
  double **v = atom->v;
  double **omega = atom->omega;
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) {
      v[i][k] = f_before[6 * i + k];
      omega[i][k] = f_before[6 * i + 3 + k];
    }
  comm_mode = COMM_VEL_OMEGA;
  BEDLOAD::forward_comm(comm, this);
}

/* ----------------------------------------------------------------------
   post-stabilisation: where the post-contact velocities would leave a contact
   overlapping by more than the tolerance at the end of the step (an unconverged
   solve, or an overlap given at the start), the grains are moved apart in
   position only, before fix bedload/drag moves them with those velocities, so no
   energy enters (Jacobi, mass splitting, as the seed's projection). Returns the
   passes; worst gets the largest end-of-step overlap left (fraction of the reach).
------------------------------------------------------------------------- */

int PairBedloadRestitution::friction_positions(double &worst)
{
  double **x = atom->x;
  double **v = atom->v;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const double allowed = overlap_tolerance;
  const double pushed_to = kPushTarget * overlap_tolerance;
  // a grain pair's overlap at the end of the step, moving with its velocities now
  auto end_overlap = [&](const FrictionContact &c, double &reach) {
    reach = atom->radius[c.a] + atom->radius[c.b];
    Vec3 r = Vec3::Zero();
    for (int d = 0; d < 3; d++) r[d] = x[c.a][d] + dt * v[c.a][d] - (x[c.b][d] + dt * v[c.b][d]);
    return reach - r.norm();
  };
  // the pushes are Jacobi over all contacts: after coloured sweeps, whose masses were split
  // by the colour counts, the masses split by each grain's count of all its contacts
  if (colour_sweeps) {
    const BEDLOAD::SolveBodies bodies = solve_bodies();
    for (FrictionContact &c : fcontacts) BEDLOAD::set_split_masses(c, bodies);
  }
  // bed contacts: the gap at the start is measured from the grain's position then
  std::vector<double> &bed_start = f_bed_start;
  bed_start.assign(fcontacts.size(), 0.0);
  for (size_t k = 0; k < fcontacts.size(); k++)
    if (fcontacts[k].b < 0) {
      const double *xa = x[fcontacts[k].a];
      bed_start[k] = Vec3(xa[0], xa[1], xa[2]).dot(fcontacts[k].normal);
    }
  auto overlap_of = [&](size_t k, double &reach) {
    const FrictionContact &c = fcontacts[k];
    if (c.b >= 0) return end_overlap(c, reach);
    reach = atom->radius[c.a];
    const double *xa = x[c.a], *va = v[c.a];
    const double along =
        Vec3(xa[0] + dt * va[0], xa[1] + dt * va[1], xa[2] + dt * va[2]).dot(c.normal);
    return -(finfo[k].gap + along - bed_start[k]);
  };
  // the sweep budget (keyword iterations) bounds the velocity phase; the pushes go on to
  // the overlap tolerance, so that a small budget still keeps the grains apart
  const int position_cap = std::max(max_iterations, kMaxPositionPasses);
  int passes = 0;
  for (int scan = 0;; scan++) {
    // pairs the post-contact velocities bring into overlap that were not contacts of the
    // solve (too far apart for it at the start of the step): pushed apart with the others
    if (scan < kPushScans && add_overlapping_pairs(allowed)) {
      // the split masses with the new counts (the solve is done: only the normal one is used)
      const BEDLOAD::SolveBodies bodies = solve_bodies();
      for (FrictionContact &c : fcontacts) BEDLOAD::set_split_masses(c, bodies);
      bed_start.resize(fcontacts.size(), 0.0);
    }
    const int scanned = passes;
    for (;;) {
      double local_worst = 0.0;
      for (size_t k = 0; k < fcontacts.size(); k++) {
        FrictionContact &c = fcontacts[k];
        double reach = 0.0;
        const double overlap = overlap_of(k, reach);
        local_worst = std::max(local_worst, overlap / reach);
        c.step = Vec3::Zero();
        if (overlap > allowed * reach)
          c.step = (c.normal_mass * (overlap - pushed_to * reach)) * c.normal;
      }
      MPI_Allreduce(&local_worst, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
      if (worst <= allowed * (1.0 + 1e-9) || passes >= position_cap) break;
      // displacements: inverse mass times the pushes, in the adjacency's order
      for (int i = 0; i < nlocal; i++) {
        const int first = fadj.start[i], last = fadj.start[i + 1];
        if (first == last || f_inv_mass[i] == 0.0) continue;
        Vec3 sum = Vec3::Zero();
        for (int e = first; e < last; e++) {
          const int entry = fadj.entries[e];
          const Vec3 &step = fcontacts[std::abs(entry) - 1].step;
          if (entry > 0)
            sum += step;
          else
            sum -= step;
        }
        for (int d = 0; d < 3; d++) x[i][d] += f_inv_mass[i] * sum[d];
      }
      comm_mode = COMM_POS;
      BEDLOAD::forward_comm(comm, this);
      passes++;
    }
    // done when the last scan found nothing to push, or the caps
    if (passes == scanned || scan + 1 >= kPushScans || passes >= position_cap) return passes;
  }
}

/* ----------------------------------------------------------------------
   grain pairs of the neighbor list, not yet contacts, that the velocities now
   would leave overlapping by more than `allowed` (a fraction of the reach) at
   the end of the step: added to the contacts (for the position push only), the
   counts and the adjacency rebuilt. Returns true on every rank if any rank
   added one.
------------------------------------------------------------------------- */

bool PairBedloadRestitution::add_overlapping_pairs(double allowed)
{
  double **x = atom->x;
  double **v = atom->v;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  // the keys of the step's grain-grain contacts, gathered once the first overlapping pair
  // is found (most steps have none); the set is kept, so its buckets are not reallocated
  std::unordered_set<std::uint64_t> &known = f_known_pairs;
  bool gathered = false;
  const size_t contacts_before = fcontacts.size();
  int added = 0;
  const int inum = list->inum;
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      if (tag[j] == tag[i] || (frozen(i) && frozen(j))) continue;
      const int a = tag[i] < tag[j] ? i : j, b = tag[i] < tag[j] ? j : i;
      Vec3 r = Vec3::Zero();
      for (int d = 0; d < 3; d++) r[d] = x[a][d] + dt * v[a][d] - (x[b][d] + dt * v[b][d]);
      const double reach = atom->radius[a] + atom->radius[b];
      // most pairs are clear: rejected without a root (with a margin for the rounding)
      const double closest = reach * (1.0 - allowed);
      if (r.squaredNorm() > closest * closest * (1.0 + 1e-12)) continue;
      const double distance = r.norm();
      if (distance >= reach * (1.0 - allowed) || distance <= 0.0) continue;
      const std::uint64_t key = pair_key(tag[a], tag[b]);
      if (!gathered) {
        known.clear();
        for (size_t k = 0; k < contacts_before; k++)
          if (fcontacts[k].b >= 0) known.insert(finfo[k].key);
        gathered = true;
      }
      if (known.count(key)) continue;
      FrictionContact c;
      c.a = a;
      c.b = b;
      c.normal = r / distance;
      c.lever_a = atom->radius[a];
      c.lever_b = atom->radius[b];
      FrictionInfo info;
      info.key = key;
      info.partner_of_a = static_cast<double>(tag[b]);
      info.partner_of_b = static_cast<double>(tag[a]);
      info.gap = distance - reach;
      info.e_n = info.beta0 = info.rest = 0.0;
      info.u0 = Vec3::Zero();
      info.impacting = false;
      fcontacts.push_back(c);
      finfo.push_back(info);
      if (a < nlocal) solve_count[a] += 1.0;
      if (b < nlocal) solve_count[b] += 1.0;
      added = 1;
    }
  }
  int any = 0;
  MPI_Allreduce(&added, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return false;
  comm_mode = COMM_COUNT;
  BEDLOAD::forward_comm(comm, this);
  build_friction_adjacency();
  return true;
}

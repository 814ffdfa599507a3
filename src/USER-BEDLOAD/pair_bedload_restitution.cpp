/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   pair bedload/restitution: hard-sphere collisions (doc/model.md, Eqs. 4-6).

   Method (see doc/pair_bedload_restitution.rst): after the grains moved,
   collisions of the step are resolved in rounds. In a round every grain
   finds its earliest event (a collision, found by interpolating back along
   the pair's straight relative path to contact, or a push-apart of a pair
   left overlapping); pairs whose two grains name each other are resolved
   at once, as exact binary collisions. They are disjoint, so the result does
   not depend on the order of the neighbor list or on the number of ranks,
   and kinetic energy never grows. Rounds stop when nothing is left to do,
   or after `rounds` rounds (bounded work per step).
------------------------------------------------------------------------- */

#include "pair_bedload_restitution.h"

#include "atom.h"
#include "bedload_args.h"
#include "bedload_common.h"
#include "bedload_compat.h"
#include "bedload_interfaces.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using BEDLOAD::Vec3;

namespace {
constexpr double kNoEvent = std::numeric_limits<double>::infinity();
constexpr double kSeparateKey = 2.0;    // push-aparts (keys in [2, 3)) after every collision
constexpr int kDefaultRounds = 10;
constexpr int kDefaultIterations = 1000;
// upper ends of the keywords' integers (each round and each sweep is work of every step)
constexpr long long kMaxRounds = 1000000000;
constexpr long long kMaxIterations = 1000000;
// pairs closer than (1 + kNearGap)(r_i + r_j) at the end of the rounds enter the solve as
// resting contacts, so that its impulses cannot drive touching grains into each other
constexpr double kNearGap = 0.01;
// the solve pushes overlapping pairs apart to this fraction of the tolerance, so that the
// simultaneous (Jacobi) pushes of a grain's pairs settle below the tolerance
constexpr double kPushTarget = 0.5;
constexpr double kEnergyRoundOff = 1e-12;
// the velocity solve stops when no target is missed by more than this fraction of the
// overlap tolerance per step (a miss of w leaves an overlap of w dt)
constexpr double kVelocityTolerance = 0.01;
}    // namespace

/* ---------------------------------------------------------------------- */

PairBedloadRestitution::PairBedloadRestitution(LAMMPS *lmp) :
    Pair(lmp), e_p(nullptr), f_p(nullptr), cut(nullptr), law_id(nullptr), mu(nullptr),
    beta0(nullptr), frictional(0), maxrad(nullptr), max_rounds(kDefaultRounds),
    overlap_tolerance(0.01), solve_enabled(true), max_iterations(kDefaultIterations),
    colour_sweeps(false), rest_auto(true), rest_speed_set(0.0), path_start(nullptr),
    best_tau(nullptr), best_partner(nullptr), best_index(nullptr), changed(nullptr),
    recompute(nullptr), nmax_work(0), total_collisions(0.0), frozen_groupbit(0),
    comm_mode(COMM_STATE), last_impulse_step(-1), solve_count(nullptr), v_before(nullptr),
    contact_start(nullptr), solve_out{}, run_missed(0.0), total_missed(0.0), total_unconverged(0.0),
    total_fallbacks(0.0), missed_warned(false), contact_memory(nullptr), bed(nullptr),
    observer(nullptr)
{
  BEDLOAD::cite_model(lmp);
  single_enable = 0;
  restartinfo = 1;
  writedata = 1;
  no_virial_fdotr_compute = 1;
  comm_forward = std::max(8, BEDLOAD::kSolveColours);
  nextra = NOUT;
  pvector = new double[nextra];
  for (int k = 0; k < nextra; k++) pvector[k] = 0.0;
}

PairBedloadRestitution::~PairBedloadRestitution()
{
  delete[] pvector;
  free_work();
  // the warm starts go with the style (LAMMPS deletes the pair styles before the fixes)
  if (contact_memory && modify && BEDLOAD::find_fix_by_id(modify, contact_memory_id()))
    modify->delete_fix(contact_memory_id());
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(e_p);
    memory->destroy(f_p);
    memory->destroy(cut);
    memory->destroy(law_id);
    memory->destroy(mu);
    memory->destroy(beta0);
    delete[] maxrad;
  }
}

/* ---------------------------------------------------------------------- */

void PairBedloadRestitution::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(e_p, n + 1, n + 1, "pair:e_p");
  memory->create(f_p, n + 1, n + 1, "pair:f_p");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(law_id, n + 1, n + 1, "pair:law_id");
  memory->create(mu, n + 1, n + 1, "pair:mu");
  memory->create(beta0, n + 1, n + 1, "pair:beta0");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      law_id[i][j] = BEDLOAD::ContactRestitutionId;
      mu[i][j] = beta0[i][j] = 0.0;
    }
  maxrad = new double[n + 1];
}

/* ----------------------------------------------------------------------
   pair_style bedload/restitution [rounds N] [tolerance t] [frozen group-ID]
     [solve yes/no] [iterations N] [rest auto/v]
   A keyword left out keeps its value (the default, or what a restart file or an
   earlier pair_style command of this style set).
------------------------------------------------------------------------- */

void PairBedloadRestitution::settings(int narg, char **arg)
{
  static const char *const kStyle = "pair bedload/restitution";
  // each keyword and what its value must be
  static const struct {
    const char *name, *needs;
  } kKeywords[] = {{"rounds", "an integer N >= 1"},
                   {"tolerance", "a fraction 0 <= t < 0.5"},
                   {"frozen", "a group ID"},
                   {"solve", "yes or no"},
                   {"iterations", "an integer N >= 1"},
                   {"rest", "auto or a speed >= 0"},
                   {"sweeps", "jacobi or colours"},
                   {"impact_depth", "all or an integer N >= 0"}};
  std::vector<std::string> given;
  int iarg = 0;
  while (iarg < narg) {
    const std::string keyword = arg[iarg];
    const char *needs = nullptr;
    for (const auto &known : kKeywords)
      if (keyword == known.name) needs = known.needs;
    if (!needs)
      error->all(FLERR,
                 "{}: unknown keyword '{}' (valid: rounds, tolerance, frozen, solve, iterations, "
                 "rest, sweeps, impact_depth)",
                 kStyle, keyword);
    if (std::find(given.begin(), given.end(), keyword) != given.end())
      error->all(FLERR, "{}: keyword '{}' is given twice (give each keyword once)", kStyle,
                 keyword);
    given.push_back(keyword);
    if (iarg + 1 >= narg) error->all(FLERR, "{}: keyword '{}' needs {}", kStyle, keyword, needs);
    const char *value = arg[iarg + 1];
    if (keyword == "rounds") {
      max_rounds = static_cast<int>(
          BEDLOAD::integer_arg(lmp, kStyle, "keyword 'rounds'", value, 1, kMaxRounds));
    } else if (keyword == "tolerance") {
      // a fraction of r_i + r_j: below one half, so that a pushed-apart pair is apart
      overlap_tolerance =
          BEDLOAD::number_arg(lmp, kStyle, "keyword 'tolerance' (a fraction of r_i + r_j)", value,
                              {0.0, 0.5, false, true});
    } else if (keyword == "frozen") {
      const int igroup = group->find(value);
      if (igroup < 0)
        error->all(FLERR, "{}: group '{}' for keyword 'frozen' not found (define it first)", kStyle,
                   value);
      frozen_group = value;
      frozen_groupbit = group->bitmask[igroup];
    } else if (keyword == "solve") {
      const std::string choice = value;
      if (choice == "yes" || choice == "on")
        solve_enabled = true;
      else if (choice == "no" || choice == "off")
        solve_enabled = false;
      else
        error->all(FLERR, "{}: keyword 'solve' needs yes or no, got '{}'", kStyle, choice);
    } else if (keyword == "iterations") {
      max_iterations = static_cast<int>(
          BEDLOAD::integer_arg(lmp, kStyle, "keyword 'iterations'", value, 1, kMaxIterations));
    } else if (keyword == "sweeps") {
      const std::string choice = value;
      if (choice == "jacobi")
        colour_sweeps = false;
      else if (choice == "colours")
        colour_sweeps = true;
      else
        error->all(FLERR, "{}: keyword 'sweeps' needs jacobi or colours, got '{}'", kStyle, choice);
    } else if (keyword == "impact_depth") {
      if (strcmp(value, "all") == 0)
        impact_depth = -1;
      else
        impact_depth = static_cast<int>(BEDLOAD::integer_arg(
            lmp, kStyle, "keyword 'impact_depth' (all, or an integer N >= 0)", value, 0, 1000));
    } else if (keyword == "rest") {
      if (strcmp(value, "auto") == 0) {
        rest_auto = true;
      } else {
        rest_speed_set = BEDLOAD::number_arg(lmp, kStyle, "keyword 'rest' (auto, or a speed)",
                                             value, BEDLOAD::non_negative());
        rest_auto = false;
      }
    }
    iarg += 2;
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J e_p f_p
   pair_coeff I J restitution e_p f_p
   pair_coeff I J walton e_n mu beta0
------------------------------------------------------------------------- */

void PairBedloadRestitution::coeff(int narg, char **arg)
{
  static const char *const kStyle = "pair bedload/restitution";
  const bool named = narg >= 3 &&
      BEDLOAD::find_model(BEDLOAD::contact_laws(), BEDLOAD::kNumContactLaws, arg[2]) >= 0;
  if (!named && narg != 4)
    error->all(FLERR,
               "pair_coeff for {} needs I J e_p f_p, got {} values (or I J walton e_n mu beta0, "
               "I J restitution e_p f_p)",
               kStyle, narg);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  BEDLOAD::ContactLaw law;
  if (named) {
    int used = 0;
    const std::string problem =
        BEDLOAD::read_contact_law("pair_coeff", arg + 2, narg - 2, law, used);
    if (!problem.empty()) error->all(FLERR, "{}: {}", kStyle, problem);
    if (2 + used != narg)
      error->all(FLERR, "pair_coeff for {} with the {} law needs I J {} {}, got {} values", kStyle,
                 arg[2], arg[2], BEDLOAD::contact_laws()[law.id].usage, narg);
  } else {
    law.restitution.e = BEDLOAD::number_arg(lmp, kStyle, "pair_coeff e_p (tangential restitution)",
                                            arg[2], BEDLOAD::between(0.0, 1.0));
    law.restitution.f = BEDLOAD::number_arg(lmp, kStyle, "pair_coeff f_p (normal restitution)",
                                            arg[3], BEDLOAD::between(0.0, 1.0));
  }
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      law_id[i][j] = law.id;
      if (law.frictional()) {
        e_p[i][j] = 0.0;
        f_p[i][j] = law.walton.e_n;
        mu[i][j] = law.walton.mu;
        beta0[i][j] = law.walton.beta0;
      } else {
        e_p[i][j] = law.restitution.e;
        f_p[i][j] = law.restitution.f;
        mu[i][j] = beta0[i][j] = 0.0;
      }
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0)
    error->all(FLERR, "{}: pair_coeff {} {} sets no type pair (give I <= J)", kStyle, arg[0],
               arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairBedloadRestitution::init_style()
{
  BEDLOAD::require_sphere_grains(lmp, "pair bedload/restitution");
  if (domain->triclinic) error->all(FLERR, "pair bedload/restitution requires an orthogonal box");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "pair bedload/restitution requires ghost velocities: use 'comm_modify vel yes'");
  if (force->newton_pair == 0 && comm->nprocs > 1)
    error->warning(FLERR, "pair bedload/restitution does not use newton_pair; ignoring it");
  check_frictional();
  if (frictional) find_contact_memory();
  BEDLOAD::request_half_newtoff_neighbor_list(neighbor, this, instance_me);
  if (neighbor->delay > 0 || neighbor->every > 1 || !neighbor->dist_check)
    error->warning(FLERR,
                   "pair bedload/restitution: a neighbor list built only every {} steps after a "
                   "delay of {} can miss collisions: use 'neigh_modify delay 0 every 1 check yes'",
                   neighbor->every, neighbor->delay);

  // largest grain radius of each type: the contact distance bounds the cutoff
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = std::max(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(local.data(), maxrad, ntypes + 1, MPI_DOUBLE, MPI_MAX, world);

  check_grains();
  if (!frozen_group.empty()) {
    // the group of the keyword, as it is now (the ID must still name a group)
    const int igroup = group->find(frozen_group);
    if (igroup < 0)
      error->all(FLERR,
                 "pair bedload/restitution: group '{}' of keyword 'frozen' no longer exists "
                 "(define it again, or give pair_style without 'frozen')",
                 frozen_group);
    frozen_groupbit = group->bitmask[igroup];
    check_frozen_not_moved();
  }

  // what the other styles offer (bedload_interfaces.h): the fluid's inertia (the same
  // inertial mass as fix bedload/drag's, m + C_M rho V), the bed, for grains squeezed
  // against it, and an observer of the collisions; the first fix that offers each
  fluid = BEDLOAD::FluidInertia();    // none: the grains' own masses, no rest rule
  bool fluid_found = false;
  bed = nullptr;
  observer = nullptr;
  for (int i = 0; i < modify->nfix; i++) {
    Fix *fix = modify->fix[i];
    int dim = 0;
    const auto *fluid =
        static_cast<const BEDLOAD::FluidInertia *>(fix->extract(BEDLOAD::kFluidInterface, dim));
    if (fluid && !fluid_found) {
      this->fluid = *fluid;
      fluid_found = true;
    }
    if (!bed)
      bed = static_cast<BEDLOAD::BedConstraint *>(fix->extract(BEDLOAD::kBedInterface, dim));
    if (!observer)
      observer =
          static_cast<BEDLOAD::CollisionObserver *>(fix->extract(BEDLOAD::kObserverInterface, dim));
  }
}

/* ----------------------------------------------------------------------
   every grain a sphere of finite, positive radius and mass: contact distances,
   normals and inertial masses divide by them
------------------------------------------------------------------------- */

void PairBedloadRestitution::check_grains()
{
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const tagint *tag = atom->tag;
  // the lowest atom ID of a bad grain, over all ranks (MAXTAGINT: none)
  tagint local[2] = {MAXTAGINT, MAXTAGINT}, all[2] = {MAXTAGINT, MAXTAGINT};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(std::isfinite(radius[i]) && radius[i] > 0.0)) local[0] = std::min(local[0], tag[i]);
    if (!(std::isfinite(rmass[i]) && rmass[i] > 0.0)) local[1] = std::min(local[1], tag[i]);
  }
  MPI_Allreduce(local, all, 2, MPI_LMP_TAGINT, MPI_MIN, world);
  if (all[0] != MAXTAGINT)
    error->all(FLERR,
               "pair bedload/restitution: every grain needs a finite diameter > 0 (set ... "
               "diameter), atom {} has none",
               all[0]);
  if (all[1] != MAXTAGINT)
    error->all(FLERR,
               "pair bedload/restitution: every grain needs a finite mass > 0 (set ... density "
               "or mass), atom {} has none",
               all[1]);
}

/* ----------------------------------------------------------------------
   frozen grains have infinite mass in collisions and never move: a fix
   bedload/drag that integrates some of them contradicts that
------------------------------------------------------------------------- */

void PairBedloadRestitution::check_frozen_not_moved()
{
  const int *mask = atom->mask;
  for (int f = 0; f < modify->nfix; f++) {
    Fix *fix = modify->fix[f];
    int dim = 0;
    if (!fix->extract(BEDLOAD::kFluidInterface, dim)) continue;    // moves grains in the fluid
    const int both = frozen_groupbit | fix->groupbit;
    bigint local = 0, shared = 0;
    for (int i = 0; i < atom->nlocal; i++)
      if ((mask[i] & both) == both) local++;
    MPI_Allreduce(&local, &shared, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    if (shared > 0)
      error->all(FLERR,
                 "pair bedload/restitution: {} grain(s) of the frozen group '{}' (keyword "
                 "'frozen': infinite mass, never moved) are in group '{}' of fix bedload/drag "
                 "'{}', which moves them: give fix {} a group without the frozen grains{}",
                 shared, frozen_group, group->names[fix->igroup], fix->id, fix->id,
                 frozen_group == "all"
                     ? " and 'frozen' a group of bed grains only"
                     : " (e.g. 'group mobile subtract all " + frozen_group + "')");
  }
}

/* ---------------------------------------------------------------------- */

double PairBedloadRestitution::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    // mixing (LAMMPS has checked that every type has its own coefficients): geometric
    // mean, as LAMMPS mixes energies; beta0 (from -1 to 1) arithmetic
    // (one law on every type pair: init_style checked it)
    law_id[i][j] = law_id[i][i];
    e_p[i][j] = std::sqrt(e_p[i][i] * e_p[j][j]);
    f_p[i][j] = std::sqrt(f_p[i][i] * f_p[j][j]);
    mu[i][j] = std::sqrt(mu[i][i] * mu[j][j]);
    beta0[i][j] = 0.5 * (beta0[i][i] + beta0[j][j]);
  }
  e_p[j][i] = e_p[i][j];
  f_p[j][i] = f_p[i][j];
  law_id[j][i] = law_id[i][j];
  mu[j][i] = mu[i][j];
  beta0[j][i] = beta0[i][j];
  cut[i][j] = cut[j][i] = maxrad[i] + maxrad[j];
  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

void PairBedloadRestitution::free_work()
{
  memory->destroy(path_start);
  memory->destroy(best_tau);
  memory->destroy(best_partner);
  memory->destroy(best_index);
  memory->destroy(changed);
  memory->destroy(recompute);
  memory->destroy(solve_count);
  memory->destroy(v_before);
  memory->destroy(contact_start);
}

void PairBedloadRestitution::grow_work()
{
  const int nall = atom->nlocal + atom->nghost;
  if (nall <= nmax_work) return;
  nmax_work = atom->nmax > nall ? atom->nmax : nall;
  free_work();
  memory->create(path_start, nmax_work, "pair:path_start");
  memory->create(best_tau, nmax_work, "pair:best_tau");
  memory->create(best_partner, nmax_work, "pair:best_partner");
  memory->create(best_index, nmax_work, "pair:best_index");
  memory->create(changed, nmax_work, "pair:changed");
  memory->create(recompute, nmax_work, "pair:recompute");
  memory->create(solve_count, nmax_work, "pair:solve_count");
  memory->create(v_before, 3 * nmax_work, "pair:v_before");
  memory->create(contact_start, nmax_work, "pair:contact_start");
}

// rebound speed below which a contact of a and b rests: the larger of the two grains'
// (a frozen grain has none)
double PairBedloadRestitution::rest_speed(int a, int b) const
{
  if (!rest_auto) return rest_speed_set;
  if (fluid.gravity <= 0.0) return 0.0;
  double speed = 0.0;
  for (const int i : {a, b}) {
    if (frozen(i)) continue;
    const double d = 2.0 * atom->radius[i];
    const double g_eff = BEDLOAD::submerged_gravity(atom->rmass[i], d, fluid);
    speed = std::max(speed, BEDLOAD::rest_speed(g_eff, update->dt));
  }
  return speed;
}

double PairBedloadRestitution::inertial_mass(int i) const
{
  return BEDLOAD::inertial_mass(atom->rmass[i], 2.0 * atom->radius[i], fluid);
}

/* ----------------------------------------------------------------------
   next event of the pair (a, b), a the lower atom ID, from the state of this
   round. The pair moves in straight lines with its current velocities since
   the later of the two path starts; a collision is the first moment along
   that relative path at which the centres are r_a + r_b apart and approach.
------------------------------------------------------------------------- */

BEDLOAD_ALWAYS_INLINE PairBedloadRestitution::EventKind
PairBedloadRestitution::next_event(int a, int b, double &tau, Vec3 &normal) const
{
  const double *xa = atom->x[a], *xb = atom->x[b];
  const double *va = atom->v[a], *vb = atom->v[b];
  const double reach = atom->radius[a] + atom->radius[b];
  const Vec3 r1(xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]);
  const Vec3 w(va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]);
  const double start = std::max(path_start[a], path_start[b]);
  const Vec3 r0 = r1 - ((1.0 - start) * update->dt) * w;
  const double along = BEDLOAD::swept_sphere_contact(r0, r1, Vec3::Zero(), reach);
  if (along >= 0.0) {
    tau = start + (1.0 - start) * along;
    const Vec3 at = r0 + along * (r1 - r0);
    const double distance = at.norm();
    normal = distance > 0.0 ? Vec3(at / distance) : Vec3(0.0, 1.0, 0.0);
    // too slow to rebound (the rest rule): a resting contact, for the contact solve
    if (solve_enabled && f_p[atom->type[a]][atom->type[b]] * -w.dot(normal) < rest_speed(a, b))
      return EVENT_REST;
    return EVENT_COLLIDE;
  }
  // pushed apart to exactly the allowed distance, so a margin keeps round-off from
  // calling such a pair overlapping again
  const double allowed = reach * (1.0 - overlap_tolerance - 1e-9);
  if (r1.squaredNorm() < allowed * allowed) {
    const double distance = r1.norm();
    tau = kSeparateKey + distance / reach;    // after every collision; the deepest first
    normal = distance > 0.0 ? Vec3(r1 / distance) : Vec3(0.0, 1.0, 0.0);
    return EVENT_SEPARATE;
  }
  return EVENT_NONE;
}

// is (tau, partner ID) earlier than grain i's best so far? ties go to the lower ID
BEDLOAD_ALWAYS_INLINE bool PairBedloadRestitution::better(double tau, double partner, int i) const
{
  if (tau != best_tau[i]) return tau < best_tau[i];
  return best_partner[i] < 0.0 || partner < best_partner[i];
}

/* ----------------------------------------------------------------------
   the event of the pair of grains i and j (local or ghost, in either order: the event
   is computed with the lower atom ID first) for the bests of those of them asked for
------------------------------------------------------------------------- */

BEDLOAD_ALWAYS_INLINE void PairBedloadRestitution::consider_pair(int i, int j, bool for_i,
                                                                 bool for_j, int &rest_seen)
{
  const tagint itag = atom->tag[i], jtag = atom->tag[j];
  if (jtag == itag || (frozen(i) && frozen(j))) return;
  const bool i_first = itag < jtag;
  double tau;
  Vec3 normal;
  const EventKind kind = next_event(i_first ? i : j, i_first ? j : i, tau, normal);
  if (kind == EVENT_NONE) return;
  if (kind == EVENT_REST) {
    rest_seen = 1;
    return;
  }
  if (for_i && better(tau, static_cast<double>(jtag), i)) {
    best_tau[i] = tau;
    best_partner[i] = static_cast<double>(jtag);
    best_index[i] = j;
  }
  if (for_j && better(tau, static_cast<double>(itag), j)) {
    best_tau[j] = tau;
    best_partner[j] = static_cast<double>(itag);
    best_index[j] = i;
  }
}

/* ----------------------------------------------------------------------
   for every atom j (local or ghost), the local grains whose half list holds j
   (reverse_list[reverse_start[j] .. reverse_start[j + 1])): with the half list,
   every pair of a grain. Built when the neighbor list is.
------------------------------------------------------------------------- */

void PairBedloadRestitution::build_reverse_neighbors()
{
  const int nall = atom->nlocal + atom->nghost;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  reverse_start.assign(static_cast<size_t>(nall) + 1, 0);
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    for (int jj = 0; jj < numneigh[i]; jj++) reverse_start[(firstneigh[i][jj] & NEIGHMASK) + 1]++;
  }
  for (int j = 0; j < nall; j++) reverse_start[j + 1] += reverse_start[j];
  reverse_list.resize(reverse_start[nall]);
  std::vector<int> &fill = reverse_fill;    // next free place of each atom's list
  fill.assign(reverse_start.begin(), reverse_start.end() - 1);
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    for (int jj = 0; jj < numneigh[i]; jj++)
      reverse_list[fill[firstneigh[i][jj] & NEIGHMASK]++] = i;
  }
}

// no best event of grain i yet
BEDLOAD_ALWAYS_INLINE void PairBedloadRestitution::reset_best(int i)
{
  best_tau[i] = kNoEvent;
  best_partner[i] = -1.0;
  best_index[i] = -1;
}

// f(p) for every partner p of atom c in the half list: those of its own list (a local
// grain's) and the local grains whose lists hold it (the reverse list)
template <class F> BEDLOAD_ALWAYS_INLINE void PairBedloadRestitution::for_each_partner(int c, F f)
{
  if (c < atom->nlocal)
    for (int jj = 0; jj < list->numneigh[c]; jj++) f(list->firstneigh[c][jj] & NEIGHMASK);
  for (int r = reverse_start[c]; r < reverse_start[c + 1]; r++) f(reverse_list[r]);
}

/* ----------------------------------------------------------------------
   a round after the first: the bests of the local grains as a search over all
   pairs would find them, from the pairs whose events changed. A pair's event
   depends only on its two grains, so only pairs with a grain that the last
   round changed (changed_local; ghosts: their flag from COMM_STATE) have new
   events. A grain that changed, or whose best partner did, looks again over
   all its pairs; any other keeps its best and takes a changed pair's event
   where it is better (the least of (tau, partner ID) either way).
------------------------------------------------------------------------- */

void PairBedloadRestitution::find_changed_events(int &rest_seen)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;

  changed_ghosts.clear();
  for (int j = nlocal; j < nall; j++)
    if (changed[j] != 0.0) changed_ghosts.push_back(j);

  // the grains that look again: the changed ones, and those whose best partner changed
  looking_again.clear();
  for (const int c : changed_local) {
    recompute[c] = 1;
    looking_again.push_back(c);
  }
  const auto partner_changed = [&](int g, int c) {
    if (g < nlocal && !recompute[g] && best_index[g] == c) {
      recompute[g] = 1;
      looking_again.push_back(g);
    }
  };
  for (const std::vector<int> *changed_list : {&changed_local, &changed_ghosts})
    for (const int c : *changed_list)
      for_each_partner(c, [&](int g) {
        partner_changed(g, c);
      });
  for (const int g : looking_again) reset_best(g);

  // every pair of a grain that looks again; its partner, if local and keeping its best,
  // takes the event only if the pair changed
  for (const int g : looking_again) {
    const bool g_changed = changed[g] != 0.0;
    for_each_partner(g, [&](int p) {
      consider_pair(g, p, true, p < nlocal && !recompute[p] && g_changed, rest_seen);
    });
  }
  // the pairs of a changed ghost with local grains that keep their bests
  for (const int c : changed_ghosts)
    for (int r = reverse_start[c]; r < reverse_start[c + 1]; r++) {
      const int i = reverse_list[r];
      if (!recompute[i]) consider_pair(i, c, true, false, rest_seen);
    }
  for (const int g : looking_again) recompute[g] = 0;
}

/* ---------------------------------------------------------------------- */

void PairBedloadRestitution::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (frictional) {
    // the setup of a run has the last step's post-contact velocities: nothing to solve
    // (a solve there would also replace the warm starts with its impulses, about zero)
    if (!update->setupflag) friction_step();
    return;
  }
  grow_work();
  double **x = atom->x;
  double **v = atom->v;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double dt = update->dt;
  for (int i = 0; i < nall; i++) path_start[i] = 0.0;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  double step_collisions = 0.0, step_separations = 0.0;
  int rounds = 0;
  bool exhausted = true;
  int rest_seen = 0;    // a resting contact was found (this rank)
  int rest_any = 0;     // ... on any rank

  for (int round = 0; round < max_rounds; round++) {
    if (round > 0) {
      comm_mode = COMM_STATE;
      BEDLOAD::forward_comm(comm, this);
    }

    // every local grain's earliest event: in the first round from every pair; after it
    // only what the last round changed (find_changed_events)
    if (round == 0) {
      if (neighbor->ago == 0 || reverse_start.size() != static_cast<size_t>(nall) + 1)
        build_reverse_neighbors();
      changed_local.clear();    // the last step's
      for (int ii = 0; ii < inum; ii++) {
        const int i = ilist[ii];
        recompute[i] = 0;
        changed[i] = 0.0;
        reset_best(i);
      }
      // each pair once, for both of its grains where local (a ghost's best is found by the
      // rank that owns it, from its own copy of the pair)
      for (int ii = 0; ii < inum; ii++) {
        const int i = ilist[ii];
        const int *jlist = firstneigh[i];
        const int jnum = numneigh[i];
        for (int jj = 0; jj < jnum; jj++) {
          const int j = jlist[jj] & NEIGHMASK;
          consider_pair(i, j, true, j < nlocal, rest_seen);
        }
      }
    } else {
      find_changed_events(rest_seen);
    }
    comm_mode = COMM_BEST;
    BEDLOAD::forward_comm(comm, this);

    // resolve every pair whose two grains name each other (disjoint pairs)
    for (const int c : changed_local) changed[c] = 0.0;    // the first round cleared all
    changed_local.clear();
    int applied = 0;
    for (int ii = 0; ii < inum; ii++) {
      const int i = ilist[ii];
      const int j = best_index[i];
      if (j < 0 || best_partner[j] != static_cast<double>(tag[i])) continue;
      if (j < nlocal && tag[j] < tag[i]) continue;    // both local: done from the lower ID
      const bool i_first = tag[i] < tag[j];
      const int a = i_first ? i : j, b = i_first ? j : i;
      double tau = 0.0;
      Vec3 n;
      const EventKind kind = next_event(a, b, tau, n);
      // a frozen grain (keyword frozen) has infinite mass: it takes no share of the change
      const bool a_frozen = frozen(a), b_frozen = frozen(b);
      const double ma = a_frozen ? 1.0 : inertial_mass(a), mb = b_frozen ? 1.0 : inertial_mass(b);
      const double share_a = BEDLOAD::collision_share(ma, mb, a_frozen, b_frozen);
      const double share_b = 1.0 - share_a;
      if (kind == EVENT_COLLIDE) {
        Vec3 dva, dvb;
        BEDLOAD::collide(Vec3(v[a][0], v[a][1], v[a][2]), Vec3(v[b][0], v[b][1], v[b][2]), n, ma,
                         mb, a_frozen, b_frozen, e_p[type[a]][type[b]], f_p[type[a]][type[b]], dva,
                         dvb);
        if (observer) {
          if (tag[i] < tag[j]) observer->record(a, b, tau, n, dva, dvb);
          if (a < nlocal) observer->count(a);
          if (b < nlocal) observer->count(b);
        }
        for (int k = 0; k < 3; k++) {
          if (a < nlocal) {
            x[a][k] += (1.0 - tau) * dt * dva[k];
            v[a][k] += dva[k];
          }
          if (b < nlocal) {
            x[b][k] += (1.0 - tau) * dt * dvb[k];
            v[b][k] += dvb[k];
          }
        }
        if (a < nlocal) path_start[a] = tau;
        if (b < nlocal) path_start[b] = tau;
        if (tag[i] < tag[j]) step_collisions += 1.0;
      } else if (kind == EVENT_SEPARATE) {
        const double reach = atom->radius[a] + atom->radius[b];
        const Vec3 r(x[a][0] - x[b][0], x[a][1] - x[b][1], x[a][2] - x[b][2]);
        const double excess = reach * (1.0 - overlap_tolerance) - r.norm();
        const Vec3 da = (share_a * excess) * n, db = -(share_b * excess) * n;
        for (int k = 0; k < 3; k++) {
          if (a < nlocal) x[a][k] += da[k];
          if (b < nlocal) x[b][k] += db[k];
        }
        if (tag[i] < tag[j]) step_separations += 1.0;
      }
      applied++;
      for (const int c : {a, b})
        if (c < nlocal && changed[c] == 0.0) {
          changed[c] = 1.0;
          changed_local.push_back(c);
        }
      // a grain pushed into the bed stays on it
      if (bed) {
        if (a < nlocal) bed->keep_off_bed(a);
        if (b < nlocal) bed->keep_off_bed(b);
      }
    }
    rounds++;
    int local_flags[2] = {applied, rest_seen}, global_flags[2] = {0, 0};
    MPI_Allreduce(local_flags, global_flags, 2, MPI_INT, MPI_SUM, world);
    rest_any = global_flags[1];
    if (global_flags[0] == 0) {
      exhausted = false;
      break;
    }
  }

  // what the rounds leave (resting contacts, or all that is left when they ran out) is
  // solved together
  for (double &value : solve_out) value = 0.0;
  exit_residual = 0.0;
  if (solve_enabled && (exhausted || rest_any > 0)) contact_solve(step_collisions);

  total_collisions += step_collisions;
  const bool root = comm->me == 0;
  pvector[OUT_COLLISIONS] = step_collisions;
  pvector[OUT_TOTAL] = total_collisions;
  pvector[OUT_ROUNDS] = root ? rounds : 0.0;
  pvector[OUT_SEPARATIONS] = step_separations;
  pvector[OUT_EXHAUSTED] = (root && exhausted) ? 1.0 : 0.0;
  pvector[OUT_CONTACTS] = solve_out[0];
  pvector[OUT_VITER] = root ? solve_out[1] : 0.0;
  pvector[OUT_PITER] = root ? solve_out[2] : 0.0;
  pvector[OUT_OVERLAP] = root ? solve_out[3] : 0.0;
  pvector[OUT_MISSED] = root ? total_missed : 0.0;
  pvector[OUT_UNCONVERGED] = root ? total_unconverged : 0.0;
  pvector[OUT_FALLBACKS] = root ? total_fallbacks : 0.0;
  pvector[OUT_SOLVED] = solve_out[4];
  pvector[OUT_RESIDUAL] = root ? exit_residual : 0.0;
  if (update->ntimestep == update->laststep) warn_missed(true);
}

/* ----------------------------------------------------------------------
   one warning per run for the steps whose contacts were left overlapping by
   more than the tolerance: at the run's last step, or at the next run's setup
   when a fix stopped the run before it
------------------------------------------------------------------------- */

void PairBedloadRestitution::warn_missed(bool at_end)
{
  if (run_missed > 0.0 && !missed_warned && comm->me == 0)
    error->warning(FLERR,
                   "pair bedload/restitution: {} step(s) of the {}run left grains overlapping "
                   "by more than the tolerance {} after {} iterations of the contact solve "
                   "(compute pair output 10 counts them): use a smaller step, or raise "
                   "'iterations'",
                   static_cast<bigint>(run_missed), at_end ? "" : "last ", overlap_tolerance,
                   max_iterations);
  missed_warned = true;
}

void PairBedloadRestitution::setup()
{
  warn_missed(false);
  run_missed = 0.0;
  missed_warned = false;
}

/* ----------------------------------------------------------------------
   Contact solve (doc page, "Enduring contacts"): every pair the rounds left
   with a pending event (a resting contact, or anything once the rounds ran
   out) and every pair touching at the end of the rounds is a contact. Their
   impulses are solved together (projected Jacobi with mass splitting) to the
   Newton impact law for impacting contacts and non-penetration for resting
   ones, the bed taking part as a projection of each grain's velocity; then
   each grain moves on with its new velocity from its first contact of the
   step (Moreau), and overlaps left above the tolerance are projected away in
   position only. Returns true when it ran.
------------------------------------------------------------------------- */

bool PairBedloadRestitution::contact_solve(double &step_collisions)
{
  double **x = atom->x;
  double **v = atom->v;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double dt = update->dt;
  comm_mode = COMM_STATE;    // ghosts as the last round left them
  BEDLOAD::forward_comm(comm, this);

  // 1. the contacts: pending events (normal and time at contact) and touching pairs
  contacts.clear();
  for (int i = 0; i < nall; i++) solve_count[i] = 0.0;
  for (int i = 0; i < nlocal; i++) contact_start[i] = 1.0;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double min_reach = std::numeric_limits<double>::infinity();
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (tag[j] == tag[i] || (frozen(i) && frozen(j))) continue;
      const int a = tag[i] < tag[j] ? i : j, b = tag[i] < tag[j] ? j : i;
      double tau = 1.0;
      Vec3 n;
      const EventKind kind = next_event(a, b, tau, n);
      const double reach = atom->radius[a] + atom->radius[b];
      double distance = reach;    // pending events: at contact
      if (kind != EVENT_COLLIDE && kind != EVENT_REST) {
        const Vec3 r(x[a][0] - x[b][0], x[a][1] - x[b][1], x[a][2] - x[b][2]);
        const double near = reach * (1.0 + kNearGap);
        if (r.squaredNorm() >= near * near) continue;
        distance = r.norm();
        n = distance > 0.0 ? Vec3(r / distance) : Vec3(0.0, 1.0, 0.0);
        tau = 1.0;
      }
      Contact c;
      c.a = a;
      c.b = b;
      c.tau = tau;
      c.fast = kind == EVENT_COLLIDE;
      c.near = kind != EVENT_COLLIDE && kind != EVENT_REST;
      c.allowed_approach = std::max(distance - reach, 0.0) / dt;
      c.solve.normal = n;
      contacts.push_back(c);
      min_reach = std::min(min_reach, reach);
      for (const int k : {a, b})
        if (k < nlocal) {
          solve_count[k] += 1.0;
          contact_start[k] = std::min(contact_start[k], tau);
        }
    }
  }
  int any_local = contacts.empty() ? 0 : 1, any = 0;
  MPI_Allreduce(&any_local, &any, 1, MPI_INT, MPI_MAX, world);
  if (any == 0) return false;
  double reach_all = min_reach;
  MPI_Allreduce(&min_reach, &reach_all, 1, MPI_DOUBLE, MPI_MIN, world);
  comm_mode = COMM_COUNT;
  BEDLOAD::forward_comm(comm, this);
  build_adjacency();

  // 2. velocities: targets from the velocities before the solve; a solve that would gain
  // kinetic energy (simultaneous restitution can) is redone without restitution, which
  // cannot (each update then lowers the energy)
  for (int i = 0; i < nlocal; i++)
    if (solve_count[i] > 0.0)
      for (int k = 0; k < 3; k++) v_before[3 * i + k] = v[i][k];
  // warm start from the last step's impulses where no atom can have changed rank since
  const bool warm_ok = neighbor->ago > 0 && last_impulse_step == update->ntimestep - 1;
  auto set_targets = [&](bool restitution, bool warm) {
    bool any_start = false;
    for (Contact &c : contacts) {
      const int a = c.a, b = c.b;
      c.solve.split_mass = BEDLOAD::split_mass(inverse_mass(a), static_cast<int>(solve_count[a]),
                                               inverse_mass(b), static_cast<int>(solve_count[b]));
      const Vec3 w0(v[a][0] - v[b][0], v[a][1] - v[b][1], v[a][2] - v[b][2]);
      BEDLOAD::set_contact_targets(c.solve, w0, e_p[type[a]][type[b]], f_p[type[a]][type[b]],
                                   c.fast, restitution);
      if (c.near)
        c.solve.normal_target = BEDLOAD::near_pair_target(
            w0.dot(c.solve.normal), c.allowed_approach, f_p[type[a]][type[b]], rest_speed(a, b));
      else if (!c.solve.impacting)
        c.solve.normal_target = 0.0;
      // the start: the tangential impulse of an impacting contact, the last step's normal
      // impulse of a resting one
      c.impulse_step = c.solve.tangential_impulse;
      if (c.solve.impacting) any_start = true;
      if (!warm || c.solve.impacting) continue;
      const auto found = last_impulse.find(pair_key(tag[a], tag[b]));
      if (found == last_impulse.end()) continue;
      c.solve.normal_impulse = found->second;
      c.impulse_step += found->second * c.solve.normal;
      any_start = true;
    }
    // forward communication is collective: every rank takes part when any rank starts
    int start_local = any_start ? 1 : 0, start_any = 0;
    MPI_Allreduce(&start_local, &start_any, 1, MPI_INT, MPI_MAX, world);
    if (start_any == 0) return;
    apply_increments(true);
    comm_mode = COMM_VEL;
    BEDLOAD::forward_comm(comm, this);
  };
  // converged when no target is missed by more than a tenth of the overlap tolerance per
  // step (velocity)
  const double velocity_tolerance = kVelocityTolerance * overlap_tolerance * reach_all / dt;
  const double energy_before = kinetic_energy_in_solve();
  const double energy_limit = energy_before * (1.0 + kEnergyRoundOff);
  set_targets(true, warm_ok);
  bool converged = true;
  int viter = velocity_iterations(velocity_tolerance, converged);
  // redo without restitution (from the warm start, then cold: an energy-decreasing sequence)
  for (int redo = warm_ok ? 0 : 1; redo < 2 && kinetic_energy_in_solve() > energy_limit; redo++) {
    restore_velocities();
    set_targets(false, redo == 0);
    converged = true;
    viter += velocity_iterations(velocity_tolerance, converged);
    if (redo == 0 || !warm_ok) total_fallbacks += 1.0;
  }
  if (!converged) total_unconverged += 1.0;
  last_impulse.clear();
  for (const Contact &c : contacts)
    if (!c.solve.impacting && c.solve.normal_impulse > 0.0)
      last_impulse[pair_key(tag[c.a], tag[c.b])] = c.solve.normal_impulse;
  last_impulse_step = update->ntimestep;

  // collisions resolved in the solve: fast approaches that took an impulse
  double solved = 0.0, contacts_here = 0.0;
  for (const Contact &c : contacts) {
    if (c.a < nlocal) contacts_here += 1.0;    // each contact once: on the lower ID's rank
    if (!c.fast || c.solve.normal_impulse <= 0.0) continue;
    if (c.a < nlocal) solved += 1.0;
    if (observer) {
      for (const int k : {c.a, c.b})
        if (k < nlocal) observer->count(k);
      if (c.a < nlocal) {
        // contact point: a's centre at contact, r_a back along the normal
        const int a = c.a;
        const double back = (1.0 - c.tau) * dt;
        Vec3 point;
        for (int k = 0; k < 3; k++)
          point[k] = x[a][k] - back * v_before[3 * a + k] - atom->radius[a] * c.solve.normal[k];
        observer->record_point(point);
      }
    }
  }
  step_collisions += solved;

  // 3. positions: from its first contact of the step on, a grain moves with its new
  // velocity (the velocity change times the rest of the step)
  for (int i = 0; i < nall; i++) changed[i] = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (solve_count[i] == 0.0 || frozen(i)) continue;
    const double rest_of_step = (1.0 - contact_start[i]) * dt;
    bool displaced = false;
    for (int k = 0; k < 3; k++) {
      const double dx = rest_of_step * (v[i][k] - v_before[3 * i + k]);
      x[i][k] += dx;
      displaced = displaced || dx != 0.0;
    }
    changed[i] = 1.0;    // a candidate of the position projection
    // a grain the solve moved into the bed goes back on it (one it did not move keeps its
    // velocity: into the bed, that is an impact for fix bedload/wall in the next step)
    if (bed && displaced) bed->keep_off_bed(i);
  }
  comm_mode = COMM_POS;
  BEDLOAD::forward_comm(comm, this);
  double worst = 0.0;
  const int piter = position_iterations(worst);
  if (worst > overlap_tolerance * (1.0 + 1e-9)) {
    run_missed += 1.0;
    total_missed += 1.0;
  }
  solve_out[0] = contacts_here;
  solve_out[1] = viter;
  solve_out[2] = piter;
  solve_out[3] = worst;
  solve_out[4] = solved;
  return true;
}

/* ----------------------------------------------------------------------
   each local grain's contacts in the order of its partners' atom IDs, so that
   the sums of impulses and displacements on a grain do not depend on the
   order of the neighbor list or on the decomposition
------------------------------------------------------------------------- */

void PairBedloadRestitution::build_adjacency()
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  adjacency_start.assign(nlocal + 1, 0);
  for (const Contact &c : contacts) {
    if (c.a < nlocal) adjacency_start[c.a + 1]++;
    if (c.b < nlocal) adjacency_start[c.b + 1]++;
  }
  for (int i = 0; i < nlocal; i++) adjacency_start[i + 1] += adjacency_start[i];
  adjacency.assign(adjacency_start[nlocal], 0);
  std::vector<int> fill(adjacency_start.begin(), adjacency_start.end() - 1);
  for (int ci = 0; ci < static_cast<int>(contacts.size()); ci++) {
    const Contact &c = contacts[ci];
    if (c.a < nlocal) adjacency[fill[c.a]++] = ci + 1;
    if (c.b < nlocal) adjacency[fill[c.b]++] = -(ci + 1);
  }
  auto partner = [&](int entry) {
    const Contact &c = contacts[std::abs(entry) - 1];
    return entry > 0 ? tag[c.b] : tag[c.a];
  };
  for (int i = 0; i < nlocal; i++)
    std::sort(adjacency.begin() + adjacency_start[i], adjacency.begin() + adjacency_start[i + 1],
              [&](int p, int q) {
                return partner(p) < partner(q);
              });
}

// v (or x) of every local grain += its inverse mass times the sum of its contacts'
// increments (+ as grain a, - as grain b)
void PairBedloadRestitution::apply_increments(bool velocities)
{
  double **target = velocities ? atom->v : atom->x;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    const int first = adjacency_start[i], last = adjacency_start[i + 1];
    recompute[i] = 0;    // reused in the solve: moved by this call
    if (first == last || frozen(i)) continue;
    Vec3 sum = Vec3::Zero();
    for (int e = first; e < last; e++) {
      const int entry = adjacency[e];
      const Vec3 &step = contacts[std::abs(entry) - 1].impulse_step;
      if (entry > 0)
        sum += step;
      else
        sum -= step;
    }
    const double inv = inverse_mass(i);
    for (int k = 0; k < 3; k++) target[i][k] += inv * sum[k];
    recompute[i] = inv * sum != Vec3::Zero() ? 1 : 0;
  }
}

/* ----------------------------------------------------------------------
   projected Jacobi iterations on the contact impulses; returns the number of
   sweeps; converged false when the cap was reached first
------------------------------------------------------------------------- */

int PairBedloadRestitution::velocity_iterations(double velocity_tolerance, bool &converged)
{
  double **v = atom->v;
  const int nlocal = atom->nlocal;
  for (int it = 1; it <= max_iterations; it++) {
    double residual = 0.0;
    for (Contact &c : contacts) {
      const int a = c.a, b = c.b;
      const Vec3 w(v[a][0] - v[b][0], v[a][1] - v[b][1], v[a][2] - v[b][2]);
      double miss = 0.0;
      c.impulse_step = BEDLOAD::contact_impulse_step(c.solve, w, miss);
      residual = std::max(residual, miss);
    }
    double global = residual;
    MPI_Allreduce(&residual, &global, 1, MPI_DOUBLE, MPI_MAX, world);
    apply_increments(true);
    if (bed)
      for (int i = 0; i < nlocal; i++)
        if (solve_count[i] > 0.0) bed->hold_on_bed(i);
    comm_mode = COMM_VEL;
    BEDLOAD::forward_comm(comm, this);
    exit_residual = global;
    if (global <= velocity_tolerance) return it;
  }
  converged = false;
  return max_iterations;
}

void PairBedloadRestitution::restore_velocities()
{
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++)
    if (solve_count[i] > 0.0)
      for (int k = 0; k < 3; k++) v[i][k] = v_before[3 * i + k];
  comm_mode = COMM_VEL;
  BEDLOAD::forward_comm(comm, this);
}

// kinetic energy (inertial masses) of the mobile grains in the solve, all ranks
double PairBedloadRestitution::kinetic_energy_in_solve()
{
  double **v = atom->v;
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (solve_count[i] > 0.0 && !frozen(i))
      local += 0.5 * inertial_mass(i) * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
  double total = local;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total;
}

/* ----------------------------------------------------------------------
   position projection: pairs with a grain the solve moved that overlap by
   more than the tolerance are pushed apart (Jacobi, mass splitting, the bed
   as a projection) without any change of velocity, until none does or the
   cap; worst: the largest overlap left among them (fraction of r_i + r_j)
------------------------------------------------------------------------- */

int PairBedloadRestitution::position_iterations(double &worst)
{
  const int nlocal = atom->nlocal;
  int iterations = 0;
  // the pushes move grains towards pairs that were not close when the candidates were
  // chosen: after each pass the candidates are chosen again, until a pass starts with no
  // overlap above the tolerance among all pairs with a moved grain, or the cap
  for (;;) {
    const double allowed_overlap = position_candidates();
    double start_worst = 0.0;
    MPI_Allreduce(&allowed_overlap, &start_worst, 1, MPI_DOUBLE, MPI_MAX, world);
    worst = std::max(start_worst, 0.0);
    if (worst <= overlap_tolerance * (1.0 + 1e-9) || iterations >= max_iterations)
      return iterations;
    for (;;) {
      apply_increments(false);
      for (int i = 0; i < nlocal; i++)
        if (recompute[i]) {    // pushed in this pass
          changed[i] = 1.0;
          if (bed) bed->keep_off_bed(i);
        }
      comm_mode = COMM_POS;
      BEDLOAD::forward_comm(comm, this);
      iterations++;
      const double local_worst = position_pushes();
      MPI_Allreduce(&local_worst, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
      if (worst <= overlap_tolerance * (1.0 + 1e-9) || iterations >= max_iterations) break;
    }
  }
}

// candidates of the position projection: pairs with a moved grain closer than
// (1 + kNearGap)(r_i + r_j); returns this rank's worst overlap among them (and sets the
// pushes that would remove it)
double PairBedloadRestitution::position_candidates()
{
  double **x = atom->x;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  contacts.clear();
  for (int i = 0; i < nall; i++) solve_count[i] = 0.0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (changed[i] == 0.0 && changed[j] == 0.0) continue;
      if (tag[j] == tag[i] || (frozen(i) && frozen(j))) continue;
      const double reach = atom->radius[i] + atom->radius[j];
      const double near = reach * (1.0 + kNearGap);
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      if (dx * dx + dy * dy + dz * dz >= near * near) continue;
      Contact c;
      c.a = tag[i] < tag[j] ? i : j;
      c.b = tag[i] < tag[j] ? j : i;
      c.tau = 1.0;
      c.fast = false;
      c.near = true;
      contacts.push_back(c);
      if (i < nlocal) solve_count[i] += 1.0;
      if (j < nlocal) solve_count[j] += 1.0;
    }
  }
  comm_mode = COMM_COUNT;
  BEDLOAD::forward_comm(comm, this);
  build_adjacency();
  for (Contact &c : contacts)
    c.solve.split_mass = BEDLOAD::split_mass(inverse_mass(c.a), static_cast<int>(solve_count[c.a]),
                                             inverse_mass(c.b), static_cast<int>(solve_count[c.b]));
  return position_pushes();
}

// each candidate's push (Jacobi, mass splitting) from the current positions; returns this
// rank's worst overlap among them (fraction of r_i + r_j)
double PairBedloadRestitution::position_pushes()
{
  double **x = atom->x;
  const double allowed = 1.0 - overlap_tolerance;
  const double pushed_to = 1.0 - kPushTarget * overlap_tolerance;
  double local_worst = 0.0;
  for (Contact &c : contacts) {
    const int a = c.a, b = c.b;
    const Vec3 r(x[a][0] - x[b][0], x[a][1] - x[b][1], x[a][2] - x[b][2]);
    const double reach = atom->radius[a] + atom->radius[b];
    const double distance = r.norm();
    local_worst = std::max(local_worst, 1.0 - distance / reach);
    c.impulse_step = Vec3::Zero();
    if (distance >= reach * allowed) continue;
    const Vec3 n = distance > 0.0 ? Vec3(r / distance) : Vec3(0.0, 1.0, 0.0);
    c.impulse_step = (c.solve.split_mass * (reach * pushed_to - distance)) * n;
  }
  return local_worst;
}

/* ---------------------------------------------------------------------- */

int PairBedloadRestitution::pack_forward_comm(int n, int *list_send, double *buf, int pbc_flag,
                                              int *pbc)
{
  int m = 0;
  if (comm_mode == COMM_BEST) {
    for (int k = 0; k < n; k++) {
      const int j = list_send[k];
      buf[m++] = best_tau[j];
      buf[m++] = best_partner[j];
    }
    return m;
  }
  double **x = atom->x;
  double **v = atom->v;
  if (comm_mode == COMM_COUNT) {
    for (int k = 0; k < n; k++) buf[m++] = solve_count[list_send[k]];
    return m;
  }
  if (comm_mode == COMM_LEVEL) {
    for (int k = 0; k < n; k++) buf[m++] = f_level[list_send[k]];
    return m;
  }
  if (comm_mode == COMM_COLOUR_COUNT) {
    for (int k = 0; k < n; k++) {
      const double *row =
          &f_colour_count[static_cast<size_t>(list_send[k]) * BEDLOAD::kSolveColours];
      for (int q = 0; q < BEDLOAD::kSolveColours; q++) buf[m++] = row[q];
    }
    return m;
  }
  if (comm_mode == COMM_VEL) {
    for (int k = 0; k < n; k++) {
      const int j = list_send[k];
      buf[m++] = v[j][0];
      buf[m++] = v[j][1];
      buf[m++] = v[j][2];
    }
    return m;
  }
  if (comm_mode == COMM_VEL_OMEGA) {
    double **omega = atom->omega;
    for (int k = 0; k < n; k++) {
      const int j = list_send[k];
      for (int d = 0; d < 3; d++) buf[m++] = v[j][d];
      for (int d = 0; d < 3; d++) buf[m++] = omega[j][d];
    }
    return m;
  }
  double dx = 0.0, dy = 0.0, dz = 0.0;
  if (pbc_flag) {
    dx = pbc[0] * domain->xprd;
    dy = pbc[1] * domain->yprd;
    dz = pbc[2] * domain->zprd;
  }
  if (comm_mode == COMM_POS) {
    for (int k = 0; k < n; k++) {
      const int j = list_send[k];
      buf[m++] = x[j][0] + dx;
      buf[m++] = x[j][1] + dy;
      buf[m++] = x[j][2] + dz;
      buf[m++] = changed[j];
    }
    return m;
  }
  for (int k = 0; k < n; k++) {
    const int j = list_send[k];
    buf[m++] = x[j][0] + dx;
    buf[m++] = x[j][1] + dy;
    buf[m++] = x[j][2] + dz;
    buf[m++] = v[j][0];
    buf[m++] = v[j][1];
    buf[m++] = v[j][2];
    buf[m++] = path_start[j];
    buf[m++] = changed[j];
  }
  return m;
}

void PairBedloadRestitution::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  if (comm_mode == COMM_BEST) {
    for (int i = first; i < last; i++) {
      best_tau[i] = buf[m++];
      best_partner[i] = buf[m++];
    }
    return;
  }
  double **x = atom->x;
  double **v = atom->v;
  if (comm_mode == COMM_COUNT) {
    for (int i = first; i < last; i++) solve_count[i] = buf[m++];
    return;
  }
  if (comm_mode == COMM_LEVEL) {
    for (int i = first; i < last; i++) f_level[i] = buf[m++];
    return;
  }
  if (comm_mode == COMM_COLOUR_COUNT) {
    for (int i = first; i < last; i++) {
      double *row = &f_colour_count[static_cast<size_t>(i) * BEDLOAD::kSolveColours];
      for (int q = 0; q < BEDLOAD::kSolveColours; q++) row[q] = buf[m++];
    }
    return;
  }
  if (comm_mode == COMM_VEL) {
    for (int i = first; i < last; i++) {
      v[i][0] = buf[m++];
      v[i][1] = buf[m++];
      v[i][2] = buf[m++];
    }
    return;
  }
  if (comm_mode == COMM_VEL_OMEGA) {
    double **omega = atom->omega;
    for (int i = first; i < last; i++) {
      for (int d = 0; d < 3; d++) v[i][d] = buf[m++];
      for (int d = 0; d < 3; d++) omega[i][d] = buf[m++];
    }
    return;
  }
  if (comm_mode == COMM_POS) {
    for (int i = first; i < last; i++) {
      x[i][0] = buf[m++];
      x[i][1] = buf[m++];
      x[i][2] = buf[m++];
      changed[i] = buf[m++];
    }
    return;
  }
  for (int i = first; i < last; i++) {
    x[i][0] = buf[m++];
    x[i][1] = buf[m++];
    x[i][2] = buf[m++];
    v[i][0] = buf[m++];
    v[i][1] = buf[m++];
    v[i][2] = buf[m++];
    path_start[i] = buf[m++];
    changed[i] = buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

void PairBedloadRestitution::write_restart_settings(FILE *fp)
{
  fwrite(&max_rounds, sizeof(int), 1, fp);
  fwrite(&overlap_tolerance, sizeof(double), 1, fp);
}

void PairBedloadRestitution::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &max_rounds, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &overlap_tolerance, sizeof(double), 1, fp, nullptr, error);
  }
  MPI_Bcast(&max_rounds, 1, MPI_INT, 0, world);
  MPI_Bcast(&overlap_tolerance, 1, MPI_DOUBLE, 0, world);
  if (max_rounds < 1 || max_rounds > kMaxRounds)
    error->all(FLERR,
               "pair bedload/restitution: the restart file holds rounds {}, not an integer from 1 "
               "to {} (a damaged or foreign restart file)",
               max_rounds, kMaxRounds);
  BEDLOAD::check_value(lmp, "pair bedload/restitution", "the restart file's tolerance",
                       overlap_tolerance, {0.0, 0.5, false, true});
}

void PairBedloadRestitution::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&e_p[i][j], sizeof(double), 1, fp);
        fwrite(&f_p[i][j], sizeof(double), 1, fp);
        fwrite(&law_id[i][j], sizeof(int), 1, fp);
        fwrite(&mu[i][j], sizeof(double), 1, fp);
        fwrite(&beta0[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairBedloadRestitution::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &e_p[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &f_p[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &law_id[i][j], sizeof(int), 1, fp, nullptr, error);
          utils::sfread(FLERR, &mu[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &beta0[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&e_p[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&f_p[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&law_id[i][j], 1, MPI_INT, 0, world);
        MPI_Bcast(&mu[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&beta0[i][j], 1, MPI_DOUBLE, 0, world);
        if (law_id[i][j] != BEDLOAD::ContactRestitutionId &&
            law_id[i][j] != BEDLOAD::ContactWaltonId)
          error->all(FLERR,
                     "pair bedload/restitution: the restart file holds contact law {}, not one "
                     "of this version's (a damaged or foreign restart file)",
                     law_id[i][j]);
        BEDLOAD::check_value(lmp, "pair bedload/restitution", "the restart file's mu", mu[i][j],
                             BEDLOAD::non_negative());
        BEDLOAD::check_value(lmp, "pair bedload/restitution", "the restart file's beta0",
                             beta0[i][j], BEDLOAD::between(-1.0, 1.0));
        BEDLOAD::check_value(lmp, "pair bedload/restitution", "the restart file's e_p", e_p[i][j],
                             BEDLOAD::between(0.0, 1.0));
        BEDLOAD::check_value(lmp, "pair bedload/restitution", "the restart file's f_p", f_p[i][j],
                             BEDLOAD::between(0.0, 1.0));
      }
    }
}

// a type pair's coefficients as pair_coeff takes them after I J
static void write_law(FILE *fp, int law, double e, double f, double mu, double beta0)
{
  if (law == BEDLOAD::ContactWaltonId)
    fprintf(fp, "walton %.15g %.15g %.15g\n", f, mu, beta0);
  else
    fprintf(fp, "%.15g %.15g\n", e, f);
}

void PairBedloadRestitution::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    fprintf(fp, "%d ", i);
    write_law(fp, law_id[i][i], e_p[i][i], f_p[i][i], mu[i][i], beta0[i][i]);
  }
}

void PairBedloadRestitution::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fprintf(fp, "%d %d ", i, j);
      write_law(fp, law_id[i][j], e_p[i][j], f_p[i][j], mu[i][j], beta0[i][j]);
    }
}

/* ---------------------------------------------------------------------- */

double PairBedloadRestitution::memory_usage()
{
  // path_start, best_tau, best_partner, best_index, changed, recompute
  return 6.0 * nmax_work * sizeof(double);
}

void *PairBedloadRestitution::extract(const char *name, int &dim)
{
  dim = 0;
  // a style that resolves collisions and reports them to a BEDLOAD::CollisionObserver
  if (strcmp(name, BEDLOAD::kColliderInterface) == 0) return this;
  // the walton law: this style solves every contact on the free velocities of the step
  if (strcmp(name, BEDLOAD::kContactSolveInterface) == 0) return frictional ? &frictional : nullptr;
  dim = 2;
  if (strcmp(name, "e_p") == 0) return e_p;
  if (strcmp(name, "f_p") == 0) return f_p;
  if (strcmp(name, "mu") == 0) return mu;
  if (strcmp(name, "beta0") == 0) return beta0;
  return nullptr;
}

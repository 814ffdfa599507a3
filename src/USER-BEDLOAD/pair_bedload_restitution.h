/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   pair bedload/restitution: hard-sphere grain-grain collisions with two
   restitution coefficients (doc/model.md, section 3, Eqs. 4-6), resolved in
   rounds of disjoint binary collisions so that several collisions of one
   grain in one step, clusters and grains squeezed against the bed work.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(bedload/restitution,PairBedloadRestitution);
// clang-format on
#else

#ifndef LMP_PAIR_BEDLOAD_RESTITUTION_H
#define LMP_PAIR_BEDLOAD_RESTITUTION_H

#include "atom.h"
#include "pair.h"

#include "bedload_contact.h"
#include "bedload_contact_law.h"
#include "bedload_friction_solve.h"
#include "bedload_interfaces.h"
#include "bedload_kernels.h"

#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace LAMMPS_NS {

class PairBedloadRestitution : public Pair {
 public:
  PairBedloadRestitution(class LAMMPS *);
  ~PairBedloadRestitution() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // what one grain does next in a round: collide with a partner at fraction tau of
  // the step, or be pushed apart from an overlapping partner (tau = 2, after all)
  // EVENT_REST: a contact approaching too slowly to rebound (the rest rule), left to the
  // contact solve
  enum EventKind { EVENT_NONE = 0, EVENT_COLLIDE = 1, EVENT_SEPARATE = 2, EVENT_REST = 3 };
  void setup() override;
  // forward communication: x, v, path_start, changed | best event | contacts per grain |
  // v | x and the moved flag | v and omega (the walton law's solve)
  enum CommMode {
    COMM_STATE,
    COMM_BEST,
    COMM_COUNT,
    COMM_VEL,
    COMM_POS,
    COMM_VEL_OMEGA,
    COMM_COLOUR_COUNT,
    COMM_LEVEL
  };
  // compute pair outputs (1-based in the doc page)
  enum Output {
    OUT_COLLISIONS,
    OUT_TOTAL,
    OUT_ROUNDS,
    OUT_SEPARATIONS,
    OUT_EXHAUSTED,
    OUT_CONTACTS,
    OUT_VITER,
    OUT_PITER,
    OUT_OVERLAP,
    OUT_MISSED,
    OUT_UNCONVERGED,
    OUT_FALLBACKS,
    OUT_SOLVED,
    OUT_RESIDUAL,
    NOUT
  };

 private:
  double **e_p, **f_p, **cut;
  // the contact law of each type pair (BEDLOAD::ContactLawId); with walton, f_p holds e_n
  int **law_id;
  double **mu, **beta0;
  // the walton law on any type pair: every contact of a step, the bed's too, in one
  // frictional solve on the free velocities (Moreau-Jean: doc page, "Friction and rotation")
  int frictional;
  double *maxrad;    // largest grain radius per type (for the neighbor cutoff)
  int max_rounds;
  double overlap_tolerance;    // overlap left alone, as a fraction of r_i + r_j
  bool solve_enabled;          // contact solve after the rounds (keyword solve)
  int max_iterations;          // most iterations of each phase of the contact solve
  bool colour_sweeps;          // walton law: Gauss-Seidel over colours (keyword sweeps)
  int impact_depth = -1;       // walton law: contacts an impact reaches (-1: all; keyword)
  bool rest_auto;              // rest speed from the submerged weight (keyword rest)
  double rest_speed_set;       // rest speed given by the user (velocity)

  // per-atom work arrays (local + ghost): fraction of the step at which the grain's
  // current straight path starts, and its best event of the round
  double *path_start, *best_tau, *best_partner;
  int *best_index;    // local grains: neighbor index of the best partner
  // 1 when the grain changed in the last round's resolution: only grains that changed, or
  // have a neighbour that did, can have a new best event (the others keep theirs)
  double *changed;
  int *recompute;    // local grains: looks for its best event again this round
  int nmax_work;
  double total_collisions;     // since the pair style was defined (this rank's share)
  int frozen_groupbit;         // grains of infinite mass (a bed of frozen grains), 0: none
  std::string frozen_group;    // its group ID (keyword frozen), empty: none
  void check_frozen_not_moved();
  void check_grains();
  bool frozen(int i) const { return (atom->mask[i] & frozen_groupbit) != 0; }
  int comm_mode;    // what forward communication sends (COMM_* in the .cpp)

  // contact solve (see the doc page): the contacts of the step, each grain's contacts in
  // the order of partner IDs (so the sums do not depend on neighbor or rank order)
  struct Contact {
    int a, b;      // atom indices, a the lower atom ID; normal from b to a
    double tau;    // fraction of the step at which the contact began (1: at the end)
    bool fast;     // approaching fast enough to rebound: a collision
    bool near;     // no pending event: a pair closer than (1 + kNearGap)(r_i + r_j)
    // the gap a near pair may close in one step, gap / dt (BEDLOAD::near_pair_target)
    double allowed_approach = 0.0;
    BEDLOAD::SolveContact solve;
    BEDLOAD::Vec3 impulse_step =
        BEDLOAD::Vec3::Zero();    // this iteration's increment (impulse or displacement)
  };
  std::vector<Contact> contacts;
  // warm start: the normal impulse of each resting contact at the end of the last solve,
  // by the pair's atom IDs; emptied whenever the neighbor list is rebuilt (when atoms may
  // change rank), so that a solve starts from the same values on any number of ranks
  std::unordered_map<std::uint64_t, double> last_impulse;
  bigint last_impulse_step;
  static std::uint64_t pair_key(tagint a, tagint b)
  {
    return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
  }
  std::vector<int> adjacency_start;    // local grain i: adjacency[start[i] .. start[i+1])
  std::vector<int> adjacency;          // +(c + 1): grain is a of contact c, -(c + 1): b
  double *solve_count;                 // contacts per grain (local + ghost, for mass splitting)
  double *v_before;                    // local grains: velocity before the solve (3 per grain)
  double *contact_start;               // local grains: earliest tau of their contacts
  // the last velocity sweep's largest change at a contact (velocity), all ranks: the
  // residual at exit of the step's last solve
  double exit_residual = 0.0;
  double solve_out[5];    // last step: contacts, velocity and position iterations, worst
                          // overlap (fraction of r_i + r_j), collisions resolved in the solve
  double run_missed;      // steps of this run that left an overlap above the tolerance
  double total_missed, total_unconverged, total_fallbacks;    // since the style was defined
  bool missed_warned;

  bool contact_solve(double &step_collisions);
  void build_adjacency();
  int velocity_iterations(double velocity_tolerance, bool &converged);
  void restore_velocities();
  int position_iterations(double &worst_overlap);
  double position_candidates();
  double position_pushes();
  void apply_increments(bool velocities);
  double kinetic_energy_in_solve();
  double rest_speed(int a, int b) const;
  void warn_missed(bool at_end);

  // the frictional step (pair_bedload_restitution_friction.cpp)
  void friction_step();
  void friction_contacts(double margin_fraction);
  void friction_targets(bool restitution);
  void friction_warm_start();
  int friction_solve(double tolerance, bool &converged, const char *include = nullptr);
  int friction_impact_stage(double tolerance, bool &converged);
  void friction_keep_warm();
  double friction_energy();
  void friction_restore();
  int friction_positions(double &worst);
  bool add_overlapping_pairs(double allowed);
  void build_friction_adjacency();
  void build_friction_colours();
  void store_in_colour_order();
  void build_refresh_lists();
  BEDLOAD::SolveBodies solve_bodies();
  void check_frictional();
  std::unordered_set<std::uint64_t> f_known_pairs;    // add_overlapping_pairs' keys
  std::vector<BEDLOAD::FrictionContact> fcontacts;
  struct FrictionInfo {     // what the solve's contacts do not hold themselves
    std::uint64_t key;      // warm starts: the pair's atom IDs (or the grain's and bed's)
    double partner_of_a;    // partner_id as a and as b see it
    double partner_of_b;
    double gap;           // surface to surface at the start of the step (length)
    double e_n, beta0;    // the contact's law
    double rest;          // rest speed (velocity)
    BEDLOAD::Vec3 u0;     // contact-point relative velocity before the solve
    bool impacting;
  };
  std::vector<FrictionInfo> finfo;
  // store_in_colour_order's work: the contacts in their new order
  std::vector<BEDLOAD::FrictionContact> f_sorted_contacts;
  std::vector<FrictionInfo> f_sorted_info;
  // build_refresh_lists: per colour, (ghost, owner) pairs to copy after it (one rank only)
  bool f_refresh_local = false;
  std::vector<int> f_refresh_start, f_refresh;
  std::vector<int> f_ghost_owner, f_refresh_fill;
  std::vector<double> f_bed_start;    // friction_positions: bed contacts' start (length)
  // the impact stage: each grain's hops from an impact, the contacts it solves, their
  // impulses and the impacts' flags
  std::vector<double> f_level, f_impact_impulse;
  std::vector<char> f_include, f_impacting;
  BEDLOAD::SolveAdjacency fadj;
  BEDLOAD::SweepMemory sweep_memory;
  // each grain's contacts of each colour (local and ghosts), the colours any rank has
  std::vector<double> f_colour_count;
  bool f_colour_active[BEDLOAD::kSolveColours] = {};
  std::vector<double> f_inv_mass, f_inv_inertia;
  std::vector<double> f_rest, f_speed;    // each grain's rest speed and speed (velocity)
  std::vector<double> f_before;           // local grains: v and omega before the solve (6 each)
  // the warm starts: each grain's resting contacts of the last step, by partner (an
  // internal fix, so that they move with the grains and go into restart files)
  class FixBedloadContactMemory *contact_memory;
  std::string contact_memory_id() const;
  void find_contact_memory();
  double partner_id(int k, int body) const;
  static double bed_partner_id(std::uint64_t key);

  BEDLOAD::FluidInertia fluid;    // of fix bedload/drag (none: zeros, the grains' own masses)
  BEDLOAD::BedConstraint *bed;    // for grains squeezed against the bed (or none)
  BEDLOAD::CollisionObserver *observer;    // counts, histogram, events (or none)

  void allocate();
  void grow_work();
  void free_work();
  double inertial_mass(int i) const;
  EventKind next_event(int a, int b, double &tau, BEDLOAD::Vec3 &normal) const;
  double inverse_mass(int i) const { return frozen(i) ? 0.0 : 1.0 / inertial_mass(i); }
  bool better(double tau, double partner, int i) const;
  void consider_pair(int i, int j, bool for_i, bool for_j, int &rest_seen);
  void build_reverse_neighbors();
  void find_changed_events(int &rest_seen);
  void reset_best(int i);
  template <class F> void for_each_partner(int c, F f);
  // the rounds after the first (find_changed_events): for atom j, the local grains whose
  // half list holds it; the local grains and ghosts the last round changed; the grains
  // that look for their best event again
  std::vector<int> reverse_start, reverse_list, reverse_fill;
  std::vector<int> changed_local, changed_ghosts, looking_again;
};

}    // namespace LAMMPS_NS

#endif
#endif

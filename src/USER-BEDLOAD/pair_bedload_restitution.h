/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   pair bedload/restitution: hard-sphere grain-grain collisions with two
   restitution coefficients (MODEL.md section 3, Eqs. 4-6), resolved in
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

#include "bedload_kernels.h"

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
  enum EventKind { EVENT_NONE = 0, EVENT_COLLIDE = 1, EVENT_SEPARATE = 2 };

 private:
  double **e_p, **f_p, **cut;
  double *maxrad;    // largest grain radius per type (for the neighbor cutoff)
  int max_rounds;
  double overlap_tolerance;    // overlap left alone, as a fraction of r_i + r_j

  // per-atom work arrays (local + ghost): fraction of the step at which the grain's
  // current straight path starts, and its best event of the round
  double *path_start, *best_tau, *best_partner;
  int *best_index;    // local grains: neighbor index of the best partner
  // 1 when the grain changed in the last round's resolution: only grains that changed, or
  // have a neighbour that did, can have a new best event (the others keep theirs)
  double *changed;
  int *recompute;    // local grains: looks for its best event again this round
  int nmax_work;
  double total_collisions;    // since the pair style was defined (this rank's share)
  int frozen_groupbit;        // grains of infinite mass (a bed of frozen grains), 0: none
  bool frozen(int i) const { return (atom->mask[i] & frozen_groupbit) != 0; }
  int comm_mode;    // COMM_STATE: x, v, path_start, changed; COMM_BEST: best event

  double inertia_rho, inertia_cm;       // added mass from fix bedload/drag (0 without)
  class FixBedloadWall *wall;           // bed constraint for grains squeezed against it
  class FixBedloadCollisions *stats;    // optional per-atom counts, histogram, events

  void allocate();
  void grow_work();
  void free_work();
  double inertial_mass(int i) const;
  EventKind next_event(int a, int b, double &tau, BEDLOAD::Vec3 &normal) const;
  bool better(double tau, double partner, int i) const;
};

}    // namespace LAMMPS_NS

#endif
#endif

/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/collisions: statistics of the grain-grain collisions that
   pair bedload/restitution resolves (per-atom counts, the height PDF of
   collision points, an optional event file).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bedload/collisions,FixBedloadCollisions);
// clang-format on
#else

#ifndef LMP_FIX_BEDLOAD_COLLISIONS_H
#define LMP_FIX_BEDLOAD_COLLISIONS_H

#include "fix_bedload_peratom.h"

#include "bedload_histogram.h"
#include "bedload_interfaces.h"

#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixBedloadCollisions : public FixBedloadPerAtom, public BEDLOAD::CollisionObserver {
 public:
  FixBedloadCollisions(class LAMMPS *, int, char **);
  ~FixBedloadCollisions() override;
  int setmask() override;
  void init() override;
  void end_of_step() override;
  void post_run() override;
  double compute_scalar() override;
  double compute_array(int, int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void set_arrays(int) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // BEDLOAD::CollisionObserver, for the collider (pair bedload/restitution): a collision of
  // local grain i; one binary collision (per-atom count, height PDF, event row); a
  // collision of the contact solve, where a cluster's impulses act together: only its
  // contact point enters the height PDF (no velocity change belongs to it alone)
  void count(int i) override;
  void record(int a, int b, double tau, const BEDLOAD::Vec3 &n, const BEDLOAD::Vec3 &dva,
              const BEDLOAD::Vec3 &dvb) override;
  void record_point(const BEDLOAD::Vec3 &point) override;

 private:
  int nbins;
  bool range_set;
  BEDLOAD::UniformBins bins;    // heights [ylo, yhi) of keyword 'histogram' in nbins
  std::vector<double> histogram, reduced_histogram;
  double recorded, reduced_recorded;
  bigint reduced_at;
  std::string events_path;
  int events_every;
  FILE *events_fp;
  std::vector<double> event_buffer;

  // event times after a restart: time_offset is added to LAMMPS's time, so that they go on
  // from restart_time, the time at restart_step stored in the restart file (-1: none)
  double time_offset, restart_time;
  bigint restart_step;

  void reduce();
  void flush_events();
  void events_failed(const char *doing, int error_number);
  double lammps_time() const;
};

}    // namespace LAMMPS_NS

#endif
#endif

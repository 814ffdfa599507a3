/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/wall: the rough bed of doc/model.md, section 2 (flat, regular or
   random row of fixed bed grains), swept contact detection, the rebound
   of Eq. 3, rest and rolling, and bed-contact and hop statistics.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bedload/wall,FixBedloadWall);
// clang-format on
#else

#ifndef LMP_FIX_BEDLOAD_WALL_H
#define LMP_FIX_BEDLOAD_WALL_H

#include "fix_bedload_peratom.h"

#include "bedload_bed_models.h"
#include "bedload_histogram.h"
#include "bedload_interfaces.h"
#include "bedload_wall_step.h"

#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixBedloadWall : public FixBedloadPerAtom, public BEDLOAD::BedConstraint {
 public:
  // columns of the per-atom state (also the per-atom output array)
  enum Column {
    COL_STATE,
    COL_CONTACTS,
    COL_HOP_MAX,
    COL_HOP_X,
    COL_HOP_TIME,
    COL_X0,
    COL_V0 = COL_X0 + 3,
    NCOL = COL_V0 + 3
  };
  // the quantities with histograms (global array columns 2q+1, 2q+2)
  enum Quantity {
    Q_UIN,
    Q_VIN,
    Q_UOUT,
    Q_VOUT,
    Q_ANGLE_IN,
    Q_ANGLE_OUT,
    Q_HOP_LENGTH,
    Q_HOP_HEIGHT,
    NQ
  };

  FixBedloadWall(class LAMMPS *, int, char **);
  ~FixBedloadWall() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;
  double compute_array(int, int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  void set_arrays(int) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // BEDLOAD::BedConstraint, for other styles (pair bedload/restitution) that move grains of
  // the group: a grain pushed into the bed is put back on its surface without velocity into
  // it; a grain resting on the bed loses its velocity into the bed where it touches it,
  // without being moved (a flying grain's velocity into the bed is an impact, resolved by
  // this fix in the next step). True if the grain changed.
  bool keep_off_bed(int i) override;
  bool hold_on_bed(int i) override;
  // the geometry query of the frictional solve (keyword contact walton): the pair solves
  // the bed's contacts with its own, this fix then leaves positions and velocities alone
  int bed_near(int i, double margin, BEDLOAD::BedNear *out, int max) override;
  const BEDLOAD::ContactLaw &bed_contact_law(int surface) const override
  {
    return surface == 1 ? side_law : bed_law;
  }

 private:
  // bed: the bed style (a sub-model of bedload_bed_models.h) and its geometry
  int bed_model;                      // BEDLOAD::BED_<Model>
  BEDLOAD::CoeffValues bed_coeffs;    // the bed style's coefficients (random: the seed)
  BEDLOAD::BedGeometries geometries;
  double plane;           // mean bed plane (bed grains) or bed surface (flat), along y
  double bed_diameter;    // d_b (length)
  double origin;          // x of bed grain 0
  bool origin_set;
  double height_sigma;    // random heights: standard deviation of centre heights
  bool sigma_set;
  // the loops of the bed style, chosen once (the bed does not change)
  void (FixBedloadWall::*resolve_fn)();
  void (FixBedloadWall::*hold_and_save_fn)();
  bool (FixBedloadWall::*keep_off_fn)(int, bool);
  int (FixBedloadWall::*near_fn)(int, double, BEDLOAD::BedNear *, int);
  BEDLOAD::BedRules bed_rules;    // restitution, plane, maxcontacts

  // rebound and rest
  double coeff_e, coeff_f;    // tangential and normal restitution, Eq. 3
  bool coeffs_set;
  BEDLOAD::ContactLaw bed_law;    // keyword contact (default: restitution e f)
  // keyword sides: planes z = side_lo and z = side_hi that keep the grains between them
  // (a channel's side walls), with their own contact law (the walton law only)
  bool sides_on;
  double side_lo, side_hi;
  BEDLOAD::ContactLaw side_law;
  int near_sides(int i, double margin, BEDLOAD::BedNear *out, int max) const;
  bool solved_by_pair;            // the walton law: the pair's solve has the bed's contacts
  double rest_speed;              // normal rebound speed below which a grain rests (velocity)
  bool rest_auto;                 // threshold from the submerged weight: sqrt(2 g' 0.01 d)
  int max_contacts;               // per grain and step before the grain is placed on the bed
  BEDLOAD::FluidInertia fluid;    // of fix bedload/drag with weight on (rest auto), or zeros

  // histograms
  int nbins;
  double vmax, lmax, hmax;    // ranges: [-vmax, vmax], angles [-180, 180] deg, [0, lmax], [0, hmax]
  bool vmax_set, lmax_set, hmax_set;

  // statistics: local sums since the fix was defined (rank 0 also holds restarted totals)
  enum Sum {
    S_CONTACTS,
    S_UIN,
    S_VIN,
    S_UOUT,
    S_VOUT,
    S_ANGLE_IN,
    S_ANGLE_OUT,
    S_HOPS,
    S_LENGTH,
    S_HEIGHT,
    S_DURATION,
    S_OUTSIDE,
    NSUM
  };
  double sums[NSUM];
  std::vector<double> histogram;    // NQ * nbins counts
  int step_contacts, step_projected, step_max_contacts;
  double reduced_sums[NSUM];
  std::vector<double> reduced_histogram;
  double reduced_step[4];    // resting, contacts, projected, max contacts (last step)
  bigint reduced_at;         // timestep of the last reduction (-1: none)
  double clock;              // simulated time since the fix was defined (survives restart)
  // event times: LAMMPS's time plus time_offset, which a restart sets so that the times of a
  // restarted run continue those of the run that wrote the file (29Sep2021 restart files do
  // not hold LAMMPS's time); restart_time/step: the event time and step the file was written at
  double time_offset;
  bool restart_time_pending;
  double restart_time;
  bigint restart_step;

  // bed grain file and event file
  std::string bed_path;
  std::string events_path;
  int events_every;
  FILE *events_fp;
  std::vector<double> event_buffer;    // rows of EVENT_FIELDS doubles

  void parse_args(int narg, char **arg);
  void read_coeffs(const std::string &file, const std::string &name);
  std::string find_coeffs(const std::string &file, const std::string &name, double *values);
  void allocate_histograms();
  void open_events();
  template <class Geometry> void write_bedfile(const Geometry &bed);
  void stop_on_problem(const std::string &problem_on_root);
  void parse_bed_style(int narg, char **arg, int &iarg);
  void build_bed();
  template <class Model> void build_bed_as();
  template <class Model> void select_loops();
  void save_start_of_step();
  void save_start(int i);
  struct GrainEvents;
  template <class Model> void resolve_contacts();
  template <class Model> void hold_resting_and_save();
  template <class Model> bool keep_off(int i, bool move);
  template <class Model> int near_bed(int i, double margin, BEDLOAD::BedNear *out, int max);
  double rest_threshold(int i) const;
  void record_contact(int i, double time, const BEDLOAD::Vec3 &at, const BEDLOAD::Vec3 &normal,
                      const BEDLOAD::Vec3 &v_in, const BEDLOAD::Vec3 &v_out);
  void record_hop(int i, double time, double x_start, double length, double height,
                  double duration);
  void add_sample(int quantity, double value);
  BEDLOAD::UniformBins quantity_bins(int quantity) const;
  void reduce();
  void flush_events();
  std::string write_events(const std::vector<double> &all);
  void buffer_event(const double *row);
  double unwrapped_x(int i, double x) const;
  double lammps_time(double time_on_clock) const;
  double event_time_now() const;
};

}    // namespace LAMMPS_NS

#endif
#endif

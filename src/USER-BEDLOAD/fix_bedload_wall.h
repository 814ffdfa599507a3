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

#include "bedload_bed.h"

#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixBedloadWall : public FixBedloadPerAtom {
 public:
  enum BedStyle { BED_FLAT, BED_REGULAR, BED_RANDOM };
  enum GrainState { STATE_AIRBORNE = 0, STATE_HOPPING = 1, STATE_RESTING = 2 };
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

  // for pair bedload/restitution: a grain of the group pushed into the bed by a collision
  // is put back on its surface without velocity into it; true if it was moved or slowed
  bool keep_off_bed(int i);
  // for the pair's contact solve: removes the velocity of grain i into the bed where it
  // touches it, without moving it, if the grain rests on the bed (a flying grain's velocity
  // into the bed is an impact, resolved by this fix in the next step); true if it changed
  bool hold_on_bed(int i);

 private:
  // bed
  int bed_style;
  double plane;           // mean bed plane (regular/random) or bed surface (flat), along y
  double bed_diameter;    // d_b (length)
  double origin;          // x of bed grain 0
  bool origin_set;
  double height_sigma;    // random bed: standard deviation of centre heights
  bool sigma_set;
  int seed;
  BEDLOAD::BedPlane bed_plane;
  BEDLOAD::BedRow bed_row;

  // rebound and rest
  double coeff_e, coeff_f;    // tangential and normal restitution, Eq. 3
  bool coeffs_set;
  double rest_speed;    // normal rebound speed below which a grain rests (velocity)
  bool rest_auto;       // threshold from the submerged weight: sqrt(2 g' 0.01 d)
  int max_contacts;     // per grain and step before the grain is placed on the bed
  double gravity, rho_fluid, added_mass_coeff;    // from fix bedload/drag (rest auto)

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
  void write_bedfile(long n);
  void stop_on_problem(const std::string &problem_on_root);
  void build_bed();
  void save_start_of_step();
  template <class BED> void resolve_contacts(const BED &bed);
  template <class BED> void hold_resting(const BED &bed);
  template <class BED> bool keep_off(const BED &bed, int i, bool move);
  double rest_threshold(int i) const;
  void record_contact(int i, double time, const BEDLOAD::Vec3 &at, const BEDLOAD::Vec3 &normal,
                      const BEDLOAD::Vec3 &v_in, const BEDLOAD::Vec3 &v_out);
  void record_hop(int i, double time, double x_end);
  void start_hop(int i, double x, double time, double y);
  void add_sample(int quantity, double value, double low, double high);
  void reduce();
  void flush_events();
  std::string write_events(const std::vector<double> &rows);
  void buffer_event(const double *row);
  double unwrapped_x(int i, double x) const;
  double lammps_time(double time_on_clock) const;
  double event_time_now() const;
};

}    // namespace LAMMPS_NS

#endif
#endif

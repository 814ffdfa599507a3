/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/drag: fluid forces of doc/model.md, Eq. 1 (drag, added mass,
   submerged weight, mean flow) with an exponential time integrator.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bedload/drag,FixBedloadDrag);
// clang-format on
#else

#ifndef LMP_FIX_BEDLOAD_DRAG_H
#define LMP_FIX_BEDLOAD_DRAG_H

#include "fix.h"

#include "bedload_kernels.h"

#include <string>

namespace LAMMPS_NS {

class FixBedloadDrag : public Fix {
 public:
  enum FlowStyle { FLOW_NONE, FLOW_UNIFORM, FLOW_LOG, FLOW_VARIABLE };

  FixBedloadDrag(class LAMMPS *, int, char **);
  ~FixBedloadDrag() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  double compute_vector(int) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

 private:
  // fluid and drag law
  double rho_fluid, nu_fluid;    // density (mass/length^3), kinematic viscosity (length^2/time)
  bool drag_on;
  BEDLOAD::DragLaw drag_law;
  double added_mass_coeff;    // C_M (dimensionless)

  // submerged weight: (m - rho V) g along weight_dir
  bool weight_on;
  double gravity;
  BEDLOAD::Vec3 weight_dir;

  // mean flow
  int flow_style;
  int streamwise_axis, vertical_axis;
  BEDLOAD::Vec3 flow_uniform;
  BEDLOAD::LogLaw log_law;
  std::string flow_var_name[3];
  int flow_var_index[3];
  bool flow_var_atom[3];           // atom-style component (else equal-style or zero)
  BEDLOAD::Vec3 flow_var_value;    // equal-style components, evaluated once per use

  double dtv, dtf;

  // folded once per run (fold_constants): C_M rho pi/6 and rho pi/6 (mass/length^3, times
  // d^3 the added and the displaced mass; the inertial mass m + C_M rho V is the one every
  // BEDLOAD style accelerates grains with, see doc/fix_bedload_drag.rst), g times the weight direction (length/time^2),
  // and the drag law's constants
  double added_mass_per_d3, displaced_mass_per_d3;
  BEDLOAD::Vec3 weight_accel;
  BEDLOAD::DragBetaCoeffs beta_coeffs;
  BEDLOAD::FluidInertia fluid;    // for the other styles (extract "bedload/fluid")

  // per-atom output: fluid velocity at the grain centre (3) and particle Reynolds number
  double **fluid_state;    // per grain: flow velocity (3) and Re (the per-atom output)
  double *flow_height;     // height at which that flow was evaluated (lets the next step reuse it)
  int nmax_state;

  // global output: total drag force (3) and total submerged weight (3) on the group
  double force_local[6], force_total[6];
  bool force_reduced;

  struct GrainTerms {
    double diameter;         // length
    double inv_inertia;      // 1 / (m + C_M rho V), 1/mass
    BEDLOAD::Vec3 weight;    // submerged weight (force)
    BEDLOAD::Vec3 accel;     // acceleration from every force but drag
  };

  void parse_args(int narg, char **arg);
  void fold_constants();
  void check_constants();
  void check_time_step();
  template <bool WEIGHT> GrainTerms grain_terms(int i) const;
  void check_grains();
  void evaluate_flow_variables();
  void check_atom_flow(int k);
  std::string flow_variable_text(int k) const;
  template <int FLOW> BEDLOAD::Vec3 flow_velocity(int i) const;
  template <int FLOW> BEDLOAD::Vec3 start_flow_velocity(int i) const;
  template <int FLOW, bool DRAG, bool WEIGHT> void first_half();
  template <int FLOW, bool DRAG, bool WEIGHT> void second_half();
  template <int FLOW> void store_outputs();
  void dispatch(bool first);
};

}    // namespace LAMMPS_NS

#endif
#endif

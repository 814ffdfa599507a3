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

#include "bedload_drag_lanes.h"
#include "bedload_drag_law.h"
#include "bedload_flow.h"
#include "bedload_kernels.h"
#include "bedload_submodel.h"

#include <string>

namespace LAMMPS_NS {

class FixBedloadDrag : public Fix {
 public:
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
  // fluid
  double rho_fluid, nu_fluid;    // density (mass/length^3), kinematic viscosity (length^2/time)
  double added_mass_coeff;       // C_M (dimensionless)

  // submerged weight: (m - rho V) g along weight_dir
  bool weight_on;
  double gravity;
  BEDLOAD::Vec3 weight_dir;

  // sub-models (bedload_submodel_list.h): one object each, the selected ones (flow_id,
  // law_id) hold the coefficients given; law_id is kept while the drag is off
  struct SubModels {
#define BEDLOAD_SUBMODEL_MEMBER(S)    \
  BEDLOAD::S S##_;                    \
  BEDLOAD::S &get(const BEDLOAD::S *) \
  {                                   \
    return S##_;                      \
  }
#define BEDLOAD_FLOW_PROFILE(S) BEDLOAD_SUBMODEL_MEMBER(S)
#define BEDLOAD_DRAG_LAW(S) BEDLOAD_SUBMODEL_MEMBER(S)
#include "bedload_submodel_list.h"
    BEDLOAD_SUBMODEL_MEMBER(DragOff)
#undef BEDLOAD_DRAG_LAW
#undef BEDLOAD_FLOW_PROFILE
#undef BEDLOAD_SUBMODEL_MEMBER
  } models;
  template <class Model> Model &model()
  {
    return models.get(static_cast<const Model *>(nullptr));
  }
  int flow_id, law_id;
  bool drag_on;
  bool flow_uses_axes;    // the selected profile's kUsesAxes

  // mean flow: the axes (keyword 'axes') and the variable coefficients of the profile
  BEDLOAD::FlowAxes axes;
  BEDLOAD::CoeffValues flow_values;                  // the coefficients given (variable names)
  int flow_num_variables;                            // variable coefficients of the profile
  int flow_var_coeff[BEDLOAD::kMaxFlowVariables];    // coefficient of variable k
  int flow_var_index[BEDLOAD::kMaxFlowVariables];    // LAMMPS variable, -1: NULL
  bool flow_var_atom[BEDLOAD::kMaxFlowVariables];    // atom-style (else equal-style or NULL)
  BEDLOAD::Vec3 flow_var_value;                      // equal-style values, evaluated once per use

  double dtv, dtf;

  // folded once per run (fold_constants): the fluid's inertial properties (C_M rho pi/6 and
  // rho pi/6: times d^3 the added and the displaced mass; the inertial mass m + C_M rho V is
  // the one every BEDLOAD style accelerates grains with, see doc/fix_bedload_drag.rst; handed
  // out as "bedload/fluid"), g times the weight direction (length/time^2); the drag law folds
  // its own constants
  BEDLOAD::FluidInertia fluid;
  BEDLOAD::Vec3 weight_accel;

  // per-atom output: fluid velocity at the grain centre (3) and particle Reynolds number
  double **fluid_state;    // per grain: flow velocity (3) and Re (the per-atom output)
  double *flow_height;     // height at which that flow was evaluated (lets the next step reuse it)
  int nmax_state;

  // global output: total drag force (3) and total submerged weight (3) on the group
  double force_local[6], force_total[6];
  bool force_reduced;

  // the loops compiled for the selected flow profile, drag law and weight (select_loops)
  void (FixBedloadDrag::*first_half_loop)();
  void (FixBedloadDrag::*second_half_loop)();
  void (FixBedloadDrag::*store_outputs_loop)();
  void (FixBedloadDrag::*free_step_loop)();

  // the order of the step (doc/fix_bedload_drag.rst, "Order of work in a step"): with a
  // contact solve that takes the free velocities (pair bedload/restitution, walton law),
  // the whole free step first and the move after it (Moreau-Jean); otherwise the two half
  // steps around the forces. Spins (atom_style sphere) take the torques of other styles.
  bool contact_solve_step;
  bool rotate;
  // keyword 'spin stokes': the fluid's torque on the spins (bedload_kernels.h,
  // stokes_spin_rate), with the flow's rotation (the profile's rotation())
  bool spin_drag;
  void (FixBedloadDrag::*spin_loop)(double h);
  void spin_by(double h);
  template <class Flow> void spin_with_drag(double h);
  void rotate_by(double h);
  void move_with_velocities();

  void parse_args(int narg, char **arg);
  int read_values(const std::string &keyword, const BEDLOAD::SubModelInfo &info, int first,
                  int narg, char **arg, BEDLOAD::CoeffValues &values);
  template <class Model>
  int read_model(const std::string &keyword, const BEDLOAD::SubModelInfo &info, int first, int narg,
                 char **arg, BEDLOAD::CoeffValues &values);
  int parse_drag(int iarg, int narg, char **arg);
  int parse_flow(int iarg, int narg, char **arg);
  int parse_weight(int iarg, int narg, char **arg);
  void parse_axes(int iarg, int narg, char **arg);
  int parse_spin(int iarg, int narg, char **arg);
  std::string flow_keyword() const;
  void fold_constants();
  void check_constants();
  void check_time_step();
  void select_loops();
  template <class Flow> void select_law();
  template <class Flow, class Law> void select_loops();
  template <bool WEIGHT, class FlowAt>
  int gather_block(int &i, int nlocal, BEDLOAD::DragLanes &lanes, int *index, FlowAt flow_at,
                   BEDLOAD::Vec3 *weight_sum) const;
  void check_grains();
  void find_flow_variables();
  void evaluate_flow_variables();
  void check_atom_flow(int k);
  std::string flow_variable_text(int k) const;
  template <class Flow> BEDLOAD::Vec3 flow_velocity(const Flow &flow, int i) const;
  template <class Flow> BEDLOAD::Vec3 start_flow_velocity(const Flow &flow, int i) const;
  template <class Flow, class Law, bool WEIGHT> void first_half();
  template <class Flow, class Law, bool WEIGHT, bool FREE> void second_half();
  template <class Flow, class Law> void store_outputs();
};

}    // namespace LAMMPS_NS

#endif
#endif

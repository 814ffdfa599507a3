/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/drag: fluid forces of doc/model.md, Eq. 1 with an exponential
   (exponential-time-differencing) velocity-Verlet integrator. The flow
   profile and the drag law are sub-models (bedload_flow.h,
   bedload_drag_law.h, listed in bedload_submodel_list.h).
------------------------------------------------------------------------- */

#include "fix_bedload_drag.h"

#include "atom.h"
#include "bedload_args.h"
#include "bedload_common.h"
#include "bedload_contact_law.h"
#include "bedload_drag_lanes.h"
#include "bedload_interfaces.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "pair.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using BEDLOAD::CoeffValues;
using BEDLOAD::SubModelInfo;
using BEDLOAD::Vec3;

namespace {
const char kStyle[] = "fix bedload/drag";

// the fix's own keywords with numbers, read like the coefficients of a sub-model
const BEDLOAD::Coeff kFluidCoeffs[] = {
    BEDLOAD::number_coeff("density rho", BEDLOAD::positive()),
    BEDLOAD::number_coeff("kinematic viscosity nu", BEDLOAD::positive())};
const SubModelInfo kFluid = {"fluid", 2, kFluidCoeffs, "rho nu"};
const BEDLOAD::Coeff kAddedMassCoeffs[] = {BEDLOAD::number_coeff("CM", BEDLOAD::non_negative())};
const SubModelInfo kAddedMass = {"addedmass", 1, kAddedMassCoeffs, "CM"};
const BEDLOAD::Coeff kWeightCoeffs[] = {
    BEDLOAD::number_coeff("gravity g", BEDLOAD::positive()),
    BEDLOAD::number_coeff("direction gx", BEDLOAD::any_finite()),
    BEDLOAD::number_coeff("direction gy", BEDLOAD::any_finite()),
    BEDLOAD::number_coeff("direction gz", BEDLOAD::any_finite())};
const SubModelInfo kWeight = {"weight", 4, kWeightCoeffs, "g gx gy gz (or 'off')"};

int axis_index(const char *name)
{
  if (strcmp(name, "x") == 0) return 0;
  if (strcmp(name, "y") == 0) return 1;
  if (strcmp(name, "z") == 0) return 2;
  return -1;
}

}    // namespace

/* ---------------------------------------------------------------------- */

FixBedloadDrag::FixBedloadDrag(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), rho_fluid(-1.0), nu_fluid(-1.0), added_mass_coeff(0.5), weight_on(false),
    gravity(0.0), weight_dir(0.0, -1.0, 0.0), flow_id(BEDLOAD::FlowNoneId),
    law_id(BEDLOAD::DragLinearId), drag_on(true), flow_uses_axes(false), flow_num_variables(0),
    flow_var_coeff{0, 0, 0}, flow_var_index{-1, -1, -1}, flow_var_atom{false, false, false},
    flow_var_value(Vec3::Zero()), dtv(0.0), dtf(0.0), weight_accel(Vec3::Zero()),
    fluid_state(nullptr), flow_height(nullptr),
    nmax_state(0), force_local{0, 0, 0, 0, 0, 0}, force_total{0, 0, 0, 0, 0, 0},
    force_reduced(false), first_half_loop(nullptr), second_half_loop(nullptr),
    store_outputs_loop(nullptr), free_step_loop(nullptr), contact_solve_step(false), rotate(false),
    spin_drag(false), spin_loop(nullptr)
{
  BEDLOAD::cite_model(lmp);
  BEDLOAD::require_sphere_grains(lmp, "fix bedload/drag");

  parse_args(narg, arg);
  fold_constants();    // "bedload/fluid" holds the fluid from now on

  time_integrate = 1;
  dynamic_group_allow = 1;

  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 1;

  peratom_flag = 1;
  size_peratom_cols = 4;
  peratom_freq = 1;

  FixBedloadDrag::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  // grow_arrays set every flow_height to NaN (nothing to reuse yet)
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 4; k++) fluid_state[i][k] = 0.0;
}

/* ---------------------------------------------------------------------- */

FixBedloadDrag::~FixBedloadDrag()
{
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(fluid_state);
  memory->destroy(flow_height);
}

/* ----------------------------------------------------------------------
   keywords: the numbers of each go through read_coeffs() (bedload_submodel.h), the
   drag law and the flow profile through their tables
------------------------------------------------------------------------- */

void FixBedloadDrag::parse_args(int narg, char **arg)
{
  bool have_fluid = false, have_axes = false;
  std::vector<std::string> seen;    // keywords given so far: each at most once
  CoeffValues values;
  int iarg = 3;
  while (iarg < narg) {
    const char *keyword = arg[iarg];
    if (std::find(seen.begin(), seen.end(), keyword) != seen.end())
      error->all(FLERR,
                 "fix bedload/drag: keyword '{}' given twice (each keyword at most once; the "
                 "second would silently replace the first)",
                 keyword);
    seen.emplace_back(keyword);
    if (strcmp(keyword, "fluid") == 0) {
      iarg += 1 + read_values("fluid", kFluid, iarg + 1, narg, arg, values);
      rho_fluid = values.number[0];
      nu_fluid = values.number[1];
      have_fluid = true;
    } else if (strcmp(keyword, "drag") == 0) {
      iarg += parse_drag(iarg, narg, arg);
    } else if (strcmp(keyword, "addedmass") == 0) {
      iarg += 1 + read_values("addedmass", kAddedMass, iarg + 1, narg, arg, values);
      added_mass_coeff = values.number[0];
    } else if (strcmp(keyword, "weight") == 0) {
      iarg += parse_weight(iarg, narg, arg);
    } else if (strcmp(keyword, "flow") == 0) {
      iarg += parse_flow(iarg, narg, arg);
    } else if (strcmp(keyword, "spin") == 0) {
      iarg += parse_spin(iarg, narg, arg);
    } else if (strcmp(keyword, "axes") == 0) {
      parse_axes(iarg, narg, arg);
      have_axes = true;
      iarg += 3;
    } else {
      error->all(FLERR,
                 "fix bedload/drag: unknown keyword '{}' (valid: fluid, drag, addedmass, weight, "
                 "flow, axes, spin)",
                 keyword);
    }
  }

  if (!have_fluid) error->all(FLERR, "fix bedload/drag: keyword 'fluid rho nu' is required");
  if (have_axes && !flow_uses_axes)
    error->all(FLERR,
               "fix bedload/drag: keyword 'axes' orients the log law and needs 'flow log' (the "
               "flow is {} here)",
               BEDLOAD::flow_profiles()[flow_id].name);
  if (spin_drag) {
    bool knows_rotation = true;
    switch (flow_id) {
#define BEDLOAD_FLOW_PROFILE(S)                  \
  case BEDLOAD::S##Id:                           \
    knows_rotation = BEDLOAD::S::kKnowsRotation; \
    break;
#include "bedload_submodel_list.h"
#undef BEDLOAD_FLOW_PROFILE
    }
    if (!knows_rotation)
      error->all(FLERR,
                 "fix bedload/drag: keyword 'spin stokes' takes the spins towards the fluid's "
                 "rotation, which 'flow {}' does not give (its variables are the velocity at a "
                 "grain, not its gradient); use flow none, uniform or log",
                 BEDLOAD::flow_profiles()[flow_id].name);
  }
}

/* ----------------------------------------------------------------------
   spin stokes | spin off: the fluid's torque on spinning grains (atom_style sphere's
   omega); returns the words read
------------------------------------------------------------------------- */

int FixBedloadDrag::parse_spin(int iarg, int narg, char **arg)
{
  if (iarg + 1 >= narg)
    error->all(FLERR, "fix bedload/drag: keyword 'spin' needs a style: stokes or off");
  const char *style = arg[iarg + 1];
  if (strcmp(style, "off") == 0) {
    spin_drag = false;
  } else if (strcmp(style, "stokes") == 0) {
    if (!atom->omega_flag)
      error->all(FLERR,
                 "fix bedload/drag: keyword 'spin stokes' needs per-atom angular velocity "
                 "(atom_style sphere), atom_style {} has none",
                 atom->atom_style);
    spin_drag = true;
  } else {
    error->all(FLERR, "fix bedload/drag: keyword 'spin' has no style '{}' (valid: stokes, off)",
               style);
  }
  return 2;
}

/* ----------------------------------------------------------------------
   the values of `keyword` from arg[first], as `info` lists them (read_coeffs); returns
   how many there are
------------------------------------------------------------------------- */

int FixBedloadDrag::read_values(const std::string &keyword, const SubModelInfo &info, int first,
                                int narg, char **arg, CoeffValues &values)
{
  const std::string problem =
      BEDLOAD::read_coeffs(keyword, info, arg + first, narg - first, values);
  if (!problem.empty()) error->all(FLERR, "fix bedload/drag: {}", problem);
  return info.num_coeffs;
}

// the coefficients of sub-model `Model` (keyword as messages name it: "flow log"), checked
// alone and together, into the fix's object of that sub-model
template <class Model>
int FixBedloadDrag::read_model(const std::string &keyword, const SubModelInfo &info, int first,
                               int narg, char **arg, CoeffValues &values)
{
  const int count = read_values(keyword, info, first, narg, arg, values);
  BEDLOAD::ModelContext context;
  context.dimension = domain->dimension;
  const std::string problem = Model::check(values, context);
  if (!problem.empty()) error->all(FLERR, "fix bedload/drag: keyword '{}' {}", keyword, problem);
  model<Model>() = Model::make(values);
  return count;
}

/* ----------------------------------------------------------------------
   drag off, drag LAW values, or drag CDinf cRe: the linear law, in the form from before
   there were laws (its messages name keyword 'drag'); returns the words read
------------------------------------------------------------------------- */

int FixBedloadDrag::parse_drag(int iarg, int narg, char **arg)
{
  const char *word = (iarg + 1 < narg) ? arg[iarg + 1] : "";
  drag_on = strcmp(word, "off") != 0;
  if (!drag_on) return 2;
  const SubModelInfo *laws = BEDLOAD::drag_laws();
  const std::string names = BEDLOAD::model_names(laws, BEDLOAD::kNumDragLaws);
  law_id = BEDLOAD::find_model(laws, BEDLOAD::kNumDragLaws, word);
  const bool bare = law_id < 0;    // the numbers of the linear law (or none at all)
  if (bare) {
    char *end = nullptr;
    std::strtod(word, &end);
    if (*word != '\0' && end == word)
      error->all(FLERR,
                 "fix bedload/drag: unknown drag law '{}' (valid: {}, the numbers CDinf cRe of "
                 "the linear law, or off)",
                 word, names);
    law_id = BEDLOAD::DragLinearId;
  }
  SubModelInfo info = laws[law_id];
  const std::string usage = std::string(info.usage) + " (or 'off', or a law: " + names + ")";
  if (bare) info.usage = usage.c_str();
  const std::string keyword = bare ? std::string("drag") : std::string("drag ") + word;
  const int first = bare ? iarg + 1 : iarg + 2;
  CoeffValues values;
  int count = 0;
  const char *citation = nullptr;
  switch (law_id) {
#define BEDLOAD_DRAG_LAW(S)                                                  \
  case BEDLOAD::S##Id:                                                       \
    count = read_model<BEDLOAD::S>(keyword, info, first, narg, arg, values); \
    citation = BEDLOAD::S::citation();                                       \
    break;
#include "bedload_submodel_list.h"
#undef BEDLOAD_DRAG_LAW
  }
  if (citation && lmp->citeme) lmp->citeme->add(citation);
  return first - iarg + count;
}

/* ----------------------------------------------------------------------
   flow STYLE values; returns the words read
------------------------------------------------------------------------- */

int FixBedloadDrag::parse_flow(int iarg, int narg, char **arg)
{
  const SubModelInfo *profiles = BEDLOAD::flow_profiles();
  const std::string names = BEDLOAD::model_names(profiles, BEDLOAD::kNumFlowProfiles);
  if (iarg + 1 >= narg)
    error->all(FLERR, "fix bedload/drag: keyword 'flow' needs a style: {}", names);
  flow_id = BEDLOAD::find_model(profiles, BEDLOAD::kNumFlowProfiles, arg[iarg + 1]);
  if (flow_id < 0)
    error->all(FLERR, "fix bedload/drag: unknown flow style '{}' (valid: {})", arg[iarg + 1],
               names);
  const SubModelInfo &info = profiles[flow_id];
  int count = 0;
  switch (flow_id) {
#define BEDLOAD_FLOW_PROFILE(S)                                                             \
  case BEDLOAD::S##Id:                                                                      \
    count = read_model<BEDLOAD::S>(flow_keyword(), info, iarg + 2, narg, arg, flow_values); \
    flow_uses_axes = BEDLOAD::S::kUsesAxes;                                                 \
    break;
#include "bedload_submodel_list.h"
#undef BEDLOAD_FLOW_PROFILE
  }
  // the variable coefficients, in table order: the fix evaluates them for the kernel
  flow_num_variables = 0;
  for (int c = 0; c < info.num_coeffs; c++)
    if (info.coeffs[c].variable && flow_num_variables < BEDLOAD::kMaxFlowVariables)
      flow_var_coeff[flow_num_variables++] = c;
  return 2 + count;
}

// "flow log": the selected profile as messages name it
std::string FixBedloadDrag::flow_keyword() const
{
  return std::string("flow ") + BEDLOAD::flow_profiles()[flow_id].name;
}

/* ----------------------------------------------------------------------
   weight off or weight g gx gy gz; returns the words read
------------------------------------------------------------------------- */

int FixBedloadDrag::parse_weight(int iarg, int narg, char **arg)
{
  weight_on = !(iarg + 1 < narg && strcmp(arg[iarg + 1], "off") == 0);
  if (!weight_on) return 2;
  CoeffValues values;
  read_values("weight", kWeight, iarg + 1, narg, arg, values);
  gravity = values.number[0];
  weight_dir = Vec3(values.number[1], values.number[2], values.number[3]);
  const double length = weight_dir.norm();
  if (length == 0.0)
    error->all(FLERR,
               "fix bedload/drag: keyword 'weight' needs a non-zero direction gx gy gz, got "
               "{} {} {}",
               arg[iarg + 2], arg[iarg + 3], arg[iarg + 4]);
  if (!std::isfinite(length))
    error->all(FLERR,
               "fix bedload/drag: keyword 'weight' direction gx gy gz must have a finite "
               "length (it is normalized), got {} {} {}",
               arg[iarg + 2], arg[iarg + 3], arg[iarg + 4]);
  if (domain->dimension == 2 && weight_dir[2] != 0.0)
    error->all(FLERR, "fix bedload/drag: keyword 'weight' direction must have gz = 0 in 2d, got {}",
               arg[iarg + 4]);
  weight_dir.normalize();
  return 5;
}

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::parse_axes(int iarg, int narg, char **arg)
{
  if (iarg + 2 >= narg)
    error->all(FLERR,
               "fix bedload/drag: keyword 'axes' needs 2 value(s): streamwise vertical (x, y or "
               "z)");
  axes.streamwise = axis_index(arg[iarg + 1]);
  axes.vertical = axis_index(arg[iarg + 2]);
  if (axes.streamwise < 0 || axes.vertical < 0 || axes.streamwise == axes.vertical)
    error->all(FLERR,
               "fix bedload/drag: keyword 'axes' needs two different axes among x y z, got {} {}",
               arg[iarg + 1], arg[iarg + 2]);
  if (domain->dimension == 2 && (axes.streamwise == 2 || axes.vertical == 2))
    error->all(FLERR, "fix bedload/drag: keyword 'axes' must use x and y in 2d, got {} {}",
               arg[iarg + 1], arg[iarg + 2]);
}

/* ---------------------------------------------------------------------- */

int FixBedloadDrag::setmask()
{
  int mask = 0;
  mask |= INITIAL_INTEGRATE;
  mask |= FINAL_INTEGRATE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::init()
{
  reset_dt();

  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix bedload/drag does not support run_style respa");

  find_flow_variables();
  check_grains();
  // a contact solve on the free velocities (bedload_interfaces.h): Moreau-Jean's order
  int dim = 0;
  contact_solve_step =
      force->pair && force->pair->extract(BEDLOAD::kContactSolveInterface, dim) != nullptr;
  // spins: from the torques of the pair style (pair granular, the walton law's solve sets
  // omega itself); pair bedload/restitution's restitution law makes none, so its grains
  // keep the seed's step exactly, at no cost (doc page, "Rotation")
  const bool torque_free_pair = force->pair &&
      force->pair->extract(BEDLOAD::kColliderInterface, dim) != nullptr && !contact_solve_step;
  rotate = atom->omega_flag && atom->torque_flag && !torque_free_pair;
}

/* ----------------------------------------------------------------------
   the LAMMPS variables of the flow profile's variable coefficients (NULL: none)
------------------------------------------------------------------------- */

void FixBedloadDrag::find_flow_variables()
{
  for (int k = 0; k < flow_num_variables; k++) {
    const std::string &name = flow_values.variable[flow_var_coeff[k]];
    flow_var_index[k] = -1;
    flow_var_atom[k] = false;
    if (name.empty()) continue;
    const int ivar = input->variable->find(name.c_str());
    if (ivar < 0)
      error->all(FLERR, "fix bedload/drag: variable '{}' for keyword '{}' not found", name,
                 flow_keyword());
    if (input->variable->atomstyle(ivar))
      flow_var_atom[k] = true;
    else if (!input->variable->equalstyle(ivar))
      error->all(FLERR,
                 "fix bedload/drag: variable '{}' for keyword '{}' must be equal- or atom-style",
                 name, flow_keyword());
    flow_var_index[k] = ivar;
  }
}

/* ----------------------------------------------------------------------
   every grain of the group needs a positive radius and a mass above that of the
   fluid it displaces only when the weight is on (else it would rise: allowed)
------------------------------------------------------------------------- */

void FixBedloadDrag::check_grains()
{
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  // 1: a radius or mass <= 0 or not finite; 2: the inertial mass or submerged weight of
  // a grain is not finite (a huge grain or fluid density, CM or g)
  int bad = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (!(radius[i] > 0.0 && std::isfinite(radius[i]) && rmass[i] > 0.0 &&
          std::isfinite(rmass[i]))) {
      bad = std::max(bad, 1);
      continue;
    }
    const double diameter = 2.0 * radius[i];
    const double inertia = BEDLOAD::inertial_mass(rmass[i], diameter, fluid);
    const double weight = weight_on ? BEDLOAD::submerged_mass(rmass[i], diameter, fluid) * gravity
                                    : 0.0;
    if (!(std::isfinite(inertia) && std::isfinite(1.0 / inertia) && std::isfinite(weight)))
      bad = std::max(bad, 2);
  }
  int bad_any = 0;
  MPI_Allreduce(&bad, &bad_any, 1, MPI_INT, MPI_MAX, world);
  if (bad_any == 1)
    error->all(FLERR,
               "fix bedload/drag: every grain in group {} needs radius > 0 and mass > 0, both "
               "finite (point particles have no drag)",
               group->names[igroup]);
  if (bad_any == 2)
    error->all(FLERR,
               "fix bedload/drag: a grain in group {} has an inertial mass m + CM rho pi d^3/6 "
               "or a submerged weight (m - rho pi d^3/6) g that is not finite "
               "(keywords 'fluid', 'addedmass', 'weight' and the grain's size and mass)",
               group->names[igroup]);
}

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::reset_dt()
{
  check_time_step();
  dtv = update->dt;
  dtf = 0.5 * update->dt;
  fold_constants();
  check_constants();
  select_loops();
}

/* ----------------------------------------------------------------------
   the integrator runs forward in time only: a step <= 0 (or not finite) would
   run it backwards, where the drag grows the slip instead of damping it
------------------------------------------------------------------------- */

void FixBedloadDrag::check_time_step()
{
  BEDLOAD::check_value(lmp, kStyle, "the time step (timestep command)", update->dt,
                       BEDLOAD::positive());
}

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::setup(int /*vflag*/)
{
  if (flow_num_variables > 0) evaluate_flow_variables();
  (this->*store_outputs_loop)();
}

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::initial_integrate(int /*vflag*/)
{
  if (flow_num_variables > 0) evaluate_flow_variables();
  if (contact_solve_step) {
    // Moreau-Jean: every smooth force's velocity change of the whole step now; the contact
    // solve then gives the post-contact velocities, final_integrate moves the grains
    (this->*free_step_loop)();
    spin_by(dtv);
    return;
  }
  (this->*first_half_loop)();
  spin_by(dtf);
}

void FixBedloadDrag::final_integrate()
{
  if (contact_solve_step) {
    move_with_velocities();
    return;
  }
  if (flow_num_variables > 0) evaluate_flow_variables();
  (this->*second_half_loop)();
  spin_by(dtf);
}

// the spins over h: the torques of other styles (rotate) and the fluid's (spin_drag)
void FixBedloadDrag::spin_by(double h)
{
  if (spin_drag)
    (this->*spin_loop)(h);
  else if (rotate)
    rotate_by(h);
}

/* ----------------------------------------------------------------------
   spin stokes: d omega/dt = torque / I + k (Omega - omega), k = stokes_spin_rate, Omega
   half the flow's vorticity at the grain centre, integrated exactly for torque and
   Omega constant over h (relaxed_velocity, as the translational step): stable for
   any k h. The torques count where rotate is on (as rotate_by).
------------------------------------------------------------------------- */

template <class Flow> void FixBedloadDrag::spin_with_drag(double h)
{
  const Flow &flow = model<Flow>();
  double **x = atom->x;
  double **omega = atom->omega;
  double **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double diameter = 2.0 * radius[i];
    const double rate = BEDLOAD::stokes_spin_rate(rmass[i], diameter, rho_fluid, nu_fluid);
    Vec3 accel = Vec3::Zero();
    if (rotate)
      accel = Vec3(torque[i][0], torque[i][1], torque[i][2]) /
          BEDLOAD::sphere_inertia(rmass[i], radius[i]);
    const Vec3 w(omega[i][0], omega[i][1], omega[i][2]);
    const Vec3 next = BEDLOAD::relaxed_velocity(w, accel, flow.rotation(x[i], axes), rate, h);
    for (int k = 0; k < 3; k++) omega[i][k] = next[k];
  }
}

/* ----------------------------------------------------------------------
   spins: omega += h torque / I, I = (2/5) m r^2, the grain's own moment of inertia
   (the fluid adds no rotational inertia; its torque is spin_with_drag's): the torques of any
   other style (pair granular) are integrated as fix nve/sphere does
------------------------------------------------------------------------- */

void FixBedloadDrag::rotate_by(double h)
{
  double **omega = atom->omega;
  double **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *t = torque[i];
    if (t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0) continue;
    const double scale = h / BEDLOAD::sphere_inertia(rmass[i], radius[i]);
    for (int k = 0; k < 3; k++) omega[i][k] += scale * t[k];
  }
}

// Moreau-Jean: positions move with the post-contact velocities, x += dt v
void FixBedloadDrag::move_with_velocities()
{
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit)
      for (int k = 0; k < 3; k++) x[i][k] += dtv * v[i][k];
}

/* ----------------------------------------------------------------------
   once per run (init, reset_dt): the loops compiled for exactly the selected flow
   profile, drag law (or none) and weight (on or off), by the tables of
   bedload_submodel_list.h; the law folds its constants, which are checked with the
   profile's values in the box
------------------------------------------------------------------------- */

void FixBedloadDrag::select_loops()
{
  switch (flow_id) {
#define BEDLOAD_FLOW_PROFILE(S) \
  case BEDLOAD::S##Id:          \
    select_law<BEDLOAD::S>();   \
    break;
#include "bedload_submodel_list.h"
#undef BEDLOAD_FLOW_PROFILE
  }
}

template <class Flow> void FixBedloadDrag::select_law()
{
  if (!drag_on) return select_loops<Flow, BEDLOAD::DragOff>();
  switch (law_id) {
#define BEDLOAD_DRAG_LAW(S)           \
  case BEDLOAD::S##Id:                \
    select_loops<Flow, BEDLOAD::S>(); \
    break;
#include "bedload_submodel_list.h"
#undef BEDLOAD_DRAG_LAW
  }
}

template <class Flow, class Law> void FixBedloadDrag::select_loops()
{
  Law &law = model<Law>();
  law.fold(rho_fluid, nu_fluid);
  std::string problem = law.check_folded();
  if (problem.empty())
    problem = model<Flow>().check_box(flow_keyword(), domain->boxhi[axes.vertical], axes.vertical);
  if (!problem.empty()) error->all(FLERR, "fix bedload/drag: {}", problem);
  first_half_loop = weight_on ? &FixBedloadDrag::first_half<Flow, Law, true>
                              : &FixBedloadDrag::first_half<Flow, Law, false>;
  second_half_loop = weight_on ? &FixBedloadDrag::second_half<Flow, Law, true, false>
                               : &FixBedloadDrag::second_half<Flow, Law, false, false>;
  store_outputs_loop = &FixBedloadDrag::store_outputs<Flow, Law>;
  free_step_loop = weight_on ? &FixBedloadDrag::second_half<Flow, Law, true, true>
                             : &FixBedloadDrag::second_half<Flow, Law, false, true>;
  spin_loop = &FixBedloadDrag::spin_with_drag<Flow>;
}

/* ----------------------------------------------------------------------
   equal-style variables once per call, atom-style ones into fluid_state (column k for
   variable k)
------------------------------------------------------------------------- */

void FixBedloadDrag::evaluate_flow_variables()
{
  if (atom->nmax > nmax_state) grow_arrays(atom->nmax);
  modify->clearstep_compute();
  for (int k = 0; k < flow_num_variables; k++) {
    if (flow_var_index[k] < 0) {
      flow_var_value[k] = 0.0;
    } else if (flow_var_atom[k]) {
      double *first = (atom->nlocal > 0) ? &fluid_state[0][k] : nullptr;
      input->variable->compute_atom(flow_var_index[k], igroup, first, 4, 0);
      check_atom_flow(k);
    } else {
      flow_var_value[k] = input->variable->compute_equal(flow_var_index[k]);
      if (!std::isfinite(flow_var_value[k]))
        BEDLOAD::check_value(lmp, kStyle, flow_variable_text(k), flow_var_value[k],
                             BEDLOAD::any_finite());
    }
  }
  modify->addstep_compute(update->ntimestep + 1);
}

// "variable 'U' (Ux) of keyword 'flow variable'": what a message about variable k names
std::string FixBedloadDrag::flow_variable_text(int k) const
{
  const int coeff = flow_var_coeff[k];
  return fmt::format("variable '{}' ({}) of keyword '{}'", flow_values.variable[coeff],
                     BEDLOAD::flow_profiles()[flow_id].coeffs[coeff].name, flow_keyword());
}

// an atom-style component, just evaluated into column k of fluid_state: finite for every
// grain of the group (the rank holding a bad grain stops, naming it)
void FixBedloadDrag::check_atom_flow(int k)
{
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && !std::isfinite(fluid_state[i][k]))
      BEDLOAD::check_value(lmp, kStyle,
                           fmt::format("{} at atom {}", flow_variable_text(k), atom->tag[i]),
                           fluid_state[i][k], BEDLOAD::any_finite(), false);
}

/* ----------------------------------------------------------------------
   the flow at grain i: the profile's kernel, given the grain's values of the
   variable coefficients
------------------------------------------------------------------------- */

template <class Flow>
BEDLOAD_ALWAYS_INLINE Vec3 FixBedloadDrag::flow_velocity(const Flow &flow, int i) const
{
  Vec3 variables = Vec3::Zero();
  for (int k = 0; k < Flow::kNumVariables; k++)
    variables[k] = flow_var_atom[k] ? fluid_state[i][k] : flow_var_value[k];
  return flow.velocity(atom->x[i], axes, variables);
}

// The flow at the start of a step, for a profile of the height alone (kReuseAtSameHeight,
// the log law): the second half of the previous step evaluated it at the same position
// (nothing moves grains between final_integrate and the next initial_integrate in a run),
// so reuse it when the stored height is exactly this one (one log per grain and step
// instead of two; any other change of x recomputes it).
template <class Flow>
BEDLOAD_ALWAYS_INLINE Vec3 FixBedloadDrag::start_flow_velocity(const Flow &flow, int i) const
{
  if (Flow::kReuseAtSameHeight && flow_height[i] == atom->x[i][axes.vertical])
    return Vec3(fluid_state[i][0], fluid_state[i][1], fluid_state[i][2]);
  return flow_velocity(flow, i);
}

/* ----------------------------------------------------------------------
   constants of the loops, folded once per run (init, reset_dt; the drag law folds its
   own in select_loops): every grain then needs one division (its inertial mass) and no
   other
------------------------------------------------------------------------- */

void FixBedloadDrag::fold_constants()
{
  fluid = BEDLOAD::fluid_inertia(rho_fluid, added_mass_coeff, weight_on ? gravity : 0.0);
  weight_accel = gravity * weight_dir;
}

/* ----------------------------------------------------------------------
   the folded constants are finite: each keyword's values are, but their products can
   overflow (e.g. rho = nu = 1e300); the drag law's and the flow's follow in select_loops
------------------------------------------------------------------------- */

void FixBedloadDrag::check_constants()
{
  using BEDLOAD::check_value;
  const BEDLOAD::Range range = BEDLOAD::non_negative();
  check_value(lmp, kStyle, "the added mass per d^3, CM rho pi/6 (keywords 'addedmass', 'fluid')",
              fluid.added_mass_per_d3, range);
  check_value(lmp, kStyle, "the displaced mass per d^3, rho pi/6 (keyword 'fluid')",
              fluid.displaced_mass_per_d3, range);
}

/* ----------------------------------------------------------------------
   the next block of the group's grains from grain i on (at most kDragLanes; i moves
   past them): diameter, 1/(m + C_M rho V), the acceleration from every force but drag,
   the velocity and the flow flow_at(i) into `lanes`, the indices into `index`; their
   submerged weights are added to *weight_sum (if given). Returns how many.
------------------------------------------------------------------------- */

template <bool WEIGHT, class FlowAt>
BEDLOAD_ALWAYS_INLINE int FixBedloadDrag::gather_block(int &i, int nlocal,
                                                       BEDLOAD::DragLanes &lanes, int *index,
                                                       FlowAt flow_at, Vec3 *weight_sum) const
{
  const int *mask = atom->mask;
  const double *rmass = atom->rmass, *radius = atom->radius;
  double **v = atom->v, **f = atom->f;
  int n = 0;
  for (; i < nlocal && n < BEDLOAD::kDragLanes; i++) {
    if (!(mask[i] & groupbit)) continue;
    const Vec3 flow = flow_at(i);
    lanes.diameter[n] = 2.0 * radius[i];
    lanes.mass[n] = rmass[i];
    for (int k = 0; k < 3; k++) {
      lanes.accel[k][n] = f[i][k];
      lanes.u[k][n] = v[i][k];
      lanes.flow[k][n] = flow[k];
    }
    index[n++] = i;
  }
  BEDLOAD::inertia_lanes<WEIGHT>(lanes, fluid, weight_accel, n);
  if (WEIGHT && weight_sum)    // in grain order, as the sum always ran
    for (int l = 0; l < n; l++)
      for (int k = 0; k < 3; k++) (*weight_sum)[k] += lanes.weight[k][l];
  return n;
}

/* ----------------------------------------------------------------------
   first half of the step: with the forces f(t) of the other styles and the drag
   frozen at the start of the step, the exact solution of Eq. 1 gives the new
   position after dt and the velocity after dt/2. Grains go through in blocks of
   kDragLanes (bedload_drag_lanes.h: the same arithmetic, overlapped).
------------------------------------------------------------------------- */

template <class Flow, class Law, bool WEIGHT> void FixBedloadDrag::first_half()
{
  double **x = atom->x;
  double **v = atom->v;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  const Flow profile = model<Flow>();
  const Law law = model<Law>();
  BEDLOAD::DragLanes lanes{};    // zeroed once a call, for clang-analyzer, which does not
                                 // follow the lane loops (none reads a lane before it writes it)
  int index[BEDLOAD::kDragLanes];

  const auto flow_at = [&](int j) {
    return start_flow_velocity(profile, j);
  };

  int i = 0;
  while (i < nlocal) {
    const int n = gather_block<WEIGHT>(i, nlocal, lanes, index, flow_at, nullptr);
    BEDLOAD::first_half_lanes<BEDLOAD::drags<Law>()>(lanes, law, dtv, n);
    for (int l = 0; l < n; l++) {
      const int j = index[l];
      for (int k = 0; k < 3; k++) {
        x[j][k] += lanes.dx[k][l];
        v[j][k] = lanes.u[k][l];
      }
    }
  }
}

/* ----------------------------------------------------------------------
   second half: forces f(t+dt) at the new positions; the drag coefficient at the end
   of the step comes from one predictor pass, so the two half steps form a
   trapezoidal rule (second order) and the stiff limit relaxes to the terminal state
------------------------------------------------------------------------- */

template <class Flow, class Law, bool WEIGHT, bool FREE> void FixBedloadDrag::second_half()
{
  double **x = atom->x;
  double **v = atom->v;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  if (atom->nmax > nmax_state) grow_arrays(atom->nmax);
  const Flow profile = model<Flow>();
  const Law law = model<Law>();
  BEDLOAD::DragLanes lanes{};    // zeroed once a call, for clang-analyzer, which does not
                                 // follow the lane loops (none reads a lane before it writes it)
  int index[BEDLOAD::kDragLanes];

  Vec3 drag_sum = Vec3::Zero();
  Vec3 weight_sum = Vec3::Zero();

  // FREE: the free step of Moreau-Jean's order, both halves at once with the forces and
  // the flow of the start of the step, positions left (final_integrate moves them)
  const auto flow_at = [&](int j) {
    return FREE ? start_flow_velocity(profile, j) : flow_velocity(profile, j);
  };

  int i = 0;
  while (i < nlocal) {
    const int n = gather_block<WEIGHT>(i, nlocal, lanes, index, flow_at, &weight_sum);
    if (FREE) BEDLOAD::first_half_lanes<BEDLOAD::drags<Law>()>(lanes, law, dtv, n);
    BEDLOAD::second_half_lanes<BEDLOAD::drags<Law>()>(lanes, law, dtf, n);
    for (int l = 0; l < n; l++) {
      const int j = index[l];
      double *state = fluid_state[j];
      for (int k = 0; k < 3; k++) {
        v[j][k] = lanes.u[k][l];
        state[k] = lanes.flow[k][l];
        if (BEDLOAD::drags<Law>())
          drag_sum[k] += lanes.beta[l] * (lanes.flow[k][l] - lanes.u[k][l]);
      }
      state[3] = BEDLOAD::particle_reynolds(lanes.slip_speed[l], lanes.diameter[l], nu_fluid);
      flow_height[j] = x[j][axes.vertical];
    }
  }

  for (int k = 0; k < 3; k++) {
    force_local[k] = drag_sum[k];
    force_local[3 + k] = weight_sum[k];
  }
  force_reduced = false;
}

/* ----------------------------------------------------------------------
   outputs at the current state (run setup): fluid velocity, Re, forces
------------------------------------------------------------------------- */

template <class Flow, class Law> void FixBedloadDrag::store_outputs()
{
  double **v = atom->v;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  if (atom->nmax > nmax_state) grow_arrays(atom->nmax);
  for (double &value : force_local) value = 0.0;
  const Flow profile = model<Flow>();
  const Law law = model<Law>();

  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) {
      for (int k = 0; k < 4; k++) fluid_state[i][k] = 0.0;
      continue;
    }
    const double diameter = 2.0 * radius[i];
    const Vec3 flow = flow_velocity(profile, i);
    const Vec3 slip = flow - Vec3(v[i][0], v[i][1], v[i][2]);
    if (BEDLOAD::drags<Law>()) {
      const Vec3 drag = law.beta(slip.norm(), diameter) * slip;
      for (int k = 0; k < 3; k++) force_local[k] += drag[k];
    }
    if (weight_on) {
      const Vec3 weight = BEDLOAD::submerged_mass(atom->rmass[i], diameter, fluid) * weight_accel;
      for (int k = 0; k < 3; k++) force_local[3 + k] += weight[k];
    }
    for (int k = 0; k < 3; k++) fluid_state[i][k] = flow[k];
    fluid_state[i][3] = BEDLOAD::particle_reynolds(slip.norm(), diameter, nu_fluid);
    flow_height[i] = atom->x[i][axes.vertical];
  }
  force_reduced = false;
}

/* ---------------------------------------------------------------------- */

double FixBedloadDrag::compute_vector(int n)
{
  if (!force_reduced) {
    MPI_Allreduce(force_local, force_total, 6, MPI_DOUBLE, MPI_SUM, world);
    force_reduced = true;
  }
  return force_total[n];
}

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::grow_arrays(int nmax)
{
  memory->grow(fluid_state, nmax, 4, "bedload/drag:fluid_state");
  memory->grow(flow_height, nmax, "bedload/drag:flow_height");
  for (int i = nmax_state; i < nmax; i++) flow_height[i] = std::numeric_limits<double>::quiet_NaN();
  array_atom = fluid_state;
  nmax_state = nmax;
}

void FixBedloadDrag::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < 4; k++) fluid_state[j][k] = fluid_state[i][k];
  flow_height[j] = flow_height[i];
}

double FixBedloadDrag::memory_usage()
{
  return 5.0 * nmax_state * sizeof(double);
}

/* ----------------------------------------------------------------------
   what the wall and pair styles need to use the same inertial mass: the fluid
   (bedload_interfaces.h), and its constants one by one under their older names
------------------------------------------------------------------------- */

void *FixBedloadDrag::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, BEDLOAD::kFluidInterface) == 0) return &fluid;
  if (strcmp(name, "added_mass_coeff") == 0) return &added_mass_coeff;
  if (strcmp(name, "rho_fluid") == 0) return &rho_fluid;
  if (strcmp(name, "nu_fluid") == 0) return &nu_fluid;
  if (strcmp(name, "gravity") == 0) return weight_on ? &gravity : nullptr;
  return nullptr;
}

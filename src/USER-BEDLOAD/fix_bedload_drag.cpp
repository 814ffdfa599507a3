/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/drag: fluid forces of doc/model.md, Eq. 1 with an exponential
   (exponential-time-differencing) velocity-Verlet integrator.
------------------------------------------------------------------------- */

#include "fix_bedload_drag.h"

#include "atom.h"
#include "bedload_args.h"
#include "bedload_common.h"
#include "bedload_interfaces.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using BEDLOAD::Vec3;

namespace {
const char kStyle[] = "fix bedload/drag";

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
    Fix(lmp, narg, arg), rho_fluid(-1.0), nu_fluid(-1.0), drag_on(true), added_mass_coeff(0.5),
    weight_on(false), gravity(0.0), weight_dir(0.0, -1.0, 0.0), flow_style(FLOW_NONE),
    streamwise_axis(0), vertical_axis(1),
    flow_uniform(Vec3::Zero()), flow_var_index{-1, -1, -1}, flow_var_atom{false, false, false},
    flow_var_value(Vec3::Zero()), dtv(0.0), dtf(0.0), added_mass_per_d3(0.0),
    displaced_mass_per_d3(0.0), weight_accel(Vec3::Zero()), fluid_state(nullptr),
    flow_height(nullptr),
    nmax_state(0), force_local{0, 0, 0, 0, 0, 0}, force_total{0, 0, 0, 0, 0, 0},
    force_reduced(false)
{
  BEDLOAD::cite_model(lmp);
  BEDLOAD::require_sphere_grains(lmp, "fix bedload/drag");

  parse_args(narg, arg);
  fold_constants();    // other styles read the fluid's inertia at their init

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

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::parse_args(int narg, char **arg)
{
  using BEDLOAD::any_finite;
  using BEDLOAD::non_negative;
  using BEDLOAD::positive;
  const int dim = domain->dimension;
  bool have_fluid = false, have_axes = false;
  std::vector<std::string> seen;    // keywords given so far: each at most once
  int iarg = 3;

  // number of values following keyword arg[iarg]; stops with a message naming them
  auto need = [&](const char *keyword, int count, const char *names) {
    if (iarg + count >= narg)
      error->all(FLERR, "fix bedload/drag: keyword '{}' needs {} value(s): {}", keyword, count,
                 names);
  };
  // value arg[i], named `name` of keyword `keyword`, finite and within `range`
  auto number = [&](int i, const char *keyword, const char *name, const BEDLOAD::Range &range) {
    return BEDLOAD::number_arg(lmp, kStyle, fmt::format("keyword '{}' {}", keyword, name), arg[i],
                               range);
  };

  while (iarg < narg) {
    const char *keyword = arg[iarg];
    if (std::find(seen.begin(), seen.end(), keyword) != seen.end())
      error->all(FLERR,
                 "fix bedload/drag: keyword '{}' given twice (each keyword at most once; the "
                 "second would silently replace the first)",
                 keyword);
    seen.emplace_back(keyword);
    if (strcmp(keyword, "fluid") == 0) {
      need("fluid", 2, "rho nu");
      rho_fluid = number(iarg + 1, "fluid", "density rho", positive());
      nu_fluid = number(iarg + 2, "fluid", "kinematic viscosity nu", positive());
      have_fluid = true;
      iarg += 3;
    } else if (strcmp(keyword, "drag") == 0) {
      if (iarg + 1 < narg && strcmp(arg[iarg + 1], "off") == 0) {
        drag_on = false;
        iarg += 2;
        continue;
      }
      need("drag", 2, "CDinf cRe (or 'off')");
      drag_law.cd_inf = number(iarg + 1, "drag", "CDinf", non_negative());
      drag_law.c_re = number(iarg + 2, "drag", "cRe", non_negative());
      if (drag_law.cd_inf == 0.0 && drag_law.c_re == 0.0)
        error->all(FLERR,
                   "fix bedload/drag: keyword 'drag' needs CDinf >= 0 and cRe >= 0, not both 0 "
                   "(use 'drag off'), got {} {}",
                   arg[iarg + 1], arg[iarg + 2]);
      drag_on = true;
      iarg += 3;
    } else if (strcmp(keyword, "addedmass") == 0) {
      need("addedmass", 1, "CM");
      added_mass_coeff = number(iarg + 1, "addedmass", "CM", non_negative());
      iarg += 2;
    } else if (strcmp(keyword, "weight") == 0) {
      if (iarg + 1 < narg && strcmp(arg[iarg + 1], "off") == 0) {
        weight_on = false;
        iarg += 2;
        continue;
      }
      need("weight", 4, "g gx gy gz (or 'off')");
      gravity = number(iarg + 1, "weight", "gravity g", positive());
      weight_dir = Vec3(number(iarg + 2, "weight", "direction gx", any_finite()),
                        number(iarg + 3, "weight", "direction gy", any_finite()),
                        number(iarg + 4, "weight", "direction gz", any_finite()));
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
      if (dim == 2 && weight_dir[2] != 0.0)
        error->all(FLERR,
                   "fix bedload/drag: keyword 'weight' direction must have gz = 0 in 2d, got {}",
                   arg[iarg + 4]);
      weight_dir.normalize();
      weight_on = true;
      iarg += 5;
    } else if (strcmp(keyword, "flow") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR,
                   "fix bedload/drag: keyword 'flow' needs a style: none, uniform, log or "
                   "variable");
      const char *style = arg[iarg + 1];
      if (strcmp(style, "none") == 0) {
        flow_style = FLOW_NONE;
        iarg += 2;
      } else if (strcmp(style, "uniform") == 0) {
        iarg++;
        need("flow uniform", 3, "Ux Uy Uz");
        flow_uniform = Vec3(number(iarg + 1, "flow uniform", "Ux", any_finite()),
                            number(iarg + 2, "flow uniform", "Uy", any_finite()),
                            number(iarg + 3, "flow uniform", "Uz", any_finite()));
        if (dim == 2 && flow_uniform[2] != 0.0)
          error->all(FLERR, "fix bedload/drag: keyword 'flow uniform' needs Uz = 0 in 2d, got {}",
                     arg[iarg + 3]);
        BEDLOAD::check_value(lmp, kStyle, "keyword 'flow uniform' speed |(Ux, Uy, Uz)|",
                             flow_uniform.norm(), non_negative());
        flow_style = FLOW_UNIFORM;
        iarg += 4;
      } else if (strcmp(style, "log") == 0) {
        iarg++;
        need("flow log", 4, "ustar kappa ks datum");
        log_law.ustar = number(iarg + 1, "flow log", "ustar", non_negative());
        log_law.kappa = number(iarg + 2, "flow log", "kappa", positive());
        log_law.ks = number(iarg + 3, "flow log", "roughness ks", positive());
        log_law.datum = number(iarg + 4, "flow log", "datum", any_finite());
        BEDLOAD::check_value(lmp, kStyle, "keyword 'flow log' ustar/kappa",
                             log_law.ustar / log_law.kappa, non_negative());
        flow_style = FLOW_LOG;
        iarg += 5;
      } else if (strcmp(style, "variable") == 0) {
        iarg++;
        need("flow variable", 3, "v_Ux v_Uy v_Uz (each v_name or NULL)");
        for (int k = 0; k < 3; k++) {
          const char *value = arg[iarg + 1 + k];
          if (strcmp(value, "NULL") == 0) {
            flow_var_name[k].clear();
          } else if (strncmp(value, "v_", 2) == 0 && value[2] != '\0') {
            flow_var_name[k] = value + 2;
          } else {
            error->all(FLERR,
                       "fix bedload/drag: keyword 'flow variable' needs v_name or NULL for "
                       "each component, got {}",
                       value);
          }
        }
        if (dim == 2 && !flow_var_name[2].empty())
          error->all(FLERR, "fix bedload/drag: keyword 'flow variable' needs NULL for Uz in 2d");
        flow_style = FLOW_VARIABLE;
        iarg += 4;
      } else {
        error->all(FLERR,
                   "fix bedload/drag: unknown flow style '{}' (valid: none, uniform, log, "
                   "variable)",
                   style);
      }
    } else if (strcmp(keyword, "axes") == 0) {
      need("axes", 2, "streamwise vertical (x, y or z)");
      streamwise_axis = axis_index(arg[iarg + 1]);
      vertical_axis = axis_index(arg[iarg + 2]);
      if (streamwise_axis < 0 || vertical_axis < 0 || streamwise_axis == vertical_axis)
        error->all(FLERR,
                   "fix bedload/drag: keyword 'axes' needs two different axes among x y z, "
                   "got {} {}",
                   arg[iarg + 1], arg[iarg + 2]);
      if (dim == 2 && (streamwise_axis == 2 || vertical_axis == 2))
        error->all(FLERR, "fix bedload/drag: keyword 'axes' must use x and y in 2d, got {} {}",
                   arg[iarg + 1], arg[iarg + 2]);
      have_axes = true;
      iarg += 3;
    } else {
      error->all(FLERR,
                 "fix bedload/drag: unknown keyword '{}' (valid: fluid, drag, addedmass, weight, "
                 "flow, axes)",
                 keyword);
    }
  }

  if (!have_fluid) error->all(FLERR, "fix bedload/drag: keyword 'fluid rho nu' is required");
  if (have_axes && flow_style != FLOW_LOG)
    error->all(FLERR,
               "fix bedload/drag: keyword 'axes' orients the log law and needs 'flow log' (the "
               "flow is {} here)",
               flow_style == FLOW_NONE          ? "none"
                   : flow_style == FLOW_UNIFORM ? "uniform"
                                                : "variable");

  if (flow_style == FLOW_LOG) {
    const double top = domain->boxhi[vertical_axis];
    if (log_law.datum + log_law.ks / 30.0 >= top)
      error->all(FLERR,
                 "fix bedload/drag: keyword 'flow log' needs datum + ks/30 below the top of the "
                 "box ({}), got datum {}",
                 top, log_law.datum);
  }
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
  check_time_step();
  dtv = update->dt;
  dtf = 0.5 * update->dt;
  fold_constants();
  check_constants();

  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix bedload/drag does not support run_style respa");

  for (int k = 0; k < 3; k++) {
    flow_var_index[k] = -1;
    flow_var_atom[k] = false;
    if (flow_style != FLOW_VARIABLE || flow_var_name[k].empty()) continue;
    const int ivar = input->variable->find(flow_var_name[k].c_str());
    if (ivar < 0)
      error->all(FLERR, "fix bedload/drag: variable '{}' for keyword 'flow variable' not found",
                 flow_var_name[k]);
    if (input->variable->atomstyle(ivar))
      flow_var_atom[k] = true;
    else if (!input->variable->equalstyle(ivar))
      error->all(FLERR,
                 "fix bedload/drag: variable '{}' for keyword 'flow variable' must be equal- or "
                 "atom-style",
                 flow_var_name[k]);
    flow_var_index[k] = ivar;
  }

  check_grains();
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
    const double d3 = diameter * diameter * diameter;
    const double inertia = rmass[i] + added_mass_per_d3 * d3;
    const double weight = weight_on ? (rmass[i] - displaced_mass_per_d3 * d3) * gravity : 0.0;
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
  if (flow_style == FLOW_VARIABLE) evaluate_flow_variables();
  switch (flow_style) {
    case FLOW_NONE:
      store_outputs<FLOW_NONE>();
      break;
    case FLOW_UNIFORM:
      store_outputs<FLOW_UNIFORM>();
      break;
    case FLOW_LOG:
      store_outputs<FLOW_LOG>();
      break;
    default:
      store_outputs<FLOW_VARIABLE>();
  }
}

/* ---------------------------------------------------------------------- */

void FixBedloadDrag::initial_integrate(int /*vflag*/)
{
  if (flow_style == FLOW_VARIABLE) evaluate_flow_variables();
  dispatch(true);
}

void FixBedloadDrag::final_integrate()
{
  if (flow_style == FLOW_VARIABLE) evaluate_flow_variables();
  dispatch(false);
}

/* ----------------------------------------------------------------------
   select the loop compiled for exactly the effects that are on
------------------------------------------------------------------------- */

#define BEDLOAD_DRAG_CALL(FLOW, DRAG, WEIGHT) \
  (first ? first_half<FLOW, DRAG, WEIGHT>() : second_half<FLOW, DRAG, WEIGHT>())

#define BEDLOAD_DRAG_WEIGHT(FLOW)         \
  if (drag_on && weight_on)               \
    BEDLOAD_DRAG_CALL(FLOW, true, true);  \
  else if (drag_on)                       \
    BEDLOAD_DRAG_CALL(FLOW, true, false); \
  else if (weight_on)                     \
    BEDLOAD_DRAG_CALL(FLOW, false, true); \
  else                                    \
    BEDLOAD_DRAG_CALL(FLOW, false, false);

void FixBedloadDrag::dispatch(bool first)
{
  switch (flow_style) {
    case FLOW_NONE:
      BEDLOAD_DRAG_WEIGHT(FLOW_NONE);
      break;
    case FLOW_UNIFORM:
      BEDLOAD_DRAG_WEIGHT(FLOW_UNIFORM);
      break;
    case FLOW_LOG:
      BEDLOAD_DRAG_WEIGHT(FLOW_LOG);
      break;
    default:
      BEDLOAD_DRAG_WEIGHT(FLOW_VARIABLE);
  }
}

#undef BEDLOAD_DRAG_WEIGHT
#undef BEDLOAD_DRAG_CALL

/* ----------------------------------------------------------------------
   equal-style components once per call, atom-style ones into fluid_state
------------------------------------------------------------------------- */

void FixBedloadDrag::evaluate_flow_variables()
{
  if (atom->nmax > nmax_state) grow_arrays(atom->nmax);
  modify->clearstep_compute();
  for (int k = 0; k < 3; k++) {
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

// "variable 'U' (Ux) of keyword 'flow variable'": what a message about component k names
std::string FixBedloadDrag::flow_variable_text(int k) const
{
  static const char *const component[3] = {"Ux", "Uy", "Uz"};
  return fmt::format("variable '{}' ({}) of keyword 'flow variable'", flow_var_name[k],
                     component[k]);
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

/* ---------------------------------------------------------------------- */

template <int FLOW> BEDLOAD_ALWAYS_INLINE Vec3 FixBedloadDrag::flow_velocity(int i) const
{
  Vec3 flow = Vec3::Zero();
  if (FLOW == FLOW_UNIFORM) {
    flow = flow_uniform;
  } else if (FLOW == FLOW_LOG) {
    flow[streamwise_axis] = BEDLOAD::log_law_velocity(atom->x[i][vertical_axis], log_law);
  } else if (FLOW == FLOW_VARIABLE) {
    for (int k = 0; k < 3; k++) flow[k] = flow_var_atom[k] ? fluid_state[i][k] : flow_var_value[k];
  }
  return flow;
}

// The log law at the start of a step: the second half of the previous step evaluated
// it at the same position (nothing moves grains between final_integrate and the next
// initial_integrate in a run), so reuse it when the stored height is exactly this one
// (one log per grain and step instead of two; any other change of x recomputes it).
template <int FLOW> BEDLOAD_ALWAYS_INLINE Vec3 FixBedloadDrag::start_flow_velocity(int i) const
{
  if (FLOW == FLOW_LOG && flow_height[i] == atom->x[i][vertical_axis]) {
    Vec3 flow = Vec3::Zero();
    flow[streamwise_axis] = fluid_state[i][streamwise_axis];
    return flow;
  }
  return flow_velocity<FLOW>(i);
}

/* ----------------------------------------------------------------------
   constants of the loops, folded once per run (init, reset_dt): every grain
   then needs one division (its inertial mass) and no other
------------------------------------------------------------------------- */

void FixBedloadDrag::fold_constants()
{
  const double sixth_pi = BEDLOAD::kPi / 6.0;
  added_mass_per_d3 = added_mass_coeff * rho_fluid * sixth_pi;
  displaced_mass_per_d3 = rho_fluid * sixth_pi;
  weight_accel = gravity * weight_dir;
  beta_coeffs = BEDLOAD::drag_beta_coeffs(rho_fluid, nu_fluid, drag_law);
  fluid = BEDLOAD::fluid_inertia(rho_fluid, added_mass_coeff, weight_on ? gravity : 0.0);
}

/* ----------------------------------------------------------------------
   the folded constants and the largest flow speed are finite: each keyword's values
   are, but their products can overflow (e.g. rho = nu = 1e300)
------------------------------------------------------------------------- */

void FixBedloadDrag::check_constants()
{
  using BEDLOAD::check_value;
  const BEDLOAD::Range range = BEDLOAD::non_negative();
  check_value(lmp, kStyle, "the added mass per d^3, CM rho pi/6 (keywords 'addedmass', 'fluid')",
              added_mass_per_d3, range);
  check_value(lmp, kStyle, "the displaced mass per d^3, rho pi/6 (keyword 'fluid')",
              displaced_mass_per_d3, range);
  if (drag_on) {
    check_value(lmp, kStyle,
                "the drag constant rho (pi/8) CDinf (keywords 'fluid' rho and 'drag' CDinf)",
                beta_coeffs.per_speed_d2, range);
    check_value(lmp, kStyle,
                "the drag constant rho (pi/8) cRe nu (keywords 'fluid' rho nu and 'drag' cRe)",
                beta_coeffs.constant_d, range);
  }
  if (flow_style == FLOW_LOG) {
    // U grows with height: its largest value in the box is at the top
    const double top = domain->boxhi[vertical_axis];
    check_value(lmp, kStyle,
                fmt::format("the log-law flow speed at the top of the box ({} = {}) of keyword "
                            "'flow log'",
                            "xyz"[vertical_axis], top),
                BEDLOAD::log_law_velocity(top, log_law), range);
  }
}

/* ----------------------------------------------------------------------
   per-grain terms of Eq. 1: 1/(m + C_M rho V), the submerged weight (m - rho V) g,
   and the acceleration from every force but drag (other styles' f plus weight)
------------------------------------------------------------------------- */

template <bool WEIGHT>
BEDLOAD_ALWAYS_INLINE FixBedloadDrag::GrainTerms FixBedloadDrag::grain_terms(int i) const
{
  GrainTerms grain;
  const double mass = atom->rmass[i];
  grain.diameter = 2.0 * atom->radius[i];
  const double d3 = grain.diameter * grain.diameter * grain.diameter;
  grain.inv_inertia = 1.0 / (mass + added_mass_per_d3 * d3);
  const double *force = atom->f[i];
  grain.accel = Vec3(force[0], force[1], force[2]);
  if (WEIGHT) {
    grain.weight = (mass - displaced_mass_per_d3 * d3) * weight_accel;
    grain.accel += grain.weight;
  } else {
    grain.weight.setZero();
  }
  grain.accel *= grain.inv_inertia;
  return grain;
}

/* ----------------------------------------------------------------------
   first half of the step: with the forces f(t) of the other styles and the drag
   frozen at the start of the step, the exact solution of Eq. 1 gives the new
   position after dt and the velocity after dt/2
------------------------------------------------------------------------- */

template <int FLOW, bool DRAG, bool WEIGHT> void FixBedloadDrag::first_half()
{
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const GrainTerms grain = grain_terms<WEIGHT>(i);

    const Vec3 u0(v[i][0], v[i][1], v[i][2]);
    const Vec3 flow = start_flow_velocity<FLOW>(i);
    double lambda = 0.0;
    if (DRAG)
      lambda =
          BEDLOAD::drag_beta((flow - u0).norm(), grain.diameter, beta_coeffs) * grain.inv_inertia;

    Vec3 dx, uh;
    BEDLOAD::relaxed_first_half(u0, grain.accel, flow, lambda, dtv, dx, uh);
    for (int k = 0; k < 3; k++) {
      x[i][k] += dx[k];
      v[i][k] = uh[k];
    }
  }
}

/* ----------------------------------------------------------------------
   second half: forces f(t+dt) at the new positions; the drag coefficient at the end
   of the step comes from one predictor pass, so the two half steps form a
   trapezoidal rule (second order) and the stiff limit relaxes to the terminal state
------------------------------------------------------------------------- */

template <int FLOW, bool DRAG, bool WEIGHT> void FixBedloadDrag::second_half()
{
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  if (atom->nmax > nmax_state) grow_arrays(atom->nmax);

  Vec3 drag_sum = Vec3::Zero();
  Vec3 weight_sum = Vec3::Zero();

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const GrainTerms grain = grain_terms<WEIGHT>(i);
    const double diameter = grain.diameter;
    if (WEIGHT) weight_sum += grain.weight;

    const Vec3 uh(v[i][0], v[i][1], v[i][2]);
    const Vec3 flow = flow_velocity<FLOW>(i);
    Vec3 u1;
    double beta = 0.0;
    if (DRAG) {
      beta = BEDLOAD::drag_beta((flow - uh).norm(), diameter, beta_coeffs);
      const Vec3 predicted =
          BEDLOAD::relaxed_velocity(uh, grain.accel, flow, beta * grain.inv_inertia, dtf);
      beta = BEDLOAD::drag_beta((flow - predicted).norm(), diameter, beta_coeffs);
      u1 = BEDLOAD::relaxed_velocity(uh, grain.accel, flow, beta * grain.inv_inertia, dtf);
    } else {
      u1 = uh + dtf * grain.accel;
    }
    for (int k = 0; k < 3; k++) v[i][k] = u1[k];

    const Vec3 slip = flow - u1;
    if (DRAG) drag_sum += beta * slip;
    double *state = fluid_state[i];
    for (int k = 0; k < 3; k++) state[k] = flow[k];
    state[3] = BEDLOAD::particle_reynolds(slip.norm(), diameter, nu_fluid);
    flow_height[i] = x[i][vertical_axis];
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

template <int FLOW> void FixBedloadDrag::store_outputs()
{
  double **v = atom->v;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  if (atom->nmax > nmax_state) grow_arrays(atom->nmax);
  for (double &value : force_local) value = 0.0;

  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) {
      for (int k = 0; k < 4; k++) fluid_state[i][k] = 0.0;
      continue;
    }
    const double diameter = 2.0 * radius[i];
    const Vec3 flow = flow_velocity<FLOW>(i);
    const Vec3 slip = flow - Vec3(v[i][0], v[i][1], v[i][2]);
    if (drag_on) {
      const Vec3 drag = BEDLOAD::drag_force(slip, diameter, rho_fluid, nu_fluid, drag_law);
      for (int k = 0; k < 3; k++) force_local[k] += drag[k];
    }
    if (weight_on) {
      const Vec3 weight = grain_terms<true>(i).weight;
      for (int k = 0; k < 3; k++) force_local[3 + k] += weight[k];
    }
    for (int k = 0; k < 3; k++) fluid_state[i][k] = flow[k];
    fluid_state[i][3] = BEDLOAD::particle_reynolds(slip.norm(), diameter, nu_fluid);
    flow_height[i] = atom->x[i][vertical_axis];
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
   constants the wall and pair styles need to use the same inertial mass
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

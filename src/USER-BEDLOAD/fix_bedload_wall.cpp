/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/wall: rough bed, swept contacts, rebound (doc/model.md, Eq. 3),
   rest and rolling, bed-contact and hop statistics.
------------------------------------------------------------------------- */

#include "fix_bedload_wall.h"

#include "atom.h"
#include "bedload_args.h"
#include "bedload_common.h"
#include "bedload_contact.h"
#include "bedload_text.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <set>
#include <sys/stat.h>

using namespace LAMMPS_NS;
using namespace FixConst;
using BEDLOAD::Vec3;

namespace {
constexpr const char *kStyle = "fix bedload/wall";
constexpr int kEventFields = 13;    // kind, step, time, id, then 9 values (see doc)
constexpr double kRadToDeg = 180.0 / BEDLOAD::kPi;

// bed grains of a regular or random bed at most (their heights: 80 MB)
constexpr long long kMaxBedGrains = BEDLOAD::kMaxBins;
// the origin of the bed row within this many box lengths of the box: the bed grain
// centres x0 + k d_b near the box then keep the precision of the box coordinates
constexpr double kOriginBoxLengths = 10.0;
// contacts of one grain in one step at most (a bound on the work of a step)
constexpr long long kMaxContactsLimit = 1000000;
// histogram ranges: wide enough for any units, narrow enough that bin widths and
// densities stay finite normal numbers
constexpr double kHistogramRangeMin = 1e-100, kHistogramRangeMax = 1e100;

// layout of the restart state: version 2 starts with -2 (version 1, before event times were
// kept, started with nbins, always >= 1)
constexpr int kRestartVersion = 2;

const char *const kKeywords =
    "plane, diameter, origin, sigma, restitution, coeffs, contact, sides, rest, maxcontacts, "
    "histogram, events, bedfile";
// the side walls' keys among the bed's contacts (bed grains have their indices)
constexpr long kSideLoKey = 0x7FFFFFF0L;
constexpr long kSideHiKey = 0x7FFFFFF1L;

}    // namespace

/* ---------------------------------------------------------------------- */

FixBedloadWall::FixBedloadWall(LAMMPS *lmp, int narg, char **arg) :
    FixBedloadPerAtom(lmp, narg, arg, NCOL), bed_model(BEDLOAD::BED_BedFlat), plane(0.0),
    bed_diameter(0.0), origin(0.0), origin_set(false), height_sigma(0.0), sigma_set(false),
    resolve_fn(nullptr), hold_and_save_fn(nullptr), keep_off_fn(nullptr), near_fn(nullptr),
    coeff_e(0.0), coeff_f(0.0), coeffs_set(false), sides_on(false), side_lo(0.0), side_hi(0.0),
    solved_by_pair(false), rest_speed(0.0), rest_auto(true), max_contacts(10), nbins(50), vmax(0.0),
    lmax(0.0), hmax(0.0), vmax_set(false), lmax_set(false), hmax_set(false), sums{},
    step_contacts(0), step_projected(0), step_max_contacts(0), reduced_sums{}, reduced_step{},
    reduced_at(-1), clock(0.0), time_offset(0.0), restart_time_pending(false), restart_time(0.0),
    restart_step(0), events_every(100), events_fp(nullptr)
{
  BEDLOAD::cite_model(lmp);
  BEDLOAD::require_sphere_grains(lmp, kStyle);
  if (domain->triclinic) error->all(FLERR, "fix bedload/wall requires an orthogonal box");

  parse_args(narg, arg);
  build_bed();
  bed_rules.e = coeff_e;
  bed_rules.f = coeff_f;
  bed_rules.plane = plane;
  bed_rules.max_contacts = max_contacts;

  restart_global = 1;
  create_attribute = 1;
  vector_flag = 1;
  size_vector = 16;
  global_freq = 1;
  extvector = 0;
  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = 2 * NQ;
  extarray = 0;
  nevery = 1;

  allocate_histograms();

  for (int i = 0; i < atom->nlocal; i++) FixBedloadWall::set_arrays(i);

  if (!events_path.empty()) open_events();
}

/* ---------------------------------------------------------------------- */

FixBedloadWall::~FixBedloadWall()
{
  // the events were flushed (and checked) at the end of the last run
  if (events_fp && fclose(events_fp) != 0)
    error->warning(FLERR, "fix bedload/wall: cannot close events file {}: {}", events_path,
                   utils::getsyserror());
}

/* ----------------------------------------------------------------------
   a problem found on rank 0 alone (reading or writing a file) stops every rank with an
   error naming it; nothing when the problem is empty. Collective.
------------------------------------------------------------------------- */

void FixBedloadWall::stop_on_problem(const std::string &problem_on_root)
{
  int length = comm->me == 0 ? static_cast<int>(problem_on_root.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  if (length == 0) return;
  std::string text = problem_on_root;
  text.resize(length);
  MPI_Bcast(&text[0], length, MPI_CHAR, 0, world);
  error->all(FLERR, "{}", text);
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   the bed style (a sub-model of bedload_bed_models.h) and its coefficients: the words
   after the style name
------------------------------------------------------------------------- */

void FixBedloadWall::parse_bed_style(int narg, char **arg, int &iarg)
{
  const BEDLOAD::SubModelInfo *models = BEDLOAD::bed_models();
  const std::string valid = BEDLOAD::model_names(models, BEDLOAD::BED_MODEL_COUNT);
  if (narg < 4) error->all(FLERR, "fix bedload/wall needs a bed style: {}", valid);
  const char *style = arg[iarg];
  bed_model = BEDLOAD::find_model(models, BEDLOAD::BED_MODEL_COUNT, style);
  if (bed_model < 0)
    error->all(FLERR, "fix bedload/wall: unknown bed style '{}' (valid: {})", style, valid);
  const BEDLOAD::SubModelInfo &model = models[bed_model];
  iarg++;
  for (int k = 0; k < model.num_coeffs; k++, iarg++) {
    const BEDLOAD::Coeff &coeff = model.coeffs[k];
    const char *text = iarg < narg ? arg[iarg] : "";
    const std::string name = fmt::format("{} {}", model.name, coeff.name);
    if (coeff.integer) {
      // a keyword where the value should be says what is missing
      if (!BEDLOAD::looks_like_integer(text))
        error->all(FLERR, "fix bedload/wall: bed style {} needs {}, got {}", model.name,
                   model.usage, *text ? fmt::format("'{}'", text) : std::string("nothing"));
      bed_coeffs.number[k] = static_cast<double>(
          BEDLOAD::integer_arg(lmp, kStyle, name, text, static_cast<long long>(coeff.range.lo),
                               static_cast<long long>(coeff.range.hi)));
    } else {
      if (!*text)
        error->all(FLERR, "fix bedload/wall: bed style {} needs {}, got nothing", model.name,
                   model.usage);
      bed_coeffs.number[k] = BEDLOAD::number_arg(lmp, kStyle, name, text, coeff.range);
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixBedloadWall::parse_args(int narg, char **arg)
{
  int iarg = 3;
  parse_bed_style(narg, arg, iarg);
  const char *style = BEDLOAD::bed_models()[bed_model].name;
  const BEDLOAD::BedModelTraits traits = BEDLOAD::bed_model_traits(bed_model);

  auto need = [&](const char *keyword, int count, const char *names) {
    if (iarg + count >= narg)
      error->all(FLERR, "fix bedload/wall: keyword '{}' needs {} value(s): {}", keyword, count,
                 names);
  };
  auto number = [&](int i, const char *name, const BEDLOAD::Range &range) {
    return BEDLOAD::number_arg(lmp, kStyle, name, arg[i], range);
  };
  const BEDLOAD::Range unit = BEDLOAD::between(0.0, 1.0);
  const BEDLOAD::Range histogram_range = BEDLOAD::between(kHistogramRangeMin, kHistogramRangeMax);

  std::set<std::string> seen;
  bool restitution_given = false;
  std::string coeff_file, coeff_name;
  while (iarg < narg) {
    const char *keyword = arg[iarg];
    if (!seen.insert(keyword).second)
      error->all(FLERR, "fix bedload/wall: keyword '{}' is given twice; give it once", keyword);
    if (strcmp(keyword, "plane") == 0) {
      need("plane", 1, "y");
      plane = number(iarg + 1, "plane y_b", BEDLOAD::any_finite());
      iarg += 2;
    } else if (strcmp(keyword, "diameter") == 0) {
      need("diameter", 1, "d_b");
      bed_diameter = number(iarg + 1, "diameter d_b", BEDLOAD::positive());
      iarg += 2;
    } else if (strcmp(keyword, "origin") == 0) {
      need("origin", 1, "x0");
      const double reach = kOriginBoxLengths * domain->xprd;
      origin = number(iarg + 1,
                      "origin x0 (within 10 box lengths of the box, so that the bed grain "
                      "positions keep their precision)",
                      BEDLOAD::between(domain->boxlo[0] - reach, domain->boxhi[0] + reach));
      origin_set = true;
      iarg += 2;
    } else if (strcmp(keyword, "sigma") == 0) {
      need("sigma", 1, "standard deviation of bed grain heights");
      height_sigma = number(iarg + 1, "sigma", BEDLOAD::non_negative());
      sigma_set = true;
      iarg += 2;
    } else if (strcmp(keyword, "restitution") == 0) {
      need("restitution", 2, "e f");
      coeff_e = number(iarg + 1, "restitution e (tangential)", unit);
      coeff_f = number(iarg + 2, "restitution f (normal)", unit);
      restitution_given = true;
      iarg += 3;
    } else if (strcmp(keyword, "contact") == 0) {
      int used = 0;
      const std::string problem =
          BEDLOAD::read_contact_law("contact", arg + iarg + 1, narg - iarg - 1, bed_law, used);
      if (!problem.empty()) error->all(FLERR, "{}: {}", kStyle, problem);
      iarg += 1 + used;
    } else if (strcmp(keyword, "sides") == 0) {
      need("sides", 2, "zlo zhi and a contact law");
      side_lo = number(iarg + 1, "sides zlo", BEDLOAD::any_finite());
      side_hi = number(iarg + 2, "sides zhi", BEDLOAD::any_finite());
      int used = 0;
      const std::string problem =
          BEDLOAD::read_contact_law("sides", arg + iarg + 3, narg - iarg - 3, side_law, used);
      if (!problem.empty()) error->all(FLERR, "{}: {}", kStyle, problem);
      sides_on = true;
      iarg += 3 + used;
    } else if (strcmp(keyword, "coeffs") == 0) {
      need("coeffs", 2, "file name");
      coeff_file = arg[iarg + 1];
      coeff_name = arg[iarg + 2];
      if (coeff_file.empty() || coeff_name.empty())
        error->all(FLERR,
                   "fix bedload/wall: keyword 'coeffs' needs a file and a set name, got "
                   "'{}' '{}'",
                   coeff_file, coeff_name);
      iarg += 3;
    } else if (strcmp(keyword, "rest") == 0) {
      need("rest", 1, "auto or a normal rebound speed");
      if (strcmp(arg[iarg + 1], "auto") == 0) {
        rest_auto = true;
      } else {
        rest_auto = false;
        rest_speed =
            number(iarg + 1, "rest (auto or a normal speed v_rest)", BEDLOAD::non_negative());
      }
      iarg += 2;
    } else if (strcmp(keyword, "maxcontacts") == 0) {
      need("maxcontacts", 1, "contacts per grain and step");
      max_contacts = static_cast<int>(
          BEDLOAD::integer_arg(lmp, kStyle, "maxcontacts", arg[iarg + 1], 1, kMaxContactsLimit));
      iarg += 2;
    } else if (strcmp(keyword, "histogram") == 0) {
      need("histogram", 4, "nbins vmax lmax hmax");
      nbins = static_cast<int>(BEDLOAD::integer_arg(lmp, kStyle, "histogram nbins", arg[iarg + 1],
                                                    1, BEDLOAD::kMaxBins));
      vmax = number(iarg + 2, "histogram vmax", histogram_range);
      lmax = number(iarg + 3, "histogram lmax", histogram_range);
      hmax = number(iarg + 4, "histogram hmax", histogram_range);
      vmax_set = lmax_set = hmax_set = true;
      iarg += 5;
    } else if (strcmp(keyword, "bedfile") == 0) {
      need("bedfile", 1, "file");
      bed_path = arg[iarg + 1];
      if (bed_path.empty()) error->all(FLERR, "fix bedload/wall: keyword 'bedfile' needs a file");
      iarg += 2;
    } else if (strcmp(keyword, "events") == 0) {
      need("events", 2, "file every");
      events_path = arg[iarg + 1];
      if (events_path.empty())
        error->all(FLERR, "fix bedload/wall: keyword 'events' needs a file, got ''");
      events_every = static_cast<int>(
          BEDLOAD::integer_arg(lmp, kStyle, "events every", arg[iarg + 2], 1, INT_MAX));
      iarg += 3;
    } else {
      error->all(FLERR, "fix bedload/wall: unknown keyword '{}' (valid: {})", keyword, kKeywords);
    }
  }

  if (restitution_given && !coeff_file.empty())
    error->all(FLERR,
               "fix bedload/wall: keywords 'restitution' and 'coeffs' both set the restitution "
               "coefficients (restitution {} {}, coeffs {} {}); give one of them",
               coeff_e, coeff_f, coeff_file, coeff_name);
  const bool contact_given = seen.count("contact") > 0;
  if (contact_given && (restitution_given || !coeff_file.empty()))
    error->all(FLERR,
               "fix bedload/wall: keyword 'contact' sets the bed's contact law; give it without "
               "'restitution' or 'coeffs'");
  if (!coeff_file.empty()) read_coeffs(coeff_file, coeff_name);
  if (sides_on) {
    if (domain->dimension != 3)
      error->all(FLERR, "fix bedload/wall: keyword 'sides' (walls z = zlo and z = zhi) needs 3d");
    if (!(side_lo < side_hi))
      error->all(FLERR, "fix bedload/wall: keyword 'sides' needs zlo < zhi, got {} {}", side_lo,
                 side_hi);
    if (!side_law.frictional() || !bed_law.frictional())
      error->all(FLERR,
                 "fix bedload/wall: keyword 'sides' needs the walton law, on the side walls "
                 "('sides zlo zhi walton e_n mu beta0') and on the bed ('contact walton e_n mu "
                 "beta0'): the side walls are contacts of the frictional solve");
  }
  if (contact_given && !bed_law.frictional()) {
    coeff_e = bed_law.restitution.e;
    coeff_f = bed_law.restitution.f;
    restitution_given = true;
  }
  if (!bed_law.frictional()) {
    bed_law.restitution.e = coeff_e;
    bed_law.restitution.f = coeff_f;
  }
  coeffs_set = restitution_given || !coeff_file.empty() || bed_law.frictional();
  if (!coeffs_set)
    error->all(FLERR,
               "fix bedload/wall: give the restitution coefficients: keyword "
               "'restitution e f' or 'coeffs file name' (or a contact law: 'contact walton e_n "
               "mu beta0')");

  if (traits.has_grains) {
    if (bed_diameter <= 0.0)
      error->all(FLERR, "fix bedload/wall: bed style {} needs keyword 'diameter d_b'", style);
    if (domain->dimension != 2)
      error->all(FLERR,
                 "fix bedload/wall: bed style {} is 2d only (a 3d bed needs a layer of bed "
                 "spheres, see the doc); use bed style flat in 3d",
                 style);
  } else {
    for (const char *only : {"origin", "bedfile"})
      if (seen.count(only))
        error->all(FLERR,
                   "fix bedload/wall: keyword '{}' applies to bed styles {} only (the {} bed has "
                   "no bed grains)",
                   only, BEDLOAD::bed_model_names(&BEDLOAD::BedModelTraits::has_grains), style);
  }
  if (sigma_set && !traits.random_heights)
    error->all(FLERR, "fix bedload/wall: keyword 'sigma' applies to bed style {} only",
               BEDLOAD::bed_model_names(&BEDLOAD::BedModelTraits::random_heights));
  if (traits.random_heights && !sigma_set) height_sigma = bed_diameter / 3.0;
  if (traits.random_heights && height_sigma > bed_diameter)
    error->all(FLERR,
               "fix bedload/wall: sigma must be at most the bed grain diameter d_b = {} (bed "
               "grains whose heights differ by several diameters do not make a bed), got {}",
               bed_diameter, height_sigma);
  if (!bed_path.empty() && bed_path == events_path)
    error->all(FLERR, "fix bedload/wall: keywords 'bedfile' and 'events' name the same file {}",
               bed_path);

  if (plane >= domain->boxhi[1])
    error->all(FLERR, "fix bedload/wall: the bed plane y = {} is not below the top of the box ({})",
               plane, domain->boxhi[1]);
  if (plane < domain->boxlo[1])
    error->all(FLERR, "fix bedload/wall: the bed plane y = {} is below the bottom of the box ({})",
               plane, domain->boxlo[1]);
}

/* ----------------------------------------------------------------------
   restitution coefficients by name from a potentials file: lines "name e f"
------------------------------------------------------------------------- */

void FixBedloadWall::read_coeffs(const std::string &file, const std::string &name)
{
  double values[2] = {0.0, 0.0};    // e, f
  std::string problem;
  if (comm->me == 0) problem = find_coeffs(file, name, values);
  stop_on_problem(problem);
  MPI_Bcast(values, 2, MPI_DOUBLE, 0, world);
  coeff_e = values[0];
  coeff_f = values[1];
}

// On rank 0: the values e f of set `name` in coeffs file `file`, or what is wrong. Every line
// holding the set is checked: two values, each a finite number from 0 to 1; one such line.
std::string FixBedloadWall::find_coeffs(const std::string &file, const std::string &name,
                                        double *values)
{
  const std::string path = utils::get_potential_file_path(file);
  if (path.empty())
    return fmt::format("fix bedload/wall: cannot open coeffs file {}: {}", file,
                       utils::getsyserror());
  struct stat info;
  if (stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
    return fmt::format("fix bedload/wall: coeffs file {} is a directory, not a file of lines "
                       "'name e f'",
                       path);
  FILE *fp = utils::open_potential(file, lmp, nullptr);
  if (!fp)
    return fmt::format("fix bedload/wall: cannot open coeffs file {}: {}", file,
                       utils::getsyserror());

  const BEDLOAD::Range unit = BEDLOAD::between(0.0, 1.0);
  const char *const names[2] = {"e (tangential restitution)", "f (normal restitution)"};
  std::string problem, line;
  long number = 0, found_at = 0;
  char chunk[512];
  bool reading = true;
  while (reading && problem.empty()) {
    // one whole line, however long
    line.clear();
    bool complete = false;
    while (!complete && fgets(chunk, sizeof(chunk), fp)) {
      line += chunk;
      complete = !line.empty() && line.back() == '\n';
    }
    if (line.empty()) break;
    reading = complete;
    number++;
    const size_t hash = line.find('#');
    const std::vector<std::string> words =
        utils::split_words(hash == std::string::npos ? line : line.substr(0, hash));
    if (words.empty() || words[0] != name) continue;
    if (found_at)
      problem = fmt::format("fix bedload/wall: coeffs file {} has coefficient set '{}' twice, "
                            "lines {} and {}; keep one",
                            path, name, found_at, number);
    else if (words.size() != 3)
      problem = fmt::format("fix bedload/wall: coeffs file {} line {}: coefficient set '{}' "
                            "needs 2 values 'e f', got {}",
                            path, number, name, words.size() - 1);
    for (int k = 0; k < 2 && problem.empty(); k++)
      if (!BEDLOAD::parse_number(words[k + 1].c_str(), unit, values[k]))
        problem = fmt::format("fix bedload/wall: coeffs file {} line {}: coefficient set '{}': "
                              "{} must be {}, got '{}'",
                              path, number, name, names[k], unit.text(), words[k + 1]);
    found_at = number;
  }
  if (problem.empty() && ferror(fp))
    problem =
        fmt::format("fix bedload/wall: cannot read coeffs file {}: {}", path, utils::getsyserror());
  fclose(fp);
  if (problem.empty() && !found_at)
    problem = fmt::format("fix bedload/wall: no coefficient set '{}' in coeffs file {} (lines "
                          "'name e f')",
                          name, path);
  return problem;
}

/* ----------------------------------------------------------------------
   histogram counts: nbins (bounded by kMaxBins) per quantity; running out of memory on
   any rank is an error on all
------------------------------------------------------------------------- */

void FixBedloadWall::allocate_histograms()
{
  const size_t size = static_cast<size_t>(NQ) * nbins;
  if (!BEDLOAD::allocated_everywhere(world, [&] {
        histogram.assign(size, 0.0);
        reduced_histogram.assign(size, 0.0);
      }))
    error->all(FLERR,
               "fix bedload/wall: out of memory for the histograms of keyword 'histogram' with "
               "nbins {} ({:.0f} MB per rank); use fewer bins",
               nbins, 2.0 * size * sizeof(double) / 1e6);
}

/* ----------------------------------------------------------------------
   the event file, opened on rank 0 with its header written through at once (a file
   that cannot be written is an error at the fix command, not at the end of a run)
------------------------------------------------------------------------- */

void FixBedloadWall::open_events()
{
  std::string problem;
  if (comm->me == 0) {
    events_fp = fopen(events_path.c_str(), "w");
    if (!events_fp) {
      problem = fmt::format("fix bedload/wall: cannot open events file {}: {}", events_path,
                            utils::getsyserror());
    } else if (fputs("# fix bedload/wall events. Contact rows:\n"
                     "# c step time id x y alpha u_in v_in u_out v_out angle_in angle_out\n"
                     "# Hop rows (one bed contact, or lift-off, to the next):\n"
                     "# h step time id x_start length height duration\n",
                     events_fp) < 0 ||
               fflush(events_fp) != 0) {
      problem = fmt::format("fix bedload/wall: cannot write events file {}: {}", events_path,
                            utils::getsyserror());
      fclose(events_fp);
      events_fp = nullptr;
    }
  }
  stop_on_problem(problem);
}

/* ----------------------------------------------------------------------
   bed geometry: identical on every rank (the random heights come from the seed)
------------------------------------------------------------------------- */

void FixBedloadWall::build_bed()
{
  switch (bed_model) {
#define BEDLOAD_BED_GEOMETRY(Model) \
  case BEDLOAD::BED_##Model:        \
    build_bed_as<BEDLOAD::Model>(); \
    select_loops<BEDLOAD::Model>(); \
    break;
#include "bedload_submodel_list.h"
#undef BEDLOAD_BED_GEOMETRY
  }
}

// the loops compiled for the geometry of bed style Model
template <class Model> void FixBedloadWall::select_loops()
{
  resolve_fn = &FixBedloadWall::resolve_contacts<Model>;
  hold_and_save_fn = &FixBedloadWall::hold_resting_and_save<Model>;
  keep_off_fn = &FixBedloadWall::keep_off<Model>;
  near_fn = &FixBedloadWall::near_bed<Model>;
}

template <class Model> void FixBedloadWall::build_bed_as()
{
  BEDLOAD::BedSpec spec;
  spec.plane = plane;
  spec.diameter = bed_diameter;
  spec.sigma = height_sigma;
  spec.coeffs = bed_coeffs;
  typename Model::Geometry &geometry = geometries.of(static_cast<const Model *>(nullptr));
  if (!Model::has_grains()) {
    geometry = Model::make(spec, std::vector<double>());
    return;
  }
  if (!domain->xperiodic)
    error->all(FLERR, "fix bedload/wall: bed style {} needs a periodic x boundary",
               BEDLOAD::bed_model_names(&BEDLOAD::BedModelTraits::has_grains, "/", "/"));
  const double length = domain->xprd;
  const double count = length / bed_diameter;
  if (!(count <= static_cast<double>(kMaxBedGrains)))
    error->all(FLERR,
               "fix bedload/wall: the bed would have L/d_b = {} grains (periodic length L = {}, "
               "diameter d_b = {}); at most {}: give a larger diameter d_b",
               count, length, bed_diameter, kMaxBedGrains);
  const long n = std::lround(count);
  if (n < 1 || std::fabs(count - n) > 1e-9 * count)
    error->all(FLERR,
               "fix bedload/wall: the periodic length along x ({}) must be a whole number of bed "
               "grain diameters d_b ({}): L/d_b = {}",
               length, bed_diameter, count);
  if (!origin_set) origin = domain->boxlo[0] + 0.5 * bed_diameter;
  spec.origin = origin;
  spec.length = length;
  spec.count = n;
  std::vector<double> heights;
  if (!BEDLOAD::allocated_everywhere(world, [&] {
        heights = Model::heights(spec);
        geometry = Model::make(spec, heights);
      }))
    error->all(FLERR,
               "fix bedload/wall: out of memory for the {} bed grains (L/d_b); give a "
               "larger diameter d_b",
               n);

  // every rank must hold the same bed: compare the heights' sum and sum of squares
  double local[2] = {0.0, 0.0};
  double highest = 0.0;
  for (double h : heights) {
    local[0] += h;
    local[1] += h * h;
    highest = std::max(highest, h);
  }
  double low[2], high[2];
  MPI_Allreduce(local, low, 2, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(local, high, 2, MPI_DOUBLE, MPI_MAX, world);
  if (low[0] != high[0] || low[1] != high[1])
    error->all(FLERR, "fix bedload/wall: the random bed differs between MPI ranks");

  const double top = plane + highest + 0.5 * bed_diameter;
  if (top >= domain->boxhi[1])
    error->all(FLERR,
               "fix bedload/wall: the top of the bed (y = {}: plane {}, highest bed grain centre "
               "{} above it, radius {}) is not below the top of the box ({})",
               top, plane, highest, 0.5 * bed_diameter, domain->boxhi[1]);

  if (!bed_path.empty()) write_bedfile(geometry);
}

// the bed grain centres, written on rank 0 in blocks, every write checked
template <class Geometry> void FixBedloadWall::write_bedfile(const Geometry &bed)
{
  const long n = bed.count();
  std::string problem;
  if (comm->me == 0) {
    FILE *fp = fopen(bed_path.c_str(), "w");
    if (!fp) {
      problem = fmt::format("fix bedload/wall: cannot open bedfile {}: {}", bed_path,
                            utils::getsyserror());
    } else {
      std::string text = fmt::format(
          "# fix bedload/wall bed grains: index x y (centre), diameter {:.17g}\n", bed_diameter);
      bool written = true;
      for (long k = 0; k < n && written; k++) {
        const Vec3 c = bed.centre(k);
        text += fmt::format("{} {:.17g} {:.17g}\n", k, c[0], c[1]);
        if (text.size() >= 65536 || k == n - 1) {
          written = fwrite(text.data(), 1, text.size(), fp) == text.size();
          text.clear();
        }
      }
      written = written && fflush(fp) == 0;
      if (!written)
        problem = fmt::format("fix bedload/wall: cannot write bedfile {}: {}", bed_path,
                              utils::getsyserror());
      if (fclose(fp) != 0 && problem.empty())
        problem = fmt::format("fix bedload/wall: cannot close bedfile {}: {}", bed_path,
                              utils::getsyserror());
    }
  }
  stop_on_problem(problem);
}

/* ---------------------------------------------------------------------- */

int FixBedloadWall::setmask()
{
  int mask = 0;
  mask |= POST_INTEGRATE;
  mask |= END_OF_STEP;
  mask |= POST_RUN;
  return mask;
}

/* ----------------------------------------------------------------------
   rest auto and the default histogram ranges come from fix bedload/drag's weight
------------------------------------------------------------------------- */

void FixBedloadWall::init()
{
  // the fluid's inertia (bedload_interfaces.h): the first fix that offers one with the
  // submerged weight on
  fluid = BEDLOAD::FluidInertia();
  for (int i = 0; i < modify->nfix; i++) {
    int dim = 0;
    const auto *offered = static_cast<const BEDLOAD::FluidInertia *>(
        modify->fix[i]->extract(BEDLOAD::kFluidInterface, dim));
    if (offered && offered->gravity > 0.0) {
      fluid = *offered;
      break;
    }
  }
  // the walton law: the pair's frictional solve takes the bed's contacts (Moreau-Jean)
  int dim = 0;
  solved_by_pair = force->pair && force->pair->extract(BEDLOAD::kContactSolveInterface, dim);
  if (bed_law.frictional() && !solved_by_pair)
    error->all(FLERR,
               "fix bedload/wall: 'contact walton' needs pair bedload/restitution with the walton "
               "law (pair_coeff I J walton e_n mu beta0), whose contact solve takes the bed's "
               "contacts");
  if (solved_by_pair && !bed_law.frictional())
    error->all(FLERR,
               "fix bedload/wall: pair bedload/restitution uses the walton law (friction and "
               "rotation): give the bed a walton law too, keyword 'contact walton e_n mu beta0' "
               "(instead of 'restitution' or 'coeffs')");
  if (bed_law.frictional()) {
    BEDLOAD::cite_once(lmp, BEDLOAD::ContactWalton::citation());
    return;    // the pair's rest rule; no histograms of rebounds
  }
  const double gravity = fluid.gravity;
  if (rest_auto && gravity <= 0.0)
    error->all(FLERR,
               "fix bedload/wall: 'rest auto' needs a fix bedload/drag with weight on; "
               "otherwise give 'rest <normal speed>'");

  double dmax_local = 0.0, dmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) dmax_local = std::max(dmax_local, 2.0 * atom->radius[i]);
  MPI_Allreduce(&dmax_local, &dmax, 1, MPI_DOUBLE, MPI_MAX, world);
  const double scale = bed_diameter > 0.0 ? bed_diameter : (dmax > 0.0 ? dmax : 1.0);
  if (!lmax_set) lmax = 50.0 * scale;
  if (!hmax_set) hmax = 10.0 * scale;
  if (!vmax_set) vmax = gravity > 0.0 ? 20.0 * std::sqrt(gravity * scale) : 0.0;
}

/* ---------------------------------------------------------------------- */

void FixBedloadWall::setup(int /*vflag*/)
{
  save_start_of_step();
  reduced_at = -1;
  if (restart_time_pending) {
    // the first run after read_restart: continue the event times of the run that wrote the
    // file, unless the timestep was reset in between (the times then follow LAMMPS's)
    restart_time_pending = false;
    const double now = update->atime + (update->ntimestep - update->atimestep) * update->dt;
    time_offset = update->ntimestep == restart_step ? restart_time - now : 0.0;
  }
}

void FixBedloadWall::save_start_of_step()
{
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) save_start(i);
}

// grain i's position and velocity, as the start of the next step
void FixBedloadWall::save_start(int i)
{
  for (int k = 0; k < 3; k++) {
    peratom[i][COL_X0 + k] = atom->x[i][k];
    peratom[i][COL_V0 + k] = atom->v[i][k];
  }
}

/* ---------------------------------------------------------------------- */

void FixBedloadWall::post_integrate()
{
  step_contacts = step_projected = step_max_contacts = 0;
  if (solved_by_pair) return;    // the bed is a geometry for the pair's solve
  (this->*resolve_fn)();
}

/* ----------------------------------------------------------------------
   the step at the bed of every grain of the group (bedload_wall_step.h), with the
   kernel's calls out going to this fix's statistics and events
------------------------------------------------------------------------- */

struct FixBedloadWall::GrainEvents {
  FixBedloadWall *wall;
  int i;
  double rest_speed() const { return wall->rest_threshold(i); }
  double unwrapped(double x) const { return wall->unwrapped_x(i, x); }
  void contact(double time, const Vec3 &at, const Vec3 &normal, const Vec3 &v_in, const Vec3 &v_out)
  {
    wall->record_contact(i, time, at, normal, v_in, v_out);
  }
  void hop(double time, double x_start, double length, double height, double duration)
  {
    wall->record_hop(i, time, x_start, length, height, duration);
  }
};

template <class Model> void FixBedloadWall::resolve_contacts()
{
  const typename Model::Geometry &bed = geometries.of(static_cast<const Model *>(nullptr));
  double **x = atom->x;
  double **v = atom->v;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const double dt = update->dt;
  const double t_start = clock;    // time since the fix was defined, at the start of the step

  BEDLOAD::BedGrain grain;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double *s_i = peratom[i];
    // most grains fly clear of the bed: decided from two heights, before the rest
    if (BEDLOAD::clear_step(bed, bed_rules, static_cast<int>(s_i[COL_STATE]), s_i[COL_X0 + 1],
                            x[i][1], radius[i], s_i[COL_HOP_MAX]))
      continue;
    grain.radius = radius[i];
    grain.x0 = Vec3(s_i[COL_X0], s_i[COL_X0 + 1], s_i[COL_X0 + 2]);
    grain.v0 = Vec3(s_i[COL_V0], s_i[COL_V0 + 1], s_i[COL_V0 + 2]);
    grain.x1 = Vec3(x[i][0], x[i][1], x[i][2]);
    grain.vh = Vec3(v[i][0], v[i][1], v[i][2]);
    grain.state = static_cast<int>(s_i[COL_STATE]);
    grain.hop_x = s_i[COL_HOP_X];
    grain.hop_time = s_i[COL_HOP_TIME];
    grain.hop_max = s_i[COL_HOP_MAX];
    GrainEvents events = {this, i};
    BEDLOAD::bed_step(bed, bed_rules, t_start, dt, grain, events);
    s_i[COL_STATE] = grain.state;
    s_i[COL_HOP_X] = grain.hop_x;
    s_i[COL_HOP_TIME] = grain.hop_time;
    s_i[COL_HOP_MAX] = grain.hop_max;
    if (!grain.moved) continue;
    for (int k = 0; k < 3; k++) {
      x[i][k] = grain.x1[k];
      v[i][k] = grain.vh[k];
    }
    if (grain.projected) step_projected++;
    step_contacts += grain.contacts;
    step_max_contacts = std::max(step_max_contacts, grain.contacts);
  }
}

/* ----------------------------------------------------------------------
   normal rebound speed below which a grain stays on the bed. auto: the speed
   that would lift the grain by 1% of its diameter against its submerged weight,
   sqrt(2 g' 0.01 d), g' = g (m - rho V) / (m + C_M rho V)
------------------------------------------------------------------------- */

double FixBedloadWall::rest_threshold(int i) const
{
  if (!rest_auto) return rest_speed;
  const double d = 2.0 * atom->radius[i];
  const double g_eff = BEDLOAD::submerged_gravity(atom->rmass[i], d, fluid);
  return BEDLOAD::hop_rest_speed(g_eff, d);
}

/* ---------------------------------------------------------------------- */

void FixBedloadWall::record_contact(int i, double time, const Vec3 &at, const Vec3 &normal,
                                    const Vec3 &v_in, const Vec3 &v_out)
{
  const double alpha = std::atan2(-normal[0], normal[1]) * kRadToDeg;    // rebound plane
  const double angle_in = std::atan2(-v_in[1], v_in[0]) * kRadToDeg;
  const double angle_out = std::atan2(v_out[1], v_out[0]) * kRadToDeg;
  peratom[i][COL_CONTACTS] += 1.0;

  sums[S_CONTACTS] += 1.0;
  sums[S_UIN] += v_in[0];
  sums[S_VIN] += v_in[1];
  sums[S_UOUT] += v_out[0];
  sums[S_VOUT] += v_out[1];
  sums[S_ANGLE_IN] += angle_in;
  sums[S_ANGLE_OUT] += angle_out;
  if (vmax > 0.0) {
    add_sample(Q_UIN, v_in[0]);
    add_sample(Q_VIN, v_in[1]);
    add_sample(Q_UOUT, v_out[0]);
    add_sample(Q_VOUT, v_out[1]);
  }
  add_sample(Q_ANGLE_IN, angle_in);
  add_sample(Q_ANGLE_OUT, angle_out);

  if (events_path.empty()) return;
  const double row[kEventFields] = {0.0,
                                    static_cast<double>(update->ntimestep),
                                    lammps_time(time),
                                    static_cast<double>(atom->tag[i]),
                                    unwrapped_x(i, at[0]),
                                    at[1],
                                    alpha,
                                    v_in[0],
                                    v_in[1],
                                    v_out[0],
                                    v_out[1],
                                    angle_in,
                                    angle_out};
  buffer_event(row);
}

// a hop of grain i ended by a bed contact at time (on the fix's clock)
void FixBedloadWall::record_hop(int i, double time, double x_start, double length, double height,
                                double duration)
{
  sums[S_HOPS] += 1.0;
  sums[S_LENGTH] += length;
  sums[S_HEIGHT] += height;
  sums[S_DURATION] += duration;
  add_sample(Q_HOP_LENGTH, length);
  add_sample(Q_HOP_HEIGHT, height);

  if (events_path.empty()) return;
  const double row[kEventFields] = {1.0,
                                    static_cast<double>(update->ntimestep),
                                    lammps_time(time),
                                    static_cast<double>(atom->tag[i]),
                                    x_start,
                                    length,
                                    height,
                                    duration,
                                    0.0,
                                    0.0,
                                    0.0,
                                    0.0,
                                    0.0};
  buffer_event(row);
}

// an event row kept until the next write (out of memory: an error, not a crash)
void FixBedloadWall::buffer_event(const double *row)
{
  try {
    event_buffer.insert(event_buffer.end(), row, row + kEventFields);
  } catch (std::bad_alloc &) {
    error->one(FLERR,
               "fix bedload/wall: out of memory for {} buffered event rows of events file {}; "
               "write them more often (keyword 'events', every {})",
               event_buffer.size() / kEventFields, events_path, events_every);
  }
}

void FixBedloadWall::add_sample(int quantity, double value)
{
  const BEDLOAD::UniformBins bins = quantity_bins(quantity);
  if (!bins.add(&histogram[static_cast<size_t>(quantity) * nbins], value)) sums[S_OUTSIDE] += 1.0;
}

// LAMMPS's simulation time of a moment given on the fix's clock within the current step
double FixBedloadWall::lammps_time(double time_on_clock) const
{
  const double step_start =
      (update->atime + time_offset) + (update->ntimestep - 1 - update->atimestep) * update->dt;
  return step_start + (time_on_clock - clock);
}

// the event time of now (the end of the current step, or between runs)
double FixBedloadWall::event_time_now() const
{
  return (update->atime + time_offset) + (update->ntimestep - update->atimestep) * update->dt;
}

double FixBedloadWall::unwrapped_x(int i, double x) const
{
  const imageint image = atom->image[i];
  const int xbox = (image & IMGMASK) - IMGMAX;
  return x + xbox * domain->xprd;
}

/* ----------------------------------------------------------------------
   end of step: a resting grain keeps no velocity into the bed; the state of the
   start of the next step is saved; events are written every events_every steps
------------------------------------------------------------------------- */

void FixBedloadWall::end_of_step()
{
  if (!solved_by_pair) (this->*hold_and_save_fn)();
  clock += update->dt;
  if (!events_path.empty() && update->ntimestep % events_every == 0) flush_events();
}

// a resting grain keeps no velocity into the bed; then every grain's position and
// velocity are saved as the start of the next step (save_start_of_step, in the same pass)
template <class Model> void FixBedloadWall::hold_resting_and_save()
{
  const typename Model::Geometry &bed = geometries.of(static_cast<const Model *>(nullptr));
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (peratom[i][COL_STATE] == BEDLOAD::GRAIN_RESTING) {
      const BEDLOAD::BedTouch touch = bed.settle(Vec3(x[i][0], x[i][1], x[i][2]), atom->radius[i]);
      const Vec3 held = BEDLOAD::without_inward_velocity(Vec3(v[i][0], v[i][1], v[i][2]), touch);
      for (int k = 0; k < 3; k++) v[i][k] = held[k];
    }
    save_start(i);
  }
}

bool FixBedloadWall::keep_off_bed(int i)
{
  if (!(atom->mask[i] & groupbit)) return false;
  return (this->*keep_off_fn)(i, true);
}

bool FixBedloadWall::hold_on_bed(int i)
{
  // only a resting grain: the others' velocity into the bed is an impact, for the next step
  if (!(atom->mask[i] & groupbit) || peratom[i][COL_STATE] != BEDLOAD::GRAIN_RESTING) return false;
  return (this->*keep_off_fn)(i, false);
}

int FixBedloadWall::bed_near(int i, double margin, BEDLOAD::BedNear *out, int max)
{
  if (!(atom->mask[i] & groupbit)) return 0;
  const int found = (this->*near_fn)(i, margin, out, max);
  if (!sides_on) return found;
  return found + near_sides(i, margin, out + found, max - found);
}

// the side walls within `margin` of grain i: planes of infinite mass, normals into the channel
int FixBedloadWall::near_sides(int i, double margin, BEDLOAD::BedNear *out, int max) const
{
  const double z = atom->x[i][2], r = atom->radius[i];
  // each wall: its gap to the grain, its normal along z, its key
  const struct {
    double gap, normal_z;
    long key;
  } walls[2] = {{z - side_lo - r, 1.0, kSideLoKey}, {side_hi - z - r, -1.0, kSideHiKey}};
  int found = 0;
  for (const auto &wall : walls) {
    if (wall.gap >= margin || found >= max) continue;
    out[found].normal = Vec3(0.0, 0.0, wall.normal_z);
    out[found].gap = wall.gap;
    out[found].key = wall.key;
    out[found++].surface = 1;
  }
  return found;
}

template <class Model>
int FixBedloadWall::near_bed(int i, double margin, BEDLOAD::BedNear *out, int max)
{
  const typename Model::Geometry &bed = geometries.of(static_cast<const Model *>(nullptr));
  const double *x = atom->x[i];
  return bed.near(Vec3(x[0], x[1], x[2]), atom->radius[i], margin, out, max);
}

// a grain touching the bed keeps no velocity into it and, with move, is put on its surface
template <class Model> bool FixBedloadWall::keep_off(int i, bool move)
{
  const typename Model::Geometry &bed = geometries.of(static_cast<const Model *>(nullptr));
  double **x = atom->x;
  double **v = atom->v;
  if (x[i][1] > bed.clear_height(atom->radius[i])) return false;    // touches no bed grain
  const Vec3 position(x[i][0], x[i][1], x[i][2]);
  const BEDLOAD::BedTouch touch = bed.settle(position, atom->radius[i]);
  if (touch.count == 0) return false;
  const Vec3 velocity(v[i][0], v[i][1], v[i][2]);
  const Vec3 held = BEDLOAD::without_inward_velocity(velocity, touch);
  const bool moved = move && touch.position != position;
  if (!moved && held == velocity) return false;
  for (int k = 0; k < 3; k++) {
    if (move) x[i][k] = touch.position[k];
    v[i][k] = held[k];
  }
  return true;
}

void FixBedloadWall::post_run()
{
  if (!events_path.empty()) flush_events();
}

/* ----------------------------------------------------------------------
   gather the event rows of all ranks on rank 0, sort them (so the file does not
   depend on the number of ranks) and write them
------------------------------------------------------------------------- */

void FixBedloadWall::flush_events()
{
  const std::vector<double> all =
      BEDLOAD::gather_sorted_rows(world, event_buffer, kEventFields, {1, 2, 3, 0});
  std::string problem;
  if (events_fp) problem = write_events(all);
  stop_on_problem(problem);
}

// on rank 0: the gathered rows written and flushed; what went wrong, or nothing
std::string FixBedloadWall::write_events(const std::vector<double> &all)
{
  BEDLOAD::TextRows text;
  for (size_t r = 0; r < all.size() / kEventFields; r++) {
    const double *row = &all[r * kEventFields];
    const bool contact = row[0] == 0.0;
    text.field(contact ? "c" : "h")
        .field(static_cast<long long>(row[1]))
        .field(row[2], 15)
        .field(static_cast<long long>(row[3]));
    if (contact) {
      // x y alpha u_in v_in u_out v_out angle_in angle_out
      text.field(row[4], 15).field(row[5], 15).field(row[6], 10);
      for (int k = 7; k <= 10; k++) text.field(row[k], 15);
      text.field(row[11], 10).field(row[12], 10);
    } else {
      for (int k = 4; k <= 7; k++) text.field(row[k], 15);
    }
    text.end_row();
  }
  const std::string &block = text.str();
  if ((block.empty() || fwrite(block.data(), 1, block.size(), events_fp) == block.size()) &&
      fflush(events_fp) == 0)
    return std::string();
  std::string problem =
      fmt::format("fix bedload/wall: cannot write events file {}: {} (events of steps up to {} "
                  "are lost)",
                  events_path, utils::getsyserror(), update->ntimestep);
  fclose(events_fp);    // nothing more is written to it
  events_fp = nullptr;
  return problem;
}

/* ---------------------------------------------------------------------- */

void FixBedloadWall::reduce()
{
  if (reduced_at == update->ntimestep) return;
  MPI_Allreduce(sums, reduced_sums, NSUM, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(histogram.data(), reduced_histogram.data(), static_cast<int>(histogram.size()),
                MPI_DOUBLE, MPI_SUM, world);
  double resting = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && peratom[i][COL_STATE] == BEDLOAD::GRAIN_RESTING)
      resting += 1.0;
  const double local_step[3] = {resting, static_cast<double>(step_contacts),
                                static_cast<double>(step_projected)};
  MPI_Allreduce(local_step, reduced_step, 3, MPI_DOUBLE, MPI_SUM, world);
  double local_max = step_max_contacts;
  MPI_Allreduce(&local_max, &reduced_step[3], 1, MPI_DOUBLE, MPI_MAX, world);
  reduced_at = update->ntimestep;
}

double FixBedloadWall::compute_vector(int n)
{
  reduce();
  const double *s = reduced_sums;
  auto mean = [](double sum, double count) {
    return count > 0.0 ? sum / count : 0.0;
  };
  switch (n) {
    case 0:
      return s[S_CONTACTS];
    case 1:
      return s[S_HOPS];
    case 2:
      return mean(s[S_UIN], s[S_CONTACTS]);
    case 3:
      return mean(s[S_VIN], s[S_CONTACTS]);
    case 4:
      return mean(s[S_UOUT], s[S_CONTACTS]);
    case 5:
      return mean(s[S_VOUT], s[S_CONTACTS]);
    case 6:
      return mean(s[S_ANGLE_IN], s[S_CONTACTS]);
    case 7:
      return mean(s[S_ANGLE_OUT], s[S_CONTACTS]);
    case 8:
      return mean(s[S_LENGTH], s[S_HOPS]);
    case 9:
      return mean(s[S_HEIGHT], s[S_HOPS]);
    case 10:
      return mean(s[S_DURATION], s[S_HOPS]);
    case 11:
      return reduced_step[0];
    case 12:
      return reduced_step[1];
    case 13:
      return reduced_step[2];
    case 14:
      return s[S_OUTSIDE];
    default:
      return reduced_step[3];
  }
}

/* ----------------------------------------------------------------------
   global array: column 2q+1 bin centre, 2q+2 probability density of quantity q
------------------------------------------------------------------------- */

double FixBedloadWall::compute_array(int row, int column)
{
  reduce();
  const int q = column / 2;
  if (q <= Q_VOUT && vmax <= 0.0)
    error->all(FLERR,
               "fix bedload/wall: velocity histograms need a range: keyword "
               "'histogram' (no fix bedload/drag weight to scale them from)");
  const BEDLOAD::UniformBins bins = quantity_bins(q);
  if (column % 2 == 0) return bins.centre(row);
  return bins.density(&reduced_histogram[static_cast<size_t>(q) * nbins], row);
}

// the bins of quantity q: velocities [-vmax, vmax), angles [-180, 180) deg, hop lengths
// [0, lmax) and heights [0, hmax)
BEDLOAD::UniformBins FixBedloadWall::quantity_bins(int q) const
{
  BEDLOAD::UniformBins bins;
  bins.nbins = nbins;
  if (q <= Q_VOUT) {
    bins.low = -vmax;
    bins.high = vmax;
  } else if (q <= Q_ANGLE_OUT) {
    bins.low = -180.0;
    bins.high = 180.0;
  } else {
    bins.low = 0.0;
    bins.high = (q == Q_HOP_LENGTH) ? lmax : hmax;
  }
  return bins;
}

/* ----------------------------------------------------------------------
   global restart: the totals (sums and histograms) of all ranks, kept on rank 0
------------------------------------------------------------------------- */

void FixBedloadWall::write_restart(FILE *fp)
{
  // layout (version 2): -2, nbins, sums, histogram counts, clock, event time, step
  const size_t head = 2, counts = NSUM + histogram.size();
  std::vector<double> list, local;
  if (!BEDLOAD::allocated_everywhere(world, [&] {
        list.assign(head + counts + 3, 0.0);
        local.assign(counts, 0.0);
      }))
    error->all(FLERR, "fix bedload/wall: out of memory for the restart state ({} histogram bins)",
               nbins);
  std::copy(sums, sums + NSUM, local.begin());
  std::copy(histogram.begin(), histogram.end(), local.begin() + NSUM);
  MPI_Reduce(local.data(), list.data() + head, static_cast<int>(counts), MPI_DOUBLE, MPI_SUM, 0,
             world);
  list[0] = -kRestartVersion;
  list[1] = nbins;
  list[head + counts] = clock;
  list[head + counts + 1] = event_time_now();
  list[head + counts + 2] = static_cast<double>(update->ntimestep);
  std::string problem;
  if (comm->me == 0) {
    const int size = static_cast<int>(list.size() * sizeof(double));
    if (fwrite(&size, sizeof(int), 1, fp) != 1 ||
        fwrite(list.data(), sizeof(double), list.size(), fp) != list.size())
      problem = fmt::format("fix bedload/wall: cannot write its state to the restart file: {}",
                            utils::getsyserror());
  }
  stop_on_problem(problem);
}

// Reads layout 2 and layout 1 (no version field: nbins first, no event time; the event
// times of the restarted run then start from LAMMPS's time, 0 on 29Sep2021).
void FixBedloadWall::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  size_t head = 1;
  bool has_time = false;
  if (list[0] < 0.0) {
    const double version = -list[0];
    if (version != kRestartVersion)
      error->all(FLERR,
                 "fix bedload/wall: the restart file holds this fix's state in layout version "
                 "{}; this build reads versions 1 and {}",
                 version, kRestartVersion);
    head = 2;
    has_time = true;
  }
  const double file_bins = list[head - 1];
  if (file_bins != nbins)
    error->all(FLERR,
               "fix bedload/wall: restart file has {} histogram bins, the command {}: give "
               "'histogram {} ...' as in the run that wrote it",
               file_bins, nbins, file_bins);
  const double *tail = list + head + NSUM + histogram.size();
  clock = tail[0];
  if (has_time) {
    restart_time = tail[1];
    restart_step = static_cast<bigint>(tail[2]);
    restart_time_pending = true;
  }
  if (comm->me != 0) return;    // the totals live on rank 0; the others start from zero
  std::copy(list + head, list + head + NSUM, sums);
  std::copy(list + head + NSUM, list + head + NSUM + histogram.size(), histogram.begin());
}

/* ----------------------------------------------------------------------
   per-atom state: migrates with the grain and survives restart
------------------------------------------------------------------------- */

void FixBedloadWall::set_arrays(int i)
{
  for (int k = 0; k < NCOL; k++) peratom[i][k] = 0.0;
  peratom[i][COL_STATE] = BEDLOAD::GRAIN_AIRBORNE;
  for (int k = 0; k < 3; k++) {
    peratom[i][COL_X0 + k] = atom->x[i][k];
    peratom[i][COL_V0 + k] = atom->v[i][k];
  }
}

double FixBedloadWall::memory_usage()
{
  return peratom_memory() + static_cast<double>(histogram.size()) * 2 * sizeof(double) +
      static_cast<double>(event_buffer.capacity()) * sizeof(double);
}

/* ----------------------------------------------------------------------
   the bed as a constraint for other styles (bedload_interfaces.h)
------------------------------------------------------------------------- */

void *FixBedloadWall::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, BEDLOAD::kBedInterface) == 0) return static_cast<BEDLOAD::BedConstraint *>(this);
  return nullptr;
}

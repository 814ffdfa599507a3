/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/collisions: grain-grain collision statistics.
------------------------------------------------------------------------- */

#include "fix_bedload_collisions.h"

#include "atom.h"
#include "bedload_args.h"
#include "bedload_common.h"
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
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using BEDLOAD::Vec3;

namespace {
constexpr int kEventFields = 19;    // step time id_a id_b, contact x y z, v_a v_b before, after
constexpr char kStyle[] = "fix bedload/collisions";
// first value of the global restart state since the time was stored in it (before: nbins)
constexpr double kRestartFormat = -2.0;
}    // namespace

/* ---------------------------------------------------------------------- */

FixBedloadCollisions::FixBedloadCollisions(LAMMPS *lmp, int narg, char **arg) :
    FixBedloadPerAtom(lmp, narg, arg, 1), nbins(50), range_set(false), recorded(0.0),
    reduced_recorded(0.0), reduced_at(-1), events_every(100), events_fp(nullptr), time_offset(0.0),
    restart_time(0.0), restart_step(-1)
{
  BEDLOAD::require_sphere_grains(lmp, kStyle);
  double ylo = 0.0, yhi = 0.0;    // the histogram's range of heights
  bool events_given = false;
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "histogram") == 0) {
      if (range_set) error->all(FLERR, "{}: keyword 'histogram' is given twice", kStyle);
      if (iarg + 3 >= narg)
        error->all(FLERR, "{}: keyword 'histogram' needs nbins ylo yhi, got {} value(s)", kStyle,
                   narg - iarg - 1);
      nbins = static_cast<int>(BEDLOAD::integer_arg(lmp, kStyle, "keyword 'histogram' nbins",
                                                    arg[iarg + 1], 1, BEDLOAD::kMaxBins));
      ylo = BEDLOAD::number_arg(lmp, kStyle, "keyword 'histogram' ylo", arg[iarg + 2],
                                BEDLOAD::any_finite());
      yhi = BEDLOAD::number_arg(lmp, kStyle, "keyword 'histogram' yhi", arg[iarg + 3],
                                BEDLOAD::any_finite());
      if (!(yhi > ylo))
        error->all(FLERR, "{}: keyword 'histogram' needs yhi > ylo, got ylo {} yhi {}", kStyle,
                   arg[iarg + 2], arg[iarg + 3]);
      // the bin width is (yhi - ylo) / nbins: finite, and wide enough to tell bins apart
      const double width = (yhi - ylo) / nbins;
      if (!std::isfinite(yhi - ylo) || !(ylo + width > ylo) || !(yhi - width < yhi))
        error->all(FLERR,
                   "{}: keyword 'histogram' range {} to {} in {} bins has no usable bin width "
                   "(too wide or too narrow for double precision)",
                   kStyle, arg[iarg + 2], arg[iarg + 3], nbins);
      range_set = true;
      iarg += 4;
    } else if (strcmp(arg[iarg], "events") == 0) {
      if (events_given) error->all(FLERR, "{}: keyword 'events' is given twice", kStyle);
      if (iarg + 2 >= narg)
        error->all(FLERR, "{}: keyword 'events' needs file every, got {} value(s)", kStyle,
                   narg - iarg - 1);
      events_path = arg[iarg + 1];
      events_every = static_cast<int>(BEDLOAD::integer_arg(lmp, kStyle, "keyword 'events' every",
                                                           arg[iarg + 2], 1, MAXSMALLINT));
      events_given = true;
      iarg += 3;
    } else {
      error->all(FLERR, "{}: unknown keyword '{}' (valid: histogram, events)", kStyle, arg[iarg]);
    }
  }
  if (!range_set) {
    ylo = domain->boxlo[1];
    yhi = domain->boxhi[1];
  }

  restart_global = 1;
  create_attribute = 1;
  scalar_flag = 1;
  extscalar = 0;
  global_freq = 1;
  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = 2;
  extarray = 0;
  nevery = 1;

  bins.low = ylo;
  bins.high = yhi;
  bins.nbins = nbins;
  if (!BEDLOAD::allocated_everywhere(world, [&] {
        histogram.assign(nbins, 0.0);
        reduced_histogram.assign(nbins, 0.0);
      }))
    error->all(FLERR,
               "{}: out of memory for the histogram of keyword 'histogram' with nbins {} ({:.0f} "
               "MB per rank); use fewer bins",
               kStyle, nbins, 2.0 * nbins * sizeof(double) / 1e6);
  for (int i = 0; i < atom->nlocal; i++) peratom[i][0] = 0.0;

  if (!events_path.empty()) {
    // rank 0 writes the file; every rank learns whether it could (a collective error)
    int failed = 0;
    const char *doing = "open";
    if (comm->me == 0) {
      errno = 0;
      events_fp = fopen(events_path.c_str(), "w");
      if (!events_fp) {
        failed = errno ? errno : EIO;
      } else {
        doing = "write";
        // flushed at once, so that a file that takes no data (a full disk) is found here
        if (fputs("# fix bedload/collisions events: one line per grain-grain collision\n"
                  "# step time id_a id_b x y z ua va wa ub vb wb ua' va' wa' ub' vb' wb'\n"
                  "# (x y z: contact point; velocities of grains a and b before, then after)\n",
                  events_fp) < 0 ||
            fflush(events_fp) != 0)
          failed = errno ? errno : EIO;
      }
    }
    MPI_Bcast(&failed, 1, MPI_INT, 0, world);
    if (failed) events_failed(doing, failed);
  }
}

FixBedloadCollisions::~FixBedloadCollisions()
{
  // every write was flushed and checked; a close that fails now can only be reported
  if (events_fp && fclose(events_fp) != 0)
    error->warning(FLERR, "{}: closing events file {} failed: {}", kStyle, events_path,
                   utils::getsyserror());
}

// an events file that cannot be opened or written: an error on every rank (rank 0 gives
// up the file first, so that nothing tries to write it again)
void FixBedloadCollisions::events_failed(const char *doing, int error_number)
{
  if (events_fp) {
    fclose(events_fp);
    events_fp = nullptr;
  }
  error->all(FLERR, "{}: cannot {} events file {}: {}", kStyle, doing, events_path,
             std::strerror(error_number));
}

int FixBedloadCollisions::setmask()
{
  return END_OF_STEP | POST_RUN;
}

void FixBedloadCollisions::init()
{
  // the collider: a pair style that reports its collisions to an observer
  int dim = 0;
  if (!force->pair || !force->pair->extract(BEDLOAD::kColliderInterface, dim))
    error->all(FLERR, "fix bedload/collisions needs pair_style bedload/restitution, not {}",
               force->pair ? force->pair_style : "none");
  // the collider reports to one observer only: a second one would record nothing
  const Fix *first = nullptr;
  for (int f = 0; f < modify->nfix; f++) {
    Fix *fix = modify->fix[f];
    if (!fix->extract(BEDLOAD::kObserverInterface, dim)) continue;
    if (first)
      error->all(FLERR,
                 "{}: fixes '{}' and '{}' are both defined; pair bedload/restitution records "
                 "its collisions for one only (unfix one, or give one fix both keywords)",
                 kStyle, first->id, fix->id);
    first = fix;
  }
  // the first run after a restart: its event times go on from the restart file's time,
  // also where LAMMPS's own time starts again (LAMMPS 29Sep2021 does not store it); in a
  // run, LAMMPS's time at this step is update->atime (Integrate::init set atimestep)
  if (restart_step >= 0 && update->whichflag == 1) {
    if (update->ntimestep == restart_step) time_offset = restart_time - lammps_time();
    restart_step = -1;    // after reset_timestep: LAMMPS's time as it is
  }
}

// LAMMPS's elapsed simulation time at the current step (as thermo's keyword time)
double FixBedloadCollisions::lammps_time() const
{
  return update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
}

/* ---------------------------------------------------------------------- */

void FixBedloadCollisions::count(int i)
{
  if (atom->mask[i] & groupbit) peratom[i][0] += 1.0;
}

void FixBedloadCollisions::record_point(const Vec3 &point)
{
  recorded += 1.0;
  bins.add(histogram.data(), point[1]);
}

void FixBedloadCollisions::record(int a, int b, double tau, const Vec3 &n, const Vec3 &dva,
                                  const Vec3 &dvb)
{
  double **x = atom->x;
  double **v = atom->v;
  const double back = (1.0 - tau) * update->dt;
  // contact point: grain b's centre at contact, plus r_b along the normal towards a
  Vec3 point;
  for (int k = 0; k < 3; k++) point[k] = x[b][k] - back * v[b][k] + atom->radius[b] * n[k];
  // into the box along periodic directions: b may be a ghost image, and when a grain that
  // left the box is wrapped depends on the neighbor settings (and their LAMMPS defaults)
  for (int k = 0; k < 3; k++)
    if (domain->periodicity[k])
      point[k] -= std::floor((point[k] - domain->boxlo[k]) / domain->prd[k]) * domain->prd[k];
  record_point(point);
  if (events_path.empty()) return;
  const double time =
      time_offset + update->atime + (update->ntimestep - 1 - update->atimestep + tau) * update->dt;
  const double row[kEventFields] = {static_cast<double>(update->ntimestep),
                                    time,
                                    static_cast<double>(atom->tag[a]),
                                    static_cast<double>(atom->tag[b]),
                                    point[0],
                                    point[1],
                                    point[2],
                                    v[a][0],
                                    v[a][1],
                                    v[a][2],
                                    v[b][0],
                                    v[b][1],
                                    v[b][2],
                                    v[a][0] + dva[0],
                                    v[a][1] + dva[1],
                                    v[a][2] + dva[2],
                                    v[b][0] + dvb[0],
                                    v[b][1] + dvb[1],
                                    v[b][2] + dvb[2]};
  event_buffer.insert(event_buffer.end(), row, row + kEventFields);
}

/* ---------------------------------------------------------------------- */

void FixBedloadCollisions::end_of_step()
{
  if (!events_path.empty() && update->ntimestep % events_every == 0) flush_events();
}

void FixBedloadCollisions::post_run()
{
  if (!events_path.empty()) flush_events();
}

void FixBedloadCollisions::flush_events()
{
  // by step, time, then atom IDs
  const std::vector<double> all =
      BEDLOAD::gather_sorted_rows(world, event_buffer, kEventFields, {0, 1, 2, 3});
  int failed = 0;
  if (events_fp) {
    BEDLOAD::TextRows text;
    for (size_t r = 0; r < all.size() / kEventFields; r++) {
      const double *row = &all[r * kEventFields];
      text.field(static_cast<long long>(row[0]))
          .field(row[1], 15)
          .field(static_cast<long long>(row[2]))
          .field(static_cast<long long>(row[3]));
      for (int k = 4; k < kEventFields; k++) text.field(row[k], 15);
      text.end_row();
    }
    const std::string &block = text.str();
    errno = 0;
    if ((!block.empty() && fwrite(block.data(), 1, block.size(), events_fp) != block.size()) ||
        fflush(events_fp) != 0)
      failed = errno ? errno : EIO;
  }
  MPI_Bcast(&failed, 1, MPI_INT, 0, world);
  if (failed) events_failed("write", failed);
}

/* ---------------------------------------------------------------------- */

void FixBedloadCollisions::reduce()
{
  if (reduced_at == update->ntimestep) return;
  MPI_Allreduce(&recorded, &reduced_recorded, 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(histogram.data(), reduced_histogram.data(), nbins, MPI_DOUBLE, MPI_SUM, world);
  reduced_at = update->ntimestep;
}

double FixBedloadCollisions::compute_scalar()
{
  reduce();
  return reduced_recorded;
}

// column 1: bin centre (height of the collision point), 2: probability density
double FixBedloadCollisions::compute_array(int row, int column)
{
  reduce();
  if (column == 0) return bins.centre(row);
  return bins.density(reduced_histogram.data(), row);
}

/* ---------------------------------------------------------------------- */

// global state: format, nbins, collisions recorded, the event time at this step and the
// step, then the histogram (totals over ranks). Restart files written before the time was
// stored hold nbins, recorded, histogram.
void FixBedloadCollisions::write_restart(FILE *fp)
{
  constexpr int kHead = 5;
  std::vector<double> local(kHead + nbins, 0.0), list(kHead + nbins, 0.0);
  local[2] = recorded;
  std::copy(histogram.begin(), histogram.end(), local.begin() + kHead);
  MPI_Reduce(local.data(), list.data(), kHead + nbins, MPI_DOUBLE, MPI_SUM, 0, world);
  list[0] = kRestartFormat;
  list[1] = nbins;
  list[3] = time_offset + lammps_time();
  list[4] = static_cast<double>(update->ntimestep);
  if (comm->me == 0) {
    const int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
  }
}

void FixBedloadCollisions::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  const bool timed = list[0] == kRestartFormat;
  const int stored_bins = static_cast<int>(timed ? list[1] : list[0]);
  if (stored_bins != nbins)
    error->all(FLERR,
               "{}: the restart file's fix {} has {} histogram bins, this command {}: give "
               "'histogram {} ...' (the same bins), or another fix ID to start afresh",
               kStyle, id, stored_bins, nbins, stored_bins);
  const double *counts = timed ? list + 5 : list + 2;
  if (timed) {
    restart_time = list[3];
    restart_step = static_cast<bigint>(list[4]);
  }
  if (comm->me != 0) return;    // the totals are kept on rank 0
  recorded = timed ? list[2] : list[1];
  std::copy(counts, counts + nbins, histogram.begin());
}

void FixBedloadCollisions::set_arrays(int i)
{
  peratom[i][0] = 0.0;
}

double FixBedloadCollisions::memory_usage()
{
  return peratom_memory() + static_cast<double>(event_buffer.capacity()) * sizeof(double);
}

/* ----------------------------------------------------------------------
   the observer of the collider's collisions (bedload_interfaces.h)
------------------------------------------------------------------------- */

void *FixBedloadCollisions::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, BEDLOAD::kObserverInterface) == 0)
    return static_cast<BEDLOAD::CollisionObserver *>(this);
  return nullptr;
}

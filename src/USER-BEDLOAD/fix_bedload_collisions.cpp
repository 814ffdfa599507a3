/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/collisions: grain-grain collision statistics.
------------------------------------------------------------------------- */

#include "fix_bedload_collisions.h"

#include "atom.h"
#include "bedload_common.h"
#include "bedload_text.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using BEDLOAD::Vec3;

namespace {
constexpr int kEventFields = 19;    // step time id_a id_b, contact x y z, v_a v_b before, after
}

/* ---------------------------------------------------------------------- */

FixBedloadCollisions::FixBedloadCollisions(LAMMPS *lmp, int narg, char **arg) :
    FixBedloadPerAtom(lmp, narg, arg, 1), nbins(50), ylo(0.0), yhi(0.0), range_set(false),
    recorded(0.0), reduced_recorded(0.0), reduced_at(-1), events_every(100), events_fp(nullptr)
{
  BEDLOAD::require_sphere_grains(lmp, "fix bedload/collisions");
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "histogram") == 0) {
      if (iarg + 3 >= narg)
        error->all(FLERR, "fix bedload/collisions: keyword 'histogram' needs nbins ylo yhi");
      nbins = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      ylo = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      yhi = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      if (nbins < 1)
        error->all(FLERR, "fix bedload/collisions: keyword 'histogram' needs nbins >= 1, got {}",
                   nbins);
      if (yhi <= ylo)
        error->all(FLERR, "fix bedload/collisions: keyword 'histogram' needs yhi > ylo, got {} {}",
                   ylo, yhi);
      range_set = true;
      iarg += 4;
    } else if (strcmp(arg[iarg], "events") == 0) {
      if (iarg + 2 >= narg)
        error->all(FLERR, "fix bedload/collisions: keyword 'events' needs file every");
      events_path = arg[iarg + 1];
      events_every = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      if (events_every < 1)
        error->all(FLERR, "fix bedload/collisions: keyword 'events' needs every >= 1, got {}",
                   events_every);
      iarg += 3;
    } else {
      error->all(FLERR, "fix bedload/collisions: unknown keyword '{}' (valid: histogram, events)",
                 arg[iarg]);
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

  histogram.assign(nbins, 0.0);
  reduced_histogram.assign(nbins, 0.0);
  for (int i = 0; i < atom->nlocal; i++) peratom[i][0] = 0.0;

  if (!events_path.empty() && comm->me == 0) {
    events_fp = fopen(events_path.c_str(), "w");
    if (!events_fp)
      error->one(FLERR, "fix bedload/collisions: cannot open events file {}: {}", events_path,
                 utils::getsyserror());
    fputs("# fix bedload/collisions events: one line per grain-grain collision\n"
          "# step time id_a id_b x y z ua va wa ub vb wb ua' va' wa' ub' vb' wb'\n"
          "# (x y z: contact point; velocities of grains a and b before, then after)\n",
          events_fp);
  }
}

FixBedloadCollisions::~FixBedloadCollisions()
{
  if (events_fp) fclose(events_fp);
}

int FixBedloadCollisions::setmask()
{
  return END_OF_STEP | POST_RUN;
}

void FixBedloadCollisions::init()
{
  if (!force->pair || !force->pair_match("bedload/restitution", 1, 0))
    error->all(FLERR, "fix bedload/collisions needs pair_style bedload/restitution");
}

/* ---------------------------------------------------------------------- */

void FixBedloadCollisions::count(int i)
{
  if (atom->mask[i] & groupbit) peratom[i][0] += 1.0;
}

void FixBedloadCollisions::record_point(const Vec3 &point)
{
  recorded += 1.0;
  if (point[1] >= ylo && point[1] < yhi) {
    const int bin = std::min(nbins - 1, static_cast<int>((point[1] - ylo) / (yhi - ylo) * nbins));
    histogram[bin] += 1.0;
  }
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
  recorded += 1.0;
  if (point[1] >= ylo && point[1] < yhi) {
    const int bin = std::min(nbins - 1, static_cast<int>((point[1] - ylo) / (yhi - ylo) * nbins));
    histogram[bin] += 1.0;
  }
  if (events_path.empty()) return;
  const double time =
      update->atime + (update->ntimestep - 1 - update->atimestep + tau) * update->dt;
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
  if (!events_fp) return;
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
  text.write(events_fp);
  fflush(events_fp);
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
  const double width = (yhi - ylo) / nbins;
  if (column == 0) return ylo + (row + 0.5) * width;
  double total = 0.0;
  for (double c : reduced_histogram) total += c;
  return total > 0.0 ? reduced_histogram[row] / (total * width) : 0.0;
}

/* ---------------------------------------------------------------------- */

void FixBedloadCollisions::write_restart(FILE *fp)
{
  std::vector<double> local(2 + nbins, 0.0), list(2 + nbins, 0.0);
  local[1] = recorded;
  std::copy(histogram.begin(), histogram.end(), local.begin() + 2);
  MPI_Reduce(local.data(), list.data(), 2 + nbins, MPI_DOUBLE, MPI_SUM, 0, world);
  list[0] = nbins;
  if (comm->me == 0) {
    const int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
  }
}

void FixBedloadCollisions::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  if (static_cast<int>(list[0]) != nbins)
    error->all(FLERR, "fix bedload/collisions: restart file has {} histogram bins, the command {}",
               static_cast<int>(list[0]), nbins);
  if (comm->me != 0) return;
  recorded = list[1];
  std::copy(list + 2, list + 2 + nbins, histogram.begin());
}

void FixBedloadCollisions::set_arrays(int i)
{
  peratom[i][0] = 0.0;
}

double FixBedloadCollisions::memory_usage()
{
  return peratom_memory() + static_cast<double>(event_buffer.capacity()) * sizeof(double);
}

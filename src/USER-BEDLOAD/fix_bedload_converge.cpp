/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/converge: convergence of binned running statistics.
------------------------------------------------------------------------- */

#include "fix_bedload_converge.h"

#include "bedload_common.h"
#include "bedload_compat.h"
#include "bedload_convergence.h"
#include "comm.h"
#include "error.h"
#include "modify.h"
#include "timer.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixBedloadConverge::FixBedloadConverge(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), source(nullptr), pdf_column(-1), tolerance(0.02), blocks_needed(2),
    stop(false), fp(nullptr), rows(0), blocks(0), blocks_below(0), pdf_change(-1.0),
    profile_change(-1.0), converged_step(0), stopped(false)
{
  if (narg < 5) error->all(FLERR, "fix bedload/converge needs: N fix-ID pdf column ...");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1)
    error->all(FLERR, "fix bedload/converge: block length N must be >= 1, got {}", nevery);
  source_id = arg[4];
  if (utils::strmatch(source_id, "^f_")) source_id = source_id.substr(2);

  auto column = [&](const char *keyword, const char *text) {
    const int c = utils::inumeric(FLERR, text, false, lmp);
    if (c < 1)
      error->all(FLERR, "fix bedload/converge: keyword '{}' needs a column >= 1, got {}", keyword,
                 c);
    return c - 1;
  };
  int iarg = 5;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "pdf") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "fix bedload/converge: keyword 'pdf' needs a column");
      pdf_column = column("pdf", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "profile") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "fix bedload/converge: keyword 'profile' needs one or more columns");
      iarg++;
      while (iarg < narg && utils::is_integer(arg[iarg]))
        profile_columns.push_back(column("profile", arg[iarg++]));
      if (profile_columns.empty())
        error->all(FLERR, "fix bedload/converge: keyword 'profile' needs one or more columns");
    } else if (strcmp(arg[iarg], "tolerance") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "fix bedload/converge: keyword 'tolerance' needs a value");
      tolerance = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(tolerance > 0.0))
        error->all(FLERR, "fix bedload/converge: keyword 'tolerance' needs a value > 0, got {}",
                   tolerance);
      iarg += 2;
    } else if (strcmp(arg[iarg], "blocks") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "fix bedload/converge: keyword 'blocks' needs a count");
      blocks_needed = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (blocks_needed < 1)
        error->all(FLERR, "fix bedload/converge: keyword 'blocks' needs a count >= 1, got {}",
                   blocks_needed);
      iarg += 2;
    } else if (strcmp(arg[iarg], "stop") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "fix bedload/converge: keyword 'stop' needs yes or no");
      if (strcmp(arg[iarg + 1], "yes") == 0)
        stop = true;
      else if (strcmp(arg[iarg + 1], "no") == 0)
        stop = false;
      else
        error->all(FLERR, "fix bedload/converge: keyword 'stop' needs yes or no, got '{}'",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "file") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "fix bedload/converge: keyword 'file' needs a name");
      file_path = arg[iarg + 1];
      iarg += 2;
    } else {
      error->all(FLERR,
                 "fix bedload/converge: unknown keyword '{}' (valid: pdf, profile, tolerance, "
                 "blocks, stop, file)",
                 arg[iarg]);
    }
  }
  if (pdf_column < 0) error->all(FLERR, "fix bedload/converge: keyword 'pdf' is required");

  vector_flag = 1;
  size_vector = 5;
  extvector = 0;
  global_freq = 1;    // the last block's values, valid at any step

  if (!file_path.empty() && comm->me == 0) {
    fp = fopen(file_path.c_str(), "w");
    if (!fp)
      error->one(FLERR, "fix bedload/converge: cannot open file {}: {}", file_path,
                 utils::getsyserror());
    fmt::print(fp,
               "# fix {} bedload/converge of fix {} every {} steps, tolerance {}\n"
               "# step block pdf_change profile_change converged\n",
               id, source_id, nevery, tolerance);
    fflush(fp);
  }
}

FixBedloadConverge::~FixBedloadConverge()
{
  if (fp) fclose(fp);
}

int FixBedloadConverge::setmask()
{
  return END_OF_STEP | POST_RUN;
}

void FixBedloadConverge::init()
{
  source = BEDLOAD::find_fix_by_id(modify, source_id);
  if (!source) error->all(FLERR, "fix bedload/converge: no fix with ID {}", source_id);
  if (!source->array_flag)
    error->all(FLERR, "fix bedload/converge: fix {} does not compute a global array", source_id);
  if (nevery % source->global_freq != 0)
    error->all(FLERR,
               "fix bedload/converge: block length {} is not a multiple of fix {}'s output "
               "frequency {}",
               nevery, source_id, source->global_freq);
  // the source must be updated before this fix reads it in the same end_of_step
  int mine = -1, theirs = -1;
  for (int i = 0; i < modify->nfix; i++) {
    if (modify->fix[i] == this) mine = i;
    if (modify->fix[i] == source) theirs = i;
  }
  if (theirs > mine)
    error->all(FLERR, "fix bedload/converge: define it after fix {}, which it reads", source_id);
  int needed = pdf_column;
  for (int c : profile_columns) needed = std::max(needed, c);
  if (needed >= source->size_array_cols)
    error->all(FLERR, "fix bedload/converge: fix {} has {} columns, column {} was asked for",
               source_id, source->size_array_cols, needed + 1);
}

void FixBedloadConverge::end_of_step()
{
  const int ncols = source->size_array_cols;
  const int nrows = source->size_array_rows;
  std::vector<double> now(static_cast<std::size_t>(nrows) * ncols);
  for (int i = 0; i < nrows; i++)
    for (int j = 0; j < ncols; j++) now[i * ncols + j] = source->compute_array(i, j);

  if (nrows == rows && !previous.empty()) {
    auto column_of = [&](const std::vector<double> &table, int c) {
      std::vector<double> out(nrows);
      for (int i = 0; i < nrows; i++) out[i] = table[i * ncols + c];
      return out;
    };
    const auto pdf_new = column_of(now, pdf_column);
    const auto pdf_old = column_of(previous, pdf_column);
    pdf_change = BEDLOAD::pdf_l1_change(pdf_new.data(), pdf_old.data(), nrows);
    profile_change = 0.0;
    for (int c : profile_columns) {
      const auto u_new = column_of(now, c);
      const auto u_old = column_of(previous, c);
      profile_change = std::max(
          profile_change,
          BEDLOAD::weighted_profile_change(u_new.data(), u_old.data(), pdf_new.data(), nrows));
    }
    blocks++;
    if (pdf_change < tolerance && profile_change < tolerance)
      blocks_below++;
    else
      blocks_below = 0;
    if (fp) {
      fmt::print(fp, "{} {} {:.6g} {:.6g} {}\n", update->ntimestep, blocks, pdf_change,
                 profile_change, blocks_below >= blocks_needed ? 1 : 0);
      fflush(fp);
    }
    if (blocks_below >= blocks_needed && converged_step == 0) {
      converged_step = update->ntimestep;
      if (comm->me == 0)
        utils::logmesg(lmp,
                       "fix {} bedload/converge: converged on step {} after {} blocks (p(y) "
                       "change {:.3g}, profile change {:.3g} < {} for {} blocks)\n",
                       id, update->ntimestep, blocks, pdf_change, profile_change, tolerance,
                       blocks_needed);
      if (stop) {
        stopped = true;
        timer->force_timeout();
      }
    }
  }
  previous.swap(now);
  rows = nrows;
}

void FixBedloadConverge::post_run()
{
  // a stop ends only the run it happened in: later runs go on normally
  if (stopped) timer->reset_timeout();
  stopped = false;
}

double FixBedloadConverge::compute_vector(int n)
{
  switch (n) {
    case 0:
      return blocks;
    case 1:
      return pdf_change;
    case 2:
      return profile_change;
    case 3:
      return converged_step > 0 ? 1.0 : 0.0;
    default:
      return static_cast<double>(converged_step);
  }
}

/* ----------------------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/converge: convergence of binned running statistics.
------------------------------------------------------------------------- */

#include "fix_bedload_converge.h"

#include "bedload_args.h"
#include "bedload_common.h"
#include "bedload_compat.h"
#include "bedload_convergence.h"
#include "comm.h"
#include "compute.h"
#include "compute_chunk_atom.h"
#include "error.h"
#include "modify.h"
#include "timer.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const char kStyle[] = "fix bedload/converge";
constexpr long long kMaxInt = std::numeric_limits<int>::max();
}    // namespace

/* ---------------------------------------------------------------------- */

FixBedloadConverge::FixBedloadConverge(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), source(nullptr), pdf_column(-1), tolerance(0.02), blocks_needed(2),
    stop(false), fp(nullptr), rows(0), blocks(0), blocks_below(0), pdf_change(-1.0),
    profile_change(-1.0), converged_step(0), stopped(false)
{
  if (narg < 5)
    error->all(FLERR,
               "fix bedload/converge needs: N fix-ID pdf c [keyword values ...], got {} "
               "argument(s) after the style",
               narg - 3);
  nevery =
      static_cast<int>(BEDLOAD::integer_arg(lmp, kStyle, "block length N", arg[3], 1, kMaxInt));
  source_id = arg[4];
  if (utils::strmatch(source_id, "^f_")) source_id = source_id.substr(2);
  if (source_id.empty())
    error->all(FLERR,
               "fix bedload/converge: fix-ID must be the ID (or f_ID) of the fix whose global "
               "array it reads, e.g. a fix ave/chunk, got '{}'",
               arg[4]);

  auto column = [&](const char *keyword, const char *text) {
    return static_cast<int>(BEDLOAD::integer_arg(
               lmp, kStyle, fmt::format("keyword '{}' column", keyword), text, 1, kMaxInt)) -
        1;
  };
  std::set<std::string> seen;    // each keyword at most once
  int iarg = 5;
  while (iarg < narg) {
    const char *keyword = arg[iarg];
    if (!seen.insert(keyword).second)
      error->all(FLERR,
                 "fix bedload/converge: keyword '{}' given twice (each keyword at most once)",
                 keyword);
    if (strcmp(keyword, "pdf") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "fix bedload/converge: keyword 'pdf' needs a column");
      pdf_column = column("pdf", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(keyword, "profile") == 0) {
      iarg++;
      while (iarg < narg && utils::is_integer(arg[iarg])) {
        const int c = column("profile", arg[iarg]);
        if (std::find(profile_columns.begin(), profile_columns.end(), c) != profile_columns.end())
          error->all(FLERR, "fix bedload/converge: keyword 'profile' lists column {} twice",
                     arg[iarg]);
        profile_columns.push_back(c);
        iarg++;
      }
      if (profile_columns.empty())
        error->all(FLERR,
                   "fix bedload/converge: keyword 'profile' needs one or more column numbers "
                   "(integers >= 1), got {}",
                   iarg < narg ? fmt::format("'{}'", arg[iarg]) : std::string("none"));
    } else if (strcmp(keyword, "tolerance") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "fix bedload/converge: keyword 'tolerance' needs a value");
      // the change of p(y) is at most 2: a larger tolerance would accept any p(y)
      tolerance = BEDLOAD::number_arg(lmp, kStyle, "keyword 'tolerance' t", arg[iarg + 1],
                                      BEDLOAD::up_to(0.0, 2.0));
      iarg += 2;
    } else if (strcmp(keyword, "blocks") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "fix bedload/converge: keyword 'blocks' needs a count");
      blocks_needed = static_cast<int>(
          BEDLOAD::integer_arg(lmp, kStyle, "keyword 'blocks' count k", arg[iarg + 1], 1, kMaxInt));
      iarg += 2;
    } else if (strcmp(keyword, "stop") == 0) {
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
    } else if (strcmp(keyword, "file") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "fix bedload/converge: keyword 'file' needs a name");
      file_path = arg[iarg + 1];
      iarg += 2;
    } else {
      error->all(FLERR,
                 "fix bedload/converge: unknown keyword '{}' (valid: pdf, profile, tolerance, "
                 "blocks, stop, file)",
                 keyword);
    }
  }
  if (pdf_column < 0) error->all(FLERR, "fix bedload/converge: keyword 'pdf' is required");
  if (std::find(profile_columns.begin(), profile_columns.end(), pdf_column) !=
      profile_columns.end())
    error->all(FLERR,
               "fix bedload/converge: keyword 'profile' lists column {}, the pdf column: a "
               "profile column holds a mean per bin, the pdf column the grains per bin",
               pdf_column + 1);

  vector_flag = 1;
  size_vector = 5;
  extvector = 0;
  global_freq = 1;    // the last block's values, valid at any step

  if (!file_path.empty() && comm->me == 0) {
    fp = fopen(file_path.c_str(), "w");
    if (!fp)
      error->one(FLERR, "fix bedload/converge: cannot open file {}: {}", file_path,
                 utils::getsyserror());
    write_line(fmt::format("# fix {} bedload/converge of fix {} every {} steps, tolerance {}\n"
                           "# step block pdf_change profile_change converged\n",
                           id, source_id, nevery, tolerance));
  }
}

/* ----------------------------------------------------------------------
   one or more lines to the file, flushed: a failed write is an error naming the file
   (rank 0 only, which holds the file)
------------------------------------------------------------------------- */

void FixBedloadConverge::write_line(const std::string &text)
{
  errno = 0;
  if (fputs(text.c_str(), fp) < 0 || fflush(fp) != 0) {
    const std::string reason = errno ? utils::getsyserror() : std::string("write error");
    fclose(fp);
    fp = nullptr;
    error->one(FLERR, "fix bedload/converge: cannot write to file {}: {}", file_path, reason);
  }
}

FixBedloadConverge::~FixBedloadConverge()
{
  // every line was flushed when written (write_line): nothing is left to lose here
  if (fp) fclose(fp);
}

int FixBedloadConverge::setmask()
{
  return END_OF_STEP | POST_RUN;
}

void FixBedloadConverge::init()
{
  source = BEDLOAD::find_fix_by_id(modify, source_id);
  if (!source) {
    // a compute given instead (ID or c_ID): say so
    std::string compute_id = source_id;
    if (modify->find_compute(compute_id) < 0 && utils::strmatch(compute_id, "^c_"))
      compute_id = compute_id.substr(2);
    if (modify->find_compute(compute_id) >= 0)
      error->all(FLERR,
                 "fix bedload/converge: no fix with ID {}: {} is a compute; fix-ID must be a fix "
                 "with a global array, e.g. a fix ave/chunk of that compute",
                 source_id, compute_id);
    error->all(FLERR, "fix bedload/converge: no fix with ID {}", source_id);
  }
  if (!source->array_flag)
    error->all(FLERR, "fix bedload/converge: fix {} does not compute a global array", source_id);
  if (source->global_freq < 1)
    error->all(FLERR,
               "fix bedload/converge: fix {} gives no output frequency for its global array "
               "(got {}): it must be updated on known steps, as fix ave/chunk is",
               source_id, source->global_freq);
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
  const int ncols = source->size_array_cols;
  auto check_range = [&](const char *keyword, int c) {
    if (c >= ncols)
      error->all(FLERR,
                 "fix bedload/converge: fix {} has {} columns, column {} was asked for (keyword "
                 "'{}')",
                 source_id, ncols, c + 1, keyword);
  };
  check_range("pdf", pdf_column);
  for (int c : profile_columns) check_range("profile", c);
  check_layout();
}

/* ----------------------------------------------------------------------
   the columns of a fix ave/chunk are: chunk ID and coordinates (colextra of them), the
   grains per bin (Ncount), then the values (means per bin). When every compute
   chunk/atom agrees on colextra, the pdf column must be Ncount and a profile column a
   value; otherwise (another source, or chunk computes of different layouts) only the
   values are checked, every block (check_block).
------------------------------------------------------------------------- */

void FixBedloadConverge::check_layout()
{
  if (strcmp(source->style, "ave/chunk") != 0) return;
  std::set<int> layouts;    // colextra of each compute chunk/atom
  for (int i = 0; i < modify->ncompute; i++) {
    const auto *chunk = dynamic_cast<const ComputeChunkAtom *>(modify->compute[i]);
    if (chunk) layouts.insert(chunk->compress + chunk->ncoord);
  }
  if (layouts.size() != 1) return;
  const int ncount = *layouts.begin();
  const int ncols = source->size_array_cols;
  if (ncount + 1 >= ncols) return;    // not the layout of this fix: its chunk compute is gone
  auto role = [&](int c) {
    if (c < ncount) return fmt::format("its chunk ID/coordinate column {}", c + 1);
    if (c == ncount) return fmt::format("its Ncount column (grains per bin)");
    return fmt::format("its value column {} of {} (a mean per bin, such as a velocity)", c - ncount,
                       ncols - ncount - 1);
  };
  if (pdf_column != ncount)
    error->all(FLERR,
               "fix bedload/converge: keyword 'pdf' column {} of fix {} (ave/chunk) is {}: it "
               "must be the Ncount column of grains per bin, column {}",
               pdf_column + 1, source_id, role(pdf_column), ncount + 1);
  for (int c : profile_columns)
    if (c <= ncount)
      error->all(FLERR,
                 "fix bedload/converge: keyword 'profile' column {} of fix {} (ave/chunk) is {}: "
                 "a profile column must be a value column (a mean per bin), column {} to {}",
                 c + 1, source_id, role(c), ncount + 2, ncols);
}

/* ----------------------------------------------------------------------
   the block's values: the pdf column grains per bin (finite, >= 0), the profile
   columns finite (else every change is NaN and the run never converges, silently).
   The source's global array is the same on every rank, so every rank stops alike.
------------------------------------------------------------------------- */

void FixBedloadConverge::check_block(const std::vector<double> &now, int nrows, int ncols)
{
  for (int i = 0; i < nrows; i++) {
    const double count = now[i * ncols + pdf_column];
    if (!(std::isfinite(count) && count >= 0.0))
      error->all(FLERR,
                 "fix bedload/converge: keyword 'pdf' column {} of fix {} holds {} in row {} on "
                 "step {}: it must be the column of grains per bin (Ncount of a fix ave/chunk, "
                 "finite and >= 0), not a mean such as a velocity",
                 pdf_column + 1, source_id, count, i + 1, update->ntimestep);
    for (int c : profile_columns) {
      const double value = now[i * ncols + c];
      if (!std::isfinite(value))
        error->all(FLERR,
                   "fix bedload/converge: keyword 'profile' column {} of fix {} holds {} in row "
                   "{} on step {}: a profile must be finite",
                   c + 1, source_id, value, i + 1, update->ntimestep);
    }
  }
}

void FixBedloadConverge::end_of_step()
{
  const int ncols = source->size_array_cols;
  const int nrows = source->size_array_rows;
  std::vector<double> now(static_cast<std::size_t>(nrows) * ncols);
  for (int i = 0; i < nrows; i++)
    for (int j = 0; j < ncols; j++) now[i * ncols + j] = source->compute_array(i, j);
  check_block(now, nrows, ncols);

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
    if (fp)
      write_line(fmt::format("{} {} {:.6g} {:.6g} {}\n", update->ntimestep, blocks, pdf_change,
                             profile_change, blocks_below >= blocks_needed ? 1 : 0));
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

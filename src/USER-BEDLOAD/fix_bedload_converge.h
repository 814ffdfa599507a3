/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   fix bedload/converge: block-by-block convergence of binned running
   statistics (p(y) and profiles such as u_p(y) from fix ave/chunk), with an
   optional stop of the run once they no longer change (doc/model.md, section 4).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bedload/converge,FixBedloadConverge);
// clang-format on
#else

#ifndef LMP_FIX_BEDLOAD_CONVERGE_H
#define LMP_FIX_BEDLOAD_CONVERGE_H

#include "fix.h"

#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixBedloadConverge : public Fix {
 public:
  FixBedloadConverge(class LAMMPS *, int, char **);
  ~FixBedloadConverge() override;
  int setmask() override;
  void init() override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;

 private:
  std::string source_id;    // the fix whose global array holds the running statistics
  class Fix *source;
  int pdf_column;                      // 0-based column of counts per bin
  std::vector<int> profile_columns;    // 0-based columns of per-bin means
  double tolerance;
  int blocks_needed;    // consecutive blocks below tolerance
  bool stop;
  std::string file_path;
  FILE *fp;

  std::vector<double> previous;    // last block's columns, bin-major (rows x ncols)
  int rows;
  int blocks;          // blocks compared so far
  int blocks_below;    // consecutive blocks below tolerance
  double pdf_change, profile_change;
  bigint converged_step;    // 0 until converged
  bool stopped;             // this run was stopped by this fix

  void write_line(const std::string &text);
  void check_layout();
  void check_block(const std::vector<double> &now, int nrows, int ncols);
};

}    // namespace LAMMPS_NS

#endif
#endif

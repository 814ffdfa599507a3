/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
   Convergence measures of binned statistics (doc/model.md, section 4, step 4):
   how much a height distribution p(y) and a profile such as u_p(y) changed
   between two successive block estimates. Stateless; shared by
   fix bedload/converge, the C++ tests and (re-implemented) the Python tools.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_CONVERGENCE_H
#define BEDLOAD_CONVERGENCE_H

#include <cmath>
#include <cstddef>

namespace BEDLOAD {

// L1 distance between two histograms after each is normalised to unit sum:
//   sum_j |a_j / sum(a) - b_j / sum(b)| = integral |p_a(y) - p_b(y)| dy,
// 0 for equal shapes, 2 for disjoint ones. Counts may be any non-negative
// scale (averaged counts, densities of one bin width). An empty histogram is
// 2 away from any non-empty one and 0 from another empty one.
inline double pdf_l1_change(const double *a, const double *b, std::size_t nbins)
{
  double sum_a = 0.0, sum_b = 0.0;
  for (std::size_t j = 0; j < nbins; j++) {
    sum_a += a[j];
    sum_b += b[j];
  }
  if (sum_a <= 0.0 && sum_b <= 0.0) return 0.0;
  if (sum_a <= 0.0 || sum_b <= 0.0) return 2.0;
  double distance = 0.0;
  for (std::size_t j = 0; j < nbins; j++) distance += std::fabs(a[j] / sum_a - b[j] / sum_b);
  return distance;
}

// Relative change of a binned profile (mean of a quantity per bin, e.g. u_p(y)),
// weighted by where the grains are (weights w_j, e.g. the newer p(y) counts):
//   sum_j w_j |u_j - u'_j| / sum_j w_j |u_j|.
// Bins without weight do not count; 0 when nothing has weight or u is 0 everywhere
// it has weight and unchanged there, otherwise infinity when u is 0 where it has weight.
inline double weighted_profile_change(const double *u_new, const double *u_old,
                                      const double *weight, std::size_t nbins)
{
  double change = 0.0, scale = 0.0;
  for (std::size_t j = 0; j < nbins; j++) {
    if (!(weight[j] > 0.0)) continue;
    change += weight[j] * std::fabs(u_new[j] - u_old[j]);
    scale += weight[j] * std::fabs(u_new[j]);
  }
  if (change == 0.0) return 0.0;
  return scale > 0.0 ? change / scale : HUGE_VAL;
}

}    // namespace BEDLOAD

#endif

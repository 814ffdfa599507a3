/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the histograms of fix bedload/wall (bed-contact velocities,
   angles, hop lengths and heights) and fix bedload/collisions (collision
   heights): uniform bins over [low, high), counts kept by the fix, the
   probability density computed from the counts of all ranks. No LAMMPS
   headers; the unit tests call the same code.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_HISTOGRAM_H
#define BEDLOAD_HISTOGRAM_H

#include <algorithm>

namespace BEDLOAD {

struct UniformBins {
  double low = 0.0, high = 1.0;    // the range [low, high) (units of the quantity)
  int nbins = 1;

  double width() const { return (high - low) / nbins; }

  // the bin of `value`, -1 outside [low, high) (NaN included)
  int bin(double value) const
  {
    if (!(value >= low && value < high)) return -1;
    return std::min(nbins - 1, static_cast<int>((value - low) / (high - low) * nbins));
  }

  double centre(int bin) const { return low + (bin + 0.5) * width(); }

  // probability density of bin `bin` from the counts of all bins (1 / units of the
  // quantity; 0 before any count)
  double density(const double *counts, int bin) const
  {
    double total = 0.0;
    for (int b = 0; b < nbins; b++) total += counts[b];
    return total > 0.0 ? counts[bin] / (total * width()) : 0.0;
  }

  // adds one sample to `counts`; false (nothing counted) outside the range
  bool add(double *counts, double value) const
  {
    const int b = bin(value);
    if (b < 0) return false;
    counts[b] += 1.0;
    return true;
  }
};

}    // namespace BEDLOAD

#endif

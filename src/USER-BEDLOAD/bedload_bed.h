/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.

   Bed geometry sub-models for fix bedload/wall (MODEL.md section 2), free of
   LAMMPS headers so that the unit tests and the fix share them:
     BedPlane  a flat bed surface;
     BedRow    a periodic row of fixed bed grains along the flow (x), centres at
               x = origin + k spacing, y = plane + height[k mod n]: the regular bed
               (all heights 0) and the random bed (normal heights).
   The vertical axis is y, the streamwise axis x. A 3D bed would be a BedLayer: the
   same interface over a square or hexagonal lattice of bed spheres indexed (k, l),
   with the candidate search run over both lattice directions.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_BED_H
#define BEDLOAD_BED_H

#include "bedload_kernels.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace BEDLOAD {

// The first contact of a grain along a chord, with the contact normal.
struct BedContact {
  double tau = -1.0;             // fraction of the chord; < 0: no contact
  Vec3 normal = Vec3::Zero();    // unit, from the bed grain centre (or plane) to the grain
  Vec3 centre = Vec3::Zero();    // bed grain centre (unused for the plane)
  bool found() const { return tau >= 0.0; }
};

// Where a grain of radius r touching the bed surface from above has its centre.
struct BedSurface {
  double height;    // centre height of a grain resting on the bed at this x
  Vec3 normal;      // unit outward normal of the bed there
};

class BedPlane {
 public:
  explicit BedPlane(double surface = 0.0) : surface_(surface) {}

  BedContact first_contact(const Vec3 &x0, const Vec3 &x1, double radius) const
  {
    BedContact contact;
    contact.tau = swept_plane_contact(x0[1] - radius, x1[1] - radius, surface_);
    contact.normal = Vec3(0.0, 1.0, 0.0);
    return contact;
  }

  BedSurface surface(double /*x*/, double radius) const
  {
    return {surface_ + radius, Vec3(0.0, 1.0, 0.0)};
  }

  // where a grain found at `at` by a contact touches the bed exactly
  Vec3 touching_position(const BedContact & /*contact*/, const Vec3 &at, double radius) const
  {
    return Vec3(at[0], surface_ + radius, at[2]);
  }

 private:
  double surface_;
};

class BedRow {
 public:
  BedRow() = default;
  BedRow(double origin, double spacing, double plane, double bed_radius,
         std::vector<double> heights) :
      origin_(origin),
      spacing_(spacing), plane_(plane), bed_radius_(bed_radius), heights_(std::move(heights))
  {
  }

  long count() const { return static_cast<long>(heights_.size()); }
  double spacing() const { return spacing_; }
  const std::vector<double> &heights() const { return heights_; }

  // centre of bed grain k (any integer: the row is periodic with period count * spacing)
  Vec3 centre(long k) const
  {
    const long n = count();
    const long index = ((k % n) + n) % n;
    return Vec3(origin_ + k * spacing_, plane_ + heights_[index], 0.0);
  }

  // first bed grain a grain of radius r meets along x0 -> x1 (swept test: a grain
  // crossing several spacings in one step still finds its first contact)
  BedContact first_contact(const Vec3 &x0, const Vec3 &x1, double radius) const
  {
    const double reach = radius + bed_radius_;
    const long kmin =
        static_cast<long>(std::floor((std::min(x0[0], x1[0]) - reach - origin_) / spacing_));
    const long kmax =
        static_cast<long>(std::ceil((std::max(x0[0], x1[0]) + reach - origin_) / spacing_));
    BedContact best;
    for (long k = kmin; k <= kmax; k++) {
      const Vec3 c = centre(k);
      const double tau = swept_sphere_contact(x0, x1, c, reach);
      if (tau < 0.0 || (best.found() && tau >= best.tau)) continue;
      best.tau = tau;
      best.centre = c;
    }
    if (best.found()) {
      const Vec3 at = x0 + best.tau * (x1 - x0);
      best.normal = (at - best.centre).normalized();
    }
    return best;
  }

  // where a grain found at `at` by a contact touches the bed grain exactly (radially out
  // of the bed grain: the identity for a swept contact, a push-out for a start inside)
  Vec3 touching_position(const BedContact &contact, const Vec3 & /*at*/, double radius) const
  {
    return contact.centre + (radius + bed_radius_) * contact.normal;
  }

  // the upper envelope of the circles of radius r + r_b around the bed grains
  BedSurface surface(double x, double radius) const
  {
    const double reach = radius + bed_radius_;
    const long kmin = static_cast<long>(std::floor((x - reach - origin_) / spacing_));
    const long kmax = static_cast<long>(std::ceil((x + reach - origin_) / spacing_));
    BedSurface best{-std::numeric_limits<double>::infinity(), Vec3(0.0, 1.0, 0.0)};
    for (long k = kmin; k <= kmax; k++) {
      const Vec3 c = centre(k);
      const double dx = x - c[0];
      if (std::fabs(dx) >= reach) continue;
      const double height = c[1] + std::sqrt(reach * reach - dx * dx);
      if (height > best.height) best = {height, Vec3(dx / reach, (height - c[1]) / reach, 0.0)};
    }
    return best;
  }

 private:
  double origin_ = 0.0, spacing_ = 1.0, plane_ = 0.0, bed_radius_ = 0.5;
  std::vector<double> heights_{0.0};
};

// Heights of a random bed: normal, mean 0, standard deviation sigma, from a 64-bit Mersenne
// twister (its sequence is fixed by the C++ standard) through Box-Muller, so the bed is the
// same on every MPI rank, compiler and machine for the same seed.
inline std::vector<double> random_bed_heights(long count, double sigma, std::uint64_t seed)
{
  std::mt19937_64 engine(seed);
  const double scale = 1.0 / 18446744073709551616.0;    // 2^-64
  std::vector<double> heights(count);
  for (long k = 0; k < count; k += 2) {
    const double u1 = (static_cast<double>(engine()) + 0.5) * scale;    // in (0, 1)
    const double u2 = (static_cast<double>(engine()) + 0.5) * scale;
    const double radius = sigma * std::sqrt(-2.0 * std::log(u1));
    heights[k] = radius * std::cos(2.0 * kPi * u2);
    if (k + 1 < count) heights[k + 1] = radius * std::sin(2.0 * kPi * u2);
  }
  return heights;
}

}    // namespace BEDLOAD

#endif

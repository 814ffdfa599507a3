/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.

   Bed geometry sub-models for fix bedload/wall (doc/model.md, section 2), free of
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

#include <Eigen/Geometry>    // cross product
#include <algorithm>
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

// The geometry query of the frictional contact solve (pair bedload/restitution with the
// walton law): one thing of the bed a grain is near, its normal and the gap between them.
struct BedNear {
  Vec3 normal = Vec3(0.0, 1.0, 0.0);    // unit, from the bed grain centre (or plane) to the grain
  double gap = 0.0;                     // surface to surface, < 0: overlapping (length)
  long key = 0;                         // which bed grain (0 for the plane): warm starts
  int surface = 0;                      // whose contact law: 0 the bed's, 1 the side walls'
};

// Where a grain of radius r touching the bed surface from above has its centre.
struct BedSurface {
  double height;    // centre height of a grain resting on the bed at this x
  Vec3 normal;      // unit outward normal of the bed there
};

// A grain placed on the bed: its position and the normals of what it touches there
// (two at most: a pocket between two bed grains).
struct BedTouch {
  Vec3 position = Vec3::Zero();
  Vec3 normals[2] = {Vec3::Zero(), Vec3::Zero()};
  int count = 0;
};

// The velocity nearest to v that does not move into the bed at a touch: v itself, v without
// its component along one normal, or (both normals holding the grain, as in a pocket) the
// part of v along the line the two contacts leave free, which is none in 2D.
inline Vec3 without_inward_velocity(const Vec3 &v, const BedTouch &touch)
{
  const double tolerance = 1e-12 * v.norm();
  auto allowed = [&](const Vec3 &u) {
    for (int k = 0; k < touch.count; k++)
      if (u.dot(touch.normals[k]) < -tolerance) return false;
    return true;
  };
  if (allowed(v)) return v;
  bool found = false;
  Vec3 best = Vec3::Zero();
  for (int k = 0; k < touch.count; k++) {
    const double vn = v.dot(touch.normals[k]);
    if (vn >= 0.0) continue;
    const Vec3 u = v - vn * touch.normals[k];
    if (allowed(u) && (!found || (u - v).squaredNorm() < (best - v).squaredNorm())) {
      best = u;
      found = true;
    }
  }
  if (found || touch.count < 2) return best;
  const Vec3 axis = touch.normals[0].cross(touch.normals[1]);
  if (axis.norm() < 1e-12) return Vec3::Zero();
  const Vec3 line = axis.normalized();
  return v.dot(line) * line;
}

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

  // a grain of this radius whose centre is above this height touches nothing
  double clear_height(double radius) const
  {
    return surface_ + radius * (1.0 + 2.0 * kTouchTolerance);
  }

  // a grain at p moved out of the bed (if it is in it), with what it touches; count 0:
  // the grain is clear of the bed
  BedTouch settle(const Vec3 &p, double radius) const
  {
    BedTouch touch;
    touch.position = p;
    if (p[1] - radius > surface_ + kTouchTolerance * radius) return touch;
    touch.position[1] = std::max(p[1], surface_ + radius);
    touch.normals[0] = Vec3(0.0, 1.0, 0.0);
    touch.count = 1;
    return touch;
  }

  // the geometry query: the plane, if the grain at p is within `margin` of it
  int near(const Vec3 &p, double radius, double margin, BedNear *out, int max) const
  {
    const double gap = p[1] - radius - surface_;
    if (gap >= margin || max < 1) return 0;
    out[0].normal = Vec3(0.0, 1.0, 0.0);
    out[0].gap = gap;
    out[0].key = 0;
    return 1;
  }
  // the bed grains (for fix bedload/wall's bedfile): none
  long count() const { return 0; }
  Vec3 centre(long /*k*/) const { return Vec3(0.0, surface_, 0.0); }

  static constexpr double kTouchTolerance = 1e-9;    // relative to the contact distance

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
    for (double h : heights_) max_height_ = std::max(max_height_, h);
  }

  // a grain of this radius whose centre is above this height touches no bed grain
  double clear_height(double radius) const
  {
    return plane_ + max_height_ + (radius + bed_radius_) * (1.0 + 2.0 * kTouchTolerance);
  }

  long count() const { return static_cast<long>(heights_.size()); }
  double spacing() const { return spacing_; }
  const std::vector<double> &heights() const { return heights_; }

  // centre of bed grain k (any integer: the row is periodic with period count * spacing)
  Vec3 centre(long k) const
  {
    const long n = count();
    if (n == 0) return Vec3(origin_ + k * spacing_, plane_, 0.0);    // an empty row
    // k is almost always within one period: no integer division then (tens of cycles each)
    long index = k;
    if (index < 0 || index >= n) {
      index = k % n;
      if (index < 0) index += n;
    }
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

  // A grain at p moved out of the bed: a small overlap radially out of the bed grain it is
  // deepest in, into the pocket (the upper intersection of the two circles) when that
  // leaves it inside a neighbour; deep overlaps and grains below the bed vertically onto the
  // envelope. Returns the position and the normals of the bed grains touched there (count
  // 0: clear of the bed).
  BedTouch settle(const Vec3 &p, double radius) const
  {
    const double reach = radius + bed_radius_;
    const double tolerance = kTouchTolerance * reach;
    auto deepest_in = [&](const Vec3 &q, const Vec3 *skip, Vec3 &centre_in) {
      double deepest = tolerance;
      for_nearby(q[0], reach, [&](const Vec3 &c) {
        const double depth = reach - (q - c).norm();
        if (depth > deepest && !(skip && c == *skip)) {
          deepest = depth;
          centre_in = c;
        }
      });
      return deepest > tolerance;
    };
    Vec3 q = p, first = Vec3::Zero(), second = Vec3::Zero();
    if (deepest_in(q, nullptr, first)) {
      const Vec3 out = q - first;
      const double distance = out.norm();
      q = distance > 0.0 ? Vec3(first + reach * out / distance) : Vec3(first + Vec3(0, reach, 0));
      if (deepest_in(q, &first, second)) {
        // in the pocket between two bed grains: where both circles meet, on the upper side
        const Vec3 chord = second - first;
        const double half = 0.5 * chord.norm();
        const Vec3 up = Vec3(-chord[1], chord[0], 0.0).normalized() * (chord[0] >= 0 ? 1 : -1);
        q = 0.5 * (first + second) + std::sqrt(std::max(0.0, reach * reach - half * half)) * up;
      }
    }
    const BedSurface envelope = surface(q[0], radius);
    if (q[1] < envelope.height - tolerance) q[1] = envelope.height;    // deep, or below the bed
    BedTouch touch;
    touch.position = q;
    for_nearby(q[0], reach, [&](const Vec3 &c) {
      const Vec3 out = q - c;
      if (touch.count < 2 && out.norm() <= reach + tolerance)
        touch.normals[touch.count++] = out.normalized();
    });
    return touch;
  }

  static constexpr double kTouchTolerance = 1e-9;    // relative to the contact distance

  // the geometry query: the bed grains within `margin` of the grain at p, in the order of
  // their index along the row (at most max)
  int near(const Vec3 &p, double radius, double margin, BedNear *out, int max) const
  {
    const double reach = radius + bed_radius_;
    const long kmin = static_cast<long>(std::floor((p[0] - reach - margin - origin_) / spacing_));
    const long kmax = static_cast<long>(std::ceil((p[0] + reach + margin - origin_) / spacing_));
    int found = 0;
    for (long k = kmin; k <= kmax && found < max; k++) {
      const Vec3 out_of = p - centre(k);
      const double distance = out_of.norm();
      if (distance - reach >= margin || distance <= 0.0) continue;
      out[found].normal = out_of / distance;
      out[found].gap = distance - reach;
      out[found].key = k;
      found++;
    }
    return found;
  }
  // the upper envelope of the circles of radius r + r_b around the bed grains
  BedSurface surface(double x, double radius) const
  {
    const double reach = radius + bed_radius_;
    BedSurface best{-std::numeric_limits<double>::infinity(), Vec3(0.0, 1.0, 0.0)};
    for_nearby(x, reach, [&](const Vec3 &c) {
      const double dx = x - c[0];
      if (std::fabs(dx) >= reach) return;
      const double height = c[1] + std::sqrt(reach * reach - dx * dx);
      if (height > best.height) best = {height, Vec3(dx / reach, (height - c[1]) / reach, 0.0)};
    });
    return best;
  }

 private:
  template <class Visit> void for_nearby(double x, double reach, Visit visit) const
  {
    const long kmin = static_cast<long>(std::floor((x - reach - origin_) / spacing_));
    const long kmax = static_cast<long>(std::ceil((x + reach - origin_) / spacing_));
    for (long k = kmin; k <= kmax; k++) visit(centre(k));
  }

  double origin_ = 0.0, spacing_ = 1.0, plane_ = 0.0, bed_radius_ = 0.5;
  double max_height_ = 0.0;    // at least the plane: a conservative clear height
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

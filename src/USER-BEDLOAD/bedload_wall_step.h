/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: one grain's step at the bed (fix bedload/wall, doc/model.md,
   section 2): swept contacts along the chord of the step, the rebound of
   Eq. 3, rest and rolling on the bed surface, and placement on the bed.
   A kernel over any bed geometry (bedload_bed_models.h), without LAMMPS
   headers: the fix calls it for each grain, the unit tests call it directly.

   The drag fix has moved the grain from x0 (start of step) to x1, with the
   half-step velocity vh. Contacts are found along the chord x0 -> x1; the
   velocity along it changes linearly by delta = 2 (vh - v0) over the step
   (the smooth forces). At a contact (fraction s of the step) the grain
   rebounds by Eq. 3 and moves on from the contact point for the rest of
   the step, where a further contact is searched.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_WALL_STEP_H
#define BEDLOAD_WALL_STEP_H

#include "bedload_bed.h"
#include "bedload_kernels.h"

#include <algorithm>

namespace BEDLOAD {

// A grain's state with respect to the bed (fix bedload/wall's per-atom column 1).
enum BedGrainState { GRAIN_AIRBORNE = 0, GRAIN_HOPPING = 1, GRAIN_RESTING = 2 };

// The bed's rules: restitution of Eq. 3, the bed plane hop heights are measured from, the
// most contacts of one grain in one step.
struct BedRules {
  double e = 0.0, f = 0.0;    // tangential and normal restitution
  double plane = 0.0;         // y of the mean bed plane (length)
  int max_contacts = 10;
};

// One grain in the step: what the kernel reads, and what it leaves.
struct BedGrain {
  double radius = 0.0;
  Vec3 x0 = Vec3::Zero(), v0 = Vec3::Zero();    // start of the step
  Vec3 x1 = Vec3::Zero(), vh = Vec3::Zero();    // in: after the drag fix; out: end of step
  int state = GRAIN_AIRBORNE;
  double hop_x = 0.0;       // unwrapped x where the current hop started (length)
  double hop_time = 0.0;    // and when (time on the fix's clock)
  double hop_max = 0.0;     // highest centre height above the plane in the hop (length)
  // out
  int contacts = 0;          // rebounds in this step
  bool projected = false;    // put on the bed from inside it (a grain that was not resting)
  bool moved = false;        // x1 or vh changed (false: as the drag fix left them)
};

// The kernel's calls out, for statistics and events (the fix's, or a test's):
//   double rest_speed()                normal rebound speed below which the grain rests
//   double unwrapped(double x)         x of the grain's own periodic image, unwrapped
//   void contact(double time, const Vec3 &at, const Vec3 &normal, const Vec3 &v_in,
//                const Vec3 &v_out)    a rebound (time on the fix's clock)
//   void hop(double time, double x_start, double length, double height, double duration)
//                                      a hop ended by a bed contact

namespace detail {
  template <class Events>
  BEDLOAD_ALWAYS_INLINE void start_hop(BedGrain &g, const BedRules &rules, Events &events, double x,
                                       double time, double y)
  {
    g.state = GRAIN_HOPPING;
    g.hop_x = events.unwrapped(x);
    g.hop_time = time;
    g.hop_max = y - rules.plane;
  }
}    // namespace detail

// A grain not resting, clear of the bed over the whole chord of the step (centre heights
// y0 at its start and y1 at its end above bed.clear_height: most flying grains): no
// contact, no placement, position and velocity as the drag fix left them; only the hop
// height (hop_max, of a hopping grain) grows. True if so; the caller needs nothing else of
// the grain, so the fix asks before it gathers the rest.
template <class BED>
BEDLOAD_ALWAYS_INLINE bool clear_step(const BED &bed, const BedRules &rules, int state, double y0,
                                      double y1, double radius, double &hop_max)
{
  if (state == GRAIN_RESTING) return false;
  const double clear = bed.clear_height(radius);
  if (!(y0 > clear && y1 > clear)) return false;
  if (state == GRAIN_HOPPING) hop_max = std::max(hop_max, y1 - rules.plane);
  return true;
}

// The step of grain g at bed `bed` from t_start (time on the fix's clock) over dt.
template <class BED, class Events>
BEDLOAD_ALWAYS_INLINE void bed_step(const BED &bed, const BedRules &rules, double t_start,
                                    double dt, BedGrain &g, Events &events)
{
  const double r = g.radius;
  g.contacts = 0;
  g.projected = false;
  g.moved = false;
  if (clear_step(bed, rules, g.state, g.x0[1], g.x1[1], r, g.hop_max)) return;
  const Vec3 x0 = g.x0, v0 = g.v0;
  Vec3 x1 = g.x1, vh = g.vh;
  const Vec3 delta = 2.0 * (vh - v0);
  int contacts = 0;

  bool settled = false;    // x1 is where settle() put it, or clear of the bed
  if (g.state == GRAIN_RESTING) {
    // carried along the bed surface; lifts off when its free motion leaves it
    settled = true;
    const BedTouch touch = bed.settle(x1, r);
    if (touch.count == 0) {
      detail::start_hop(g, rules, events, x0[0], t_start, x1[1]);
    } else {
      x1 = touch.position;
      int hit = 0;    // the bed grain it runs into fastest
      for (int k = 1; k < touch.count; k++)
        if (vh.dot(touch.normals[k]) < vh.dot(touch.normals[hit])) hit = k;
      const Vec3 &n = touch.normals[hit];
      const double vn = vh.dot(n);
      if (vn < 0.0 && rules.f * -vn >= events.rest_speed()) {
        // runs into a bed grain fast enough to bounce off it
        const Vec3 v_out = rebound(vh, n, rules.e, rules.f);
        const double time = t_start + dt;
        events.contact(time, x1, n, vh, v_out);
        detail::start_hop(g, rules, events, x1[0], time, x1[1]);
        vh = v_out;
        contacts = 1;
      } else {
        vh = without_inward_velocity(vh, touch);
      }
    }
  } else {
    double s_a = 0.0;    // fraction of the step at the start of the current chord
    Vec3 xa = x0, wa = v0, xb = x1;
    bool touched = false;
    while (contacts < rules.max_contacts) {
      const BedContact contact = bed.first_contact(xa, xb, r);
      if (!contact.found()) break;
      const double s = s_a + (1.0 - s_a) * contact.tau;
      const Vec3 xc = bed.touching_position(contact, xa + contact.tau * (xb - xa), r);
      const Vec3 w = wa + (s - s_a) * delta;
      const Vec3 &n = contact.normal;
      const double vn = w.dot(n);
      const double time = t_start + s * dt;
      contacts++;
      touched = true;
      Vec3 w_out = rebound(w, n, rules.e, rules.f);
      if (vn < 0.0) {
        // a grain striking two bed grains at once (a pocket) makes no hop between them
        if (g.state == GRAIN_HOPPING && time > g.hop_time) {
          const double x_end = events.unwrapped(xc[0]);
          events.hop(time, g.hop_x, x_end - g.hop_x, g.hop_max, time - g.hop_time);
        }
        events.contact(time, xc, n, w, w_out);
      } else {
        w_out = w;    // held against the bed by the smooth forces within the step
      }
      xa = xc;
      s_a = s;
      if (vn >= 0.0 || rules.f * -vn < events.rest_speed()) {
        // too slow to leave the bed: from now on carried along its surface
        g.state = GRAIN_RESTING;
        wa = w_out - w_out.dot(n) * n;
        xb = xa + dt * (1.0 - s_a) * wa;
        break;
      }
      detail::start_hop(g, rules, events, xc[0], time, xc[1]);
      wa = w_out;
      xb = xa + dt * (1.0 - s_a) * (wa + 0.5 * (1.0 - s_a) * delta);
    }
    if (touched) {
      x1 = xb;
      vh = wa + (0.5 - s_a) * delta;
    }
  }

  // never end a step inside or below the bed: place the grain on its surface (a grain that
  // rested is there already: settle() leaves a settled position as it is, to the bit,
  // since its rounding is far inside the touch tolerance)
  const BedTouch touch = (settled || x1[1] > bed.clear_height(r)) ? BedTouch() : bed.settle(x1, r);
  if (touch.count > 0 && touch.position != x1) {
    if (g.state != GRAIN_RESTING) {
      g.projected = true;
      g.state = GRAIN_RESTING;
    }
    x1 = touch.position;
    vh = without_inward_velocity(vh, touch);
  }
  if (g.state == GRAIN_HOPPING) g.hop_max = std::max(g.hop_max, x1[1] - rules.plane);

  g.x1 = x1;
  g.vh = vh;
  g.moved = true;
  g.contacts = contacts;
}

}    // namespace BEDLOAD

#endif

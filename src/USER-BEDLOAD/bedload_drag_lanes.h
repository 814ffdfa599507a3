/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the two half steps of fix bedload/drag's exponential integrator
   (bedload_kernels.h: relaxed_first_half, relaxed_velocity) for a block of
   kDragLanes grains at a time, one array per component (structure of arrays).

   Why: one grain's step is one long chain of dependent operations (slip speed:
   a square root; the drag law; the exponential or its series; twice in the
   second half, then the particle Reynolds number: a division). Grain by grain,
   the CPU waits on that chain; in blocks, each stage runs for kDragLanes
   independent grains, which it overlaps, in loops the compiler vectorizes.
   Every lane does exactly the arithmetic of the grain-by-grain kernels, in the
   same order, so results are bitwise the same (test_drag_lanes.cpp checks it).

   No LAMMPS headers: the fix gathers its grains into the lanes and the unit
   tests call the same code. C++11.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_DRAG_LANES_H
#define BEDLOAD_DRAG_LANES_H

#include "bedload_kernels.h"

#include <cmath>

namespace BEDLOAD {

constexpr int kDragLanes = 8;    // grains per block: enough independent chains to overlap

// One block of grains. Inputs: diameter, mass, accel (first the force of the other
// styles; inertia_lanes() makes it the acceleration from every force but drag, and
// fills inv_inertia, 1/(m + C_M rho V), and weight), u (velocity at the start of the half
// step), flow (at the grain centre). The half steps write their results next to them.
struct DragLanes {
  double diameter[kDragLanes];
  double mass[kDragLanes];
  double inv_inertia[kDragLanes];
  double accel[3][kDragLanes];
  double weight[3][kDragLanes];    // submerged weight (force), with WEIGHT only
  double u[3][kDragLanes];
  double flow[3][kDragLanes];
  // first half: displacement over h, velocity after h/2 (in u)
  double dx[3][kDragLanes];
  // second half: the drag coefficient beta of the new velocity (in u) and the slip speed
  // |U - u| after the step
  double beta[kDragLanes];
  double slip_speed[kDragLanes];
};

// The per-grain terms of Eq. 1 for lanes [0, n), as the grain-by-grain loops had them:
// 1/(m + C_M rho V), with WEIGHT the submerged weight (m - rho V) g, and the acceleration
// (f + weight) / (m + C_M rho V) in place of the force f
template <bool WEIGHT>
BEDLOAD_ALWAYS_INLINE void inertia_lanes(DragLanes &g, const FluidInertia &fluid,
                                         const Vec3 &weight_accel, int n)
{
  for (int l = 0; l < n; l++) {
    const double d = g.diameter[l];
    g.inv_inertia[l] = 1.0 / inertial_mass(g.mass[l], d, fluid);
    const double submerged = WEIGHT ? submerged_mass(g.mass[l], d, fluid) : 0.0;
    for (int k = 0; k < 3; k++) {
      if (WEIGHT) {
        g.weight[k][l] = submerged * weight_accel[k];
        g.accel[k][l] += g.weight[k][l];
      }
      g.accel[k][l] *= g.inv_inertia[l];
    }
  }
}

// phi1(z) of lanes [0, n): the series everywhere (a loop the compiler vectorizes), then
// the exponential where z >= 1e-2 (or NaN), as phi1() chooses
BEDLOAD_ALWAYS_INLINE void phi1_lanes(const double *z, double *phi, int n)
{
  for (int l = 0; l < n; l++) phi[l] = phi1_series(z[l]);
  for (int l = 0; l < n; l++)
    if (!(z[l] < 1.0e-2)) phi[l] = phi1_exponential(z[l]);
}

// |U - u| of lanes [0, n), summed as Vec3::norm() sums: (x^2 + y^2) + z^2
BEDLOAD_ALWAYS_INLINE void slip_speed_lanes(const double (&flow)[3][kDragLanes],
                                            const double (&u)[3][kDragLanes], double *speed, int n)
{
  for (int l = 0; l < n; l++) {
    const double sx = flow[0][l] - u[0][l], sy = flow[1][l] - u[1][l], sz = flow[2][l] - u[2][l];
    speed[l] = std::sqrt(sx * sx + sy * sy + sz * sz);
  }
}

// lambda = beta(|U - u|) / M of lanes [0, n); zero without drag (DRAGS false)
template <bool DRAGS, class Law>
BEDLOAD_ALWAYS_INLINE void relaxation_rate_lanes(const DragLanes &g,
                                                 const double (&u)[3][kDragLanes], const Law &law,
                                                 double *beta, double *lambda, int n)
{
  if (!DRAGS) {
    for (int l = 0; l < n; l++) beta[l] = lambda[l] = 0.0;
    return;
  }
  double speed[kDragLanes];
  slip_speed_lanes(g.flow, u, speed, n);
  for (int l = 0; l < n; l++) {
    beta[l] = law.beta(speed[l], g.diameter[l]);
    lambda[l] = beta[l] * g.inv_inertia[l];
  }
}

// relaxed_velocity() of lanes [0, n) from g.u over h with rates lambda, into `out` (which
// may be g.u: each lane reads its own values before it writes them)
BEDLOAD_ALWAYS_INLINE void relaxed_velocity_lanes(const DragLanes &g, const double *lambda,
                                                  double h, double (&out)[3][kDragLanes], int n)
{
  double z[kDragLanes], phi[kDragLanes];
  for (int l = 0; l < n; l++) z[l] = lambda[l] * h;
  phi1_lanes(z, phi, n);
  for (int l = 0; l < n; l++) {
    const double kick = h * phi[l];
    for (int k = 0; k < 3; k++)
      out[k][l] = g.u[k][l] + kick * (g.accel[k][l] + lambda[l] * (g.flow[k][l] - g.u[k][l]));
  }
}

// relaxed_first_half() of lanes [0, n): g.dx gets the displacement over h, g.u the
// velocity after h/2
template <bool DRAGS, class Law>
BEDLOAD_ALWAYS_INLINE void first_half_lanes(DragLanes &g, const Law &law, double h, int n)
{
  double beta[kDragLanes], lambda[kDragLanes], phi1_half[kDragLanes], phi2_full[kDragLanes];
  relaxation_rate_lanes<DRAGS>(g, g.u, law, beta, lambda, n);
  // phi1_half_phi2(lambda h): both series below 1e-2, one exponential above
  for (int l = 0; l < n; l++) {
    const double z = lambda[l] * h;
    phi1_half[l] = phi1_series(0.5 * z);
    phi2_full[l] = phi2_series(z);
  }
  for (int l = 0; l < n; l++) {
    const double z = lambda[l] * h;
    if (!(z < 1.0e-2)) phi1_half_phi2_exponential(z, phi1_half[l], phi2_full[l]);
  }
  for (int l = 0; l < n; l++) {
    const double move = h * h * phi2_full[l], kick = 0.5 * h * phi1_half[l];
    for (int k = 0; k < 3; k++) {
      const double forcing = g.accel[k][l] + lambda[l] * (g.flow[k][l] - g.u[k][l]);
      g.dx[k][l] = g.u[k][l] * h + move * forcing;
      g.u[k][l] = g.u[k][l] + kick * forcing;
    }
  }
}

// The second half of lanes [0, n) from the velocity after h/2 (g.u): with drag, the
// predictor pass and the final pass of relaxed_velocity(), each with the drag of the
// velocity before it; without, u + h a. g.u gets the new velocity, g.beta its drag
// coefficient (0 without drag), g.slip_speed |U - u| after the step.
template <bool DRAGS, class Law>
BEDLOAD_ALWAYS_INLINE void second_half_lanes(DragLanes &g, const Law &law, double h, int n)
{
  if (DRAGS) {
    double lambda[kDragLanes];
    double predicted[3][kDragLanes];
    relaxation_rate_lanes<true>(g, g.u, law, g.beta, lambda, n);
    relaxed_velocity_lanes(g, lambda, h, predicted, n);
    relaxation_rate_lanes<true>(g, predicted, law, g.beta, lambda, n);
    relaxed_velocity_lanes(g, lambda, h, g.u, n);
  } else {
    for (int l = 0; l < n; l++) {
      g.beta[l] = 0.0;
      for (int k = 0; k < 3; k++) g.u[k][l] = g.u[k][l] + h * g.accel[k][l];
    }
  }
  slip_speed_lanes(g.flow, g.u, g.slip_speed, n);
}

}    // namespace BEDLOAD

#endif

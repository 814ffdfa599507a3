/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.

   Physics kernels: small, stateless, inline functions shared by the styles
   and by the C++ unit tests. No LAMMPS headers here, so the tests and the
   styles call exactly the same code. Units are whatever the input script
   uses (CGS in the reference cases: cm, g, s).
------------------------------------------------------------------------- */

#ifndef BEDLOAD_KERNELS_H
#define BEDLOAD_KERNELS_H

#include <Eigen/Core>
#include <cmath>

// Inlines a per-grain helper into its loop (GCC and Clang would otherwise keep some of
// them as calls in the shared library, at a few dozen instructions per grain).
#if defined(__GNUC__)
#define BEDLOAD_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define BEDLOAD_ALWAYS_INLINE inline
#endif

namespace BEDLOAD {

using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------
// Sphere geometry (doc/model.md, Eq. 1: A2 = pi/4, A3 = pi/6)
// ---------------------------------------------------------------------

inline double sphere_volume(double diameter)
{
  return kPi / 6.0 * diameter * diameter * diameter;
}

inline double sphere_projected_area(double diameter)
{
  return 0.25 * kPi * diameter * diameter;
}

// ---------------------------------------------------------------------
// Inertia of a grain in the fluid (doc/model.md, Eq. 1): the fluid's properties as fix
// bedload/drag folds them once per run, and the one inertial mass every style accelerates
// grains with, m + C_M rho V (so a collision shares out the same mass the drag relaxes)
// ---------------------------------------------------------------------

struct FluidInertia {
  double rho = 0.0;                      // fluid density (mass/length^3)
  double added_mass_coeff = 0.0;         // C_M (dimensionless)
  double gravity = 0.0;                  // g of the submerged weight, 0 when it is off
  double added_mass_per_d3 = 0.0;        // C_M rho pi/6 (mass/length^3)
  double displaced_mass_per_d3 = 0.0;    // rho pi/6 (mass/length^3)
};

inline FluidInertia fluid_inertia(double rho, double added_mass_coeff, double gravity)
{
  FluidInertia fluid;
  fluid.rho = rho;
  fluid.added_mass_coeff = added_mass_coeff;
  fluid.gravity = gravity;
  fluid.added_mass_per_d3 = added_mass_coeff * rho * (kPi / 6.0);
  fluid.displaced_mass_per_d3 = rho * (kPi / 6.0);
  return fluid;
}

// m + C_M rho pi d^3 / 6 (mass)
BEDLOAD_ALWAYS_INLINE double inertial_mass(double mass, double diameter, const FluidInertia &fluid)
{
  return mass + fluid.added_mass_per_d3 * (diameter * diameter * diameter);
}

// (m - rho pi d^3 / 6), the mass that the submerged weight pulls on (mass)
BEDLOAD_ALWAYS_INLINE double submerged_mass(double mass, double diameter, const FluidInertia &fluid)
{
  return mass - fluid.displaced_mass_per_d3 * (diameter * diameter * diameter);
}

// ---------------------------------------------------------------------
// Drag law (doc/model.md, Eq. 2): C_D = cd_inf + c_re / Re, Re = d |w| / nu
// ---------------------------------------------------------------------

struct DragLaw {
  double cd_inf = 0.4;    // Newton-regime drag coefficient (dimensionless)
  double c_re = 24.0;     // Stokes coefficient: C_D -> c_re / Re as Re -> 0
};

inline double particle_reynolds(double slip_speed, double diameter, double nu)
{
  return diameter * slip_speed / nu;
}

inline double drag_coefficient_cd(double reynolds, const DragLaw &law)
{
  return law.cd_inf + law.c_re / reynolds;
}

// Drag force per unit slip velocity (mass/time): F_drag = beta * (U - u_p), with
// beta = 0.5 rho (pi/4) d^2 C_D |w|, written as C_D |w| = cd_inf |w| + c_re nu / d so that
// it stays finite at Re -> 0. The fluid's and the law's constants fold into two numbers
// (once per run in loops over grains): beta = d (d per_speed_d2 |w| + constant_d).
struct DragBetaCoeffs {
  double per_speed_d2 = 0.0;    // 0.5 rho (pi/4) cd_inf (mass/length^4)
  double constant_d = 0.0;      // 0.5 rho (pi/4) c_re nu (mass/(length time))
};

inline DragBetaCoeffs drag_beta_coeffs(double rho_fluid, double nu, const DragLaw &law)
{
  DragBetaCoeffs c;
  c.per_speed_d2 = 0.5 * rho_fluid * 0.25 * kPi * law.cd_inf;
  c.constant_d = 0.5 * rho_fluid * 0.25 * kPi * law.c_re * nu;
  return c;
}

BEDLOAD_ALWAYS_INLINE double drag_beta(double slip_speed, double diameter, const DragBetaCoeffs &c)
{
  return diameter * (diameter * c.per_speed_d2 * slip_speed + c.constant_d);
}

inline double drag_beta(double slip_speed, double diameter, double rho_fluid, double nu,
                        const DragLaw &law)
{
  return drag_beta(slip_speed, diameter, drag_beta_coeffs(rho_fluid, nu, law));
}

inline Vec3 drag_force(const Vec3 &slip, double diameter, double rho_fluid, double nu,
                       const DragLaw &law)
{
  return drag_beta(slip.norm(), diameter, rho_fluid, nu, law) * slip;
}

// ---------------------------------------------------------------------
// Mean-flow profile (doc/model.md, section 1): logarithmic law over a rough bed
// ---------------------------------------------------------------------

struct LogLaw {
  double ustar = 0.0;    // shear velocity u* (length/time)
  double kappa = 0.4;    // von Karman constant
  double ks = 1.0;       // equivalent sand roughness k_s (length)
  double datum = 0.0;    // height of the mean bed plane y = 0 (length)
};

// U(y) = (u*/kappa) ln(30 (y - datum) / k_s) above y - datum = k_s/30, zero below; with
// u*/kappa given (scale, folded once per run by a loop over grains: one division less
// per grain) or computed here.
BEDLOAD_ALWAYS_INLINE double log_law_velocity(double height, const LogLaw &law, double scale)
{
  const double above_bed = height - law.datum;
  if (above_bed * 30.0 <= law.ks) return 0.0;
  return scale * std::log(30.0 * above_bed / law.ks);
}

BEDLOAD_ALWAYS_INLINE double log_law_velocity(double height, const LogLaw &law)
{
  return log_law_velocity(height, law, law.ustar / law.kappa);
}

// ---------------------------------------------------------------------
// Exponential integrator for du/dt = a + lambda (U - u), with a (acceleration from
// every force but drag), lambda = beta / M (1/time) and U frozen over the interval.
// Exact for constant a, lambda, U, so stable for any lambda * dt (stiff drag).
// ---------------------------------------------------------------------

// phi1(z) = (1 - exp(-z)) / z,  phi2(z) = (z - 1 + exp(-z)) / z^2; series below 1e-2
// because both forms cancel there (error of the truncated series < 1e-16). The last
// coefficients multiply (a division would sit on every grain's critical path); that
// rounds the last term differently, far below one rounding of the sum.
BEDLOAD_ALWAYS_INLINE double phi1_series(double z)
{
  return 1.0 + z * (-0.5 + z * (1.0 / 6 + z * (-1.0 / 24 + z * (1.0 / 120 - z * (1.0 / 720)))));
}

BEDLOAD_ALWAYS_INLINE double phi2_series(double z)
{
  return 0.5 +
      z * (-1.0 / 6 + z * (1.0 / 24 + z * (-1.0 / 120 + z * (1.0 / 720 - z * (1.0 / 5040)))));
}

// the exponential form of phi1, for z >= 1e-2
BEDLOAD_ALWAYS_INLINE double phi1_exponential(double z)
{
  return -std::expm1(-z) / z;
}

BEDLOAD_ALWAYS_INLINE double phi1(double z)
{
  if (z < 1.0e-2) return phi1_series(z);
  return phi1_exponential(z);
}

BEDLOAD_ALWAYS_INLINE double phi2(double z)
{
  if (z < 1.0e-2) return phi2_series(z);
  return (z + std::expm1(-z)) / (z * z);
}

// Velocity after time h: u(h) = u0 + h phi1(lambda h) (a + lambda (U - u0)).
BEDLOAD_ALWAYS_INLINE Vec3 relaxed_velocity(const Vec3 &u0, const Vec3 &accel, const Vec3 &flow,
                                            double lambda, double h)
{
  return u0 + (h * phi1(lambda * h)) * (accel + lambda * (flow - u0));
}

// Spin drag (fix bedload/drag keyword 'spin stokes'): Stokes' torque on a sphere of
// diameter d spinning at omega in fluid that rotates at Omega (half its vorticity),
// -pi rho nu d^3 (omega - Omega) (Lamb 1932, art. 334; rotational Reynolds numbers
// omega d^2 / (4 nu) up to about 10), over the grain's own moment of inertia m d^2 / 10
// (the fluid adds none to a sphere's): the spin's relaxation rate (1/time), so that
// relaxed_velocity() integrates the spin with any torque exactly over a step.
BEDLOAD_ALWAYS_INLINE double stokes_spin_rate(double mass, double diameter, double rho, double nu)
{
  return 10.0 * kPi * rho * nu * diameter / mass;
}

// Displacement over time h: x(h) - x0 = u0 h + h^2 phi2(lambda h) (a + lambda (U - u0)).
inline Vec3 relaxed_displacement(const Vec3 &u0, const Vec3 &accel, const Vec3 &flow, double lambda,
                                 double h)
{
  return u0 * h + (h * h * phi2(lambda * h)) * (accel + lambda * (flow - u0));
}

// phi1(z/2) and phi2(z) together, for the first half of a step (velocity after h/2,
// displacement after h): one exponential, since exp(-z) = exp(-z/2)^2, so
// expm1(-z) = e (2 + e) with e = expm1(-z/2) (no cancellation: 2 + e lies in (1, 2]).
BEDLOAD_ALWAYS_INLINE void phi1_half_phi2_exponential(double z, double &phi1_half,
                                                      double &phi2_full)
{
  const double e = std::expm1(-0.5 * z);
  phi1_half = -2.0 * e / z;
  phi2_full = (z + e * (2.0 + e)) / (z * z);
}

BEDLOAD_ALWAYS_INLINE void phi1_half_phi2(double z, double &phi1_half, double &phi2_full)
{
  if (z < 1.0e-2) {
    phi1_half = phi1(0.5 * z);
    phi2_full = phi2(z);
    return;
  }
  phi1_half_phi2_exponential(z, phi1_half, phi2_full);
}

// The first half of a velocity-Verlet step in one pass: the displacement over h and the
// velocity after h/2 (relaxed_displacement(.., h) and relaxed_velocity(.., h/2)), sharing
// the forcing a + lambda (U - u0) and the exponential.
BEDLOAD_ALWAYS_INLINE void relaxed_first_half(const Vec3 &u0, const Vec3 &accel, const Vec3 &flow,
                                              double lambda, double h, Vec3 &displacement,
                                              Vec3 &half_velocity)
{
  double phi1_half, phi2_full;
  phi1_half_phi2(lambda * h, phi1_half, phi2_full);
  const Vec3 forcing = accel + lambda * (flow - u0);
  displacement = u0 * h + (h * h * phi2_full) * forcing;
  half_velocity = u0 + (0.5 * h * phi1_half) * forcing;
}

// ---------------------------------------------------------------------
// Rebound at the bed (doc/model.md, Eq. 3): e keeps the tangential part, f reverses and
// reduces the normal one. n is the unit contact normal, from the bed grain's centre to
// the moving grain's centre (or the plane's upward normal).
// ---------------------------------------------------------------------

inline Vec3 rebound(const Vec3 &v, const Vec3 &n, double e, double f)
{
  const double vn = v.dot(n);
  return e * (v - vn * n) - f * vn * n;
}

// The paper's matrix Xi_0 of Eq. 3 for a 2D contact whose rebound plane is inclined at
// alpha to the horizontal (n = (-sin alpha, cos alpha)); used to check rebound().
inline Eigen::Matrix2d rebound_matrix(double alpha, double e, double f)
{
  const double c = std::cos(alpha), s = std::sin(alpha);
  Eigen::Matrix2d xi;
  xi << e * c * c - f * s * s, (e + f) * c * s, (e + f) * c * s, e * s * s - f * c * c;
  return xi;
}

// ---------------------------------------------------------------------
// Swept contact: the first moment along the chord x0 -> x1 (fraction tau in [0, 1]) at
// which a moving sphere's centre is exactly `reach` (the sum of radii) from `centre`,
// while approaching. Linear interpolation between the step's end points, as in doc/model.md,
// section 3. Returns tau, 0 for a sphere that starts inside and moves deeper, and a
// negative value for no contact.
// ---------------------------------------------------------------------

BEDLOAD_ALWAYS_INLINE double swept_sphere_contact(const Vec3 &x0, const Vec3 &x1,
                                                  const Vec3 &centre, double reach)
{
  const Vec3 path = x1 - x0;
  const Vec3 offset = x0 - centre;
  const double b = offset.dot(path);
  if (b >= 0.0) return -1.0;    // not approaching
  const double gap = offset.squaredNorm() - reach * reach;
  if (gap <= 0.0) return 0.0;    // inside (or touching) at the start and moving deeper
  const double a = path.squaredNorm();
  const double disc = b * b - a * gap;
  if (disc < 0.0) return -1.0;                        // passes by
  const double tau = gap / (-b + std::sqrt(disc));    // smaller root, without cancellation
  return tau <= 1.0 ? tau : -1.0;
}

// The same against a plane: the first tau at which `height` (the centre height minus
// the grain radius) reaches `surface` while descending.
inline double swept_plane_contact(double height0, double height1, double surface)
{
  if (height1 >= height0) return -1.0;    // not descending
  if (height0 <= surface) return 0.0;
  if (height1 > surface) return -1.0;
  return (height0 - surface) / (height0 - height1);
}

// ---------------------------------------------------------------------
// Grain-grain collision (doc/model.md, Eqs. 4-6, vector form): with w = v1 - v2 split along the
// unit normal n (from grain 2 to grain 1) and the contact plane, f_p reverses and reduces
// the normal part of w, e_p keeps the tangential part. Grain 1 takes the share m2/(m1+m2)
// of the change, grain 2 the share m1/(m1+m2): momentum is conserved exactly.
// Returns the change of v1; v2 changes by -(m1/m2) times it.
// ---------------------------------------------------------------------

// The change of the relative velocity w in a collision: -((1 + f_p) w_n n + (1 - e_p) w_t).
BEDLOAD_ALWAYS_INLINE Vec3 collision_dw(const Vec3 &w, const Vec3 &n, double e_p, double f_p)
{
  const double wn = w.dot(n);
  const Vec3 wt = w - wn * n;
  return -((1.0 + f_p) * wn * n + (1.0 - e_p) * wt);
}

// Grain 1's share of the change of w, m2 / (m1 + m2); a frozen grain (infinite mass, never
// moved: pair bedload/restitution's keyword frozen) takes none, its partner all of it.
BEDLOAD_ALWAYS_INLINE double collision_share(double m1, double m2, bool frozen1, bool frozen2)
{
  if (frozen2) return 1.0;
  if (frozen1) return 0.0;
  return m2 / (m1 + m2);
}

// The collision of two grains with velocities v1, v2, inertial masses m1, m2 (either
// possibly frozen): the velocity changes dv1, dv2. Momentum m1 dv1 + m2 dv2 = 0 when both
// move. (A pair of frozen grains does not collide: both changes are zero then.)
BEDLOAD_ALWAYS_INLINE void collide(const Vec3 &v1, const Vec3 &v2, const Vec3 &n, double m1,
                                   double m2, bool frozen1, bool frozen2, double e_p, double f_p,
                                   Vec3 &dv1, Vec3 &dv2)
{
  if (frozen1 && frozen2) {
    dv1.setZero();
    dv2.setZero();
    return;
  }
  const Vec3 dw = collision_dw(v1 - v2, n, e_p, f_p);
  const double share1 = collision_share(m1, m2, frozen1, frozen2);
  dv1 = share1 * dw;
  dv2 = -(1.0 - share1) * dw;
}

// The change of v1 alone, from w = v1 - v2 (both grains free); v2 changes by -(m1/m2) times it.
inline Vec3 collision_dv1(const Vec3 &w, const Vec3 &n, double m1, double m2, double e_p,
                          double f_p)
{
  return collision_share(m1, m2, false, false) * collision_dw(w, n, e_p, f_p);
}

// The paper's 4x4 matrix for equal grains (Eq. 4), phi the inclination of the contact
// plane, phi = atan(-(x1 - x2)/(y1 - y2)); used to check collision_dv1().
inline Eigen::Matrix4d collision_matrix(double phi, double e_p, double f_p)
{
  const double c2 = std::cos(phi) * std::cos(phi), s2 = std::sin(phi) * std::sin(phi);
  const double xi1 = (1 + e_p) * c2 + (1 - f_p) * s2, xi2 = (1 - e_p) * c2 + (1 + f_p) * s2;
  const double xi3 = (1 + e_p) * s2 + (1 - f_p) * c2, xi4 = (1 - e_p) * s2 + (1 + f_p) * c2;
  const double lam = (e_p + f_p) * std::cos(phi) * std::sin(phi);
  Eigen::Matrix4d m;
  m << xi1, lam, xi2, -lam, lam, xi3, -lam, xi4, xi2, -lam, xi1, lam, -lam, xi4, lam, xi3;
  return 0.5 * m;
}

}    // namespace BEDLOAD

#endif

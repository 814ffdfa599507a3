/* ----------------------------------------------------------------------
   BEDLOAD: the physics kernels that Python also needs, behind a C interface
   of libbedload.so, so that tests/python/test_physics.py checks
   python/bedload/physics.py against the very functions the styles call
   (not against a second copy of their formulas). No LAMMPS involved.
------------------------------------------------------------------------- */

#include "bedload_bed.h"
#include "bedload_contact.h"
#include "bedload_convergence.h"
#include "bedload_kernels.h"

#include <cstddef>
#include <vector>

namespace {

// the bed row of fix bedload/wall: grain k at (origin + k spacing, plane + heights[k mod n])
BEDLOAD::BedRow bed_row(double origin, double spacing, double plane, double bed_radius,
                        const double *heights, long count)
{
  return {origin, spacing, plane, bed_radius,
          std::vector<double>(heights, heights + (count > 0 ? count : 0))};
}

}    // namespace

extern "C" {

// fix bedload/drag's flow log: U at height y (length/time)
double bedload_kernel_log_law_velocity(double y, double ustar, double kappa, double ks,
                                       double datum)
{
  BEDLOAD::LogLaw law;
  law.ustar = ustar;
  law.kappa = kappa;
  law.ks = ks;
  law.datum = datum;
  return BEDLOAD::log_law_velocity(y, law);
}

// fix bedload/wall's rest auto threshold of a grain of this mass and diameter (length/time)
double bedload_kernel_rest_speed(double mass, double diameter, double rho, double added_mass,
                                 double gravity)
{
  const BEDLOAD::FluidInertia fluid = BEDLOAD::fluid_inertia(rho, added_mass, gravity);
  return BEDLOAD::hop_rest_speed(BEDLOAD::submerged_gravity(mass, diameter, fluid), diameter);
}

// centre height of a grain of radius `radius` touching the bed row from above at x
double bedload_kernel_bed_row_surface(double origin, double spacing, double plane,
                                      double bed_radius, const double *heights, long count,
                                      double x, double radius)
{
  return bed_row(origin, spacing, plane, bed_radius, heights, count).surface(x, radius).height;
}

// centre of bed grain k (any integer: the row is periodic), into xy[0], xy[1]
void bedload_kernel_bed_row_centre(double origin, double spacing, double plane, double bed_radius,
                                   const double *heights, long count, long k, double *xy)
{
  const BEDLOAD::Vec3 c = bed_row(origin, spacing, plane, bed_radius, heights, count).centre(k);
  xy[0] = c[0];
  xy[1] = c[1];
}

// fix bedload/converge's measures of the change between two blocks
double bedload_kernel_pdf_l1_change(const double *a, const double *b, long count)
{
  return BEDLOAD::pdf_l1_change(a, b, static_cast<std::size_t>(count));
}

double bedload_kernel_weighted_profile_change(const double *u_new, const double *u_old,
                                              const double *weight, long count)
{
  return BEDLOAD::weighted_profile_change(u_new, u_old, weight, static_cast<std::size_t>(count));
}
}

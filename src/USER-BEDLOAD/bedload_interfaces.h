/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: how the styles work together without knowing each other. A style
   that offers one of these hands it out through LAMMPS's extract() under the
   name below; a style that needs it asks every fix for that name. No style
   includes another's header or looks another up by its style name, so a
   new bed, a new collision statistic or a new fluid model only has to
   answer the same extract(). No LAMMPS headers.

     extract name        type                 offered by
     "bedload/fluid"     const FluidInertia   fix bedload/drag (bedload_kernels.h)
     "bedload/bed"       BedConstraint        fix bedload/wall
     "bedload/observer"  CollisionObserver    fix bedload/collisions
     "bedload/collider"  (the pair itself)    pair bedload/restitution: it reports its
                                              collisions to a CollisionObserver
     "bedload/contact_solve" const int        pair bedload/restitution with the walton
                                              law (1): it solves every contact, the bed's
                                              too, on the free velocities of the step, and
                                              the integrator then moves the grains with the
                                              post-contact velocities (Moreau-Jean)
------------------------------------------------------------------------- */

#ifndef BEDLOAD_INTERFACES_H
#define BEDLOAD_INTERFACES_H

#include "bedload_bed.h"
#include "bedload_contact_law.h"
#include "bedload_kernels.h"

namespace BEDLOAD {

constexpr const char *kFluidInterface = "bedload/fluid";
constexpr const char *kBedInterface = "bedload/bed";
constexpr const char *kObserverInterface = "bedload/observer";
constexpr const char *kColliderInterface = "bedload/collider";
constexpr const char *kContactSolveInterface = "bedload/contact_solve";

// The bed as a constraint on grains another style moves (atom indices i of local grains).
class BedConstraint {
 public:
  // a grain pushed into the bed is put back on its surface, without velocity into it;
  // true if it was moved or slowed
  virtual bool keep_off_bed(int i) = 0;
  // a grain resting on the bed loses its velocity into the bed, without being moved (a
  // flying grain's is an impact, for the bed's own step); true if it changed
  virtual bool hold_on_bed(int i) = 0;
  // the geometry query of the frictional solve: what of the bed local grain i is within
  // `margin` (length) of, at most max (0: not a grain of the bed's group, or clear of it)
  virtual int bed_near(int i, double margin, BedNear *out, int max) = 0;
  // the contact law of a surface of the bed (BedNear::surface: 0 the bed, fix
  // bedload/wall's keyword contact; 1 its side walls, keyword sides)
  virtual const ContactLaw &bed_contact_law(int surface) const = 0;

 protected:
  // not deleted through the interface (the style that offers it owns itself); non-virtual,
  // so that a style's destructor keeps the exception specification of LAMMPS's Fix (noexcept
  // (false) since 2023)
  ~BedConstraint() = default;
};

// What a collision style reports of the collisions it resolves.
class CollisionObserver {
 public:
  // a collision of local grain i
  virtual void count(int i) = 0;
  // once per binary collision (on the rank of the lower atom ID): grains a and b collide at
  // fraction tau of the step, unit normal n from b to a, velocity changes dva and dvb
  virtual void record(int a, int b, double tau, const Vec3 &n, const Vec3 &dva,
                      const Vec3 &dvb) = 0;
  // a collision resolved together with others (a cluster of the contact solve): only its
  // contact point
  virtual void record_point(const Vec3 &point) = 0;

 protected:
  ~CollisionObserver() = default;    // as BedConstraint's
};

}    // namespace BEDLOAD

#endif

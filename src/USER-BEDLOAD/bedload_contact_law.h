/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: contact laws, one sub-model kind (bedload_submodel.h) shared by
   pair bedload/restitution (grain-grain, per type pair) and fix
   bedload/wall (grain-bed, per bed): keyword `restitution e f` (the seed's
   law, Eqs. 3-4, no spin) or `walton e_n mu beta0` (Walton 1993: normal
   restitution, Coulomb friction, tangential restitution, with rotation).

   One kernel, walton_impulse(), maps a contact (normal, the contact-point
   relative velocity with the spins, inverse masses and inverse moments of
   inertia, lever arms) to the impulse on grain a; apply_contact_impulse()
   turns it into linear and angular velocity changes. No LAMMPS headers.

   Frame: n is the unit normal from b to a; the contact point lies r_a from
   a's centre along -n and r_b from b's along +n. The contact-point relative
   velocity is u = v_a - v_b - (r_a w_a + r_b w_b) x n, u.n < 0 approaching.
   An impulse P on a (and -P on b) changes
     v_a by P / M_a, v_b by -P / M_b, w_a by -(r_a / I_a) n x P, w_b by -(r_b / I_b) n x P,
   so u changes by A P_n n + B P_t with A = 1/M_a + 1/M_b and
   B = A + r_a^2 / I_a + r_b^2 / I_b. M is the inertial mass m + C_M rho V
   (fix bedload/drag), I = (2/5) m r^2 the grain's own: the fluid adds no
   rotational inertia. A partner of infinite mass (the bed, a frozen grain)
   has 1/M = 1/I = 0.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_CONTACT_LAW_H
#define BEDLOAD_CONTACT_LAW_H

#include "bedload_kernels.h"
#include "bedload_submodel.h"

#include <Eigen/Geometry>    // cross product
#include <algorithm>
#include <cmath>
#include <string>

namespace BEDLOAD {

// Moment of inertia of a solid sphere of mass m and radius r (mass length^2).
inline double sphere_inertia(double mass, double radius)
{
  return 0.4 * mass * radius * radius;
}

// ---------------------------------------------------------------------
// The laws as sub-models: keyword, coefficients, ranges (read_coeffs()).
// ---------------------------------------------------------------------

// The seed's law: tangential restitution e, normal restitution f (Eq. 3 at the bed, e_p
// f_p of Eq. 4 between grains), no friction, no spin. Its arithmetic stays the styles'
// own (rebound(), collide()); the struct is what parsing and messages know of it.
struct ContactRestitution {
  double e = 0.0, f = 0.0;
  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {number_coeff("e (tangential restitution)", between(0.0, 1.0)),
                                   number_coeff("f (normal restitution)", between(0.0, 1.0))};
    return {"restitution", 2, coeffs, "e f"};
  }
  static std::string check(const CoeffValues &, const ModelContext &) { return std::string(); }
  static ContactRestitution make(const CoeffValues &values)
  {
    ContactRestitution law;
    law.e = values.number[0];
    law.f = values.number[1];
    return law;
  }
  static const char *citation() { return nullptr; }
};

// Walton's three-parameter law: normal restitution e_n, Coulomb friction mu, tangential
// restitution beta0 (-1: a smooth sphere's tangential motion kept, 0: stopped, 1: reversed).
struct ContactWalton {
  double e_n = 0.0, mu = 0.0, beta0 = 0.0;
  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {
        number_coeff("e_n (normal restitution)", between(0.0, 1.0)),
        number_coeff("mu (friction coefficient)", non_negative()),
        number_coeff("beta0 (tangential restitution)", between(-1.0, 1.0))};
    return {"walton", 3, coeffs, "e_n mu beta0"};
  }
  static std::string check(const CoeffValues &, const ModelContext &) { return std::string(); }
  static ContactWalton make(const CoeffValues &values)
  {
    ContactWalton law;
    law.e_n = values.number[0];
    law.mu = values.number[1];
    law.beta0 = values.number[2];
    return law;
  }
  static const char *citation()
  {
    return "Walton's contact law:\n\n"
           "@incollection{Walton1993,\n"
           " author = {O. R. Walton},\n"
           " title = {Numerical simulation of inelastic, frictional particle-particle "
           "interactions},\n"
           " booktitle = {Particulate Two-Phase Flow},\n"
           " editor = {M. C. Roco},\n"
           " publisher = {Butterworth-Heinemann},\n"
           " pages = {884--911},\n"
           " year = {1993}\n}\n\n";
  }
};

enum ContactLawId { ContactRestitutionId = 0, ContactWaltonId = 1, kNumContactLaws = 2 };

inline const SubModelInfo *contact_laws()
{
  static const SubModelInfo laws[kNumContactLaws] = {ContactRestitution::info(),
                                                     ContactWalton::info()};
  return laws;
}

// A law as the styles keep it per type pair or per bed: which one and its coefficients.
struct ContactLaw {
  int id = ContactRestitutionId;
  ContactRestitution restitution;
  ContactWalton walton;
  bool frictional() const { return id == ContactWaltonId; }
};

// Reads `law_name` and its coefficients from words[0 .. available) for `keyword` (as the
// message names it); returns the problem ("" if none) and the words used in `used`.
inline std::string read_contact_law(const std::string &keyword, const char *const *words,
                                    int available, ContactLaw &law, int &used)
{
  used = 0;
  const SubModelInfo *laws = contact_laws();
  const std::string names = model_names(laws, kNumContactLaws);
  if (available < 1) return "keyword '" + keyword + "' needs a contact law: " + names;
  const int id = find_model(laws, kNumContactLaws, words[0]);
  if (id < 0)
    return "keyword '" + keyword + "' needs a contact law (" + names + "), got '" + words[0] + "'";
  CoeffValues values;
  const std::string full = keyword + " " + laws[id].name;
  std::string problem = read_coeffs(full, laws[id], words + 1, available - 1, values);
  if (!problem.empty()) return problem;
  law.id = id;
  if (id == ContactWaltonId)
    law.walton = ContactWalton::make(values);
  else
    law.restitution = ContactRestitution::make(values);
  used = 1 + laws[id].num_coeffs;
  return std::string();
}

// ---------------------------------------------------------------------
// Kinematics of a contact between two spheres (or a sphere and the bed).
// ---------------------------------------------------------------------

// What the contact needs of its two bodies: inverse inertial masses, inverse moments of
// inertia (0 for a partner of infinite mass), lever arms (centre to contact point).
struct ContactBodies {
  double inv_mass_a = 0.0, inv_mass_b = 0.0;
  double inv_inertia_a = 0.0, inv_inertia_b = 0.0;
  double lever_a = 0.0, lever_b = 0.0;
  // A: normal compliance of the pair (1/mass)
  double normal_compliance() const { return inv_mass_a + inv_mass_b; }
  // B: tangential compliance, with the spins (1/mass)
  double tangential_compliance() const
  {
    return inv_mass_a + inv_mass_b + lever_a * lever_a * inv_inertia_a +
        lever_b * lever_b * inv_inertia_b;
  }
};

// Contact-point relative velocity u = v_a - v_b - (r_a w_a + r_b w_b) x n.
BEDLOAD_ALWAYS_INLINE Vec3 contact_velocity(const Vec3 &n, const Vec3 &va, const Vec3 &wa,
                                            const Vec3 &vb, const Vec3 &wb,
                                            const ContactBodies &bodies)
{
  return va - vb - (bodies.lever_a * wa + bodies.lever_b * wb).cross(n);
}

// Velocity changes of both bodies from the impulse P on a (-P on b).
BEDLOAD_ALWAYS_INLINE void apply_contact_impulse(const Vec3 &n, const Vec3 &impulse,
                                                 const ContactBodies &bodies, Vec3 &dva, Vec3 &dwa,
                                                 Vec3 &dvb, Vec3 &dwb)
{
  const Vec3 torque_dir = n.cross(impulse);
  dva = bodies.inv_mass_a * impulse;
  dvb = -bodies.inv_mass_b * impulse;
  dwa = -(bodies.lever_a * bodies.inv_inertia_a) * torque_dir;
  dwb = -(bodies.lever_b * bodies.inv_inertia_b) * torque_dir;
}

// ---------------------------------------------------------------------
// Walton's law for one binary impact (FLUME.md's section 1 in the package's doc page):
// normal u_n' = -e_n u_n; tangential u_t' = -beta u_t with
// beta = min(beta0, -1 + mu (1 + e_n) (B/A) |u_n| / |u_t|): near-normal impacts stick
// (beta0), glancing ones slide throughout (|P_t| = mu P_n, opposite to u_t). A contact that
// separates (u_n >= 0) takes no impulse. Returns the impulse on a (mass velocity).
// ---------------------------------------------------------------------

BEDLOAD_ALWAYS_INLINE Vec3 walton_impulse(const Vec3 &n, const Vec3 &u, const ContactBodies &bodies,
                                          const ContactWalton &law)
{
  const double un = u.dot(n);
  if (un >= 0.0) return Vec3::Zero();
  const double a = bodies.normal_compliance(), b = bodies.tangential_compliance();
  if (a <= 0.0) return Vec3::Zero();    // two bodies of infinite mass
  const double pn = -(1.0 + law.e_n) * un / a;
  const Vec3 ut = u - un * n;
  Vec3 pt = (-(1.0 + law.beta0) / b) * ut;    // sticking: u_t' = -beta0 u_t
  const double limit = law.mu * pn, size = pt.norm();
  if (size > limit) pt *= limit / size;    // sliding: on the Coulomb cone, opposed to u_t
  return pn * n + pt;
}

// Walton's beta0 that gives, for a sticking impact of a grain without spin, the seed's
// change of the centres' tangential relative velocity by the factor e (Eqs. 3-4): B/A
// (1 - e) - 1; (5 - 7e)/2 for a grain on the bed without added mass (B/A = 7/2).
inline double seed_beta0(double e, const ContactBodies &bodies)
{
  const double a = bodies.normal_compliance();
  return a > 0.0 ? bodies.tangential_compliance() / a * (1.0 - e) - 1.0 : 0.0;
}

}    // namespace BEDLOAD

#endif

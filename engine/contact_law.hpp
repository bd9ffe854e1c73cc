#pragma once
// The contact law of the paper (Eq. 1, after Cundall and Strack 1979), one pure function used for
// bead-bead and bead-vane contacts alike (SPEC §3):
//
//   N = Kn dn + bn d(dn)/dt        linear spring and dashpot on the overlap dn
//                                   (the paper's "- bn dn_dot" with dn_dot the normal relative
//                                   velocity, positive when the surfaces separate)
//   T = -min(Kt |dt|, mu N) dt/|dt> tangential spring on the accumulated tangential
//                                   displacement dt, Coulomb-limited; at the limit dt is cut
//                                   back to mu N / Kt. No tangential dashpot. N <= 0 gives T = 0.
//
// The caller carries the spring dt from the previous step into the current tangent plane (the
// rotation of the contact plane); this function adds the increment u_t * dt_step.
#include <algorithm>
#include <cmath>

#include "vec3.hpp"

namespace vanedem {

struct ContactParams {
  double kn;  // N/m
  double kt;  // N/m
  double bn;  // N s/m
  double mu;  // Coulomb friction coefficient
  bool clamp_normal;  // N = max(N, 0)
};

struct ContactState {
  double overlap;      // m, > 0
  Vec3 normal;         // unit, from the other body towards this bead
  Vec3 rel_velocity;   // m/s, velocity of this bead's contact point minus the other body's
  Vec3 spring;         // m, accumulated tangential displacement, in the current tangent plane
};

struct ContactForce {
  Vec3 force;             // N, on this bead (the other body gets -force)
  Vec3 spring;            // m, the new accumulated tangential displacement
  double normal;          // N, signed N (after clamping)
  double tangential;      // N, |T|
  bool sliding;           // at the Coulomb limit
  double friction_loss;   // J, energy lost by Coulomb sliding this step
  double damping_loss;    // J, work of the dashpot this step
  double elastic_energy;  // J, 1/2 Kn dn^2 + 1/2 Kt |dt|^2 after the step
};

inline ContactForce contact_force(const ContactParams& p, const ContactState& c, double dt) {
  ContactForce out;
  const Vec3& n = c.normal;
  const double un = c.rel_velocity.dot(n);      // > 0: separating
  const double overlap_rate = -un;              // d(dn)/dt
  const double spring_force = p.kn * c.overlap;
  double normal = spring_force + p.bn * overlap_rate;
  if (p.clamp_normal && normal < 0.0) normal = 0.0;
  out.normal = normal;
  // Work done against the dashpot part of the normal force (a loss, >= 0 when unclamped).
  out.damping_loss = (normal - spring_force) * overlap_rate * dt;

  const Vec3 ut = c.rel_velocity - un * n;
  const Vec3 trial = c.spring + ut * dt;
  const double trial_len = trial.norm();
  const double limit = p.mu * std::max(normal, 0.0);  // N, largest |T|
  // At the limit the spring is cut back to mu N / Kt. The loss is Eq. 10's T x (increment of
  // sliding displacement) = mu N (|trial| - |cut|); when N <= 0 the spring is let go and the
  // energy it held is lost with it. (Written with selects rather than branches: whether a contact
  // slides is unpredictable, and a mispredicted branch waits for the square root.)
  out.sliding = p.kt * trial_len > limit;
  const double cut_len = limit / p.kt;
  const double scale = out.sliding ? (trial_len > 0.0 ? cut_len / trial_len : 0.0) : 1.0;
  out.spring = trial * scale;
  const double slide_loss = limit > 0.0 ? limit * (trial_len - cut_len) : 0.5 * p.kt * c.spring.squaredNorm();
  out.friction_loss = out.sliding ? slide_loss : 0.0;
  out.tangential = out.sliding ? limit : p.kt * trial_len;  // |T| = Kt |spring|
  out.force = normal * n - p.kt * out.spring;
  out.elastic_energy = 0.5 * p.kn * c.overlap * c.overlap + 0.5 * p.kt * out.spring.squaredNorm();
  return out;
}

// The bead-bead rule for carrying a spring into a new contact plane: project it on the plane
// normal to n and restore its length (SPEC §3).
inline Vec3 carry_spring_to_plane(const Vec3& spring, const Vec3& n) {
  const double len2 = spring.squaredNorm();
  if (len2 == 0.0) return spring;
  Vec3 projected = spring - spring.dot(n) * n;
  const double plen2 = projected.squaredNorm();
  if (plen2 == 0.0) return Vec3::Zero();
  return projected * std::sqrt(len2 / plen2);
}

}  // namespace vanedem

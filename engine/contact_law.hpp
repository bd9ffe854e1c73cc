#pragma once
// The contact law of the paper (Eq. 1, after Cundall and Strack 1979), one pure function used for
// bead-bead, bead-vane and bead-disc contacts alike (SPEC §3):
//
//   N = Kn dn + bn d(dn)/dt        linear spring and dashpot on the overlap dn
//                                   (the paper's "- bn dn_dot" with dn_dot the normal relative
//                                   velocity, positive when the surfaces separate)
//   T = -min(Kt |dt|, mu N) dt/|dt| tangential spring on the accumulated tangential
//                                   displacement dt, Coulomb-limited; at the limit dt is cut
//                                   back to mu N / Kt. No tangential dashpot. N <= 0 gives T = 0
//                                   (with friction_when_pulling, the limit is mu |N|: LAMMPS' and
//                                   LIGGGHTS' rule, for comparing with them; not SPEC's).
//
// Time discretisation (docs/time-step.md). The force is evaluated at the end of a step, t_{n+1},
// where Velocity Verlet knows the positions exactly and the velocities at the half step:
// - the dashpot sees the overlap rate at t_{n+1}, from the velocities predicted there
//   (v_{n+1/2} + (dt/2) F_n/m, second order);
// - the spring accumulates the slip of the contact point over the step, u_t(t_{n+1/2}) dt, the
//   midpoint rule, so that a stuck contact's spring follows the beads' relative displacement to
//   second order and the spring is not damped by the scheme (with the slip velocity at the end
//   of the step, the spring would lead the displacement by (dt/2) u_t: a tangential dashpot
//   Kt dt / 2 that the model does not have);
// - a contact that begins or ends inside a step gets the impulse of the part of the step it
//   lasts (partial_step.hpp).
// The caller carries the spring from the previous step into the current tangent plane (the
// rotation of the contact plane) and gives the slip; this function adds them.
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
  // The Coulomb limit of a contact whose dashpot pulls (N < 0): false, SPEC §3, 0 (T = 0);
  // true, mu |N|, as LAMMPS' gran/hooke/history and wall/gran and LIGGGHTS' tangential history
  // do (docs/performance.md, "Where the other codes differ").
  bool friction_when_pulling = false;
};

struct ContactState {
  double overlap;       // m, > 0
  Vec3 normal;          // unit, from the other body towards this bead
  double overlap_rate;  // m/s, d(overlap)/dt (> 0 approaching) at the evaluation
  Vec3 slip;            // m, tangential displacement of this bead's contact point relative to the
                        // other body's since the last evaluation, in the plane normal to `normal`
  Vec3 spring;          // m, the accumulated tangential displacement of the last evaluation,
                        // carried into the current tangent plane (zero for a new contact)
};

struct ContactForce {
  Vec3 force;             // N, on this bead (the other body gets -force)
  Vec3 spring;            // m, the new accumulated tangential displacement
  double normal;          // N, signed N (after clamping)
  double tangential;      // N, |T|
  bool sliding;           // at the Coulomb limit
  double friction_loss;   // J, lost by Coulomb sliding since the last evaluation (see below)
  double damping_force;   // N, the dashpot part of N, N - Kn dn
  double damping_power;   // W, its power on the overlap rate given, (N - Kn dn) d(dn)/dt
  double elastic_energy;  // J, 1/2 Kn dn^2 + 1/2 Kt |dt|^2 now
};

// The normal force, signed, clamped at 0 if the law says so.
inline double normal_force(const ContactParams& p, double overlap, double overlap_rate) {
  const double normal = p.kn * overlap + p.bn * overlap_rate;
  return p.clamp_normal ? std::max(normal, 0.0) : normal;
}

// The tangential spring dt's force, T = -Kt dt, and its energy, 1/2 Kt |dt|^2: the law's own
// (contact_force), and those of a spring released or read from a contact's record.
inline Vec3 spring_force(const ContactParams& p, const Vec3& spring) { return -p.kt * spring; }
inline double spring_energy(const ContactParams& p, const Vec3& spring) { return 0.5 * p.kt * spring.squaredNorm(); }

// The Coulomb limit, the largest |T| (N): mu N when the contact presses, 0 when its dashpot pulls
// (N <= 0), or mu |N| then with friction_when_pulling.
inline double coulomb_limit(const ContactParams& p, double normal) {
  return p.mu * (p.friction_when_pulling ? std::fabs(normal) : std::max(normal, 0.0));
}

inline ContactForce contact_force(const ContactParams& p, const ContactState& c) {
  ContactForce out;
  const Vec3& n = c.normal;
  const double normal_spring = p.kn * c.overlap;  // N, Kn dn
  const double normal = normal_force(p, c.overlap, c.overlap_rate);
  out.normal = normal;
  out.damping_force = normal - normal_spring;
  out.damping_power = out.damping_force * c.overlap_rate;

  const Vec3 trial = c.spring + c.slip;
  const double trial_len = trial.norm();
  const double limit = coulomb_limit(p, normal);  // N, largest |T|
  // At the limit the spring is cut back to mu N / Kt (let go when N <= 0, unless
  // friction_when_pulling). (Written with selects rather than branches: whether a contact slides
  // is unpredictable, and a mispredicted branch waits for the square root.)
  out.sliding = p.kt * trial_len > limit;
  const double cut_len = limit / p.kt;
  const double scale = out.sliding ? (trial_len > 0.0 ? cut_len / trial_len : 0.0) : 1.0;
  out.spring = trial * scale;
  // The loss is the work of the tangential force on the slip minus the change of the spring's
  // energy, with the force taken as the mean of its values at the two evaluations (the
  // trapezoidal rule, as Velocity Verlet applies it): Kt (s_old + s_new)/2 . (trial - s_new).
  // It is zero while the contact sticks (trial = s_new), mu N times the sliding displacement
  // while it slides steadily, and the spring's whole energy when it is let go.
  // (With s_new = scale trial: Kt (1 - scale) (s_old . trial + scale |trial|^2) / 2.)
  out.friction_loss = 0.5 * p.kt * (1.0 - scale) * (c.spring.dot(trial) + scale * trial_len * trial_len);
  out.tangential = out.sliding ? limit : p.kt * trial_len;  // |T| = Kt |spring|
  out.force = normal * n + spring_force(p, out.spring);
  out.elastic_energy = 0.5 * p.kn * c.overlap * c.overlap + 0.5 * p.kt * scale * scale * trial_len * trial_len;
  return out;
}

// The bead-bead rule for carrying a spring into a new contact plane: project it on the plane
// normal to n and restore its length (SPEC §3). The length is restored by the factor
// 1 / sqrt(1 - e), e = (s.n)^2 / |s|^2, the square of the sine of the angle the plane turned
// through since the last evaluation: a few 1e-7 in a step, so that 1 + e/2 + 3e^2/8 gives it to
// rounding (its error, 5e^3/16, is below 1e-17 for e < 1e-6); the square root only past that.
inline Vec3 carry_spring_to_plane(const Vec3& spring, const Vec3& n) {
  const double len2 = spring.squaredNorm();
  if (len2 == 0.0) return spring;
  const double along = spring.dot(n);
  const Vec3 projected = spring - along * n;
  const double e = along * along / len2;
  if (e < 1e-6) return projected * (1.0 + e * (0.5 + 0.375 * e));
  const double plen2 = projected.squaredNorm();
  if (plen2 == 0.0) return Vec3::Zero();
  return projected * std::sqrt(len2 / plen2);
}

}  // namespace vanedem

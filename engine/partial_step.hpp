#pragma once
// When inside a time step a contact began or ended, and the impulse of the part of the step it
// lasted (docs/time-step.md).
//
// A contact is on while each of a few margins is >= 0 (m or m^2: the overlap, and for a wall the
// distances to its edges). The force evaluations see the margins at the ends of a step, t_n and
// t_{n+1}; each margin is taken as linear in time between them (its error is second order in dt,
// and so is the instant found). Velocity Verlet's kick gives the force of the evaluation next to
// that step for half a step on that side, where the impulse should be that of the part in
// contact, by the trapezoidal rule between the force at the evaluation and at the instant:
//   onset at t* in (t_n, t_{n+1}]:   (t_{n+1} - t*) (F(t*) + F_{n+1}) / 2  instead of (dt/2) F_{n+1}
//   release at t* in (t_m, t_{m+1}]: (t* - t_m) (F_m + F(t*)) / 2          instead of (dt/2) F_m
// At an onset where the overlap begins, F(t*) is the dashpot's bn d(dn)/dt alone (dn = 0, no
// spring yet); at a release where it ends, the dashpot's pull (T = 0 as N <= 0). Without this,
// the force's jump at either instant makes the impulse err by up to (dt/2) bn v, first order in
// dt, and the restitution depends on where in a step the contact begins and ends. The
// difference is applied with the closing half kick of the step, as an impulse (N s); the same
// rule gives the powers' share (J), for the energy ledger.
#include <array>
#include <cmath>
#include <cstddef>

#include "contact_law.hpp"

namespace vanedem {

// The instant a set of margins crossed zero inside a step: `fraction` of the step from its start
// (0 to 1), and which margin crossed (the one that decides, when several did; the count of
// margins when none did, as when a contact's record and its margins disagree by a rounding).
struct Crossing {
  double fraction = 0.0;
  std::size_t margin = 0;
};

// The contact ended: every margin >= 0 at the start (`before`), some < 0 at the end (`after`);
// it ended when the first of those crossed.
template <std::size_t N>
Crossing ended(const std::array<double, N>& before, const std::array<double, N>& after) {
  Crossing c{1.0, N};
  for (std::size_t k = 0; k < N; ++k)
    if (after[k] < 0.0) {
      const double f = before[k] > 0.0 ? before[k] / (before[k] - after[k]) : 0.0;
      if (f < c.fraction) c = {f, k};
    }
  return c;
}

// The contact began: some margin < 0 at the start, every one >= 0 at the end; it began when the
// last of those crossed.
template <std::size_t N>
Crossing began(const std::array<double, N>& before, const std::array<double, N>& after) {
  Crossing c{0.0, N};
  for (std::size_t k = 0; k < N; ++k)
    if (before[k] < 0.0) {
      const double f = after[k] > 0.0 ? before[k] / (before[k] - after[k]) : 1.0;
      if (f > c.fraction) c = {f, k};
    }
  return c;
}

// The correction to the closing half kick (see the top of this file). `in_contact`: s, the part
// of the step in contact; `at_event`: the force (or power) at the instant the contact began or
// ended; `at_evaluation`: at the evaluation next to it; `half_step`: dt/2.
template <class T>
T partial_step_correction(double in_contact, const T& at_event, const T& at_evaluation, double half_step) {
  return 0.5 * in_contact * (at_event + at_evaluation) - half_step * at_evaluation;
}

// The spring reaching the Coulomb limit inside a step (docs/time-step.md). Over a step the
// trapezoid of the two evaluations' tangential forces, T_n and T_{n+1}, is the kicks' impulse;
// exact while the contact sticks (T grows linearly with the slip) or slides (T follows the
// limit, linear in time to second order). When it sticks at t_n and slides at t_{n+1}, T(t)
// has a kink where the spring met the limit, and the trapezoid misses the triangle there: up
// to (span/2) times the limit, first order in dt whenever Kt |slip| over a step exceeds mu N
// (at the default dt from slip speeds of about 0.2 m/s). This returns the impulse to add (N s):
// the exact one, the spring's force -Kt (s_n + slip (t - t_n) / span) until the instant
// t_n + f span where |s_n + f slip| = limit / Kt, the evaluation's force T_{n+1} after it, less
// the trapezoid (span/2) (-Kt s_n + T_{n+1}). `spring_before` (m): s_n carried into the plane
// of now, zero for a contact that began in the step; `slip` (m): the slip over the part of the
// step in contact, `span` (s) long; `tangential` (N): T_{n+1}, at the limit `limit` (N). The
// limit is taken as constant over the step: its change adds a second-order error.
inline Vec3 stick_to_slip_impulse(const ContactParams& law, const Vec3& spring_before, const Vec3& slip, double span,
                                  const Vec3& tangential, double limit) {
  const double reach = limit / law.kt;  // m, the spring's length at the limit
  const double a = slip.squaredNorm(), b = spring_before.dot(slip), c = spring_before.squaredNorm() - reach * reach;
  if (!(a > 0.0) || !(c < 0.0)) return Vec3::Zero();
  const double f = (-b + std::sqrt(b * b - a * c)) / a;  // the root in (0, ...): c < 0
  if (!(f < 1.0)) return Vec3::Zero();  // (met at the evaluation, to rounding: nothing missed)
  return span * (-law.kt * (spring_before * (f - 0.5) + (0.5 * f * f) * slip) + (0.5 - f) * tangential);
}

// The tangential force at the instant a contact's overlap ended (N): the law's with the overlap
// at zero, the normal force the dashpot's pull. Under SPEC's rule that is 0 (N < 0); with
// friction_when_pulling the spring, carried on by the slip since the last evaluation, capped at
// mu |N|, so that T's jump to 0 at the release is where the partial step puts it.
inline Vec3 released_tangential(const ContactParams& law, const Vec3& n, double rate, const Vec3& slip, const Vec3& spring) {
  if (!law.friction_when_pulling) return Vec3::Zero();
  return spring_force(law, contact_force(law, {0.0, n, rate, slip, spring}).spring);
}

}  // namespace vanedem

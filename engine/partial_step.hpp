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
#include <cstddef>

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

}  // namespace vanedem

// Head-on impacts, bead-bead and bead-vane: the restitution coefficient equals e and the contact
// lasts pi / omega_d, omega_d = sqrt(Kn/m* - (bn/2m*)^2), with m* = m/2 (pair) or m (vane):
// the damped linear oscillator of SPEC §3, solved by hand.
//
// The dashpot makes the normal force of Eq. 1 jump, from 0 to bn v_in when the surfaces meet and
// from -bn v_out to 0 when they part, each somewhere inside a time step. The engine gives a
// contact that begins or ends inside a step the impulse of the part it lasts
// (engine/partial_step.hpp), so that e is second order in dt whatever the phase of the onset in
// its step: here e is checked over 32 phases, at the default dt and at steps around it, and its
// error's order of convergence is measured.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "helpers.hpp"
#include "simulation.hpp"

using namespace vanedem;

namespace {

struct Impact {
  double restitution;  // - (normal relative velocity after) / (before)
  double duration;     // s, time with overlap > 0, gap crossings interpolated linearly
};

// Runs until the bodies have separated and are 0.01 R apart; gap(sim) is the surface separation
// (m), speed(sim) the normal approach speed (m/s, > 0 when approaching).
template <class Gap, class Speed>
Impact collide(Simulation& sim, Gap gap, Speed speed) {
  const double v_before = speed(sim), R = sim.params().radius;
  double t_in = -1, t_out = -1;
  double g_prev = gap(sim), t_prev = sim.time();
  while (t_out < 0 || gap(sim) < 0.01 * R) {
    sim.step();
    const double g = gap(sim);
    if (t_in < 0 && g_prev >= 0 && g < 0) t_in = t_prev + (sim.time() - t_prev) * g_prev / (g_prev - g);
    if (t_in >= 0 && t_out < 0 && g_prev < 0 && g >= 0) t_out = t_prev + (sim.time() - t_prev) * g_prev / (g_prev - g);
    g_prev = g;
    t_prev = sim.time();
    if (sim.steps() > 1000000) {
      ADD_FAILURE() << "no separation after 10^6 steps";
      break;
    }
  }
  return {-speed(sim) / v_before, t_out - t_in};
}

double expected_duration(double m_eff, const Params& p) {
  const double bn = normal_damping(m_eff, p.kn, p.restitution);
  return M_PI / std::sqrt(p.kn / m_eff - std::pow(bn / (2 * m_eff), 2));
}

constexpr int kPhases = 32;  // onsets spread evenly over one step

// The impact of two beads at 1 m/s each, the first contact step's onset at `phase` (0 to 1) of
// the step in which the gap closes.
Impact bead_bead(const Params& p, double phase) {
  const double R = p.radius, dt = derive(p).dt, speed = 2.0;  // m/s, relative
  const double gap = 0.1 * R + phase * speed * dt;
  Beads b = test_setup::beads_at({Vec3(0.5, 0.1, 0.0), Vec3(0.5 + 2 * R + gap, 0.1, 0.0)});
  b.velocity[0] = Vec3(1.0, 0, 0);
  b.velocity[1] = Vec3(-1.0, 0, 0);
  Simulation sim(p, b);
  auto distance = [&](const Simulation& s) { return (s.beads().position[1] - s.beads().position[0]).norm() - 2 * R; };
  auto approach = [](const Simulation& s) { return s.beads().velocity[0].x() - s.beads().velocity[1].x(); };
  return collide(sim, distance, approach);
}

// A bead onto the still vane at 1 m/s.
Impact bead_vane(const Params& p, double phase) {
  const double R = p.radius, dt = derive(p).dt, speed = 1.0;
  Beads b = test_setup::beads_at({Vec3(0.5, R + 0.1 * R + phase * speed * dt, 0.0)});
  b.velocity[0] = Vec3(0, -speed, 0);
  Simulation sim(p, b);
  auto distance = [&](const Simulation& s) { return s.beads().position[0].y() - R; };
  auto approach = [](const Simulation& s) { return -s.beads().velocity[0].y(); };
  return collide(sim, distance, approach);
}

// The largest error of e over the onset phases, relative to e; the contact durations checked on
// the way (1 %).
template <class Impact_>
double worst_restitution_error(const Params& p, double m_eff, Impact_ impact) {
  double worst = 0.0;
  for (int k = 0; k < kPhases; ++k) {
    const double phase = (k + 0.5) / kPhases;
    const Impact i = impact(p, phase);
    worst = std::max(worst, std::fabs(i.restitution / p.restitution - 1.0));
    EXPECT_NEAR(i.duration, expected_duration(m_eff, p), 0.01 * expected_duration(m_eff, p))
        << "onset phase " << phase << ", dt = tc * " << p.dt_fraction;
  }
  return worst;
}

}  // namespace

class Restitution : public ::testing::TestWithParam<double> {};

// At the default dt = tc/50, within 1 % of e at every onset phase. For a pair, tc/50 is a whole
// number of steps per contact, so that the release falls at the phase of the onset; dt = tc/47.3
// and tc/53.7 decouple them. (For the vane, m* = m: its contact lasts sqrt(2) tc, 70.7 steps.)
TEST_P(Restitution, WithinOnePercentAtEveryOnsetPhase) {
  Params p = test_setup::quiet_params();
  p.restitution = GetParam();
  const double m = derive(p).mass;
  for (double steps_per_contact : {50.0, 47.3, 53.7}) {
    p.dt_fraction = 1.0 / steps_per_contact;
    EXPECT_LT(worst_restitution_error(p, m / 2, bead_bead), 0.01) << "bead-bead, dt = tc/" << steps_per_contact;
    EXPECT_LT(worst_restitution_error(p, m, bead_vane), 0.01) << "bead-vane, dt = tc/" << steps_per_contact;
  }
}

// The worst error over the phases falls as dt^2: measured order >= 1.8 between tc/25, tc/50 and
// tc/100 (slightly off the whole numbers of steps, as above).
TEST_P(Restitution, SecondOrderInTheTimeStep) {
  Params p = test_setup::quiet_params();
  p.restitution = GetParam();
  const double m = derive(p).mass;
  double pair[3], vane[3];
  const double steps[3] = {25.3, 50.6, 101.2};
  for (int s = 0; s < 3; ++s) {
    p.dt_fraction = 1.0 / steps[s];
    pair[s] = worst_restitution_error(p, m / 2, bead_bead);
    vane[s] = worst_restitution_error(p, m, bead_vane);
  }
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(std::log2(pair[s] / pair[s + 1]), 1.8) << "bead-bead, tc/" << steps[s] << " to tc/" << steps[s + 1];
    EXPECT_GT(std::log2(vane[s] / vane[s + 1]), 1.8) << "bead-vane, tc/" << steps[s] << " to tc/" << steps[s + 1];
  }
}

// The paper's e = 0.2, and two others to show the damping formula holds beyond it.
INSTANTIATE_TEST_SUITE_P(Coefficients, Restitution, ::testing::Values(0.2, 0.5, 0.9));

// An oblique impact on the still vane with the rotations blocked, sliding all through: the
// tangential impulse is mu times the integral of the Coulomb limit over the
// contact, which the damped oscillator gives in closed form. In the normal coordinate d of
// reduced mass m* (m at the vane), N = Kn d + bn d' = -m* d'' is > 0 from the
// onset until t*, where Kn d + bn d' = 0, and < 0 (the dashpot pulls) from t* to the end, so
//   int_0^t* N dt = m* (v0 - d'(t*)),   int_t*^tc N dt = m* (d'(t*) + e v0)  (< 0),
// with d(t) = (v0/wd) e^-gt sin(wd t), g = bn/2m*, wd = sqrt(Kn/m* - g^2), and
// tan(wd t*) = -bn wd / (Kn - bn g). SPEC's rule (T = 0 when N <= 0) takes the first integral
// only; contact.friction_when_pulling (|T| <= mu |N|, LAMMPS and LIGGGHTS) the sum of the first
// and minus the second: at e = 0.2 the pulling part adds 9.4 % to the impulse. (Between two
// beads the slip moves them apart along the contact plane, which turns it: no closed form; the
// pairs' share of the kink's impulse is tested in test_contact_law and the ledger's closure.)
namespace {

constexpr double kSlipSpeed = 20.0;  // m/s, the relative speed of the surfaces along the contact

struct Slide {
  double pressing;  // m/s, mu/m* int N+ dt: the tangential speed lost under SPEC's rule
  double pulling;   // m/s, mu/m* int |N-| dt: what the pulling part adds under the other rule
};

Slide expected_slide(const Params& p, double m, double bn, double mu, double approach) {
  const double kt = derive(p).kt, g = bn / (2 * m), wd = std::sqrt(p.kn / m - g * g);
  const double t_star = (M_PI - std::atan2(bn * wd, p.kn - bn * g)) / wd;
  const double rate = approach * std::exp(-g * t_star) * (std::cos(wd * t_star) - g / wd * std::sin(wd * t_star));
  // The spring starts at zero and reaches mu N after tau, Kt w tau = mu (N0 + N0' tau) with w the
  // slip speed, N0 = bn v0 and N0' = v0 (Kn - bn^2/m*): the impulse falls short of mu int N dt
  // by the triangle mu N0 tau / 2 (0.3 % at the vane).
  const double n0 = bn * approach, n0_rate = approach * (p.kn - bn * bn / m);
  const double tau = mu * n0 / (kt * kSlipSpeed - mu * n0_rate);
  const double stick = 0.5 * mu * n0 * tau / m;
  return {mu * (approach - rate) - stick, -mu * (rate + p.restitution * approach)};
}

// The tangential speed lost, the bead approaching the vane at `approach` m/s and sliding along it
// at kSlipSpeed (fast enough that the spring reaches mu N within the first step).
double vane_slip_loss(const Params& p, double phase, double approach) {
  const double R = p.radius, dt = derive(p).dt;
  Beads b = test_setup::beads_at({Vec3(0.4, R + 0.1 * R + phase * approach * dt, 0.0)});
  b.velocity[0] = Vec3(kSlipSpeed, -approach, 0);
  Simulation sim(p, b);
  collide(sim, [&](const Simulation& s) { return s.beads().position[0].y() - R; },
          [](const Simulation& s) { return -s.beads().velocity[0].y(); });
  return kSlipSpeed - sim.beads().velocity[0].x();
}

// The largest error over 8 onset phases, relative to the expected loss.
template <class Loss>
double worst_slide_error(const Params& p, Loss loss, double approach, double expected) {
  double worst = 0.0;
  for (int k = 0; k < 8; ++k) worst = std::max(worst, std::fabs(loss(p, (k + 0.5) / 8, approach) / expected - 1.0));
  return worst;
}

}  // namespace

// The rule decides: the two expectations are 9.4 % apart, and the engine is within 0.1 % of its
// rule's at the default dt = tc/50 (measured at the vane: 0.032 % under either rule) and within
// 0.01 % at tc/400 (0.003 %). The spring reaches the Coulomb limit inside the first step (at the
// vane Kt w dt = 3.2 N against mu N0 = 0.53 N). Before the kink's impulse (stick_to_slip_impulse,
// partial_step.hpp) and the tangential force at the release under the other codes' rule
// (released_tangential), the errors at the vane were 1.3 % and 1.5 % at tc/50, first order.
TEST(ObliqueImpact, TangentialImpulseFollowsTheCoulombRuleOfAPullingContact) {
  Params p = test_setup::quiet_params();
  p.rotations = false;
  p.mu_wall = 0.3;
  const double approach = 0.5;  // m/s
  const Derived d = derive(p);
  const Slide want = expected_slide(p, d.mass, d.bn_wall, p.mu_wall, approach);
  ASSERT_GT(want.pulling, 0.09 * want.pressing);
  for (bool pulling : {false, true}) {
    p.friction_when_pulling = pulling;
    const char* rule = pulling ? "friction_when_pulling" : "SPEC's rule";
    const double expected = want.pressing + (pulling ? want.pulling : 0.0);
    for (const auto& [fraction, bound] : {std::pair{1.0 / 50, 1e-3}, std::pair{1.0 / 400, 1e-4}}) {
      p.dt_fraction = fraction;
      EXPECT_LT(worst_slide_error(p, vane_slip_loss, approach, expected), bound) << rule << ", dt = tc/" << 1 / fraction;
    }
  }
}

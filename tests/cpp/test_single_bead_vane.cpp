// One bead on the rotating vane, no gravity (SPEC §6; paper refs. 6-8). In the vane frame the
// centrifugal force m Omega^2 x drives it out and the Coriolis force presses it on the vane with
// N = 2 m Omega x_dot. Sliding: m x'' = m Omega^2 x - mu 2 m Omega x', so x ~ exp(lambda Omega t)
// with lambda^2 + 2 mu lambda - 1 = 0, lambda = sqrt(1 + mu^2) - mu, and T/N = mu. Rolling without
// sliding (radial inertia 7/5 m): lambda = sqrt(5/7) and T = (2/7) m Omega^2 x, so
// T/N = 1 / (7 sqrt(5/7)) = 0.169; a free bead rolls for mu above that value. With rotations
// blocked it slides at every mu.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "helpers.hpp"
#include "simulation.hpp"

using namespace vanedem;

namespace {

struct Growth {
  double lambda;            // d ln x / d(Omega t), least-squares over the window
  double friction_ratio;    // mean T/N over the window
  double sliding_ratio;     // mean |x_dot + R (w_z - Omega)| / |x_dot| over the window (SPEC Eq. 8)
};

Growth run_single_bead(double mu, bool rotations, double dt_fraction = 0.02) {
  Params p = test_setup::quiet_params();
  p.rpm = 500;
  p.mu_wall = mu;
  p.rotations = rotations;
  p.dt_fraction = dt_fraction;
  const Derived d = derive(p);
  const double x0 = 0.02;  // m: from rest, x = x0 cosh(lambda Omega t) + ..., exponential well before x = 0.4 m
  Beads b = test_setup::beads_at({Vec3(x0, p.radius, 0.0)});
  // At rest in the vane frame: moving and spinning with the vane.
  b.velocity[0] = Vec3(0, d.omega * x0, 0);
  b.spin[0] = rotations ? Vec3(0, 0, d.omega) : Vec3::Zero();
  Simulation sim(p, b);
  std::vector<double> s, y;
  double ratio = 0, sliding = 0;
  int contacts = 0;
  while (true) {
    sim.step();
    const TurningFrame frame = sim.vane().frame(sim.time());
    const Vec3& position = sim.beads().position[0];
    const double x = frame.to_local(position).x();
    if (x > 0.9) break;
    if (x > 0.4) {
      s.push_back(d.omega * sim.time());
      y.push_back(std::log(x));
      // radial velocity relative to the vane: the lab velocity minus Omega z x r, along the vane
      const Vec3 v = sim.beads().velocity[0] - Vec3(-d.omega * position.y(), d.omega * position.x(), 0.0);
      const double radial = v.dot(frame.radial);
      sliding += std::fabs(radial + p.radius * (sim.beads().spin[0].z() - d.omega)) / std::fabs(radial);
      const WallContact& c = sim.vane_contact(0);
      if (c.touching && c.normal > 0) {
        ratio += c.tangential / c.normal;
        ++contacts;
      }
    }
  }
  const double n = static_cast<double>(s.size());
  double ms = 0, my = 0;
  for (std::size_t k = 0; k < s.size(); ++k) ms += s[k] / n, my += y[k] / n;
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < s.size(); ++k) sxy += (s[k] - ms) * (y[k] - my), sxx += (s[k] - ms) * (s[k] - ms);
  return {sxy / sxx, ratio / contacts, sliding / n};
}

const double kRollingLambda = std::sqrt(5.0 / 7.0);
const double kRollingRatio = 1.0 / (7.0 * std::sqrt(5.0 / 7.0));
double sliding_lambda(double mu) { return std::sqrt(1 + mu * mu) - mu; }

}  // namespace

TEST(SingleBeadOnVane, SlidesBelowTheCriticalFriction) {
  const double mu = 0.1;
  const Growth g = run_single_bead(mu, true);
  EXPECT_NEAR(g.lambda, sliding_lambda(mu), 0.01 * sliding_lambda(mu));
  EXPECT_NEAR(g.friction_ratio, mu, 0.01 * mu);
}

TEST(SingleBeadOnVane, RollsAboveTheCriticalFriction) {
  for (double mu : {0.3, 0.5}) {
    const Growth g = run_single_bead(mu, true);
    EXPECT_NEAR(g.lambda, kRollingLambda, 0.01 * kRollingLambda) << "mu = " << mu;
    EXPECT_NEAR(g.friction_ratio, kRollingRatio, 0.01 * kRollingRatio) << "mu = " << mu;
  }
}

TEST(SingleBeadOnVane, BlockedRotationsSlideAtEveryFriction) {
  for (double mu : {0.1, 0.5}) {
    const Growth g = run_single_bead(mu, false);
    EXPECT_NEAR(g.lambda, sliding_lambda(mu), 0.01 * sliding_lambda(mu)) << "mu = " << mu;
    EXPECT_NEAR(g.friction_ratio, mu, 0.01 * mu) << "mu = " << mu;
  }
}

// The time step: the bead's motion is slow (1/Omega = 19 ms against dt = 2.6 us), so that lambda
// does not depend on dt to 1e-6 from tc/5 to tc/40, sliding and rolling. What does depend on it is
// the contact's fast motion: the tangential spring of the rolling bead rings (the model has no
// tangential dashpot), and its sliding ratio, the contact point's slip over its speed, converges
// with order >= 1.8 (docs/time-step.md).
TEST(SingleBeadOnVane, ConvergesInTheTimeStep) {
  for (double mu : {0.1, 0.8}) {
    const Growth coarse = run_single_bead(mu, true, 0.2), fine = run_single_bead(mu, true, 0.025);
    EXPECT_NEAR(coarse.lambda, fine.lambda, 1e-6 * fine.lambda) << "mu = " << mu;
  }
  const Growth g5 = run_single_bead(0.8, true, 0.2), g10 = run_single_bead(0.8, true, 0.1),
               g20 = run_single_bead(0.8, true, 0.05);
  const double order = std::log2((g10.sliding_ratio - g5.sliding_ratio) / (g20.sliding_ratio - g10.sliding_ratio));
  EXPECT_GT(order, 1.8) << "Rs at tc/5, tc/10, tc/20: " << g5.sliding_ratio << ", " << g10.sliding_ratio << ", "
                        << g20.sliding_ratio;
}

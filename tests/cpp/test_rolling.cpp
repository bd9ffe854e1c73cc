// A bead launched without spin along a static wall that gravity presses it on slides, is
// decelerated by friction mu m g, spins up by the torque mu m g R, and ends rolling without
// sliding at 5/7 of its launch speed (v = v0 - mu g t, R w = (5/2) mu g t, equal at t = 2 v0 / (7 mu g)).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "simulation.hpp"

using namespace vanedem;

class Rolling : public ::testing::TestWithParam<double> {};

TEST_P(Rolling, FiveSeventhsOfLaunchSpeed) {
  Params p = test_setup::quiet_params();
  p.mu_wall = GetParam();
  p.g = {0.0, -9.81, 0.0};  // presses the bead on the vane (y = 0 plane)
  const double R = p.radius, v0 = 1.0, g = 9.81;
  const Derived d = derive(p);
  // Start at rest on the wall at the static overlap m g / Kn.
  Beads b = test_setup::beads_at({Vec3(0.2, R - d.mass * g / p.kn, 0.0)});
  b.velocity[0] = Vec3(v0, 0, 0);
  Simulation sim(p, b);
  const double t_roll = 2 * v0 / (7 * p.mu_wall * g);
  double sum = 0;
  int n = 0;
  while (sim.time() < 1.5 * t_roll) {
    sim.step();
    if (sim.time() > 1.2 * t_roll) {  // the tangential spring rings a little: average
      sum += sim.beads().velocity[0].x();
      ++n;
    }
  }
  const double v_end = sum / n;
  EXPECT_NEAR(v_end, 5.0 / 7.0 * v0, 0.002 * v0);
  // Rolling without sliding: the contact point is at rest, v = -R w_z.
  const double slip = sim.beads().velocity[0].x() + R * sim.beads().spin[0].z();
  EXPECT_LT(std::fabs(slip), 0.01 * v0);
}

INSTANTIATE_TEST_SUITE_P(Friction, Rolling, ::testing::Values(0.2, 0.5));

// Bead-vane contacts opening and closing, step by step, against the geometry of the beads alone:
// the engine keeps the contacts of the last force evaluation in a list per vane and finds the
// contacts that opened by comparing it with the new one. Here every bead's contact is checked
// at every step against whether its centre lies within R of the vane's plane, on its pushing
// side and over the rectangle; and the energy of the springs let go when contacts open is
// checked against the springs the contacts held the step before, with the work their force did
// until the instant the contact opened (engine/partial_step.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "helpers.hpp"
#include "simulation.hpp"
#include "threads.hpp"

using namespace vanedem;

namespace {

// Beads overlapping a still vane (the plane y = 0, normal +y), each by its own depth, sliding along
// it and moving off it, so that the contacts open one after the other. They are
// 0.01 m apart: no bead-bead contacts. Elastic contacts (e = 1: no dashpot, so N = Kn overlap > 0
// while they touch) and friction high enough that a contact slides only as it is about to open:
// on the steps where none slides, the only friction loss is that of the springs let go. Each
// held (1/2) Kt |s|^2 at the last evaluation, and its force -Kt s went on working on the slip
// of the contact point for the part f of the step until the overlap ended (f from the overlap,
// linear in time: (R - y_before) / (y_after - y_before)): by the trapezoidal rule between that
// force and zero, (1/2) f dt Kt s . u, u the bead's velocity along the vane over the step. Spins
// are blocked, so that u is the bead's own velocity, (x_after - x_before) / dt in the plane.
void check_contacts_open_one_by_one(int threads) {
  Params p = test_setup::quiet_params();
  p.restitution = 1.0;
  p.mu_wall = 10.0;
  p.rotations = false;
  const double R = p.radius;
  const int n = 12;
  Beads b;
  for (int k = 0; k < n; ++k) {
    const double z = (k == n - 1) ? p.vane_z_max + 0.5 * R : 0.0;  // the last one is over the top edge
    // overlaps of 0.1 % to 1.2 % of R, all moving off at 0.05 m/s: the deeper, the later they open
    b.position.push_back(Vec3(0.1 + 0.01 * k, (1.0 - 0.001 * (k + 1)) * R, z));
    b.velocity.push_back(Vec3(0.02, 0.05, -0.01));  // m/s: along, off and down the vane
    b.spin.push_back(Vec3::Zero());
  }
  Simulation sim(p, b, threads);
  const Derived d = derive(p);
  const Vane& vane = sim.vane();
  std::vector<Vec3> spring_before(n), position_before(n);
  std::vector<bool> touching_before(n);
  int opened = 0, checked = 0;
  double released_total = 0.0;
  for (int step = 0; step < 4000; ++step) {
    for (int k = 0; k < n; ++k) {
      spring_before[k] = sim.vane_contact(k).spring;
      position_before[k] = sim.beads().position[k];
      touching_before[k] = sim.vane_contact(k).touching;
    }
    sim.step();
    std::vector<int> expected_on_vane;
    double released = 0.0;  // J
    for (int k = 0; k < n; ++k) {
      const Vec3& x = sim.beads().position[k];  // the vane does not turn: lab frame = vane frame
      const bool touches = x.y() >= 0.0 && x.y() < R && x.x() >= 0.0 && x.x() <= vane.length &&
                           x.z() >= vane.z_min && x.z() <= vane.z_max;
      const WallContact& c = sim.vane_contact(k);
      ASSERT_EQ(c.touching, touches) << "bead " << k << ", step " << step;
      if (touches) expected_on_vane.push_back(k);
      if (touching_before[k] && !touches) {
        ++opened;
        const Vec3& s = spring_before[k];
        const Vec3 u = (x - position_before[k]) / d.dt;
        const double f = (R - position_before[k].y()) / (x.y() - position_before[k].y());
        released += 0.5 * d.kt * s.squaredNorm() + 0.5 * f * d.dt * d.kt * s.dot(Vec3(u.x(), 0.0, u.z()));
        EXPECT_EQ(c.spring, Vec3::Zero()) << "bead " << k;
        EXPECT_EQ(c.normal, 0.0) << "bead " << k;
        EXPECT_EQ(c.tangential, 0.0) << "bead " << k;
      }
      if (touches) EXPECT_GT(c.spring.norm(), 0.0) << "bead " << k << ", step " << step;
    }
    ASSERT_EQ(sim.beads_on_vane0(), expected_on_vane) << "step " << step;
    // A contact about to open carries almost no load, and its spring may reach the Coulomb
    // limit and slide, a loss of its own: the ledger is checked on the steps where no contact
    // is at the limit |T| = mu N.
    bool sliding = false;
    for (int k : expected_on_vane) {
      const WallContact& c = sim.vane_contact(k);
      sliding = sliding || c.tangential >= (1.0 - 1e-9) * p.mu_wall * c.normal;
    }
    if (!sliding) {
      EXPECT_NEAR(sim.tally().kind[kBeadVane].friction, released, 1e-9 * released + 1e-30) << "step " << step;
      if (released > 0.0) ++checked;
    }
    released_total += released;
  }
  EXPECT_EQ(opened, n - 1);  // every bead but the one over the edge, each once
  EXPECT_GE(checked, 5);     // steps on which contacts opened and the loss was checked
  EXPECT_GT(released_total, 0.0);
  EXPECT_TRUE(sim.beads_on_vane0().empty());
}

}  // namespace

TEST(VaneContacts, OpenOneByOneAndLetTheirSpringsGo) { check_contacts_open_one_by_one(1); }

TEST(VaneContacts, OpenOneByOneOnTwoThreads) {
  if (kMaxThreads < 2) GTEST_SKIP() << "built without OpenMP";
  check_contacts_open_one_by_one(2);  // two ranges of beads, each with its part of the list
}

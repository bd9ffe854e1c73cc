// The spreader beyond the paper: exit velocities at the vane tip, several vanes, a pitched vane, the
// disc. Expected values from the mechanics written out in each test.
#include <gtest/gtest.h>

#include <cmath>

#include "config.hpp"
#include "helpers.hpp"
#include "packing.hpp"
#include "recorder.hpp"
#include "simulation.hpp"

using namespace vanedem;

namespace {

// Runs until the first bead has left the vanes; returns the recorder.
Recorder run_to_exit(Simulation& sim) {
  Recorder rec(sim, MeasurementParams{});
  rec.observe(sim);
  while (rec.beads_left() == 0 && sim.time() < 1.0) {
    sim.step();
    rec.observe(sim);
  }
  return rec;
}

// A bead at rest in the frame of the vane, on its pushing side at radius x0, ahead of vane k.
Beads bead_on_vane(const Params& p, int k, double x0) {
  const Vane vane{derive(p).omega, p.length, p.vane_z_min, p.vane_z_max, static_cast<int>(p.vane_count), 0.0};
  const TurningFrame f = vane.blade(k, 0.0);
  Beads b = test_setup::beads_at({f.to_lab(Vec3(x0, p.radius, 0.0))});
  b.velocity[0] = vane.velocity_at(b.position[0]);
  b.spin[0] = Vec3(0, 0, derive(p).omega);
  return b;
}

}  // namespace

// Frictionless vane, no gravity: in the turning frame the bead keeps the Jacobi integral
// x_dot^2 - Omega^2 x^2, so it leaves the tip with radial speed Omega sqrt(Lp^2 - x0^2), and it
// turns with the tip: tangential speed Omega Lp (the centre sits R off the vane's plane, which
// changes the tangential speed by Omega R x_dot / (Omega Lp) ~ R/Lp = 0.3 %).
TEST(Spreader, FrictionlessExitVelocity) {
  Params p = test_setup::quiet_params();
  p.rpm = 500;
  p.mu_wall = 0.0;
  const double x0 = 0.3, omega = derive(p).omega, L = p.length;
  Simulation sim(p, bead_on_vane(p, 0, x0));
  const Recorder rec = run_to_exit(sim);
  const Exits& e = rec.exits();
  ASSERT_EQ(e.through_tip[0], 1);
  const double vr = e.velocity[0], vt = e.velocity[1], vz = e.velocity[2];
  EXPECT_NEAR(vr, omega * std::sqrt(L * L - x0 * x0), 1e-3 * omega * L);
  EXPECT_NEAR(vt, omega * L, 5e-3 * omega * L);
  EXPECT_NEAR(vz, 0.0, 1e-9);
  EXPECT_NEAR(e.angle[0], std::atan2(vt, vr), 1e-12);
}

// Four vanes: by symmetry a bead ahead of vane 2 leaves exactly as one ahead of vane 0, turned by
// half a turn, at the same time.
TEST(Spreader, SeveralVanesActAlike) {
  Params p = test_setup::quiet_params();
  p.rpm = 500;
  p.vane_count = 4;
  Simulation a(p, bead_on_vane(p, 0, 0.2)), b(p, bead_on_vane(p, 2, 0.2));
  const Recorder ra = run_to_exit(a), rb = run_to_exit(b);
  EXPECT_EQ(a.steps(), b.steps());
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(ra.exits().velocity[c], rb.exits().velocity[c], 1e-9);
  EXPECT_NEAR(ra.exits().position[0], -rb.exits().position[0], 1e-9);  // half a turn apart
  EXPECT_NEAR(ra.exits().position[1], -rb.exits().position[1], 1e-9);
}

// A static vane pitched by alpha faces partly upwards: under gravity a bead on it slides down its
// plane with acceleration g (cos alpha - mu sin alpha) (rotations blocked: no rolling) and is held
// by N = m g sin alpha.
TEST(Spreader, PitchedVaneIsAnIncline) {
  Params p = test_setup::quiet_params();
  p.pitch_deg = 30;
  p.g = {0.0, 0.0, -9.81};
  p.mu_wall = 0.2;
  p.rotations = false;
  const double alpha = M_PI / 6, g = 9.81;
  const Derived d = derive(p);
  const Vane vane{0.0, p.length, p.vane_z_min, p.vane_z_max, 1, alpha, std::cos(alpha)};
  const TurningFrame f = vane.blade(0, 0.0);
  const double overlap = d.mass * g * std::sin(alpha) / p.kn;  // static overlap under N
  Beads b = test_setup::beads_at({f.to_lab(Vec3(0.5, p.radius - overlap, 0.0))});
  Simulation sim(p, b);
  const double t_end = 0.1;
  while (sim.time() < t_end - 0.5 * d.dt) sim.step();
  const Vec3 q = f.to_local(sim.beads().position[0]);
  const double a = g * (std::cos(alpha) - p.mu_wall * std::sin(alpha));
  EXPECT_NEAR(q.z(), -0.5 * a * sim.time() * sim.time(), 1e-3 * 0.5 * a * t_end * t_end);
  EXPECT_NEAR(sim.vane_contact(0).normal, d.mass * g * std::sin(alpha), 1e-3 * d.mass * g);
  EXPECT_NEAR(sim.vane_contact(0).tangential, p.mu_wall * d.mass * g * std::sin(alpha), 1e-3 * d.mass * g);
}

// On the disc as on the vane: a bead launched without spin on a static disc ends rolling at 5/7
// of its launch speed.
TEST(Spreader, BeadRollsOnTheDisc) {
  Params p = test_setup::quiet_params();
  p.disc_enabled = true;
  p.disc_z = 0.0;
  p.g = {0.0, 0.0, -9.81};
  p.vane_z_min = 0.5;  // the vane out of the way (above the bead)
  p.vane_z_max = 0.6;
  const double R = p.radius, v0 = 1.0, g = 9.81;
  Beads b = test_setup::beads_at({Vec3(0.3, 0.1, R - derive(p).mass * g / p.kn)});
  b.velocity[0] = Vec3(v0, 0, 0);
  Simulation sim(p, b);
  const double t_roll = 2 * v0 / (7 * p.mu_disc * g);
  double sum = 0;
  int n = 0;
  while (sim.time() < 1.5 * t_roll) {
    sim.step();
    if (sim.time() > 1.2 * t_roll) sum += sim.beads().velocity[0].x(), ++n;
  }
  EXPECT_NEAR(sum / n, 5.0 / 7.0 * v0, 0.002 * v0);
  EXPECT_TRUE(sim.disc_contact(0).touching);
}

// The energy ledger holds with two vanes and the disc, the disc's work counted, run until every
// bead has left (as the paper run of test_energy_ledger.cpp).
TEST(Spreader, LedgerWithDiscAndTwoVanes) {
  const Experiment ex = load_experiment(
      VANEDEM_SOURCE_DIR "/experiments/paper.toml",
      {"particles.count=400", "vane.count=2", "disc.enabled=true", "disc.z=0.0", "output.snapshot_interval=0"});
  Simulation sim(ex.params, initial_beads(ex.params));
  Recorder rec(sim, ex.params);
  rec.observe(sim);
  long long disc_contacts = 0;
  while (rec.beads_left() < 400 && sim.time() < 0.5) {
    sim.step();
    rec.observe(sim);
    for (std::size_t k = 0; k < 400; ++k) disc_contacts += sim.disc_contact(k).touching ? 1 : 0;
  }
  rec.finish(sim);
  const auto& c = rec.series().columns;
  const std::size_t last = rec.series().rows - 1;
  const double work = c.at("W_vane")[last] + c.at("W_disc")[last] + c.at("W_gravity")[last];
  const double energy = c.at("E_trans")[last] - c.at("E_trans")[0] + c.at("E_rot")[last] - c.at("E_rot")[0] +
                        c.at("E_elastic")[last] + c.at("E_friction")[last] + c.at("E_damping")[last];
  EXPECT_GT(disc_contacts, 100000);  // the lowest beads ride on the disc for thousands of steps
  EXPECT_NE(c.at("W_disc")[last], 0.0);
  EXPECT_LT(std::fabs(work - energy), 1e-4 * work);
}

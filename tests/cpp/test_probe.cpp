// The probe's effective friction (SPEC §4, Eq. 7): Sum|T| / Sum N over the pressing bead-vane
// contacts (N > 0) in the probe box. Each pressing contact has |T| <= mu N (the Coulomb limit,
// SPEC §3), so the ratio is <= mu, and = mu when every contact slides. A contact whose dashpot
// pulls (N <= 0) carries T = 0: counted, it would lower Sum N and could lift the ratio above mu;
// the ratio over every contact is kept as a second series, and differs.
#include <gtest/gtest.h>

#include <vector>

#include "config.hpp"
#include "helpers.hpp"
#include "packing.hpp"
#include "probe.hpp"
#include "recorder.hpp"
#include "simulation.hpp"

using namespace vanedem;

// The paper's flow with rotations blocked at mu = 0.8, 0.04 s: at every step and over the run,
// Sum|T| <= mu Sum N over the pressing contacts; some contacts in the probe pull (N <= 0), so that
// the ratio over all contacts is larger.
TEST(Probe, EffectiveFrictionOverPressingContactsNeverExceedsMu) {
  const double mu = 0.8;
  const Experiment ex = load_experiment(VANEDEM_SOURCE_DIR "/experiments/paper.toml",
                                        {"contact.mu_wall=0.8", "run.rotations=false", "output.snapshot_interval=0"});
  Simulation sim(ex.params, initial_beads(ex.params));
  Recorder rec(sim, ex.params);
  rec.observe(sim);
  long long pulling = 0, pressing = 0;
  while (sim.time() < 0.04) {
    sim.step();
    rec.observe(sim);
    const ProbeReading r = read_probe(sim, ex.params);
    ASSERT_LE(r.sum_tangential, mu * r.sum_normal * (1 + 1e-12)) << "step " << sim.steps();
    pressing += r.contacts;
    pulling += r.contacts_all - r.contacts;
  }
  ASSERT_GT(pressing, 10000);  // contact-steps: the probe was well fed
  EXPECT_GT(pulling, 0);
  EXPECT_LE(rec.mu_eff_mean(), mu);
  EXPECT_GT(rec.mu_eff_all_mean(), rec.mu_eff_mean());
}

// One bead sliding along the turning vane through the probe, rotations blocked (it slides at
// every mu: tests/cpp/test_single_bead_vane.cpp), no gravity: the ratio is mu, to rounding.
TEST(Probe, SlidingContactGivesMu) {
  Params p = test_setup::quiet_params();
  p.rpm = 500;
  p.mu_wall = 0.8;
  p.rotations = false;
  const Derived d = derive(p);
  const double x0 = 0.02, z = 10 * p.radius;  // m: in the probe's height range [3 R, 23 R]
  Beads b = test_setup::beads_at({Vec3(x0, p.radius, z)});
  b.velocity[0] = Vec3(0, d.omega * x0, 0);  // at rest in the vane frame
  Simulation sim(p, b);
  Recorder rec(sim, p);
  rec.observe(sim);
  long long contacts = 0;
  while (sim.vane().frame(sim.time()).to_local(sim.beads().position[0]).x() < 0.2) {  // past the probe's 0.18 m
    sim.step();
    rec.observe(sim);
    contacts += read_probe(sim, p).contacts;
  }
  ASSERT_GT(contacts, 100);
  EXPECT_NEAR(rec.mu_eff_mean(), p.mu_wall, 1e-12);
  EXPECT_NEAR(rec.mu_eff_all_mean(), p.mu_wall, 1e-12);  // the sliding bead never pulls
}

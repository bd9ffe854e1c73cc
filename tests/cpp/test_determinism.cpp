// The same experiment and seed give identical series, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "packing.hpp"
#include "recorder.hpp"
#include "simulation.hpp"
#include "threads.hpp"

using namespace vanedem;

namespace {
Series run_once(const Params& p, int threads = 1) {
  Simulation sim(p, initial_beads(p), threads);
  Recorder rec(sim, p);
  rec.observe(sim);
  while (sim.time() < p.duration) {
    sim.step();
    rec.observe(sim);
  }
  rec.finish(sim);
  return rec.series();
}
}  // namespace

TEST(Determinism, SameSeedSameSeriesBitForBit) {
  Params p;
  p.count = 400;
  p.duration = 0.01;  // s: the impact and the start of the flow
  p.snapshot_interval = 0;
  const Series a = run_once(p), b = run_once(p);
  ASSERT_EQ(a.rows, b.rows);
  for (const auto& [name, column] : a.columns) {
    const auto& other = b.columns.at(name);
    ASSERT_EQ(column.size(), other.size());
    EXPECT_EQ(0, std::memcmp(column.data(), other.data(), column.size() * sizeof(double))) << name;
  }
  EXPECT_EQ(a.pp_contacts, b.pp_contacts);
  EXPECT_GT(a.columns.at("W_vane").back(), 0.0);  // something happened
}

// Threads (OpenMP builds) share out the beads but must not change the physics: the forces of one
// evaluation are those of one thread up to the order of summation (round-off), and the same
// threads give the same run bit for bit. (The energy balance with threads: test_energy_ledger.)
class Threads : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kMaxThreads < 3) GTEST_SKIP() << "this build has no OpenMP";
  }
};

TEST_F(Threads, SameForcesAsOneThreadUpToRoundOff) {
  Params p;  // the paper's 1500 beads, a few hundred steps into the impact: many contacts
  p.snapshot_interval = 0;
  Simulation one(p, initial_beads(p), 1), three(p, initial_beads(p), 3);
  for (int k = 0; k < 3000; ++k) {
    one.step();
    three.step();
  }
  ASSERT_GT(one.neighbours().pairs().size(), 1000u);
  double worst = 0.0, largest = 0.0;
  for (std::size_t k = 0; k < one.beads().size(); ++k) {
    worst = std::max(worst, (one.beads().position[k] - three.beads().position[k]).norm());
    largest = std::max(largest, one.beads().velocity[k].norm());
  }
  ASSERT_GT(largest, 1.0);  // m/s: the vane has hit the beads
  // The runs part by round-off only, amplified by the collisions: far below a bead radius.
  EXPECT_LT(worst, 1e-6 * p.radius);
  EXPECT_EQ(one.left_count(), three.left_count());
}

TEST_F(Threads, SameThreadsSameSeriesBitForBit) {
  Params p;
  p.count = 400;
  p.duration = 0.01;
  p.snapshot_interval = 0;
  const Series a = run_once(p, 2), b = run_once(p, 2);
  for (const auto& [name, column] : a.columns)
    EXPECT_EQ(0, std::memcmp(column.data(), b.columns.at(name).data(), column.size() * sizeof(double))) << name;
}

// vane_forces looks between its passes over all beads only at the beads that may have come near a
// vane's plane or its edges since (Simulation::set_vane_candidate_slack): the run must be the
// one with a pass at every evaluation, bit for bit, while beads come onto the vanes, slide along
// them and leave them, through the tips and over the edges. Two pitched vanes, short and fast,
// so that within 0.03 s most beads have gone (398 of 400 here, 272 of them over an edge), and
// the passes' bound on the planes' turn is large.
TEST(Determinism, VaneCandidatesChangeNothing) {
  Params p;
  p.count = 400;
  p.snapshot_interval = 0;
  p.length = 0.12;  // m: the beads start within 0.099 m of the axis
  p.vane_z_min = -0.01;
  p.vane_z_max = 0.06;  // m: below the top of the box, 0.078 m, so that beads leave over the edge
  p.rpm = 1500.0;
  p.vane_count = 2;
  p.pitch_deg = 20.0;
  for (const int threads : {1, 2}) {
    if (threads > kMaxThreads) continue;
    Simulation every(p, initial_beads(p), threads), candidates(p, initial_beads(p), threads);
    every.set_vane_candidate_slack(0.0);
    long long over_the_edge = 0;
    std::vector<char> counted(p.count, 0);
    for (int k = 1; k <= 12000; ++k) {  // 0.031 s
      every.step();
      candidates.step();
      if (k % 500 != 0 && k != 12000) continue;
      ASSERT_EQ(every.left_count(), candidates.left_count()) << "step " << k;
      ASSERT_EQ(every.beads_on_vane0(), candidates.beads_on_vane0()) << "step " << k;
      const Beads &a = every.beads(), &b = candidates.beads();
      ASSERT_EQ(0, std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(Vec3))) << "step " << k;
      ASSERT_EQ(0, std::memcmp(a.velocity.data(), b.velocity.data(), a.size() * sizeof(Vec3))) << "step " << k;
      ASSERT_EQ(0, std::memcmp(a.spin.data(), b.spin.data(), a.size() * sizeof(Vec3))) << "step " << k;
      for (std::size_t n = 0; n < a.size(); ++n)
        if (every.left_vane()[n] && !counted[n]) {
          counted[n] = 1;
          over_the_edge += std::hypot(a.position[n].x(), a.position[n].y()) < p.length;
        }
    }
    // the case is what it is meant to be: most beads gone, some of them over an edge
    EXPECT_GT(every.left_count(), p.count / 2) << threads << " threads";
    EXPECT_GT(over_the_edge, 0) << threads << " threads";
    EXPECT_LT(over_the_edge, every.left_count()) << threads << " threads";
  }
}

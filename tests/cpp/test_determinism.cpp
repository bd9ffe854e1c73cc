// The same experiment and seed give identical series, bit for bit.
#include <gtest/gtest.h>

#include <cstring>

#include "packing.hpp"
#include "recorder.hpp"
#include "simulation.hpp"

using namespace vanedem;

namespace {
Series run_once(const Params& p) {
  Simulation sim(p, initial_beads(p));
  Recorder rec(sim);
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

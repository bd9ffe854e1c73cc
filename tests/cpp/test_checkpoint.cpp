// A simulation and its recorder saved mid-run (state_io.hpp) and restored into new ones continue
// bit for bit as the uninterrupted run does: the checkpoints' promise (docs/robustness.md), here
// in one process and under the sanitizers (the end-to-end test, through files and signals, is
// tests/python/test_resume.py). And a checkpoint file that is damaged or truncated is refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "checkpoint.hpp"
#include "errors.hpp"
#include "packing.hpp"
#include "recorder.hpp"
#include "simulation.hpp"
#include "state_io.hpp"
#include "threads.hpp"

using namespace vanedem;

namespace {
// Every row the recorder made, appended to `all` (what the output file would hold).
void take(Recorder& rec, Series& all) {
  const Series& s = rec.series();
  for (const auto& [name, column] : s.columns) {
    auto& into = all.columns[name];
    into.insert(into.end(), column.begin(), column.end());
  }
  all.pp_contacts.insert(all.pp_contacts.end(), s.pp_contacts.begin(), s.pp_contacts.end());
  all.rows += s.rows;
  rec.clear_written();
}

void expect_same(const Series& a, const Series& b) {
  ASSERT_EQ(a.rows, b.rows);
  for (const auto& [name, column] : a.columns) {
    const auto& other = b.columns.at(name);
    ASSERT_EQ(column.size(), other.size()) << name;
    EXPECT_EQ(0, std::memcmp(column.data(), other.data(), column.size() * sizeof(double))) << name;
  }
  EXPECT_EQ(0, std::memcmp(a.pp_contacts.data(), b.pp_contacts.data(), a.pp_contacts.size() * sizeof(double)));
}

// Runs to the end; with a save after `save_at` steps and the rest done by new objects restored
// from it when save_at > 0.
Series run(const Params& p, long long save_at, int threads, double* mu_eff = nullptr) {
  const long long steps = std::llround(p.duration / derive(p).dt);
  Series all;
  Simulation sim(p, initial_beads(p), threads);
  Recorder rec(sim, p);
  rec.observe(sim);
  while (sim.steps() < (save_at > 0 ? save_at : steps)) {
    sim.step();
    rec.observe(sim);
  }
  if (save_at > 0) {
    take(rec, all);
    StateWriter out;
    sim.save_state(out);
    rec.save_state(out);
    StateReader beads_in(out.bytes().data(), out.bytes().size());
    Simulation again(p, Simulation::beads_in_state(beads_in), threads);
    Recorder rec_again(again, p);
    StateReader in(out.bytes().data(), out.bytes().size());
    again.restore_state(in);
    rec_again.restore_state(in);
    EXPECT_TRUE(in.at_end());
    while (again.steps() < steps) {
      again.step();
      rec_again.observe(again);
    }
    rec_again.finish(again);
    take(rec_again, all);
    if (mu_eff) *mu_eff = rec_again.mu_eff_mean();
    return all;
  }
  rec.finish(sim);
  take(rec, all);
  if (mu_eff) *mu_eff = rec.mu_eff_mean();
  return all;
}

Params small() {
  Params p;
  p.count = 200;
  p.duration = 0.008;  // s: the vane's impact on the packing, contacts opening and closing
  p.snapshot_interval = 0;
  return p;
}
}  // namespace

TEST(Checkpoint, RestoredRunContinuesBitForBit) {
  const Params p = small();
  double mu_a = 0, mu_b = 0;
  const Series a = run(p, 0, 1, &mu_a);
  for (const long long at : {1LL, 777LL, 2501LL}) {  // just after the start, mid-impact, later
    const Series b = run(p, at, 1, &mu_b);
    expect_same(a, b);
    EXPECT_EQ(0, std::memcmp(&mu_a, &mu_b, sizeof mu_a)) << "saved at step " << at;
  }
  EXPECT_GT(a.columns.at("W_vane").back(), 0.0);  // something happened
}

TEST(Checkpoint, RestoredRunContinuesBitForBitOnTwoThreads) {
  if (kMaxThreads < 2) GTEST_SKIP() << "this build has no OpenMP";
  Params p = small();
  p.duration = 0.004;  // s
  expect_same(run(p, 0, 2), run(p, 700, 2));
}

TEST(Checkpoint, RestoreRefusesAStateOfOtherBeads) {
  Params p = small();
  Simulation sim(p, initial_beads(p), 1);
  StateWriter out;
  sim.save_state(out);
  p.count = 150;
  Simulation other(p, initial_beads(p), 1);
  StateReader in(out.bytes().data(), out.bytes().size());
  EXPECT_THROW(other.restore_state(in), std::runtime_error);
}

TEST(Checkpoint, FileDamagedOrTruncatedIsRefused) {
  const std::string path = (std::filesystem::temp_directory_path() / "vanedem_test_checkpoint.bin").string();
  CheckpointHeader h{"1", "rev", "exp.toml", "text", "", 1, 42, 0.5};
  const std::string state(1000, 'x');
  write_checkpoint(path, h, state);
  const Checkpoint ok = read_checkpoint(path);
  EXPECT_EQ(ok.state, state);
  EXPECT_EQ(ok.header.steps, 42);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto rewrite = [&](const std::string& b) { std::ofstream(path, std::ios::binary) << b; };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 1;
  rewrite(flipped);
  EXPECT_THROW(read_checkpoint(path), InputError);
  rewrite(bytes.substr(0, bytes.size() - 9));
  EXPECT_THROW(read_checkpoint(path), InputError);
  rewrite(bytes);
  EXPECT_NO_THROW(read_checkpoint(path));
  std::remove(path.c_str());
}

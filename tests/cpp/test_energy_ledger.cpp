// The energy ledger of SPEC §4 on the 1500-bead paper run:
// W_vane + W_gravity = dE_trans + dE_rot + E_elastic + E_friction + E_damping at every row,
// each term measured on its own (kinetic energies from the velocities, elastic from the springs,
// losses from the contact law, works from forces and velocities).
#include <gtest/gtest.h>

#include <cmath>

#include "config.hpp"
#include "packing.hpp"
#include "recorder.hpp"
#include "simulation.hpp"
#include "threads.hpp"

using namespace vanedem;

namespace {
// The paper run to the end on `threads` threads: its series and the worst imbalance of the
// ledger over the rows, relative to the total work at the end.
struct Ledger {
  Series series;
  double work_end, worst;
};

Ledger paper_run(int threads) {
  const Experiment ex = load_experiment(VANEDEM_SOURCE_DIR "/experiments/paper.toml", {"output.snapshot_interval=0"});
  Simulation sim(ex.params, initial_beads(ex.params), threads);
  Recorder rec(sim);
  rec.observe(sim);
  while (rec.beads_left() < static_cast<long long>(sim.beads().size()) && sim.time() < 0.5) {
    sim.step();
    rec.observe(sim);
  }
  rec.finish(sim);
  const auto& c = rec.series().columns;
  const std::size_t last = rec.series().rows - 1;
  const double work_end = c.at("W_vane")[last] + c.at("W_disc")[last] + c.at("W_gravity")[last];
  double worst = 0;
  for (std::size_t r = 0; r <= last; ++r) {
    const double work = c.at("W_vane")[r] + c.at("W_disc")[r] + c.at("W_gravity")[r];
    const double energy = c.at("E_trans")[r] - c.at("E_trans")[0] + c.at("E_rot")[r] - c.at("E_rot")[0] +
                          c.at("E_elastic")[r] + c.at("E_friction")[r] + c.at("E_damping")[r];
    worst = std::max(worst, std::fabs(work - energy) / work_end);
  }
  return {rec.series(), work_end, worst};
}
}  // namespace

TEST(EnergyLedger, ClosesOnThePaperRun) {
  const Ledger l = paper_run(1);
  ASSERT_GT(l.work_end, 100.0);  // J: the vane flings 1500 beads of 0.2 g to tens of m/s
  EXPECT_LT(l.worst, 1e-4);
  // Every term is there: the losses are not negligible, so the balance tests them.
  const auto& c = l.series.columns;
  const std::size_t last = l.series.rows - 1;
  EXPECT_GT(c.at("E_friction")[last], 0.005 * l.work_end);
  EXPECT_GT(c.at("E_damping")[last], 0.0005 * l.work_end);
  EXPECT_GT(c.at("E_rot")[last], 0.01 * l.work_end);
}

// Threads (OpenMP builds) share out the beads: the balance must close as well.
TEST(EnergyLedger, ClosesOnThePaperRunWithTwoThreads) {
  if (kMaxThreads < 2) GTEST_SKIP() << "this build has no OpenMP";
  const Ledger l = paper_run(2);
  ASSERT_GT(l.work_end, 100.0);
  EXPECT_LT(l.worst, 1e-4);
}

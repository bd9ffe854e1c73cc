// The energy ledger of SPEC §4:
// W_vane + W_disc + W_gravity = dE_trans + dE_rot + E_elastic + E_friction + E_damping at every row,
// each term measured on its own (kinetic energies from the velocities, elastic from the springs,
// losses from the contact law, works from forces and velocities), per kind of contact too. The
// time discretisation leaves a residual of second order in dt (docs/time-step.md): SPEC asks for
// at most 1e-4 of the vane's work at the default dt.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "config.hpp"
#include "packing.hpp"
#include "recorder.hpp"
#include "simulation.hpp"
#include "threads.hpp"

using namespace vanedem;

namespace {
// A run of experiments/paper.toml with overrides, to the end or for `duration` (s), on
// `threads` threads: its series and the worst imbalance of the ledger over the rows, relative to
// the vane's work at the end.
struct Ledger {
  Series series;
  double work_end, worst;
};

Ledger run(std::vector<std::string> overrides, int threads = 1) {
  overrides.push_back("output.snapshot_interval=0");
  const Experiment ex = load_experiment(VANEDEM_SOURCE_DIR "/experiments/paper.toml", overrides);
  Simulation sim(ex.params, initial_beads(ex.params), threads);
  Recorder rec(sim, ex.params);
  rec.observe(sim);
  const double end = ex.params.duration > 0 ? ex.params.duration : 0.5;
  const long long steps = std::llround(end / sim.derived().dt);
  while (rec.beads_left() < static_cast<long long>(sim.beads().size()) && sim.steps() < steps) {
    sim.step();
    rec.observe(sim);
  }
  rec.finish(sim);
  const auto& c = rec.series().columns;
  const std::size_t last = rec.series().rows - 1;
  double worst = 0;
  for (std::size_t r = 0; r <= last; ++r) {
    const double work = c.at("W_vane")[r] + c.at("W_disc")[r] + c.at("W_gravity")[r];
    const double energy = c.at("E_trans")[r] - c.at("E_trans")[0] + c.at("E_rot")[r] - c.at("E_rot")[0] +
                          c.at("E_elastic")[r] + c.at("E_friction")[r] + c.at("E_damping")[r];
    worst = std::max(worst, std::fabs(work - energy));
  }
  return {rec.series(), c.at("W_vane")[last], worst / c.at("W_vane")[last]};
}

// Every term is there (the losses are not negligible, so that the balance tests them), and the
// totals are the sums of the kinds'.
void expect_terms(const Series& s) {
  const auto& c = s.columns;
  const std::size_t last = s.rows - 1;
  const double work = c.at("W_vane")[last];
  for (const char* kind : {"_bead", "_vane"}) {
    EXPECT_GT(c.at(std::string("E_friction") + kind)[last], 0.001 * work) << kind;
    EXPECT_GT(c.at(std::string("E_damping") + kind)[last], 0.0001 * work) << kind;
  }
  EXPECT_GT(c.at("E_rot")[last], 0.01 * work);
  for (const char* term : {"E_friction", "E_damping", "E_elastic"})
    for (std::size_t r = 0; r <= last; ++r) {
      const std::string t = term;
      ASSERT_NEAR(c.at(t)[r], c.at(t + "_bead")[r] + c.at(t + "_vane")[r] + c.at(t + "_disc")[r],
                  1e-12 * work) << term << ", row " << r;
    }
}

const std::vector<std::string> kImpactCase = {"contact.mu_wall=0.4", "contact.mu_bead=0.3", "vane.rpm=600",
                                              "run.duration=0.03"};
}  // namespace

// The 1500-bead paper run until every bead has left: 1e-5 of the vane's work, ten times below
// SPEC's bound (the scheme of the engine before 2026-12-15, whose spring took the slip velocity
// at the end of the step, left 4.5e-5 here).
TEST(EnergyLedger, ClosesOnThePaperRun) {
  const Ledger l = run({});
  ASSERT_GT(l.work_end, 100.0);  // J: the vane flings 1500 beads of 0.2 g to tens of m/s
  EXPECT_LT(l.worst, 1e-5);
  expect_terms(l.series);
}

// The first 0.03 s at 600 rpm with mu = 0.4, mu' = 0.3: the vane's impact on the packing at
// rest, where most of the collisions and the dashpots' losses are. SPEC's 1e-4 at the default
// dt, and the residual falls as dt^2: measured order >= 1.8 from tc/50 to tc/100.
TEST(EnergyLedger, ClosesOnTheImpactAtSecondOrder) {
  const Ledger coarse = run(kImpactCase);
  EXPECT_LT(coarse.worst, 1e-4);
  expect_terms(coarse.series);
  std::vector<std::string> fine = kImpactCase;
  fine.push_back("run.dt_fraction=0.01");
  const Ledger half = run(fine);
  EXPECT_GT(std::log2(coarse.worst / half.worst), 1.8) << coarse.worst << " at tc/50, " << half.worst << " at tc/100";
}

// Threads (OpenMP builds) share out the beads: the balance must close as well.
TEST(EnergyLedger, ClosesOnThePaperRunWithTwoThreads) {
  if (kMaxThreads < 2) GTEST_SKIP() << "this build has no OpenMP";
  const Ledger l = run({}, 2);
  ASSERT_GT(l.work_end, 100.0);
  EXPECT_LT(l.worst, 1e-5);
}

// The Verlet list against brute force: every pair closer than 2R is in it, whatever the motion
// since the last build, as long as the list is updated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "neighbour_list.hpp"

using namespace vanedem;

namespace {
std::set<std::pair<int, int>> brute_force(const std::vector<Vec3>& x, double cutoff) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(x.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(x.size()); ++j)
      if ((x[i] - x[j]).norm() < cutoff) out.insert({i, j});
  return out;
}
}  // namespace

TEST(NeighbourList, HoldsEveryContactAsBeadsMove) {
  const double R = 0.003, skin = 0.4 * R;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> box(-0.05, 0.05), kick(-1.0, 1.0);
  std::vector<Vec3> x(1200), v(1200);
  for (auto& p : x) p = Vec3(box(rng), box(rng), 0.3 * box(rng));  // dense enough for many contacts
  for (auto& u : v) u = Vec3(kick(rng), kick(rng), kick(rng));
  NeighbourList list(R, skin);
  int rebuilds = 0;
  for (int step = 0; step < 200; ++step) {
    rebuilds += list.update(x, 0.0) ? 1 : 0;
    std::set<std::pair<int, int>> listed;
    for (const auto& p : list.pairs()) {
      ASSERT_LT(p.i, p.j);
      listed.insert({p.i, p.j});
    }
    ASSERT_EQ(listed.size(), list.pairs().size()) << "a pair is listed twice";
    for (const auto& c : brute_force(x, 2 * R)) ASSERT_TRUE(listed.count(c)) << "step " << step;
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += 1e-4 * v[k];  // up to 0.06 R per step
  }
  EXPECT_GT(rebuilds, 1);
  EXPECT_LT(rebuilds, 200);
}

// At a build the list is exactly the pairs closer than the cutoff 2R + skin, each once, ordered
// by (i, j), whatever the beads' order in space (here random, so that cells are visited in no
// order the beads have) and however many threads build it; first_pair(i) points at bead i's.
TEST(NeighbourList, ListsExactlyThePairsWithinTheCutoffOrderedByBeads) {
  const double R = 0.003, skin = 0.8 * R;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> box(-0.04, 0.04);
  std::vector<Vec3> x(1500);
  for (auto& p : x) p = Vec3(box(rng), box(rng), 0.3 * box(rng));
  std::vector<std::pair<int, int>> expected;  // in (i, j) order
  for (int i = 0; i < static_cast<int>(x.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(x.size()); ++j)
      if ((x[i] - x[j]).squaredNorm() < (2 * R + skin) * (2 * R + skin)) expected.push_back({i, j});
  ASSERT_GT(expected.size(), 1000u);  // dense enough for a test of order
  for (const int threads : {1, 2}) {
    NeighbourList list(R, skin, 0.0, threads);
    ASSERT_TRUE(list.update(x, 0.0));
    std::vector<std::pair<int, int>> listed;
    for (const auto& p : list.pairs()) listed.push_back({p.i, p.j});
    EXPECT_EQ(listed, expected) << threads << " threads";
    for (int i = 0; i <= static_cast<int>(x.size()); ++i) {
      const auto first = std::lower_bound(expected.begin(), expected.end(), std::make_pair(i, 0));
      ASSERT_EQ(list.first_pair(i), first - expected.begin()) << "bead " << i << ", " << threads << " threads";
    }
  }
}

TEST(NeighbourList, CarriesContactHistoryAcrossRebuilds) {
  const double R = 0.003;
  std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(1.9 * R, 0, 0), Vec3(10 * R, 0, 0)};
  NeighbourList list(R, 0.4 * R);
  list.update(x, 0.0);
  ASSERT_EQ(list.pairs().size(), 1u);
  list.history()[0] = PairHistory{Vec3(0, 1e-6, 0), 0.125};
  list.touching()[0] = 1;
  x[2] = Vec3(2.5 * R, 0, 0);  // moves far: forces a rebuild that adds the pair (1, 2)
  ASSERT_TRUE(list.update(x, 0.0));
  ASSERT_EQ(list.pairs().size(), 2u);
  ASSERT_EQ(list.touching().size(), 2u);
  ASSERT_EQ(list.history().size(), 2u);
  for (std::size_t q = 0; q < 2; ++q) {
    const BeadPair& p = list.pairs()[q];
    if (p.i == 0 && p.j == 1) {
      EXPECT_EQ(list.touching()[q], 1);
      EXPECT_EQ(list.history()[q].spring, Vec3(0, 1e-6, 0));
      EXPECT_EQ(list.history()[q].damping_force, 0.125);
    } else {
      EXPECT_EQ(p.i, 1);
      EXPECT_EQ(p.j, 2);
      EXPECT_EQ(list.touching()[q], 0);
      EXPECT_EQ(list.history()[q].spring, Vec3::Zero());
      EXPECT_EQ(list.history()[q].damping_force, 0.0);
    }
  }
}

// The list may be kept while the beads' displacements are small in the frame turning with the
// vanes: a cloud turning rigidly about z moves far in the lab but not at all in that frame, so the
// first build serves for ever, and every contact is still listed as the beads jiggle in it.
TEST(NeighbourList, KeepsTheListWhileBeadsTurnWithTheVanes) {
  const double R = 0.003, skin = 0.4 * R, omega = 52.36;  // rad/s (500 rpm)
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> box(0.05, 0.15), jiggle(-1.0, 1.0);
  std::vector<Vec3> body(800), x(800);
  for (auto& p : body) p = Vec3(box(rng), 0.2 * box(rng), 0.2 * box(rng));
  NeighbourList list(R, skin, omega);
  const double dt = 2e-4;  // s: the tip at 0.15 m moves 1.6e-3 m = 0.5 R per step in the lab
  int rebuilds = 0;
  for (int step = 0; step < 300; ++step) {
    const double t = step * dt, c = std::cos(omega * t), s = std::sin(omega * t);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const Vec3 q = body[k] + 0.01 * R * Vec3(jiggle(rng), jiggle(rng), jiggle(rng));  // < skin/2 in all
      x[k] = Vec3(c * q.x() - s * q.y(), s * q.x() + c * q.y(), q.z());
    }
    rebuilds += list.update(x, t) ? 1 : 0;
    std::set<std::pair<int, int>> listed;
    for (const auto& p : list.pairs()) listed.insert({p.i, p.j});
    for (const auto& cpair : brute_force(x, 2 * R)) ASSERT_TRUE(listed.count(cpair)) << "step " << step;
  }
  EXPECT_EQ(rebuilds, 1);  // the lab-frame test alone would rebuild at every step
}

// A pair left out was at least 2R + skin apart, so the list lasts until the two largest
// displacements add up to the skin: one bead moving alone at 0.03 R per step against a still
// bed, skin 0.4 R, is rebuilt after 14 steps (14 x 0.03 > 0.4 > 13 x 0.03), not after 7.
TEST(NeighbourList, RebuildsWhenTwoDisplacementsCloseTheSkin) {
  const double R = 0.003, skin = 0.4 * R;
  std::vector<Vec3> x;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) x.push_back(Vec3(3 * R * a, 3 * R * b, 0));
  x.push_back(Vec3(-20 * R, 0, 5 * R));  // the mover, heading into the bed along x
  NeighbourList list(R, skin);
  std::vector<int> builds_at;
  for (int step = 0; step <= 60; ++step) {
    if (list.update(x, 0.0)) builds_at.push_back(step);
    x.back().x() += 0.03 * R;
  }
  EXPECT_EQ(builds_at, (std::vector<int>{0, 14, 28, 42, 56}));
}

// With a bound on each step's move, the list looks at the positions only once the bounds since
// the build add up to half the skin: the rebuilds are those of the full check (the same mover
// as above, with an exact and a loose bound), and a list told the beads stood still believes it
// until then (the bound is the caller's promise: here it lies, to show the check is skipped).
TEST(NeighbourList, SkipsTheCheckWhileTheBoundedMovesCannotCloseTheSkin) {
  const double R = 0.003, skin = 0.4 * R;
  std::vector<Vec3> bed;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) bed.push_back(Vec3(3 * R * a, 3 * R * b, 0));
  bed.push_back(Vec3(-20 * R, 0, 5 * R));
  for (const double bound : {0.03 * R, 0.05 * R}) {
    std::vector<Vec3> x = bed;
    NeighbourList list(R, skin);
    std::vector<int> builds_at;
    for (int step = 0; step <= 60; ++step) {
      if (list.update(x, 0.0, step == 0 ? std::numeric_limits<double>::infinity() : bound))
        builds_at.push_back(step);
      x.back().x() += 0.03 * R;
    }
    EXPECT_EQ(builds_at, (std::vector<int>{0, 14, 28, 42, 56})) << "bound " << bound / R << " R";
  }
  std::vector<Vec3> x = bed;
  NeighbourList list(R, skin);
  ASSERT_TRUE(list.update(x, 0.0));
  x.back().x() += 0.5 * R;  // past the skin in one move
  EXPECT_FALSE(list.update(x, 0.0, 0.19 * R));  // 2 x 0.19 R < 0.4 R: not looked at
  EXPECT_TRUE(list.update(x, 0.0, 0.02 * R));   // 2 x 0.21 R > 0.4 R: looked at, rebuilt
}

// After a look that keeps the list, the next one waits until the bounds since could have used
// the room the lab-frame displacements left: the rebuilds are at the very steps of a list that
// looks at every step (told nothing of the moves), and it looks far less often. Beads in random
// walks of random speeds, so that the two largest displacements wander; the bound each step is
// the largest move, as Simulation::step gives it.
TEST(NeighbourList, LooksAgainOnlyOnceTheRoomLeftCanBeUsed) {
  const double R = 0.003, skin = 0.8 * R;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> box(-0.05, 0.05), unit(-1.0, 1.0), speed(0.0, 1.0);
  std::vector<Vec3> x(800), v(800);
  for (auto& p : x) p = Vec3(box(rng), box(rng), 0.3 * box(rng));
  NeighbourList bounded(R, skin), every_step(R, skin);
  std::vector<int> bounded_builds, every_step_builds;
  for (int step = 0; step < 400; ++step) {
    double moved = std::numeric_limits<double>::infinity();
    if (step > 0) {
      moved = 0.0;
      for (std::size_t k = 0; k < x.size(); ++k) {
        if (step % 25 == 0) v[k] = 0.02 * R * std::pow(speed(rng), 4) * Vec3(unit(rng), unit(rng), unit(rng));
        x[k] += v[k];
        moved = std::max(moved, v[k].norm());
      }
    }
    if (bounded.update(x, 0.0, moved)) bounded_builds.push_back(step);
    if (every_step.update(x, 0.0)) every_step_builds.push_back(step);
  }
  EXPECT_EQ(bounded_builds, every_step_builds);
  ASSERT_GT(every_step_builds.size(), 3u);  // the walks rebuilt the list several times
  EXPECT_EQ(every_step.looks(), 399);  // every update but the first, which builds the list
  EXPECT_LT(bounded.looks(), every_step.looks() / 2) << bounded.looks() << " looks, " << every_step_builds.size() << " builds";
}

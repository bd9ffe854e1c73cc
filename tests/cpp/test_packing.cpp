// The initial packing (SPEC §2): whole beads in the box, no two overlapping, the same seed giving
// the same packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "packing.hpp"

using namespace vanedem;

TEST(Packing, PaperBoxHoldsWholeBeadsWithoutOverlap) {
  const Params p;  // 1500 beads in 33 R x 23 R x 26 R
  const Beads b = random_packing(p);
  ASSERT_EQ(b.size(), 1500u);
  const double R = p.radius;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(b.position[i][a], p.box_min[a] + R - 1e-15);
      EXPECT_LE(b.position[i][a], p.box_max[a] - R + 1e-15);
    }
    for (std::size_t j = i + 1; j < b.size(); ++j) ASSERT_GE((b.position[i] - b.position[j]).norm(), 2 * R);
    EXPECT_EQ(b.velocity[i], Vec3::Zero());
    EXPECT_EQ(b.spin[i], Vec3::Zero());
  }
}

TEST(Packing, SeedDeterminesThePacking) {
  Params p;
  p.count = 200;
  const Beads a = random_packing(p), b = random_packing(p);
  p.seed = 2;
  const Beads c = random_packing(p);
  EXPECT_EQ(a.position, b.position);
  EXPECT_NE(a.position, c.position);
}

// The beads are numbered along a space-filling (Z-order) curve, so that beads near in space are
// near in memory: the median distance between consecutively numbered beads is a few radii, where
// the order of random placement would give a typical distance between two random points of the
// box (about 15 R in the paper's 33 R x 23 R x 26 R).
TEST(Packing, BeadsNumberedNearTheirNeighbours) {
  const Params p;
  const Beads b = random_packing(p);
  std::vector<double> step;
  for (std::size_t k = 1; k < b.size(); ++k) step.push_back((b.position[k] - b.position[k - 1]).norm());
  std::nth_element(step.begin(), step.begin() + step.size() / 2, step.end());
  EXPECT_LT(step[step.size() / 2], 4.0 * p.radius);
}

// A few beads in a box far larger than they need (3 m across, 1.25e8 cells of 2R): the placement
// keeps its cells in a hash map instead of an array of every cell of the box, and still gives
// whole beads in the box, none overlapping.
TEST(Packing, FewBeadsInAHugeBox) {
  Params p;
  p.count = 300;
  p.box_min = {-1.5, -1.5, -1.5};
  p.box_max = {1.5, 1.5, 1.5};
  const Beads b = random_packing(p);
  ASSERT_EQ(b.size(), 300u);
  const double R = p.radius;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(b.position[i][a], p.box_min[a] + R);
      EXPECT_LE(b.position[i][a], p.box_max[a] - R);
    }
    for (std::size_t j = i + 1; j < b.size(); ++j) ASSERT_GE((b.position[i] - b.position[j]).norm(), 2 * R);
  }
}

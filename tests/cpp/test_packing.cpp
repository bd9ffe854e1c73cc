// The initial packing (SPEC §2): whole beads in the box, no two overlapping, the same seed giving
// the same packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

// Beads in a box of more than 8 cells of side 2R per bead (30 000 beads, 4.5 % of a 0.42 m cube:
// 357 000 cells): the placement keeps its cells in a hash map instead of an array of every cell
// of the box. Dense enough that about a third of the late tries land on a bead, so that a grid
// which missed its neighbours would leave overlaps; checked by a sweep along x.
TEST(Packing, SparseBoxHoldsWholeBeadsWithoutOverlap) {
  Params p;
  p.count = 30000;
  const double side = std::cbrt(30000 * 4.0 / 3.0 * M_PI * std::pow(p.radius, 3) / 0.045);
  p.box_min = {0.0, 0.0, 0.0};
  p.box_max = {side, side, side};
  const Beads b = random_packing(p);
  ASSERT_EQ(b.size(), 30000u);
  const double R = p.radius;
  std::vector<Vec3> x = b.position;
  for (const Vec3& c : x)
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(c[a], R);
      ASSERT_LE(c[a], side - R);
    }
  std::sort(x.begin(), x.end(), [](const Vec3& u, const Vec3& v) { return u.x() < v.x(); });
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size() && x[j].x() - x[i].x() < 2 * R; ++j)
      ASSERT_GE((x[i] - x[j]).norm(), 2 * R) << "beads at " << x[i].transpose() << " and " << x[j].transpose();
}

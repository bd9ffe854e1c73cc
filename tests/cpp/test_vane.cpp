// The vane's geometry on its own: frame, contact test, and the velocity of its material points.
#include <gtest/gtest.h>

#include <cmath>

#include "vane.hpp"

using namespace vanedem;

TEST(Vane, ContactPointVelocityIsOmegaCrossR) {
  const double omega = 500 * 2 * M_PI / 60;
  const Vane vane{omega, 0.99, -0.24, 0.15};
  const Vec3 axis(0, 0, omega);
  for (const Vec3& r : {Vec3(0.3, 0, 0), Vec3(0.1, 0.2, -0.05), Vec3(-0.4, 0.7, 0.1)}) {
    const Vec3 expected = axis.cross(r);
    EXPECT_NEAR((vane.velocity_at(r) - expected).norm(), 0.0, 1e-14);
  }
  // A point on the vane at radius x moves at speed omega x along the vane's normal.
  const double t = 0.0123;
  const TurningFrame f = vane.frame(t);
  const Vec3 on_vane = 0.5 * f.radial;
  EXPECT_NEAR((vane.velocity_at(on_vane) - omega * 0.5 * f.normal).norm(), 0.0, 1e-13);
}

TEST(Vane, FrameTurnsCounterClockwise) {
  const double omega = 10.0;
  const Vane vane{omega, 1.0, -1.0, 1.0};
  const double t = 0.1;  // theta = 1 rad
  const TurningFrame f = vane.frame(t);
  EXPECT_NEAR(f.radial.x(), std::cos(1.0), 1e-15);
  EXPECT_NEAR(f.radial.y(), std::sin(1.0), 1e-15);
  EXPECT_NEAR(f.radial.cross(f.normal).z(), 1.0, 1e-15);  // y' = z x x'
  const Vec3 v(0.3, -0.2, 0.7);
  EXPECT_NEAR((f.to_lab(f.to_local(v)) - v).norm(), 0.0, 1e-15);
}

TEST(Vane, OneSidedFiniteRectangle) {
  const double R = 0.003;
  const Vane vane{0.0, 0.99, -0.24, 0.15};
  EXPECT_TRUE(vane.touches(Vec3(0.5, 0.9 * R, 0.0), R));
  EXPECT_FALSE(vane.touches(Vec3(0.5, 1.0 * R, 0.0), R));   // just touching: no overlap
  EXPECT_FALSE(vane.touches(Vec3(0.5, -0.5 * R, 0.0), R));  // behind the vane
  EXPECT_FALSE(vane.touches(Vec3(1.0, 0.5 * R, 0.0), R));   // beyond the tip
  EXPECT_FALSE(vane.touches(Vec3(0.5, 0.5 * R, 0.2), R));   // above the top edge
  EXPECT_TRUE(vane.beyond(Vec3(1.0, 0.0, 0.0)));
  EXPECT_TRUE(vane.beyond(Vec3(0.5, 0.0, -0.3)));
  EXPECT_FALSE(vane.beyond(Vec3(0.5, 0.0, 0.0)));
}

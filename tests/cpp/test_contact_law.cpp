// The contact law alone (engine/contact_law.hpp), against SPEC §3 written out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "contact_law.hpp"
#include "params.hpp"

using namespace vanedem;

namespace {
const ContactParams kLaw{75e3, 61764.70588235294, 0.0, 0.3, false};
}

TEST(ContactLaw, NormalForceIsSpringPlusDashpot) {
  ContactParams law = kLaw;
  law.bn = 2.0;  // N s/m
  const Vec3 n(0, 0, 1);
  // Approaching at 0.5 m/s with overlap 1e-5 m: N = Kn d + bn * 0.5.
  const ContactForce c = contact_force(law, {1e-5, n, Vec3(0, 0, -0.5), Vec3::Zero()}, 1e-6);
  EXPECT_DOUBLE_EQ(c.normal, 75e3 * 1e-5 + 2.0 * 0.5);
  EXPECT_DOUBLE_EQ(c.force.z(), c.normal);
  EXPECT_DOUBLE_EQ(c.damping_loss, 2.0 * 0.5 * 0.5 * 1e-6);  // bn v^2 dt
  EXPECT_DOUBLE_EQ(c.elastic_energy, 0.5 * 75e3 * 1e-10);
}

TEST(ContactLaw, NegativeNormalUnlessClamped) {
  ContactParams law = kLaw;
  law.bn = 2.0;
  const Vec3 n(0, 0, 1);
  const ContactState separating{1e-6, n, Vec3(0, 0, 1.0), Vec3::Zero()};  // Kn d = 0.075 < bn v = 2
  EXPECT_DOUBLE_EQ(contact_force(law, separating, 1e-6).normal, 75e3 * 1e-6 - 2.0);
  law.clamp_normal = true;
  EXPECT_DOUBLE_EQ(contact_force(law, separating, 1e-6).normal, 0.0);
}

// Stick-slip: sheared at constant rate under constant N, T follows Kt * displacement up to mu N,
// then stays at mu N, and the spring stays cut at mu N / Kt.
TEST(ContactLaw, StickSlip) {
  const Vec3 n(0, 0, 1);
  const double overlap = 1e-5, N = kLaw.kn * overlap;  // no damping, no normal motion
  const double shear_rate = 0.01, dt = 1e-6;          // m/s, s
  Vec3 spring = Vec3::Zero();
  double slip_loss = 0.0;
  for (int step = 1; step <= 2000; ++step) {
    const ContactForce c = contact_force(kLaw, {overlap, n, Vec3(shear_rate, 0, 0), spring}, dt);
    spring = c.spring;
    slip_loss += c.friction_loss;
    const double displacement = shear_rate * dt * step;
    const double expected = std::min(kLaw.kt * displacement, kLaw.mu * N);
    ASSERT_NEAR(c.tangential, expected, 1e-9 * kLaw.mu * N) << "step " << step;
    ASSERT_NEAR(c.force.x(), -expected, 1e-9 * kLaw.mu * N);
    ASSERT_EQ(c.sliding, kLaw.kt * displacement > kLaw.mu * N);
  }
  // Loss: mu N times the sliding displacement (total minus the spring's mu N / Kt).
  const double total = shear_rate * dt * 2000;
  EXPECT_NEAR(slip_loss, kLaw.mu * N * (total - kLaw.mu * N / kLaw.kt), 1e-9 * slip_loss);
}

TEST(ContactLaw, NoFrictionWithoutCompression) {
  ContactParams law = kLaw;
  law.bn = 10.0;
  const Vec3 n(0, 0, 1);
  // Separating fast: N < 0, so T = 0 and the spring is let go.
  const ContactForce c = contact_force(law, {1e-6, n, Vec3(0.1, 0, 1.0), Vec3(1e-6, 0, 0)}, 1e-6);
  EXPECT_LT(c.normal, 0.0);
  EXPECT_EQ(c.tangential, 0.0);
  EXPECT_EQ(c.spring.norm(), 0.0);
  EXPECT_DOUBLE_EQ(c.friction_loss, 0.5 * law.kt * 1e-12);
}

TEST(ContactLaw, SpringCarriedIntoNewPlaneKeepsLength) {
  const Vec3 s(1e-6, 2e-6, 0);
  const Vec3 n = Vec3(0.1, 0.0, 1.0).normalized();
  const Vec3 c = carry_spring_to_plane(s, n);
  EXPECT_NEAR(c.dot(n), 0.0, 1e-20);
  EXPECT_NEAR(c.norm(), s.norm(), 1e-18);
}

TEST(ContactLaw, DerivedStiffnessAndDamping) {
  const Params p;
  const Derived d = derive(p);
  EXPECT_NEAR(d.kt / p.kn, 2.0 * (1 - 0.3) / (2 - 0.3), 1e-15);  // 0.8235...
  EXPECT_NEAR(d.mass, 4.0 / 3.0 * M_PI * std::pow(0.003, 3) * 1768, 1e-18);
  const double ln_e = std::log(0.2);
  EXPECT_NEAR(d.bn_pair, 2 * std::sqrt(d.mass / 2 * 75e3) * -ln_e / std::sqrt(M_PI * M_PI + ln_e * ln_e), 1e-12);
  EXPECT_NEAR(d.bn_wall, d.bn_pair * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(d.dt, d.contact_time / 50, 1e-18);
}

// The contact law alone (engine/contact_law.hpp), against SPEC §3 written out by hand.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "contact_law.hpp"
#include "params.hpp"
#include "partial_step.hpp"

using namespace vanedem;

namespace {
const ContactParams kLaw{75e3, 61764.70588235294, 0.0, 0.3, false};
}

TEST(ContactLaw, NormalForceIsSpringPlusDashpot) {
  ContactParams law = kLaw;
  law.bn = 2.0;  // N s/m
  const Vec3 n(0, 0, 1);
  // Approaching at 0.5 m/s with overlap 1e-5 m: N = Kn d + bn * 0.5.
  const ContactForce c = contact_force(law, {1e-5, n, 0.5, Vec3::Zero(), Vec3::Zero()});
  EXPECT_DOUBLE_EQ(c.normal, 75e3 * 1e-5 + 2.0 * 0.5);
  EXPECT_DOUBLE_EQ(c.force.z(), c.normal);
  EXPECT_DOUBLE_EQ(c.damping_power, 2.0 * 0.5 * 0.5);  // bn v^2
  EXPECT_DOUBLE_EQ(c.elastic_energy, 0.5 * 75e3 * 1e-10);
}

TEST(ContactLaw, NegativeNormalUnlessClamped) {
  ContactParams law = kLaw;
  law.bn = 2.0;
  const Vec3 n(0, 0, 1);
  const ContactState separating{1e-6, n, -1.0, Vec3::Zero(), Vec3::Zero()};  // Kn d = 0.075 < bn v = 2
  EXPECT_DOUBLE_EQ(contact_force(law, separating).normal, 75e3 * 1e-6 - 2.0);
  law.clamp_normal = true;
  EXPECT_DOUBLE_EQ(contact_force(law, separating).normal, 0.0);
  // Clamped, the dashpot's power is what takes the spring's force away: (0 - Kn d) d(dn)/dt.
  EXPECT_DOUBLE_EQ(contact_force(law, separating).damping_power, 75e3 * 1e-6 * 1.0);
}

// Stick-slip: sheared at constant rate under constant N, T follows Kt * displacement up to mu N,
// then stays at mu N, and the spring stays cut at mu N / Kt.
TEST(ContactLaw, StickSlip) {
  const Vec3 n(0, 0, 1);
  const double overlap = 1e-5, N = kLaw.kn * overlap;  // no damping, no normal motion
  const double shear_rate = 0.01, dt = 1e-6;          // m/s, s
  const double s = shear_rate * dt;                   // m, slip per step
  Vec3 spring = Vec3::Zero();
  double slip_loss = 0.0, work = 0.0;
  for (int step = 1; step <= 2000; ++step) {
    const double force_before = kLaw.kt * spring.norm();
    const ContactForce c = contact_force(kLaw, {overlap, n, 0.0, Vec3(s, 0, 0), spring});
    spring = c.spring;
    slip_loss += c.friction_loss;
    work += 0.5 * (force_before + c.tangential) * s;  // trapezoidal work on the slip
    const double displacement = s * step;
    const double expected = std::min(kLaw.kt * displacement, kLaw.mu * N);
    ASSERT_NEAR(c.tangential, expected, 1e-9 * kLaw.mu * N) << "step " << step;
    ASSERT_NEAR(c.force.x(), -expected, 1e-9 * kLaw.mu * N);
    ASSERT_EQ(c.sliding, kLaw.kt * displacement > kLaw.mu * N);
  }
  // The loss is the trapezoidal work on the slip minus the energy the spring holds at the end ...
  const double cut = kLaw.mu * N / kLaw.kt;  // m, the spring's length while it slides
  EXPECT_NEAR(slip_loss, work - 0.5 * kLaw.kt * cut * cut, 1e-12 * slip_loss);
  // ... which is mu N times the sliding displacement (the total minus the spring's mu N / Kt),
  // but for the step where the spring reached the limit, where the trapezoidal rule's force
  // differs from the exact one by at most mu N / 2 over one slip s.
  const double total = s * 2000;
  EXPECT_NEAR(slip_loss, kLaw.mu * N * (total - cut), 0.5 * kLaw.mu * N * s);
}

TEST(ContactLaw, NoFrictionWithoutCompression) {
  ContactParams law = kLaw;
  law.bn = 10.0;
  const Vec3 n(0, 0, 1);
  // Separating fast: N < 0, so T = 0 and the spring is let go. The loss is the energy the
  // spring held, 1/2 Kt s^2, plus the work of the mean force, Kt s / 2, on the slip since.
  const double s = 1e-6, slip = 1e-7;  // m
  const ContactForce c = contact_force(law, {1e-6, n, -1.0, Vec3(slip, 0, 0), Vec3(s, 0, 0)});
  EXPECT_LT(c.normal, 0.0);
  EXPECT_EQ(c.tangential, 0.0);
  EXPECT_EQ(c.spring.norm(), 0.0);
  EXPECT_DOUBLE_EQ(c.friction_loss, 0.5 * law.kt * s * s + 0.5 * law.kt * s * slip);
}

// The other codes' rule (contact.friction_when_pulling): where the dashpot pulls, |T| is capped
// at mu |N| instead of 0. N = Kn d + bn d' = 0.075 - 10 = -9.925 N, so the limit is
// 0.3 * 9.925 N; a spring of 1e-4 m (Kt s = 6.18 N) slides and is cut back to that over Kt.
TEST(ContactLaw, FrictionWhenPullingIsCappedAtMuTimesTheNormalForcesSize) {
  ContactParams law = kLaw;
  law.bn = 10.0;
  law.friction_when_pulling = true;
  const Vec3 n(0, 0, 1);
  const ContactForce c = contact_force(law, {1e-6, n, -1.0, Vec3(1e-7, 0, 0), Vec3(1e-4, 0, 0)});
  const double limit = 0.3 * (10.0 * 1.0 - 75e3 * 1e-6);  // N
  EXPECT_DOUBLE_EQ(c.normal, -limit / 0.3);
  EXPECT_TRUE(c.sliding);
  EXPECT_DOUBLE_EQ(c.tangential, limit);
  EXPECT_DOUBLE_EQ(c.spring.x(), limit / law.kt);
  EXPECT_DOUBLE_EQ(c.force.x(), -limit);
  // and a spring below the limit sticks: Kt (1e-6 + 1e-7) = 0.068 N
  const ContactForce stuck = contact_force(law, {1e-6, n, -1.0, Vec3(1e-7, 0, 0), Vec3(1e-6, 0, 0)});
  EXPECT_FALSE(stuck.sliding);
  EXPECT_DOUBLE_EQ(stuck.tangential, law.kt * 1.1e-6);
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

// The instant a contact began or ended inside a step, from its margins taken as linear in time
// (engine/partial_step.hpp), and the correction to the closing half kick.
TEST(PartialStep, InstantWhereTheMarginsCross) {
  // one margin crosses: from 0.3 to -0.1, three quarters of the way
  Crossing c = ended(std::array<double, 2>{0.3, 1.0}, std::array<double, 2>{-0.1, 0.5});
  EXPECT_DOUBLE_EQ(c.fraction, 0.75);
  EXPECT_EQ(c.margin, 0u);
  // two cross: the contact ended with the first, margin 1 at 0.2 / 0.8 = 0.25
  c = ended(std::array<double, 2>{0.3, 0.2}, std::array<double, 2>{-0.1, -0.6});
  EXPECT_DOUBLE_EQ(c.fraction, 0.25);
  EXPECT_EQ(c.margin, 1u);
  // began: the last to cross decides
  c = began(std::array<double, 2>{-0.1, -0.6}, std::array<double, 2>{0.3, 0.2});
  EXPECT_DOUBLE_EQ(c.fraction, 0.75);
  EXPECT_EQ(c.margin, 1u);
  // none crossed (the record and the margins disagree): the whole step, and no margin named
  c = began(std::array<double, 2>{0.1, 0.2}, std::array<double, 2>{0.3, 0.2});
  EXPECT_EQ(c.fraction, 0.0);
  EXPECT_EQ(c.margin, 2u);
}

TEST(PartialStep, CorrectionIsTheTrapezoidOverThePartInContactMinusTheHalfKick) {
  const double h = 0.5e-6;  // s, half a step
  // onset 0.3 of the way into the step: in contact 0.7 dt, force from 2 N (the dashpot's) to 4 N
  EXPECT_DOUBLE_EQ(partial_step_correction(0.7 * 2 * h, 2.0, 4.0, h), 0.5 * 0.7e-6 * (2.0 + 4.0) - h * 4.0);
  // a contact on for the whole step with an unchanging force: the half kick it lacked
  EXPECT_DOUBLE_EQ(partial_step_correction(2 * h, 3.0, 3.0, h), h * 3.0);
  // a contact that ended as the step began: the half kick taken back
  EXPECT_DOUBLE_EQ(partial_step_correction(0.0, 0.0, 3.0, h), -h * 3.0);
}

// The length restored by the series for small turns and by the square root beyond: to rounding
// either way, on both sides of the switch (e = 1e-6).
TEST(ContactLaw, SpringCarriedThroughSmallAndLargeTurnsKeepsLength) {
  const Vec3 s(1e-6, 2e-6, 0);
  for (double angle : {1e-5, 5e-4, 9.9e-4, 1.01e-3, 0.1, 1.0}) {  // rad; e ~ (angle |s_z-free|)^2
    const Vec3 n = Vec3(std::sin(angle), 0.0, std::cos(angle));
    const Vec3 c = carry_spring_to_plane(s, n);
    EXPECT_NEAR(c.dot(n), 0.0, 1e-21) << angle;
    EXPECT_NEAR(c.norm(), s.norm(), 1e-15 * s.norm()) << angle;  // a few roundings
  }
}

// The kink's impulse (stick_to_slip_impulse): a spring stuck at the step's start that reaches the
// Coulomb limit inside it. The reference is the law integrated in continuous time over the step
// in 20 000 substeps: the spring grows with the slip, s' = u, and is cut back to mu N / Kt
// whenever it is longer. The kicks' trapezoid, (span/2) (-Kt s_n + T_{n+1}), misses the
// triangle at the kink (29-60 % of the impulse in these cases); with the correction the impulse
// is exact where the spring stays parallel to the slip (along it, or reversing through zero),
// and where it turns (the slip across the spring) it is left with the error of T_{n+1}'s own
// direction (the step's end-of-step spring is the cut trial, not the continuous law's).
TEST(PartialStep, StickToSlipImpulseIsTheTriangleTheTrapezoidMisses) {
  const double limit = 0.5, span = 2.5e-6, reach = limit / kLaw.kt;  // N, s, m
  auto continuous = [&](Vec3 spring, const Vec3& slip) {
    const int n = 20000;
    const double h = span / n;
    Vec3 impulse = Vec3::Zero();
    for (int k = 0; k < n; ++k) {
      const Vec3 before = -kLaw.kt * spring;
      spring += slip * (1.0 / n);
      if (spring.norm() > reach) spring *= reach / spring.norm();
      impulse += 0.5 * h * (before - kLaw.kt * spring);
    }
    return impulse;
  };
  struct Case { Vec3 spring, slip; double bound; };
  const Case cases[] = {{Vec3(0.3 * reach, 0, 0), Vec3(3 * reach, 0, 0), 1e-8},     // along the slip
                        {Vec3(-0.5 * reach, 0, 0), Vec3(3 * reach, 0, 0), 1e-8},    // reversing
                        {Vec3(0, 0.5 * reach, 0), Vec3(3 * reach, 0, 0), 0.05}};    // across
  for (const Case& c : cases) {
    const Vec3 trial = c.spring + c.slip;
    const Vec3 tangential = -limit * trial / trial.norm();  // the evaluation's T, at the limit
    const Vec3 exact = continuous(c.spring, c.slip);
    const Vec3 trapezoid = 0.5 * span * (-kLaw.kt * c.spring + tangential);
    const Vec3 corrected = trapezoid + stick_to_slip_impulse(kLaw, c.spring, c.slip, span, tangential, limit);
    EXPECT_GT((trapezoid - exact).norm(), 0.25 * exact.norm());
    EXPECT_LT((corrected - exact).norm(), c.bound * exact.norm()) << "spring " << c.spring.transpose();
  }
  // A spring already at the limit, or a slip that does not reach it, needs nothing.
  EXPECT_EQ(stick_to_slip_impulse(kLaw, Vec3(reach, 0, 0), Vec3(reach, 0, 0), span, Vec3(-limit, 0, 0), limit).norm(), 0.0);
  EXPECT_EQ(stick_to_slip_impulse(kLaw, Vec3(0.2 * reach, 0, 0), Vec3(0.3 * reach, 0, 0), span, Vec3(-limit, 0, 0), limit).norm(), 0.0);
}

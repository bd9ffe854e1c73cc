// Head-on impacts, bead-bead and bead-vane: the restitution coefficient equals e and the contact
// lasts pi / omega_d, omega_d = sqrt(Kn/m* - (bn/2m*)^2), with m* = m/2 (pair) or m (vane):
// the damped linear oscillator of SPEC §3, solved by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "helpers.hpp"
#include "simulation.hpp"

using namespace vanedem;

namespace {

struct Impact {
  double restitution;  // - (normal relative velocity after) / (before)
  double duration;     // s, time with overlap > 0, gap crossings interpolated linearly
};

// Runs until the bodies have separated; gap(sim) is the surface separation (m), speed(sim) the
// normal approach speed (m/s, > 0 when approaching).
template <class Gap, class Speed>
Impact collide(Simulation& sim, Gap gap, Speed speed) {
  const double v_before = speed(sim);
  double t_in = -1, t_out = -1;
  double g_prev = gap(sim), t_prev = sim.time();
  while (t_out < 0) {
    sim.step();
    const double g = gap(sim);
    if (t_in < 0 && g_prev >= 0 && g < 0) t_in = t_prev + (sim.time() - t_prev) * g_prev / (g_prev - g);
    if (t_in >= 0 && g_prev < 0 && g >= 0) t_out = t_prev + (sim.time() - t_prev) * g_prev / (g_prev - g);
    g_prev = g;
    t_prev = sim.time();
    if (sim.steps() > 1000000) ADD_FAILURE() << "no separation";
  }
  return {-speed(sim) / v_before, t_out - t_in};
}

double expected_duration(double m_eff, const Params& p) {
  const double bn = normal_damping(m_eff, p.kn, p.restitution);
  return M_PI / std::sqrt(p.kn / m_eff - std::pow(bn / (2 * m_eff), 2));
}

}  // namespace

// The dashpot makes the normal force of Eq. 1 jump, from 0 to bn v_in when the surfaces meet and
// from -bn v_out to 0 when they part, each somewhere inside a time step: each jump changes the
// relative velocity by up to (bn/m*) v dt / 2 = zeta omega_0 dt v, so e errs by up to
// 2 zeta omega_0 dt depending on where in the steps the contact starts and ends. The 0.5 % is
// checked at dt = tc/200 for several such phases (initial gaps); at the default dt = tc/50 the
// bound above.
struct Case {
  double restitution, dt_fraction, tolerance;
};

class Restitution : public ::testing::TestWithParam<Case> {};

TEST_P(Restitution, BeadBead) {
  const Case k = GetParam();
  for (double gap_in_radii : {0.1, 0.1371, 0.1733}) {
    Params p = test_setup::quiet_params();
    p.restitution = k.restitution;
    p.dt_fraction = k.dt_fraction;
    const double R = p.radius;
    Beads b = test_setup::beads_at({Vec3(0.5, 0.1, 0.0), Vec3(0.5 + 2 * R + gap_in_radii * R, 0.1, 0.0)});
    b.velocity[0] = Vec3(1.0, 0, 0);
    b.velocity[1] = Vec3(-1.0, 0, 0);
    Simulation sim(p, b);
    auto gap = [&](const Simulation& s) { return (s.beads().position[1] - s.beads().position[0]).norm() - 2 * R; };
    auto speed = [](const Simulation& s) { return s.beads().velocity[0].x() - s.beads().velocity[1].x(); };
    const Impact impact = collide(sim, gap, speed);
    const double m = derive(p).mass;
    EXPECT_NEAR(impact.restitution, p.restitution, k.tolerance * p.restitution) << "gap " << gap_in_radii << " R";
    EXPECT_NEAR(impact.duration, expected_duration(m / 2, p), 0.01 * expected_duration(m / 2, p));
  }
}

TEST_P(Restitution, BeadVane) {
  const Case k = GetParam();
  for (double gap_in_radii : {0.1, 0.1371, 0.1733}) {
    Params p = test_setup::quiet_params();
    p.restitution = k.restitution;
    p.dt_fraction = k.dt_fraction;
    const double R = p.radius;
    Beads b = test_setup::beads_at({Vec3(0.5, R + gap_in_radii * R, 0.0)});
    b.velocity[0] = Vec3(0, -1.0, 0);
    Simulation sim(p, b);
    auto gap = [&](const Simulation& s) { return s.beads().position[0].y() - R; };
    auto speed = [](const Simulation& s) { return -s.beads().velocity[0].y(); };
    const Impact impact = collide(sim, gap, speed);
    const double m = derive(p).mass;
    EXPECT_NEAR(impact.restitution, p.restitution, k.tolerance * p.restitution) << "gap " << gap_in_radii << " R";
    EXPECT_NEAR(impact.duration, expected_duration(m, p), 0.01 * expected_duration(m, p));
  }
}

// 2 zeta omega_0 dt at dt = tc/50, with omega_0 tc = pi / sqrt(1 - zeta^2) for the pair (m* = m/2,
// the larger omega_0 of the two kinds of contact).
double default_dt_bound(double e) {
  const double zeta = -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e));
  return 2 * zeta * 0.02 * M_PI / std::sqrt(1 - zeta * zeta);
}

// The paper's e = 0.2, and two others to show the damping formula holds beyond it.
INSTANTIATE_TEST_SUITE_P(
    Coefficients, Restitution,
    ::testing::Values(Case{0.2, 0.005, 0.005}, Case{0.5, 0.005, 0.005}, Case{0.9, 0.005, 0.005},
                      Case{0.2, 0.02, default_dt_bound(0.2)}, Case{0.5, 0.02, default_dt_bound(0.5)}));

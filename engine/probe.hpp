#pragma once
// The probe (SPEC §4): a box fixed on the vane, x' in [x_p - w, x_p + w], z in [z_min, z_max],
// touching the vane, where the pressing bead-vane contacts give the effective friction (Eq. 7)
// and the beads the sliding ratio (Eq. 8). An observer: it reads the simulation and changes nothing.
#include <cmath>

#include "simulation.hpp"

namespace vanedem {

struct ProbeReading {
  // Over the pressing contacts (N > 0), the effective friction's (SPEC §4, Eq. 7)
  double sum_tangential = 0.0;  // N, sum of |T|
  double sum_normal = 0.0;      // N, sum of N
  Vec3 sum_tangential_vector{0, 0, 0};  // N, sum of the vectors T, vane-frame components
  long long contacts = 0;
  // Over every contact in the probe, pulling ones (N <= 0, T = 0) too: the second series of SPEC §4
  double sum_tangential_all = 0.0;  // N
  double sum_normal_all = 0.0;      // N
  long long contacts_all = 0;
  // Over the beads touching the vane in the probe
  double sum_sliding_ratio = 0.0;  // sum over beads of Rs
  long long sliding_ratio_beads = 0;
};

// Beads whose radial velocity relative to the vane is below this are left out of Rs.
inline constexpr double kSlidingRatioMinSpeed = 1e-3;  // m/s

// Sliding ratio of a bead on the vane: |x_dot + R w'_z| / |x_dot|, x_dot its radial velocity
// relative to the vane, w'_z = w_z - Omega its spin about z relative to the vane: x_dot + R w'_z
// is the radial velocity of its contact point relative to the vane (the paper's x_dot - R theta_dot).
inline double sliding_ratio(double radial_velocity, double spin_z_relative, double radius) {
  return std::fabs(radial_velocity + radius * spin_z_relative) / std::fabs(radial_velocity);
}

// The probe's reading of the last force evaluation. A contact's point on the vane is its bead's
// centre in the vane's turning frame (x' along the vane, z' up it), and its tangential force the
// spring's, T = -Kt dt (contact_law.hpp), in the components of that frame.
inline ProbeReading read_probe(const Simulation& sim, const MeasurementParams& p) {
  const double omega = sim.derived().omega, radius = sim.params().radius;
  const ContactParams& law = sim.derived().wall_law;
  const TurningFrame frame = sim.vane().frame(sim.time());
  const TurningFrame blade = sim.vane().blade(0, sim.time());
  ProbeReading r;
  for (const int k : sim.beads_on_vane0()) {
    const WallContact& c = sim.vane_contact(k, 0);
    const Vec3 point = blade.to_local(sim.beads().position[k]);
    if (!c.touching || std::fabs(point.x() - p.probe_x_center) > p.probe_half_width ||
        point.z() < p.probe_z_min || point.z() > p.probe_z_max)
      continue;
    r.sum_tangential_all += c.tangential;
    r.sum_normal_all += c.normal;
    ++r.contacts_all;
    if (c.normal > 0.0) {
      r.sum_tangential += c.tangential;
      r.sum_normal += c.normal;
      r.sum_tangential_vector += spring_force(law, c.spring);
      ++r.contacts;
    }
    const Vec3& x = sim.beads().position[k];
    const Vec3 v_rel = sim.beads().velocity[k] - sim.vane().velocity_at(x);
    const double radial = v_rel.dot(frame.radial);
    if (std::fabs(radial) < kSlidingRatioMinSpeed) continue;
    r.sum_sliding_ratio += sliding_ratio(radial, sim.beads().spin[k].z() - omega, radius);
    ++r.sliding_ratio_beads;
  }
  return r;
}

}  // namespace vanedem

#pragma once
// Velocity Verlet, in kick-drift-kick form (as LAMMPS and LIGGGHTS); see Simulation::step for the
// velocities the velocity-dependent forces see.
#include <cmath>
#include <vector>

#include "beads.hpp"

namespace vanedem {

// v += h F / m and, when rotations are free, w += h torque / I.
inline void kick(std::vector<Vec3>& velocity, std::vector<Vec3>& spin, const std::vector<Vec3>& force,
                 const std::vector<Vec3>& torque, double h, double mass, double inertia, bool rotations) {
  const double a = h / mass, c = h / inertia;
  for (std::size_t k = 0; k < velocity.size(); ++k) velocity[k] += a * force[k];
  if (rotations)
    for (std::size_t k = 0; k < spin.size(); ++k) spin[k] += c * torque[k];
}
inline void kick(Beads& b, const std::vector<Vec3>& force, const std::vector<Vec3>& torque,
                 double h, double mass, double inertia, bool rotations) {
  kick(b.velocity, b.spin, force, torque, h, mass, inertia, rotations);
}

// The first half of a step, in one pass: v += h F/m, w += h torque/I (when rotations are free),
// x += dt v, and the velocities predicted at the new time with the same forces, v + h F/m.
inline void kick_drift_predict(Beads& b, std::vector<Vec3>& predicted_velocity, std::vector<Vec3>& predicted_spin,
                               const std::vector<Vec3>& force, const std::vector<Vec3>& torque, double h,
                               double dt, double mass, double inertia, bool rotations) {
  const double a = h / mass, c = h / inertia;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Vec3 dv = a * force[k];
    b.velocity[k] += dv;
    b.position[k] += dt * b.velocity[k];
    predicted_velocity[k] = b.velocity[k] + dv;
  }
  if (rotations)
    for (std::size_t k = 0; k < b.size(); ++k) {
      const Vec3 dw = c * torque[k];
      b.spin[k] += dw;
      predicted_spin[k] = b.spin[k] + dw;
    }
}

// The second half: v += h F/m, w += h torque/I; returns the first bead whose velocity or spin is
// not finite, or -1.
inline long kick_and_check(Beads& b, const std::vector<Vec3>& force, const std::vector<Vec3>& torque,
                           double h, double mass, double inertia, bool rotations) {
  const double a = h / mass, c = h / inertia;
  double sum = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    b.velocity[k] += a * force[k];
    sum += b.velocity[k].squaredNorm();
  }
  if (rotations)
    for (std::size_t k = 0; k < b.size(); ++k) {
      b.spin[k] += c * torque[k];
      sum += b.spin[k].squaredNorm();
    }
  if (std::isfinite(sum)) return -1;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (!std::isfinite(b.velocity[k].squaredNorm() + b.spin[k].squaredNorm())) return static_cast<long>(k);
  return 0;  // the sum overflowed without any bead being infinite: report bead 0's state
}

// x += dt v.
inline void drift(Beads& b, double dt) {
  for (std::size_t k = 0; k < b.size(); ++k) b.position[k] += dt * b.velocity[k];
}

}  // namespace vanedem

#pragma once
// Velocity Verlet, in kick-drift-kick form (as LAMMPS and LIGGGHTS); see Simulation::step for the
// velocities the velocity-dependent forces see.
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

// x += dt v.
inline void drift(Beads& b, double dt) {
  for (std::size_t k = 0; k < b.size(); ++k) b.position[k] += dt * b.velocity[k];
}

}  // namespace vanedem

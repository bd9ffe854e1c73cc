#pragma once
// Velocity Verlet, in kick-drift-kick form (as LAMMPS and LIGGGHTS); see Simulation::step for the
// velocities the velocity-dependent forces see.
#include <cmath>
#include <vector>

#include "beads.hpp"

namespace vanedem {

// The vectors of a vector<Vec3> as one flat array of 3 n doubles (Eigen's Vector3d is three
// packed doubles), so that the loops below vectorise.
inline double* flat(std::vector<Vec3>& v) { return v.empty() ? nullptr : v[0].data(); }
inline const double* flat(const std::vector<Vec3>& v) { return v.empty() ? nullptr : v[0].data(); }
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

// The first half of a step, in one pass: v += h F/m, w += h torque/I (when rotations are free),
// x += dt v, and the velocities predicted at the new time with the same forces, v + h F/m.
inline void kick_drift_predict(Beads& b, std::vector<Vec3>& predicted_velocity, std::vector<Vec3>& predicted_spin,
                               const std::vector<Vec3>& force, const std::vector<Vec3>& torque, double h,
                               double dt, double mass, double inertia, bool rotations) {
  const double a = h / mass, c = h / inertia;
  const std::size_t n = 3 * b.size();
  double* v = flat(b.velocity);
  double* x = flat(b.position);
  double* pv = flat(predicted_velocity);
  const double* f = flat(force);
  for (std::size_t k = 0; k < n; ++k) {
    const double dv = a * f[k];
    v[k] += dv;
    x[k] += dt * v[k];
    pv[k] = v[k] + dv;
  }
  if (rotations) {
    double* w = flat(b.spin);
    double* pw = flat(predicted_spin);
    const double* t = flat(torque);
    for (std::size_t k = 0; k < n; ++k) {
      const double dw = c * t[k];
      w[k] += dw;
      pw[k] = w[k] + dw;
    }
  }
}

// The second half: v += h F/m, w += h torque/I; returns the first bead whose velocity or spin is
// not finite, or -1.
inline long kick_and_check(Beads& b, const std::vector<Vec3>& force, const std::vector<Vec3>& torque,
                           double h, double mass, double inertia, bool rotations) {
  const double a = h / mass, c = h / inertia;
  const std::size_t n = 3 * b.size();
  double* v = flat(b.velocity);
  const double* f = flat(force);
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    v[k] += a * f[k];
    sum += v[k] * v[k];
  }
  if (rotations) {
    double* w = flat(b.spin);
    const double* t = flat(torque);
    for (std::size_t k = 0; k < n; ++k) {
      w[k] += c * t[k];
      sum += w[k] * w[k];
    }
  }
  if (std::isfinite(sum)) return -1;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (!std::isfinite(b.velocity[k].squaredNorm() + b.spin[k].squaredNorm())) return static_cast<long>(k);
  return 0;  // the sum overflowed without any bead being infinite: report bead 0's state
}

}  // namespace vanedem

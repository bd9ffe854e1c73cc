#pragma once
// Velocity Verlet, in kick-drift-kick form (as LAMMPS and LIGGGHTS); contact_law.hpp says which
// velocities the velocity-dependent forces see.
#include <algorithm>
#include <cmath>
#include <vector>

#include "beads.hpp"
#include "threads.hpp"

namespace vanedem {

// The vectors of a vector<Vec3> as one flat array of 3 n doubles (Eigen's Vector3d is three
// packed doubles), so that the loops below vectorise.
inline double* flat(std::vector<Vec3>& v) { return v.empty() ? nullptr : v[0].data(); }
inline const double* flat(const std::vector<Vec3>& v) { return v.empty() ? nullptr : v[0].data(); }
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

// The loops of the two half steps over elements [begin, end) of the flat arrays (distinct arrays:
// __restrict lets them vectorise; begin is a multiple of 3), in integrator.cpp: built for AVX2 as
// well as for the baseline x86-64 (SSE2), the one the processor has chosen when the program
// loads. Each element's operations are the same in both (no fused multiply-add), so the results
// are bit for bit the same on every x86-64 processor.
// Returns the largest |v| of a component over the drift (m/s), for the neighbour list's bound on
// how far the beads moved (NeighbourList::update).
double kick_drift_predict_part(double* __restrict v, double* __restrict x, double* __restrict pv,
                               const double* __restrict f, double a, double dt, long begin, long end);
void kick_spin_part(double* __restrict w, const double* __restrict t, double c, long begin, long end);
// Returns the sum of the squares of the new v (only whether it is finite matters).
double kick_part(double* __restrict v, const double* __restrict f, double a, long begin, long end);

// How the beads are shared among threads: thread t of a team takes the ranges t, t + team, ...
// of beads [start[r], start[r+1]) (those of the force loop, so that each thread moves the beads
// whose forces it computed, and their data stay in its cache). {0, n}: one range, one thread.
struct BeadRanges {
  const std::vector<int>& start;
  int threads;
  template <class Body>  // body(first, last): elements [3 first, 3 last) of the flat arrays
  void run(Body&& body) const {
    const int ranges = static_cast<int>(start.size()) - 1;
    in_parallel(threads, [&](int t, int team) {
      for (int r = t; r < ranges; r += team) body(3L * start[r], 3L * start[r + 1], t);
    });
  }
};

// The first half of a step, in one pass: v += h F/m, w += h torque/I (when rotations are free),
// x += dt v, and the velocities predicted at the new time with the same forces, v + h F/m (the
// dashpots' overlap rates, contact_law.hpp: only the normal relative velocity counts there, to
// which the spins add nothing, so no spin is predicted). Returns the largest |v| of a velocity
// component in the drift (m/s). The forces are the last evaluation's, gravity's among them
// (Simulation::gravity_forces).
inline double kick_drift_predict(Beads& b, std::vector<Vec3>& predicted_velocity, const std::vector<Vec3>& force,
                               const std::vector<Vec3>& torque, double h, double dt, double mass,
                               double inertia, bool rotations, const BeadRanges& ranges) {
  const double a = h / mass, c = h / inertia;
  double fastest[kMaxThreads] = {};  // per thread
  ranges.run([&](long begin, long end, int t) {
    fastest[t] = std::max(fastest[t], kick_drift_predict_part(flat(b.velocity), flat(b.position),
                                                              flat(predicted_velocity), flat(force), a, dt,
                                                              begin, end));
    if (rotations) kick_spin_part(flat(b.spin), flat(torque), c, begin, end);
  });
  return *std::max_element(fastest, fastest + ranges.threads);
}

// The second half: v += h F/m, w += h torque/I; returns the first bead whose velocity or spin is
// not finite, or -1.
inline long kick_and_check(Beads& b, const std::vector<Vec3>& force, const std::vector<Vec3>& torque,
                           double h, double mass, double inertia, bool rotations, const BeadRanges& ranges) {
  const double a = h / mass, c = h / inertia;
  double sums[kMaxThreads] = {};  // of squares, per thread: not finite if any is not
  ranges.run([&](long begin, long end, int thread) {
    sums[thread] += kick_part(flat(b.velocity), flat(force), a, begin, end);
    if (rotations) sums[thread] += kick_part(flat(b.spin), flat(torque), c, begin, end);
  });
  double sum = 0.0;
  for (int k = 0; k < kMaxThreads; ++k) sum += sums[k];
  if (std::isfinite(sum)) return -1;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (!std::isfinite(b.velocity[k].squaredNorm() + b.spin[k].squaredNorm())) return static_cast<long>(k);
  return 0;  // the sum overflowed without any bead being infinite: report bead 0's state
}

}  // namespace vanedem

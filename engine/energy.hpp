#pragma once
// Kinetic energies of the beads, lab frame (paper Eq. 9), in J.
#include "simulation.hpp"
#include "state_io.hpp"
#include "threads.hpp"

namespace vanedem {

struct KineticEnergy {
  double translational = 0.0;
  double rotational = 0.0;
};

inline KineticEnergy kinetic_energy(const Simulation& sim) {
  KineticEnergy e;
  const Beads& b = sim.beads();
  for (std::size_t k = 0; k < b.size(); ++k) {
    e.translational += b.velocity[k].squaredNorm();
    e.rotational += b.spin[k].squaredNorm();
  }
  e.translational *= 0.5 * sim.derived().mass;
  e.rotational *= 0.5 * sim.derived().inertia;
  return e;
}

// Power of gravity on the beads now, W: sum m g.v (read at every step: on the run's threads,
// each summing a share of the beads).
inline double gravity_power(const Simulation& sim) {
  const Vec3& weight = sim.weight();
  const auto& v = sim.beads().velocity;
  double sums[kMaxThreads] = {};
  in_parallel(sim.threads(), [&](int t, int team) {
    const auto [begin, end] = share(static_cast<long>(v.size()), t, team);
    double p = 0.0;
    for (long k = begin; k < end; ++k) p += weight.dot(v[k]);
    sums[t] = p;
  });
  double p = 0.0;
  for (const double s : sums) p += s;
  return p;
}

// A running sum of per-step increments w_n read as the trapezoidal rule:
// w_0/2 + w_1 + ... + w_{n-1} + w_n/2. Velocity Verlet changes the kinetic energy between whole
// steps by that rule, so the work and losses summed this way balance it to second order in dt.
class TrapezoidSum {
 public:
  void add(double w) {
    if (count_ == 0) first_ = w;
    sum_ += w;
    last_ = w;
    ++count_;
  }
  double value() const { return count_ == 0 ? 0.0 : sum_ - 0.5 * first_ - 0.5 * last_; }
  // Its part of a checkpoint (state_io.hpp).
  template <class Self, class Io>
  static void checkpoint_fields(Self& s, Io& io) {
    io.value(s.sum_);
    io.value(s.first_);
    io.value(s.last_);
    io.value(s.count_);
  }

 private:
  double sum_ = 0.0, first_ = 0.0, last_ = 0.0;
  long long count_ = 0;
};

}  // namespace vanedem

#pragma once
// Shared set-ups for the tests: parameters of a clean case and beads placed by hand.
#include "beads.hpp"
#include "params.hpp"

namespace vanedem::test_setup {

// The paper's contact parameters with no gravity, a static vane, no snapshots.
inline Params quiet_params() {
  Params p;
  p.g = {0.0, 0.0, 0.0};
  p.rpm = 0.0;
  p.snapshot_interval = 0.0;
  return p;
}

inline Beads beads_at(std::initializer_list<Vec3> positions) {
  Beads b;
  for (const Vec3& x : positions) {
    b.position.push_back(x);
    b.velocity.push_back(Vec3::Zero());
    b.spin.push_back(Vec3::Zero());
  }
  return b;
}

}  // namespace vanedem::test_setup

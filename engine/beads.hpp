#pragma once
// The state of the beads, lab frame, SI: positions (m), velocities (m/s), spins (rad/s).
#include <vector>

#include "vec3.hpp"

namespace vanedem {

struct Beads {
  std::vector<Vec3> position, velocity, spin;
  std::size_t size() const { return position.size(); }
};

}  // namespace vanedem

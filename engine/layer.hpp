#pragma once
// A bead's layer from a plane (SPEC §4, figs 2, 6, 7): layers 2R thick counted from the plane, 0
// for 0 <= d < 2R, 1 for 2R <= d < 4R, ... (d the distance of the bead's centre, m). The one
// definition: the engine writes /snapshots/initial_layer with it (run.cpp, lammps_import.cpp)
// and ParaView's layer attributes (xdmf_writer.cpp); figures/vanedem_data.py's layer_index, for
// the layers at later snapshots, is tested against it (tests/python/test_output_layout.py).
#include <cmath>
#include <cstdint>

namespace vanedem {

inline std::int64_t layer_index(double distance, double radius) {
  return static_cast<std::int64_t>(std::floor(distance / (2.0 * radius)));
}

}  // namespace vanedem

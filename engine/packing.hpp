#pragma once
// The beads at t = 0 (SPEC §2): whole beads placed at random without overlap in a box, or read
// from a CSV file. Positions are given in the vane frame, which is the lab frame at t = 0.
#include <string>

#include "beads.hpp"
#include "params.hpp"

namespace vanedem {

// Random sequential placement, seeded: the same seed gives the same packing. Throws InputError
// when the box cannot hold the beads.
Beads random_packing(const PhysicsParams& p);

// CSV with header x,y,z[,vx,vy,vz][,wx,wy,wz] (m, m/s, rad/s). Throws InputError naming the
// file and line for unreadable files, malformed lines, unknown columns and overlapping beads.
Beads read_bead_file(const std::string& path, double radius);

// The beads of a run: the file if particles.file is set (path resolved by the caller), else the box.
Beads initial_beads(const PhysicsParams& p);

}  // namespace vanedem

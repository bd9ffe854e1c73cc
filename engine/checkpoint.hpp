#pragma once
// A run's checkpoint (docs/robustness.md, "Checkpoints and resume"): the complete state of the
// simulation and of the recorder, with what the state is of (engine version and revision, the
// experiment's text and overrides, the thread count), in one file beside the unfinished output,
// OUT.h5.checkpoint:
//
//   8 bytes   "VDEMCKP1"
//   8 bytes   n, the length of the body (little-endian unsigned)
//   n bytes   the body: the header's fields (state_io.hpp: each text a length and its bytes),
//             then the run's counters, the simulation's state and the recorder's
//   8 bytes   the FNV-1a 64-bit hash of the body
//
// It is written to OUT.h5.checkpoint.tmp, synced to the disk, renamed over the last one and the
// directory synced, so that at any moment the file is a whole checkpoint: the last or the one
// before. A checkpoint that is truncated, or whose hash does not match its body, is refused.
#include <cstdint>
#include <string>

namespace vanedem {

struct CheckpointHeader {
  std::string engine_version, source_revision;  // version.hpp of the engine that wrote it
  std::string experiment_file, experiment_toml, overrides;  // as the run's attributes hold them
  std::int64_t threads = 1;
  std::int64_t steps = 0;
  double time = 0.0;  // s, simulated
};

struct Checkpoint {
  CheckpointHeader header;
  std::string state;  // the rest of the body (read by the run with StateReader)
};

// FNV-1a, 64 bits, of a byte string; of several in turn, when each is given the hash of those
// before it as `hash` (by default the function's offset basis: the hash of nothing).
inline constexpr std::uint64_t kFnv1a64Basis = 14695981039346656037ull;
std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t hash = kFnv1a64Basis);

// Writes the checkpoint safely (see above); throws std::runtime_error naming the file and why.
void write_checkpoint(const std::string& path, const CheckpointHeader& header, const std::string& state);
// Reads and checks one; throws InputError naming the file and what is wrong with it.
Checkpoint read_checkpoint(const std::string& path);

// Syncs a file (or directory) to the disk; throws std::runtime_error on failure.
void sync_path(const std::string& path);

}  // namespace vanedem

#pragma once
// Verlet list of bead pairs closer than 2R + skin, built from a hashed cell grid, rebuilt when two
// beads together may have closed the skin since the last build (see update), so that the cost of a
// step grows linearly with the number of beads. Each pair carries its contact history (the
// tangential spring, ...) from one build to the next. The history is kept apart from the pairs:
// the force loop tests every listed pair at every step and needs only its two beads and whether
// it touched (12 bytes a pair), the history only for the few that touch. The flag is an int32,
// not a char: a store through a char may alias anything, and the compiler then reloads
// everything else in the force loop after it (docs/performance.md, "Measurements behind the
// code's choices").
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "vec3.hpp"

namespace vanedem {

class StateWriter;
class StateReader;

struct BeadPair {
  int i, j;  // i < j (the list holds each pair once, ordered by (i, j))
};

// A touching pair's contact history, from one force evaluation to the next: its tangential spring,
// and its dashpot's force at the last evaluation (for the release's partial step,
// partial_step.hpp, and the energy ledger, simulation.hpp; with the overlap, which the positions
// give, it makes the normal force).
struct PairHistory {
  Vec3 spring{0, 0, 0};        // m, accumulated tangential displacement, lab frame
  double damping_force = 0.0;  // N, the dashpot's part of the normal force
  std::int32_t sliding = 0;    // 1: at the Coulomb limit (the stick-to-slip kink, partial_step.hpp)
  std::int32_t unused = 0;     // (no padding: a checkpoint's bytes are all set)
};

class NeighbourList {
 public:
  // omega: rad/s, the vanes' rate of turn about +z (see update); threads: of the build.
  NeighbourList(double radius, double skin, double omega = 0.0, int threads = 1);
  // Rebuilds the list if needed; returns true if it did. moved: m, a bound on how far any bead
  // moved since the last call (infinity: not known); while the bounds' sum since the build is
  // under half the skin, no two beads can have closed it, and the positions are not looked at.
  // Nor are they while the bounds' sum since the last look is under half the room the lab-frame
  // displacements left then (see update).
  bool update(const std::vector<Vec3>& positions, double time,  // time: s
              double moved = std::numeric_limits<double>::infinity());
  const std::vector<BeadPair>& pairs() const { return pairs_; }
  // Listed pair q's contact history: whether it touched at the last force evaluation (0 or 1),
  // and what it held then (zero when it did not).
  std::vector<std::int32_t>& touching() { return touching_; }
  const std::vector<std::int32_t>& touching() const { return touching_; }
  std::vector<PairHistory>& history() { return history_; }
  const std::vector<PairHistory>& history() const { return history_; }
  long long builds() const { return builds_; }
  long long looks() const { return looks_; }  // the updates that looked at the positions
  // The pairs of bead i are pairs()[first_pair(i) .. first_pair(i + 1)).
  int first_pair(int i) const { return pair_start_[i]; }
  // The list's part of a checkpoint (state_io.hpp): the pairs, their histories, the positions and
  // time of the last build, the bounds since the last look and the room it left; what the next
  // update and build depend on. The cell grid is not in it: every build makes it again from the
  // positions.
  // (in the form of state_io.hpp; the pairs' index is checked against the pairs)
  template <class Self, class Io>
  static void checkpoint_fields(Self& list, Io& io);

 private:
  void build(const std::vector<Vec3>& positions);
  std::size_t slot(std::uint64_t key) const;  // the table slot of a cell key (or the empty slot for it)
  double cutoff_, skin_, cell_size_;  // m
  double moved_since_look_ = 0.0;  // m, the sum of update's bounds since the positions were looked at
  double room_ = 0.0;  // m, how far the bounds may add up from that look before the list can be stale
  double omega_;  // rad/s
  double built_time_ = 0.0;  // s, the time of the last build
  std::vector<BeadPair> pairs_;
  std::vector<std::int32_t> touching_;  // [pair], 0 or 1
  std::vector<PairHistory> history_;    // [pair]
  std::vector<int> pair_start_;     // pairs_[pair_start_[i] .. pair_start_[i+1]) have bead i first
  std::vector<std::vector<BeadPair>> found_;  // pairs found by each thread of the build: the first
  std::vector<std::size_t> found_count_;      // found_count_[t] of found_[t] (the rest is room)
  std::vector<int> fill_;                     // the counting sort's next place for each bead
  int threads_;
  std::vector<BeadPair> old_pairs_;  // the list before the last build (ordered by (i, j) too)
  std::vector<std::int32_t> old_touching_;
  std::vector<PairHistory> old_history_;
  std::vector<Vec3> built_at_;
  // hashed cell grid: an open-addressing table of the occupied cells, each with its beads
  struct Cell {
    std::uint64_t key;  // cell_key of its indices (cell_key.hpp), or empty
    int start, count;   // its beads: members_[start .. start + count)
  };
  std::vector<std::array<std::int64_t, 3>> cell_;  // [bead]: its cell's indices
  std::vector<Cell> table_;
  std::vector<int> members_;
  std::vector<std::size_t> bead_slot_;  // [bead]: its cell's slot
  std::vector<std::size_t> cells_in_order_;  // the occupied slots, in the order of their first bead
  std::size_t mask_ = 0;
  long long builds_ = 0, looks_ = 0;
};

}  // namespace vanedem

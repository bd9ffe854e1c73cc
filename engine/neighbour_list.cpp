#include "neighbour_list.hpp"

#include <cmath>

#include "cell_key.hpp"
#include "state_io.hpp"
#include "threads.hpp"

namespace vanedem {
namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

// The two largest of a set of squared displacements (m^2), and the sum of their square roots.
struct TwoLargest {
  double first = 0.0, second = 0.0;
  void add(double d2) {
    if (d2 > second) {
      second = std::min(d2, first);
      first = std::max(d2, first);
    }
  }
  double sum() const { return std::sqrt(first) + std::sqrt(second); }
};

// The 13 neighbour cells of a half shell: each pair of adjacent cells is visited from one side.
constexpr int kHalfShell[13][3] = {{1, 0, 0},  {1, 1, 0},  {0, 1, 0},   {-1, 1, 0}, {1, 0, 1},
                                   {1, 1, 1},  {0, 1, 1},  {-1, 1, 1},  {1, 0, -1}, {1, 1, -1},
                                   {0, 1, -1}, {-1, 1, -1}, {0, 0, 1}};

}  // namespace

NeighbourList::NeighbourList(double radius, double skin, double omega, int threads)
    : cutoff_(2.0 * radius + skin), skin_(skin), cell_size_(2.0 * radius + skin), omega_(omega),
      pair_start_(1, 0), found_(threads), threads_(threads) {}

// A pair left out of the list was farther apart than 2R + skin at the build, so it can touch
// only once the two beads' displacements since then add up to more than the skin: the list is
// rebuilt when the two largest displacements do. Distances are the same in every frame, so the
// displacements may be measured in any frame, and the list is kept while they are small in
// either of two: the lab frame (beads flying free) or the frame turning with the vanes at
// omega about +z (beads carried by a vane, whose lab speed is mostly the vane's).
//
// The bounds on how far the beads moved spare most of the looks. Right after a build no bead
// has moved: the list cannot be stale before the bounds add up to half the skin. A look that
// keeps the list finds the lab-frame sum S of the two largest displacements; as no bead moves
// farther than the bounds' sum m since, no two beads' lab displacements add up to more than
// S + 2 m, and the list cannot be stale (which needs that sum over the skin in both frames)
// before m reaches (skin - S) / 2. The next look waits till then: the list is rebuilt at the
// same step as if the positions were looked at every step. (The turning frame gives no such
// room: a bound on the beads' speeds in it is not known.)
bool NeighbourList::update(const std::vector<Vec3>& positions, double time, double moved) {
  bool rebuild = built_at_.size() != positions.size();
  moved_since_look_ += moved;
  if (!rebuild && moved_since_look_ < room_) return false;
  if (!rebuild) {
    ++looks_;
    // the rotation about z from the build's time to now, undone: x' = Rz(-angle) x
    const double angle = omega_ * (time - built_time_), c = std::cos(angle), s = std::sin(angle);
    const long n = static_cast<long>(positions.size());
    TwoLargest lab[kMaxThreads], turning[kMaxThreads];  // per thread
    in_parallel(threads_, [&](int t, int team) {
      const auto [begin, end] = share(n, t, team);
      for (long k = begin; k < end; ++k) {
        const Vec3& x = positions[k];
        const Vec3& x0 = built_at_[k];
        lab[t].add((x - x0).squaredNorm());
        const double dx = c * x.x() + s * x.y() - x0.x(), dy = -s * x.x() + c * x.y() - x0.y(), dz = x.z() - x0.z();
        turning[t].add(dx * dx + dy * dy + dz * dz);
      }
    });
    TwoLargest lab_all, turning_all;
    for (int t = 0; t < threads_; ++t) {
      for (const double d2 : {lab[t].first, lab[t].second}) lab_all.add(d2);
      for (const double d2 : {turning[t].first, turning[t].second}) turning_all.add(d2);
    }
    const double lab_sum = lab_all.sum();
    rebuild = lab_sum > skin_ && turning_all.sum() > skin_;
    // (less a margin far above the rounding of S, 1e-16 of it, so that the room is never more)
    room_ = lab_sum < skin_ ? std::max(0.0, 0.5 * (skin_ - lab_sum) - 1e-9 * skin_) : 0.0;
    moved_since_look_ = 0.0;
  }
  if (rebuild) {
    build(positions);
    built_time_ = time;
    moved_since_look_ = 0.0;
    room_ = 0.5 * skin_;
  }
  return rebuild;
}

std::size_t NeighbourList::slot(std::uint64_t key) const {
  std::size_t h = mix64(key) & mask_;
  while (table_[h].key != kEmpty && table_[h].key != key) h = (h + 1) & mask_;
  return h;
}

void NeighbourList::build(const std::vector<Vec3>& positions) {
  ++builds_;
  const int n = static_cast<int>(positions.size());
  built_at_.resize(n);
  // 1. The cell of every bead. Beads beyond the grid's range (2^20 cells from the origin) share
  //    the edge cell: correct, only slower. (Clamped as doubles: the conversion of a huge one is
  //    undefined.)
  cell_.resize(n);
  const double inv = 1.0 / cell_size_;
  in_parallel(threads_, [&](int t, int team) {
    const auto [begin, end] = share(n, t, team);
    std::copy(positions.begin() + begin, positions.begin() + end, built_at_.begin() + begin);
    for (long k = begin; k < end; ++k)
      for (int a = 0; a < 3; ++a)
        cell_[k][a] = static_cast<std::int64_t>(std::clamp(std::floor(positions[k][a] * inv),
                                                           static_cast<double>(-kCellOffset + 1),
                                                           static_cast<double>(kCellOffset - 2)));
  });
  // 2. Beads grouped by cell (a counting sort through an open-addressing table of cells), and the
  //    occupied cells listed in the order of their first bead.
  std::size_t size = 16;
  while (size < 2 * static_cast<std::size_t>(n) + 1) size <<= 1;
  mask_ = size - 1;
  table_.assign(size, Cell{kEmpty, 0, 0});
  bead_slot_.resize(n);
  cells_in_order_.clear();
  for (int k = 0; k < n; ++k) {
    const std::uint64_t key = cell_key(cell_[k][0], cell_[k][1], cell_[k][2]);
    const std::size_t h = slot(key);
    if (table_[h].key == kEmpty) cells_in_order_.push_back(h);
    table_[h].key = key;
    ++table_[h].count;
    bead_slot_[k] = h;
  }
  int start = 0;
  for (const std::size_t h : cells_in_order_) {
    table_[h].start = start;
    start += table_[h].count;
    table_[h].count = 0;
  }
  members_.resize(n);
  for (int k = 0; k < n; ++k) {  // in bead order, so members of a cell are in increasing order
    Cell& c = table_[bead_slot_[k]];
    members_[c.start + c.count++] = k;
  }
  // 3. The old list, ordered by (i, j) like the new one, is the contact history: kept aside.
  old_pairs_.swap(pairs_);
  old_touching_.swap(touching_);
  old_history_.swap(history_);
  if (pair_start_.size() != static_cast<std::size_t>(n) + 1) old_pairs_.clear();  // another bead set
  // 4. Pairs within the cutoff, cell by cell: each occupied cell with itself and its half shell,
  //    so that each pair is found once (the cells shared out among the threads). The cells are
  //    taken in the order of their first bead, not in the table's: vanedem's packings number the
  //    beads in spatial (Z-) order, so that the cells visited one after the other are near each
  //    other, and so are their beads in memory. (In the table's order, which a hash makes random, every
  //    cell's beads and its neighbours' were cache misses, which grow with the number of beads;
  //    docs/performance.md.) Every candidate is written, and counted only if within
  //    the cutoff: no branch on it (about one candidate in six is listed, in no order a branch
  //    predictor can follow). Room for all of a cell's candidates is made before they are tried.
  const double cut2 = cutoff_ * cutoff_;
  const long cells = static_cast<long>(cells_in_order_.size());
  found_count_.assign(threads_, 0);
  in_parallel(threads_, [&](int t, int team) {
    std::vector<BeadPair>& found = found_[t];
    std::size_t used = 0;
    BeadPair* out = found.data();
    const auto [begin, end] = share(cells, t, team);
    for (long m = begin; m < end; ++m) {
      const Cell& home = table_[cells_in_order_[m]];
      const int s0 = home.start, e0 = s0 + home.count;
      const auto& c = cell_[members_[s0]];
      int shell_start[13], shell_end[13], shell_cells = 0;
      std::size_t candidates = static_cast<std::size_t>(e0 - s0) * (e0 - s0 - 1) / 2;
      for (const auto& d : kHalfShell) {
        const Cell& other = table_[slot(cell_key(c[0] + d[0], c[1] + d[1], c[2] + d[2]))];
        if (other.key == kEmpty) continue;
        shell_start[shell_cells] = other.start;
        shell_end[shell_cells] = other.start + other.count;
        candidates += static_cast<std::size_t>(e0 - s0) * other.count;
        ++shell_cells;
      }
      if (used + candidates > found.size()) {
        found.resize(std::max(used + candidates, 2 * found.size()));
        out = found.data();
      }
      auto consider = [&](int a, int b) {
        out[used] = BeadPair{std::min(a, b), std::max(a, b)};
        used += (positions[a] - positions[b]).squaredNorm() < cut2;
      };
      for (int a = s0; a < e0; ++a)
        for (int b = a + 1; b < e0; ++b) consider(members_[a], members_[b]);
      for (int k = 0; k < shell_cells; ++k)
        for (int a = s0; a < e0; ++a)
          for (int b = shell_start[k]; b < shell_end[k]; ++b) consider(members_[a], members_[b]);
    }
    found_count_[t] = used;
  });
  // 5. The pairs ordered by their bead i (a counting sort, stable): the force loop shares the
  //    beads out among its threads by ranges of i. (Done in parallel too, it gave nothing
  //    measurable at 150 000 beads on 2 threads.)
  pair_start_.assign(n + 1, 0);
  for (int t = 0; t < threads_; ++t)
    for (std::size_t f = 0; f < found_count_[t]; ++f) ++pair_start_[found_[t][f].i + 1];
  for (int k = 0; k < n; ++k) pair_start_[k + 1] += pair_start_[k];
  pairs_.resize(pair_start_[n]);
  fill_.assign(pair_start_.begin(), pair_start_.end() - 1);
  for (int t = 0; t < threads_; ++t)
    for (std::size_t f = 0; f < found_count_[t]; ++f) pairs_[fill_[found_[t][f].i]++] = found_[t][f];
  //    Each bead's pairs are then ordered by their bead j, so that the list is ordered by (i, j)
  //    whatever the order the cells were visited in (and the force sums with it).
  in_parallel(threads_, [&](int t, int team) {
    const auto [begin, end] = share(n, t, team);
    for (long k = begin; k < end; ++k)
      std::sort(pairs_.begin() + pair_start_[k], pairs_.begin() + pair_start_[k + 1],
                [](const BeadPair& a, const BeadPair& b) { return a.j < b.j; });
  });
  // 6. Every pair starts untouched; then the pairs of the old list that were touching (a small
  //    share of the listed pairs) carry their history to the same pair in the new one, found among
  //    its bead i's pairs (both lists are ordered by (i, j)). A pair touching at the last force
  //    evaluation is still within the cutoff, unless a bead moved farther than the skin in one
  //    step. Both loops are shared among the threads; each old pair has its own new pair, so the
  //    second loop's writes never meet.
  touching_.resize(pairs_.size());
  history_.resize(pairs_.size());
  const long pair_count = static_cast<long>(pairs_.size()), old_count = static_cast<long>(old_pairs_.size());
  in_parallel(threads_, [&](int t, int team) {
    const auto [begin, end] = share(pair_count, t, team);
    std::fill(touching_.begin() + begin, touching_.begin() + end, 0);
    std::fill(history_.begin() + begin, history_.begin() + end, PairHistory{});
#pragma omp barrier
    const auto [old_begin, old_end] = share(old_count, t, team);
    for (long s = old_begin; s < old_end; ++s) {
      if (!old_touching_[s]) continue;
      const BeadPair& old = old_pairs_[s];
      for (int q = pair_start_[old.i], e = pair_start_[old.i + 1]; q < e && pairs_[q].j <= old.j; ++q)
        if (pairs_[q].j == old.j) {
          touching_[q] = 1;
          history_[q] = old_history_[s];
          break;
        }
    }
  });
}

// The checkpoint's part of the list (the header says what is in it).
template <class Self, class Io>
void NeighbourList::checkpoint_fields(Self& list, Io& io) {
  io.value(list.moved_since_look_);
  io.value(list.room_);
  io.value(list.looks_);
  io.value(list.built_time_);
  io.value(list.builds_);
  io.array(list.pairs_);
  io.array_of(list.touching_, list.pairs_.size(), "pair flags");
  io.array_of(list.history_, list.pairs_.size(), "pair histories");
  io.array(list.pair_start_);
  io.array(list.built_at_);
  if (list.pair_start_.empty() || list.pair_start_.back() != static_cast<int>(list.pairs_.size()))
    throw std::runtime_error("the state's neighbour list is inconsistent");
}
template void NeighbourList::checkpoint_fields(const NeighbourList&, StateWriter&);
template void NeighbourList::checkpoint_fields(NeighbourList&, StateReader&);

}  // namespace vanedem

#include "neighbour_list.hpp"

#include <cmath>

namespace vanedem {
namespace {

constexpr std::int64_t kCellOffset = 1 << 20;  // cell indices in [-2^20, 2^20) per axis
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

std::uint64_t pack_cell(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
  return (static_cast<std::uint64_t>(cx + kCellOffset) << 42) |
         (static_cast<std::uint64_t>(cy + kCellOffset) << 21) |
         static_cast<std::uint64_t>(cz + kCellOffset);
}

std::uint64_t hash_key(std::uint64_t k) {  // splitmix64 finaliser
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  k ^= k >> 31;
  return k;
}

// The 13 neighbour cells of a half shell: each pair of adjacent cells is visited from one side.
constexpr int kHalfShell[13][3] = {{1, 0, 0},  {1, 1, 0},  {0, 1, 0},   {-1, 1, 0}, {1, 0, 1},
                                   {1, 1, 1},  {0, 1, 1},  {-1, 1, 1},  {1, 0, -1}, {1, 1, -1},
                                   {0, 1, -1}, {-1, 1, -1}, {0, 0, 1}};

}  // namespace

NeighbourList::NeighbourList(double radius, double skin)
    : cutoff_(2.0 * radius + skin), half_skin2_(0.25 * skin * skin), cell_size_(2.0 * radius + skin) {}

bool NeighbourList::update(const std::vector<Vec3>& positions) {
  bool rebuild = built_at_.size() != positions.size();
  for (std::size_t k = 0; !rebuild && k < positions.size(); ++k)
    rebuild = (positions[k] - built_at_[k]).squaredNorm() > half_skin2_;
  if (rebuild) build(positions);
  return rebuild;
}

std::size_t NeighbourList::slot(std::uint64_t key) const {
  std::size_t h = hash_key(key) & mask_;
  while (table_key_[h] != kEmpty && table_key_[h] != key) h = (h + 1) & mask_;
  return h;
}

void NeighbourList::build(const std::vector<Vec3>& positions) {
  ++builds_;
  const int n = static_cast<int>(positions.size());
  built_at_ = positions;
  // 1. The cell of every bead. Beads beyond the grid's range (2^20 cells from the origin) share
  //    the edge cell: correct, only slower.
  cell_.resize(n);
  const double inv = 1.0 / cell_size_;
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a)
      cell_[k][a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(positions[k][a] * inv)),
                                             -kCellOffset + 1, kCellOffset - 2);
  // 2. Beads grouped by cell (a counting sort through an open-addressing table of cells).
  std::size_t size = 16;
  while (size < 2 * static_cast<std::size_t>(n) + 1) size <<= 1;
  mask_ = size - 1;
  table_key_.assign(size, kEmpty);
  table_start_.assign(size, 0);
  table_count_.assign(size, 0);
  bead_slot_.resize(n);
  for (int k = 0; k < n; ++k) {
    const std::uint64_t key = pack_cell(cell_[k][0], cell_[k][1], cell_[k][2]);
    const std::size_t h = slot(key);
    table_key_[h] = key;
    ++table_count_[h];
    bead_slot_[k] = h;
  }
  int start = 0;
  for (std::size_t h = 0; h < size; ++h) {
    table_start_[h] = start;
    start += table_count_[h];
    table_count_[h] = 0;
  }
  members_.resize(n);
  for (int k = 0; k < n; ++k) {  // in bead order, so members of a cell are in increasing order
    const std::size_t h = bead_slot_[k];
    members_[table_start_[h] + table_count_[h]++] = k;
  }
  // 3. Pairs within the cutoff, grouped by the bead i whose cell they were found from (its own
  //    cell with the beads after it, and its half shell).
  old_pairs_.swap(pairs_);
  old_start_.swap(start_);
  pairs_.clear();
  start_.assign(n + 1, 0);
  const double cut2 = cutoff_ * cutoff_;
  auto consider = [&](int i, int j) {
    if ((positions[i] - positions[j]).squaredNorm() < cut2) pairs_.push_back(BeadPair{std::min(i, j), std::max(i, j)});
  };
  for (int i = 0; i < n; ++i) {
    start_[i] = static_cast<int>(pairs_.size());
    {
      const std::size_t h = bead_slot_[i];
      for (int s = table_start_[h], e = s + table_count_[h]; s < e; ++s)
        if (members_[s] > i) consider(i, members_[s]);
    }
    for (const auto& d : kHalfShell) {
      const std::size_t h = slot(pack_cell(cell_[i][0] + d[0], cell_[i][1] + d[1], cell_[i][2] + d[2]));
      if (table_key_[h] == kEmpty) continue;
      for (int s = table_start_[h], e = s + table_count_[h]; s < e; ++s) consider(i, members_[s]);
    }
  }
  start_[n] = static_cast<int>(pairs_.size());
  // 4. Carry the contact history of the touching pairs: a pair was listed under one of its two
  //    beads in the old list.
  if (old_start_.size() != start_.size()) return;
  auto find_old = [&](int owner, int other) -> const BeadPair* {
    for (int s = old_start_[owner]; s < old_start_[owner + 1]; ++s) {
      const BeadPair& o = old_pairs_[s];
      if (o.i + o.j - owner == other) return &o;
    }
    return nullptr;
  };
  for (BeadPair& p : pairs_) {
    const BeadPair* o = find_old(p.i, p.j);
    if (!o) o = find_old(p.j, p.i);
    if (o && o->touching) {
      p.spring = o->spring;
      p.touching = true;
    }
  }
}

}  // namespace vanedem

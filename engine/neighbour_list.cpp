#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vanedem {
namespace {

constexpr std::int64_t kCellOffset = 1 << 20;  // cell indices in [-2^20, 2^20) per axis
constexpr std::int64_t kEmpty = -1;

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

}  // namespace

NeighbourList::NeighbourList(double radius, double skin)
    : cutoff_(2.0 * radius + skin), half_skin2_(0.25 * skin * skin), cell_(2.0 * radius + skin) {}

bool NeighbourList::update(const std::vector<Vec3>& positions) {
  bool rebuild = built_at_.size() != positions.size();
  for (std::size_t k = 0; !rebuild && k < positions.size(); ++k)
    rebuild = (positions[k] - built_at_[k]).squaredNorm() > half_skin2_;
  if (rebuild) build(positions);
  return rebuild;
}

void NeighbourList::build(const std::vector<Vec3>& positions) {
  ++builds_;
  const int n = static_cast<int>(positions.size());
  built_at_ = positions;
  // Cell of every bead, beads sorted by cell.
  cell_key_.resize(n);
  std::vector<std::int64_t> cx(n), cy(n), cz(n);
  const double inv = 1.0 / cell_;
  for (int k = 0; k < n; ++k) {
    cx[k] = static_cast<std::int64_t>(std::floor(positions[k].x() * inv));
    cy[k] = static_cast<std::int64_t>(std::floor(positions[k].y() * inv));
    cz[k] = static_cast<std::int64_t>(std::floor(positions[k].z() * inv));
    // Beads beyond the grid's range (over 2^20 cells from the origin) share the edge cell:
    // correct, only slower.
    cx[k] = std::clamp<std::int64_t>(cx[k], -kCellOffset + 1, kCellOffset - 2);
    cy[k] = std::clamp<std::int64_t>(cy[k], -kCellOffset + 1, kCellOffset - 2);
    cz[k] = std::clamp<std::int64_t>(cz[k], -kCellOffset + 1, kCellOffset - 2);
    cell_key_[k] = pack_cell(cx[k], cy[k], cz[k]);
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return cell_key_[a] != cell_key_[b] ? cell_key_[a] < cell_key_[b] : a < b;
  });
  // Open-addressing table: cell key -> [start, end) in order_.
  std::size_t size = 16;
  while (size < 2 * static_cast<std::size_t>(n) + 1) size <<= 1;
  table_key_.assign(size, kEmpty);
  table_start_.resize(size);
  table_end_.resize(size);
  const std::size_t mask = size - 1;
  for (int s = 0; s < n;) {
    const std::uint64_t key = cell_key_[order_[s]];
    int e = s;
    while (e < n && cell_key_[order_[e]] == key) ++e;
    std::size_t h = hash_key(key) & mask;
    while (table_key_[h] != kEmpty) h = (h + 1) & mask;
    table_key_[h] = static_cast<std::int64_t>(key);
    table_start_[h] = s;
    table_end_[h] = e;
    s = e;
  }
  // Pairs (i < j) within the cutoff, in order of i then j, so that the old list can be merged in.
  old_pairs_.swap(pairs_);
  pairs_.clear();
  const double cut2 = cutoff_ * cutoff_;
  for (int i = 0; i < n; ++i) {
    candidates_.clear();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint64_t key = pack_cell(cx[i] + dx, cy[i] + dy, cz[i] + dz);
          std::size_t h = hash_key(key) & mask;
          while (table_key_[h] != kEmpty && table_key_[h] != static_cast<std::int64_t>(key))
            h = (h + 1) & mask;
          if (table_key_[h] == kEmpty) continue;
          for (int s = table_start_[h]; s < table_end_[h]; ++s) {
            const int j = order_[s];
            if (j > i && (positions[i] - positions[j]).squaredNorm() < cut2) candidates_.push_back(j);
          }
        }
    std::sort(candidates_.begin(), candidates_.end());
    for (int j : candidates_) pairs_.push_back(BeadPair{i, j});
  }
  // Carry the contact history of pairs present in both lists.
  std::size_t o = 0;
  for (auto& p : pairs_) {
    while (o < old_pairs_.size() &&
           (old_pairs_[o].i < p.i || (old_pairs_[o].i == p.i && old_pairs_[o].j < p.j)))
      ++o;
    if (o < old_pairs_.size() && old_pairs_[o].i == p.i && old_pairs_[o].j == p.j) {
      p.spring = old_pairs_[o].spring;
      p.touching = old_pairs_[o].touching;
    }
  }
}

}  // namespace vanedem

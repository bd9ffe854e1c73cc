#include "packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "cell_key.hpp"
#include "errors.hpp"

namespace vanedem {
namespace {

// The engine's one random number generator: xoshiro256** (Blackman and Vigna), seeded by
// splitmix64 (cell_key.hpp's mix64): portable and identical everywhere, unlike the distributions
// of <random>.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& s : s_) {
      seed += 0x9e3779b97f4a7c15ULL;  // splitmix64's increment
      s = mix64(seed);
    }
  }
  double uniform() {  // [0, 1)
    const std::uint64_t r = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return static_cast<double>(r >> 11) * 0x1.0p-53;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

// A grid of cells of side 2R holding bead indices, to find overlaps in O(1). Each cell's beads
// are a list in the order they were added (find_near visits them in that order, which the
// relaxation's result depends on). The cells are a dense array when the beads are known to lie
// in a box of not too many cells (the random packing: an array index instead of a hash lookup,
// docs/performance.md), else a hash map from the cell to its
// list (a bead file, whose beads may lie anywhere). Both give the same cells, so the same order.
class OverlapGrid {
 public:
  explicit OverlapGrid(double radius) : r_(radius), inv_(1.0 / (2.0 * radius)) {}
  // Dense when [lo, hi] spans at most `most_cells` cells; every bead added must lie in it.
  OverlapGrid(double radius, const Vec3& lo, const Vec3& hi, std::size_t most_cells) : OverlapGrid(radius) {
    const auto a = cell(lo), b = cell(hi);
    std::size_t cells = 1;  // <= most_cells while dense_ (tested before multiplying: no overflow)
    dense_ = true;
    for (int k = 0; k < 3; ++k) {
      low_[k] = a[k];
      extent_[k] = b[k] - a[k] + 1;
      dense_ = dense_ && extent_[k] > 0 && static_cast<std::size_t>(extent_[k]) <= most_cells / cells;
      if (dense_) cells *= static_cast<std::size_t>(extent_[k]);
    }
    if (dense_) {
      head_.assign(cells, -1);
      tail_.assign(cells, -1);
    }
  }
  // Calls f(j) for every bead j in the cells around x, until f returns true; returns that j, or -1.
  template <class F>
  int find_near(const Vec3& x, F&& f) const {
    const auto c = cell(x);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const long s = find_slot(c[0] + dx, c[1] + dy, c[2] + dz);
          if (s < 0) continue;
          for (int j = head_[s]; j >= 0; j = next_[j])
            if (f(j)) return j;
        }
    return -1;
  }
  // Index of a bead closer than 2R (times 1 - 1e-12) to x, or -1.
  int overlapping(const Vec3& x, const std::vector<Vec3>& beads) const {
    const double d2 = 4.0 * r_ * r_ * (1.0 - 1e-12);
    return find_near(x, [&](int j) { return (beads[j] - x).squaredNorm() < d2; });
  }
  void add(const Vec3& x, int index) {
    const auto c = cell(x);
    long s = find_slot(c[0], c[1], c[2]);
    if (s < 0) {
      if (dense_) throw std::logic_error("OverlapGrid: a bead outside the grid's box");
      s = static_cast<long>(head_.size());
      slot_of_[cell_key(c[0], c[1], c[2])] = s;
      head_.push_back(-1);
      tail_.push_back(-1);
    }
    if (static_cast<std::size_t>(index) >= next_.size()) next_.resize(static_cast<std::size_t>(index) + 1, -1);
    next_[index] = -1;
    (tail_[s] < 0 ? head_[s] : next_[tail_[s]]) = index;
    tail_[s] = index;
  }

 private:
  // Cell indices are clamped to +-2^40 as doubles, before the conversion, which is undefined
  // beyond 2^63 (a coordinate of 1e300 m, or a tiny radius) and for NaN: far-away beads share
  // the edge cell, which is correct, only slower.
  std::array<std::int64_t, 3> cell(const Vec3& x) const {
    auto index = [&](double c) {
      const double f = std::floor(c * inv_);
      return static_cast<std::int64_t>(f < 0x1p40 ? (f > -0x1p40 ? f : -0x1p40) : 0x1p40);
    };
    return {index(x.x()), index(x.y()), index(x.z())};
  }
  long find_slot(std::int64_t a, std::int64_t b, std::int64_t c) const {  // the cell's list, or -1
    if (!dense_) {
      const auto it = slot_of_.find(cell_key(a, b, c));
      return it == slot_of_.end() ? -1 : it->second;
    }
    a -= low_[0];
    b -= low_[1];
    c -= low_[2];
    if (a < 0 || b < 0 || c < 0 || a >= extent_[0] || b >= extent_[1] || c >= extent_[2]) return -1;
    return static_cast<long>((a * extent_[1] + b) * extent_[2] + c);
  }
  double r_, inv_;
  bool dense_ = false;
  std::int64_t low_[3] = {0, 0, 0}, extent_[3] = {0, 0, 0};  // dense: the box's first cell, cells per axis
  std::unordered_map<std::uint64_t, long> slot_of_;  // hashed: a cell's list
  std::vector<int> head_, tail_;  // [list]: its first and last bead, or -1
  std::vector<int> next_;         // [bead]: the next bead of its cell's list, or -1
};

// The Morton (Z-order) key of a point's cell of side `cell`: the bits of the three cell indices
// (21 each, offset to be non-negative) interleaved, so that sorting by it keeps neighbours near
// each other in memory.
std::uint64_t morton_key(const Vec3& x, const Vec3& origin, double cell) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor((x[a] - origin[a]) / cell);
    const auto c = static_cast<std::uint64_t>(f < 0.0 ? 0.0 : (f > 0x1fffff ? 0x1fffff : f));
    for (int bit = 0; bit < 21; ++bit) key |= ((c >> bit) & 1u) << (3 * bit + a);
  }
  return key;
}

Beads with_zero_motion(std::vector<Vec3> positions) {
  Beads b;
  b.velocity.assign(positions.size(), Vec3::Zero());
  b.spin.assign(positions.size(), Vec3::Zero());
  b.position = std::move(positions);
  return b;
}

}  // namespace

Beads random_packing(const PhysicsParams& p) {
  const double R = p.radius;
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = p.box_min[a] + R;
    hi[a] = p.box_max[a] - R;
  }
  const double box_volume = (p.box_max[0] - p.box_min[0]) * (p.box_max[1] - p.box_min[1]) *
                            (p.box_max[2] - p.box_min[2]);
  const double filled = static_cast<double>(p.count) * 4.0 / 3.0 * M_PI * R * R * R / box_volume;
  auto too_many = [&](const std::string& why) {
    std::ostringstream msg;
    msg << "particles.count = " << p.count << ": the box cannot hold that many beads without overlap ("
        << 100.0 * filled << " % of its volume; " << why << ")";
    return InputError(msg.str());
  };
  // Random packings of spheres do not exceed 64 % (random close packing).
  if (filled > 0.64) throw too_many("random packings stay below 64 %");
  Rng rng(static_cast<std::uint64_t>(p.seed));
  auto random_point = [&] {
    Vec3 x;
    for (int a = 0; a < 3; ++a) x[a] = lo[a] + (hi[a] - lo[a]) * rng.uniform();
    return x;
  };
  // 1. Random sequential addition: each bead is tried at uniform random positions until it
  //    overlaps none placed before. It jams near 38 % of the box's volume (less in a small box,
  //    whose walls exclude more), and the paper's box is 32 % full, so the beads that find no place
  //    in a few hundred tries are placed anywhere, and step 2 removes their overlaps.
  const int tries = 500;
  // the grids below are dense arrays unless the box has more than 8 cells per bead (a few beads in
  // a huge box)
  const std::size_t most_cells = 8 * static_cast<std::size_t>(p.count) + (std::size_t{1} << 16);
  std::vector<Vec3> x;
  x.reserve(static_cast<std::size_t>(p.count));
  {
    OverlapGrid grid(R, lo, hi, most_cells);
    for (long long k = 0; k < p.count; ++k) {
      Vec3 c = random_point();
      for (int t = 1; t < tries && grid.overlapping(c, x) >= 0; ++t) c = random_point();
      grid.add(c, static_cast<int>(x.size()));
      x.push_back(c);
    }
  }
  // 2. Relaxation: push overlapping pairs apart (each by half the overlap, plus a margin) and
  //    keep the centres in the box, until no two beads overlap.
  const double margin = 1e-6 * R;
  const int max_sweeps = 2000;
  for (int sweep = 0;; ++sweep) {
    OverlapGrid grid(R, lo, hi, most_cells);
    for (std::size_t k = 0; k < x.size(); ++k) grid.add(x[k], static_cast<int>(k));
    bool any = false;
    for (std::size_t i = 0; i < x.size(); ++i)
      grid.find_near(x[i], [&](int j) {
        if (j <= static_cast<int>(i)) return false;
        Vec3 d = x[i] - x[j];
        double r = d.norm();
        if (r >= 2.0 * R) return false;
        any = true;
        if (r == 0.0) {
          d = Vec3(1.0, 0.0, 0.0);
          r = 1e-300;
        }
        const Vec3 push = (0.5 * (2.0 * R - r) + margin) * d / r;
        x[i] = (x[i] + push).cwiseMax(lo).cwiseMin(hi);
        x[j] = (x[j] - push).cwiseMax(lo).cwiseMin(hi);
        return false;  // every neighbour
      });
    if (!any) break;
    if (sweep == max_sweeps)
      throw too_many("still overlapping after " + std::to_string(max_sweeps) + " relaxation sweeps");
  }
  // 3. The beads numbered in Z-order of cells of side 2R: the order of placement is random, and a
  //    bead's neighbours would lie anywhere in memory (with 150 000 beads, far beyond the caches).
  std::vector<std::pair<std::uint64_t, Vec3>> keyed;
  keyed.reserve(x.size());
  for (const Vec3& c : x) keyed.emplace_back(morton_key(c, lo, 2.0 * R), c);
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = keyed[k].second;
  return with_zero_motion(std::move(x));
}

Beads read_bead_file(const std::string& path, double radius) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the bead file");
  const std::vector<std::string> known = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};
  std::vector<int> column_of;  // CSV column -> index in `known`
  std::string line;
  long long line_no = 0;
  bool have_header = false;
  Beads b;
  OverlapGrid grid(radius);
  auto fail = [&](const std::string& what) {
    throw InputError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream ss(s);
    while (std::getline(ss, cell, ',')) {
      const auto a = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
      out.push_back(a == std::string::npos ? "" : cell.substr(a, e - a + 1));
    }
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#')
      continue;
    const auto cells = split(line);
    if (!have_header) {
      std::vector<bool> seen(known.size(), false);
      for (const auto& name : cells) {
        int idx = -1;
        for (std::size_t k = 0; k < known.size(); ++k)
          if (name == known[k]) idx = static_cast<int>(k);
        if (idx < 0) fail("unknown column '" + name + "' (columns are x,y,z,vx,vy,vz,wx,wy,wz)");
        if (seen[idx]) fail("column '" + name + "' appears twice");
        seen[idx] = true;
        column_of.push_back(idx);
      }
      if (!seen[0] || !seen[1] || !seen[2]) fail("the header must name the columns x, y and z");
      have_header = true;
      continue;
    }
    if (cells.size() != column_of.size())
      fail("expected " + std::to_string(column_of.size()) + " values, found " + std::to_string(cells.size()));
    double v[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const char* s = cells[c].c_str();
      char* end = nullptr;
      const double value = std::strtod(s, &end);
      if (cells[c].empty() || *end != '\0') fail("'" + cells[c] + "' is not a number (column " + known[column_of[c]] + ")");
      if (!std::isfinite(value)) fail("'" + cells[c] + "' is not finite (column " + known[column_of[c]] + ")");
      v[column_of[c]] = value;
    }
    const Vec3 x(v[0], v[1], v[2]);
    const int other = grid.overlapping(x, b.position);
    if (other >= 0)
      fail("bead " + std::to_string(b.size()) + " overlaps bead " + std::to_string(other) +
           " (centres closer than 2R = " + std::to_string(2.0 * radius) + " m)");
    grid.add(x, static_cast<int>(b.size()));
    b.position.push_back(x);
    b.velocity.emplace_back(v[3], v[4], v[5]);
    b.spin.emplace_back(v[6], v[7], v[8]);
  }
  if (!have_header) throw InputError(path + ": the bead file is empty (no header line)");
  if (b.size() == 0) throw InputError(path + ": the bead file holds no bead");
  return b;
}

Beads initial_beads(const PhysicsParams& p) {
  return p.file.empty() ? random_packing(p) : read_bead_file(p.file, p.radius);
}

}  // namespace vanedem

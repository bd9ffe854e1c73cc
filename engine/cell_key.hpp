#pragma once
// The one key of a cell of a grid (the neighbour list's, neighbour_list.cpp, and the packing's
// overlap grid, packing.cpp) and the one 64-bit mixing function (splitmix64's finaliser, Steele,
// Lea and Flood 2014), which hashes the keys and seeds the one random number generator
// (packing.cpp).
#include <cstdint>

namespace vanedem {

// Cell indices in [-2^20, 2^20) per axis, offset to be non-negative and packed 21 bits each;
// an index outside the range aliases a cell inside it (the grids' users clamp or test distances).
inline constexpr std::int64_t kCellOffset = std::int64_t{1} << 20;

inline std::uint64_t cell_key(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
  constexpr std::uint64_t bits = 0x1fffff;
  return ((static_cast<std::uint64_t>(cx + kCellOffset) & bits) << 42) |
         ((static_cast<std::uint64_t>(cy + kCellOffset) & bits) << 21) |
         (static_cast<std::uint64_t>(cz + kCellOffset) & bits);
}

inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace vanedem

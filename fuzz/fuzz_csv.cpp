// libFuzzer target: the bead file reader, vanedem::read_bead_file (engine/packing.cpp).
//
// Input: the bytes of a bead CSV file. The bead radius is 3 mm (the paper's) unless the first
// line is a comment `# radius = X` (comments are skipped by the reader, so the input stays a
// valid bead file), which lets the fuzzer try any radius the experiment reader accepts
// (finite and > 0).
//
// The contract checked: the reader either returns the beads (as many positions as velocities
// and spins, every value finite) or throws vanedem::InputError. Any other exception, a crash,
// a hang or a sanitizer report is a finding.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>
#include <string>

#include "common.hpp"
#include "errors.hpp"
#include "packing.hpp"

namespace {
double radius_of(const std::uint8_t* data, std::size_t size) {
  const std::string head(reinterpret_cast<const char*>(data), size < 64 ? size : 64);
  const std::string key = "# radius = ";
  if (head.rfind(key, 0) != 0) return 0.003;
  const double r = std::strtod(head.c_str() + key.size(), nullptr);
  return std::isfinite(r) && r > 0 ? r : 0.003;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::scratch_path("beads.csv");
  fuzz::write_file(path, data, size);
  try {
    const vanedem::Beads b = vanedem::read_bead_file(path, radius_of(data, size));
    if (b.size() == 0 || b.velocity.size() != b.size() || b.spin.size() != b.size()) std::abort();
    for (std::size_t k = 0; k < b.size(); ++k)
      if (!b.position[k].allFinite() || !b.velocity[k].allFinite() || !b.spin[k].allFinite()) std::abort();
  } catch (const vanedem::InputError&) {
    // the documented outcome for bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "read_bead_file threw a %s, not an InputError: %s\n", typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}

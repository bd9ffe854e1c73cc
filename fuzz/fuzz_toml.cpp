// libFuzzer target: the experiment reader, vanedem::load_experiment (engine/config.cpp), which
// parses the TOML file (toml11), follows `extends`, applies `--set` overrides and validates.
//
// Input: the bytes of an experiment file. If the input holds NUL bytes, the part before the
// first NUL is the file and each NUL-separated part after it is one `--set` option (so that the
// override parser is fuzzed too; a TOML file cannot hold a NUL byte anyway).
// The file is written as fuzz.toml in a scratch directory that also holds a copy of
// experiments/paper.toml, so that `extends = "paper.toml"` resolves and `extends = "fuzz.toml"`
// is a cycle.
//
// The contract checked: the reader either returns an Experiment or throws vanedem::InputError.
// Any other exception, a crash, a hang or a sanitizer report is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>
#include <filesystem>
#include <string>
#include <vector>

#include "common.hpp"
#include "config.hpp"
#include "errors.hpp"

#ifndef VANEDEM_SOURCE_DIR
#error "VANEDEM_SOURCE_DIR must be defined (the repository root)"
#endif

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  fs::copy_file(fs::path(VANEDEM_SOURCE_DIR) / "experiments" / "paper.toml",
                fuzz::scratch_path("paper.toml"), fs::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::scratch_path("fuzz.toml");
  std::size_t file_size = 0;
  while (file_size < size && data[file_size] != 0) ++file_size;
  std::vector<std::string> overrides;
  for (std::size_t k = file_size; k < size;) {
    std::size_t e = k + 1;
    while (e < size && data[e] != 0) ++e;
    overrides.emplace_back(reinterpret_cast<const char*>(data) + k + 1, e - k - 1);
    k = e;
  }
  fuzz::write_file(path, data, file_size);
  try {
    const vanedem::Experiment ex = vanedem::load_experiment(path, overrides);
    (void)ex;
  } catch (const vanedem::InputError&) {
    // the documented outcome for bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "load_experiment threw a %s, not an InputError: %s\n", typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}

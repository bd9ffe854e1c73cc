// Every input the fuzzers (fuzz/, `make fuzz`) ever failed on, replayed through the same readers
// with the same contract: the reader returns, or throws vanedem::InputError, and nothing else
// (no other exception, no crash, no sanitizer report: run under `make check SANITIZE=1`).
// The inputs are the files of fuzz/regressions/toml/ and fuzz/regressions/csv/, in the fuzz
// targets' formats (fuzz/fuzz_toml.cpp, fuzz/fuzz_csv.cpp); a new finding is added there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "config.hpp"
#include "errors.hpp"
#include "packing.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kRegressions = fs::path(VANEDEM_SOURCE_DIR) / "fuzz" / "regressions";

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kRegressions / target))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

class FuzzRegressions : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vanedem-fuzz-regressions-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    fs::copy_file(fs::path(VANEDEM_SOURCE_DIR) / "experiments" / "paper.toml", dir_ / "paper.toml",
                  fs::copy_options::overwrite_existing);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// What the reader did with one input: "" if it returned, else the InputError's message.
// Any other exception fails the test.
template <class F>
std::string outcome(const fs::path& input, F&& read) {
  try {
    read();
    return "";
  } catch (const vanedem::InputError& e) {
    return std::string("InputError: ") + e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << input.filename() << ": threw " << typeid(e).name() << ", not an InputError: " << e.what();
    return "other exception";
  }
}

}  // namespace

TEST_F(FuzzRegressions, TomlReader) {
  const auto files = inputs("toml");
  ASSERT_FALSE(files.empty());
  for (const fs::path& input : files) {
    SCOPED_TRACE(input.filename().string());
    // fuzz_toml's format: the experiment file, then one --set option after each NUL byte
    const std::string bytes = read_bytes(input);
    const std::size_t nul = bytes.find('\0');
    std::vector<std::string> overrides;
    for (std::size_t k = nul; k != std::string::npos && k < bytes.size();) {
      const std::size_t e = bytes.find('\0', k + 1);
      overrides.push_back(bytes.substr(k + 1, (e == std::string::npos ? bytes.size() : e) - k - 1));
      k = e;
    }
    const fs::path path = dir_ / "fuzz.toml";
    std::ofstream(path, std::ios::binary) << bytes.substr(0, nul);
    const std::string result = outcome(input, [&] { vanedem::load_experiment(path.string(), overrides); });
    const std::string name = input.filename().string();
    // Bytes that are not UTF-8 are refused before toml11 sees them (toml11 3.7.1 read out of
    // bounds reporting them inside literal strings, toml11 issue 199), naming the line.
    if (name.rfind("invalid-utf8-in-set", 0) == 0) {
      EXPECT_NE(result, "");
    } else if (name.rfind("invalid-utf8", 0) == 0 || name.rfind("overlong-utf8", 0) == 0) {
      EXPECT_NE(result.find("fuzz.toml:"), std::string::npos) << result;
      EXPECT_NE(result.find("not valid UTF-8"), std::string::npos) << result;
    }
  }
}

TEST_F(FuzzRegressions, BeadFileReader) {
  const auto files = inputs("csv");
  ASSERT_FALSE(files.empty());
  for (const fs::path& input : files) {
    SCOPED_TRACE(input.filename().string());
    // fuzz_csv's format: a bead file whose first line may be "# radius = R"
    const std::string bytes = read_bytes(input);
    double radius = 0.003;
    const std::string key = "# radius = ";
    if (bytes.rfind(key, 0) == 0) {
      const double r = std::strtod(bytes.c_str() + key.size(), nullptr);
      if (std::isfinite(r) && r > 0) radius = r;
    }
    vanedem::Beads beads;
    const std::string result = outcome(input, [&] { beads = vanedem::read_bead_file(input.string(), radius); });
    if (result.empty()) {
      EXPECT_GT(beads.size(), 0u);
      EXPECT_EQ(beads.velocity.size(), beads.size());
      EXPECT_EQ(beads.spin.size(), beads.size());
    }
  }
}

// The first finding: a bead 1e300 m away (finite, so accepted) made the placement grid convert
// 1.7e302 to int64 (undefined behaviour). The file is read, both beads kept.
TEST_F(FuzzRegressions, FarAwayBeadIsRead) {
  const vanedem::Beads b = vanedem::read_bead_file((kRegressions / "csv" / "huge-coordinate.csv").string(), 0.003);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b.position[1].x(), 1e300);
}

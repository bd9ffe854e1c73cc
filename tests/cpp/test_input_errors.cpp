// Every bad input gets a one-line message naming the file, the key (or line) and the problem,
// exit status 2, and no output file. The engine binary is run as a user would run it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string output;  // stderr and stdout
};

Result run(const std::string& args) {
  const std::string cmd = std::string(VANEDEM_BINARY) + " run " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int raw = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

class InputErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vanedem-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // Expects exit 2, every fragment in the message, one line, and no output file.
  void expect_refused(const std::string& args, const std::vector<std::string>& fragments) {
    const std::string out = (dir_ / "out.h5").string();
    const Result r = run(args + " -o " + out + " --quiet");
    EXPECT_EQ(r.status, 2) << r.output;
    for (const auto& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in: " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().string().find(".part"), std::string::npos) << "left " << e.path();
  }
  // A valid single-bead experiment, to which a test adds one bad line.
  std::string experiment(const std::string& extra) {
    return write("exp.toml", extra) + " --set run.duration=1e-4 --set output.snapshot_interval=0";
  }
  fs::path dir_;
};

}  // namespace

TEST_F(InputErrors, UnknownKey) {
  expect_refused(experiment("[contact]\nmu_wal = 0.3\n"), {"exp.toml", "contact.mu_wal", "unknown key"});
}
TEST_F(InputErrors, UnknownSection) {
  expect_refused(experiment("[contakt]\nmu_wall = 0.3\n"), {"exp.toml", "contakt", "unknown key"});
}
TEST_F(InputErrors, WrongType) {
  expect_refused(experiment("[contact]\nmu_wall = \"high\"\n"), {"exp.toml", "contact.mu_wall", "expected a number"});
  expect_refused(experiment("[particles]\ncount = 1.5\n"), {"particles.count", "expected an integer"});
  expect_refused(experiment("[run]\nrotations = 1\n"), {"run.rotations", "expected true or false"});
}
TEST_F(InputErrors, RadiusNotPositive) {
  expect_refused(experiment("[particles]\nradius = 0.0\n"), {"exp.toml", "particles.radius", "> 0"});
}
TEST_F(InputErrors, RestitutionOutOfRange) {
  expect_refused(experiment("[contact]\nrestitution = 1.5\n"), {"contact.restitution", "(0, 1]"});
  expect_refused(experiment("[contact]\nrestitution = 0.0\n"), {"contact.restitution", "(0, 1]"});
}
TEST_F(InputErrors, NegativeFriction) {
  expect_refused(experiment("[contact]\nmu_bead = -0.1\n"), {"contact.mu_bead", ">= 0"});
}
TEST_F(InputErrors, NotANumber) {
  expect_refused(experiment("[vane]\nrpm = nan\n"), {"vane.rpm", "not a finite number"});
}
TEST_F(InputErrors, TimeStepAboveTenthOfContactTime) {
  // tc = 0.129 ms with the paper's values: 2e-5 s is above tc/10 = 1.29e-5 s.
  expect_refused(experiment("[run]\ndt = 2e-5\n"), {"run.dt", "tenth of the bead-bead contact time", "largest safe value"});
  expect_refused(experiment("[run]\ndt_fraction = 0.2\n"), {"run.dt_fraction", "(0, 0.1]"});
}
TEST_F(InputErrors, MoreBeadsThanTheBoxHolds) {
  // A 10 R cube holds about 1000 R^3 / (4/3 pi R^3) = 239 beads at 100 %: 1000 cannot fit.
  expect_refused(experiment("[particles]\ncount = 1000\nbox_max = [0.03, 0.03, 0.03]\n"),
                 {"particles.count", "cannot hold"});
}
TEST_F(InputErrors, TomlSyntaxErrorWithLine) {
  const std::string path = write("exp.toml", "[run]\nduration = 1e-4\n[contact]\nmu_wall = = 0.3\n");
  expect_refused(path, {"exp.toml:4", "TOML syntax error"});
}
TEST_F(InputErrors, MissingExperimentFile) {
  expect_refused((dir_ / "nope.toml").string(), {"nope.toml", "cannot read"});
}
TEST_F(InputErrors, UnreadableCsv) {
  expect_refused(experiment("[particles]\nfile = \"missing.csv\"\n"), {"missing.csv", "cannot read"});
}
TEST_F(InputErrors, MalformedCsv) {
  write("bad.csv", "x,y,z\n0.1,0.01,0.0\n0.2,abc,0.0\n");
  expect_refused(experiment("[particles]\nfile = \"bad.csv\"\n"), {"bad.csv:3", "not a number"});
  write("short.csv", "x,y,z\n0.1,0.01\n");
  expect_refused(experiment("[particles]\nfile = \"short.csv\"\n"), {"short.csv:2", "expected 3 values"});
  write("cols.csv", "x,y,q\n0.1,0.01,0\n");
  expect_refused(experiment("[particles]\nfile = \"cols.csv\"\n"), {"cols.csv:1", "unknown column 'q'"});
}
TEST_F(InputErrors, OverlappingCsvBeads) {
  write("overlap.csv", "x,y,z\n0.1,0.01,0.0\n0.104,0.01,0.0\n");  // 4 mm apart, 2R = 6 mm
  expect_refused(experiment("[particles]\nfile = \"overlap.csv\"\n"), {"overlap.csv:3", "overlaps bead 0"});
}
TEST_F(InputErrors, BadSet) {
  const std::string e = experiment("");
  expect_refused(e + " --set contact.mu_wall", {"--set contact.mu_wall", "section.key=value"});
  expect_refused(e + " --set contact.nope=1", {"--set contact.nope=1", "unknown key"});
  expect_refused(e + " --set contact.mu_wall=abc", {"--set contact.mu_wall=abc", "is not a value"});
  expect_refused(e + " --set contact.mu_wall=-1", {"--set: contact.mu_wall = -1", ">= 0"});
}
TEST_F(InputErrors, ThreadsOutOfRange) {
  expect_refused(experiment("") + " --threads 0", {"threads = 0", "1 to"});
  expect_refused(experiment("") + " --threads 1000", {"threads = 1000"});
}

TEST_F(InputErrors, UnwritableOutput) {
  const std::string e = experiment("");
  const Result r = run(e + " -o /nonexistent-dir/out.h5 --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent-dir"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}
TEST_F(InputErrors, BeadInsideTheVaneAtStart) {
  write("in_vane.csv", "x,y,z\n0.1,0.001,0.0\n");  // centre 1 mm from the vane's plane, R = 3 mm
  expect_refused(experiment("[particles]\nfile = \"in_vane.csv\"\n"), {"initial state is impossible", "bead 0", "vane"});
}
TEST_F(InputErrors, ExtendsCycle) {
  write("a.toml", "extends = \"b.toml\"\n");
  write("b.toml", "extends = \"a.toml\"\n");
  expect_refused((dir_ / "a.toml").string(), {"cycle"});
}
TEST_F(InputErrors, ValidRunWritesItsFile) {  // the counterpart: the same set-up, no error
  const std::string out = (dir_ / "ok.h5").string();
  const Result r = run(experiment("[particles]\ncount = 50\n") + " -o " + out + " --quiet");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
}

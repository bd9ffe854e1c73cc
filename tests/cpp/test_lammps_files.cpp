// `vanedem export lammps` and `vanedem import lammps` without LAMMPS (docs/lammps.md; the runs
// through LAMMPS itself are tests/python/test_lammps.py): the exported parameters read back as the
// same experiment, key for key and bit for bit; the data file holds the same beads; what LAMMPS
// cannot express is refused naming the key; and the import turns LAMMPS outputs written here by
// hand, for a case whose answers are worked out here, into the run file's series: N = F.n and
// |T| = |F - N n| of a contact, the pressing and the all-contact sums, a bead's exit, and the
// ballistic flight of a bead removed from the run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "config.hpp"
#include "errors.hpp"
#include "h5_reader.hpp"
#include "lammps_export.hpp"
#include "lammps_import.hpp"
#include "packing.hpp"

namespace fs = std::filesystem;
using namespace vanedem;

namespace {

class LammpsFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vanedem-lammps-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
  fs::path dir_;
};

const std::string kPaper = std::string(VANEDEM_SOURCE_DIR) + "/experiments/paper.toml";

bool same(const Params& a, const Params& b, std::string& differs) {
  for (const ParamKey& key : param_keys()) {
    const bool equal = std::visit([&](auto member) { return a.*member == b.*member; }, key.member);
    if (!equal) {
      differs = key.name;
      return false;
    }
  }
  return true;
}

}  // namespace

TEST_F(LammpsFiles, TheResolvedParametersReadBackAsTheSameExperiment) {
  const Experiment ex = load_experiment(
      kPaper, {"contact.mu_wall=0.37", "vane.count=3", "vane.pitch_deg=-7.5", "disc.enabled=true",
               "gravity.g=[0.1,-0.2,-9.7]", "run.dt_fraction=0.0123456789", "particles.count=40"});
  LammpsExportOptions o;
  o.dir = path("run");
  export_lammps(ex, o);
  const Experiment back = load_experiment(path("run/params.toml"), {});
  std::string differs;
  EXPECT_TRUE(same(ex.params, back.params, differs)) << differs;
  // and the data file holds the beads vanedem starts from, to the bit
  const Beads beads = initial_beads(ex.params);
  std::ifstream data(path("run/beads.data"));
  std::string line;
  std::size_t k = 0;
  bool atoms = false;
  while (std::getline(data, line)) {
    if (line.rfind("Atoms", 0) == 0) { atoms = true; continue; }
    if (line.rfind("Velocities", 0) == 0) break;
    std::istringstream in(line);
    long long id, type;
    double diameter, density, x, y, z;
    if (atoms && in >> id >> type >> diameter >> density >> x >> y >> z) {
      ASSERT_LT(k, beads.size());
      EXPECT_EQ(id, static_cast<long long>(k + 1));
      EXPECT_EQ(diameter, 2 * ex.params.radius);
      EXPECT_EQ(x, beads.position[k].x());
      EXPECT_EQ(y, beads.position[k].y());
      EXPECT_EQ(z, beads.position[k].z());
      ++k;
    }
  }
  EXPECT_EQ(k, beads.size());
}

TEST_F(LammpsFiles, AFrictionLammpsCannotTakeIsRefusedNamingTheKey) {
  for (const char* key : {"contact.mu_wall", "contact.mu_bead"}) {
    const Experiment ex = load_experiment(kPaper, {std::string(key) + "=20000"});
    LammpsExportOptions o;
    o.dir = path("refused");
    try {
      export_lammps(ex, o);
      FAIL() << key << " = 20000 was exported";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--set: ") + key + " = 20000"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path("refused")));
  }
}

// One bead on a static vane (the vane frame is the lab frame, the normal +y), no gravity, a row
// every 4 steps, the probe read every 2. LAMMPS' outputs as LAMMPS writes them, for a run of 8 steps
// in which the bead presses on the vane in the probe with the wall force F = (-0.3, 2.0, 0.1) N
// until step 4, pulls with F = (0.05, -0.5, 0) at step 6, leaves the vanes' span at step 6 and
// flies out of reach at step 8 with velocity v.
TEST_F(LammpsFiles, TheImportMakesTheSeriesOfLammpsOutputs) {
  const std::string bead = path("bead.csv");
  write("bead.csv", "x,y,z\n0.15,0.00299,0.02\n");
  const Experiment ex = load_experiment(
      kPaper, {"particles.file=\"" + bead + "\"", "vane.rpm=0", "gravity.g=[0,0,0]", "run.dt=1e-6",
               "output.series_interval=4e-6", "output.snapshot_interval=0", "run.duration=8e-6"});
  LammpsExportOptions o;
  o.dir = path("run");
  o.probe_every = 2;
  o.check_every = 2;
  export_lammps(ex, o);
  const double m = derive(ex.params).mass;
  auto frame = [](long long step, const std::string& columns, const std::string& rows, int n) {
    return "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(n) +
           "\nITEM: BOX BOUNDS mm mm mm\n0 1\n0 1\n0 1\nITEM: ATOMS " + columns + "\n" + rows;
  };
  const std::string probe = "id x y vx vy omegaz f_vd_vane0[2] f_vd_vane0[3] f_vd_vane0[4] f_vd_vane0[5] f_vd_vane0[6] f_vd_vane0[7]";
  const std::string press = "1 0.15 0.00299 0.4 0 0 -0.3 2.0 0.1 0.15 0 0.02\n";
  const std::string pull = "1 0.15 0.00299 0.4 0 0 0.05 -0.5 0 0.15 0 0.02\n";
  write("run/probe.dump", frame(0, probe, press, 1) + frame(2, probe, press, 1) + frame(4, probe, press, 1) +
                              frame(6, probe, pull, 1) + frame(8, probe, "", 0));
  write("run/probe_final.dump", frame(8, probe, "", 0));
  write("run/exits.dump", frame(0, "id x y z vx vy vz v_vd_beyond", "", 0) +
                              frame(6, "id x y z vx vy vz v_vd_beyond", "1 0.995 0.1 0.02 30 10 0 1\n", 1));
  // out of reach at step 8: position x8, velocity v, spin w; the import flies it on from there
  write("run/flight.dump", frame(8, "id x y z vx vy vz omegax omegay omegaz v_vd_far",
                                 "1 1.2 0.1 0.02 30 10 -1 0 0 5 1\n", 1));
  write("run/log.lammps",
        "LAMMPS (29 Sep 2021 - Update 2)\nStep Atoms c_vd_ke c_vd_erot v_vd_xsum v_vd_nnear c_vd_on\n"
        "0 1 0 0 0.15 1 1\n4 1 0.125 0.5 0.7 1 1\nWARNING: an interleaved line\n8 1 0 0 0 0 0\n"
        "Loop time of 1.5 on 2 procs for 8 steps with 1 atoms\nNeighbor list builds = 3\n"
        "Step Atoms c_vd_ke c_vd_erot v_vd_xsum v_vd_nnear c_vd_on\n8 1 0 0 0 0 0\n"
        "Loop time of 1e-6 on 2 procs for 0 steps with 1 atoms\n");
  import_lammps(path("run"), path("run.h5"));

  const H5Reader h5(path("run.h5"));
  EXPECT_EQ(h5.text("engine").value_or(""), "lammps 29 Sep 2021 - Update 2");
  EXPECT_EQ(h5.number("lammps.mpi_ranks").value_or(0), 2);
  EXPECT_EQ(h5.number("wall_time").value_or(0), 1.5);
  EXPECT_EQ(h5.number("steps").value_or(0), 8);
  EXPECT_FALSE(h5.has_object("/series/E_friction"));
  const auto series = [&](const std::string& name) { return h5.read("/series/" + name); };
  ASSERT_EQ(series("time").size(), 3u);  // rows at steps 0, 4, 8
  EXPECT_DOUBLE_EQ(series("time")[2], 8e-6);
  // N = F.n with n = +y; T = F - N n = (-0.3, 0, 0.1)
  const double T = std::hypot(0.3, 0.1);
  // row 1 (steps 1-4): the samples at 2 and 4, both pressing; row 2 (5-8): the pull at 6 and none at 8
  EXPECT_DOUBLE_EQ(series("probe_sum_N")[1], 2.0);
  EXPECT_DOUBLE_EQ(series("probe_sum_T")[1], T);
  EXPECT_DOUBLE_EQ(series("probe_sum_Tx")[1], -0.3);
  EXPECT_DOUBLE_EQ(series("probe_sum_Tz")[1], 0.1);
  EXPECT_DOUBLE_EQ(series("probe_contacts")[1], 1.0);
  EXPECT_DOUBLE_EQ(series("probe_sum_N")[2], 0.0);  // the pulling contact is not a pressing one
  EXPECT_DOUBLE_EQ(series("probe_contacts")[2], 0.0);
  EXPECT_DOUBLE_EQ(series("probe_sum_N_all")[2], -0.5 / 2);  // its N, over the row's two samples
  EXPECT_DOUBLE_EQ(series("probe_sum_T_all")[2], 0.05 / 2);
  EXPECT_DOUBLE_EQ(series("probe_contacts_all")[2], 0.5);
  // the run's means weight the rows by their steps (4 each): pressing 8 T / 8 N
  EXPECT_DOUBLE_EQ(h5.number("mu_eff_mean").value_or(0), T / 2.0);
  EXPECT_DOUBLE_EQ(h5.number("mu_eff_all_mean").value_or(0), (4 * T + 4 * 0.05 / 2) / (4 * 2.0 - 4 * 0.5 / 2));
  // the sliding ratio of the pressing bead: x_dot = 0.4, no spin: |0.4 + R (0 - 0)| / 0.4 = 1
  EXPECT_DOUBLE_EQ(series("probe_sliding_ratio")[1], 1.0);
  // energies and mean x: LAMMPS' sums over the beads within reach, plus the flight of those out of it
  const double v2 = 30.0 * 30.0 + 10.0 * 10.0 + 1.0;
  const double inertia = 0.4 * m * ex.params.radius * ex.params.radius;
  EXPECT_DOUBLE_EQ(series("E_trans")[1], 0.125);
  EXPECT_DOUBLE_EQ(series("E_rot")[1], 0.5);
  EXPECT_DOUBLE_EQ(series("E_trans")[2], 0.5 * m * v2);
  EXPECT_DOUBLE_EQ(series("E_rot")[2], 0.5 * inertia * 25.0);
  EXPECT_DOUBLE_EQ(series("x_mean")[2], 1.2);
  EXPECT_EQ(series("beads_left"), (std::vector<double>{0, 0, 1}));
  // /exit: at the check that found it beyond the span, with its velocity (radial, tangential, vertical)
  EXPECT_DOUBLE_EQ(h5.read("/exit/time")[0], 6e-6);
  const double r = std::hypot(0.995, 0.1);
  const auto v = h5.read("/exit/velocity");
  EXPECT_NEAR(v[0], (30 * 0.995 + 10 * 0.1) / r, 1e-12);
  EXPECT_NEAR(v[1], (-30 * 0.1 + 10 * 0.995) / r, 1e-12);
  EXPECT_EQ(h5.read("/exit/through_tip")[0], 1.0);
}

TEST_F(LammpsFiles, AnUnfinishedRunIsRefused) {
  const Experiment ex = load_experiment(kPaper, {"particles.count=10"});
  LammpsExportOptions o;
  o.dir = path("run");
  export_lammps(ex, o);
  EXPECT_THROW(import_lammps(path("run"), path("run.h5")), InputError);  // no log.lammps
  write("run/log.lammps", "LAMMPS (29 Sep 2021)\nERROR: Lost atoms: original 10 current 9 (src/thermo.cpp:481)\n");
  try {
    import_lammps(path("run"), path("run.h5"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the LAMMPS run failed: ERROR: Lost atoms"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("run.h5")));
}

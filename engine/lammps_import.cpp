#include "lammps_import.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <toml.hpp>

#include "config.hpp"
#include "errors.hpp"
#include "h5_writer.hpp"
#include "lammps_files.hpp"
#include "layer.hpp"
#include "parameter_attributes.hpp"
#include "probe.hpp"
#include "recorder.hpp"
#include "vane.hpp"
#include "version.hpp"
#include "xdmf_writer.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace files = lammps_files;
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

// Parses every whitespace-separated number of a line; false if one is not a number.
bool numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  const char* s = line.c_str();
  while (true) {
    while (*s == ' ' || *s == '\t' || *s == '\r') ++s;
    if (*s == '\0') return true;
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end == s || (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r')) return false;
    out.push_back(v);
    s = end;
  }
}

// ------------------------------------------------------------------------------- dump files

// One frame of a LAMMPS `dump custom` text file: its step and its rows.
struct Frame {
  long long step = -1;
  std::size_t rows = 0;
  std::vector<double> values;  // [row][column]
  const double* row(std::size_t r, std::size_t columns) const { return values.data() + r * columns; }
};

class DumpReader {
 public:
  DumpReader(const fs::path& path, const std::vector<std::string>& columns)
      : path_(path.string()), in_(path), columns_(columns) {
    if (!in_) throw InputError(path_ + ": missing: the LAMMPS run did not write it (see " + files::kLog + ")");
  }
  bool next(Frame& f) {
    std::string line;
    f.step = -1;
    f.rows = 0;
    f.values.clear();
    std::size_t expected = 0;
    while (std::getline(in_, line)) {
      ++line_;
      if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
        if (!std::getline(in_, line)) fail("a timestep");
        ++line_;
        f.step = std::atoll(line.c_str());
      } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
        if (!std::getline(in_, line)) fail("a number of atoms");
        ++line_;
        expected = static_cast<std::size_t>(std::atoll(line.c_str()));
      } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
        const auto t = tokens(line.substr(11));
        if (t != columns_) fail("the columns '" + join(columns_) + "'");
        f.values.reserve(expected * columns_.size());
        std::vector<double> v;
        for (std::size_t r = 0; r < expected; ++r) {
          if (!std::getline(in_, line)) fail(std::to_string(expected) + " rows");
          ++line_;
          if (!numbers(line, v) || v.size() != columns_.size()) fail(std::to_string(columns_.size()) + " numbers");
          f.values.insert(f.values.end(), v.begin(), v.end());
        }
        f.rows = expected;
        return f.step >= 0;
      }
    }
    return false;
  }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
    return s;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line_) + ": expected " + what + " (a truncated or foreign dump file)");
  }
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> columns_;
  long long line_ = 0;
};

// ------------------------------------------------------------------------------- the log

struct LammpsLog {
  std::string version;  // e.g. "29 Sep 2021 - Update 2"
  std::vector<std::vector<double>> rows;  // thermo: step atoms ke erot xsum nnear on
  double loop_time = kNaN;  // s, of the run (the longest of the deck's runs)
  long long loop_steps = -1;
  long long procs = 0;
  long long builds = -1;
  bool halted = false;
};

const std::vector<std::string> kThermoColumns = {"Step", "Atoms", "c_vd_ke", "c_vd_erot", "v_vd_xsum", "v_vd_nnear", "c_vd_on"};

LammpsLog read_log(const fs::path& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError(path.string() + ": missing: run LAMMPS in " + path.parent_path().string() +
                     " first (mpirun -np 2 lmp -in " + files::kDeck + " -log " + files::kLog + ")");
  LammpsLog log;
  std::string line;
  bool in_thermo = false;
  std::vector<double> v;
  while (std::getline(in, line)) {
    if (log.version.empty() && line.rfind("LAMMPS (", 0) == 0) {
      const auto close = line.rfind(')');
      log.version = line.substr(8, close == std::string::npos ? std::string::npos : close - 8);
    } else if (line.rfind("ERROR", 0) == 0) {
      throw InputError(path.string() + ": the LAMMPS run failed: " + line);
    } else if (line.find("Fix halt condition") != std::string::npos) {
      log.halted = true;
    } else if (line.rfind("Loop time of ", 0) == 0) {
      in_thermo = false;
      std::istringstream s(line.substr(13));
      std::string on, procs, for_;
      double time = 0;
      long long p = 0, steps = -1;
      s >> time >> on >> p >> procs >> for_ >> steps;
      if (steps > log.loop_steps) log.loop_time = time, log.procs = p, log.loop_steps = steps;
    } else if (line.rfind("Neighbor list builds = ", 0) == 0) {
      log.builds = std::atoll(line.c_str() + 23);
    } else if (tokens(line) == kThermoColumns) {
      in_thermo = true;
    } else if (in_thermo && numbers(line, v) && v.size() == kThermoColumns.size()) {
      log.rows.push_back(v);
    }
  }
  if (std::isnan(log.loop_time) || log.rows.empty())
    throw InputError(path.string() + ": the LAMMPS run did not finish (no 'Loop time' and thermo rows in it)");
  return log;
}

// ------------------------------------------------------------------------------- helpers

struct BeadState {
  long long step;
  Vec3 x, v, w;
};

// Free flight under gravity from a state: where a bead out of every surface's reach is (exact
// unless it meets another bead in the air).
BeadState ballistic(const BeadState& s, long long step, double dt, const Vec3& g) {
  const double tau = static_cast<double>(step - s.step) * dt;
  return {step, s.x + s.v * tau + 0.5 * g * tau * tau, s.v + g * tau, s.w};
}

struct ProbeSums {
  double T = 0, N = 0, Tx = 0, Tz = 0, contacts = 0;     // pressing contacts (N > 0)
  double T_all = 0, N_all = 0, contacts_all = 0;          // every contact in the probe
  double rs = 0, rs_beads = 0;
  ProbeSums& operator+=(const ProbeSums& o) {
    T += o.T, N += o.N, Tx += o.Tx, Tz += o.Tz, contacts += o.contacts;
    T_all += o.T_all, N_all += o.N_all, contacts_all += o.contacts_all;
    rs += o.rs, rs_beads += o.rs_beads;
    return *this;
  }
};

const std::vector<std::string> kProbeColumns = {"id", "x", "y", "vx", "vy", "omegaz",
                                                "f_vd_vane0[2]", "f_vd_vane0[3]", "f_vd_vane0[4]",
                                                "f_vd_vane0[5]", "f_vd_vane0[6]", "f_vd_vane0[7]"};

// The probe of SPEC §4 (engine/probe.hpp) on one sample of vane 0's contacts: the contact point
// on the vane's face in the box, N = F.n, T = F - N n in the vane's components.
ProbeSums probe_sample(const Frame& f, const Params& p, const Vane& vane, double dt) {
  const std::size_t nc = kProbeColumns.size();
  const double t = static_cast<double>(f.step) * dt;
  const TurningFrame blade = vane.blade(0, t), frame = vane.frame(t);
  ProbeSums s;
  for (std::size_t r = 0; r < f.rows; ++r) {
    const double* a = f.row(r, nc);
    const Vec3 x(a[1], a[2], 0.0), v(a[3], a[4], 0.0), F(a[6], a[7], a[8]), c(a[9], a[10], a[11]);
    const Vec3 q = blade.to_local(c);
    // on the face y' = 0 (not an edge or the back of the vane's block), within the probe box
    if (std::fabs(q.y()) > 1e-3 * p.radius || q.x() < 0.0 || q.x() > p.length) continue;
    if (std::fabs(q.x() - p.probe_x_center) > p.probe_half_width || q.z() < p.probe_z_min || q.z() > p.probe_z_max)
      continue;
    const double N = F.dot(blade.normal);
    const Vec3 T = F - N * blade.normal;
    const double Tmag = T.norm();
    s.T_all += Tmag, s.N_all += N, s.contacts_all += 1;
    if (N > 0) s.T += Tmag, s.N += N, s.Tx += T.dot(blade.radial), s.Tz += T.dot(blade.up), s.contacts += 1;
    const double radial = (v - vane.velocity_at(x)).dot(frame.radial);
    if (std::fabs(radial) < kSlidingRatioMinSpeed) continue;
    s.rs += sliding_ratio(radial, a[5] - vane.omega, p.radius);
    s.rs_beads += 1;
  }
  return s;
}

// The output under a temporary name, renamed when complete.
class TemporaryOutput {
 public:
  explicit TemporaryOutput(std::string final_path)
      : final_(std::move(final_path)), temp_(final_ + ".part" + std::to_string(::getpid())) {}
  ~TemporaryOutput() {
    std::error_code ec;
    if (!done_) fs::remove(temp_, ec);
  }
  const std::string& path() const { return temp_; }
  void commit() {
    std::error_code ec;
    fs::rename(temp_, final_, ec);
    if (ec) throw std::runtime_error("cannot rename " + temp_ + " to " + final_ + ": " + ec.message());
    done_ = true;
  }

 private:
  std::string final_, temp_;
  bool done_ = false;
};

}  // namespace

void import_lammps(const std::string& dir_name, const std::string& output) {
  const fs::path dir(dir_name);
  const fs::path export_file = dir / files::kExport;
  if (!fs::is_regular_file(export_file))
    throw InputError(dir_name + ": no " + files::kExport + ": not a directory written by `vanedem export lammps`");
  toml::value meta;
  try {
    meta = toml::parse(export_file.string());
  } catch (const std::exception& e) {
    throw InputError(export_file.string() + ": unreadable: " + std::string(e.what()).substr(0, 200));
  }
  const Experiment ex = load_experiment((dir / files::kParams).string(), {});
  const Params& p = ex.params;
  const Derived d = derive(p);
  const double dt = d.dt;
  const Vec3 g(p.g[0], p.g[1], p.g[2]);
  const Vane vane{d.omega, p.length, p.vane_z_min, p.vane_z_max, static_cast<int>(p.vane_count),
                  p.pitch_deg * M_PI / 180.0, std::cos(p.pitch_deg * M_PI / 180.0)};
  const auto meta_int = [&](const char* k) { return toml::find<long long>(meta, k); };
  const long long probe_every = meta_int("probe_every");
  const long long steps_per_snapshot = meta_int("steps_per_snapshot");
  const bool until_left = toml::find<bool>(meta, "until_left");

  // The beads at t = 0, from the data file (their order: the id).
  std::vector<Vec3> initial;
  {
    std::ifstream in(dir / files::kData);
    if (!in) throw InputError((dir / files::kData).string() + ": missing");
    std::string line;
    std::vector<double> v;
    bool atoms = false;
    while (std::getline(in, line)) {
      if (line.rfind("Atoms", 0) == 0) { atoms = true; continue; }
      if (line.rfind("Velocities", 0) == 0) break;
      if (atoms && numbers(line, v) && v.size() == 7) {
        const auto id = static_cast<std::size_t>(v[0]);
        if (id != initial.size() + 1) throw InputError((dir / files::kData).string() + ": atoms not numbered 1, 2, ...");
        initial.emplace_back(v[4], v[5], v[6]);
      }
    }
  }
  const std::size_t n = initial.size();
  if (n == 0) throw InputError((dir / files::kData).string() + ": no atoms");

  const LammpsLog log = read_log(dir / files::kLog);
  const long long final_step = static_cast<long long>(log.rows.back()[0]);

  // Exits: the first time each bead's "beyond the vanes" flag turned 1.
  std::vector<BeadState> exits(n, BeadState{-1, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  {
    DumpReader r(dir / files::kExits, {"id", "x", "y", "z", "vx", "vy", "vz", "v_vd_beyond"});
    Frame f;
    while (r.next(f))
      for (std::size_t k = 0; k < f.rows; ++k) {
        const double* a = f.row(k, 8);
        const auto b = static_cast<std::size_t>(a[0]) - 1;
        if (b < n && a[7] > 0.5 && exits[b].step < 0) exits[b] = {f.step, Vec3(a[1], a[2], a[3]), Vec3(a[4], a[5], a[6]), Vec3::Zero()};
      }
  }
  // Flight: the changes of each bead's "out of every surface's reach" flag, in order.
  std::vector<std::vector<std::pair<BeadState, bool>>> flight(n);
  {
    DumpReader r(dir / files::kFlight, {"id", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "v_vd_far"});
    Frame f;
    while (r.next(f))
      for (std::size_t k = 0; k < f.rows; ++k) {
        const double* a = f.row(k, 11);
        const auto b = static_cast<std::size_t>(a[0]) - 1;
        if (b < n)
          flight[b].push_back({{f.step, Vec3(a[1], a[2], a[3]), Vec3(a[4], a[5], a[6]), Vec3(a[7], a[8], a[9])}, a[10] > 0.5});
      }
  }
  // The state of bead b if it is out of reach at `step` (as of the last check), else null.
  auto far_state = [&](std::size_t b, long long step) -> const BeadState* {
    const BeadState* s = nullptr;
    for (const auto& [state, far] : flight[b]) {
      if (state.step > step) break;
      s = far ? &state : nullptr;
    }
    return s;
  };

  // The probe's samples.
  std::map<long long, ProbeSums> samples;
  for (const char* name : {files::kProbe, files::kProbeFinal}) {
    DumpReader r(dir / name, kProbeColumns);
    Frame f;
    while (r.next(f))
      if (!samples.count(f.step) && f.step <= final_step) samples[f.step] = probe_sample(f, p, vane, dt);
  }

  // The series, one row per thermo row (every series row and the last step).
  // The columns LAMMPS' outputs give, of the one list of series columns (recorder.hpp); the
  // others are absent (docs/output-format.md).
  std::map<std::string, std::vector<double>> s;
  const Column imported[] = {Column::time, Column::theta, Column::probe_sum_T, Column::probe_sum_N,
                             Column::probe_sum_Tx, Column::probe_sum_Tz, Column::probe_contacts,
                             Column::probe_sum_T_all, Column::probe_sum_N_all, Column::probe_contacts_all,
                             Column::probe_sliding_ratio, Column::E_trans, Column::E_rot, Column::x_mean,
                             Column::beads_on_vane, Column::beads_left};
  for (const Column c : imported) s[kColumnNames[static_cast<int>(c)]];
  // (at(): a column not in `imported` is an error, not a new column)
  auto column = [&](Column c) -> std::vector<double>& { return s.at(kColumnNames[static_cast<int>(c)]); };
  ProbeSums total;
  long long previous = -1;
  for (const auto& row : log.rows) {
    const long long step = static_cast<long long>(row[0]);
    if (step <= previous) continue;  // (a run's last row is printed once)
    const double t = static_cast<double>(step) * dt;
    const TurningFrame frame = vane.frame(t);
    // the beads out of reach: their flight continued from the last check's state
    double ke = row[2], erot = row[3], xsum = row[4];
    long long far_count = 0;
    for (std::size_t b = 0; b < n; ++b)
      if (const BeadState* f = far_state(b, step)) {
        const BeadState now = ballistic(*f, step, dt, g);
        ke += 0.5 * d.mass * now.v.squaredNorm();
        erot += 0.5 * d.inertia * now.w.squaredNorm();
        xsum += now.x.dot(frame.radial);
        ++far_count;
      }
    if (static_cast<long long>(row[5]) + far_count != static_cast<long long>(n))
      throw InputError((dir / files::kLog).string() + ": at step " + std::to_string(step) + " " +
                       std::to_string(static_cast<long long>(row[5])) + " beads within reach and " +
                       std::to_string(far_count) + " out of it make not " + std::to_string(n) +
                       ": a bead was removed before its flight was recorded (export with a smaller --check-every)");
    ProbeSums mean;
    double count = 0;
    for (auto it = samples.upper_bound(previous); it != samples.end() && it->first <= step; ++it) {
      mean += it->second;
      count += 1;
    }
    const double w = count > 0 ? 1.0 / count : kNaN;
    // the run's means weight each row's mean by the steps it stands for, as vanedem's sum every step
    if (count > 0 && previous >= 0) {
      const double steps = static_cast<double>(step - previous);
      total.T += steps * w * mean.T, total.N += steps * w * mean.N;
      total.Tx += steps * w * mean.Tx, total.Tz += steps * w * mean.Tz;
      total.T_all += steps * w * mean.T_all, total.N_all += steps * w * mean.N_all;
      total.rs += steps * w * mean.rs, total.rs_beads += steps * w * mean.rs_beads;
    }
    long long left = 0;
    for (const auto& e : exits) left += e.step >= 0 && e.step <= step;
    column(Column::time).push_back(t);
    column(Column::theta).push_back(d.omega * t);
    column(Column::probe_sum_T).push_back(mean.T * w);
    column(Column::probe_sum_N).push_back(mean.N * w);
    column(Column::probe_sum_Tx).push_back(mean.Tx * w);
    column(Column::probe_sum_Tz).push_back(mean.Tz * w);
    column(Column::probe_contacts).push_back(mean.contacts * w);
    column(Column::probe_sum_T_all).push_back(mean.T_all * w);
    column(Column::probe_sum_N_all).push_back(mean.N_all * w);
    column(Column::probe_contacts_all).push_back(mean.contacts_all * w);
    column(Column::probe_sliding_ratio).push_back(mean.rs_beads > 0 ? mean.rs / mean.rs_beads : kNaN);
    column(Column::E_trans).push_back(ke);
    column(Column::E_rot).push_back(erot);
    column(Column::x_mean).push_back(xsum / static_cast<double>(n));
    column(Column::beads_on_vane).push_back(row[6]);
    column(Column::beads_left).push_back(static_cast<double>(left));
    previous = step;
  }
  const std::size_t rows = column(Column::time).size();

  std::string end_reason = log.halted ? "all beads left the vane" : until_left ? "max_duration" : "duration";
  const std::string version = log.version.empty() ? "unknown" : log.version;

  TemporaryOutput temp(output);
  {
    const fs::path out_dir = fs::path(output).parent_path();
    if (!out_dir.empty() && !fs::is_directory(out_dir))
      throw InputError(output + ": cannot write the output: directory " + out_dir.string() + " does not exist");
  }
  H5Writer h5(temp.path());
  write_parameters(h5, p);
  h5.attribute("contact.kt_resolved", d.kt);
  h5.attribute("contact.bn_pair", d.bn_pair);
  h5.attribute("contact.bn_wall", d.bn_wall);
  h5.attribute("run.dt_resolved", dt);
  h5.attribute("run.contact_time", d.contact_time);
  h5.attribute("particles.mass", d.mass);
  h5.attribute("omega", d.omega);
  h5.attribute("bead_count", static_cast<long long>(n));
  h5.attribute("steps", final_step);
  h5.attribute("end_time", static_cast<double>(final_step) * dt);
  h5.attribute("end_reason", end_reason);
  h5.attribute("mu_eff_mean", total.N > 0 ? total.T / total.N : kNaN);
  h5.attribute("mu_eff_all_mean", total.N_all > 0 ? total.T_all / total.N_all : kNaN);
  h5.attribute("net_friction_mean", total.N > 0 ? std::hypot(total.Tx, total.Tz) / total.N : kNaN);
  h5.attribute("sliding_ratio_mean", total.rs_beads > 0 ? total.rs / total.rs_beads : kNaN);
  h5.attribute("wall_time", log.loop_time);
  if (log.builds >= 0) h5.attribute("neighbour_builds", log.builds);
  h5.attribute("engine", "lammps " + version);
  h5.attribute("lammps.mpi_ranks", log.procs);
  h5.attribute("lammps.probe_every", probe_every);
  h5.attribute("lammps.check_every", meta_int("check_every"));
  h5.attribute("lammps.run_directory", fs::absolute(dir).lexically_normal().string());
  h5.attribute("experiment_file", toml::find<std::string>(meta, "experiment_file"));
  h5.attribute("experiment_toml", toml::find<std::string>(meta, "experiment_toml"));
  std::string overrides;
  for (const auto& o : toml::find<std::vector<std::string>>(meta, "overrides")) overrides += o + "\n";
  h5.attribute("overrides", overrides);
  h5.attribute("engine_version", toml::find<std::string>(meta, "vanedem_version"));
  h5.attribute("source_revision", toml::find<std::string>(meta, "source_revision"));

  h5.group("/series");
  for (const auto& [name, column] : s) h5.dataset("/series/" + name, column, {rows});

  // /exit: the state at the first check beyond the vanes.
  std::vector<double> exit_time(n, kNaN), exit_pos(3 * n, kNaN), exit_vel(3 * n, kNaN), exit_angle(n, kNaN);
  std::vector<std::int8_t> through_tip(n, 0);
  for (std::size_t b = 0; b < n; ++b) {
    const BeadState& e = exits[b];
    if (e.step < 0) continue;
    const double r = std::hypot(e.x.x(), e.x.y());
    const Vec3 radial = r > 0 ? Vec3(e.x.x() / r, e.x.y() / r, 0.0) : Vec3(1, 0, 0);
    const Vec3 tangential(-radial.y(), radial.x(), 0.0);
    const double vr = e.v.dot(radial), vt = e.v.dot(tangential);
    exit_time[b] = static_cast<double>(e.step) * dt;
    for (int a = 0; a < 3; ++a) exit_pos[3 * b + a] = e.x[a];
    exit_vel[3 * b] = vr, exit_vel[3 * b + 1] = vt, exit_vel[3 * b + 2] = e.v.z();
    exit_angle[b] = std::atan2(vt, vr);
    through_tip[b] = r > p.length ? 1 : 0;
  }
  h5.group("/exit");
  h5.dataset("/exit/time", exit_time, {n});
  h5.dataset("/exit/position", exit_pos, {n, 3});
  h5.dataset("/exit/velocity", exit_vel, {n, 3});
  h5.dataset("/exit/angle", exit_angle, {n});
  h5.dataset("/exit/through_tip", through_tip, {n});

  // /snapshots: every bead at every snapshot; a bead removed from the run (out of reach) where
  // its flight has taken it.
  if (steps_per_snapshot > 0) {
    const std::vector<std::string> cols = {"id", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "v_vd_on"};
    DumpReader r(dir / files::kSnapshots, cols);
    std::vector<double> time, position, velocity, spin;
    std::vector<std::int8_t> on_vane, left_vane;
    Frame f;
    std::vector<const double*> row_of(n);
    long long last = -1;
    while (r.next(f)) {
      if (f.step <= last) continue;  // (the deck's final `run 0` may write the last step again)
      last = f.step;
      const double t = static_cast<double>(f.step) * dt;
      const TurningFrame frame = vane.frame(t);
      std::fill(row_of.begin(), row_of.end(), nullptr);
      for (std::size_t k = 0; k < f.rows; ++k) {
        const double* a = f.row(k, cols.size());
        const auto b = static_cast<std::size_t>(a[0]) - 1;
        if (b < n) row_of[b] = a;
      }
      time.push_back(t);
      for (std::size_t b = 0; b < n; ++b) {
        BeadState now;
        bool on = false;
        if (const double* a = row_of[b]) {
          now = {f.step, Vec3(a[1], a[2], a[3]), Vec3(a[4], a[5], a[6]), Vec3(a[7], a[8], a[9])};
          on = a[10] > 0.5;
        } else if (const BeadState* fl = far_state(b, f.step)) {
          now = ballistic(*fl, f.step, dt, g);
        } else {
          throw InputError((dir / files::kSnapshots).string() + ": bead " + std::to_string(b + 1) + " is missing at step " +
                           std::to_string(f.step) + " and was not out of reach before (export with a smaller --check-every)");
        }
        const Vec3 q = frame.to_local(now.x), v = frame.to_local(now.v - vane.velocity_at(now.x));
        for (int a = 0; a < 3; ++a) {
          position.push_back(q[a]);
          velocity.push_back(v[a]);
          spin.push_back(now.w[a]);
        }
        on_vane.push_back(on ? 1 : 0);
        left_vane.push_back(exits[b].step >= 0 && exits[b].step <= f.step ? 1 : 0);
      }
    }
    const std::size_t k = time.size();
    std::vector<std::int64_t> id(n);
    std::vector<double> init;
    std::vector<std::int64_t> layer(n);
    for (std::size_t b = 0; b < n; ++b) {
      id[b] = static_cast<std::int64_t>(b);
      layer[b] = layer_index(initial[b][1], p.radius);
      for (int a = 0; a < 3; ++a) init.push_back(initial[b][a]);  // t = 0: the vane frame is the lab frame
    }
    h5.group("/snapshots");
    h5.dataset("/snapshots/time", time, {k});
    h5.dataset("/snapshots/id", id, {n});
    h5.dataset("/snapshots/initial_position", init, {n, 3});
    h5.dataset("/snapshots/initial_layer", layer, {n});
    h5.dataset("/snapshots/position", position, {k, n, 3});
    h5.dataset("/snapshots/velocity", velocity, {k, n, 3});
    h5.dataset("/snapshots/spin", spin, {k, n, 3});
    h5.dataset("/snapshots/on_vane", on_vane, {k, n});
    h5.dataset("/snapshots/left_vane", left_vane, {k, n});
  }
  h5.close();
  temp.commit();
  write_xdmf_beside(output);
}

}  // namespace vanedem

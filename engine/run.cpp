#include "run.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "errors.hpp"
#include "h5_writer.hpp"
#include "layer.hpp"
#include "packing.hpp"
#include "parameter_attributes.hpp"
#include "recorder.hpp"
#include "simulation.hpp"
#include "version.hpp"
#include "xdmf_writer.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

// The temporary output file: removed unless the run completes and renames it.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& final_path)
      : final_(final_path), temp_(final_path + ".part" + std::to_string(::getpid())) {}
  ~TemporaryFile() {
    if (!committed_) {
      std::error_code ec;
      fs::remove(temp_, ec);
    }
  }
  const std::string& path() const { return temp_; }
  void commit() {
    std::error_code ec;
    fs::rename(temp_, final_, ec);
    if (ec) throw std::runtime_error("cannot rename " + temp_ + " to " + final_ + ": " + ec.message());
    committed_ = true;
  }

 private:
  std::string final_, temp_;
  bool committed_ = false;
};

void write_output(H5Writer& h5, const Experiment& ex, const Simulation& sim, const Recorder& rec,
                  const std::string& end_reason, double wall_time, double cpu_time) {
  const Derived& d = sim.derived();
  write_parameters(h5, ex.params);
  h5.attribute("contact.kt_resolved", d.kt);
  h5.attribute("contact.bn_pair", d.bn_pair);
  h5.attribute("contact.bn_wall", d.bn_wall);
  h5.attribute("run.dt_resolved", d.dt);
  h5.attribute("run.contact_time", d.contact_time);
  h5.attribute("particles.mass", d.mass);
  h5.attribute("omega", d.omega);
  h5.attribute("bead_count", static_cast<long long>(sim.beads().size()));
  h5.attribute("steps", sim.steps());
  h5.attribute("end_time", sim.time());
  h5.attribute("end_reason", end_reason);
  h5.attribute("mu_eff_mean", rec.mu_eff_mean());
  h5.attribute("mu_eff_all_mean", rec.mu_eff_all_mean());
  h5.attribute("net_friction_mean", rec.net_friction_mean());
  h5.attribute("sliding_ratio_mean", rec.sliding_ratio_mean());
  h5.attribute("max_overlap", sim.max_overlap());
  h5.attribute("neighbour_builds", sim.neighbours().builds());
  h5.attribute("wall_time", wall_time);
  h5.attribute("cpu_time", cpu_time);
  h5.attribute("threads", static_cast<long long>(sim.threads()));
  h5.attribute("experiment_file", ex.path);
  h5.attribute("experiment_toml", ex.toml_text);
  std::string overrides;
  for (const auto& o : ex.overrides) overrides += o + "\n";
  h5.attribute("overrides", overrides);
  h5.attribute("engine_version", std::string(kVersion));
  h5.attribute("source_revision", std::string(kSourceRevision));

  const Series& s = rec.series();
  h5.group("/series");
  for (const auto& [name, column] : s.columns) h5.dataset("/series/" + name, column, {s.rows});
  const std::size_t bins = static_cast<std::size_t>(ex.params.radial_bins);
  h5.dataset("/series/pp_contacts", s.pp_contacts, {s.rows, bins});
  h5.dataset("/series/pp_sliding", s.pp_sliding, {s.rows, bins});

  const Exits& exits = rec.exits();
  const std::size_t n_beads = sim.beads().size();
  h5.group("/exit");
  h5.dataset("/exit/time", exits.time, {n_beads});
  h5.dataset("/exit/position", exits.position, {n_beads, 3});
  h5.dataset("/exit/velocity", exits.velocity, {n_beads, 3});
  h5.dataset("/exit/angle", exits.angle, {n_beads});
  h5.dataset("/exit/through_tip", exits.through_tip, {n_beads});

  const Snapshots& snap = rec.snapshots();
  if (ex.params.snapshot_interval > 0.0) {
    const std::size_t n = sim.beads().size(), k = snap.count;
    h5.group("/snapshots");
    h5.dataset("/snapshots/time", snap.time, {k});
    std::vector<std::int64_t> id(n);
    std::vector<std::int64_t> layer(n);
    std::vector<double> initial;
    for (std::size_t b = 0; b < n; ++b) {
      id[b] = static_cast<std::int64_t>(b);
      layer[b] = layer_index(snap.initial_position[b].y(), sim.params().radius);
      for (int a = 0; a < 3; ++a) initial.push_back(snap.initial_position[b][a]);
    }
    h5.dataset("/snapshots/id", id, {n});
    h5.dataset("/snapshots/initial_position", initial, {n, 3});
    h5.dataset("/snapshots/initial_layer", layer, {n});
    h5.dataset("/snapshots/position", snap.position, {k, n, 3});
    h5.dataset("/snapshots/velocity", snap.velocity, {k, n, 3});
    h5.dataset("/snapshots/spin", snap.spin, {k, n, 3});
    h5.dataset("/snapshots/on_vane", snap.on_vane, {k, n});
    h5.dataset("/snapshots/left_vane", snap.left_vane, {k, n});
  }
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  return buf;
}

}  // namespace

int run_experiment(const Experiment& ex, const RunOptions& options) {
  const Params& p = ex.params;
  Beads beads = initial_beads(p);

  const fs::path out_dir = fs::path(options.output).parent_path();
  if (!out_dir.empty() && !fs::is_directory(out_dir))
    throw InputError(options.output + ": cannot write the output: directory " + out_dir.string() + " does not exist");
  TemporaryFile temp(options.output);
  H5Writer h5(temp.path());  // fails now, not after the run, if the place is not writable

  g_signal = 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  Simulation sim(p, std::move(beads), options.threads);
  Recorder rec(sim, ex.params);
  rec.observe(sim);
  const long long n_beads = static_cast<long long>(sim.beads().size());
  const double dt = sim.derived().dt;
  const long long fixed_steps = p.duration > 0 ? std::max<long long>(1, std::llround(p.duration / dt)) : 0;
  const long long max_steps = std::max<long long>(1, std::llround(p.max_duration / dt));
  std::string end_reason;

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const std::clock_t cpu_start = std::clock();
  auto last_report = start;
  long long last_steps = 0;
  while (true) {
    if (fixed_steps > 0 && sim.steps() >= fixed_steps) { end_reason = "duration"; break; }
    if (fixed_steps == 0 && rec.beads_left() == n_beads) { end_reason = "all beads left the vane"; break; }
    if (fixed_steps == 0 && sim.steps() >= max_steps) { end_reason = "max_duration"; break; }
    if (g_signal != 0) {
      std::fprintf(stderr, "%svanedem: %s at t = %.6g s (step %lld); no output written\n",
                   options.progress ? "\n" : "", g_signal == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)",
                   sim.time(), sim.steps());
      return 128 + g_signal;
    }
    sim.step();
    rec.observe(sim);
    if (options.progress && (sim.steps() & 255) == 0) {
      const auto now = clock::now();
      const double since = std::chrono::duration<double>(now - last_report).count();
      if (since >= 0.5) {
        const double rate = static_cast<double>(sim.steps() - last_steps) / since;
        const double elapsed = std::chrono::duration<double>(now - start).count();
        std::string eta;
        if (fixed_steps > 0) eta = ", ETA " + format_seconds(static_cast<double>(fixed_steps - sim.steps()) / rate);
        std::fprintf(stderr, "\r t = %.4f s, %.0f steps/s (%.2g bead-steps/s), %lld/%lld beads left the vane, %s elapsed%s   ",
                     sim.time(), rate, rate * static_cast<double>(n_beads), rec.beads_left(), n_beads,
                     format_seconds(elapsed).c_str(), eta.c_str());
        last_report = now;
        last_steps = sim.steps();
      }
    }
  }
  rec.finish(sim);
  const double wall = std::chrono::duration<double>(clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  if (options.progress)
    std::fprintf(stderr, "\r t = %.4f s: %s after %lld steps in %s (%.3g bead-steps/s)%30s\n", sim.time(),
                 end_reason.c_str(), sim.steps(), format_seconds(wall).c_str(),
                 static_cast<double>(sim.steps()) * static_cast<double>(n_beads) / wall, "");
  try {
    write_output(h5, ex, sim, rec, end_reason, wall, cpu);
    h5.close();
    temp.commit();
  } catch (const std::exception& e) {  // the temporary file is removed on the way out
    throw std::runtime_error(options.output + ": cannot write the output, no file written: " + e.what());
  }
  write_xdmf_beside(options.output);  // OUT.xmf for ParaView when the run has snapshots
  return 0;
}

}  // namespace vanedem

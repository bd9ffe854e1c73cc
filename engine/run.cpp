#include "run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <optional>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "checkpoint.hpp"
#include "errors.hpp"
#include "h5_writer.hpp"
#include "layer.hpp"
#include "packing.hpp"
#include "parameter_attributes.hpp"
#include "recorder.hpp"
#include "simulation.hpp"
#include "state_io.hpp"
#include "version.hpp"
#include "xdmf_writer.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

// The unfinished output, OUT.h5.partial, locked for as long as this process writes it: an
// open-file-description lock (fcntl F_OFD_SETLK) on the whole file, which a second vanedem
// writing the same output meets and is refused by. (Not flock: HDF5 takes flock locks on its
// own descriptor, and SWMR readers take shared ones, which an flock of ours would conflict with;
// OFD locks and flock locks do not see each other on Linux. Not a process-wide POSIX lock
// either: HDF5 closing its own descriptor of the file would release it.) The descriptor also
// syncs the file to the disk.
class PartialFile {
 public:
  explicit PartialFile(const std::string& path) : path_(path) {
    errno = 0;
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(path + ": cannot create the output file (" + std::strerror(errno) + ")");
    struct flock lock {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;
    if (::fcntl(fd_, F_OFD_SETLK, &lock) != 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      if (err == EAGAIN || err == EACCES)
        throw InputError(path + ": another vanedem process is writing this output; not starting a second writer");
      throw InputError(path + ": cannot lock the output file (" + std::strerror(err) + ")");
    }
  }
  ~PartialFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;
  const std::string& path() const { return path_; }
  void sync() const {
    if (::fsync(fd_) != 0)
      throw std::runtime_error("cannot sync " + path_ + " to the disk (" + std::strerror(errno) + ")");
  }

 private:
  std::string path_;
  int fd_ = -1;
};

std::string overrides_text(const Experiment& ex) {
  std::string overrides;
  for (const auto& o : ex.overrides) overrides += o + "\n";
  return overrides;
}

// The root attributes known when the run starts: every parameter, the derived ones, provenance.
void write_start_attributes(H5Writer& h5, const Experiment& ex, const Simulation& sim) {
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
  h5.attribute("threads", static_cast<long long>(sim.threads()));
  h5.attribute("experiment_file", ex.path);
  h5.attribute("experiment_toml", ex.toml_text);
  h5.attribute("overrides", overrides_text(ex));
  h5.attribute("engine_version", std::string(kVersion));
  h5.attribute("source_revision", std::string(kSourceRevision));
}

// The root attributes of the end (the summary) and /exit, written once the run has ended.
void write_end(H5Writer& h5, const Simulation& sim, const Recorder& rec, const std::string& end_reason,
               double wall_time, double cpu_time) {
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
  const Exits& exits = rec.exits();
  const std::size_t n_beads = sim.beads().size();
  h5.group("/exit");
  h5.dataset("/exit/time", exits.time, {n_beads});
  h5.dataset("/exit/position", exits.position, {n_beads, 3});
  h5.dataset("/exit/velocity", exits.velocity, {n_beads, 3});
  h5.dataset("/exit/angle", exits.angle, {n_beads});
  h5.dataset("/exit/through_tip", exits.through_tip, {n_beads});
}

// The datasets that grow during the run, with their rows' shapes: /series and /snapshots.
// (expected: the most rows the run can have, so that a short run's chunks are not larger than
// its whole dataset: HDF5 allocates whole chunks)
struct Growing {
  std::string name;
  H5Writer::Type type;
  std::vector<std::size_t> row;
  bool compress;
  std::size_t expected;
};
// (steps: the most steps the run can take; dt: s, its time step)
std::vector<Growing> growing_datasets(const Params& p, std::size_t n_beads, long long steps, double dt) {
  auto rows_every = [&](double interval) {
    return static_cast<std::size_t>(static_cast<double>(steps) / std::max(1.0, std::round(interval / dt))) + 2;
  };
  std::vector<Growing> out;
  // compressed as H5Writer::dataset would compress the whole dataset written at once, if its
  // rows are large enough to be chunks of their own (growing(): a compressed chunk is one row):
  // rows of 64 values or more (a snapshot of 64 beads or more), not the radial bins' rows
  auto add = [&](std::string name, H5Writer::Type type, std::vector<std::size_t> row, std::size_t rows) {
    std::vector<std::size_t> dims{rows};
    dims.insert(dims.end(), row.begin(), row.end());
    std::size_t per_row = 1;
    for (const std::size_t d : row) per_row *= d;
    out.push_back({std::move(name), type, row, H5Writer::compressed(dims) && per_row >= 64, rows});
  };
  const std::size_t rows = rows_every(p.series_interval);
  for (const char* c : kColumnNames) add(std::string("/series/") + c, H5Writer::Type::float64, {}, rows);
  const std::size_t bins = static_cast<std::size_t>(p.radial_bins);
  add("/series/pp_contacts", H5Writer::Type::float64, {bins}, rows);
  add("/series/pp_sliding", H5Writer::Type::float64, {bins}, rows);
  if (p.snapshot_interval > 0.0) {
    const std::size_t k = rows_every(p.snapshot_interval);
    add("/snapshots/time", H5Writer::Type::float64, {}, k);
    add("/snapshots/position", H5Writer::Type::float64, {n_beads, 3}, k);
    add("/snapshots/velocity", H5Writer::Type::float64, {n_beads, 3}, k);
    add("/snapshots/spin", H5Writer::Type::float64, {n_beads, 3}, k);
    add("/snapshots/on_vane", H5Writer::Type::int8, {n_beads}, k);
    add("/snapshots/left_vane", H5Writer::Type::int8, {n_beads}, k);
  }
  return out;
}

// A new output file: its attributes of the start, its groups, the growing datasets (empty), the
// snapshots' per-bead datasets of t = 0, and /progress; all of it before SWMR begins, which
// allows no new objects.
void create_layout(H5Writer& h5, const Experiment& ex, const Simulation& sim, const Recorder& rec,
                   const std::vector<Growing>& grows) {
  write_start_attributes(h5, ex, sim);
  h5.group("/series");
  const std::size_t n = sim.beads().size();
  if (ex.params.snapshot_interval > 0.0) {
    h5.group("/snapshots");
    const Snapshots& snap = rec.snapshots();
    std::vector<std::int64_t> id(n), layer(n);
    std::vector<double> initial;
    for (std::size_t b = 0; b < n; ++b) {
      id[b] = static_cast<std::int64_t>(b);
      layer[b] = layer_index(snap.initial_position[b].y(), sim.params().radius);
      for (int a = 0; a < 3; ++a) initial.push_back(snap.initial_position[b][a]);
    }
    h5.dataset("/snapshots/id", id, {n});
    h5.dataset("/snapshots/initial_position", initial, {n, 3});
    h5.dataset("/snapshots/initial_layer", layer, {n});
  }
  for (const Growing& g : grows) h5.growing(g.name, g.type, g.row, g.compress, g.expected);
}

// /progress, for readers of a running file (vanedem show): [t (s), end time (s), wall time
// so far (s), beads left]; removed when the run finishes.
constexpr const char* kProgress = "/progress";

// The rows and snapshots the recorder holds, appended to the file; then let go.
void append_held(H5Writer& h5, Recorder& rec) {
  const Series& s = rec.series();
  if (s.rows > 0) {
    for (const auto& [name, column] : s.columns) h5.append("/series/" + name, column.data(), s.rows);
    h5.append("/series/pp_contacts", s.pp_contacts.data(), s.rows);
    h5.append("/series/pp_sliding", s.pp_sliding.data(), s.rows);
  }
  const Snapshots& snap = rec.snapshots();
  if (snap.count > 0) {
    h5.append("/snapshots/time", snap.time.data(), snap.count);
    h5.append("/snapshots/position", snap.position.data(), snap.count);
    h5.append("/snapshots/velocity", snap.velocity.data(), snap.count);
    h5.append("/snapshots/spin", snap.spin.data(), snap.count);
    h5.append("/snapshots/on_vane", snap.on_vane.data(), snap.count);
    h5.append("/snapshots/left_vane", snap.left_vane.data(), snap.count);
  }
  rec.clear_written();
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  return buf;
}

const char* signal_words(int sig) {
  if (sig == SIGINT) return "interrupted (SIGINT)";
  if (sig == SIGTERM) return "terminated (SIGTERM)";
  return "stopped by SIGUSR1";
}

// A checkpoint that this run may continue from: of this engine, this experiment, these threads.
// Throws InputError saying why not.
Checkpoint usable_checkpoint(const std::string& path, const Experiment& ex, const RunOptions& options) {
  Checkpoint ck = read_checkpoint(path);
  const CheckpointHeader& h = ck.header;
  if (h.engine_version != kVersion || h.source_revision != kSourceRevision)
    throw InputError(path + ": the checkpoint was written by vanedem " + h.engine_version + " (" + h.source_revision +
                     "), not by this one, " + kVersion + " (" + kSourceRevision + "); run the experiment afresh");
  if (h.experiment_toml != ex.toml_text)
    throw InputError(path + ": the checkpoint is of another experiment (its text differs from " + ex.path +
                     "'s); run the experiment afresh");
  if (h.overrides != overrides_text(ex))
    throw InputError(path + ": the checkpoint is of other --set options than these; run the experiment afresh");
  if (options.threads_given && h.threads != options.threads)
    throw InputError(path + ": the checkpoint was written with --threads " + std::to_string(h.threads) +
                     "; resume with the same count (the results are bit-identical only for it)");
  return ck;
}

}  // namespace

std::string partial_path(const std::string& output) { return output + ".partial"; }
std::string checkpoint_path(const std::string& output) { return output + ".checkpoint"; }

CheckpointHeader read_checkpoint_header(const std::string& output) {
  return read_checkpoint(checkpoint_path(output)).header;
}

int run_experiment(const Experiment& ex, const RunOptions& options) {
  const Params& p = ex.params;
  const fs::path out_dir = fs::path(options.output).parent_path();
  if (!out_dir.empty() && !fs::is_directory(out_dir))
    throw InputError(options.output + ": cannot write the output: directory " + out_dir.string() + " does not exist");
  const std::string partial = partial_path(options.output), checkpoint = checkpoint_path(options.output);
  const std::string dir = out_dir.empty() ? "." : out_dir.string();
  const std::string resume_hint = "resume with: vanedem run --resume " + partial;

  // Resume, or start afresh (the whole decision before anything is written).
  std::optional<Checkpoint> ck;
  if (options.resume) {
    if (!fs::exists(partial)) throw InputError(partial + ": no such unfinished output to resume");
    ck = usable_checkpoint(checkpoint, ex, options);
  } else if (options.resume_if_possible && fs::exists(checkpoint) && fs::exists(partial)) {
    try {
      ck = usable_checkpoint(checkpoint, ex, options);
    } catch (const InputError& e) {
      std::fprintf(stderr, "vanedem: %s (starting afresh)\n", e.what());
    }
  }
  const int threads = ck && !options.threads_given ? static_cast<int>(ck->header.threads) : options.threads;

  PartialFile file(partial);  // locked: a second writer of this output is refused here
  bool have_checkpoint = ck.has_value();
  struct RemoveUnlessResumable {  // a file without a checkpoint cannot be continued: not kept
    const std::string& path;
    const bool& keep;
    ~RemoveUnlessResumable() {
      std::error_code ec;
      if (!keep) fs::remove(path, ec);
    }
  } remove_unless_resumable{partial, have_checkpoint};
  // The state begins with the wall and processor times of the sessions before (2 doubles).
  auto state_reader = [&] { return StateReader(ck->state.data(), ck->state.size()); };
  Beads beads;
  if (ck) {
    StateReader in = state_reader();
    in.value<double>();
    in.value<double>();
    beads = Simulation::beads_in_state(in);
  } else {
    beads = initial_beads(p);
  }
  if (!ck) {
    std::error_code ec;
    fs::remove(checkpoint, ec);  // an older run's, which this new file would not match
  }
  std::optional<H5Writer> h5;
  h5.emplace(partial, ck ? H5Writer::Mode::reopen : H5Writer::Mode::create_for_swmr);

  g_signal = 0;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGUSR1, on_signal);

  Simulation sim(p, std::move(beads), threads);
  Recorder rec(sim, ex.params);
  double wall_before = 0.0, cpu_before = 0.0;  // s, of the sessions before this one (to the checkpoint)
  const long long n_beads = static_cast<long long>(sim.beads().size());
  const double dt = sim.derived().dt;
  const long long fixed_steps = p.duration > 0 ? std::max<long long>(1, std::llround(p.duration / dt)) : 0;
  const long long max_steps = std::max<long long>(1, std::llround(p.max_duration / dt));
  const long long run_steps = fixed_steps > 0 ? fixed_steps : max_steps;  // the most it can take
  const std::vector<Growing> grows = growing_datasets(p, sim.beads().size(), run_steps, dt);
  if (ck) {
    StateReader in = state_reader();
    in.value(wall_before);
    in.value(cpu_before);
    try {
      sim.restore_state(in);
      rec.restore_state(in);
      if (!in.at_end()) throw std::runtime_error("the state has bytes left over");
    } catch (const std::runtime_error& e) {
      throw InputError(checkpoint + ": the checkpoint does not fit this experiment (" + e.what() + ")");
    }
    // The rows written after the checkpoint are cut off: the resumed run writes them again.
    for (const Growing& g : grows) {
      const bool snapshot = g.name.rfind("/snapshots/", 0) == 0;
      const std::size_t rows = snapshot ? rec.snapshots_total() : rec.series_rows_total();
      if (h5->rows(g.name) < rows)
        throw InputError(partial + ": holds " + std::to_string(h5->rows(g.name)) + " rows of " + g.name +
                         ", fewer than its checkpoint's " + std::to_string(rows));
      h5->set_rows(g.name, rows);
    }
    std::fprintf(stderr, "vanedem: resuming %s from its checkpoint at t = %.6g s (step %lld)\n", partial.c_str(),
                 sim.time(), sim.steps());
  } else {
    rec.observe(sim);
  }
  try {  // (a disk full already, or a file that cannot be written, is found here)
    if (!ck) create_layout(*h5, ex, sim, rec, grows);
    // A resumed file's attributes of the start are written again, from the experiment the
    // checkpoint matched: the same values, whatever a fault that stopped the run while HDF5 was
    // writing its metadata (a full disk) left of them.
    else write_start_attributes(*h5, ex, sim);
    // /progress: created before SWMR begins (a reopened file may have lost it while finishing)
    if (!h5->has(kProgress)) h5->dataset(kProgress, std::vector<double>(4, 0.0), {4});
    h5->start_swmr();
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(partial + ": cannot create the output file (" + e.what() + ")");
  }

  const double end_time = static_cast<double>(run_steps) * dt;
  std::string end_reason;

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const std::clock_t cpu_start = std::clock();
  auto wall_now = [&] { return wall_before + std::chrono::duration<double>(clock::now() - start).count(); };
  auto cpu_now = [&] { return cpu_before + static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC; };
  auto last_report = start, last_flush = start, last_checkpoint = start;
  long long last_steps = sim.steps();

  // A test hook (docs/robustness.md, tests/python/test_resume.py): VANEDEM_TEST_FAIL_FLUSH=N makes
  // the N-th flush fail as a full disk would, for the tests that cannot mount a small file system.
  const char* fail_hook = std::getenv("VANEDEM_TEST_FAIL_FLUSH");
  const long long fail_at = fail_hook ? std::atoll(fail_hook) : 0;
  long long flushes = 0;
  // Every row so far to the file, with /progress (readers see them once HDF5 has flushed).
  auto flush = [&] {
    if (++flushes == fail_at)
      throw std::runtime_error("HDF5: cannot write " + partial + " (disk full: No space left on device; "
                               "simulated by VANEDEM_TEST_FAIL_FLUSH=" + std::to_string(fail_at) + ")");
    append_held(*h5, rec);
    const double progress[4] = {sim.time(), end_time, wall_now(), static_cast<double>(rec.beads_left())};
    h5->write_into(kProgress, progress);
    h5->flush();
  };
  // The rows to the file and the disk, then the state: a checkpoint whose rows are all on the disk.
  auto save_checkpoint = [&] {
    flush();
    file.sync();
    StateWriter state;
    state.value(wall_now());
    state.value(cpu_now());
    sim.save_state(state);
    rec.save_state(state);
    CheckpointHeader h{kVersion, kSourceRevision, ex.path, ex.toml_text, overrides_text(ex), threads, sim.steps(), sim.time()};
    write_checkpoint(checkpoint, h, state.bytes());
    have_checkpoint = true;
  };
  // A failed write stops the run at once; the last checkpoint (if any) stays, with the file.
  auto output_failed = [&](const std::exception& e) -> std::runtime_error {
    if (!have_checkpoint) {
      std::error_code ec;
      fs::remove(partial, ec);
      return std::runtime_error(options.output + ": cannot write the output at t = " + std::to_string(sim.time()) +
                                " s, no checkpoint yet, no file kept: " + e.what());
    }
    return std::runtime_error(options.output + ": cannot write the output at t = " + std::to_string(sim.time()) +
                              " s: " + e.what() + "; the last checkpoint is kept in " + checkpoint + " (" +
                              resume_hint + ")");
  };

  try {
    while (true) {
      if (fixed_steps > 0 && sim.steps() >= fixed_steps) { end_reason = "duration"; break; }
      if (fixed_steps == 0 && rec.beads_left() == n_beads) { end_reason = "all beads left the vane"; break; }
      if (fixed_steps == 0 && sim.steps() >= max_steps) { end_reason = "max_duration"; break; }
      if (g_signal != 0) {
        const int sig = g_signal;
        save_checkpoint();
        std::fprintf(stderr, "%svanedem: %s at t = %.6g s (step %lld); checkpoint saved in %s; %s\n",
                     options.progress ? "\n" : "", signal_words(sig), sim.time(), sim.steps(), checkpoint.c_str(),
                     resume_hint.c_str());
        return 128 + sig;
      }
      sim.step();
      rec.observe(sim);
      // A snapshot goes to the file (HDF5's chunk cache) at once, and the series in batches:
      // the recorder holds little whatever the run's length.
      if (rec.snapshots().count > 0 || rec.series().rows >= 4096) append_held(*h5, rec);
      if ((sim.steps() & 63) == 0) {
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_checkpoint).count() >= p.checkpoint_interval) {
          save_checkpoint();
          last_checkpoint = last_flush = clock::now();
        } else if (std::chrono::duration<double>(now - last_flush).count() >= p.flush_interval) {
          flush();
          last_flush = now;
        }
      }
      if (options.progress && (sim.steps() & 255) == 0) {
        const auto now = clock::now();
        const double since = std::chrono::duration<double>(now - last_report).count();
        if (since >= 0.5) {
          const double rate = static_cast<double>(sim.steps() - last_steps) / since;
          std::string eta;
          if (fixed_steps > 0) eta = ", ETA " + format_seconds(static_cast<double>(fixed_steps - sim.steps()) / rate);
          std::fprintf(stderr, "\r t = %.4f s, %.0f steps/s (%.2g bead-steps/s), %lld/%lld beads left the vane, %s elapsed%s   ",
                       sim.time(), rate, rate * static_cast<double>(n_beads), rec.beads_left(), n_beads,
                       format_seconds(wall_now()).c_str(), eta.c_str());
          last_report = now;
          last_steps = sim.steps();
        }
      }
    }
    rec.finish(sim);
    append_held(*h5, rec);
  } catch (const BlowUp&) {  // deterministic: a resume would blow up again; nothing is kept
    h5.reset();
    std::error_code ec;
    fs::remove(partial, ec);
    fs::remove(checkpoint, ec);
    throw;
  } catch (const std::exception& e) {
    throw output_failed(e);
  }
  const double wall = wall_now(), cpu = cpu_now();
  if (options.progress)
    std::fprintf(stderr, "\r t = %.4f s: %s after %lld steps in %s (%.3g bead-steps/s)%30s\n", sim.time(),
                 end_reason.c_str(), sim.steps(), format_seconds(wall).c_str(),
                 static_cast<double>(sim.steps()) * static_cast<double>(n_beads) / wall, "");
  // The end: SWMR ends with the file's closing; the file is opened again (without SWMR, which
  // allows no new attributes or objects) for the summary and /exit, synced, and renamed.
  try {
    h5->close();
    h5.emplace(partial, H5Writer::Mode::reopen);
    h5->remove(kProgress);
    if (h5->has("/exit")) h5->remove("/exit");  // of an earlier session stopped while finishing
    write_end(*h5, sim, rec, end_reason, wall, cpu);
    h5->close();
    h5.reset();
    file.sync();
    std::error_code ec;
    fs::rename(partial, options.output, ec);
    if (ec) throw std::runtime_error("cannot rename " + partial + " to " + options.output + ": " + ec.message());
    sync_path(dir);
    fs::remove(checkpoint, ec);
  } catch (const std::exception& e) {
    if (have_checkpoint)
      throw std::runtime_error(options.output + ": cannot write the output: " + e.what() + "; the last checkpoint is kept in " +
                               checkpoint + " (" + resume_hint + ")");
    std::error_code ec;
    fs::remove(partial, ec);
    throw std::runtime_error(options.output + ": cannot write the output, no file written: " + e.what());
  }
  write_xdmf_beside(options.output);  // OUT.xmf for ParaView when the run has snapshots
  return 0;
}

}  // namespace vanedem

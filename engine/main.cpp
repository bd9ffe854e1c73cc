// vanedem: the command line. `vanedem run EXPERIMENT.toml [--set section.key=value]... [-o OUT.h5] [--quiet]
// [--resume-if-possible]`, `vanedem run --resume OUT.h5.partial`,
// `vanedem show|xdmf OUT.h5`, `vanedem export lammps EXPERIMENT.toml [--set ...]... -o DIR`,
// `vanedem import lammps DIR -o OUT.h5` (docs/lammps.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "config.hpp"
#include "errors.hpp"
#include "lammps_export.hpp"
#include "lammps_import.hpp"
#include "run.hpp"
#include "show.hpp"
#include "simulation.hpp"
#include "version.hpp"
#include "xdmf_writer.hpp"

namespace {

std::string keys_help() {
  std::string out = "Experiment keys (section.key, unit, default: meaning); see docs/experiments.md:\n";
  const vanedem::Params defaults;
  for (const auto& k : vanedem::param_keys()) {
    std::string value = std::visit(
        [&](auto member) -> std::string {
          using T = std::decay_t<decltype(defaults.*member)>;
          const auto& v = defaults.*member;
          if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
          else if constexpr (std::is_same_v<T, std::string>) return "\"" + v + "\"";
          else if constexpr (std::is_same_v<T, long long>) return std::to_string(v);
          else if constexpr (std::is_same_v<T, double>) {
            char b[32];
            std::snprintf(b, sizeof b, "%g", v);
            return b;
          } else {
            char b[96];
            std::snprintf(b, sizeof b, "[%g, %g, %g]", v[0], v[1], v[2]);
            return b;
          }
        },
        k.member);
    out += "  " + std::string(k.name) + " (" + k.unit + ", " + value + "): " + k.help + "\n";
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vanedem: DEM of beads flowing along a rotating vane (Materials 2011, 4, rolling transition)"};
  app.set_version_flag("--version", std::string("vanedem ") + vanedem::kVersion + " (" + vanedem::kSourceRevision + ")");
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run one experiment and write its HDF5 output");
  std::string experiment, output = "out.h5";
  std::vector<std::string> overrides;
  bool quiet = false;
  int threads = 1;
  std::string resume;
  bool resume_if_possible = false;
  run->add_option("experiment", experiment, "experiment file (TOML); with --resume, the checkpoint's by default");
  run->add_option("--set", overrides, "override a key: section.key=value (TOML value), repeatable")
      ->allow_extra_args(false);
  run->add_option("-o,--output", output, "output HDF5 file")->capture_default_str();
  run->add_flag("-q,--quiet", quiet, "no progress line");
  run->add_option("--threads", threads,
                  "threads of the force loop (for large runs; sweeps are faster run side by side)")
      ->capture_default_str();
  CLI::Option* resume_option =
      run->add_option("--resume", resume,
                      "continue an unfinished run, OUT.h5.partial, from its checkpoint OUT.h5.checkpoint "
                      "(the output is OUT.h5; the experiment and --set options are the checkpoint's unless given)");
  run->add_flag("--resume-if-possible", resume_if_possible,
                "continue -o OUT.h5's unfinished run if its checkpoint fits this experiment, else start afresh")
      ->excludes(resume_option);
  run->footer(keys_help());
  CLI::App* show = app.add_subcommand("show", "print a run's parameters, provenance and summary (from its HDF5 file)");
  std::string run_file;
  vanedem::ShowOptions show_options;
  show->add_option("file", run_file, "output of a run (HDF5)")->required();
  show->add_flag("--toml", show_options.toml, "also print the text of the experiment file");
  CLI::App* xdmf = app.add_subcommand("xdmf", "(re)write OUT.xmf beside a run's OUT.h5 for ParaView (runs with snapshots write it)");
  xdmf->add_option("file", run_file, "output of a run with snapshots (HDF5)")->required();
  // LAMMPS (docs/lammps.md): the experiment as a LAMMPS run, and the run's outputs back as a run file.
  CLI::App* export_cmd = app.add_subcommand("export", "write an experiment as another code's run (lammps)");
  export_cmd->require_subcommand(1);
  CLI::App* export_lammps = export_cmd->add_subcommand(
      "lammps", "write a LAMMPS run of one experiment into DIR: data file, input deck, resolved parameters");
  std::string export_dir;
  vanedem::LammpsExportOptions lammps_options;
  export_lammps->add_option("experiment", experiment, "experiment file (TOML)")->required();
  export_lammps->add_option("--set", overrides, "override a key: section.key=value (TOML value), repeatable")
      ->allow_extra_args(false);
  export_lammps->add_option("-o,--output", export_dir, "run directory (created if missing)")->required();
  export_lammps->add_option("--probe-every", lammps_options.probe_every,
                            "steps between probe samples (0: one per series row)")->capture_default_str();
  export_lammps->add_option("--check-every", lammps_options.check_every,
                            "steps between the checks of beads leaving the vanes")->capture_default_str();
  CLI::App* import_cmd = app.add_subcommand("import", "read another code's run into a run file (lammps)");
  import_cmd->require_subcommand(1);
  CLI::App* import_lammps = import_cmd->add_subcommand(
      "lammps", "read the outputs of a LAMMPS run made from `vanedem export lammps` into OUT.h5");
  std::string import_dir;
  import_lammps->add_option("dir", import_dir, "the run directory")->required();
  import_lammps->add_option("-o,--output", output, "output HDF5 file")->required();
  app.footer(keys_help());  // after the subcommands, which would inherit it
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (show->parsed() || xdmf->parsed()) {
    try {
      if (show->parsed()) vanedem::show_run(run_file, std::cout, show_options);
      else vanedem::write_xdmf(vanedem::xdmf_path_for(run_file), run_file);
      return 0;
    } catch (const vanedem::InputError& e) {
      std::fprintf(stderr, "vanedem: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vanedem: %s: %s\n", run_file.c_str(), e.what());
      return 1;
    }
  }
  if (export_lammps->parsed() || import_lammps->parsed()) {
    const std::string& what = export_lammps->parsed() ? experiment : import_dir;
    try {
      if (export_lammps->parsed()) {
        lammps_options.dir = export_dir;
        vanedem::export_lammps(vanedem::load_experiment(experiment, overrides), lammps_options);
      } else {
        vanedem::import_lammps(import_dir, output);
      }
      return 0;
    } catch (const vanedem::InputError& e) {
      std::fprintf(stderr, "vanedem: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vanedem: %s: %s\n", what.c_str(), e.what());
      return 1;
    }
  }
  const bool progress = !quiet && ::isatty(STDERR_FILENO);
  const char* after_progress = progress ? "\n" : "";  // ends the progress line first
  try {
    vanedem::RunOptions options;
    if (!resume.empty()) {
      const std::string suffix = ".partial";
      if (resume.size() <= suffix.size() || resume.compare(resume.size() - suffix.size(), suffix.size(), suffix) != 0)
        throw vanedem::InputError(resume + ": --resume takes an unfinished output, OUT.h5.partial");
      output = resume.substr(0, resume.size() - suffix.size());
      if (experiment.empty()) {  // the checkpoint's experiment, and its --set options
        const vanedem::CheckpointHeader h = vanedem::read_checkpoint_header(output);
        experiment = h.experiment_file;
        if (overrides.empty()) {
          std::istringstream lines(h.overrides);
          for (std::string line; std::getline(lines, line);)
            if (!line.empty()) overrides.push_back(line);
        }
      }
      options.resume = true;
    }
    if (experiment.empty()) throw vanedem::InputError("run: an experiment file is needed (or --resume OUT.h5.partial)");
    const vanedem::Experiment ex = vanedem::load_experiment(experiment, overrides);
    options.output = output;
    options.progress = progress;
    options.threads = threads;
    options.threads_given = run->count("--threads") > 0;
    options.resume_if_possible = resume_if_possible;
    return vanedem::run_experiment(ex, options);
  } catch (const vanedem::InputError& e) {
    std::fprintf(stderr, "vanedem: %s\n", e.what());
    return 2;
  } catch (const vanedem::BlowUp& e) {
    std::fprintf(stderr, "%svanedem: %s: %s\n", after_progress, experiment.c_str(), e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%svanedem: %s: %s\n", after_progress, experiment.c_str(), e.what());
    return 1;
  }
}

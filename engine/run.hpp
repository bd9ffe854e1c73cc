#pragma once
// Running one experiment: the time loop, its end, the progress line and the output file.
#include <string>

#include "checkpoint.hpp"
#include "config.hpp"

namespace vanedem {

struct RunOptions {
  std::string output = "out.h5";
  bool progress = false;  // a progress line on stderr
  int threads = 1;        // of the force loop (OpenMP builds; see threads.hpp)
  bool threads_given = false;  // --threads was given (else a resume takes its checkpoint's)
  bool resume = false;         // continue OUTPUT.partial from OUTPUT.checkpoint, or refuse
  bool resume_if_possible = false;  // continue if they exist and fit, else start afresh
};

// Runs the experiment, writing the output as it goes to OUTPUT.partial (locked against a second
// writer), with checkpoints in OUTPUT.checkpoint, and renames it to OUTPUT when complete
// (docs/robustness.md). Throws InputError (bad input, an unusable checkpoint: exit 2), BlowUp
// (exit 3), std::runtime_error (the output could not be written: exit 1); returns the exit
// status otherwise (0, or 128 + signal when stopped by SIGINT, SIGTERM or SIGUSR1 after saving
// a checkpoint).
int run_experiment(const Experiment& ex, const RunOptions& options);

// The unfinished output and the checkpoint of OUTPUT, beside it.
std::string partial_path(const std::string& output);
std::string checkpoint_path(const std::string& output);
// The header of OUTPUT's checkpoint (the experiment to resume); throws InputError.
CheckpointHeader read_checkpoint_header(const std::string& output);

}  // namespace vanedem

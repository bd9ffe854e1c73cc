#pragma once
// Running one experiment: the time loop, its end, the progress line and the output file.
#include <string>

#include "config.hpp"

namespace vanedem {

struct RunOptions {
  std::string output = "out.h5";
  bool progress = false;  // a progress line on stderr
  int threads = 1;        // of the force loop (OpenMP builds; see threads.hpp)
};

// Runs the experiment and writes the output under a temporary name, renamed when complete.
// Throws InputError (bad input: exit 2), BlowUp (exit 3); returns the exit status otherwise
// (0, or 128 + signal when interrupted by SIGINT or SIGTERM).
int run_experiment(const Experiment& ex, const RunOptions& options);

}  // namespace vanedem

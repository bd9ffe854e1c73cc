#pragma once
// `vanedem show OUT.h5`: a run's parameters, provenance and summary, read from its HDF5 file
// (docs/output-format.md).
#include <ostream>
#include <string>

namespace vanedem {

struct ShowOptions {
  bool toml = false;  // also print the experiment file's text (experiment_toml)
};

// Prints the summary of the run file h5_path; throws InputError if it cannot be read.
void show_run(const std::string& h5_path, std::ostream& out, const ShowOptions& options = {});

}  // namespace vanedem

#pragma once
// Reading an experiment: a TOML file (docs/experiments.md), the files it `extends`, and the
// command line's `--set section.key=value` overrides, into checked Params.
#include <map>
#include <string>
#include <vector>

#include "params.hpp"

namespace vanedem {

struct Experiment {
  Params params;
  std::string path;                   // the experiment file as given
  std::string toml_text;              // its text, then the text of every file it extends
  std::vector<std::string> overrides; // the --set options as given
  std::map<std::string, std::string> origin;  // key -> where its value came from (file or "--set")
};

// Throws InputError naming the file (or --set), the key and the problem.
Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides);

// Checks every value and the derived time step; throws InputError.
void validate(const Params& p, const std::map<std::string, std::string>& origin);

}  // namespace vanedem

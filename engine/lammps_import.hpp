#pragma once
// `vanedem import lammps DIR -o OUT.h5`: the outputs of a LAMMPS run made from
// `vanedem export lammps` (docs/lammps.md) as a run file of docs/output-format.md. Every series
// LAMMPS gives is there; those it cannot give (the dissipation, the elastic energy, the works, the
// bead-bead contact counts) are absent; the root attribute `engine` says whose run it is.
#include <string>

namespace vanedem {

// Throws InputError for a directory that is not a finished exported run.
void import_lammps(const std::string& dir, const std::string& output);

}  // namespace vanedem

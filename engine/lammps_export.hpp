#pragma once
// `vanedem export lammps EXPERIMENT.toml [--set k=v]... -o DIR`: one experiment as a complete
// LAMMPS run (GRANULAR package; docs/lammps.md): in DIR the data file of the beads vanedem starts
// from, the input deck with the contact law and parameters as SPEC §3 derives them, the resolved
// parameters (params.toml, itself an experiment file) and the provenance (export.toml) that
// `vanedem import lammps` reads back.
#include <string>

#include "config.hpp"

namespace vanedem {

struct LammpsExportOptions {
  std::string dir;
  // Steps between two samples of the probe (bead-vane contacts of vane 0); 0: one sample at every
  // series row. At most the steps of a row.
  long long probe_every = 0;
  // Steps between two checks of which beads have left the vanes (exits, the end of a run until
  // every bead has left, the beads out of every surface's reach). Each check costs LAMMPS an
  // atom-style evaluation over every bead.
  long long check_every = 10;
};

// Largest friction coefficient LAMMPS' granular pair style and wall fix accept (xmu).
inline constexpr double kLammpsMaxFriction = 1.0e4;

// Writes the run directory; throws InputError naming the key for what LAMMPS cannot express,
// and for bad options.
void export_lammps(const Experiment& ex, const LammpsExportOptions& options);

}  // namespace vanedem

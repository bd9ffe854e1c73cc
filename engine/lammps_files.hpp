#pragma once
// The files of a LAMMPS run directory (docs/lammps.md), shared by `vanedem export lammps`, which
// writes the deck and its inputs, and `vanedem import lammps`, which reads the run's outputs.
namespace vanedem::lammps_files {

// Written by the export.
inline constexpr const char* kDeck = "in.vanedem";          // the LAMMPS input deck
inline constexpr const char* kData = "beads.data";          // the beads at t = 0 (read_data)
inline constexpr const char* kParams = "params.toml";       // the resolved parameters, an experiment file
inline constexpr const char* kExport = "export.toml";       // provenance and the deck's output cadences

// Written by LAMMPS (the deck names them; the log is `-log log.lammps`, LAMMPS' default name).
inline constexpr const char* kLog = "log.lammps";            // thermo rows at every series row, the loop time
inline constexpr const char* kProbe = "probe.dump";          // bead-vane 0 contacts, every probe_every steps
inline constexpr const char* kProbeFinal = "probe_final.dump";  // the same at the last step
inline constexpr const char* kSnapshots = "snapshots.dump";  // every bead, every snapshot
inline constexpr const char* kExits = "exits.dump";          // beads whose "beyond the vanes" flag changed
inline constexpr const char* kFlight = "flight.dump";        // beads whose "out of reach" flag changed

}  // namespace vanedem::lammps_files

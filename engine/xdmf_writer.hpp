#pragma once
// The XDMF file beside a run's HDF5 (OUT.h5 -> OUT.xmf), which ParaView opens directly
// (docs/paraview.md): a temporal collection with, at each snapshot, the beads as a point set
// (vane-frame positions from /snapshots/position; id, velocity, spin, on_vane, left_vane,
// initial_position and the initial layers as point data), the vanes as quadrilaterals (vane 0:
// x in [0, Lp], y = 0, z in [z_min, z_max] in the vane frame; with vane.count and vane.pitch_deg,
// every vane where it stands) and, when the run has one, the disc as a polygon.
//
// Everything the XDMF points at in the HDF5 is what the file holds: the shapes and element types
// it declares are read from the file itself. The initial layers, which the HDF5 does not hold,
// are written inline (a few bytes per bead) once and included at every snapshot.
#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace vanedem {

// What the XDMF describes, as read from a run file.
struct XdmfRun {
  std::string h5_name;  // the HDF5 file as the XDMF names it: relative to the .xmf's directory
  std::size_t beads = 0;
  std::vector<double> times;  // [K] /snapshots/time
  double radius = 0, vane_length = 0, vane_z_min = 0, vane_z_max = 0;
  int vane_count = 1;
  double vane_pitch = 0;  // rad
  bool disc = false;
  double disc_z = 0, disc_radius = 0;
  // Per bead: floor(y0 / 2R), the layer counted from the vane (the shading of fig. 2), and
  // floor(z0 / 2R), the layer counted from z = 0 (the packing's horizontal layers).
  std::vector<long long> layer, z_layer;
  // The datasets of /snapshots referred to, with their XDMF type (NumberType, Precision) and shape.
  struct Dataset {
    std::string name;
    std::string number_type;
    int precision = 0;
    std::vector<std::size_t> shape;
  };
  std::vector<Dataset> datasets;
};

// OUT.h5 -> OUT.xmf (any other extension is replaced too; none: .xmf appended).
std::string xdmf_path_for(const std::string& h5_path);

// Reads what the XDMF needs from a run file with /snapshots; throws InputError otherwise.
XdmfRun read_xdmf_run(const std::string& h5_path);

// The XDMF text, written to a stream or returned.
void write_xdmf_text(std::ostream& out, const XdmfRun& run);
std::string xdmf_text(const XdmfRun& run);

// Writes the XDMF of h5_path at xmf_path, under a temporary name renamed when complete.
void write_xdmf(const std::string& xmf_path, const std::string& h5_path);

// After a run: writes OUT.xmf beside OUT.h5 if the run has snapshots; otherwise removes a stale
// OUT.xmf of an earlier run, which would point at snapshots that are no longer there.
void write_xdmf_beside(const std::string& h5_path);

}  // namespace vanedem

#include "xdmf_writer.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "errors.hpp"
#include "h5_reader.hpp"
#include "layer.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace {

// The per-bead datasets of /snapshots the XDMF shows, and how.
struct Field {
  const char* name;
  const char* attribute_type;  // XDMF AttributeType; nullptr: the geometry
  bool per_snapshot;           // [K, N, ...] (one slice per snapshot) or [N, ...]
};
constexpr Field kFields[] = {
    {"position", nullptr, true},          {"id", "Scalar", false},
    {"velocity", "Vector", true},         {"spin", "Vector", true},
    {"on_vane", "Scalar", true},          {"left_vane", "Scalar", true},
    {"initial_position", "Vector", false},
};

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string join(const std::vector<std::size_t>& v, std::size_t from = 0) {
  std::string s;
  for (std::size_t i = from; i < v.size(); ++i) s += (s.empty() ? "" : " ") + std::to_string(v[i]);
  return s;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

const XdmfRun::Dataset& dataset(const XdmfRun& run, const std::string& name) {
  for (const auto& d : run.datasets)
    if (d.name == name) return d;
  throw std::logic_error("xdmf: no dataset " + name);
}

// A DataItem for dataset d: whole, or its slice k along the first axis. The slice uses Xdmf3's
// "file:path|start:stride:count:dataspace" form, which ParaView's Xdmf3 readers read without
// loading the rest of the dataset.
std::string data_item(const XdmfRun& run, const XdmfRun::Dataset& d, long long k, const std::string& indent) {
  const std::string type = "NumberType=\"" + d.number_type + "\" Precision=\"" + std::to_string(d.precision) + "\"";
  std::string ref = xml_escape(run.h5_name) + ":/snapshots/" + d.name;
  std::string dims = join(d.shape);
  if (k >= 0) {
    std::vector<std::size_t> start(d.shape.size(), 0), stride(d.shape.size(), 1), count(d.shape);
    start[0] = static_cast<std::size_t>(k);
    count[0] = 1;
    ref += "|" + join(start) + ":" + join(stride) + ":" + join(count) + ":" + join(d.shape);
    dims = join(d.shape, 1);
  }
  return indent + "<DataItem Dimensions=\"" + dims + "\" " + type + " Format=\"HDF\">" + ref + "</DataItem>\n";
}

std::string inline_integers(const std::vector<long long>& v, const std::string& indent) {
  std::string s = indent + "<DataItem Dimensions=\"" + std::to_string(v.size()) +
                  "\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + std::to_string(v[i]);
  return s + "</DataItem>\n";
}

// The vanes (quadrilaterals, where they stand in the vane frame: vane k at 2 pi k / count ahead of
// vane 0, its up direction turned by the pitch) and the disc (a polygon), written inline.
std::string walls_text(const XdmfRun& run) {
  std::ostringstream x;
  const int n = run.vane_count;
  std::string connectivity, points;
  const double cp = std::cos(run.vane_pitch), sp = std::sin(run.vane_pitch);
  for (int k = 0; k < n; ++k) {
    const double th = 2.0 * M_PI * k / n, c = std::cos(th), s = std::sin(th);
    const double radial[3] = {c, s, 0.0};
    const double up[3] = {sp * s, -sp * c, cp};  // -sin(pitch) (-s, c, 0) + cos(pitch) z
    const double corner[4][2] = {{0.0, run.vane_z_min}, {run.vane_length, run.vane_z_min},
                                 {run.vane_length, run.vane_z_max}, {0.0, run.vane_z_max}};
    for (int i = 0; i < 4; ++i) {
      connectivity += (connectivity.empty() ? "" : " ") + std::to_string(4 * k + i);
      for (int a = 0; a < 3; ++a)
        points += (points.empty() ? "" : " ") + number(corner[i][0] * radial[a] + corner[i][1] * up[a]);
    }
  }
  x << "        <Grid Name=\"vanes\" GridType=\"Uniform\">\n"
    << "          <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"" << n << "\">\n"
    << "            <DataItem Dimensions=\"" << n << " 4\" NumberType=\"Int\" Precision=\"4\" Format=\"XML\">"
    << connectivity << "</DataItem>\n"
    << "          </Topology>\n"
    << "          <Geometry GeometryType=\"XYZ\">\n"
    << "            <DataItem Dimensions=\"" << 4 * n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">"
    << points << "</DataItem>\n"
    << "          </Geometry>\n"
    << "        </Grid>\n";
  if (run.disc) {
    constexpr int sides = 72;
    std::string ring, circle;
    for (int i = 0; i < sides; ++i) {
      const double a = 2.0 * M_PI * i / sides;
      ring += (i ? " " : "") + std::to_string(i);
      circle += (i ? " " : "") + number(run.disc_radius * std::cos(a)) + " " + number(run.disc_radius * std::sin(a)) +
                " " + number(run.disc_z);
    }
    x << "        <Grid Name=\"disc\" GridType=\"Uniform\">\n"
      << "          <Topology TopologyType=\"Polygon\" NumberOfElements=\"1\" NodesPerElement=\"" << sides << "\">\n"
      << "            <DataItem Dimensions=\"1 " << sides << "\" NumberType=\"Int\" Precision=\"4\" Format=\"XML\">" << ring
      << "</DataItem>\n"
      << "          </Topology>\n"
      << "          <Geometry GeometryType=\"XYZ\">\n"
      << "            <DataItem Dimensions=\"" << sides << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << circle
      << "</DataItem>\n"
      << "          </Geometry>\n"
      << "        </Grid>\n";
  }
  return x.str();
}

}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  fs::path p(h5_path);
  if (p.extension() == ".xmf") return h5_path + ".xmf";
  p.replace_extension(".xmf");
  return p.string();
}

XdmfRun read_xdmf_run(const std::string& h5_path) {
  H5Reader h5(h5_path);
  if (!h5.has_object("/snapshots")) throw InputError(h5_path + ": no /snapshots (run with output.snapshot_interval > 0)");
  XdmfRun run;
  run.h5_name = fs::path(h5_path).filename().string();
  auto attribute = [&](const char* name) {
    const auto v = h5.number(name);
    if (!v) throw InputError(h5_path + ": no numeric attribute " + name);
    return *v;
  };
  run.radius = attribute("particles.radius");
  run.vane_length = attribute("vane.length");
  run.vane_z_min = attribute("vane.z_min");
  run.vane_z_max = attribute("vane.z_max");
  // Keys added after the first layout: older files hold one vertical vane and no disc.
  run.vane_count = static_cast<int>(std::llround(h5.number("vane.count").value_or(1.0)));
  run.vane_pitch = h5.number("vane.pitch_deg").value_or(0.0) * M_PI / 180.0;
  run.disc = h5.number("disc.enabled").value_or(0.0) != 0.0;
  run.disc_z = h5.number("disc.z").value_or(0.0);
  run.disc_radius = h5.number("disc.radius").value_or(0.0);
  if (run.vane_count < 1) throw InputError(h5_path + ": vane.count is below 1");
  run.times = h5.read("/snapshots/time");
  const std::size_t k = run.times.size();
  run.beads = h5.shape("/snapshots/id").at(0);
  for (const Field& f : kFields) {
    const std::string path = std::string("/snapshots/") + f.name;
    const H5Type t = h5.type(path);
    XdmfRun::Dataset d{f.name, t.number_type, t.precision, h5.shape(path)};
    const std::size_t lead = f.per_snapshot ? 2 : 1;
    bool ok = d.shape.size() >= lead && d.shape.size() <= lead + 1 && d.shape[lead - 1] == run.beads &&
              (!f.per_snapshot || d.shape[0] == k);
    if (ok && d.shape.size() == lead + 1) ok = d.shape.back() == 3;
    if (!ok) throw InputError(h5_path + ": " + path + " has shape [" + join(d.shape) + "], not that of docs/output-format.md");
    run.datasets.push_back(d);
  }
  const std::vector<double> initial = h5.read("/snapshots/initial_position");
  run.layer.resize(run.beads);
  run.z_layer.resize(run.beads);
  for (std::size_t b = 0; b < run.beads; ++b) {
    run.layer[b] = layer_index(initial[3 * b + 1], run.radius);
    run.z_layer[b] = layer_index(initial[3 * b + 2], run.radius);
  }
  return run;
}

void write_xdmf_text(std::ostream& x, const XdmfRun& run) {
  const std::string n = std::to_string(run.beads);
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!-- vanedem: the snapshots of " << xml_escape(run.h5_name) << " for ParaView (docs/paraview.md): open with\n"
    << "     the Xdmf3 Reader. Vane frame: x along the vane, y normal to it, z up; SI units; velocity\n"
    << "     relative to the vane, spin in the lab frame (docs/output-format.md). layer = floor(y0 / 2R),\n"
    << "     z_layer = floor(z0 / 2R), from the bead's position at t = 0. -->\n"
    << "<Xdmf Version=\"3.0\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::string layer = inline_integers(run.layer, "            ");
  const std::string z_layer = inline_integers(run.z_layer, "            ");
  const std::string walls = walls_text(run);
  for (std::size_t k = 0; k < run.times.size(); ++k) {
    const long long kk = static_cast<long long>(k);
    // The spatial collection has no name: ParaView's Xdmf3 reader then keeps the blocks' names
    // ("beads", "vanes", "disc") the same at every time step, so Extract Block holds across time.
    x << "      <Grid GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << "        <Time Value=\"" << number(run.times[k]) << "\"/>\n"
      << "        <Grid Name=\"beads\" GridType=\"Uniform\">\n"
      << "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
      << data_item(run, dataset(run, "id"), -1, "            ")  // bead b is vertex b
      << "          </Topology>\n"
      << "          <Geometry GeometryType=\"XYZ\">\n"
      << data_item(run, dataset(run, "position"), kk, "            ")
      << "          </Geometry>\n";
    for (const Field& f : kFields) {
      if (f.attribute_type == nullptr) continue;
      x << "          <Attribute Name=\"" << f.name << "\" AttributeType=\"" << f.attribute_type << "\" Center=\"Node\">\n"
        << data_item(run, dataset(run, f.name), f.per_snapshot ? kk : -1, "            ")
        << "          </Attribute>\n";
    }
    x << "          <Attribute Name=\"layer\" AttributeType=\"Scalar\" Center=\"Node\">\n" << layer
      << "          </Attribute>\n"
      << "          <Attribute Name=\"z_layer\" AttributeType=\"Scalar\" Center=\"Node\">\n" << z_layer
      << "          </Attribute>\n"
      << "        </Grid>\n"
      << walls
      << "      </Grid>\n";
  }
  x << "    </Grid>\n"
    << "  </Domain>\n"
    << "</Xdmf>\n";
}

std::string xdmf_text(const XdmfRun& run) {
  std::ostringstream x;
  write_xdmf_text(x, run);
  return x.str();
}

void write_xdmf(const std::string& xmf_path, const std::string& h5_path) {
  const XdmfRun run = read_xdmf_run(h5_path);
  if (run.h5_name.find_first_of(":|") != std::string::npos)
    throw InputError(h5_path + ": an XDMF file cannot refer to an HDF5 file whose name holds ':' or '|'");
  const std::string temp = xmf_path + ".part" + std::to_string(::getpid());
  {
    // (written as it is made: the text grows with the snapshots, about 12 kB each, and a long
    // run's would otherwise be held in memory, twice, at the end of the run)
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    write_xdmf_text(out, run);
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw std::runtime_error("cannot write " + xmf_path + " (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(temp, xmf_path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw std::runtime_error("cannot rename " + temp + " to " + xmf_path);
  }
}

void write_xdmf_beside(const std::string& h5_path) {
  const std::string xmf = xdmf_path_for(h5_path);
  bool snapshots = false;
  {
    H5Reader h5(h5_path);
    snapshots = h5.has_object("/snapshots");
  }
  if (snapshots) {
    write_xdmf(xmf, h5_path);
    return;
  }
  // Only a file this writer wrote is removed.
  std::ifstream in(xmf, std::ios::binary);
  std::string head(256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  in.close();
  if (head.find("<!-- vanedem: the snapshots of") != std::string::npos) {
    std::error_code ec;
    fs::remove(xmf, ec);
  }
}

}  // namespace vanedem

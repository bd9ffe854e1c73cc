#include "lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml.hpp>

#include "errors.hpp"
#include "lammps_files.hpp"
#include "packing.hpp"
#include "params.hpp"
#include "version.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace files = lammps_files;
namespace {

// Every number of the deck and the data file is written so that it reads back as the same double:
// the shortest of 15, 16 and 17 significant digits that does.
std::string num(double x) {
  char b[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  return b;
}

// Steps between two rows (or snapshots), as engine/recorder.cpp counts them.
long long steps_per(double interval, double dt) { return std::max<long long>(1, std::llround(interval / dt)); }

std::string where(const Experiment& ex, const std::string& key) {
  auto it = ex.origin.find(key);
  return (it == ex.origin.end() ? std::string("default") : it->second) + ": " + key;
}

// The keys LAMMPS cannot express: one line naming the key, the value and why (docs/lammps.md).
void refuse_what_lammps_cannot_express(const Experiment& ex) {
  const Params& p = ex.params;
  const std::pair<const char*, double> frictions[] = {
      {"contact.mu_wall", p.mu_wall}, {"contact.mu_bead", p.mu_bead}, {"disc.mu", p.mu_disc}};
  for (const auto& [key, mu] : frictions) {
    if (std::string(key) == "disc.mu" && !p.disc_enabled) continue;
    if (mu > kLammpsMaxFriction)
      throw InputError(where(ex, key) + " = " + num(mu) +
                       ": LAMMPS cannot express it: pair gran/hooke/history and fix wall/gran accept "
                       "friction coefficients up to 1e4");
  }
}

// The geometry of the deck's surfaces and of the beads' reach (SPEC §1, vane.hpp).
struct DeckGeometry {
  double thick;         // m, thickness of a vane's block behind its face, and of the disc's
  double cos_pitch, sin_pitch;
  double zone_z_lo, zone_z_hi;  // m: a bead is on the vanes' span while r <= Lp and z in [lo, hi]
  double reach_radius;  // m: beyond it (or beyond reach_z_*) no surface can touch a bead
  double reach_z_lo, reach_z_hi;
  double gone_margin;   // m: beads this far beyond the reach are removed from the run
};

DeckGeometry geometry(const Params& p, const Derived& d, long long check_every) {
  DeckGeometry g{};
  const double R = p.radius;
  g.thick = 10.0 * R;
  const double pitch = p.pitch_deg * M_PI / 180.0;
  g.cos_pitch = std::cos(pitch);
  g.sin_pitch = std::sin(pitch);
  g.zone_z_lo = p.vane_z_min * g.cos_pitch;  // Vane::beyond
  g.zone_z_hi = p.vane_z_max * g.cos_pitch;
  // The vane's block: its face leans by z' sin(pitch), its back lies `thick` behind.
  const double lean = std::max(std::fabs(p.vane_z_min), std::fabs(p.vane_z_max)) * std::fabs(g.sin_pitch);
  g.reach_radius = std::hypot(p.length, g.thick + lean) + 2.0 * R;
  g.reach_z_lo = g.zone_z_lo - 2.0 * R;
  g.reach_z_hi = g.zone_z_hi + 2.0 * R;
  if (p.disc_enabled) {
    g.reach_radius = std::max(g.reach_radius, p.disc_radius + 2.0 * R);
    g.reach_z_lo = std::min(g.reach_z_lo, p.disc_z - g.thick - 2.0 * R);
    g.reach_z_hi = std::max(g.reach_z_hi, p.disc_z + 2.0 * R);
  }
  // A bead out of reach is recorded (flight.dump) at the next check and removed only once it is
  // this much farther: four checks' flight at twice the tip speed plus 20 m/s, at least 2 cm.
  const double speed = 2.0 * std::fabs(d.omega) * g.reach_radius + 20.0;
  g.gone_margin = std::max(0.02, 4.0 * static_cast<double>(check_every) * d.dt * speed);
  return g;
}

void write_data_file(const fs::path& path, const Experiment& ex, const Beads& b) {
  const Params& p = ex.params;
  const double R = p.radius;
  std::array<double, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = hi[a] = b.position[0][a];
    for (const Vec3& x : b.position) lo[a] = std::min(lo[a], x[a]), hi[a] = std::max(hi[a], x[a]);
    lo[a] -= 2.0 * R;  // the initial box: the beads' bounding box and a bead diameter (boundary m
    hi[a] += 2.0 * R;  // grows it as they spread)
  }
  std::ofstream out(path);
  out << "# vanedem export lammps: the beads of " << ex.path << " at t = 0 (vanedem " << kVersion
      << "), lab frame = vane frame; SI units. Atoms: id type diameter density x y z; Velocities: "
         "id vx vy vz wx wy wz\n\n";
  out << b.size() << " atoms\n1 atom types\n\n";
  const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) out << num(lo[a]) << " " << num(hi[a]) << " " << names[a] << "lo " << names[a] << "hi\n";
  out << "\nAtoms # sphere\n\n";
  const std::string diameter = num(2.0 * R), density = num(p.density);
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Vec3& x = b.position[k];
    out << k + 1 << " 1 " << diameter << " " << density << " " << num(x.x()) << " " << num(x.y()) << " "
        << num(x.z()) << "\n";
  }
  out << "\nVelocities\n\n";
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Vec3& v = b.velocity[k];
    const Vec3 w = p.rotations ? b.spin[k] : Vec3::Zero();  // blocked rotations: spins held at zero
    out << k + 1 << " " << num(v.x()) << " " << num(v.y()) << " " << num(v.z()) << " " << num(w.x()) << " "
        << num(w.y()) << " " << num(w.z()) << "\n";
  }
  if (!out) throw InputError(path.string() + ": cannot write the data file");
}

// The resolved parameters as an experiment file: `vanedem run DIR/params.toml` is the same run.
void write_params(const fs::path& path, const Experiment& ex) {
  const Params& p = ex.params;
  std::ostringstream out;
  out << "# vanedem export lammps: the resolved parameters of " << ex.path
      << " (after extends and --set); an experiment file: `vanedem run` on it makes the same run\n";
  std::string section;
  for (const ParamKey& key : param_keys()) {
    const std::string name = key.name;
    const std::string sec = name.substr(0, name.find('.')), leaf = name.substr(name.find('.') + 1);
    if (sec != section) {
      out << "\n[" << sec << "]\n";
      section = sec;
    }
    out << leaf << " = ";
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(p.*member)>;
          const T& v = p.*member;
          if constexpr (std::is_same_v<T, bool>) out << (v ? "true" : "false");
          else if constexpr (std::is_same_v<T, long long>) out << v;
          else if constexpr (std::is_same_v<T, double>) out << num(v);
          else if constexpr (std::is_same_v<T, std::string>) {
            const std::string s = v.empty() ? v : fs::absolute(v).lexically_normal().string();
            out << toml::value(s);
          } else out << "[" << num(v[0]) << ", " << num(v[1]) << ", " << num(v[2]) << "]";
        },
        key.member);
    out << "\n";
  }
  std::ofstream file(path);
  file << out.str();
  if (!file) throw InputError(path.string() + ": cannot write the parameters");
}

struct Cadence {
  long long beads;
  long long steps;           // length of the run (steps)
  bool until_left;           // run.duration = 0: until every bead has left the vanes
  long long steps_per_row, steps_per_snapshot, probe_every, check_every;
};

void write_export_toml(const fs::path& path, const Experiment& ex, const Cadence& c, const DeckGeometry& g) {
  toml::value overrides = toml::array{};
  for (const auto& o : ex.overrides) overrides.as_array().push_back(o);
  const toml::value t{
      {"vanedem_version", kVersion},
      {"source_revision", kSourceRevision},
      {"experiment_file", ex.path},
      {"experiment_toml", ex.toml_text},
      {"overrides", overrides},
      {"steps", c.steps},
      {"until_left", c.until_left},
      {"steps_per_row", c.steps_per_row},
      {"steps_per_snapshot", c.steps_per_snapshot},
      {"probe_every", c.probe_every},
      {"check_every", c.check_every},
      {"vane_block_thickness", g.thick},
      {"reach_radius", g.reach_radius},
      {"reach_z_lo", g.reach_z_lo},
      {"reach_z_hi", g.reach_z_hi},
      {"gone_margin", g.gone_margin},
  };
  std::ofstream out(path);
  out << "# vanedem export lammps: what `vanedem import lammps` needs besides the run's outputs\n"
      << toml::format(t, 100, 17);
  if (!out) throw InputError(path.string() + ": cannot write " + path.filename().string());
}

std::string commented(const std::string& text, const std::string& prefix) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out += prefix + line + "\n";
  return out;
}

std::string deck(const Experiment& ex, const Derived& d, const Cadence& c, const DeckGeometry& g) {
  const Params& p = ex.params;
  const double R = p.radius, m = d.mass;
  const double gamma_pair = d.bn_pair / (0.5 * m), gamma_wall = d.bn_wall / m;
  const std::string limit = p.clamp_normal ? " limit_damping" : "";
  const bool pitched = p.pitch_deg != 0.0;
  const double cp = g.cos_pitch, sp = g.sin_pitch;
  std::ostringstream s;
  std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  s << "# vanedem export lammps: " << ex.path << " as a LAMMPS run (GRANULAR package), written by vanedem "
    << kVersion << " (" << kSourceRevision << ") on " << date << ".\n"
    << "# Run it in this directory, then read it back (docs/lammps.md):\n"
    << "#   mpirun -np 2 lmp -in " << files::kDeck << " -log " << files::kLog << " -screen none\n"
    << "#   vanedem import lammps . -o run.h5\n#\n"
    << "# The experiment: the text of " << ex.path << ", then of every file it extends:\n"
    << commented(ex.toml_text, "#| ");
  s << "# The --set overrides:" << (ex.overrides.empty() ? " none" : "") << "\n";
  for (const auto& o : ex.overrides) s << "#   --set " << o << "\n";
  s << "#\n# The contact law (SPEC §3) as vanedem resolves it (params.toml: every parameter):\n"
    << "#   m = 4/3 pi R^3 rho = " << num(m) << " kg (LAMMPS computes it from the data file's diameter and density)\n"
    << "#   Kn = " << num(p.kn) << " N/m, Kt = " << num(d.kt) << " N/m, no tangential dashpot (gamma_t = 0, dampflag 0)\n"
    << "#   bn bead-bead = " << num(d.bn_pair) << " N s/m: the pair style multiplies gamma_n by m* = m/2,\n"
    << "#     gamma_n = bn/(m/2) = " << num(gamma_pair) << " 1/s\n"
    << "#   bn bead-vane = " << num(d.bn_wall) << " N s/m: the wall fixes multiply gamma_n by the bead's mass,\n"
    << "#     gamma_n = bn/m = " << num(gamma_wall) << " 1/s (the disc too)\n"
    << "#   mu' (bead/bead) = " << num(p.mu_bead) << ", mu (bead/vane) = " << num(p.mu_wall)
    << (p.disc_enabled ? ", bead/disc = " + num(p.mu_disc) : "") << "\n"
    << "#   dt = " << num(d.dt) << " s (tc = " << num(d.contact_time) << " s), Omega = " << num(d.omega) << " rad/s\n"
    << "#   normal force " << (p.clamp_normal ? "clamped at 0 (limit_damping)" : "not clamped")
    << (p.friction_when_pulling
            ? "; |T| <= mu |N| where N < 0 too, in both codes (contact.friction_when_pulling = true)\n\n"
            : "; where vanedem sets T = 0 for N <= 0, LAMMPS caps |T| at mu |N| (docs/lammps.md;\n"
              "#   contact.friction_when_pulling = true runs vanedem with LAMMPS' rule)\n\n");

  s << "units           si\n"
    << "atom_style      sphere\n"
    << "boundary        m m m\n"
    << "newton          off\n"
    << "comm_modify     vel yes\n"
    << "read_data       " << files::kData << "\n"
    << "neighbor        " << num(2.0 * R) << " bin\n"
    << "neigh_modify    delay 0\n"
    << "pair_style      gran/hooke/history " << num(p.kn) << " " << num(d.kt) << " " << num(gamma_pair) << " 0.0 "
    << num(p.mu_bead) << " 0" << limit << "\n"
    << "pair_coeff      * *\n"
    << "timestep        " << num(d.dt) << "\n";
  const double gnorm = std::sqrt(p.g[0] * p.g[0] + p.g[1] * p.g[1] + p.g[2] * p.g[2]);
  if (gnorm > 0)
    s << "fix             vd_gravity all gravity " << num(gnorm) << " vector " << num(p.g[0] / gnorm) << " "
      << num(p.g[1] / gnorm) << " " << num(p.g[2] / gnorm) << "\n";
  s << "fix             vd_integrate all " << (p.rotations ? "nve/sphere" : "nve    # rotations blocked: spins stay 0")
    << "\n"
    << "fix             vd_balance all balance 1000 1.1 shift xyz 10 1.05\n\n";

  // The vanes: vane k is the face y' = 0 of a block (a prism when pitched) turned about +z.
  s << "# The vanes (SPEC §1): vane k is the face y' = 0 of a block " << num(g.thick)
    << " m thick behind it, x' in [0, Lp], turned\n# about +z by Omega t + 2 pi k / count; the wall fixes "
       "take the wall's velocity from the turning region.\n";
  s << "variable        vd_theta equal " << num(d.omega) << "*step*dt\n";
  const int count = static_cast<int>(p.vane_count);
  for (int k = 0; k < count; ++k) {
    const std::string id = "vd_vane" + std::to_string(k);
    std::string angle = "v_vd_theta";
    if (k > 0) {
      s << "variable        vd_theta" << k << " equal v_vd_theta+" << num(2.0 * M_PI * k / count) << "\n";
      angle = "v_vd_theta" + std::to_string(k);
    }
    if (!pitched) {
      s << "region          " << id << " block 0.0 " << num(p.length) << " " << num(-g.thick) << " 0.0 "
        << num(p.vane_z_min) << " " << num(p.vane_z_max);
    } else {
      // The pitched face: the points x' radial + z' (0, -sin p, cos p); the prism's faces y = const
      // are tilted by yz so that its front face is that plane (y = -tan(p) z).
      const double zlo = cp * p.vane_z_min, zhi = cp * p.vane_z_max, yhi = -sp * p.vane_z_min;
      s << "region          " << id << " prism 0.0 " << num(p.length) << " " << num(yhi - g.thick) << " "
        << num(yhi) << " " << num(zlo) << " " << num(zhi) << " 0.0 0.0 " << num(-sp * (p.vane_z_max - p.vane_z_min));
    }
    s << " side out rotate " << angle << " 0.0 0.0 0.0 0.0 0.0 1.0 units box\n";
    s << "fix             " << id << " all wall/gran/region hooke/history " << num(p.kn) << " " << num(d.kt) << " "
      << num(gamma_wall) << " 0.0 " << num(p.mu_wall) << " 0" << limit << " region " << id << " contacts\n";
  }
  if (p.disc_enabled) {
    s << "# the disc: the top face z = disc.z of a cylinder turning with the vanes\n"
      << "region          vd_disc cylinder z 0.0 0.0 " << num(p.disc_radius) << " " << num(p.disc_z - g.thick) << " "
      << num(p.disc_z) << " side out rotate v_vd_theta 0.0 0.0 0.0 0.0 0.0 1.0 units box\n"
      << "fix             vd_disc all wall/gran/region hooke/history " << num(p.kn) << " " << num(d.kt) << " "
      << num(gamma_wall) << " 0.0 " << num(p.mu_disc) << " 0" << limit << " region vd_disc\n";
  }

  // Regions of the checks.
  s << "\n# Beads on the vanes' span (SPEC §1: r <= Lp, z in [z_min, z_max] cos(pitch)); out of every\n"
    << "# surface's reach; removed from the run (far beyond the reach: their flight is ballistic, and\n"
    << "# `vanedem import` continues it from flight.dump)\n"
    << "region          vd_zone cylinder z 0.0 0.0 " << num(p.length) << " " << num(g.zone_z_lo) << " "
    << num(g.zone_z_hi) << " side in units box\n"
    << "region          vd_reach cylinder z 0.0 0.0 " << num(g.reach_radius) << " " << num(g.reach_z_lo) << " "
    << num(g.reach_z_hi) << " side in units box\n";
  std::vector<std::string> gone = {"vd_gone_r"};
  s << "region          vd_gone_r cylinder z 0.0 0.0 " << num(g.reach_radius + g.gone_margin)
    << " INF INF side out units box\n";
  // Beads falling (or rising, with gravity upwards) past the reach never come back.
  if (p.g[2] < 0) {
    s << "region          vd_gone_z block INF INF INF INF INF " << num(g.reach_z_lo - g.gone_margin) << " units box\n";
    gone.push_back("vd_gone_z");
  } else if (p.g[2] > 0) {
    s << "region          vd_gone_z block INF INF INF INF " << num(g.reach_z_hi + g.gone_margin) << " INF units box\n";
    gone.push_back("vd_gone_z");
  }
  if (gone.size() > 1) s << "region          vd_gone union 2 vd_gone_r vd_gone_z\n";
  else s << "region          vd_gone cylinder z 0.0 0.0 " << num(g.reach_radius + g.gone_margin)
         << " INF INF side out units box\n";
  // fix evaporate N M: every N steps, up to M of the atoms in the region are deleted. Every check
  // (N = check_every), all of them (M = the beads): a bead is gone within check_every steps of
  // passing 2 cm beyond the reach, so the cloud of flung beads never grows LAMMPS' domain.
  s << "fix             vd_gone all evaporate " << c.check_every << " " << c.beads << " vd_gone 1\n"
    << "group           vd_near dynamic all region vd_reach every " << c.check_every << "\n"
    << "variable        vd_beyond atom 1-rmask(vd_zone)\n"
    << "variable        vd_far atom 1-rmask(vd_reach)\n"
    << "variable        vd_inzone atom rmask(vd_zone)\n";
  std::string on = "f_vd_vane0[1]";
  for (int k = 1; k < count; ++k) on += "+f_vd_vane" + std::to_string(k) + "[1]";
  s << "variable        vd_on atom (" << on << ")>0\n";

  // Series rows.
  s << "\n# Series rows (thermo, every row and at the last step): the beads within reach (the far ones\n"
    << "# are added by `vanedem import`), lab frame\n"
    << "variable        vd_c equal cos(v_vd_theta)\n"
    << "variable        vd_s equal sin(v_vd_theta)\n"
    << "compute         vd_ke vd_near ke\n"
    << "compute         vd_erot vd_near erotate/sphere\n"
    << "compute         vd_on all reduce sum v_vd_on\n"
    << "variable        vd_xsum equal (xcm(vd_near,x)*v_vd_c+xcm(vd_near,y)*v_vd_s)*count(vd_near)\n"
    << "variable        vd_nnear equal count(vd_near)\n"
    << "thermo_style    custom step atoms c_vd_ke c_vd_erot v_vd_xsum v_vd_nnear c_vd_on\n"
    << "thermo_modify   norm no lost ignore format float %.17g\n"
    << "thermo          " << c.steps_per_row << "\n";

  // Dumps.
  const std::string probe_cols = "id x y vx vy omegaz f_vd_vane0[2] f_vd_vane0[3] f_vd_vane0[4] f_vd_vane0[5] "
                                 "f_vd_vane0[6] f_vd_vane0[7]";
  // Only the contacts whose point lies in the probe's height are written (z = z' cos(pitch) on the face).
  const double zlo = std::min(cp * p.probe_z_min, cp * p.probe_z_max), zhi = std::max(cp * p.probe_z_min, cp * p.probe_z_max);
  const double eps = 1e-6 * R;
  const std::string probe_thresh = "thresh f_vd_vane0[1] > 0.5 thresh f_vd_vane0[7] >= " + num(zlo - eps) +
                                   " thresh f_vd_vane0[7] <= " + num(zhi + eps);
  s << "\n# Outputs read by `vanedem import lammps` (SI, lab frame; docs/lammps.md)\n"
    << "# the probe: bead-vane 0 contacts (force on the bead, contact point) every " << c.probe_every << " steps\n"
    << "dump            vd_probe all custom " << c.probe_every << " " << files::kProbe << " " << probe_cols << "\n"
    << "dump_modify     vd_probe " << probe_thresh << " format float %.12g\n"
    << "# beads whose flag 'beyond the vanes' (exits) or 'out of reach' (flight) changed, every "
    << c.check_every << " steps\n"
    << "dump            vd_exit all custom " << c.check_every << " " << files::kExits << " id x y z vx vy vz v_vd_beyond\n"
    << "dump_modify     vd_exit thresh v_vd_beyond |^ LAST format float %.17g\n"
    << "dump            vd_flight all custom " << c.check_every << " " << files::kFlight
    << " id x y z vx vy vz omegax omegay omegaz v_vd_far\n"
    << "dump_modify     vd_flight thresh v_vd_far |^ LAST format float %.17g\n";
  if (c.steps_per_snapshot > 0)
    s << "dump            vd_snap all custom " << c.steps_per_snapshot << " " << files::kSnapshots
      << " id x y z vx vy vz omegax omegay omegaz v_vd_on\n"
      << "dump_modify     vd_snap sort id format float %.17g\n";
  if (c.until_left)
    s << "# until every bead has left the vanes (checked every " << c.check_every << " steps), at most run.max_duration\n"
      << "compute         vd_inzone all reduce sum v_vd_inzone\n"
      << "variable        vd_remaining equal c_vd_inzone\n"
      << "fix             vd_halt all halt " << c.check_every << " v_vd_remaining == 0 error continue\n";
  s << "\nrun             " << c.steps << "\n"
    << "write_dump      all custom " << files::kProbeFinal << " " << probe_cols << " modify " << probe_thresh
    << " format float %.12g\n"
    << "# the last step's thermo row (a run stopped by fix halt prints none); a run's set-up recomputes the\n"
    << "# forces without the vane's velocity, so the dumps are closed first\n";
  for (const char* dump : {"vd_probe", "vd_exit", "vd_flight"}) s << "undump          " << dump << "\n";
  if (c.steps_per_snapshot > 0) s << "undump          vd_snap\n";
  s << "run             0 post no\n";
  return s.str();
}

}  // namespace

void export_lammps(const Experiment& ex, const LammpsExportOptions& options) {
  const Params& p = ex.params;
  refuse_what_lammps_cannot_express(ex);
  const Derived d = derive(p);
  Cadence c{};
  c.until_left = p.duration <= 0.0;
  c.steps = c.until_left ? std::max<long long>(1, std::llround(p.max_duration / d.dt))
                         : std::max<long long>(1, std::llround(p.duration / d.dt));
  c.steps_per_row = steps_per(p.series_interval, d.dt);
  c.steps_per_snapshot = p.snapshot_interval > 0.0 ? steps_per(p.snapshot_interval, d.dt) : 0;
  c.probe_every = options.probe_every == 0 ? c.steps_per_row : options.probe_every;
  if (c.probe_every < 1 || c.probe_every > c.steps_per_row)
    throw InputError("--probe-every " + std::to_string(options.probe_every) + ": must be 1 to " +
                     std::to_string(c.steps_per_row) + " steps (the steps of one series row), or 0 for one sample a row");
  c.check_every = options.check_every;
  if (c.check_every < 1) throw InputError("--check-every " + std::to_string(options.check_every) + ": must be at least 1 step");
  const DeckGeometry g = geometry(p, d, c.check_every);

  const Beads beads = initial_beads(p);  // the same beads `vanedem run` starts from
  c.beads = static_cast<long long>(beads.size());

  const fs::path dir(options.dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw InputError(options.dir + ": cannot create the run directory" + (ec ? " (" + ec.message() + ")" : ""));
  // Outputs of an earlier run in the same directory would be read back as this run's.
  for (const char* f : {files::kLog, files::kProbe, files::kProbeFinal, files::kSnapshots, files::kExits, files::kFlight})
    fs::remove(dir / f, ec);
  write_data_file(dir / files::kData, ex, beads);
  write_params(dir / files::kParams, ex);
  write_export_toml(dir / files::kExport, ex, c, g);
  std::ofstream out(dir / files::kDeck);
  out << deck(ex, d, c, g);
  if (!out) throw InputError((dir / files::kDeck).string() + ": cannot write the deck");
}

}  // namespace vanedem

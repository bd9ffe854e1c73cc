#include "show.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "h5_reader.hpp"
#include "params.hpp"

namespace vanedem {
namespace {

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string vector_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt(v[i]);
  return s + "]";
}

// One "  name  value  unit  note" line, the names aligned.
void line(std::ostream& out, const std::string& name, const std::string& value, const std::string& unit = "",
          const std::string& note = "") {
  char b[64];
  std::snprintf(b, sizeof b, "  %-26s ", name.c_str());
  std::string s = b + value;
  if (!unit.empty() && unit != "-" && unit != "–") s += " " + unit;
  if (!note.empty()) s += "  " + note;
  out << s << "\n";
}

const char* kMissing = "(missing)";

// The value of a parameter as the file holds it, and whether it is the default.
struct ParamValue {
  std::string text;
  bool is_default = true;
  std::string default_text;
};

ParamValue param_value(const H5Reader& h5, const ParamKey& key) {
  static const Params defaults;
  return std::visit(
      [&](auto member) -> ParamValue {
        using T = std::decay_t<decltype(defaults.*member)>;
        const T& d = defaults.*member;
        if constexpr (std::is_same_v<T, std::string>) {
          const auto v = h5.text(key.name);
          if (!v) return {kMissing, true, ""};
          return {"\"" + *v + "\"", *v == d, "\"" + d + "\""};
        } else if constexpr (std::is_same_v<T, bool>) {
          const auto v = h5.number(key.name);
          if (!v) return {kMissing, true, ""};
          const bool b = *v != 0;
          return {b ? "true" : "false", b == d, d ? "true" : "false"};
        } else if constexpr (std::is_same_v<T, long long>) {
          const auto v = h5.number(key.name);
          if (!v) return {kMissing, true, ""};
          const long long i = std::llround(*v);
          return {std::to_string(i), i == d, std::to_string(d)};
        } else if constexpr (std::is_same_v<T, double>) {
          const auto v = h5.number(key.name);
          if (!v) return {kMissing, true, ""};
          return {fmt(*v), *v == d, fmt(d)};
        } else {
          const auto v = h5.numbers(key.name);
          if (!v || v->size() != 3) return {kMissing, true, ""};
          const std::vector<double> dv(d.begin(), d.end());
          return {vector_text(*v), *v == dv, vector_text(dv)};
        }
      },
      key.member);
}

std::string text_or_missing(const H5Reader& h5, const std::string& name) {
  const auto v = h5.text(name);
  return v ? *v : kMissing;
}

std::string number_or_missing(const H5Reader& h5, const std::string& name) {
  const auto v = h5.number(name);
  return v ? fmt(*v) : kMissing;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < s.size()) {
    std::size_t end = s.find('\n', start);
    if (end == std::string::npos) end = s.size();
    if (end > start) lines.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

void show_run(const std::string& h5_path, std::ostream& out, const ShowOptions& options) {
  const H5Reader h5(h5_path);

  out << "run " << h5_path << "\n\nprovenance\n";
  // A run of another code read back (vanedem import lammps): whose run it is.
  const auto engine = h5.text("engine");
  if (engine) line(out, "engine", *engine);
  line(out, "engine_version", text_or_missing(h5, "engine_version"));
  line(out, "source_revision", text_or_missing(h5, "source_revision"));
  line(out, "experiment_file", text_or_missing(h5, "experiment_file"));
  const auto overrides = h5.text("overrides");
  if (!overrides) line(out, "override", kMissing);
  else if (split_lines(*overrides).empty()) line(out, "override", "(none)");
  else
    for (const auto& o : split_lines(*overrides)) line(out, "override", o);

  out << "\nparameters (as run; * differs from the default)\n";
  for (const ParamKey& key : param_keys()) {
    const ParamValue v = param_value(h5, key);
    line(out, key.name, v.text, key.unit, v.is_default ? "" : "* (default " + v.default_text + ")");
  }

  out << "\nresolved\n";
  const std::pair<const char*, const char*> resolved[] = {
      {"contact.kt_resolved", "N/m"}, {"contact.bn_pair", "N·s/m"}, {"contact.bn_wall", "N·s/m"},
      {"run.contact_time", "s"},      {"run.dt_resolved", "s"},     {"particles.mass", "kg"},
      {"omega", "rad/s"},             {"bead_count", ""}};
  for (const auto& [name, unit] : resolved) line(out, name, number_or_missing(h5, name), unit);

  // A running (or stopped) run's unfinished file, OUT.h5.partial: how far it is.
  if (h5.has_object("/progress")) {
    const std::vector<double> p = h5.read("/progress");  // t, end time, wall time so far, beads left
    if (p.size() == 4) {
      out << "\nprogress (an unfinished run: the rows written so far)\n";
      line(out, "time", fmt(p[0]), "s", "of " + fmt(p[1]) + " s (" + fmt(p[1] > 0 ? 100.0 * p[0] / p[1] : 0.0) + " %)");
      line(out, "wall_time_so_far", fmt(p[2]), "s");
      line(out, "time_left_estimate", p[0] > 0 ? fmt(p[2] * (p[1] - p[0]) / p[0]) : kMissing, "s",
           "(at the pace so far; a run ending when the beads have left may end sooner)");
      const auto beads = h5.number("bead_count");
      line(out, "beads_left", fmt(p[3]), "", beads ? "of " + fmt(*beads) : "");
      if (h5.has_object("/series/time")) line(out, "series_rows", std::to_string(h5.shape("/series/time").at(0)));
    }
  }

  out << "\nsummary\n";
  const auto steps = h5.number("steps"), beads = h5.number("bead_count"), wall = h5.number("wall_time");
  line(out, "end_reason", text_or_missing(h5, "end_reason"));
  line(out, "steps", steps ? std::to_string(std::llround(*steps)) : kMissing);
  line(out, "end_time", number_or_missing(h5, "end_time"), "s");
  line(out, "wall_time", number_or_missing(h5, "wall_time"), "s");
  if (h5.number("cpu_time")) line(out, "cpu_time", number_or_missing(h5, "cpu_time"), "s");
  if (h5.number("threads")) line(out, "threads", number_or_missing(h5, "threads"));
  if (h5.number("lammps.mpi_ranks")) line(out, "mpi_ranks", number_or_missing(h5, "lammps.mpi_ranks"));
  line(out, "neighbour_builds", number_or_missing(h5, "neighbour_builds"));
  line(out, "max_overlap", number_or_missing(h5, "max_overlap"), "m");
  line(out, "bead_steps_per_second",
       steps && beads && wall && *wall > 0 ? fmt(*steps * *beads / *wall) : kMissing);
  line(out, "mu_eff_mean", number_or_missing(h5, "mu_eff_mean"), "", "(Σ|T| / ΣN in the probe, pressing contacts)");
  if (h5.number("mu_eff_all_mean"))
    line(out, "mu_eff_all_mean", number_or_missing(h5, "mu_eff_all_mean"), "", "(the same over all its contacts)");
  if (h5.number("net_friction_mean"))
    line(out, "net_friction_mean", number_or_missing(h5, "net_friction_mean"), "",
         "(|ΣT| / ΣN in the probe, the vector sum)");
  line(out, "sliding_ratio_mean", number_or_missing(h5, "sliding_ratio_mean"), "", "(mean Rs in the probe)");
  if (h5.has_object("/snapshots/time"))
    line(out, "snapshots", std::to_string(h5.shape("/snapshots/time").at(0)));
  else
    line(out, "snapshots", "0");

  // W_disc: from the layout with the disc on (older files have none).
  std::vector<std::string> energies = {"E_trans", "E_rot", "E_elastic", "E_friction", "E_damping", "W_vane"};
  if (h5.has_object("/series/W_disc")) energies.push_back("W_disc");
  energies.push_back("W_gravity");
  const bool have_time = h5.has_object("/series/time");
  std::vector<std::string> present, absent;
  for (const auto& e : energies) (h5.has_object("/series/" + e) ? present : absent).push_back(e);
  const std::vector<double> time = have_time ? h5.read("/series/time") : std::vector<double>{};
  if (time.empty() || (present.empty() && !engine)) {
    out << "\nenergies: (missing /series)\n";
  } else {
    out << "\nenergies at the last row, t = " << fmt(time.back())
        << " s (J, lab frame; E_friction, E_damping and the works cumulated since t = 0)\n";
    double supplied = 0, taken = 0, w_vane = 0;
    for (const auto& e : present) {
      const std::vector<double> v = h5.read("/series/" + e);
      line(out, e, fmt(v.back()), "J");
      // W_vane + W_disc + W_gravity = ΔE_trans + ΔE_rot + E_elastic + E_friction + E_damping
      // (docs/output-format.md).
      if (e[0] == 'W') supplied += v.back();
      else if (e == "E_trans" || e == "E_rot") taken += v.back() - v.front();
      else taken += v.back();
      if (e == "W_vane") w_vane = v.back();
    }
    for (const auto& e : absent)
      line(out, e, kMissing, "", engine ? "(" + *engine + " cannot give it)" : "");
    if (absent.empty()) {
      const double residual = supplied - taken;
      line(out, "ledger_residual", fmt(residual), "J",
           std::string("(W_vane") + (energies.size() == 8 ? " + W_disc" : "") +
               " + W_gravity − ΔE_trans − ΔE_rot − E_elastic − E_friction − E_damping)");
      line(out, "ledger_residual/W_vane", w_vane != 0 ? fmt(residual / w_vane) : "nan");
    } else {
      line(out, "ledger_residual", kMissing, "", "(needs every energy above)");
    }
  }

  if (options.toml) {
    out << "\nexperiment_toml\n";
    out << text_or_missing(h5, "experiment_toml");
    out << "\n";
  }
}

}  // namespace vanedem

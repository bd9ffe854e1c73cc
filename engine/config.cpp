#include "config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "errors.hpp"

namespace vanedem {
namespace fs = std::filesystem;
namespace {

const char* const kSections[] = {"particles", "contact", "vane", "disc", "gravity", "run", "probe", "output"};

std::string type_name(const toml::value& v) {
  std::ostringstream s;
  s << v.type();
  return s.str();
}

std::string show(const toml::value& v) {
  std::ostringstream s;
  s << v;
  std::string out = s.str();
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

double as_real(const toml::value& v, const std::string& where) {
  if (v.is_floating()) return v.as_floating();
  if (v.is_integer()) return static_cast<double>(v.as_integer());
  throw InputError(where + ": expected a number, found a " + type_name(v) + " (" + show(v) + ")");
}

// Assigns a TOML value to one parameter, checking its type (and that reals are finite).
// `base_dir` resolves relative file paths.
void assign(Params& p, const ParamKey& key, const toml::value& v, const std::string& where,
            const fs::path& base_dir) {
  std::visit(
      [&](auto member) {
        using T = std::decay_t<decltype(p.*member)>;
        if constexpr (std::is_same_v<T, double>) {
          const double x = as_real(v, where);
          if (!std::isfinite(x)) throw InputError(where + ": " + show(v) + " is not a finite number");
          p.*member = x;
        } else if constexpr (std::is_same_v<T, long long>) {
          if (!v.is_integer())
            throw InputError(where + ": expected an integer, found a " + type_name(v) + " (" + show(v) + ")");
          p.*member = v.as_integer();
        } else if constexpr (std::is_same_v<T, bool>) {
          if (!v.is_boolean())
            throw InputError(where + ": expected true or false, found a " + type_name(v) + " (" + show(v) + ")");
          p.*member = v.as_boolean();
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (!v.is_string())
            throw InputError(where + ": expected a string, found a " + type_name(v) + " (" + show(v) + ")");
          std::string s = v.as_string().str;
          if (key.name == std::string("particles.file") && !s.empty() && fs::path(s).is_relative())
            s = (base_dir / s).lexically_normal().string();
          p.*member = s;
        } else {  // std::array<double, 3>
          if (!v.is_array() || v.as_array().size() != 3)
            throw InputError(where + ": expected a list of 3 numbers, found " + show(v));
          std::array<double, 3> a{};
          for (int k = 0; k < 3; ++k) {
            a[k] = as_real(v.as_array()[k], where);
            if (!std::isfinite(a[k])) throw InputError(where + ": " + show(v) + " holds a number that is not finite");
          }
          p.*member = a;
        }
      },
      key.member);
}

// The 1-based line of the first byte that is not valid UTF-8 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF), or 0 if the text is valid. TOML files must be UTF-8, and
// toml11 3.7.1 (Debian 12) reads out of bounds when it reports an invalid sequence inside a
// literal string (toml11 issue 199, fixed in 3.8), so the text is checked before toml11 sees it.
std::size_t invalid_utf8_line(const std::string& text) {
  std::size_t line = 1;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = s[i];
    if (c == '\n') ++line;
    if (c < 0x80) { ++i; continue; }
    std::size_t len;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) { len = 3; if (c == 0xE0) lo = 0xA0; if (c == 0xED) hi = 0x9F; }
    else if (c >= 0xF0 && c <= 0xF4) { len = 4; if (c == 0xF0) lo = 0x90; if (c == 0xF4) hi = 0x8F; }
    else return line;
    if (i + len > n || s[i + 1] < lo || s[i + 1] > hi) return line;
    for (std::size_t k = 2; k < len; ++k)
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return line;
    i += len;
  }
  return 0;
}

toml::value parse_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the experiment file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (const std::size_t line = invalid_utf8_line(text))
    throw InputError(path + ":" + std::to_string(line) + ": not valid UTF-8 (TOML files must be UTF-8)");
  try {
    std::istringstream source(text);
    return toml::parse(source, path);
  } catch (const toml::syntax_error& e) {
    std::string what = e.what();
    what = what.substr(0, what.find('\n'));
    const std::string prefix = "[error] ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    const auto colon = what.find(": ");
    if (what.rfind("toml::", 0) == 0 && colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(path + ":" + std::to_string(e.location().line()) + ": TOML syntax error: " + what);
  } catch (const std::exception& e) {
    throw InputError(path + ": " + e.what());
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void check_sweep(const toml::value& sweep, const std::string& path) {
  if (!sweep.is_table()) throw InputError(path + ": sweep: expected a table of lists");
  for (const auto& [name, values] : sweep.as_table()) {
    const std::string where = path + ": sweep." + name;
    const ParamKey* key = find_param_key(name);
    if (!key) throw InputError(where + ": unknown parameter '" + name + "'");
    if (!values.is_array() || values.as_array().empty())
      throw InputError(where + ": expected a non-empty list of values");
    Params scratch;
    for (const auto& v : values.as_array()) assign(scratch, *key, v, where, fs::path("."));
  }
}

// Applies one experiment file (after the files it extends) to p.
void apply_file(const std::string& path, Experiment& ex, std::set<std::string>& chain, int depth) {
  const std::string canonical = fs::weakly_canonical(path).string();
  if (chain.count(canonical)) throw InputError(path + ": extends: the files extend each other in a cycle");
  chain.insert(canonical);
  const toml::value root = parse_file(path);
  if (!root.is_table()) throw InputError(path + ": not a TOML table");
  const fs::path dir = fs::path(path).parent_path();
  const auto& table = root.as_table();
  ex.toml_text += (depth == 0 ? "" : "\n# ---- extended file: " + path + " ----\n") + read_text(path);
  if (auto it = table.find("extends"); it != table.end()) {
    if (!it->second.is_string()) throw InputError(path + ": extends: expected a file name (string)");
    const std::string base = (dir / it->second.as_string().str).lexically_normal().string();
    apply_file(base, ex, chain, depth + 1);
  }
  for (const auto& [section, content] : table) {
    if (section == "extends") continue;
    if (section == "sweep") {
      check_sweep(content, path);
      continue;
    }
    bool known_section = false;
    for (const char* s : kSections) known_section |= section == s;
    if (!known_section)
      throw InputError(path + ": unknown key '" + section +
                       "' (sections are particles, contact, vane, disc, gravity, run, probe, output, sweep)");
    if (!content.is_table()) throw InputError(path + ": " + section + ": expected a table [" + section + "]");
    for (const auto& [name, value] : content.as_table()) {
      const std::string dotted = section + "." + name;
      const ParamKey* key = find_param_key(dotted);
      if (!key) throw InputError(path + ": unknown key '" + dotted + "'");
      assign(ex.params, *key, value, path + ": " + dotted, dir);
      ex.origin[dotted] = path;
    }
  }
  chain.erase(canonical);
}

void apply_override(const std::string& option, Experiment& ex) {
  const std::string where = "--set " + option;
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(where + ": expected section.key=value");
  const std::string name = option.substr(0, eq), text = option.substr(eq + 1);
  const ParamKey* key = find_param_key(name);
  if (!key) throw InputError(where + ": unknown key '" + name + "'");
  if (invalid_utf8_line(text)) throw InputError(where + ": not valid UTF-8");
  toml::value value;
  try {
    std::istringstream in("value = " + text);
    value = toml::parse(in, "--set").as_table().at("value");
  } catch (const std::exception&) {
    if (!std::holds_alternative<std::string Params::*>(key->member))
      throw InputError(where + ": '" + text + "' is not a value (write it as in TOML: 0.3, true, [0,0,-9.81], \"beads.csv\")");
    value = toml::value(text);  // a bare string, e.g. a file name
  }
  assign(ex.params, *key, value, where, fs::current_path());
  ex.origin[name] = "--set";
}

std::string where_of(const std::map<std::string, std::string>& origin, const std::string& key) {
  auto it = origin.find(key);
  return (it == origin.end() ? std::string("default") : it->second) + ": " + key;
}

}  // namespace

Experiment load_experiment(const std::string& path, const std::vector<std::string>& overrides) {
  Experiment ex;
  ex.path = path;
  ex.overrides = overrides;
  std::set<std::string> chain;
  apply_file(path, ex, chain, 0);
  for (const auto& o : overrides) apply_override(o, ex);
  validate(ex.params, ex.origin);
  return ex;
}

// The dotted name of an experiment key, from its member: the name is written once, in
// param_keys() (params.cpp).
template <class T, class Section>
std::string key_of(T Section::*member) {
  T Params::*target = member;  // (a member of one of Params' sections is one of Params)
  for (const ParamKey& key : param_keys())
    if (const auto* m = std::get_if<T Params::*>(&key.member); m && *m == target) return key.name;
  throw std::logic_error("an experiment key missing from param_keys()");
}

void validate(const Params& p, const std::map<std::string, std::string>& origin) {
  auto require = [&](bool ok, const std::string& key, const std::string& value, const std::string& rule) {
    if (!ok) throw InputError(where_of(origin, key) + " = " + value + ": " + rule);
  };
  auto num = [](double x) {
    std::ostringstream s;
    s.precision(10);
    s << x;
    return s.str();
  };
  require(p.count >= 1, key_of(&Params::count), std::to_string(p.count), "must be at least 1");
  require(p.radius > 0, key_of(&Params::radius), num(p.radius), "must be > 0");
  require(p.density > 0, key_of(&Params::density), num(p.density), "must be > 0");
  require(p.seed >= 0, key_of(&Params::seed), std::to_string(p.seed), "must be >= 0");
  if (p.file.empty())
    for (int a = 0; a < 3; ++a)
      require(p.box_max[a] - p.box_min[a] >= 2.0 * p.radius, key_of(&Params::box_max),
              "[" + num(p.box_max[0]) + ", " + num(p.box_max[1]) + ", " + num(p.box_max[2]) + "]",
              "the box must be at least one bead diameter (2R) wide along x, y and z beyond box_min");
  require(p.kn > 0, key_of(&Params::kn), num(p.kn), "must be > 0");
  require(p.kt >= 0, key_of(&Params::kt), num(p.kt), "must be >= 0 (0 means the Poisson-ratio formula)");
  require(p.poisson >= 0 && p.poisson <= 0.5, key_of(&Params::poisson), num(p.poisson), "must be in [0, 0.5]");
  require(p.restitution > 0 && p.restitution <= 1, key_of(&Params::restitution), num(p.restitution), "must be in (0, 1]");
  require(p.mu_wall >= 0, key_of(&Params::mu_wall), num(p.mu_wall), "friction must be >= 0");
  require(p.mu_bead >= 0, key_of(&Params::mu_bead), num(p.mu_bead), "friction must be >= 0");
  require(p.length > 0, key_of(&Params::length), num(p.length), "must be > 0");
  require(p.vane_z_min < p.vane_z_max, key_of(&Params::vane_z_min), num(p.vane_z_min), "must be below vane.z_max = " + num(p.vane_z_max));
  require(p.vane_count >= 1 && p.vane_count <= 64, key_of(&Params::vane_count), std::to_string(p.vane_count), "must be in [1, 64]");
  require(std::fabs(p.pitch_deg) < 80, key_of(&Params::pitch_deg), num(p.pitch_deg), "must be within (-80, 80) degrees");
  require(p.disc_radius > 0, key_of(&Params::disc_radius), num(p.disc_radius), "must be > 0");
  require(p.mu_disc >= 0, key_of(&Params::mu_disc), num(p.mu_disc), "friction must be >= 0");
  require(p.duration >= 0, key_of(&Params::duration), num(p.duration), "must be >= 0 (0: until the beads have left the vane)");
  require(p.max_duration > 0, key_of(&Params::max_duration), num(p.max_duration), "must be > 0");
  require(p.dt >= 0, key_of(&Params::dt), num(p.dt), "must be >= 0 (0: dt_fraction times the contact time)");
  require(p.dt_fraction > 0 && p.dt_fraction <= 0.1, key_of(&Params::dt_fraction), num(p.dt_fraction),
          "must be in (0, 0.1]: a time step above a tenth of the contact time is unstable or inaccurate");
  const Derived d = derive(p);
  require(d.dt <= 0.1 * d.contact_time * (1 + 1e-12), key_of(&Params::dt), num(p.dt),
          "is above a tenth of the bead-bead contact time tc = " + num(d.contact_time) +
              " s; the largest safe value is tc/10 = " + num(0.1 * d.contact_time) + " s");
  require(p.probe_half_width > 0, key_of(&Params::probe_half_width), num(p.probe_half_width), "must be > 0");
  require(p.probe_z_min < p.probe_z_max, key_of(&Params::probe_z_min), num(p.probe_z_min), "must be below probe.z_max = " + num(p.probe_z_max));
  require(p.series_interval > 0, key_of(&Params::series_interval), num(p.series_interval), "must be > 0");
  require(p.snapshot_interval >= 0, key_of(&Params::snapshot_interval), num(p.snapshot_interval), "must be >= 0 (0: no snapshots)");
  require(p.flush_interval > 0, key_of(&Params::flush_interval), num(p.flush_interval), "must be > 0 (seconds of wall time)");
  require(p.checkpoint_interval > 0, key_of(&Params::checkpoint_interval), num(p.checkpoint_interval),
          "must be > 0 (seconds of wall time)");
  require(p.radial_bins >= 1 && p.radial_bins <= 10000, key_of(&Params::radial_bins), std::to_string(p.radial_bins), "must be in [1, 10000]");
}

}  // namespace vanedem

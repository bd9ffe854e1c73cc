#include "params.hpp"

#include <cmath>

namespace vanedem {

const std::vector<ParamKey>& param_keys() {
  static const std::vector<ParamKey> keys = {
      {"particles.count", &Params::count, "-", "number of beads placed at random in the box (ignored with file)"},
      {"particles.radius", &Params::radius, "m", "bead radius R"},
      {"particles.density", &Params::density, "kg/m^3", "bead density"},
      {"particles.seed", &Params::seed, "-", "seed of the random placement"},
      {"particles.box_min", &Params::box_min, "m", "lower corner of the placement box, vane frame"},
      {"particles.box_max", &Params::box_max, "m", "upper corner of the placement box, vane frame"},
      {"particles.file", &Params::file, "-", "CSV file of beads (x,y,z[,vx,vy,vz,wx,wy,wz]) instead of the box"},
      {"contact.kn", &Params::kn, "N/m", "normal stiffness Kn"},
      {"contact.kt", &Params::kt, "N/m", "tangential stiffness Kt; 0: 2(1-nu)/(2-nu) Kn"},
      {"contact.poisson", &Params::poisson, "-", "Poisson ratio nu for the default Kt"},
      {"contact.restitution", &Params::restitution, "-", "normal restitution coefficient e"},
      {"contact.mu_wall", &Params::mu_wall, "-", "bead/vane friction mu"},
      {"contact.mu_bead", &Params::mu_bead, "-", "bead/bead friction mu'"},
      {"contact.clamp_normal", &Params::clamp_normal, "-", "clamp the normal force at 0"},
      {"contact.friction_when_pulling", &Params::friction_when_pulling, "-",
       "true: a contact whose dashpot pulls (N < 0) keeps friction up to mu |N|, as LAMMPS and LIGGGHTS do (false: T = 0, SPEC)"},
      {"vane.rpm", &Params::rpm, "rev/min", "rotation rate about +z (counter-clockwise when > 0)"},
      {"vane.length", &Params::length, "m", "vane length Lp: the vane spans x in [0, Lp]"},
      {"vane.z_min", &Params::vane_z_min, "m", "lower edge of the vane"},
      {"vane.z_max", &Params::vane_z_max, "m", "upper edge of the vane"},
      {"vane.count", &Params::vane_count, "-", "number of vanes, evenly spaced about the axis (vane 0 defines the vane frame)"},
      {"vane.pitch_deg", &Params::pitch_deg, "degree", "pitch: each vane's plane turned about its radial axis (0: vertical)"},
      {"disc.enabled", &Params::disc_enabled, "-", "a horizontal disc turning with the vanes (not in the paper)"},
      {"disc.z", &Params::disc_z, "m", "height of the disc's surface"},
      {"disc.radius", &Params::disc_radius, "m", "radius of the disc"},
      {"disc.mu", &Params::mu_disc, "-", "bead/disc friction"},
      {"gravity.g", &Params::g, "m/s^2", "gravity vector, lab frame"},
      {"run.duration", &Params::duration, "s", "simulated time; 0: until every bead has left the vane"},
      {"run.max_duration", &Params::max_duration, "s", "upper bound on the simulated time when duration is 0"},
      {"run.dt", &Params::dt, "s", "time step; 0: dt_fraction times the contact time"},
      {"run.dt_fraction", &Params::dt_fraction, "-", "time step as a fraction of the bead-bead contact time"},
      {"run.rotations", &Params::rotations, "-", "false holds every bead's spin at zero (blocked rotations)"},
      {"probe.x_center", &Params::probe_x_center, "m", "centre of the probe along the vane"},
      {"probe.half_width", &Params::probe_half_width, "m", "half of the probe's radial extent"},
      {"probe.z_min", &Params::probe_z_min, "m", "lower edge of the probe"},
      {"probe.z_max", &Params::probe_z_max, "m", "upper edge of the probe"},
      {"output.series_interval", &Params::series_interval, "s", "interval of the time series"},
      {"output.snapshot_interval", &Params::snapshot_interval, "s", "interval of the bead snapshots; 0: none"},
      {"output.radial_bins", &Params::radial_bins, "-", "radial bins over [0, Lp] for bead-bead contact counts"},
      {"output.flush_interval", &Params::flush_interval, "s", "wall time between writes of the rows so far to the file (readable while running)"},
      {"output.checkpoint_interval", &Params::checkpoint_interval, "s", "wall time between checkpoints, from which --resume continues"},
  };
  return keys;
}

const ParamKey* find_param_key(const std::string& name) {
  for (const auto& k : param_keys())
    if (name == k.name) return &k;
  return nullptr;
}

double normal_damping(double m_eff, double kn, double restitution) {
  const double ln_e = std::log(restitution);
  return 2.0 * std::sqrt(m_eff * kn) * std::fabs(ln_e) / std::sqrt(M_PI * M_PI + ln_e * ln_e);
}

double contact_duration(double m_eff, double kn, double bn) {
  const double gamma = bn / (2.0 * m_eff);
  return M_PI / std::sqrt(kn / m_eff - gamma * gamma);
}

double tangential_stiffness(double kn, double poisson) {
  return 2.0 * (1.0 - poisson) / (2.0 - poisson) * kn;
}

Derived derive(const PhysicsParams& p) {
  Derived d{};
  d.mass = 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius * p.density;
  d.inertia = 0.4 * d.mass * p.radius * p.radius;
  d.kt = p.kt > 0.0 ? p.kt : tangential_stiffness(p.kn, p.poisson);
  d.bn_pair = normal_damping(0.5 * d.mass, p.kn, p.restitution);
  d.bn_wall = normal_damping(d.mass, p.kn, p.restitution);
  d.contact_time = contact_duration(0.5 * d.mass, p.kn, d.bn_pair);
  d.dt = p.dt > 0.0 ? p.dt : p.dt_fraction * d.contact_time;
  d.omega = p.rpm * 2.0 * M_PI / 60.0;
  d.pair_law = {p.kn, d.kt, d.bn_pair, p.mu_bead, p.clamp_normal, p.friction_when_pulling};
  d.wall_law = {p.kn, d.kt, d.bn_wall, p.mu_wall, p.clamp_normal, p.friction_when_pulling};
  d.disc_law = {p.kn, d.kt, d.bn_wall, p.mu_disc, p.clamp_normal, p.friction_when_pulling};
  return d;
}

}  // namespace vanedem

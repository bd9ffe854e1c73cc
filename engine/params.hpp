#pragma once
// The parameters of one run: the experiment file's keys (docs/experiments.md), all SI except
// vane.rpm, and the quantities derived from them (SPEC §3).
#include <array>
#include <string>
#include <variant>
#include <vector>

#include "contact_law.hpp"

namespace vanedem {

// What the simulation is given: the beads, the contacts, the walls, gravity and the time step
// (the sections [particles] to [run]).
struct PhysicsParams {
  // [particles]
  long long count = 1500;
  double radius = 0.003;                              // m
  double density = 1768.0;                            // kg/m^3
  long long seed = 1;
  std::array<double, 3> box_min{0.0, 0.0, 0.0};       // m, vane frame
  std::array<double, 3> box_max{0.099, 0.069, 0.078}; // m: 33 R, 23 R, 26 R
  std::string file;                                   // CSV of beads, "" for the random box
  // [contact]
  double kn = 75e3;            // N/m
  double kt = 0.0;             // N/m; 0: 2(1-nu)/(2-nu) kn
  double poisson = 0.3;
  double restitution = 0.2;
  double mu_wall = 0.2;        // bead/vane friction (mu in the paper's captions)
  double mu_bead = 0.2;        // bead/bead friction (mu')
  bool clamp_normal = false;
  bool friction_when_pulling = false;  // true: |T| <= mu |N| also where N < 0 (LAMMPS, LIGGGHTS)
  // [vane]
  double rpm = 500.0;          // rev/min
  double length = 0.99;        // m, 330 R
  double vane_z_min = -0.24;   // m, -80 R
  double vane_z_max = 0.15;    // m, 50 R
  long long vane_count = 1;    // vanes evenly spaced about the axis
  double pitch_deg = 0.0;      // degrees: each vane's plane turned about its radial axis
  // [disc]
  bool disc_enabled = false;
  double disc_z = 0.0;         // m, height of the disc's surface
  double disc_radius = 0.99;   // m
  double mu_disc = 0.2;        // bead/disc friction
  // [gravity]
  std::array<double, 3> g{0.0, 0.0, -9.81};  // m/s^2, lab frame
  // [run]
  double duration = 0.0;       // s; 0: until every bead has left the vane
  double max_duration = 1.0;   // s
  double dt = 0.0;             // s; 0: dt_fraction * contact time
  double dt_fraction = 0.02;
  bool rotations = true;
};

// What the measurements are given (the sections [probe] and [output]): the simulation does not
// see them.
struct MeasurementParams {
  // [probe]
  double probe_x_center = 0.15;    // m, 50 R
  double probe_half_width = 0.03;  // m, 10 R
  double probe_z_min = 0.009;      // m, 3 R
  double probe_z_max = 0.069;      // m, 23 R
  // [output]
  double series_interval = 1e-4;   // s
  double snapshot_interval = 0.002;  // s; 0: no snapshots
  long long radial_bins = 5;
  // wall-clock intervals of the output written as it goes (run.cpp): the rows and snapshots
  // reach the file at least this often, and the complete state is saved (a checkpoint)
  double flush_interval = 5.0;        // s, wall time
  double checkpoint_interval = 300.0;  // s, wall time
};

// The experiment: every key of docs/experiments.md.
struct Params : PhysicsParams, MeasurementParams {};

// One experiment key: its dotted name, where it lives in Params, its unit and meaning.
using ParamMember = std::variant<double Params::*, long long Params::*, bool Params::*,
                                 std::string Params::*, std::array<double, 3> Params::*>;
struct ParamKey {
  const char* name;  // "section.key"
  ParamMember member;
  const char* unit;
  const char* help;
};
const std::vector<ParamKey>& param_keys();
const ParamKey* find_param_key(const std::string& name);

// Quantities derived from the parameters (SPEC §3), all here (derive, params.cpp): nothing else
// derives a physical quantity from Params.
struct Derived {
  double mass;           // kg
  double inertia;        // kg m^2, 2/5 m R^2
  double kt;             // N/m
  double bn_pair;        // N s/m, bead-bead damping (m* = m/2)
  double bn_wall;        // N s/m, bead-vane damping (m* = m)
  double contact_time;   // s, bead-bead contact duration of the damped spring
  double dt;             // s
  double omega;          // rad/s
  // The contact law's parameters (contact_law.hpp) of each kind of contact: Kn, Kt, bn and the
  // friction of the pair (mu' bead-bead, mu bead-vane, the disc's bead-disc)
  ContactParams pair_law, wall_law, disc_law;
};
// Kt from Kn and Poisson's ratio nu when not given: 2(1 - nu)/(2 - nu) Kn (SPEC §3).
double tangential_stiffness(double kn, double poisson);
// Normal damping giving restitution e for effective mass m_eff: 2 sqrt(m_eff kn) |ln e| / sqrt(pi^2 + ln^2 e).
double normal_damping(double m_eff, double kn, double restitution);
// Duration of a collision of the linear spring-dashpot: pi / (sqrt(kn/m_eff - (bn/2m_eff)^2)).
double contact_duration(double m_eff, double kn, double bn);
Derived derive(const PhysicsParams& p);

}  // namespace vanedem

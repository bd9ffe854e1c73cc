#include "simulation.hpp"

#include <cmath>
#include <sstream>

#include "errors.hpp"
#include "integrator.hpp"

namespace vanedem {
namespace {
constexpr double kSkinFraction = 0.8;  // Verlet skin, in bead radii (fastest of 0.3-1.0 R on the paper run)
// Overlap, in bead radii, that stops a run as blown up. Not 5 %: the paper's own run reaches
// 7.7 % when the vane first meets the beads at rest (a single bead hit at the box's far edge,
// 4.9 m/s, already compresses 0.57 v sqrt(m/Kn) = 4.8 % of R). An unstable step grows the
// overlap without bound, so 25 % separates the two.
constexpr double kBlowUpOverlap = 0.25;
}  // namespace

Simulation::Simulation(const Params& params, Beads beads)
    : p_(params),
      d_(derive(params)),
      vane_{d_.omega, params.length, params.vane_z_min, params.vane_z_max,
            static_cast<int>(params.vane_count), params.pitch_deg * M_PI / 180.0,
            std::cos(params.pitch_deg * M_PI / 180.0)},
      disc_{params.disc_enabled, params.disc_z, params.disc_radius},
      beads_(std::move(beads)),
      neighbours_(params.radius, kSkinFraction * params.radius, d_.omega),
      blow_up_overlap_(kBlowUpOverlap * params.radius) {
  const std::size_t n = beads_.size();
  force_.assign(n, Vec3::Zero());
  torque_.assign(n, Vec3::Zero());
  wall_.assign(n * static_cast<std::size_t>(vane_.count), WallContact{});
  disc_contact_.assign(n, WallContact{});
  left_.assign(n, 0);
  if (!p_.rotations)
    for (auto& w : beads_.spin) w.setZero();
  predicted_velocity_ = beads_.velocity;
  predicted_spin_ = beads_.spin;
  pair_law_ = {p_.kn, d_.kt, d_.bn_pair, p_.mu_bead, p_.clamp_normal};
  wall_law_ = {p_.kn, d_.kt, d_.bn_wall, p_.mu_wall, p_.clamp_normal};
  disc_law_ = {p_.kn, d_.kt, d_.bn_wall, p_.mu_disc, p_.clamp_normal};
  tally_.pp_contacts.assign(p_.radial_bins, 0);
  tally_.pp_sliding.assign(p_.radial_bins, 0);
  try {
    compute_forces();
  } catch (const BlowUp& e) {  // not a blow-up: the initial state is impossible
    std::string what = e.what();
    const std::string prefix = "the run blew up at step 0 (t = 0 s): ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    throw InputError("the initial state is impossible: " + what);
  }
}

void Simulation::step() {
  const double h = 0.5 * d_.dt;
  // The velocity-dependent forces (dashpot, tangential increment) see the velocities predicted
  // at the new time with the old forces, v + h F/m: the half-step velocity would lag by dt/2
  // and make the restitution err by O(dt) (1-2 % at dt = tc/50), the prediction by O(dt^2).
  kick_drift_predict(beads_, predicted_velocity_, predicted_spin_, force_, torque_, h, d_.dt, d_.mass,
                     d_.inertia, p_.rotations);
  ++steps_;
  time_ = static_cast<double>(steps_) * d_.dt;
  compute_forces();
  const long bad = kick_and_check(beads_, force_, torque_, h, d_.mass, d_.inertia, p_.rotations);
  if (bad >= 0) blow_up(static_cast<int>(bad), "has a velocity or spin that is not finite");
}

void Simulation::compute_forces() {
  tally_.vane_work = tally_.disc_work = tally_.friction_loss = tally_.damping_loss = tally_.elastic_energy = 0.0;
  std::fill(tally_.pp_contacts.begin(), tally_.pp_contacts.end(), 0);
  std::fill(tally_.pp_sliding.begin(), tally_.pp_sliding.end(), 0);
  const Vec3 weight = d_.mass * Vec3(p_.g[0], p_.g[1], p_.g[2]);
  for (std::size_t k = 0; k < beads_.size(); ++k) {
    force_[k] = weight;
    torque_[k].setZero();
  }
  pair_forces();
  vane_forces();
  if (disc_.enabled) disc_forces();
}

void Simulation::pair_forces() {
  neighbours_.update(beads_.position, time_);
  const double R = p_.radius, contact2 = 4.0 * R * R;
  const TurningFrame frame = vane_.frame(time_);
  const double bins_per_metre = static_cast<double>(p_.radial_bins) / p_.length;
  const auto& x = beads_.position;
  const auto& v = predicted_velocity_;
  const auto& w = predicted_spin_;
  for (BeadPair& pair : neighbours_.pairs()) {
    const int i = pair.i, j = pair.j;
    const Vec3 d = x[i] - x[j];
    const double r2 = d.squaredNorm();
    if (r2 >= contact2) {
      if (pair.touching) {  // the contact opened: its spring's energy is released
        tally_.friction_loss += 0.5 * d_.kt * pair.spring.squaredNorm();
        pair.spring.setZero();
        pair.touching = false;
      }
      continue;
    }
    const double r = std::sqrt(r2);
    const Vec3 n = d / r;
    const double overlap = 2.0 * R - r;
    if (overlap > max_overlap_) {
      max_overlap_ = overlap;
      if (overlap > blow_up_overlap_) blow_up(i, "overlaps bead " + std::to_string(j));
    }
    const Vec3 u = v[i] - v[j] - R * (w[i] + w[j]).cross(n);
    const Vec3 spring = pair.touching ? carry_spring_to_plane(pair.spring, n) : Vec3::Zero();
    const ContactForce c = contact_force(pair_law_, {overlap, n, u, spring}, d_.dt);
    pair.spring = c.spring;
    pair.touching = true;
    force_[i] += c.force;
    force_[j] -= c.force;
    const Vec3 tau = -R * n.cross(c.force);
    torque_[i] += tau;
    torque_[j] += tau;
    tally_.friction_loss += c.friction_loss;
    tally_.damping_loss += c.damping_loss;
    tally_.elastic_energy += c.elastic_energy;
    const double xc = 0.5 * (x[i] + x[j]).dot(frame.radial);  // contact point, vane-frame x
    if (xc >= 0.0 && xc < p_.length) {
      const auto bin = std::min<long long>(static_cast<long long>(xc * bins_per_metre), p_.radial_bins - 1);
      ++tally_.pp_contacts[bin];
      if (c.sliding) ++tally_.pp_sliding[bin];
    }
  }
}

// A bead against a plane turning with the vanes (a vane or the disc): the plane's normal n at the
// contact, the bead's distance d from it, the contact's record (spring in the plane's turning
// frame, so that it turns with the plane: the paper's rotation matrix).
void Simulation::wall_contact(std::size_t k, const TurningFrame& frame, const Vec3& n, double distance,
                              const ContactParams& law, WallContact& wc, double& work, const char* what) {
  const double R = p_.radius;
  const double overlap = R - distance;
  if (overlap > max_overlap_) {
    max_overlap_ = overlap;
    if (overlap > blow_up_overlap_) blow_up(static_cast<int>(k), std::string("overlaps ") + what);
  }
  const Vec3& x = beads_.position[k];
  const Vec3 contact = x - distance * n;  // lab frame, on the plane
  const Vec3 wall_velocity = vane_.velocity_at(contact);
  const Vec3 u = predicted_velocity_[k] - R * predicted_spin_[k].cross(n) - wall_velocity;
  const Vec3 spring = wc.touching ? frame.to_lab(wc.spring) : Vec3::Zero();
  const ContactForce c = contact_force(law, {overlap, n, u, spring}, d_.dt);
  force_[k] += c.force;
  torque_[k] += -R * n.cross(c.force);
  work += c.force.dot(wall_velocity) * d_.dt;
  tally_.friction_loss += c.friction_loss;
  tally_.damping_loss += c.damping_loss;
  tally_.elastic_energy += c.elastic_energy;
  wc.touching = true;
  wc.normal = c.normal;
  wc.tangential = c.tangential;
  wc.tangential_force = frame.to_local(c.force - c.normal * n);
  wc.spring = frame.to_local(c.spring);
}

void Simulation::release(WallContact& wc) {
  if (!wc.touching) return;
  tally_.friction_loss += 0.5 * d_.kt * wc.spring.squaredNorm();
  wc = WallContact{};
}

void Simulation::vane_forces() {
  const double R = p_.radius;
  const int count = vane_.count;
  const std::size_t n = beads_.size();
  for (int v = 0; v < count; ++v) {
    const TurningFrame blade = vane_.blade(v, time_);
    for (std::size_t k = 0; k < n; ++k) {
      WallContact& wc = wall_[k * count + v];
      const Vec3& x = beads_.position[k];
      // The distance from the vane's plane first: most beads are not within R of it. (A bead that
      // has left the vanes for good has no contact, and none to release.)
      const double distance = x.dot(blade.normal);
      const Vec3 q(x.dot(blade.radial), distance, x.dot(blade.up));
      if (distance < 0.0 || distance >= R || left_[k] || !vane_.touches(q, R)) {
        release(wc);
        continue;
      }
      wall_contact(k, blade, blade.normal, distance, wall_law_, wc, tally_.vane_work, "a vane");
      wc.point = Vec3(q.x(), 0.0, q.z());
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!left_[k] && vane_.beyond(beads_.position[k])) {
      left_[k] = 1;
      for (int v = 0; v < count; ++v) release(wall_[k * count + v]);
    }
}

void Simulation::disc_forces() {
  const TurningFrame frame = vane_.frame(time_);
  for (std::size_t k = 0; k < beads_.size(); ++k) {
    WallContact& wc = disc_contact_[k];
    const Vec3& x = beads_.position[k];
    if (!disc_.touches(x, p_.radius)) {
      release(wc);
      continue;
    }
    wall_contact(k, frame, frame.up, x.z() - disc_.z, disc_law_, wc, tally_.disc_work, "the disc");
    wc.point = frame.to_local(x);
  }
}

void Simulation::blow_up(int bead, const std::string& what) const {
  std::ostringstream msg;
  msg.precision(6);
  const Vec3& x = beads_.position[bead];
  const Vec3& v = beads_.velocity[bead];
  const Vec3& w = beads_.spin[bead];
  msg << "the run blew up at step " << steps_ << " (t = " << time_ << " s): bead " << bead << " "
      << what;
  if (max_overlap_ > blow_up_overlap_)
    msg << " by " << 100.0 * max_overlap_ / p_.radius << " % of R (limit "
        << 100.0 * blow_up_overlap_ / p_.radius << " %)";
  msg << "; position (" << x.x() << ", " << x.y() << ", " << x.z() << ") m, velocity (" << v.x()
      << ", " << v.y() << ", " << v.z() << ") m/s, spin (" << w.x() << ", " << w.y() << ", "
      << w.z() << ") rad/s (lab frame)";
  throw BlowUp(msg.str());
}

}  // namespace vanedem

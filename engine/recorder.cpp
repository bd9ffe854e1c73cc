#include "recorder.hpp"

#include <cmath>
#include <limits>

namespace vanedem {
namespace {
long long steps_per(double interval, double dt) {
  return std::max<long long>(1, std::llround(interval / dt));
}
const char* const kColumns[] = {"time",     "theta",         "probe_sum_T", "probe_sum_N", "probe_sum_Tx", "probe_sum_Tz",
                                "probe_contacts", "probe_sliding_ratio", "E_trans", "E_rot",
                                "E_elastic", "E_friction",   "E_damping",   "W_vane",
                                "W_disc", "W_gravity", "x_mean",       "beads_on_vane", "beads_left"};
}  // namespace

Recorder::Recorder(const Simulation& sim)
    : steps_per_row_(steps_per(sim.params().series_interval, sim.derived().dt)),
      steps_per_snapshot_(sim.params().snapshot_interval > 0.0
                              ? steps_per(sim.params().snapshot_interval, sim.derived().dt)
                              : 0),
      bins_(static_cast<std::size_t>(sim.params().radial_bins)),
      interval_pp_contacts_(bins_, 0.0),
      interval_pp_sliding_(bins_, 0.0) {
  for (const char* c : kColumns) series_.columns[c];
  const std::size_t n = sim.beads().size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  was_left_.assign(n, 0);
  exits_.time.assign(n, nan);
  exits_.position.assign(3 * n, nan);
  exits_.velocity.assign(3 * n, nan);
  exits_.angle.assign(n, nan);
  exits_.through_tip.assign(n, 0);
  snapshots_.initial_position = sim.beads().position;
  const TurningFrame f0 = sim.vane().frame(sim.time());
  for (auto& x : snapshots_.initial_position) x = f0.to_local(x);
}

void Recorder::observe(const Simulation& sim) {
  const StepTally& t = sim.tally();
  const double dt = sim.derived().dt;
  vane_work_.add(t.vane_work);
  disc_work_.add(t.disc_work);
  gravity_work_.add(gravity_power(sim) * dt);
  friction_loss_.add(t.friction_loss);
  damping_loss_.add(t.damping_loss);

  const ProbeReading probe = read_probe(sim);
  ++interval_steps_;
  interval_T_ += probe.sum_tangential;
  interval_N_ += probe.sum_normal;
  interval_Tx_ += probe.sum_tangential_vector.x();
  interval_Tz_ += probe.sum_tangential_vector.z();
  interval_contacts_ += static_cast<double>(probe.contacts);
  interval_rs_ += probe.sum_sliding_ratio;
  interval_rs_beads_ += probe.sliding_ratio_beads;
  total_T_ += probe.sum_tangential;
  total_N_ += probe.sum_normal;
  total_rs_ += probe.sum_sliding_ratio;
  total_rs_beads_ += probe.sliding_ratio_beads;
  for (std::size_t b = 0; b < bins_; ++b) {
    interval_pp_contacts_[b] += static_cast<double>(t.pp_contacts[b]);
    interval_pp_sliding_[b] += static_cast<double>(t.pp_sliding[b]);
  }
  record_exits(sim);

  if (sim.steps() % steps_per_row_ == 0) write_row(sim);
  if (steps_per_snapshot_ > 0 && sim.steps() % steps_per_snapshot_ == 0) write_snapshot(sim);
}

void Recorder::record_exits(const Simulation& sim) {
  const auto& left = sim.left_vane();
  const Beads& b = sim.beads();
  const double L = sim.params().length;
  if (sim.left_count() == beads_left_) return;  // none has left since the last look
  for (std::size_t k = 0; k < left.size(); ++k) {
    if (!left[k] || was_left_[k]) continue;
    was_left_[k] = 1;
    ++beads_left_;
    const Vec3& x = b.position[k];
    const Vec3& v = b.velocity[k];
    const double r = std::hypot(x.x(), x.y());
    const Vec3 radial = r > 0 ? Vec3(x.x() / r, x.y() / r, 0.0) : Vec3(1, 0, 0);
    const Vec3 tangential(-radial.y(), radial.x(), 0.0);
    const double vr = v.dot(radial), vt = v.dot(tangential);
    exits_.time[k] = sim.time();
    for (int a = 0; a < 3; ++a) exits_.position[3 * k + a] = x[a];
    exits_.velocity[3 * k] = vr;
    exits_.velocity[3 * k + 1] = vt;
    exits_.velocity[3 * k + 2] = v.z();
    exits_.angle[k] = std::atan2(vt, vr);
    exits_.through_tip[k] = r > L ? 1 : 0;
  }
}

void Recorder::finish(const Simulation& sim) {
  if (last_row_step_ != sim.steps()) write_row(sim);
}

void Recorder::write_row(const Simulation& sim) {
  last_row_step_ = sim.steps();
  auto& c = series_.columns;
  const double steps = static_cast<double>(interval_steps_);
  const KineticEnergy ke = kinetic_energy(sim);
  const TurningFrame frame = sim.vane().frame(sim.time());
  double x_sum = 0.0;
  long long on_vane = 0;
  for (std::size_t k = 0; k < sim.beads().size(); ++k) {
    x_sum += sim.beads().position[k].dot(frame.radial);
    on_vane += sim.touches_a_vane(k) ? 1 : 0;
  }
  c["time"].push_back(sim.time());
  c["theta"].push_back(sim.derived().omega * sim.time());
  c["probe_sum_T"].push_back(interval_T_ / steps);
  c["probe_sum_N"].push_back(interval_N_ / steps);
  c["probe_sum_Tx"].push_back(interval_Tx_ / steps);
  c["probe_sum_Tz"].push_back(interval_Tz_ / steps);
  c["probe_contacts"].push_back(interval_contacts_ / steps);
  c["probe_sliding_ratio"].push_back(interval_rs_beads_ > 0
                                         ? interval_rs_ / static_cast<double>(interval_rs_beads_)
                                         : std::numeric_limits<double>::quiet_NaN());
  c["E_trans"].push_back(ke.translational);
  c["E_rot"].push_back(ke.rotational);
  c["E_elastic"].push_back(sim.tally().elastic_energy);
  c["E_friction"].push_back(friction_loss_.value());
  c["E_damping"].push_back(damping_loss_.value());
  c["W_vane"].push_back(vane_work_.value());
  c["W_disc"].push_back(disc_work_.value());
  c["W_gravity"].push_back(gravity_work_.value());
  c["x_mean"].push_back(x_sum / static_cast<double>(sim.beads().size()));
  c["beads_on_vane"].push_back(static_cast<double>(on_vane));
  c["beads_left"].push_back(static_cast<double>(beads_left_));
  series_.pp_contacts.insert(series_.pp_contacts.end(), interval_pp_contacts_.begin(),
                             interval_pp_contacts_.end());
  series_.pp_sliding.insert(series_.pp_sliding.end(), interval_pp_sliding_.begin(),
                            interval_pp_sliding_.end());
  ++series_.rows;
  interval_steps_ = 0;
  interval_T_ = interval_N_ = interval_Tx_ = interval_Tz_ = interval_contacts_ = interval_rs_ = 0.0;
  interval_rs_beads_ = 0;
  std::fill(interval_pp_contacts_.begin(), interval_pp_contacts_.end(), 0.0);
  std::fill(interval_pp_sliding_.begin(), interval_pp_sliding_.end(), 0.0);
}

void Recorder::write_snapshot(const Simulation& sim) {
  const TurningFrame frame = sim.vane().frame(sim.time());
  const Beads& b = sim.beads();
  snapshots_.time.push_back(sim.time());
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Vec3 q = frame.to_local(b.position[k]);
    const Vec3 v = frame.to_local(b.velocity[k] - sim.vane().velocity_at(b.position[k]));
    for (int a = 0; a < 3; ++a) {
      snapshots_.position.push_back(q[a]);
      snapshots_.velocity.push_back(v[a]);
      snapshots_.spin.push_back(b.spin[k][a]);
    }
    snapshots_.on_vane.push_back(sim.touches_a_vane(k) ? 1 : 0);
    snapshots_.left_vane.push_back(sim.left_vane()[k]);
  }
  ++snapshots_.count;
}

double Recorder::mu_eff_mean() const {
  return total_N_ > 0.0 ? total_T_ / total_N_ : std::numeric_limits<double>::quiet_NaN();
}

double Recorder::sliding_ratio_mean() const {
  return total_rs_beads_ > 0 ? total_rs_ / static_cast<double>(total_rs_beads_)
                             : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace vanedem

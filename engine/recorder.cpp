#include "recorder.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vanedem {
namespace {
long long steps_per(double interval, double dt) {
  return std::max<long long>(1, std::llround(interval / dt));
}
// The per-kind columns, [ContactKind].
constexpr Column kElastic[kContactKinds] = {Column::E_elastic_bead, Column::E_elastic_vane, Column::E_elastic_disc};
constexpr Column kFriction[kContactKinds] = {Column::E_friction_bead, Column::E_friction_vane, Column::E_friction_disc};
constexpr Column kDamping[kContactKinds] = {Column::E_damping_bead, Column::E_damping_vane, Column::E_damping_disc};

void add(ProbeReading& sum, const ProbeReading& r) {
  sum.sum_tangential += r.sum_tangential;
  sum.sum_normal += r.sum_normal;
  sum.sum_tangential_vector += r.sum_tangential_vector;
  sum.contacts += r.contacts;
  sum.sum_tangential_all += r.sum_tangential_all;
  sum.sum_normal_all += r.sum_normal_all;
  sum.contacts_all += r.contacts_all;
  sum.sum_sliding_ratio += r.sum_sliding_ratio;
  sum.sliding_ratio_beads += r.sliding_ratio_beads;
}
}  // namespace

Recorder::Recorder(const Simulation& sim, const MeasurementParams& measure)
    : m_(measure),
      steps_per_row_(steps_per(measure.series_interval, sim.derived().dt)),
      steps_per_snapshot_(measure.snapshot_interval > 0.0 ? steps_per(measure.snapshot_interval, sim.derived().dt)
                                                          : 0),
      bins_(static_cast<std::size_t>(measure.radial_bins)),
      interval_pp_contacts_(bins_, 0.0),
      interval_pp_sliding_(bins_, 0.0),
      step_pp_contacts_(bins_, 0),
      step_pp_sliding_(bins_, 0) {
  for (const char* c : kColumnNames) series_.columns[c];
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
  for (int kind = 0; kind < kContactKinds; ++kind) {
    const ContactEnergies& e = t.kind[kind];
    KindLedger& l = ledger_[kind];
    if (sim.steps() > 0) {  // the power of the evaluation before: half a kick for the first
      l.damping_before += (l.damping_samples == 0 ? 0.5 : 1.0) * dt * e.damping_power_before;
      ++l.damping_samples;
    }
    l.damping_last_half = 0.5 * dt * e.damping_power;
    l.wall_power.add(e.wall_power * dt);
    l.friction += e.friction;
    l.damping += e.damping;
    l.wall_work += e.wall_work;
  }
  gravity_work_.add(gravity_power(sim) * dt);

  const ProbeReading probe = read_probe(sim, m_);
  ++interval_steps_;
  add(interval_, probe);
  add(total_, probe);
  count_pair_contacts(sim);
  for (std::size_t b = 0; b < bins_; ++b) {
    interval_pp_contacts_[b] += static_cast<double>(step_pp_contacts_[b]);
    interval_pp_sliding_[b] += static_cast<double>(step_pp_sliding_[b]);
  }
  record_exits(sim);

  if (sim.steps() % steps_per_row_ == 0) write_row(sim);
  if (steps_per_snapshot_ > 0 && sim.steps() % steps_per_snapshot_ == 0) write_snapshot(sim);
}

// The bead-bead contacts of the evaluation in radial bins of [0, Lp) along the vane (SPEC §4,
// fig. 11), by the vane-frame x of the contact point (the midpoint of the two centres), and
// those at the Coulomb limit.
void Recorder::count_pair_contacts(const Simulation& sim) {
  std::fill(step_pp_contacts_.begin(), step_pp_contacts_.end(), 0);
  std::fill(step_pp_sliding_.begin(), step_pp_sliding_.end(), 0);
  const double length = sim.params().length;
  const long long bins = static_cast<long long>(bins_);
  const double bins_per_metre = static_cast<double>(m_.radial_bins) / length;
  const TurningFrame frame = sim.vane().frame(sim.time());
  const std::vector<Vec3>& x = sim.beads().position;
  const std::vector<BeadPair>& pairs = sim.neighbours().pairs();
  sim.for_each_pair_contact([&](int q, bool sliding) {
    const int i = pairs[q].i, j = pairs[q].j;
    const double xc = 0.5 * (x[i] + x[j]).dot(frame.radial);  // contact point, vane-frame x
    if (xc >= 0.0 && xc < length) {
      const auto bin = std::min<long long>(static_cast<long long>(xc * bins_per_metre), bins - 1);
      ++step_pp_contacts_[bin];
      step_pp_sliding_[bin] += sliding;
    }
  });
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
  double row[kColumnCount];
  bool filled[kColumnCount] = {};
  auto put = [&](Column c, double value) {
    row[static_cast<int>(c)] = value;
    filled[static_cast<int>(c)] = true;
  };
  const double steps = static_cast<double>(interval_steps_);
  const KineticEnergy ke = kinetic_energy(sim);
  const TurningFrame frame = sim.vane().frame(sim.time());
  double x_sum = 0.0;
  long long on_vane = 0;
  for (std::size_t k = 0; k < sim.beads().size(); ++k) {
    x_sum += sim.beads().position[k].dot(frame.radial);
    on_vane += sim.touches_a_vane(k) ? 1 : 0;
  }
  put(Column::time, sim.time());
  put(Column::theta, sim.derived().omega * sim.time());
  put(Column::probe_sum_T, interval_.sum_tangential / steps);
  put(Column::probe_sum_N, interval_.sum_normal / steps);
  put(Column::probe_sum_Tx, interval_.sum_tangential_vector.x() / steps);
  put(Column::probe_sum_Tz, interval_.sum_tangential_vector.z() / steps);
  put(Column::probe_contacts, static_cast<double>(interval_.contacts) / steps);
  put(Column::probe_sum_T_all, interval_.sum_tangential_all / steps);
  put(Column::probe_sum_N_all, interval_.sum_normal_all / steps);
  put(Column::probe_contacts_all, static_cast<double>(interval_.contacts_all) / steps);
  put(Column::probe_sliding_ratio, interval_.sliding_ratio_beads > 0
                                 ? interval_.sum_sliding_ratio / static_cast<double>(interval_.sliding_ratio_beads)
                                 : std::numeric_limits<double>::quiet_NaN());
  put(Column::E_trans, ke.translational);
  put(Column::E_rot, ke.rotational);
  double elastic = 0.0, friction = 0.0, damping = 0.0;
  for (int kind = 0; kind < kContactKinds; ++kind) {
    const KindLedger& l = ledger_[kind];
    const double e = sim.tally().kind[kind].elastic, f = l.friction;
    const double d = l.damping_before + l.damping_last_half + l.damping;
    put(kElastic[kind], e);
    put(kFriction[kind], f);
    put(kDamping[kind], d);
    elastic += e;
    friction += f;
    damping += d;
  }
  put(Column::E_elastic, elastic);
  put(Column::E_friction, friction);
  put(Column::E_damping, damping);
  put(Column::W_vane, ledger_[kBeadVane].wall_power.value() + ledger_[kBeadVane].wall_work);
  put(Column::W_disc, ledger_[kBeadDisc].wall_power.value() + ledger_[kBeadDisc].wall_work);
  put(Column::W_gravity, gravity_work_.value());
  put(Column::x_mean, x_sum / static_cast<double>(sim.beads().size()));
  put(Column::beads_on_vane, static_cast<double>(on_vane));
  put(Column::beads_left, static_cast<double>(beads_left_));
  for (int c = 0; c < kColumnCount; ++c) {
    if (!filled[c]) throw std::logic_error(std::string("series column ") + kColumnNames[c] + " not written");
    series_.columns.at(kColumnNames[c]).push_back(row[c]);
  }
  series_.pp_contacts.insert(series_.pp_contacts.end(), interval_pp_contacts_.begin(),
                             interval_pp_contacts_.end());
  series_.pp_sliding.insert(series_.pp_sliding.end(), interval_pp_sliding_.begin(),
                            interval_pp_sliding_.end());
  ++series_.rows;
  interval_steps_ = 0;
  interval_ = ProbeReading{};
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
  return total_.sum_normal > 0.0 ? total_.sum_tangential / total_.sum_normal : std::numeric_limits<double>::quiet_NaN();
}

double Recorder::mu_eff_all_mean() const {
  return total_.sum_normal_all > 0.0 ? total_.sum_tangential_all / total_.sum_normal_all
                                     : std::numeric_limits<double>::quiet_NaN();
}

double Recorder::net_friction_mean() const {
  const Vec3& t = total_.sum_tangential_vector;  // in the vane's plane: its x and z components
  return total_.sum_normal > 0.0 ? std::hypot(t.x(), t.z()) / total_.sum_normal
                                 : std::numeric_limits<double>::quiet_NaN();
}

double Recorder::sliding_ratio_mean() const {
  return total_.sliding_ratio_beads > 0 ? total_.sum_sliding_ratio / static_cast<double>(total_.sliding_ratio_beads)
                                        : std::numeric_limits<double>::quiet_NaN();
}

void Recorder::clear_written() {
  series_.first += series_.rows;
  series_.rows = 0;
  for (auto& [name, column] : series_.columns) column.clear();
  series_.pp_contacts.clear();
  series_.pp_sliding.clear();
  snapshots_.first += snapshots_.count;
  snapshots_.count = 0;
  snapshots_.time.clear();
  snapshots_.position.clear();
  snapshots_.velocity.clear();
  snapshots_.spin.clear();
  snapshots_.on_vane.clear();
  snapshots_.left_vane.clear();
}

void Recorder::save_state(StateWriter& out) const {
  if (series_.rows != 0 || snapshots_.count != 0)
    throw std::logic_error("a recorder's state is saved only once its rows are written");
  out.value(static_cast<std::uint64_t>(series_.first));
  out.value(static_cast<std::uint64_t>(snapshots_.first));
  checkpoint_fields(*this, out);
}

void Recorder::restore_state(StateReader& in) {
  clear_written();
  series_.first = static_cast<std::size_t>(in.value<std::uint64_t>());
  snapshots_.first = static_cast<std::size_t>(in.value<std::uint64_t>());
  snapshots_.initial_position.clear();  // of t = 0, written when the output was created
  checkpoint_fields(*this, in);
}

template <class Self, class Io>
void Recorder::checkpoint_fields(Self& r, Io& io) {
  const std::size_t n = r.was_left_.size();  // beads
  io.value(r.last_row_step_);
  io.array_of(r.was_left_, n, "recorded exits");
  io.array_of(r.exits_.time, n, "exit times");
  io.array_of(r.exits_.position, 3 * n, "exit positions");
  io.array_of(r.exits_.velocity, 3 * n, "exit velocities");
  io.array_of(r.exits_.angle, n, "exit angles");
  io.array_of(r.exits_.through_tip, n, "exit kinds");
  for (auto& l : r.ledger_) {
    TrapezoidSum::checkpoint_fields(l.wall_power, io);
    io.value(l.damping_before);
    io.value(l.damping_last_half);
    io.value(l.damping_samples);
    io.value(l.friction);
    io.value(l.damping);
    io.value(l.wall_work);
  }
  TrapezoidSum::checkpoint_fields(r.gravity_work_, io);
  io.value(r.interval_steps_);
  io.value(r.interval_);
  io.array_of(r.interval_pp_contacts_, r.bins_, "radial bins");
  io.array_of(r.interval_pp_sliding_, r.bins_, "radial bins");
  io.value(r.total_);
  io.value(r.beads_left_);
}

}  // namespace vanedem

#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "errors.hpp"
#include "integrator.hpp"
#include "threads.hpp"

namespace vanedem {
namespace {
constexpr double kSkinFraction = 0.8;  // Verlet skin, in bead radii (fastest of 0.3-1.0 R on the paper run)
// Overlap, in bead radii, that stops a run as blown up. Not 5 %: the paper's own run reaches
// 7.7 % when the vane first meets the beads at rest (a single bead hit at the box's far edge,
// 4.9 m/s, already compresses 0.57 v sqrt(m/Kn) = 4.8 % of R). An unstable step grows the
// overlap without bound, so 25 % separates the two.
constexpr double kBlowUpOverlap = 0.25;
}  // namespace

Simulation::Simulation(const Params& params, Beads beads, int threads)
    : p_(params),
      d_(derive(params)),
      weight_(d_.mass * Vec3(params.g[0], params.g[1], params.g[2])),
      vane_{d_.omega, params.length, params.vane_z_min, params.vane_z_max,
            static_cast<int>(params.vane_count), params.pitch_deg * M_PI / 180.0,
            std::cos(params.pitch_deg * M_PI / 180.0)},
      disc_{params.disc_enabled, params.disc_z, params.disc_radius},
      beads_(std::move(beads)),
      neighbours_(params.radius, kSkinFraction * params.radius, d_.omega, std::clamp(threads, 1, kMaxThreads)),
      blow_up_overlap_(kBlowUpOverlap * params.radius),
      threads_(std::clamp(threads, 1, kMaxThreads)),
      parts_(threads_) {
  if (threads < 1 || threads > kMaxThreads)
    throw InputError("threads = " + std::to_string(threads) + ": this build runs 1 to " +
                     std::to_string(kMaxThreads) + " threads" +
                     (kMaxThreads == 1 ? " (it was built without OpenMP)" : ""));
  const std::size_t n = beads_.size();
  // The force accumulators start at the weight and zero; kick_drift_predict resets them so after
  // each use.
  force_.assign(n, weight_);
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
  on_vane_.resize(vane_.count);
  for (ThreadPart& part : parts_) {
    part.on_vane.resize(vane_.count);
    part.pp_contacts.assign(p_.radial_bins, 0);
    part.pp_sliding.assign(p_.radial_bins, 0);
  }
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
  kick_drift_predict(beads_, predicted_velocity_, predicted_spin_, force_, torque_, weight_, h, d_.dt, d_.mass,
                     d_.inertia, p_.rotations, {range_start_, threads_});
  ++steps_;
  time_ = static_cast<double>(steps_) * d_.dt;
  compute_forces();
  const long bad = kick_and_check(beads_, force_, torque_, h, d_.mass, d_.inertia, p_.rotations, {range_start_, threads_});
  if (bad >= 0) blow_up(static_cast<int>(bad), "has a velocity or spin that is not finite");
}

void Simulation::ThreadPart::reset(double overlap_so_far) {
  vane_work = disc_work = friction_loss = damping_loss = elastic_energy = 0.0;
  max_overlap = overlap_so_far;
  std::fill(pp_contacts.begin(), pp_contacts.end(), 0);
  std::fill(pp_sliding.begin(), pp_sliding.end(), 0);
  deferred.clear();
  for (auto& list : on_vane) list.clear();
  newly_left = 0;
  bad_bead = -1;
  bad_what.clear();
}

void Simulation::ThreadPart::fail(int bead, std::string what) {
  if (bad_bead >= 0) return;  // the first one counts
  bad_bead = bead;
  bad_what = std::move(what);
}

// The force loop. The beads are cut into one range per thread (ranges of equal work, counted as
// one per listed pair and one per bead); for each range, its thread computes the forces of the
// pairs whose first bead is in it, then the vanes' and the disc's on its beads. A pair's force on
// a bead of a later range is put aside and added by that range's thread once all are done with
// the pairs, so that no two threads write the same bead and the sums do not depend on timing.
// With one thread this is the plain sequential loop.
void Simulation::compute_forces() {
  neighbours_.update(beads_.position, time_);
  const int n = static_cast<int>(beads_.size());
  const int ranges = threads_;
  const long work = static_cast<long>(neighbours_.pairs().size()) + n;
  range_start_.assign(ranges + 1, n);
  range_start_[0] = 0;
  for (int r = 1, i = 0; r < ranges; ++r) {
    const long target = work * r / ranges;
    int lo = i, hi = n;  // the first bead i with first_pair(i) + i >= target (increasing in i)
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (neighbours_.first_pair(mid) + mid < target) lo = mid + 1;
      else hi = mid;
    }
    range_start_[r] = i = lo;
  }
  in_parallel(threads_, [&](int t, int team) {
    for (int r = t; r < ranges; r += team) {  // one range per thread, unless the team is smaller
      ThreadPart& part = parts_[r];
      part.reset(max_overlap_);
      const int first = range_start_[r], last = range_start_[r + 1];
      pair_forces(first, last, part);  // (force_ and torque_ start at the weight and zero)
    }
#pragma omp barrier
    for (int r = t; r < ranges; r += team) {
      ThreadPart& part = parts_[r];
      const int first = range_start_[r], last = range_start_[r + 1];
      for (int u = 0; u < r; ++u)
        for (const Deferred& d : parts_[u].deferred)
          if (d.bead >= first && d.bead < last) {
            force_[d.bead] += d.force;
            torque_[d.bead] += d.torque;
          }
      vane_forces(first, last, part);
      if (disc_.enabled) disc_forces(first, last, part);
    }
  });
  tally_.vane_work = tally_.disc_work = tally_.friction_loss = tally_.damping_loss = tally_.elastic_energy = 0.0;
  std::fill(tally_.pp_contacts.begin(), tally_.pp_contacts.end(), 0);
  std::fill(tally_.pp_sliding.begin(), tally_.pp_sliding.end(), 0);
  for (auto& list : on_vane_) list.clear();
  for (int r = 0; r < ranges; ++r) {
    const ThreadPart& part = parts_[r];
    for (std::size_t v = 0; v < on_vane_.size(); ++v)
      on_vane_[v].insert(on_vane_[v].end(), part.on_vane[v].begin(), part.on_vane[v].end());
    left_count_ += part.newly_left;
    tally_.vane_work += part.vane_work;
    tally_.disc_work += part.disc_work;
    tally_.friction_loss += part.friction_loss;
    tally_.damping_loss += part.damping_loss;
    tally_.elastic_energy += part.elastic_energy;
    for (std::size_t b = 0; b < tally_.pp_contacts.size(); ++b) {
      tally_.pp_contacts[b] += part.pp_contacts[b];
      tally_.pp_sliding[b] += part.pp_sliding[b];
    }
    max_overlap_ = std::max(max_overlap_, part.max_overlap);
  }
  for (int r = 0; r < ranges; ++r)
    if (parts_[r].bad_bead >= 0) blow_up(parts_[r].bad_bead, parts_[r].bad_what);
}

// In three loops: the listed pairs that touch are picked out first (a short loop over all of
// them, without a branch: most listed pairs do not touch), then the touching pairs' geometry,
// then their law and forces.
void Simulation::pair_forces(int first, int last, ThreadPart& part) {
  const double R = p_.radius, contact2 = 4.0 * R * R;
  const TurningFrame frame = vane_.frame(time_);
  const double bins_per_metre = static_cast<double>(p_.radial_bins) / p_.length;
  const Vec3* __restrict x = beads_.position.data();
  const Vec3* __restrict v = predicted_velocity_.data();
  const Vec3* __restrict w = predicted_spin_.data();
  Vec3* __restrict force = force_.data();
  Vec3* __restrict torque = torque_.data();
  const BeadPair* __restrict pairs = neighbours_.pairs().data();
  std::int32_t* __restrict touched = neighbours_.touching().data();  // [pair]: touched at the last evaluation
  Vec3* __restrict springs = neighbours_.springs().data();   // [pair]
  const int begin = neighbours_.first_pair(first), end = neighbours_.first_pair(last);
  part.touching_pairs.resize(static_cast<std::size_t>(end - begin));
  int* __restrict picked = part.touching_pairs.data();  // the listed pairs that touch now
  int count = 0;
  double released = 0.0;  // J, the energy of the springs of the contacts that opened
  for (int q = begin; q < end; ++q) {
    const BeadPair pair = pairs[q];
    const int touches = (x[pair.i] - x[pair.j]).squaredNorm() < contact2;
    picked[count] = q;
    count += touches;
    // (one rarely taken branch on the contact having opened, not a branch on whether the pair
    // touches, which is as unpredictable as the pairs' order is and stalls the loop's loads)
    if (touched[q] > touches) {  // the contact opened: its spring's energy is released
      released += 0.5 * d_.kt * springs[q].squaredNorm();
      springs[q].setZero();
      touched[q] = 0;
    }
  }
  // The touching pairs in two loops, each with a shorter chain of square roots and divisions per
  // pair than the whole contact has, so that the processor overlaps several pairs: first the
  // contact's geometry and its spring carried into the new contact plane, then the contact law.
  double friction_loss = released, damping_loss = 0.0, elastic_energy = 0.0, max_overlap = part.max_overlap;
  std::vector<ContactState>& states = part.pair_states;
  states.resize(static_cast<std::size_t>(count));
  ContactState* __restrict state = states.data();
  for (int s = 0; s < count; ++s) {
    const int q = picked[s];
    const int i = pairs[q].i, j = pairs[q].j;
    const Vec3 d = x[i] - x[j];
    const double r = std::sqrt(d.squaredNorm());
    const Vec3 n = d * (1.0 / r);
    const double overlap = 2.0 * R - r;
    if (overlap > max_overlap) {
      max_overlap = overlap;
      if (overlap > blow_up_overlap_) part.fail(i, "overlaps bead " + std::to_string(j));
    }
    const Vec3 u = v[i] - v[j] - R * (w[i] + w[j]).cross(n);
    const Vec3 spring = touched[q] ? carry_spring_to_plane(springs[q], n) : Vec3::Zero();
    state[s] = {overlap, n, u, spring};
  }
  for (int s = 0; s < count; ++s) {
    const int q = picked[s];
    const int i = pairs[q].i, j = pairs[q].j;
    const Vec3& n = state[s].normal;
    const ContactForce c = contact_force(pair_law_, state[s], d_.dt);
    springs[q] = c.spring;
    touched[q] = 1;
    const Vec3 tau = -R * n.cross(c.force);
    force[i] += c.force;
    torque[i] += tau;
    if (j < last) {
      force[j] -= c.force;
      torque[j] += tau;
    } else {
      part.deferred.push_back({j, -c.force, tau});
    }
    friction_loss += c.friction_loss;
    damping_loss += c.damping_loss;
    elastic_energy += c.elastic_energy;
    const double xc = 0.5 * (x[i] + x[j]).dot(frame.radial);  // contact point, vane-frame x
    if (xc >= 0.0 && xc < p_.length) {
      const auto bin = std::min<long long>(static_cast<long long>(xc * bins_per_metre), p_.radial_bins - 1);
      ++part.pp_contacts[bin];
      part.pp_sliding[bin] += c.sliding;  // (not a branch: whether a contact slides is unpredictable)
    }
  }
  part.friction_loss += friction_loss;
  part.damping_loss += damping_loss;
  part.elastic_energy += elastic_energy;
  part.max_overlap = max_overlap;
}

// A bead against a plane turning with the vanes (a vane or the disc): the plane's normal n at the
// contact, the bead's distance d from it, the contact's record (spring in the plane's turning
// frame, so that it turns with the plane: the paper's rotation matrix).
void Simulation::wall_contact(std::size_t k, const TurningFrame& frame, const Vec3& n, double distance,
                              const ContactParams& law, WallContact& wc, double& work, ThreadPart& part,
                              const char* what) {
  const double R = p_.radius;
  const double overlap = R - distance;
  if (overlap > part.max_overlap) {
    part.max_overlap = overlap;
    if (overlap > blow_up_overlap_) part.fail(static_cast<int>(k), std::string("overlaps ") + what);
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
  part.friction_loss += c.friction_loss;
  part.damping_loss += c.damping_loss;
  part.elastic_energy += c.elastic_energy;
  wc.touching = true;
  wc.normal = c.normal;
  wc.tangential = c.tangential;
  wc.spring = frame.to_local(c.spring);
  wc.tangential_force = -d_.kt * wc.spring;  // T = -Kt spring (contact_law.hpp)
}

void Simulation::release(WallContact& wc, ThreadPart& part) {
  if (!wc.touching) return;
  part.friction_loss += 0.5 * d_.kt * wc.spring.squaredNorm();
  wc = WallContact{};
}

// Only the beads within R of a vane's plane, on its pushing side, are looked at further; the
// contacts that opened are those of the last evaluation's list that are not in this one.
void Simulation::vane_forces(int first, int last, ThreadPart& part) {
  const double R = p_.radius;
  const int count = vane_.count;
  const Vec3* __restrict x = beads_.position.data();
  const char* __restrict left = left_.data();
  for (int v = 0; v < count; ++v) {
    const TurningFrame blade = vane_.blade(v, time_);
    std::vector<int>& now = part.on_vane[v];
    // The beads near the plane picked out first, without a branch (which would often be
    // mispredicted: near and far beads alternate).
    std::vector<int>& near = part.near_vane;
    near.resize(static_cast<std::size_t>(last - first));
    int* __restrict picked = near.data();
    int near_count = 0;
    // The pass over vane 0 also picks the beads that have just left the vanes (released below).
    const bool find_leaving = v == 0;
    std::vector<int>& leaving = part.leaving;
    if (find_leaving) leaving.resize(static_cast<std::size_t>(last - first));
    int* __restrict gone = leaving.data();
    int gone_count = 0;
    for (int k = first; k < last; ++k) {
      const double distance = x[k].dot(blade.normal);
      picked[near_count] = k;
      near_count += (distance >= 0.0) & (distance < R) & !left[k];
      if (find_leaving) {
        gone[gone_count] = k;
        gone_count += !left[k] & vane_.beyond(x[k]);
      }
    }
    if (find_leaving) leaving.resize(static_cast<std::size_t>(gone_count));
    for (int s = 0; s < near_count; ++s) {
      const int k = picked[s];
      const double distance = x[k].dot(blade.normal);
      const Vec3 q(x[k].dot(blade.radial), distance, x[k].dot(blade.up));
      if (!vane_.touches(q, R)) continue;
      WallContact& wc = wall_[static_cast<std::size_t>(k) * count + v];
      wall_contact(k, blade, blade.normal, distance, wall_law_, wc, part.vane_work, part, "a vane");
      wc.point = Vec3(q.x(), 0.0, q.z());
      now.push_back(k);
    }
    // Both lists are in increasing order: the beads of [first, last) in the last one and not in
    // this one lost their contact.
    const std::vector<int>& before = on_vane_[v];
    auto b = std::lower_bound(before.begin(), before.end(), first);
    const auto b_end = std::lower_bound(b, before.end(), last);
    for (auto c = now.begin(); b != b_end; ++b) {
      while (c != now.end() && *c < *b) ++c;
      if (c == now.end() || *c != *b) release(wall_[static_cast<std::size_t>(*b) * count + v], part);
    }
  }
  for (const int k : part.leaving) {  // beyond the vanes for good: their contacts let go
    left_[k] = 1;
    ++part.newly_left;
    for (int v = 0; v < count; ++v) release(wall_[static_cast<std::size_t>(k) * count + v], part);
  }
}

void Simulation::disc_forces(int first, int last, ThreadPart& part) {
  const TurningFrame frame = vane_.frame(time_);
  for (int k = first; k < last; ++k) {
    WallContact& wc = disc_contact_[k];
    const Vec3& x = beads_.position[k];
    if (!disc_.touches(x, p_.radius)) {
      release(wc, part);
      continue;
    }
    wall_contact(k, frame, frame.up, x.z() - disc_.z, disc_law_, wc, part.disc_work, part, "the disc");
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

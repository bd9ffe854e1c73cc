#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "errors.hpp"
#include "integrator.hpp"
#include "partial_step.hpp"
#include "state_io.hpp"
#include "threads.hpp"

namespace vanedem {
namespace {
constexpr double kSkinFraction = 0.8;  // Verlet skin, in bead radii (a speed setting: docs/performance.md)
// Overlap, in bead radii, that stops a run as blown up. Not 5 %: the paper's own run goes past
// 5 % (its max_overlap attribute) when the vane first meets the beads at rest (a single bead hit
// at the box's far edge, 4.9 m/s, already compresses 0.57 v sqrt(m/Kn) = 4.8 % of R). An
// unstable step grows the overlap without bound, so 25 % separates the two.
constexpr double kBlowUpOverlap = 0.25;
// (added to the candidates' distances: far above the rounding of a distance, 1e-16 of it)
constexpr double kVaneCandidateMargin = 1e-9;  // m

// Scratch room for n entries of a force loop's list (grown, never shrunk: a vector grown again
// would fill it with zeros at every evaluation).
template <class T>
T* scratch_room(std::vector<T>& scratch, int n) {
  if (scratch.size() < static_cast<std::size_t>(n)) scratch.resize(static_cast<std::size_t>(n));
  return scratch.data();
}
}  // namespace

Simulation::Simulation(const PhysicsParams& params, Beads beads, int threads)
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
  force_.assign(n, Vec3::Zero());  // (set at each evaluation: gravity_forces)
  torque_.assign(n, Vec3::Zero());
  wall_.assign(n * static_cast<std::size_t>(vane_.count), WallContact{});
  disc_contact_.assign(n, WallContact{});
  left_.assign(n, 0);
  if (!p_.rotations)
    for (auto& w : beads_.spin) w.setZero();
  predicted_velocity_ = beads_.velocity;
  pair_law_ = d_.pair_law;
  wall_law_ = d_.wall_law;
  disc_law_ = d_.disc_law;
  on_vane_.resize(vane_.count);
  vane_candidates_.near.resize(vane_.count);
  for (ThreadPart& part : parts_) {
    part.on_vane.resize(vane_.count);
    part.near_candidates.resize(vane_.count);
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
  const double fastest = kick_drift_predict(beads_, predicted_velocity_, force_, torque_, h, d_.dt, d_.mass,
                                            d_.inertia, p_.rotations, {range_start_, threads_});
  // how far a bead can have moved: |dt v| <= sqrt(3) dt max|v_c|, with room for the rounding of
  // x + dt v (under 2^-53 |x|, 1.1e-14 m within 100 m of the origin)
  const double moved = std::sqrt(3.0) * d_.dt * fastest * (1.0 + 1e-12) + 2e-14;
  ++steps_;
  time_ = static_cast<double>(steps_) * d_.dt;
  compute_forces(moved);
  apply_impulses();
  const long bad = kick_and_check(beads_, force_, torque_, h, d_.mass, d_.inertia, p_.rotations, {range_start_, threads_});
  if (bad >= 0) blow_up(static_cast<int>(bad), "has a velocity or spin that is not finite");
}

// The partial steps' impulses (partial_step.hpp), with the closing half kick: in the order of the
// ranges and, within one, of the contacts, so that the sums do not depend on timing.
Simulation::WallPlane Simulation::turning_plane(const TurningFrame& frame, double offset, const Vec3& normal) const {
  const double h = 0.5 * d_.dt;
  const Vec3 z_cross_normal(-normal.y(), normal.x(), 0.0);
  const Vec3 normal_mid = normal - h * vane_.omega * z_cross_normal;
  return {frame, normal, normal_mid, z_cross_normal, Vec3(-normal_mid.y(), normal_mid.x(), 0.0), offset};
}

void Simulation::apply_impulses() {
  const double inv_mass = 1.0 / d_.mass, inv_inertia = 1.0 / d_.inertia;
  for (const ThreadPart& part : parts_)
    for (const Impulse& j : part.impulses) {
      beads_.velocity[j.bead] += inv_mass * j.linear;
      if (p_.rotations) beads_.spin[j.bead] += inv_inertia * j.angular;
    }
}

void Simulation::ThreadPart::reset(double overlap_so_far) {
  for (ContactEnergies& e : energy) e = ContactEnergies{};
  max_overlap = overlap_so_far;
  pair_count = 0;
  deferred.clear();
  impulses.clear();
  pair_onsets.clear();
  onset_times.clear();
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

// Gravity, the first of a bead's forces (SPEC §1): F = m g, and no torque; the contacts' forces
// and torques are added to these (pair_forces, vane_forces, disc_forces).
void Simulation::gravity_forces(int first, int last) {
  // (as flat arrays, both in one loop of plain stores: integrator.hpp)
  double* __restrict f = flat(force_);
  double* __restrict t = flat(torque_);
  const double w[3] = {weight_.x(), weight_.y(), weight_.z()};
  for (long k = 3L * first; k < 3L * last; k += 3)
    for (int c = 0; c < 3; ++c) {
      f[k + c] = w[c];
      t[k + c] = 0.0;
    }
}

// The force loop. The beads are cut into one range per thread (ranges of equal work, counted as
// one per listed pair and one per bead); for each range, its thread computes the forces of the
// pairs whose first bead is in it, then the vanes' and the disc's on its beads. A pair's force on
// a bead of a later range is put aside and added by that range's thread once all are done with
// the pairs, so that no two threads write the same bead and the sums do not depend on timing.
// With one thread this is the plain sequential loop.
void Simulation::compute_forces(double moved) {
  neighbours_.update(beads_.position, time_, moved);
  // A bead's distance to a vane's plane, x.n, moves by at most |dx| + |x_h| |dn| in a step: its
  // move, and the normal's turn, |dn| <= |Omega| dt, times the bead's distance from the axis,
  // |x_h|, under rho_max + s until the next pass (rho_max: the largest at the last pass; s: the
  // slack, more than any bead moved since). Its distance to an edge moves by at most |dx|.
  // (Not a number: a pass.)
  VaneCandidates& vc = vane_candidates_;
  const double slack = vane_candidate_slack_ * p_.radius;
  vc.moved_since_pass += moved + std::abs(vane_.omega) * (vc.axis_distance + slack) * d_.dt;
  vc.pass = !(vc.moved_since_pass <= slack);
  if (vc.pass) vc.moved_since_pass = 0.0;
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
      gravity_forces(first, last);
      pair_forces(first, last, part);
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
  if (vc.pass) gather_vane_candidates();
  for (ContactEnergies& e : tally_.kind) e = ContactEnergies{};
  for (auto& list : on_vane_) list.clear();
  for (int r = 0; r < ranges; ++r) {
    const ThreadPart& part = parts_[r];
    for (std::size_t v = 0; v < on_vane_.size(); ++v)
      on_vane_[v].insert(on_vane_[v].end(), part.on_vane[v].begin(), part.on_vane[v].end());
    left_count_ += part.newly_left;
    for (int kind = 0; kind < kContactKinds; ++kind) tally_.kind[kind] += part.energy[kind];
    max_overlap_ = std::max(max_overlap_, part.max_overlap);
  }
  for (int r = 0; r < ranges; ++r)
    if (parts_[r].bad_bead >= 0) blow_up(parts_[r].bad_bead, parts_[r].bad_what);
}

// The candidates of the ranges' passes, in the order of the ranges (so in increasing order).
void Simulation::gather_vane_candidates() {
  VaneCandidates& vc = vane_candidates_;
  for (auto& list : vc.near) list.clear();
  vc.edge.clear();
  double axis_distance2 = 0.0;
  for (const ThreadPart& part : parts_) {
    axis_distance2 = std::max(axis_distance2, part.axis_distance2);
    for (std::size_t v = 0; v < vc.near.size(); ++v)
      vc.near[v].insert(vc.near[v].end(), part.near_candidates[v].begin(), part.near_candidates[v].end());
    vc.edge.insert(vc.edge.end(), part.edge_candidates.begin(), part.edge_candidates.end());
  }
  vc.axis_distance = std::sqrt(axis_distance2) * (1.0 + 1e-12);  // (rounded up)
}

// In three loops: the listed pairs that touch are picked out first (a short loop over all of
// them, without a branch: most listed pairs do not touch), then the touching pairs' geometry,
// then their law and forces; then the partial steps of the contacts that began in this step.
//
// The kinematics of a contact (contact_law.hpp): at the evaluation, time t, the positions are
// x(t), the beads' velocities and spins those of the half step before, v(t - dt/2) (Velocity
// Verlet's), and the predicted velocities vp ~ v(t). The dashpot sees the overlap rate from vp at
// t; the spring the slip of the contact point at t - dt/2, with the line of centres of then,
// n_mid = n - h dn/dt (h = dt/2, dn/dt = (dv - (dv.n) n) / r, to second order without a square
// root): the contact point's relative velocity u = dv - R (w_i + w_j) x n_mid, its part in the
// plane normal to n_mid, carried into the plane normal to n; to second order in h that is
// u - (u.n) n + h (u.n) dn/dt.
void Simulation::pair_forces(int first, int last, ThreadPart& part) {
  const double R = p_.radius, contact2 = 4.0 * R * R, dt = d_.dt, h = 0.5 * dt;
  const bool initial = steps_ == 0;  // the state given at t = 0: its contacts were always on
  const Vec3* __restrict x = beads_.position.data();
  const Vec3* __restrict v = beads_.velocity.data();
  const Vec3* __restrict w = beads_.spin.data();
  const Vec3* __restrict vp = predicted_velocity_.data();
  Vec3* __restrict force = force_.data();
  Vec3* __restrict torque = torque_.data();
  const BeadPair* __restrict pairs = neighbours_.pairs().data();
  std::int32_t* __restrict touched = neighbours_.touching().data();  // [pair]: touched at the last evaluation
  PairHistory* __restrict history = neighbours_.history().data();   // [pair]
  const int begin = neighbours_.first_pair(first), end = neighbours_.first_pair(last);
  part.touching_pairs.resize(static_cast<std::size_t>(end - begin));
  int* __restrict picked = part.touching_pairs.data();  // the listed pairs that touch now
  int count = 0;
  for (int q = begin; q < end; ++q) {
    const BeadPair pair = pairs[q];
    const int touches = (x[pair.i] - x[pair.j]).squaredNorm() < contact2;
    picked[count] = q;
    count += touches;
    // (one rarely taken branch on the contact having opened, not a branch on whether the pair
    // touches, which is as unpredictable as the pairs' order is and stalls the loop's loads)
    if (touched[q] > touches) release_pair(q, part);
  }
  // The touching pairs in two loops, each with a shorter chain of square roots and divisions per
  // pair than the whole contact has, so that the processor overlaps several pairs: first the
  // contact's geometry and its spring carried into the new contact plane, then the contact law.
  double max_overlap = part.max_overlap, damping_power_before = 0.0;
  ContactEnergies& energy = part.energy[kBeadBead];
  std::vector<ContactState>& states = part.pair_states;
  states.resize(static_cast<std::size_t>(count));
  ContactState* __restrict state = states.data();
  part.pair_sliding.resize(static_cast<std::size_t>(count));
  part.pair_count = count;
  std::int32_t* __restrict sliding = part.pair_sliding.data();
  std::int32_t* __restrict kinks = scratch_room(part.pair_kinks, count);
  int kink_count = 0;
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
    const Vec3 dv = v[i] - v[j], dvp = vp[i] - vp[j];
    const Vec3 turn = (dv - dv.dot(n) * n) * (1.0 / r);  // dn/dt
    const Vec3 u = dv - R * (w[i] + w[j]).cross(n - h * turn);
    const Vec3 slip_rate = u + u.dot(n) * (h * turn - n);
    double in_contact = dt;  // s, the part of the step in contact
    Vec3 spring = Vec3::Zero();
    if (touched[q]) {
      spring = carry_spring_to_plane(history[q].spring, n);
      kinks[kink_count] = s;  // stuck at the last evaluation: it may slide now (picked out without a branch)
      kink_count += history[q].sliding == 0;
      // the dashpot's power at the last evaluation, on the overlap rate of then: the velocities
      // 2 v - vp, the line of centres n - dt dn/dt
      damping_power_before += history[q].damping_force * -(2.0 * dv - dvp).dot(n - dt * turn);
    } else if (initial) {
      in_contact = 0.0;
    } else {  // began touching in this step: where the gap, linear in time, closed
      const double gap_before = std::sqrt((d - dt * dv).squaredNorm()) - 2.0 * R;
      in_contact = gap_before > 0.0 ? dt * overlap / (gap_before + overlap) : dt;
      part.pair_onsets.push_back(s);
      part.onset_times.push_back(in_contact);
    }
    state[s] = {overlap, n, -dvp.dot(n), slip_rate * in_contact, spring};
  }
  // (the sums in locals: through `energy`, they would be stored and loaded again at every pair,
  // as the compiler cannot tell them from what push_back may change)
  double friction = 0.0, damping_power = 0.0, elastic = 0.0;
  for (int s = 0; s < count; ++s) {
    const int q = picked[s];
    const int i = pairs[q].i, j = pairs[q].j;
    const Vec3& n = state[s].normal;
    const ContactForce c = contact_force(pair_law_, state[s]);
    history[q] = {c.spring, c.damping_force, c.sliding};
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
    friction += c.friction_loss;
    damping_power += c.damping_power;
    elastic += c.elastic_energy;
    sliding[s] = c.sliding;  // the contact's record (for_each_pair_contact)
  }
  // The pairs stuck at the last evaluation and sliding now: the impulse their springs' kink adds
  // (partial_step.hpp), and its work on the slip, lost by friction.
  for (int k = 0; k < kink_count; ++k) {
    const int s = kinks[k];
    if (!sliding[s]) continue;
    const int q = picked[s];
    const int i = pairs[q].i, j = pairs[q].j;
    const PairHistory& now = history[q];
    const double limit = coulomb_limit(pair_law_, pair_law_.kn * state[s].overlap + now.damping_force);
    const Vec3 impulse = stick_to_slip_impulse(pair_law_, state[s].spring, state[s].slip, dt,
                                               spring_force(pair_law_, now.spring), limit);
    const Vec3 angular = -R * state[s].normal.cross(impulse);
    part.impulses.push_back({i, impulse, angular});
    part.impulses.push_back({j, -impulse, angular});
    friction -= impulse.dot(state[s].slip) / dt;
  }
  // The contacts that began in this step: at the instant they did, the force was the dashpot's
  // alone, on the approach rate of the half step (the one before the contact acted).
  for (std::size_t o = 0; o < part.pair_onsets.size(); ++o) {
    const int s = part.pair_onsets[o];
    const int q = picked[s];
    const int i = pairs[q].i, j = pairs[q].j;
    const Vec3& n = state[s].normal;
    const PairHistory& now = history[q];
    const double normal = pair_law_.kn * state[s].overlap + now.damping_force;
    const double rate_at_onset = -(v[i] - v[j]).dot(n);
    const double normal_at_onset = normal_force(pair_law_, 0.0, rate_at_onset);
    const double in_contact = part.onset_times[o];
    const Vec3 tangential = spring_force(pair_law_, now.spring);
    Vec3 impulse = partial_step_correction(in_contact, Vec3(normal_at_onset * n), Vec3(normal * n + tangential), h);
    if (sliding[s]) {  // its spring reached the Coulomb limit inside the part in contact
      const Vec3 kink = stick_to_slip_impulse(pair_law_, Vec3::Zero(), state[s].slip, in_contact, tangential,
                                              coulomb_limit(pair_law_, normal));
      energy.friction -= kink.dot(state[s].slip) / in_contact;
      impulse += kink;
    }
    const Vec3 angular = -R * n.cross(impulse);
    part.impulses.push_back({i, impulse, angular});
    part.impulses.push_back({j, -impulse, angular});
    energy.damping += partial_step_correction(in_contact, normal_at_onset * rate_at_onset,
                                              now.damping_force * state[s].overlap_rate, h);
  }
  energy.friction += friction;
  energy.damping_power += damping_power;
  energy.elastic += elastic;
  energy.damping_power_before += damping_power_before;
  part.max_overlap = max_overlap;
}

// Pair q was touching at the last evaluation and is not now: its overlap, linear in time, ended
// `fraction` of the way through the step (the positions of then are x - dt v). The force of then,
// F_m, was kicked for half a step; the impulse is that of the part of the step in contact, from
// F_m to the dashpot's pull at zero overlap. The spring is let go: its energy, and the work its
// force did on the slip until the contact ended, are lost by friction.
void Simulation::release_pair(int q, ThreadPart& part) {
  const double R = p_.radius, dt = d_.dt, h = 0.5 * dt;
  const BeadPair pair = neighbours_.pairs()[q];
  const int i = pair.i, j = pair.j;
  PairHistory& before = neighbours_.history()[q];
  const Vec3 d = beads_.position[i] - beads_.position[j];
  const Vec3 dv = beads_.velocity[i] - beads_.velocity[j];
  const Vec3 dv_before = 2.0 * dv - (predicted_velocity_[i] - predicted_velocity_[j]);  // at the last evaluation
  const Vec3 d_before = d - dt * dv;
  const double r_before = std::sqrt(d_before.squaredNorm());
  const Vec3 n = d_before * (1.0 / r_before);
  const double overlap_before = 2.0 * R - r_before, gap = std::sqrt(d.squaredNorm()) - 2.0 * R;
  const double in_contact = overlap_before > 0.0 ? dt * overlap_before / (overlap_before + gap) : 0.0;
  const Vec3 tangential_before = spring_force(pair_law_, before.spring);
  const double normal_before = pair_law_.kn * std::max(overlap_before, 0.0) + before.damping_force;
  const double damping_power_before = before.damping_force * -dv_before.dot(n);
  const double rate_at_release = -dv.dot(n);
  const double normal_at_release = normal_force(pair_law_, 0.0, rate_at_release);
  const Vec3 u = dv - R * (beads_.spin[i] + beads_.spin[j]).cross(n);
  const Vec3 slip_rate = u - u.dot(n) * n;
  const Vec3 tangential_at_release = released_tangential(pair_law_, n, rate_at_release, slip_rate * in_contact, before.spring);
  const Vec3 impulse = partial_step_correction(in_contact, Vec3(normal_at_release * n + tangential_at_release),
                                               Vec3(normal_before * n + tangential_before), h);
  const Vec3 angular = -R * n.cross(impulse);
  part.impulses.push_back({i, impulse, angular});
  part.impulses.push_back({j, -impulse, angular});
  ContactEnergies& energy = part.energy[kBeadBead];
  energy.damping_power_before += damping_power_before;
  energy.damping += partial_step_correction(in_contact, normal_at_release * rate_at_release, damping_power_before, h);
  energy.friction += spring_energy(pair_law_, before.spring) -
                     0.5 * in_contact * (tangential_before + tangential_at_release).dot(slip_rate);
  before = PairHistory{};
  neighbours_.touching()[q] = 0;
}

// A bead against a plane turning with the vanes (a vane or the disc), in two parts, so that the
// vanes' contacts go through each in a loop of its own, as the pairs do (pair_forces): the
// contact's geometry and kinematics, then its law, forces and record. The record is in the
// plane's turning frame, so that the spring turns with the plane (the paper's rotation matrix).
// The kinematics as for the pairs: the dashpot on the predicted velocity at t, the slip at
// t - dt/2, with the plane and the contact point of then (the plane's normal turned back by
// Omega dt/2 about z, to second order; its slip carried into the plane of now as for the pairs,
// dn/dt = Omega z x n). The walls turn about z: the wall's velocity at a point c of the plane is
// Omega z x c, whose normal part, Omega (z x c).n = -Omega c.(z x n), is -Omega x.(z x n) for
// every c on the normal through the bead's centre x.
Simulation::WallGeometry Simulation::wall_geometry(int k, const WallPlane& plane, const WallContact& wc,
                                                   const Crossing& onset, ThreadPart& part, const char* what) {
  const double R = p_.radius, dt = d_.dt, h = 0.5 * dt, omega = vane_.omega;
  const Vec3& n = plane.normal;
  const Vec3& n_mid = plane.normal_mid;
  const Vec3& x = beads_.position[k];
  const Vec3& v = beads_.velocity[k];
  const Vec3& vp = predicted_velocity_[k];
  const double distance = x.dot(n) - plane.offset;
  const double overlap = R - distance;
  if (overlap > part.max_overlap) {
    part.max_overlap = overlap;
    if (overlap > blow_up_overlap_) part.fail(k, std::string("overlaps ") + what);
  }
  WallGeometry g;
  g.bead = k;
  const Vec3 contact = x - distance * n;
  g.wall_velocity = Vec3(-omega * contact.y(), omega * contact.x(), 0.0);
  const Vec3 x_mid = x - h * v;
  const Vec3 contact_mid = x_mid - (x_mid.dot(n_mid) - plane.offset) * n_mid;
  const Vec3 u = v - R * beads_.spin[k].cross(n_mid) - Vec3(-omega * contact_mid.y(), omega * contact_mid.x(), 0.0);
  const Vec3 slip_rate = u + u.dot(n) * ((h * omega) * plane.z_cross_normal - n);
  g.began_at = onset.fraction;
  g.natural_onset = onset.margin == 0;
  g.in_contact = steps_ == 0 ? 0.0 : g.began_at >= 0.0 ? (1.0 - g.began_at) * dt : dt;
  g.rate_at_onset = -v.dot(n) - omega * x_mid.dot(plane.z_cross_normal_mid);
  if (wc.touching) {  // the dashpot's power at the last evaluation, on the overlap rate of then
    const Vec3 n_before = 2.0 * n_mid - n, z_cross_n_before = 2.0 * plane.z_cross_normal_mid - plane.z_cross_normal;
    g.damping_power_before = wc.damping_force * (-(2.0 * v - vp).dot(n_before) - omega * (x - dt * v).dot(z_cross_n_before));
  }
  const Vec3 spring = wc.touching ? plane.frame.to_lab(wc.spring) : Vec3::Zero();
  g.state = {overlap, n, -vp.dot(n) - omega * x.dot(plane.z_cross_normal), slip_rate * g.in_contact, spring};
  return g;
}

void Simulation::wall_law(const WallGeometry& g, const WallPlane& plane, const ContactParams& law, ContactKind kind,
                          WallContact& wc, ThreadPart& part) {
  const double R = p_.radius;
  const int k = g.bead;
  const Vec3& n = g.state.normal;
  const ContactForce c = contact_force(law, g.state);
  force_[k] += c.force;
  torque_[k] += -R * n.cross(c.force);
  ContactEnergies& energy = part.energy[kind];
  energy.damping_power_before += g.damping_power_before;
  energy.wall_power += c.force.dot(g.wall_velocity);
  energy.friction += c.friction_loss;
  energy.damping_power += c.damping_power;
  energy.elastic += c.elastic_energy;
  if (g.began_at >= 0.0 && steps_ > 0) {
    wall_onset(g, law, c, part, energy);
  } else if (c.sliding && wc.touching && wc.tangential < coulomb_limit(law, wc.normal)) {
    // stuck at the last evaluation, sliding now (partial_step.hpp)
    const Vec3 impulse = stick_to_slip_impulse(law, g.state.spring, g.state.slip, d_.dt, spring_force(law, c.spring),
                                               c.tangential);
    part.impulses.push_back({k, impulse, -R * n.cross(impulse)});
    energy.wall_work += impulse.dot(g.wall_velocity);
    energy.friction -= impulse.dot(g.state.slip) / d_.dt;
  }
  wc.touching = true;
  wc.normal = c.normal;
  wc.tangential = c.tangential;
  wc.damping_force = c.damping_force;
  wc.damping_power = c.damping_power;
  wc.spring = plane.frame.to_local(c.spring);
}

// The partial step of a wall contact that began in this step (partial_step.hpp): at the instant
// of a natural onset the force was the dashpot's alone, on the approach rate of the half step
// (before the contact acted); across an edge, the force was already on.
void Simulation::wall_onset(const WallGeometry& g, const ContactParams& law, const ContactForce& c, ThreadPart& part,
                            ContactEnergies& energy) {
  const double h = 0.5 * d_.dt;
  const bool natural = g.natural_onset;
  const Vec3& n = g.state.normal;
  const double normal_at_onset = natural ? normal_force(law, 0.0, g.rate_at_onset) : 0.0;
  const Vec3 force_at_onset = natural ? Vec3(normal_at_onset * n) : c.force;
  const double power_at_onset = natural ? normal_at_onset * g.rate_at_onset : c.damping_power;
  Vec3 impulse = partial_step_correction(g.in_contact, force_at_onset, c.force, h);
  if (natural && c.sliding && g.in_contact > 0.0) {  // its spring reached the Coulomb limit inside the part in contact
    const Vec3 kink = stick_to_slip_impulse(law, Vec3::Zero(), g.state.slip, g.in_contact, spring_force(law, c.spring),
                                            c.tangential);
    energy.friction -= kink.dot(g.state.slip) / g.in_contact;
    impulse += kink;
  }
  part.impulses.push_back({g.bead, impulse, -p_.radius * n.cross(impulse)});
  energy.damping += partial_step_correction(g.in_contact, power_at_onset, c.damping_power, h);
  energy.wall_work += impulse.dot(g.wall_velocity);
}

// As release_pair, for a wall. A natural release (the overlap ended) ends on the dashpot's pull;
// at an edge the force was on until the instant the bead crossed it, and the energy the springs
// held then is lost: the normal spring's with the dashpots', the tangential one's by friction.
void Simulation::release_wall(int k, const WallPlane& plane_before, const ContactParams& law, ContactKind kind,
                              WallContact& wc, ThreadPart& part, double fraction, bool natural) {
  const double R = p_.radius, dt = d_.dt, h = 0.5 * dt, in_contact = fraction * dt;
  const Vec3& n = plane_before.normal;
  const Vec3& v = beads_.velocity[k];
  const Vec3 x_before = beads_.position[k] - dt * v;
  const double distance_before = x_before.dot(n) - plane_before.offset;
  const Vec3 wall_before = vane_.velocity_at(x_before - distance_before * n);
  const double rate_before = -(2.0 * v - predicted_velocity_[k] - wall_before).dot(n);  // at the last evaluation
  const Vec3 x_mid = x_before + h * v;
  const Vec3 wall_velocity = vane_.velocity_at(x_mid - (x_mid.dot(n) - plane_before.offset) * n);
  const Vec3 tangential_before = plane_before.frame.to_lab(spring_force(law, wc.spring));
  const Vec3 force_before = wc.normal * n + tangential_before;
  const Vec3 u = v - R * beads_.spin[k].cross(n) - wall_velocity;
  const double rate = -u.dot(n);
  const Vec3 slip_rate = u + rate * n;
  const double normal_at_release = natural ? normal_force(law, 0.0, rate) : wc.normal;
  const Vec3 tangential_at_release =
      natural ? released_tangential(law, n, rate, slip_rate * in_contact, plane_before.frame.to_lab(wc.spring))
              : tangential_before;
  const Vec3 force_at_release = natural ? Vec3(normal_at_release * n + tangential_at_release) : force_before;
  const double power_at_release = natural ? normal_at_release * rate : wc.damping_power;
  const Vec3 impulse = partial_step_correction(in_contact, force_at_release, force_before, h);
  part.impulses.push_back({k, impulse, -R * n.cross(impulse)});
  ContactEnergies& energy = part.energy[kind];
  energy.damping_power_before += wc.damping_force * rate_before;
  energy.damping += partial_step_correction(in_contact, power_at_release, wc.damping_power, h);
  energy.wall_work += impulse.dot(wall_velocity);
  energy.friction += spring_energy(law, wc.spring) -
                     0.5 * in_contact * (tangential_before + tangential_at_release).dot(slip_rate);
  if (!natural) {  // the normal spring, cut at the edge
    const double overlap = std::max(0.0, R - distance_before + in_contact * rate);
    energy.damping += 0.5 * law.kn * overlap * overlap;
  }
  wc = WallContact{};
}

// Only the beads within R of a vane's plane, on its pushing side, are looked at further; the
// contacts that opened are those of the last evaluation's list that are not in this one. A bead
// beyond the vanes (Vane::beyond) has left them for good and touches none.
//
// Which beads are within R of a plane, and which have just gone beyond the vanes, is found among
// the candidates of the last pass over all beads (VaneCandidates), or in a pass. At a pass, the
// candidates are the beads not yet gone whose distance to a plane is within the slack s of
// [0, R), or whose distance to the vanes' edges is under s: until the bound on how far those
// distances moved since reaches s, no other bead can be near a plane or beyond the edges, and
// the beads found are the same as in a pass.
void Simulation::vane_forces(int first, int last, ThreadPart& part) {
  const double R = p_.radius, dt = d_.dt;
  const bool initial = steps_ == 0;
  const int count = vane_.count;
  const Vec3* __restrict x = beads_.position.data();
  const Vec3* __restrict vel = beads_.velocity.data();
  const char* __restrict left = left_.data();
  // Every condition of touching vane v at x (local position q): the rectangle's and staying on.
  auto margins = [&](const Vec3& q, const Vec3& x_lab) {
    const auto touch = vane_.touch_margins(q, R);
    const auto stay = vane_.stay_margins(x_lab);
    return std::array<double, 8>{touch[0], touch[1], touch[2], touch[3], touch[4], stay[0], stay[1], stay[2]};
  };
  const VaneCandidates& vc = vane_candidates_;
  const double slack = vane_candidate_slack_ * R + kVaneCandidateMargin;
  // The candidates of the last pass in [first, last).
  auto in_range = [&](const std::vector<int>& list) {
    const auto b = std::lower_bound(list.begin(), list.end(), first);
    return std::make_pair(b, std::lower_bound(b, list.end(), last));
  };
  int* __restrict gone = scratch_room(part.leaving, last - first);
  int gone_count = 0;
  // The beads that have just left the vanes (beyond: | rather than ||, no branch, as below).
  if (vc.pass) {
    std::vector<int>& edge = part.edge_candidates;
    edge.resize(static_cast<std::size_t>(last - first));
    int* __restrict candidate = edge.data();
    int candidates = 0;
    double axis_distance2 = 0.0;
    const double length2 = vane_.length * vane_.length, z_low = vane_.z_min * vane_.cos_pitch,
                 z_high = vane_.z_max * vane_.cos_pitch;
    for (int k = first; k < last; ++k) {
      gone[gone_count] = k;
      gone_count += !left[k] & vane_.beyond(x[k]);
      // (within s of the tips' radius, rho > L - s, without a square root: L^2 - rho^2 <
      // s (2 L + s), which takes in a few beads more)
      const double rho2 = x[k].x() * x[k].x() + x[k].y() * x[k].y();
      candidate[candidates] = k;
      candidates += (!left[k]) & ((length2 - rho2 < slack * (2.0 * vane_.length + slack)) |
                                  (x[k].z() - z_low < slack) | (z_high - x[k].z() < slack));
      axis_distance2 = std::max(axis_distance2, left[k] ? 0.0 : rho2);
    }
    edge.resize(static_cast<std::size_t>(candidates));
    part.axis_distance2 = axis_distance2;
  } else {
    const auto [b, e] = in_range(vc.edge);
    for (auto c = b; c != e; ++c) {
      gone[gone_count] = *c;
      gone_count += !left[*c] & vane_.beyond(x[*c]);
    }
  }
  for (int v = 0; v < count; ++v) {
    const TurningFrame blade = vane_.blade(v, time_), blade_before = vane_.blade(v, time_ - dt);
    const WallPlane plane = turning_plane(blade, 0.0);
    std::vector<int>& now = part.on_vane[v];
    // The beads near the plane picked out first, without a branch (which would often be
    // mispredicted: near and far beads alternate).
    int* __restrict picked = scratch_room(part.near_vane, last - first);
    int near_count = 0;
    if (vc.pass) {
      std::vector<int>& near_candidates = part.near_candidates[v];
      near_candidates.resize(static_cast<std::size_t>(last - first));
      int* __restrict candidate = near_candidates.data();
      int candidates = 0;
      for (int k = first; k < last; ++k) {
        const double distance = x[k].dot(blade.normal);
        picked[near_count] = k;
        near_count += (distance >= 0.0) & (distance < R) & !left[k];
        candidate[candidates] = k;
        candidates += (distance >= -slack) & (distance < R + slack) & !left[k];
      }
      near_candidates.resize(static_cast<std::size_t>(candidates));
    } else {
      const auto [b, e] = in_range(vc.near[v]);
      for (auto c = b; c != e; ++c) {
        const double distance = x[*c].dot(blade.normal);
        picked[near_count] = *c;
        near_count += (distance >= 0.0) & (distance < R) & !left[*c];
      }
    }
    // The beads touching the vane: their contacts' geometry, then their law (wall_geometry).
    std::vector<WallGeometry>& touching = part.wall_geometry;
    touching.clear();
    for (int s = 0; s < near_count; ++s) {
      const int k = picked[s];
      const Vec3 q = blade.to_local(x[k]);
      if (!vane_.touches(q, R) || vane_.beyond(x[k])) continue;
      WallContact& wc = wall_[static_cast<std::size_t>(k) * count + v];
      Crossing onset{-1.0, 0};
      if (!wc.touching && !initial) {
        const Vec3 x_before = x[k] - dt * vel[k];
        onset = began(margins(blade_before.to_local(x_before), x_before), margins(q, x[k]));
      }
      touching.push_back(wall_geometry(k, plane, wc, onset, part, "a vane"));
      now.push_back(k);
    }
    for (const WallGeometry& g : touching)
      wall_law(g, plane, wall_law_, kBeadVane, wall_[static_cast<std::size_t>(g.bead) * count + v], part);
    // Both lists are in increasing order: the beads of [first, last) in the last one and not in
    // this one lost their contact.
    const std::vector<int>& before = on_vane_[v];
    auto b = std::lower_bound(before.begin(), before.end(), first);
    const auto b_end = std::lower_bound(b, before.end(), last);
    const WallPlane plane_before = turning_plane(blade_before, 0.0);
    for (auto c = now.begin(); b != b_end; ++b) {
      while (c != now.end() && *c < *b) ++c;
      if (c != now.end() && *c == *b) continue;
      const int k = *b;
      const Vec3 x_before = x[k] - dt * vel[k];
      const Crossing end = ended(margins(blade_before.to_local(x_before), x_before), margins(blade.to_local(x[k]), x[k]));
      release_wall(k, plane_before, wall_law_, kBeadVane, wall_[static_cast<std::size_t>(k) * count + v], part,
                   end.fraction, end.margin == 0);
    }
  }
  for (int s = 0; s < gone_count; ++s) left_[part.leaving[s]] = 1;  // beyond the vanes for good
  part.newly_left += gone_count;
}

void Simulation::disc_forces(int first, int last, ThreadPart& part) {
  const double R = p_.radius, dt = d_.dt;
  const bool initial = steps_ == 0;
  const TurningFrame frame = vane_.frame(time_), frame_before = vane_.frame(time_ - dt);
  const WallPlane plane = turning_plane(frame, disc_.z, frame.up),
                  plane_before = turning_plane(frame_before, disc_.z, frame.up);
  for (int k = first; k < last; ++k) {
    WallContact& wc = disc_contact_[k];
    const Vec3& x = beads_.position[k];
    const Vec3 x_before = x - dt * beads_.velocity[k];
    if (!disc_.touches(x, R)) {
      if (wc.touching) {
        const Crossing end = ended(disc_.touch_margins(x_before, R), disc_.touch_margins(x, R));
        release_wall(k, plane_before, disc_law_, kBeadDisc, wc, part, end.fraction, end.margin == 0);
      }
      continue;
    }
    Crossing onset{-1.0, 0};
    if (!wc.touching && !initial) onset = began(disc_.touch_margins(x_before, R), disc_.touch_margins(x, R));
    wall_law(wall_geometry(k, plane, wc, onset, part, "the disc"), plane, disc_law_, kBeadDisc, wc, part);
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

// The checkpoint's part of the simulation (simulation.hpp says what is in it).
void Simulation::save_state(StateWriter& out) const {
  out.value(static_cast<std::uint64_t>(beads_.size()));
  out.value(static_cast<std::int64_t>(vane_.count));
  checkpoint_fields(*this, out);
}

void Simulation::restore_state(StateReader& in) {
  const std::size_t n = beads_.size();
  if (in.value<std::uint64_t>() != n) throw std::runtime_error("the state is of another number of beads");
  if (in.value<std::int64_t>() != vane_.count) throw std::runtime_error("the state is of another number of vanes");
  checkpoint_fields(*this, in);
  // vane_forces' candidates are not in the state: the next evaluation makes a pass over all beads
  // (whose result is the same as the candidates' would have been: VaneCandidates)
  vane_candidates_.moved_since_pass = std::numeric_limits<double>::infinity();
}

template <class Self, class Io>
void Simulation::checkpoint_fields(Self& s, Io& io) {
  const std::size_t n = s.beads_.size();
  io.value(s.steps_);
  io.value(s.time_);
  io.value(s.max_overlap_);
  io.value(s.left_count_);
  io.array_of(s.beads_.position, n, "positions");
  io.array_of(s.beads_.velocity, n, "velocities");
  io.array_of(s.beads_.spin, n, "spins");
  io.array_of(s.force_, n, "forces");
  io.array_of(s.torque_, n, "torques");
  io.array_of(s.predicted_velocity_, n, "predicted velocities");
  io.array_of(s.wall_, n * static_cast<std::size_t>(s.vane_.count), "vane contacts");
  io.array_of(s.disc_contact_, n, "disc contacts");
  io.array_of(s.left_, n, "left flags");
  for (auto& list : s.on_vane_) io.array(list);
  io.array(s.range_start_);
  io.value(s.tally_);
  NeighbourList::checkpoint_fields(s.neighbours_, io);
}

Beads Simulation::beads_in_state(StateReader in) {
  const auto n = in.value<std::uint64_t>();
  in.value<std::int64_t>();  // the vane count, steps, time, largest overlap, left count
  in.value<long long>();
  in.value<double>();
  in.value<double>();
  in.value<long long>();
  Beads b;
  in.array_of(b.position, static_cast<std::size_t>(n), "positions");
  in.array_of(b.velocity, static_cast<std::size_t>(n), "velocities");
  in.array_of(b.spin, static_cast<std::size_t>(n), "spins");
  return b;
}

}  // namespace vanedem

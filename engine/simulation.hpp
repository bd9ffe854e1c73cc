#pragma once
// One simulation: the beads, the vane, the forces between them and the time stepping. It is given
// the physics' parameters only (PhysicsParams); the measurements (probe.hpp, energy.hpp,
// recorder.hpp) read what it exposes after each step, the contacts' records included, and never
// change it.
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "beads.hpp"
#include "contact_law.hpp"
#include "neighbour_list.hpp"
#include "params.hpp"
#include "partial_step.hpp"
#include "vane.hpp"

namespace vanedem {

// A bead's contact with a vane (or the disc) at the last force evaluation.
struct WallContact {
  bool touching = false;
  double normal = 0.0;      // N, signed normal force
  double tangential = 0.0;  // N, |T|
  double damping_force = 0.0;  // N, the dashpot's part of the normal force
  double damping_power = 0.0;  // W, its power on the predicted overlap rate
  Vec3 spring{0, 0, 0};     // m, tangential spring in the components of the plane's turning frame
                            // (its force: spring_force, contact_law.hpp)
};

// The kinds of contact, for the energy ledger.
enum ContactKind : int { kBeadBead = 0, kBeadVane = 1, kBeadDisc = 2 };
inline constexpr int kContactKinds = 3;

// What the contacts of one kind did at one force evaluation, for the energy ledger (SPEC §4).
// Powers (W) are values at an evaluation, which the ledger integrates in time by the
// trapezoidal rule (as Velocity Verlet's kicks apply the forces); energies (J) are whole amounts,
// added as they are.
//
// The dashpots' loss is the work of their forces on the overlap rates the beads really had at the
// evaluation: the velocities at t, v(t) = 2 v(t + dt/2) - vp(t + dt), are known only at the next
// evaluation, so that the power of one evaluation is given at the next (damping_power_before).
// The power on the predicted overlap rate (damping_power, off by O(dt^2) of a collision's energy
// at every step, a second-order error with a large constant) serves only the half kick since the
// last evaluation.
struct ContactEnergies {
  double friction = 0.0;       // J: Coulomb sliding since the last evaluation, and the energy of
                               // the springs let go when contacts opened
  double damping_power = 0.0;  // W: the dashpots' power now, on the predicted overlap rates
  double damping_power_before = 0.0;  // W: the dashpots' power at the last evaluation, on the
                                      // overlap rates of then
  double damping = 0.0;        // J: the dashpots' work of the partial steps of contacts that began
                               // or ended (partial_step.hpp), and the normal spring's energy of
                               // contacts cut by a wall's edge
  double elastic = 0.0;        // J: held in the springs now
  double wall_power = 0.0;     // W: power of the walls (vanes, disc) on the beads, F.(Omega x r_c), now
  double wall_work = 0.0;      // J: the walls' work of the partial steps
  ContactEnergies& operator+=(const ContactEnergies& o) {
    friction += o.friction;
    damping_power += o.damping_power;
    damping_power_before += o.damping_power_before;
    damping += o.damping;
    elastic += o.elastic;
    wall_power += o.wall_power;
    wall_work += o.wall_work;
    return *this;
  }
};

// What one force evaluation produced besides the forces.
struct StepTally {
  ContactEnergies kind[kContactKinds];  // [ContactKind]
};

// The run blew up: NaN, or an overlap over kBlowUpOverlap of R (simulation.cpp).
class BlowUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  // threads: of the force loop (1 to kMaxThreads, threads.hpp); the results depend on it only
  // through the order in which forces are summed.
  Simulation(const PhysicsParams& params, Beads beads, int threads = 1);

  void step();  // advance by one time step

  double time() const { return time_; }
  long long steps() const { return steps_; }
  const PhysicsParams& params() const { return p_; }
  const Derived& derived() const { return d_; }
  const Vec3& weight() const { return weight_; }  // N, one bead's m g
  const Vane& vane() const { return vane_; }
  const Disc& disc() const { return disc_; }
  const Beads& beads() const { return beads_; }
  // Bead k's contact with vane v (vane 0 defines the vane frame and holds the probe).
  const WallContact& vane_contact(std::size_t k, int v = 0) const { return wall_[k * vane_.count + v]; }
  bool touches_a_vane(std::size_t k) const {
    for (int v = 0; v < vane_.count; ++v)
      if (wall_[k * vane_.count + v].touching) return true;
    return false;
  }
  const WallContact& disc_contact(std::size_t k) const { return disc_contact_[k]; }
  const std::vector<char>& left_vane() const { return left_; }
  long long left_count() const { return left_count_; }  // beads that have left the vanes
  // The beads touching vane 0 at the last force evaluation, in increasing order.
  const std::vector<int>& beads_on_vane0() const { return on_vane_[0]; }
  const StepTally& tally() const { return tally_; }
  // The bead-bead contacts of the last force evaluation: f(q, sliding) for every listed pair q
  // (an index into neighbours().pairs()) that touched, sliding if at the Coulomb limit, in the
  // order of the force loop. (A template: no call through a pointer per contact.)
  template <class F>
  void for_each_pair_contact(F&& f) const {
    for (const ThreadPart& part : parts_)
      for (int s = 0; s < part.pair_count; ++s) f(part.touching_pairs[s], part.pair_sliding[s] != 0);
  }
  const NeighbourList& neighbours() const { return neighbours_; }
  // How far, in bead radii, the distances to the vanes' planes and edges may move between two of
  // vane_forces' passes over all beads (VaneCandidates): a speed setting with no effect on the
  // results (0: a pass at every evaluation; tests/cpp/test_determinism.cpp shows both the same).
  void set_vane_candidate_slack(double radii) { vane_candidate_slack_ = radii; }
  double max_overlap() const { return max_overlap_; }  // m, largest overlap seen so far
  int threads() const { return threads_; }

  // The simulation's part of a checkpoint (state_io.hpp): everything the next step depends on
  // beyond the parameters (the beads, the forces of the last evaluation, every contact's record,
  // the neighbour list, the step count). restore_state continues a simulation made with the
  // same parameters and bead count as the one saved; the next step is then the one the saved
  // simulation would have taken, bit for bit. (The threads' scratch is not in it: every force
  // evaluation fills it afresh.)
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);
  // The beads of a saved state (to make the simulation that restore_state then continues).
  static Beads beads_in_state(StateReader in);

 private:
  // What one thread of the force loop sums on its own: energies (J), the largest overlap (m),
  // the forces on beads of later threads' ranges, and the first blow-up it met (thrown once the
  // threads are done); and the records of its touching pairs (for_each_pair_contact).
  // A plane turning with the vanes (a vane or the disc) at the evaluation: its frame, normal and
  // offset (a bead at x is x.normal - offset from it), and its normal half a step before; z x
  // normal at both times (the walls' velocities, wall_geometry).
  struct WallPlane {
    const TurningFrame& frame;
    Vec3 normal, normal_mid;
    Vec3 z_cross_normal, z_cross_normal_mid;
    double offset;  // m
  };
  // The plane of a turning frame with the given normal (by default the frame's own: a vane's).
  WallPlane turning_plane(const TurningFrame& frame, double offset, const Vec3& normal) const;
  WallPlane turning_plane(const TurningFrame& frame, double offset) const {
    return turning_plane(frame, offset, frame.normal);
  }
  // A bead's contact with a wall at this evaluation, before its law: the law's input, the wall's
  // velocity at the contact point (m/s), the part of the step it lasted (s), and for a contact
  // that began in this step (began_at >= 0, the part of the step before it did) the approach
  // rate at that instant (m/s) and whether it began where the overlap did (natural_onset).
  struct WallGeometry {
    int bead;
    ContactState state;
    Vec3 wall_velocity;
    double in_contact, began_at, rate_at_onset;
    double damping_power_before = 0.0;  // W, the contact's dashpot at the last evaluation
    bool natural_onset = true;
  };
  struct Deferred {
    int bead;
    Vec3 force, torque;
  };
  // A contact's correction for the part of a step it lasted (partial_step.hpp): an impulse (N s)
  // and an angular impulse (N m s) on a bead, added to its velocity and spin with the step's
  // closing half kick.
  struct Impulse {
    int bead;
    Vec3 linear, angular;
  };
  struct ThreadPart {
    ContactEnergies energy[kContactKinds];
    double max_overlap;
    std::vector<Deferred> deferred;
    std::vector<Impulse> impulses;
    std::vector<std::vector<int>> on_vane;  // [vane]: the range's beads touching it
    std::vector<int> touching_pairs;  // the listed pairs in contact, the first pair_count of it
    std::vector<std::int32_t> pair_sliding;  // [touching pair]: at the Coulomb limit (an int32: a
                                             // char store may alias the loop's other data)
    int pair_count = 0;
    std::vector<int> near_vane;  // the beads near a vane's plane (vane_forces' scratch)
    std::vector<int> leaving;    // the beads that have just left the vanes (vane_forces' scratch,
                                 // its first ones)
    // at a pass over all beads, the range's beads that may come near vane v's plane, or leave
    // the vanes, before the next one (VaneCandidates)
    std::vector<std::vector<int>> near_candidates;  // [vane]
    std::vector<int> edge_candidates;
    double axis_distance2;  // m^2: the largest x^2 + y^2 of the range's beads not yet gone
    std::vector<ContactState> pair_states;  // the touching pairs' geometry (pair_forces' scratch)
    std::vector<WallGeometry> wall_geometry;  // the beads touching a vane (vane_forces' scratch)
    std::vector<std::int32_t> pair_kinks;  // the touching pairs (index into pair_states) stuck at the
                                           // last evaluation and sliding now (the first of it)
    std::vector<int> pair_onsets;  // the touching pairs (index into pair_states) that began touching
    std::vector<double> onset_times;  // s, and the part of the step they were in contact
    long long newly_left;
    int bad_bead;
    std::string bad_what;
    void reset(double overlap_so_far);
    void fail(int bead, std::string what);
  };
  // moved: m, a bound on how far any bead moved since the last evaluation (NeighbourList::update)
  void compute_forces(double moved = std::numeric_limits<double>::infinity());
  void gravity_forces(int first, int last);  // beads [first, last): F = m g, torque 0
  void pair_forces(int first, int last, ThreadPart& part);  // the pairs of beads [first, last)
  void release_pair(int q, ThreadPart& part);  // listed pair q stopped touching in this step
  void vane_forces(int first, int last, ThreadPart& part);
  void disc_forces(int first, int last, ThreadPart& part);
  // Bead k touches the plane now. onset: for a contact that began in this step, where in it (its
  // fraction, the part of the step before it did, and which margin crossed: 0, the overlap, for
  // a natural onset); fraction < 0 for a contact that was on at the last evaluation too.
  WallGeometry wall_geometry(int k, const WallPlane& plane, const WallContact& wc, const Crossing& onset,
                             ThreadPart& part, const char* what);
  void wall_law(const WallGeometry& g, const WallPlane& plane, const ContactParams& law, ContactKind kind,
                WallContact& wc, ThreadPart& part);
  void wall_onset(const WallGeometry& g, const ContactParams& law, const ContactForce& c, ThreadPart& part,
                  ContactEnergies& energy);
  // Bead k's contact with the plane, on at the last evaluation (plane_before: the plane then),
  // ended in this step, `fraction` of the way through it; natural: where the overlap ended, not
  // at an edge.
  void release_wall(int k, const WallPlane& plane_before, const ContactParams& law, ContactKind kind,
                    WallContact& wc, ThreadPart& part, double fraction, bool natural);
  void apply_impulses();
  void gather_vane_candidates();
  [[noreturn]] void blow_up(int bead, const std::string& what) const;
  // The checkpoint's fields after the bead and vane counts (state_io.hpp)
  template <class Self, class Io>
  static void checkpoint_fields(Self& s, Io& io);

  PhysicsParams p_;
  Derived d_;
  Vec3 weight_;  // N, one bead's m g, its gravity force (gravity_forces)
  Vane vane_;
  Disc disc_;
  Beads beads_;
  std::vector<Vec3> force_, torque_;
  std::vector<Vec3> predicted_velocity_;  // at the time of the force evaluation (integrator.hpp)
  std::vector<WallContact> wall_;          // [bead * vane count + vane]
  std::vector<WallContact> disc_contact_;  // [bead]
  std::vector<char> left_;
  long long left_count_ = 0;
  std::vector<std::vector<int>> on_vane_;  // [vane]: the beads touching it, in increasing order
  // Which beads vane_forces looks at. Only a bead near a vane's plane can touch it, and only one
  // near the vanes' edges (their tips' radius, their vertical extent) can leave them. Every bead
  // is looked at in a pass over all; the beads that may come that near before the next pass are
  // then the only ones looked at, until the beads' moves since the pass (Simulation::step's
  // bound), and the planes' turn, may have brought another one near (simulation.cpp).
  struct VaneCandidates {
    bool pass = true;  // at this evaluation: look at every bead
    // m, a bound on how far any distance to a plane or edge moved since the pass (infinite: the
    // candidates are not known, as before the first evaluation)
    double moved_since_pass = std::numeric_limits<double>::infinity();
    std::vector<std::vector<int>> near;  // [vane]: in increasing order
    std::vector<int> edge;               // in increasing order
    double axis_distance = 0.0;  // m, the largest distance from the axis of the beads not yet gone
  };
  VaneCandidates vane_candidates_;
  // R, how far the distances may move between two passes (set_vane_candidate_slack); the beads
  // looked at between passes are those within it of touching a vane or of leaving the vanes at
  // the pass (a few per cent of the paper's beads: the passes, every ~10 steps there, cost more)
  double vane_candidate_slack_ = 0.25;
  NeighbourList neighbours_;
  ContactParams pair_law_, wall_law_, disc_law_;
  StepTally tally_;
  double time_ = 0.0;
  long long steps_ = 0;
  double max_overlap_ = 0.0;
  double blow_up_overlap_;  // m
  int threads_;
  std::vector<ThreadPart> parts_;  // [thread]
  std::vector<int> range_start_;   // thread t's beads: [range_start_[t], range_start_[t+1])
};

}  // namespace vanedem

#pragma once
// One simulation: the beads, the vane, the forces between them and the time stepping.
// Measurements read what it exposes and never change it.
#include <stdexcept>
#include <string>
#include <vector>

#include "beads.hpp"
#include "contact_law.hpp"
#include "neighbour_list.hpp"
#include "params.hpp"
#include "vane.hpp"

namespace vanedem {

// A bead's contact with a vane (or the disc) at the last force evaluation.
struct WallContact {
  bool touching = false;
  double normal = 0.0;      // N, signed normal force
  double tangential = 0.0;  // N, |T|
  Vec3 tangential_force{0, 0, 0};  // N, T in the components of the plane's turning frame
  Vec3 spring{0, 0, 0};     // m, tangential spring in the components of the plane's turning frame
  Vec3 point{0, 0, 0};      // m, contact point in that frame (for a vane: x' along it, 0, z' up it)
};

// What one force evaluation produced besides the forces (energies in J).
struct StepTally {
  double vane_work = 0.0;      // work of the vanes on the beads over this step, F.(Omega x r_c) dt
  double disc_work = 0.0;      // work of the disc on the beads over this step
  double friction_loss = 0.0;  // Coulomb sliding loss over this step
  double damping_loss = 0.0;   // normal dashpot loss over this step
  double elastic_energy = 0.0; // stored in all contacts now
  std::vector<long long> pp_contacts, pp_sliding;  // bead-bead contacts per radial bin, and sliding ones
};

// The run blew up: NaN, or an overlap over 5 % of R.
class BlowUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  // threads: of the force loop (1 to kMaxThreads, threads.hpp); the results depend on it only
  // through the order in which forces are summed.
  Simulation(const Params& params, Beads beads, int threads = 1);

  void step();  // advance by one time step

  double time() const { return time_; }
  long long steps() const { return steps_; }
  const Params& params() const { return p_; }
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
  const NeighbourList& neighbours() const { return neighbours_; }
  double max_overlap() const { return max_overlap_; }  // m, largest overlap seen so far
  int threads() const { return threads_; }

 private:
  // What one thread of the force loop sums on its own: energies (J), the largest overlap (m),
  // the bead-bead contacts per radial bin, the forces on beads of later threads' ranges, and the
  // first blow-up it met (thrown once the threads are done).
  struct Deferred {
    int bead;
    Vec3 force, torque;
  };
  struct ThreadPart {
    double vane_work, disc_work, friction_loss, damping_loss, elastic_energy, max_overlap;
    std::vector<long long> pp_contacts, pp_sliding;
    std::vector<Deferred> deferred;
    std::vector<std::vector<int>> on_vane;  // [vane]: the range's beads touching it
    std::vector<int> touching_pairs;  // the listed pairs in contact (pair_forces' scratch)
    std::vector<int> near_vane;  // the beads near a vane's plane (vane_forces' scratch)
    std::vector<int> leaving;    // the beads that have just left the vanes (vane_forces' scratch)
    std::vector<ContactState> pair_states;  // the touching pairs' geometry (pair_forces' scratch)
    long long newly_left;
    int bad_bead;
    std::string bad_what;
    void reset(double overlap_so_far);
    void fail(int bead, std::string what);
  };
  void compute_forces();
  void pair_forces(int first, int last, ThreadPart& part);  // the pairs of beads [first, last)
  void vane_forces(int first, int last, ThreadPart& part);
  void disc_forces(int first, int last, ThreadPart& part);
  void wall_contact(std::size_t k, const TurningFrame& frame, const Vec3& n, double distance,
                    const ContactParams& law, WallContact& wc, double& work, ThreadPart& part, const char* what);
  void release(WallContact& wc, ThreadPart& part);  // the contact opened: its spring's energy is lost
  [[noreturn]] void blow_up(int bead, const std::string& what) const;

  Params p_;
  Derived d_;
  Vec3 weight_;  // N, one bead's m g: where the force accumulators start at each evaluation
  Vane vane_;
  Disc disc_;
  Beads beads_;
  std::vector<Vec3> force_, torque_;
  std::vector<Vec3> predicted_velocity_, predicted_spin_;  // at the time of the force evaluation
  std::vector<WallContact> wall_;          // [bead * vane count + vane]
  std::vector<WallContact> disc_contact_;  // [bead]
  std::vector<char> left_;
  long long left_count_ = 0;
  std::vector<std::vector<int>> on_vane_;  // [vane]: the beads touching it, in increasing order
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

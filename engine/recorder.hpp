#pragma once
// Records the time series and the snapshots of docs/output-format.md by observing the simulation
// after every step. It reads the simulation and never changes it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "energy.hpp"
#include "probe.hpp"
#include "simulation.hpp"

namespace vanedem {

// The one-dimensional datasets of /series (docs/output-format.md), each named once, here: the
// enum Column and the names both come from this list.
#define VANEDEM_SERIES_COLUMNS(X)                                                              \
  X(time) X(theta)                                                                             \
  X(probe_sum_T) X(probe_sum_N) X(probe_sum_Tx) X(probe_sum_Tz) X(probe_contacts)              \
  X(probe_sum_T_all) X(probe_sum_N_all) X(probe_contacts_all) X(probe_sliding_ratio)           \
  X(E_trans) X(E_rot) X(E_elastic) X(E_friction) X(E_damping)                                  \
  X(E_elastic_bead) X(E_elastic_vane) X(E_elastic_disc)                                        \
  X(E_friction_bead) X(E_friction_vane) X(E_friction_disc)                                     \
  X(E_damping_bead) X(E_damping_vane) X(E_damping_disc)                                        \
  X(W_vane) X(W_disc) X(W_gravity) X(x_mean) X(beads_on_vane) X(beads_left)

enum class Column : int {
#define VANEDEM_COLUMN_ENUM(name) name,
  VANEDEM_SERIES_COLUMNS(VANEDEM_COLUMN_ENUM)
#undef VANEDEM_COLUMN_ENUM
  count
};
inline constexpr int kColumnCount = static_cast<int>(Column::count);
inline constexpr const char* kColumnNames[kColumnCount] = {
#define VANEDEM_COLUMN_NAME(name) #name,
    VANEDEM_SERIES_COLUMNS(VANEDEM_COLUMN_NAME)
#undef VANEDEM_COLUMN_NAME
};

// The rows not yet written to the output (Recorder::clear_written): rows [first, first + rows)
// of the run's series.
struct Series {
  // One vector per /series dataset (kColumnNames), in the order of the rows.
  std::map<std::string, std::vector<double>> columns;
  std::vector<double> pp_contacts, pp_sliding;  // [row][bin], row-major
  std::size_t rows = 0;
  std::size_t first = 0;  // rows written before these
};

// The snapshots not yet written, [first, first + count) of the run's.
struct Snapshots {
  std::vector<double> time;
  std::vector<Vec3> initial_position;            // [bead], at t = 0 (empty in a resumed run)
  std::vector<double> position, velocity, spin;  // [snapshot][bead][3]
  std::vector<std::int8_t> on_vane, left_vane;   // [snapshot][bead]
  std::size_t count = 0;
  std::size_t first = 0;  // snapshots written before these
};

// Where and how each bead left the vanes (NaN until it has).
struct Exits {
  std::vector<double> time;              // s
  std::vector<double> position;          // [bead][3], lab frame, m
  std::vector<double> velocity;          // [bead][3]: radial, tangential, vertical (lab frame), m/s
  std::vector<double> angle;             // rad, horizontal exit angle atan2(tangential, radial)
  std::vector<std::int8_t> through_tip;  // 1: beyond the tips' radius; 0: over an edge or not yet
};

class Recorder {
 public:
  // What to record: the probe's box, the intervals and the radial bins ([probe], [output]).
  Recorder(const Simulation& sim, const MeasurementParams& measure);
  void observe(const Simulation& sim);  // after every step (and once at t = 0)
  void finish(const Simulation& sim);   // at the end: a last row if the last step was not one

  const Series& series() const { return series_; }
  const Snapshots& snapshots() const { return snapshots_; }
  const Exits& exits() const { return exits_; }
  double mu_eff_mean() const;         // sum_steps sum|T| / sum_steps sum N, pressing contacts (SPEC §4)
  double mu_eff_all_mean() const;     // the same over every contact in the probe
  double net_friction_mean() const;   // |sum_steps sum T| / sum_steps sum N, pressing contacts
  double sliding_ratio_mean() const;  // mean over (step, bead) pairs in the probe
  long long beads_left() const { return beads_left_; }
  // The output has written the rows and snapshots held (series(), snapshots()): they are let go,
  // so that the memory does not grow with the run's length.
  void clear_written();
  std::size_t series_rows_total() const { return series_.first + series_.rows; }
  std::size_t snapshots_total() const { return snapshots_.first + snapshots_.count; }
  // The recorder's part of a checkpoint (state_io.hpp): every accumulator (the interval's and the
  // run's sums, the ledger, the exits) and the counts of rows and snapshots; taken when every
  // row has been written (clear_written), so that the rows themselves are in the output file.
  // restore_state continues a recorder made for the same simulation and parameters.
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

 private:
  void write_row(const Simulation& sim);
  void count_pair_contacts(const Simulation& sim);  // the radial bins of one evaluation
  void write_snapshot(const Simulation& sim);
  // The checkpoint's fields after the counts of rows and snapshots (state_io.hpp)
  template <class Self, class Io>
  static void checkpoint_fields(Self& r, Io& io);

  MeasurementParams m_;
  long long last_row_step_ = -1;
  long long steps_per_row_, steps_per_snapshot_;
  std::size_t bins_;
  void record_exits(const Simulation& sim);
  std::vector<char> was_left_;
  Exits exits_;
  // The energy ledger's cumulated terms, per kind of contact (ContactKind): the powers
  // integrated by the trapezoidal rule (as Velocity Verlet's kicks apply the forces, energy.hpp),
  // the energies added as they come (StepTally).
  struct KindLedger {
    TrapezoidSum wall_power;  // J
    // the dashpots' work (J): over the kicks before the last evaluation (their powers come one
    // evaluation late, simulation.hpp), and the last one's half kick
    double damping_before = 0, damping_last_half = 0;
    long long damping_samples = 0;
    double friction = 0, damping = 0, wall_work = 0;  // J
  };
  KindLedger ledger_[kContactKinds];
  TrapezoidSum gravity_work_;
  // interval accumulators
  long long interval_steps_ = 0;
  ProbeReading interval_;  // sums over the interval's steps
  std::vector<double> interval_pp_contacts_, interval_pp_sliding_;
  std::vector<long long> step_pp_contacts_, step_pp_sliding_;  // of one evaluation
  // run accumulators
  ProbeReading total_;
  long long beads_left_ = 0;
  Series series_;
  Snapshots snapshots_;
};

}  // namespace vanedem

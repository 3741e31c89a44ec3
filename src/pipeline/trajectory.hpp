#pragma once
// One simulated trajectory: the World of a resolved scene on a Schedule with the sinks a run carries — the
// statistics (when the scene measures), the ledger's bookkeeping, and, with a run folder, checkpoints,
// resume, scene.toml, summary.json and progress — plus whatever the caller attaches (movie frames, snapshots,
// the live viewer's monitor). Without a folder it is a pass that only feeds its sinks (a movie's second pass,
// a bench).
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dem/world.hpp"
#include "io/run_lock.hpp"
#include "pipeline/replica.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/stats_io.hpp"
#include "stats/stats_set.hpp"

namespace vb::pipeline {

// Run bookkeeping that is not world state but must survive a resume (checkpoint section "run", version 2;
// version 1 lacks the per-cycle time, energy and height, read as NaN).
struct RunBook {
  double wall_seconds = 0;                // accumulated over every process that worked on this run
  double energy_at_measure = 0;           // J
  std::vector<double> cycle_floor_force;  // N, mean floor force of each measured cycle
  double impulse_at_cycle = 0;            // N·s, ledger reading at the last cycle boundary
  // At the end of each measured cycle (the rows of DIR/log.csv):
  std::vector<double> cycle_time;    // s, simulated since the World was made
  std::vector<double> cycle_energy;  // J, mechanical energy (kinetic + gravitational + elastic)
  std::vector<double> cycle_com_z;   // m, height of the centre of mass
  void save(ByteWriter& w) const;
  void load(ByteReader& r);
  // DIR/log.csv: a header with units, then one row per measured cycle (the shortest text of each double, so
  // the file is a function of the rows: a resumed run writes the same bytes). `weight` in N.
  std::string log_csv(double weight) const;
};

// Height of the centre of mass (m).
double center_of_mass_height(const dem::World& w);

// The statistics' observers, fed every measured phase slice.
class StatsSink : public Sink {
 public:
  explicit StatsSink(const stats::Config& c) : set_(c) {}
  Trigger trigger() const override { return Trigger::measured_slices(); }
  dem::Effects effects() const override {
    return {.ledger = false, .intruder_impulse = set_.needs_impulse()};
  }
  void fire(const Schedule& s) override;
  stats::StatsSet& set() { return set_; }
  const stats::StatsSet& set() const { return set_; }

 private:
  stats::StatsSet set_;
};

// The conservation ledger of the measured window: the mean floor force of every measured cycle and the
// energy when measurement began (momentum and energy balance, PHYSICS.md §5); and, per cycle, the time,
// energy and centre-of-mass height at its end (DIR/log.csv).
class BalanceSink : public Sink {
 public:
  explicit BalanceSink(RunBook& book) : book_(book) {}
  Trigger trigger() const override { return Trigger::measured_cycles(); }
  dem::Effects effects() const override { return {.ledger = true, .intruder_impulse = false}; }
  void begin_measurement(const Schedule& s) override;
  void fire(const Schedule& s) override;
  // The ledger as the statistics carry it (merged runs concatenate and add these).
  void fill(stats::Balance& b, const Schedule& s) const;

 private:
  RunBook& book_;
};

struct TrajectoryOptions {
  std::string dir;      // run folder (checkpoint/, scene.toml, summary.json); "": a pass without one
  bool resume = false;  // go on from DIR/checkpoint/state.ckpt (refused without one; a fresh run refuses one)
  std::int64_t end = 0;   // drive step to run on to after the measured window (0: the window's end)
  bool progress = false;  // progress lines on stderr
  bool report = false;    // the closing report on stdout
  // The analysis at the end of the measured window and on interrupt (of the statistics so far), a sink of its
  // own run with or without a run folder; with one, its result is the "stats" object of summary.json. Empty:
  // none (the summary has no "stats"; the caller analyses).
  std::function<nlohmann::json(const stats::StatsSet&, Outcome)> analyse;
  const std::atomic<bool>* stop = nullptr;  // e.g. the SIGINT flag
  // A member of a replica set: its tag goes into the checkpoint (section "replica") and the summary, and a
  // resume must be of the same member.
  std::optional<ReplicaTag> replica;
  // Called on the simulation thread with the statistics after every checkpoint written (ensembles forward
  // them).
  std::function<void(const stats::StatsSet&)> on_checkpoint;
  bool locked = false;  // the caller holds the folder's io::RunLock (else the trajectory takes it)
};

class Trajectory {
 public:
  // Makes the World (from the seed, or from the checkpoint when resuming, after the checks that keep a run
  // folder from being overwritten or continued with other physics) and writes DIR/scene.toml.
  Trajectory(const Resolved& r, TrajectoryOptions o);
  ~Trajectory();
  // The checks of the constructor alone, before anything is made: a fresh run refuses a folder holding one,
  // --resume needs a checkpoint made by the same physics.
  static void check_folder(const Resolved& r, const std::string& dir, bool resume);
  Trajectory(const Trajectory&) = delete;
  Trajectory& operator=(const Trajectory&) = delete;

  // Sinks added here run, on their own triggers, after the trajectory's own (statistics, balance) and before
  // its checkpoints.
  void add(Sink& s);
  // Runs to the end of the timeline or until stopped. A guard violation becomes vb::Error naming the last
  // good checkpoint.
  Outcome run();

  const Resolved& scene() const { return scene_; }
  const dem::World& world() const { return world_; }
  Schedule& schedule() { return *schedule_; }
  std::int64_t measured_cycles() const { return schedule_->measured_cycles(); }
  // The statistics (null when the scene does not measure), their ledger filled in.
  const stats::StatsSet* stats();
  // The statistics as a finished run's folder holds them (its physics, its one trajectory), for merging and
  // as a reference held in memory. Needs statistics.
  SavedStats saved();
  // The statistics' sink, for sinks that read the accumulators as they grow (null when none).
  const StatsSink* stats_sink() const { return stats_ ? &*stats_ : nullptr; }
  // The result of TrajectoryOptions::analyse (null before the measured window ends, or without it).
  const nlohmann::json& analysis() const;
  // The last summary.json written (null before one).
  const nlohmann::json& summary() const { return summary_; }
  const std::string& dir() const { return opt_.dir; }

 private:
  class AnalysisSink;
  class FolderSink;
  class ProgressSink;
  void resume_from(const std::string& ckpt);

  Resolved scene_;
  TrajectoryOptions opt_;
  std::optional<io::RunLock> lock_;
  dem::World world_;
  RunBook book_;
  std::unique_ptr<Schedule> schedule_;
  std::optional<StatsSink> stats_;
  BalanceSink balance_;
  bool balanced_ = false;  // the balance is kept (a run folder, or statistics)
  std::unique_ptr<AnalysisSink> analysis_;
  std::unique_ptr<FolderSink> folder_;
  std::unique_ptr<ProgressSink> progress_;
  std::vector<Sink*> added_;
  nlohmann::json summary_;
  bool own_sinks_added_ = false, resumed_ = false;
  // Why this run's blocks differ from the scene's stats.block_cycles (shortened, or kept on resume); "" none.
  std::string block_note_;
};

// Installs the SIGINT/SIGTERM handler once and returns the flag it sets.
const std::atomic<bool>* interrupt_flag();

}  // namespace vb::pipeline

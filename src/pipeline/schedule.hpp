#pragma once
// The one run loop (HOOMD-blue's model: operations on triggers, analysers after the step). A Schedule owns a
// World's life — undriven settling, the drive's settling cycles, the measured window, and a tail for outputs
// whose window reaches past it — and the cycle/slice clock; after every step it runs the sinks whose trigger
// fires: statistics observers, the ledger's bookkeeping, movie frames, snapshot writers, checkpoints,
// progress, the live viewer's monitor. Every simulation of the program is a Schedule with sinks.
//
//   drive step:  −1 … (undriven)   0 ──────── measure_start ════════ measure_end ─────── end
//                settle_steps      start_drive  begin_measurement    end_measurement     finish
//
// A sink sees the World after a step (and once at drive step 0, right after the drive starts, so that a
// window starting there has its first state). The World runs the steps between two points where something
// happens — a trigger may fire, a landmark of the timeline, at most kMaxBatch steps — as one batch
// (World::steps: the same state bit for bit, one pass over the particles less per step). The statistics'
// samples are the phase slices with measure_start < drive step ≤ measure_end; measured cycle c holds the
// slices (c·spc, (c+1)·spc] after measure_start. Effects the sinks ask for are switched on at
// begin_measurement (never before: they leave the trajectory bit-identical, but they cost).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "dem/world.hpp"

namespace vb::pipeline {

// The drive-step landmarks of a trajectory.
struct Timeline {
  std::int64_t settle_steps = 0;   // undriven steps before the drive starts
  bool drive = true;               // false: the bed stays undriven after settling (a static bed)
  std::int64_t measure_start = 0;  // drive step where measuring begins
  std::int64_t measure_end = 0;    // drive step where it ends (= measure_start: nothing measured)
  std::int64_t end = 0;            // last drive step simulated (≥ measure_end)
};

// The clock as a sink sees it.
struct Clock {
  std::int64_t step = 0;         // steps since the World was made
  std::int64_t drive_step = -1;  // −1 before the drive starts
  int slice = -1;                // phase slice of this step, −1 when it is not on one
  std::int64_t steps_per_cycle = 1;
  const Timeline* timeline = nullptr;
  bool measuring() const {
    return drive_step > timeline->measure_start && drive_step <= timeline->measure_end;
  }
  // The measured cycle a measured step belongs to (a slice-0 sample closes its cycle).
  std::int64_t measured_cycle() const { return (drive_step - timeline->measure_start - 1) / steps_per_cycle; }
};

// When a sink runs: a predicate on the clock, cheap enough to ask after every step.
class Trigger {
 public:
  // Every phase slice of the measured window: the statistics' samples.
  static Trigger measured_slices();
  // The end of every measured cycle (slice 0 after measure_start).
  static Trigger measured_cycles();
  // Drive steps from, from + stride, … up to `to` (inclusive): movie frames, snapshots.
  static Trigger drive_steps(std::int64_t from, std::int64_t to, std::int64_t stride);
  // Every n-th step (n a power of two): periodic checks of the wall clock (checkpoints, progress, monitor).
  static Trigger every(std::int64_t n);
  // Every step.
  static Trigger always();
  // Never: a sink told only of the run's landmarks (measurement begins and ends, the run is over).
  static Trigger never();

  bool operator()(const Clock& c) const;
  // The last drive step it can fire at (−1: no bound); a trajectory must run that far for it.
  std::int64_t last() const { return to_; }
  // Steps from the World's present state (step count `step`, drive step `drive_step`, −1 undriven) to the
  // first step after which it may fire (≥ 1; kNever when it cannot fire again while the drive is on or off
  // as it is now). The schedule runs that many steps as one batch.
  static constexpr std::int64_t kNever = std::int64_t{1} << 62;
  std::int64_t steps_to_next(std::int64_t step, std::int64_t drive_step, std::int64_t steps_per_slice,
                             std::int64_t steps_per_cycle) const;

 private:
  enum class Kind { slices, cycles, range, every, always, never } kind_ = Kind::always;
  std::int64_t from_ = 0, to_ = -1, stride_ = 1;
};

class Schedule;

// Why a schedule stopped.
enum class Outcome { complete, interrupted };

class Sink {
 public:
  virtual ~Sink() = default;
  // When it fires: its own, read once, when the schedule adds it.
  virtual Trigger trigger() const = 0;
  // Work the World must do for this sink while measuring (the ledger, the intruder impulse log).
  virtual dem::Effects effects() const { return {}; }
  // Measurement begins (fresh runs; a resumed run began it before its checkpoint).
  virtual void begin_measurement(const Schedule&) {}
  // The trigger fired.
  virtual void fire(const Schedule&) {}
  // Everything this sink holds in memory is made durable (before a checkpoint is written, and on interrupt).
  virtual void sync() {}
  // The measured window is over: the World stands at measure_end (or the run was interrupted inside it).
  virtual void end_measurement(const Schedule&, Outcome) {}
  // The run is over (complete: the whole timeline was simulated).
  virtual void finish(const Schedule&, Outcome) {}
};

// A sink made of a function run when its trigger fires (probes and benches).
class FunctionSink : public Sink {
 public:
  FunctionSink(Trigger t, std::function<void(const Schedule&)> f, dem::Effects e = {})
      : t_(t), f_(std::move(f)), e_(e) {}
  Trigger trigger() const override { return t_; }
  dem::Effects effects() const override { return e_; }
  void fire(const Schedule& s) override { f_(s); }

 private:
  Trigger t_;
  std::function<void(const Schedule&)> f_;
  dem::Effects e_;
};

class Schedule {
 public:
  Schedule(dem::World& world, Timeline timeline);

  // Sinks run in the order they were added, each when its own trigger fires. The schedule does not own them.
  void add(Sink& s);

  // Simulates until drive step `to` (or the end of the timeline, −1), or until stopped. Calling it again goes
  // on from where it stopped; a World loaded from a checkpoint goes on from its own clock.
  Outcome run(std::int64_t to = -1);
  // Asks the run to stop at the end of the current batch: sinks are synced, end_measurement (when inside the
  // window) and finish are told `interrupted`. May be called from a sink or another thread.
  void request_stop() const { stop_ = true; }
  // A flag that, when set (e.g. by SIGINT/SIGTERM), stops the run the same way at the end of the batch.
  void stop_on(const std::atomic<bool>* flag) { external_stop_ = flag; }
  // The longest batch: a stop is seen within a fraction of a second even in a large bed.
  static constexpr std::int64_t kMaxBatch = 256;

  const dem::World& world() const { return world_; }
  const Timeline& timeline() const { return timeline_; }
  const Clock& clock() const { return clock_; }
  bool measuring_started() const { return measuring_; }
  // Measured cycles completed (0 before measurement).
  std::int64_t measured_cycles() const;
  // After the World was loaded from a checkpoint: measurement began if its clock is past measure_start (its
  // sinks' state comes from the same checkpoint), and the effects are switched on again.
  void resumed();

 private:
  struct Entry {
    Trigger trigger;  // the sink's, asked after every step: kept here rather than asked of it each time
    Sink* sink;
  };
  void begin_measurement();
  void end_measurement(Outcome o);
  void finish(Outcome o);
  // after_step = false: the state right after the drive started, shown to range triggers only.
  void dispatch(bool after_step);
  Outcome stop_here();
  dem::Effects effects() const;
  // Steps to the next point where the loop has work, up to drive step `target` (1 … kMaxBatch).
  std::int64_t batch(std::int64_t target) const;

  dem::World& world_;
  Timeline timeline_;
  Clock clock_;
  std::vector<Entry> entries_;
  bool measuring_ = false, measurement_ended_ = false, finished_ = false;
  mutable std::atomic<bool> stop_{false};
  const std::atomic<bool>* external_stop_ = nullptr;
};

// The timeline of a scene's own run: settle_seconds undriven, settle_cycles driven, `cycles` measured, and
// the drive step `end` (≥ the measured window's end; 0: the window's end).
Timeline scene_timeline(double settle_seconds, std::int64_t settle_cycles, std::int64_t cycles,
                        const dem::WorldParams& p, std::int64_t end = 0);

}  // namespace vb::pipeline

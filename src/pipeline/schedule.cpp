#include "pipeline/schedule.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace vb::pipeline {

Trigger Trigger::measured_slices() {
  Trigger t;
  t.kind_ = Kind::slices;
  return t;
}

Trigger Trigger::measured_cycles() {
  Trigger t;
  t.kind_ = Kind::cycles;
  return t;
}

Trigger Trigger::drive_steps(std::int64_t from, std::int64_t to, std::int64_t stride) {
  if (stride < 1 || from < 0 || to < from)
    throw Error("a drive-step trigger needs 0 ≤ from ≤ to and a stride ≥ 1");
  Trigger t;
  t.kind_ = Kind::range;
  t.from_ = from;
  t.to_ = to;
  t.stride_ = stride;
  return t;
}

Trigger Trigger::every(std::int64_t n) {
  if (n < 1 || (n & (n - 1)) != 0) throw Error("Trigger::every needs a power of two");
  Trigger t;
  t.kind_ = Kind::every;
  t.stride_ = n;
  return t;
}

Trigger Trigger::always() {
  return Trigger{};
}

Trigger Trigger::never() {
  Trigger t;
  t.kind_ = Kind::never;
  return t;
}

bool Trigger::operator()(const Clock& c) const {
  switch (kind_) {
    case Kind::slices:
      return c.slice >= 0 && c.measuring();
    case Kind::cycles:
      return c.slice == 0 && c.measuring();
    case Kind::range:
      return c.drive_step >= from_ && c.drive_step <= to_ && (c.drive_step - from_) % stride_ == 0;
    case Kind::every:
      return (c.step & (stride_ - 1)) == 0;
    case Kind::always:
      return true;
    case Kind::never:
      return false;
  }
  return false;
}

std::int64_t Trigger::steps_to_next(std::int64_t step, std::int64_t ds, std::int64_t steps_per_slice,
                                    std::int64_t steps_per_cycle) const {
  // Undriven (ds = −1), only the step-count triggers can fire.
  switch (kind_) {
    case Kind::slices:
      return ds < 0 ? kNever : steps_per_slice - ds % steps_per_slice;
    case Kind::cycles:
      return ds < 0 ? kNever : steps_per_cycle - ds % steps_per_cycle;
    case Kind::range:
      if (ds < 0 || ds >= to_) return kNever;
      if (ds < from_) return from_ - ds;
      return stride_ - (ds - from_) % stride_;
    case Kind::every:
      return stride_ - (step & (stride_ - 1));
    case Kind::always:
      return 1;
    case Kind::never:
      return kNever;
  }
  return 1;
}

Schedule::Schedule(dem::World& world, Timeline timeline) : world_(world), timeline_(timeline) {
  if (timeline_.measure_end < timeline_.measure_start || timeline_.end < timeline_.measure_end)
    throw Error("a timeline needs measure_start ≤ measure_end ≤ end");
  clock_.timeline = &timeline_;
  clock_.steps_per_cycle = world_.params().steps_per_cycle();
}

void Schedule::add(Sink& s) {
  entries_.push_back({s.trigger(), &s});
}

std::int64_t Schedule::measured_cycles() const {
  if (!world_.driving()) return 0;
  return std::max<std::int64_t>(
      0, (std::min(world_.drive_step(), timeline_.measure_end) - timeline_.measure_start) /
             clock_.steps_per_cycle);
}

dem::Effects Schedule::effects() const {
  dem::Effects e;
  for (const Entry& x : entries_) {
    const dem::Effects s = x.sink->effects();
    e.ledger |= s.ledger;
    e.intruder_impulse |= s.intruder_impulse;
  }
  return e;
}

void Schedule::resumed() {
  measuring_ = world_.driving() && world_.drive_step() > timeline_.measure_start;
  measurement_ended_ = false;
  if (measuring_) world_.set_effects(effects());
}

void Schedule::begin_measurement() {
  world_.set_effects(effects());
  world_.reset_ledger();
  measuring_ = true;
  for (const Entry& x : entries_) x.sink->begin_measurement(*this);
}

void Schedule::end_measurement(Outcome o) {
  measurement_ended_ = true;
  for (const Entry& x : entries_) x.sink->end_measurement(*this, o);
}

void Schedule::finish(Outcome o) {
  finished_ = true;
  for (const Entry& x : entries_) x.sink->finish(*this, o);
}

void Schedule::dispatch(bool after_step) {
  clock_.step = world_.step_count();
  clock_.drive_step = world_.drive_step();
  clock_.slice = world_.slice();
  for (const Entry& x : entries_)
    if ((after_step || x.trigger.last() >= 0) && x.trigger(clock_)) x.sink->fire(*this);
}

Outcome Schedule::stop_here() {
  stop_ = false;
  for (const Entry& x : entries_) x.sink->sync();
  if (measuring_ && !measurement_ended_) end_measurement(Outcome::interrupted);
  finish(Outcome::interrupted);
  return Outcome::interrupted;
}

std::int64_t Schedule::batch(std::int64_t target) const {
  const std::int64_t step = world_.step_count(), ds = world_.drive_step();
  std::int64_t k = kMaxBatch;
  if (ds < 0) {
    k = std::min(k, timeline_.settle_steps - step);
  } else {
    for (const std::int64_t landmark : {timeline_.measure_start, timeline_.measure_end, target})
      if (landmark > ds) k = std::min(k, landmark - ds);
  }
  const std::int64_t spc = clock_.steps_per_cycle, sps = world_.params().steps_per_slice;
  for (const Entry& x : entries_) k = std::min(k, x.trigger.steps_to_next(step, ds, sps, spc));
  return std::max<std::int64_t>(k, 1);
}

Outcome Schedule::run(std::int64_t to) {
  if (finished_) return Outcome::complete;
  const std::int64_t target = to < 0 ? timeline_.end : std::min(to, timeline_.end);
  while (true) {
    if (!world_.driving()) {
      if (world_.step_count() >= timeline_.settle_steps) {
        if (!timeline_.drive) break;
        world_.start_drive();
        dispatch(false);
        continue;
      }
    } else {
      const std::int64_t ds = world_.drive_step();
      if (ds == timeline_.measure_start && !measuring_) begin_measurement();
      if (ds == timeline_.measure_end && measuring_ && !measurement_ended_)
        end_measurement(Outcome::complete);
      if (ds >= target) break;
    }
    world_.steps(batch(target));
    dispatch(true);
    // A request (a sink's, another thread's, SIGINT/SIGTERM's flag) stops at the end of the batch.
    if (stop_.load(std::memory_order_relaxed) ||
        (external_stop_ && external_stop_->load(std::memory_order_relaxed)))
      return stop_here();
  }
  if (!timeline_.drive || world_.drive_step() >= timeline_.end) {
    for (const Entry& x : entries_) x.sink->sync();
    finish(Outcome::complete);
  }
  return Outcome::complete;
}

Timeline scene_timeline(double settle_seconds, std::int64_t settle_cycles, std::int64_t cycles,
                        const dem::WorldParams& p, std::int64_t end) {
  Timeline t;
  const std::int64_t spc = p.steps_per_cycle();
  t.settle_steps = std::llround(settle_seconds / p.dt);
  t.measure_start = settle_cycles * spc;
  t.measure_end = (settle_cycles + cycles) * spc;
  t.end = std::max(t.measure_end, end);
  return t;
}

}  // namespace vb::pipeline

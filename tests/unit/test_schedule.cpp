// The one run loop runs the steps between two firings as one World::steps batch: every trigger must still
// fire at exactly the steps where its predicate holds, and the World must end in the state of a step-by-step
// loop. The expected firings come from an independent loop that steps one at a time and asks each predicate.
#include <gtest/gtest.h>

#include <atomic>
#include <utility>
#include <vector>

#include "dem/world.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/schedule.hpp"
#include "scene/load.hpp"

namespace {

using vb::pipeline::Clock;
using vb::pipeline::FunctionSink;
using vb::pipeline::Outcome;
using vb::pipeline::Schedule;
using vb::pipeline::Timeline;
using vb::pipeline::Trigger;

// A small bed: fast, and several phase slices and cycles in a short timeline.
vb::pipeline::Resolved small_bed() {
  return vb::pipeline::resolve(
      vb::scene::default_scene({"bed.hosts=40", "bed.width=0.03", "intruders.count=0",
                                "run.settle_seconds=0.01", "run.settle_cycles=1"}));
}

// Settling that ends off any batch boundary, a measured window of two cycles, a tail past it.
Timeline timeline_of(const vb::dem::WorldParams& p) {
  const std::int64_t spc = p.steps_per_cycle();
  Timeline t;
  t.settle_steps = 37;
  t.measure_start = spc;
  t.measure_end = 3 * spc;
  t.end = 3 * spc + 5;
  return t;
}

std::vector<Trigger> triggers(const vb::dem::WorldParams& p) {
  const std::int64_t spc = p.steps_per_cycle();
  return {Trigger::measured_slices(), Trigger::measured_cycles(), Trigger::drive_steps(0, 2 * spc + 1, 7),
          Trigger::drive_steps(spc + 3, 3 * spc + 5, 11), Trigger::every(64)};
}

using Firings =
    std::vector<std::vector<std::pair<std::int64_t, std::int64_t>>>;  // per trigger: (step, drive step)

}  // namespace

TEST(Schedule, BatchesFireEveryTriggerWhereItsPredicateHoldsAndLeaveTheStepByStepState) {
  const vb::pipeline::Resolved r = small_bed();
  const Timeline tl = timeline_of(r.params);
  const std::vector<Trigger> trig = triggers(r.params);

  // The schedule, in batches.
  vb::dem::World batched(r.params, r.initial_particles());
  Schedule s(batched, tl);
  Firings got(trig.size());
  std::vector<FunctionSink> sinks;
  sinks.reserve(trig.size());
  for (std::size_t i = 0; i < trig.size(); ++i)
    sinks.emplace_back(trig[i], [&got, i](const Schedule& sc) {
      got[i].emplace_back(sc.world().step_count(), sc.world().drive_step());
    });
  for (FunctionSink& sink : sinks) s.add(sink);
  EXPECT_EQ(s.run(), Outcome::complete);

  // One step at a time, each predicate asked after every step (range triggers also at drive step 0).
  vb::dem::World single(r.params, r.initial_particles());
  Firings want(trig.size());
  Clock c;
  c.timeline = &tl;
  c.steps_per_cycle = r.params.steps_per_cycle();
  auto ask = [&](bool after_step) {
    c.step = single.step_count();
    c.drive_step = single.drive_step();
    c.slice = single.slice();
    for (std::size_t i = 0; i < trig.size(); ++i)
      if ((after_step || trig[i].last() >= 0) && trig[i](c)) want[i].emplace_back(c.step, c.drive_step);
  };
  while (single.step_count() < tl.settle_steps) {
    single.step();
    ask(true);
  }
  single.start_drive();
  ask(false);
  while (single.drive_step() < tl.end) {
    single.step();
    ask(true);
  }

  for (std::size_t i = 0; i < trig.size(); ++i) {
    SCOPED_TRACE("trigger " + std::to_string(i));
    EXPECT_FALSE(want[i].empty());
    EXPECT_EQ(got[i], want[i]);
  }
  EXPECT_EQ(batched.step_count(), single.step_count());
  EXPECT_EQ(batched.state_hash(), single.state_hash());
}

TEST(Schedule, AStopRequestedByASinkTakesEffectAtItsStep) {
  const vb::pipeline::Resolved r = small_bed();
  const Timeline tl = timeline_of(r.params);
  vb::dem::World w(r.params, r.initial_particles());
  Schedule s(w, tl);
  const std::int64_t at = tl.measure_start + 23;
  FunctionSink stopper(Trigger::drive_steps(at, at, 1), [&](const Schedule& sc) { sc.request_stop(); });
  s.add(stopper);
  EXPECT_EQ(s.run(), Outcome::interrupted);
  EXPECT_EQ(w.drive_step(), at);
}

TEST(Schedule, AnOutsideStopFlagIsSeenWithinOneBatch) {
  const vb::pipeline::Resolved r = small_bed();
  Timeline tl = timeline_of(r.params);
  tl.settle_steps = 5000;  // nothing to fire for thousands of steps: the batches are as long as they get
  vb::dem::World w(r.params, r.initial_particles());
  Schedule s(w, tl);
  const std::atomic<bool> flag{true};  // SIGINT arrived before the run began
  s.stop_on(&flag);
  EXPECT_EQ(s.run(), Outcome::interrupted);
  EXPECT_EQ(w.step_count(), Schedule::kMaxBatch);
}

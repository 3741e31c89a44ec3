#pragma once
// Executing a plan in memory: the reference beside the primary trajectory (two threads, each World
// single-threaded), movie frames and snapshots riding on the trajectory that simulates their window, one
// analysis against the reference, the figures and field exports from the Fields in memory with one GL
// context, then the passes (a movie over the finished statistics). DIR/plan.json gets what was measured.
#include <atomic>
#include <string>

#include "pipeline/plan.hpp"
#include "pipeline/run.hpp"

namespace vb::pipeline {

struct ExecuteOptions {
  bool quiet = false;
  const std::atomic<bool>* stop = nullptr;  // e.g. the SIGINT flag
};

// Work already on disk (a cached reference, a finished statistics run, frames) is reused, never redone or
// overwritten. Returns the exit status (130 when interrupted, checkpoints written).
int execute(const Plan& plan, const ExecuteOptions& o);

// `vibrobed run SCENE` for a scene with output sections: the plan (printed, DIR/plan.json), then execute.
int execute_outputs(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir);

// The options of the plan `run` and `plan` make for a run folder: its root's cache, the cached throughput (if
// any), the machine's load.
PlanOptions plan_options_for(const std::string& dir);
// make_plan, then — the scene's outputs checked, nothing refused — the throughput measured and cached when
// none was (so that a refused scene leaves nothing behind), and the plan priced with it.
Plan plan_for(const scene::SceneDef& s, const std::string& dir, PlanOptions po);

}  // namespace vb::pipeline

#pragma once
// Running a scene that names its outputs: the plan, then the reference (cached) and the statistics run in
// parallel, the analysis against the reference, the figures, the movies and the exports; DIR/plan.json.
#include <string>

#include "app/runner.hpp"
#include "scene/scene_def.hpp"

namespace vb::app {

// Runs what the plan lists; work already on disk (a cached reference, a finished statistics run, frames) is
// reused, never redone or overwritten. Returns the exit status (130 when interrupted, checkpoints written).
int run_outputs(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir);

}  // namespace vb::app

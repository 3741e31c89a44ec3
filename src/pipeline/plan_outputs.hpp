#pragma once
// The plan's output sections (pipeline/plan.cpp's make_plan calls these in this order): each [[figure]],
// [[movie]] and [[export]] checked against what the run will produce and made into its job, then the refusals
// that look at all of them together.
#include <cstdint>
#include <string>

#include "dem/params.hpp"
#include "pipeline/plan.hpp"
#include "stats/config.hpp"

namespace vb::pipeline {

// What every output section is planned against.
struct OutputContext {
  const scene::SceneDef& scene;
  const std::string& dir;
  const PlanOptions& options;
  int intruders = 0;
  const stats::Config* stats = nullptr;  // nullptr: the run has no statistics
  const dem::WorldParams& params;
  std::int64_t steps_per_cycle = 0;
  std::int64_t measure_start = 0;  // drive step where the measured window starts (settle_cycles × steps)
};

// What the outputs ask of the run: the no-intruder reference (Δ fields), the intruder impulse log (forces).
struct OutputNeeds {
  bool reference = false;
  bool impulse = false;
};

void plan_figures(const OutputContext& x, Plan& p, OutputNeeds& needs);
void plan_movies(const OutputContext& x, Plan& p, OutputNeeds& needs);
void plan_exports(const OutputContext& x, Plan& p, OutputNeeds& needs);

// Two outputs that would write the same file or folder are refused, naming both sections.
void refuse_output_collisions(const Plan& p);
// The new files the plan writes (frames, snapshots) against the free space of DIR's file system.
void refuse_short_disk(const Plan& p, const std::string& dir, int particles);

}  // namespace vb::pipeline

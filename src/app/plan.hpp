#pragma once
// The plan of a scene with output sections: from the outputs alone, what the world computes, which observers
// and reference runs that takes (and whether each is cached), the renders, and the cost (DESIGN.md §6).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene_def.hpp"

namespace vb::app {

// A no-intruder run of the same bed serving the Δ outputs, cached under ROOT/.cache/reference/<hash>/ by a
// hash of exactly the physics and grid that determine it (not the intruders, not the outputs).
struct ReferencePlan {
  std::string dir;
  std::string hash;                // 16 hex digits
  std::int64_t cycles = 0;         // measured cycles needed
  std::int64_t cached_cycles = 0;  // measured cycles already in dir (0: none)
  bool cached() const { return cached_cycles >= cycles; }
};

struct RunCost {
  std::string what;  // "reference", "statistics", "movie"
  int particles = 0;
  std::int64_t steps = 0;  // settling + driven
  double particle_steps = 0;
  double wall_s = 0;     // estimate from the throughput
  bool skipped = false;  // cached or already on disk
};

struct Plan {
  std::string scene;
  std::string dir;                     // the run folder
  bool stats = false;                  // accumulators on (some output needs fields)
  std::vector<std::string> observers;  // lab, single, pair, clusters
  std::vector<std::string> effects;    // what the world computes beyond the step: ledger, intruder_impulse
  std::vector<std::string> unused;     // effects or settings that no output needs, with why
  std::optional<ReferencePlan> reference;
  std::vector<std::string> renders;  // files the figures and movies write
  std::vector<RunCost> runs;
  double ns_per_particle_step = 0;
  std::string throughput_source;  // "measured <date>" (cached) or "measured now"
  double wall_s = 0;              // the estimate: reference ∥ statistics (2 cores), then the movie
  double memory_bytes = 0;        // B, the statistics at their peak (stats::Config::peak_bytes)
  std::int64_t frames = 0;
  double frame_disk_bytes = 0;
  double measured_seconds = 0;  // simulated seconds of statistics
  double halo_depth_error = 0;  // expected standard error of the single-intruder halo depth (fraction)
  // Two intruders, with a measured curve: expected standard error of the cycle-averaged MD force at 3–4 D (W_I).
  std::optional<double> force_error;
  // Where the error estimates come from: the measured curve (its path, bed and length) or the PHYSICS.md §6
  // constants, and how the scene differs from the bed the curve was measured on.
  std::string error_source;
  std::vector<std::string> error_notes;
  std::string target_quantity;               // what --target-error means: "halo_depth" or "force_md_3_4D"
  std::optional<double> seconds_for_target;  // simulated seconds for --target-error
};

struct PlanOptions {
  std::string root = "out";            // folder holding .cache/
  bool measure = true;                 // calibrate the throughput when none is cached (≈ 2 s)
  // Standard error wanted: of the halo depth (fraction of the density), or with two intruders of the force at
  // 3–4 D (W_I) when the measured curve has it.
  std::optional<double> target_error;
  // The measured statistics curve (app/statistics_curve.hpp): nullopt looks for assets/accuracy/statistics.json
  // (find_statistics_data); "" uses none, i.e. the PHYSICS.md §6 constants.
  std::optional<std::string> statistics_data;
};

// A run shortened below two blocks of stats.block_cycles would have no standard errors: its blocks are cut to a
// tenth of the run (and said so in `note`); otherwise the scene as it is.
scene::SceneDef fit_blocks_to_length(const scene::SceneDef& s, std::string* note);

// Throws vb::Error naming the [[figure]] key when an output cannot be made from this scene.
Plan make_plan(const scene::SceneDef& s, const std::string& dir, const PlanOptions& o);
nlohmann::json plan_json(const Plan& p);
std::string plan_text(const Plan& p);

// What one field name needs: the observer it comes from and whether the no-intruder reference enters it.
struct FieldNeed {
  int intruders = -1;  // intruder count whose observer makes it (0 lab, 1 single, 2 pair); −1: unknown
  bool reference = false;
  bool impulse = false;  // the MD force (intruder impulse log)
};
FieldNeed field_need(const std::string& field);

// Measured cycles of a finished or interrupted run folder (0 when it holds none).
std::int64_t measured_cycles_in(const std::string& dir);

// `vibrobed plan SCENE [--json] [--target-error E]`.
int plan_command(const std::optional<std::string>& scene_path, const std::vector<std::string>& sets,
                 bool json, std::optional<double> target_error, const std::string& out_dir);

}  // namespace vb::app

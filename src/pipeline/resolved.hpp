#pragma once
// A scene resolved once: the validated SceneDef, the World's parameters, the statistics configuration (when
// the scene measures) and its physics identity. Everything downstream (the plan, the trajectories, the
// analysis) takes this instead of resolving the scene again.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/params.hpp"
#include "pipeline/schedule.hpp"
#include "scene/scene_def.hpp"
#include "stats/config.hpp"

namespace vb::pipeline {

struct Resolved {
  scene::SceneDef scene;
  dem::WorldParams params;
  std::optional<stats::Config> stats;  // when scene.stats_enabled
  std::string physics_toml;
  std::uint64_t physics_hash = 0;

  // The scene's own timeline, run on to drive step `end` when an output reaches past the measured window.
  Timeline timeline(std::int64_t end = 0) const;
  std::int64_t steps_per_cycle() const { return params.steps_per_cycle(); }
  // Drive step of the first measured state (after the settling cycles).
  std::int64_t measure_start() const { return scene.settle_cycles * params.steps_per_cycle(); }
  std::vector<dem::ParticleInit> initial_particles() const;
};

// Throws vb::Error naming the key when the scene cannot run (unstable settings, a [stats] section that makes
// no grid).
Resolved resolve(scene::SceneDef s);

// Observers follow the intruder count: none → lab frame (a reference), one → single, two → pair, more →
// clusters. Throws vb::Error naming the [stats] key that does not make a grid.
stats::Config stats_config(const scene::SceneDef& s, const dem::WorldParams& p);

// Resolve the scene a command names (file or built-in default) with --set overrides.
scene::SceneDef load_scene(const std::optional<std::string>& path, const std::vector<std::string>& sets);

// Seed of replica r: replica 0 keeps run.seed; the others are splitmix64 draws from it (below 2^62, the range
// of run.seed), so a replica set is reproducible from the scene alone.
std::uint64_t replica_seed(std::uint64_t seed, int r);

}  // namespace vb::pipeline

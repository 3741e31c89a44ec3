#pragma once
// Statistics plumbing of the app: the stats configuration of a scene, loading saved accumulators, checking a
// reference run, writing fields and the "stats" part of summary.json, writing merged results.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/replica.hpp"
#include "dem/params.hpp"
#include "scene/scene_def.hpp"
#include "stats/analysis.hpp"
#include "stats/stats_set.hpp"

namespace vb::app {

// Observers follow the intruder count: none → lab frame (a reference), one → single, two → pair, more →
// clusters. Throws vb::Error naming the [stats] key that does not make a grid.
stats::Config stats_config(const scene::SceneDef& s, const dem::WorldParams& p);

struct SavedStats {
  std::string dir;
  std::string physics_toml;  // of the run (or the first run merged)
  std::uint64_t physics_hash = 0;
  stats::StatsSet set;
  // Physics hashes (seed included) of every run merged in: the same trajectory must not be counted twice.
  std::vector<std::uint64_t> run_hashes;
  std::optional<ReplicaTag> replica;  // a member of a replica set (checkpoint section "replica")
};
// The accumulators in DIR/checkpoint/state.ckpt (section "stats"); throws vb::Error naming what is missing.
SavedStats load_stats(const std::string& dir);

// The physics text without what replicas may differ in (run.seed): runs merge when these are equal.
std::string merge_physics(const std::string& physics_toml);
// The physics of the host bed alone (no [intruders], no pair types with an intruder, no seed): a reference
// run must agree with the run it serves in this.
std::string bed_physics(const std::string& physics_toml);

// Loads REFDIR's statistics and checks that it is a no-intruder run of the same bed as the run with
// `physics_toml`; throws vb::Error naming the difference.
SavedStats load_reference(const std::string& ref_dir, const std::string& physics_toml, const stats::Config& run);

// Analyses `set` (with the reference, if any), writes DIR/fields/*.npy + index.json and returns the "stats"
// object of summary.json. `physics_toml` (the run's physics, scene::physics_toml) gives the attributes every
// field carries (physics_attributes), which figures label from and `vibrobed claims` classifies runs by.
nlohmann::json write_analysis(const std::string& dir, const stats::StatsSet& set, const SavedStats* reference,
                              const std::string& physics_toml);

// The run's physics a figure or a claim may name, as field attributes: the five restitutions
// (restitution_host_host, …_host_intruder, …_intruder_intruder, …_host_floor, …_intruder_floor), gamma,
// frequency_hz, hosts, width_m, layers (hosts · d / W), intruders.
std::map<std::string, double> physics_attributes(const scene::SceneDef& s);

// The floor-force and energy balance of summary.json from a Balance.
nlohmann::json balance_json(const stats::Balance& b);

// Writes OUT/checkpoint/state.ckpt (sections "stats" and "merged"), OUT/summary.json and OUT/fields for merged
// statistics; `scene_toml` (may be empty) becomes OUT/scene.toml. Returns the summary.
// `complete` false: partial statistics of a replica set still running (summary.json "complete": false).
nlohmann::json write_merged(const std::string& out, const SavedStats& merged, const std::vector<std::string>& inputs,
                            const std::string& scene_toml, const SavedStats* reference, bool complete = true);

// Prints the headline numbers of a "stats" summary object (halo depth, forces at 3–4 D, samples).
void print_stats_report(const nlohmann::json& stats);

}  // namespace vb::app

#pragma once
// Statistics on disk: loading saved accumulators, checking a reference run, analysing into DIR/fields and the
// "stats" part of summary.json, merging runs (replicas, `vibrobed merge`) exactly in the order given.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/replica.hpp"
#include "scene/scene_def.hpp"
#include "stats/analysis.hpp"
#include "stats/stats_set.hpp"

namespace vb::pipeline {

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
SavedStats load_reference(const std::string& ref_dir, const std::string& physics_toml,
                          const stats::Config& run);
// The same checks for a reference held in memory.
void check_reference(const SavedStats& ref, const std::string& physics_toml, const stats::Config& run);

// The analysis of `set` (with the reference, if any), written to DIR/fields/*.npy + index.json, and the
// "stats" object of summary.json. `physics_toml` (the run's physics, scene::physics_toml) gives the
// attributes every field carries (physics_attributes), which figures label from and `vibrobed claims`
// classifies runs by.
struct WrittenAnalysis {
  stats::Analysis analysis;
  nlohmann::json json;
};
// `keep`: fields the analysis must write (vibrobed analyze: those DIR/fields holds now); one missing is
// refused before anything is written, the message ending in `keep_hint`. The fields and the "stats" object
// name the same analysis ("fields_hash"; io::read_fields checks the pair). `replicas`: with the jackknife
// replicas (stats::add_replicas); a partial merge, rewritten every interval while its members run, goes
// without.
WrittenAnalysis write_analysis(const std::string& dir, const stats::StatsSet& set,
                               const SavedStats* reference, const std::string& physics_toml,
                               const std::vector<std::string>& keep = {}, const std::string& keep_hint = "",
                               bool replicas = true);

// The run's physics a figure or a claim may name, as field attributes: the five restitutions
// (restitution_host_host, …_host_intruder, …_intruder_intruder, …_host_floor, …_intruder_floor), drive (1 or
// 0), amplitude_m, gamma (the effective Γ = A ω²/g: 0 without drive, absent without gravity), gravity_m_s2,
// stiffness_n_m, host_mass_kg, intruder_mass_kg (with intruders), frequency_hz, hosts, width_m, layers
// (hosts · d / W), intruders, and friction (the largest μ of the pair types) when some μ > 0.
std::map<std::string, double> physics_attributes(const scene::SceneDef& s);
// The scene a run's physics text (scene::physics_toml, summary.json's physics) describes, the drive by the
// amplitude that ran.
scene::SceneDef physics_scene(const std::string& physics_toml);

// The fields the analysis writes for a run of configuration `c` (with or without a reference): those of an
// analysis of no samples, and the maps of every mapped separation bin (written once a bin has samples at
// every phase slice). The analysis itself is the one list.
std::vector<std::string> analysis_field_names(const stats::Config& c, bool reference);

// The floor-force and energy balance of summary.json from a Balance.
nlohmann::json balance_json(const stats::Balance& b);

// Adds `more` to `into` (same physics but the seed, no trajectory twice); throws vb::Error naming `what` and
// the difference. Merging in a fixed order gives the same sums whatever ran where.
void merge_into(SavedStats& into, const SavedStats& more, const std::string& what);

// Merges statistics in the order given (replica order), refusing other physics and the same trajectory twice.
SavedStats merge_in_order(std::vector<SavedStats> runs);
// Members of a replica set (tagged) put in replica order; refuses a set with a member missing, given twice,
// or from another set, and untagged runs among tagged ones. Untagged runs keep the order given.
void order_replica_set(std::vector<SavedStats>& runs);

// Writes OUT/checkpoint/state.ckpt (sections "stats" and "merged"), OUT/summary.json and OUT/fields for
// merged statistics; `scene_toml` (may be empty) becomes OUT/scene.toml. Returns the summary. `complete`
// false: partial statistics of a replica set still running (summary.json "complete": false); `incomplete`:
// members that are not finished runs (summary.json "complete": false and "incomplete_members").
nlohmann::json write_merged(const std::string& out, const SavedStats& merged,
                            const std::vector<std::string>& inputs, const std::string& scene_toml,
                            const SavedStats* reference, bool complete = true,
                            const std::vector<std::string>& incomplete = {});

// `vibrobed merge OUT DIR...`: the statistics of DIRS merged in order into OUT (refusing an OUT that holds a
// simulation or is an input, other physics, the same trajectory twice), analysed against `reference` or the
// first run's stats.reference. A member whose summary.json is not "complete": true makes OUT's summary
// "complete": false with "incomplete_members" (and a note on stderr). Returns OUT's summary.
nlohmann::json merge_runs(const std::string& out, const std::vector<std::string>& dirs,
                          const std::optional<std::string>& reference);
// The reference DIR was analysed against, as DIR/summary.json (`summary`, parsed) records it; nullopt when
// none is. A recorded one that is gone is refused: analysed without it, DIR would lose its Δ fields (`hint`
// says how to give one).
std::optional<std::string> recorded_reference(const std::string& dir, const nlohmann::json& summary,
                                              const std::string& hint);
// `vibrobed analyze DIR`: DIR/fields and the "stats" part of DIR/summary.json again from the saved
// accumulators, against `reference` (default: the reference summary.json records, relative to DIR, else the
// scene's stats.reference; a recorded one that is gone is refused, naming --reference). Refuses an analysis
// that would write fewer fields than DIR/fields holds. Returns the summary; *used_reference gets the
// reference folder ("" none).
nlohmann::json analyze_run(const std::string& dir, const std::optional<std::string>& reference,
                           std::string* used_reference = nullptr);

// Prints the headline numbers of a "stats" summary object (halo depth, forces at 3–4 D, samples).
void print_stats_report(const nlohmann::json& stats);

}  // namespace vb::pipeline

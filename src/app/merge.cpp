// `vibrobed merge OUT DIR...`: statistics of runs with the same physics (different seeds) combined into one.
#include "app/merge.hpp"

#include <algorithm>
#include <cstdio>

#include "app/analyze.hpp"
#include "app/provenance.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "scene/load.hpp"

namespace vb::app {

nlohmann::json write_merged(const std::string& out, const SavedStats& merged, const std::vector<std::string>& inputs,
                            const std::string& scene_toml, const SavedStats* reference, bool complete) {
  io::make_dirs(out + "/checkpoint");
  io::Checkpoint c;
  c.physics_hash = merged.physics_hash;
  c.physics_toml = merged.physics_toml;
  ByteWriter w;
  merged.set.save(w);
  c.sections.emplace_back("stats", std::move(w.data()));
  // No "world" section: merged statistics cannot be resumed, only merged further or analysed.
  ByteWriter m;
  m.put_vec(merged.run_hashes);
  m.put<std::uint32_t>(static_cast<std::uint32_t>(inputs.size()));
  for (const auto& d : inputs) m.put_str(d);
  c.sections.emplace_back("merged", std::move(m.data()));
  io::write_checkpoint(out + "/checkpoint/state.ckpt", c);
  if (!scene_toml.empty()) io::write_file_atomic(out + "/scene.toml", scene_toml);
  nlohmann::json j;
  j["producer"] = producer_of_dir(out);
  j["merged_from"] = nlohmann::json::array();
  for (const auto& d : inputs) j["merged_from"].push_back(relative_to_run(d, out));
  j["runs"] = merged.set.runs();
  j["physics_hash"] = hex64(merged.physics_hash);
  j["complete"] = complete;
  j.update(balance_json(merged.set.balance));
  j["stats"] = write_analysis(out, merged.set, reference, merged.physics_toml);
  io::write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
  return j;
}

void order_replica_set(std::vector<SavedStats>& runs) {
  std::size_t tagged = 0;
  for (const auto& r : runs) tagged += r.replica.has_value();
  if (tagged == 0) return;  // plain runs merge in the order given
  if (tagged != runs.size()) {
    for (const auto& r : runs)
      if (!r.replica)
        throw Error("cannot merge " + r.dir + " into a replica set: it is not a member of one (the others were run "
                    "with --replicas or --replica K --of N); merge the set first, then merge the result with it");
  }
  const ReplicaTag& first = *runs[0].replica;
  std::vector<const SavedStats*> by_index(static_cast<std::size_t>(first.of), nullptr);
  for (const auto& r : runs) {
    const ReplicaTag& t = *r.replica;
    if (t.of != first.of || t.base_seed != first.base_seed)
      throw Error("cannot merge " + r.dir + " with " + runs[0].dir + ": they belong to different replica sets (" +
                  "replica " + std::to_string(t.index) + " of " + std::to_string(t.of) + " from run.seed " +
                  std::to_string(t.base_seed) + " vs replica " + std::to_string(first.index) + " of " +
                  std::to_string(first.of) + " from run.seed " + std::to_string(first.base_seed) + ")");
    if (by_index[t.index])
      throw Error("replica " + std::to_string(t.index) + " of " + std::to_string(t.of) + " is given twice: " +
                  by_index[t.index]->dir + " and " + r.dir);
    by_index[t.index] = &r;
  }
  std::string missing;
  for (int k = 0; k < first.of; ++k)
    if (!by_index[k]) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty())
    throw Error("the replica set of " + std::to_string(first.of) + " is incomplete: member(s) " + missing +
                " missing (run them with --replica K --of " + std::to_string(first.of) + ", then merge all " +
                std::to_string(first.of) + ")");
  // Replica order: the same sums as --replicas and an MPI job make.
  std::sort(runs.begin(), runs.end(), [](const SavedStats& a, const SavedStats& b) { return a.replica->index < b.replica->index; });
}

int merge_command(const std::string& out, const std::vector<std::string>& dirs,
                  const std::optional<std::string>& reference) {
  if (dirs.size() < 2) throw Error("merge needs at least two run folders: vibrobed merge OUT DIR1 DIR2 ...");
  const std::string ock = out + "/checkpoint/state.ckpt";
  if (io::file_exists(ock) && io::read_checkpoint(ock).find("world"))
    throw Error(out + " holds a simulation run (" + ock + "); write the merged statistics to another folder");
  for (const auto& d : dirs)
    if (d == out) throw Error("merge: the output folder " + out + " is also an input; choose another OUT");
  std::vector<SavedStats> runs;
  for (const auto& d : dirs) runs.push_back(load_stats(d));
  order_replica_set(runs);
  std::vector<std::string> inputs;  // in merge order
  for (const auto& r : runs) inputs.push_back(r.dir);
  SavedStats merged = std::move(runs[0]);
  const std::string physics = merge_physics(merged.physics_toml);
  for (std::size_t i = 1; i < runs.size(); ++i) {
    SavedStats& s = runs[i];
    if (const std::string d = scene::physics_difference(physics, merge_physics(s.physics_toml)); !d.empty())
      throw Error("cannot merge " + s.dir + " with " + merged.dir + ": their physics differ (" + d +
                  "); only runs of the same physics (seeds may differ) merge");
    for (std::uint64_t h : s.run_hashes)
      if (std::find(merged.run_hashes.begin(), merged.run_hashes.end(), h) != merged.run_hashes.end())
        throw Error("cannot merge " + s.dir + ": it holds a run with the same physics and seed as one already "
                    "merged (the same trajectory would count twice); give runs with different run.seed");
    try {
      merged.set.merge(s.set);
    } catch (const Error& e) {
      throw Error("cannot merge " + s.dir + " with " + merged.dir + ": " + e.what());
    }
    merged.run_hashes.insert(merged.run_hashes.end(), s.run_hashes.begin(), s.run_hashes.end());
  }
  std::string scene_toml;
  std::optional<std::string> ref_dir = reference;
  if (io::file_exists(merged.dir + "/scene.toml")) {
    const auto bytes = io::read_file(merged.dir + "/scene.toml");
    scene_toml.assign(bytes.begin(), bytes.end());
    if (!ref_dir) {
      const scene::SceneDef sc = scene::load_scene_file(merged.dir + "/scene.toml");
      if (!sc.stats_reference.empty()) ref_dir = sc.stats_reference;
    }
  }
  std::optional<SavedStats> ref;
  if (ref_dir) ref = load_reference(*ref_dir, merged.physics_toml, merged.set.config());
  const nlohmann::json j = write_merged(out, merged, inputs, scene_toml, ref ? &*ref : nullptr);
  std::printf("vibrobed merge: %zu folders → %s (%d runs)\n", dirs.size(), out.c_str(), merged.set.runs());
  if (j.contains("floor_force_balance"))
    std::printf("  floor force / weight = %.4f ± %.4f over %zu cycles\n", j["floor_force_balance"]["ratio"].get<double>(),
                j["floor_force_balance"]["ratio_error"].get<double>(),
                j["floor_force_balance"]["cycles"].get<std::size_t>());
  print_stats_report(j["stats"]);
  return 0;
}

}  // namespace vb::app

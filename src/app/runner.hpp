#pragma once
// Running a scene: settle, drive, measure; checkpoints, resume, progress, summary.json.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/replica.hpp"
#include "scene/scene_def.hpp"

namespace vb::dem {
class World;
}
namespace vb::stats {
class StatsSet;
}

namespace vb::app {

// Watches a run from its simulation thread (vibrobed serve): called about every 1024 steps with the world and
// the statistics as they are. It may block (a paused run) and returns false to stop the run, which then
// writes its checkpoint and summary as on Ctrl-C.
class RunMonitor {
 public:
  virtual ~RunMonitor() = default;
  virtual bool on_tick(const dem::World& world, const stats::StatsSet* stats, bool measuring) = 0;
};

struct RunOptions {
  std::optional<std::string> scene_path;  // none: the built-in default (or DIR/scene.toml on --resume)
  std::string out_dir;                    // empty: out/<scene name>
  // --cycles and --seconds as typed: checked as run.cycles / run.seconds are, errors naming the flag.
  std::optional<std::string> cycles;
  std::optional<std::string> seconds;
  bool resume = false;
  std::vector<std::string> sets;
  bool quiet = false;
  // > 1: that many seeded replicas on as many threads (spread over the ranks of an MPI job), statistics merged
  // into the folder.
  int replicas = 1;
  // --replica K --of N: member K of a set of N (array jobs), seeded and tagged as --replicas would.
  std::optional<int> replica, replica_of;
  std::optional<ReplicaTag> replica_tag;  // set by run_scene for such a member
  RunMonitor* monitor = nullptr;  // single runs only
};

// Seed of replica r: replica 0 keeps run.seed; the others are splitmix64 draws from it (below 2^62, the range of
// run.seed), so a replica set is reproducible from the scene alone.
std::uint64_t replica_seed(std::uint64_t seed, int r);

// Returns the process exit status (0 done, 130 interrupted with a checkpoint written).
int run_scene(const RunOptions& opt);

// One run of a resolved scene into `dir` (fresh, or --resume); what run_scene does once the scene is known.
int run_resolved(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir);

// Resolve the scene a command names (file or built-in default) with --set overrides.
scene::SceneDef resolve_scene(const std::optional<std::string>& path, const std::vector<std::string>& sets);

}  // namespace vb::app

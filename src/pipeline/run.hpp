#pragma once
// `vibrobed run`: one run of a scene into its folder, a replica set, or (a scene with output sections) the
// plan executed in memory (pipeline/execute.hpp).
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pipeline/replica.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/stats_io.hpp"

namespace vb::pipeline {

class Trajectory;

struct RunOptions {
  std::optional<std::string> scene_path;  // none: the built-in default (or DIR/scene.toml on --resume)
  std::string out_dir;                    // empty: out/<scene name>
  // --cycles and --seconds as typed: checked as run.cycles / run.seconds are, errors naming the flag.
  std::optional<std::string> cycles;
  std::optional<std::string> seconds;
  bool resume = false;
  std::vector<std::string> sets;
  bool quiet = false;
  // > 1: that many seeded replicas on as many threads (spread over the ranks of an MPI job), statistics
  // merged into the folder.
  int replicas = 1;
  // --replica K --of N: member K of a set of N (array jobs), seeded and tagged as --replicas would.
  std::optional<int> replica, replica_of;
  std::optional<ReplicaTag> replica_tag;  // set by run() for such a member
  // Single runs only: called with the trajectory before it runs, to attach sinks (the live viewer's monitor,
  // which stops the run through Schedule::request_stop). With it the run leaves Ctrl-C to the caller.
  std::function<void(Trajectory&)> attach;
};

// Returns the process exit status (0 done, 130 interrupted with a checkpoint written).
int run(const RunOptions& opt);

// The scene `run` would simulate for these options (--cycles/--seconds applied, the folder chosen).
struct RunTarget {
  scene::SceneDef scene;
  std::string dir;
  bool recorded = false;  // the scene is the run folder's own scene.toml (a resume without SCENE)
};
RunTarget run_target(const RunOptions& opt);

// One run of a resolved scene into `dir` (fresh, or --resume), analysed at its end against the scene's
// stats.reference: what `run` does for a scene without output sections.
int run_single(const RunOptions& opt, const Resolved& r, const std::string& dir);

// A replica set: replica k is the scene with run.seed = replica_seed(seed, k), run in DIR/replicas/r<k>.
struct ReplicaSet {
  Resolved scene;  // replica 0 (the scene's own seed)
  std::string dir;
  int count = 1;
  Resolved replica(int k) const;
  std::string replica_dir(int k) const { return dir + "/replicas/r" + std::to_string(k); }
};

// What a replica set costs, from this host's throughput (measured now when it has none) and what each
// replica's folder already holds (resume): one line of text, the CPU time, and the wall time (s) of the
// slowest of the machines `hosts` (one entry per rank: which machine it is on; the first is this one).
struct EnsembleEstimate {
  std::string text;
  double cpu_s = 0;   // all replicas together
  double wall_s = 0;  // also priced for the machines' load
};
EnsembleEstimate ensemble_estimate(const ReplicaSet& set, std::vector<std::uint64_t> hosts, bool resume);
// Throws vb::Error naming the key when a scene cannot be run as a replica set (no statistics to merge).
void check_ensemble_scene(const scene::SceneDef& s);

struct ReplicaOptions {
  bool resume = false;
  bool progress = false;  // progress lines of the first replica listed
  int threads = 0;        // 0: one per replica listed (each World stays single-threaded and deterministic)
  const std::atomic<bool>* stop = nullptr;
  std::function<void()> started;  // called once every folder was checked and made, before any simulation
  // On a replica's thread after each of its checkpoints, with its statistics (ensembles forward them).
  std::function<void(int replica, const stats::StatsSet&)> on_checkpoint;
  // On the calling thread about every 200 ms while the replicas run (an MPI rank's messages).
  std::function<void()> idle;
};

struct ReplicaResults {
  bool interrupted = false;      // some replica was stopped (every replica wrote its checkpoint)
  std::vector<SavedStats> runs;  // in the order of the ids, as far as each got
};

// Runs the replicas `ids` of the set, fresh or resumed, each in its folder (tagged replica k of count), on up
// to `threads` threads, and returns their statistics in the order of `ids`. Throws vb::Error naming the
// replica that failed. What ran on which thread (or rank) does not enter the result: the same ids give the
// same statistics, and merge_in_order (replica order) gives the same sums.
ReplicaResults run_replicas(const ReplicaSet& set, std::span<const int> ids, const ReplicaOptions& o);

// `--replicas N`: the whole set, on this process's threads or spread over an MPI job's ranks (rank p runs the
// replicas k ≡ p mod P), merged in replica order into DIR by rank 0 at every checkpoint interval (partial,
// summary "complete": false) and at the end.
int run_ensemble(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir);

inline constexpr int kMaxReplicas = 4096;

}  // namespace vb::pipeline

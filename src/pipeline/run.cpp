#include "pipeline/run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/npy.hpp"
#include "io/run_folder.hpp"
#include "io/run_lock.hpp"
#include "mpi/comm.hpp"
#include "pipeline/ensemble_protocol.hpp"
#include "pipeline/execute.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/trajectory.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {
namespace {

// The reference run whose lab-frame statistics serve an intruder run (stats.reference), checked before any
// simulation starts.
std::optional<SavedStats> reference_for(const Resolved& r) {
  const scene::SceneDef& s = r.scene;
  if (!r.stats || s.stats_reference.empty() || s.intruder_count() == 0) return std::nullopt;
  return load_reference(s.stats_reference, r.physics_toml, *r.stats);
}

// A resumed run's reference when its scene names none: the one its analysis used (summary.json records it; a
// plan's cached reference is named nowhere else), so that the longer run's Δ fields are analysed again
// rather than dropped. Checked before any simulation: one recorded but gone is refused.
std::optional<SavedStats> resumed_reference(const RunOptions& opt, const Resolved& r,
                                            const std::string& dir) {
  if (!opt.resume || !r.stats || r.scene.intruder_count() == 0) return std::nullopt;
  const std::optional<std::string> recorded =
      recorded_reference(dir, read_json(dir + "/summary.json"),
                         ": give one with --set stats.reference=REFDIR (a run of the same bed and grid with "
                         "intruders.count = 0)");
  if (!recorded) return std::nullopt;
  return load_reference(*recorded, r.physics_toml, *r.stats);
}

// A resumed replica set's reference when its scene names none: the one the set's merged analysis used, else
// replica 0's (summary.json records it), as resumed_reference does for one run. Checked before any
// simulation.
std::optional<SavedStats> set_reference(const ReplicaSet& set, bool resume) {
  if (std::optional<SavedStats> named = reference_for(set.scene)) return named;
  if (!resume || !set.scene.stats || set.scene.scene.intruder_count() == 0) return std::nullopt;
  for (const std::string& dir : {set.dir, set.replica_dir(0)}) {
    const std::optional<std::string> recorded = recorded_reference(
        dir, read_json(dir + "/summary.json"),
        ": give one with --set stats.reference=REFDIR (a run of the same bed and grid with "
        "intruders.count = 0)");
    if (recorded) return load_reference(*recorded, set.scene.physics_toml, *set.scene.stats);
  }
  return std::nullopt;
}

// The set's run.seed of member k of `of`. A member resumed from its own folder's scene.toml reads the seed it
// ran with, already replica_seed(base, k): seeding it again would make other physics than the checkpoint's.
// The checkpoint's replica tag names the base; a tag of another member is refused later, by the Trajectory.
std::uint64_t member_base_seed(const RunTarget& t, int k, int of) {
  const std::string ckpt = t.dir + "/checkpoint/state.ckpt";
  if (!t.recorded || !io::file_exists(ckpt)) return t.scene.seed;
  const io::Checkpoint c = io::read_checkpoint(ckpt);
  const auto* tag = c.find("replica");
  if (!tag) return t.scene.seed;
  ByteReader r(tag->data(), tag->size(), "checkpoint " + ckpt + " (replica)");
  const ReplicaTag saved = ReplicaTag::from(r);
  const bool same = saved.index == k && saved.of == of && replica_seed(saved.base_seed, k) == t.scene.seed;
  return same ? saved.base_seed : t.scene.seed;
}

}  // namespace

RunTarget run_target(const RunOptions& opt) {
  std::optional<std::string> path = opt.scene_path;
  std::string dir = opt.out_dir;
  bool recorded = false;  // the scene is the run folder's own scene.toml
  if (opt.resume && !path && !dir.empty()) {
    if (io::file_exists(dir + "/scene.toml"))
      path = dir + "/scene.toml", recorded = true;
    else if (io::file_exists(dir + "/checkpoint/state.ckpt"))
      // Not the built-in scene in its place: its physics would only be refused against the checkpoint.
      throw Error("--resume: " + dir +
                  "/scene.toml is missing: the folder has lost the scene that made its run; "
                  "give that scene file (vibrobed run SCENE --out " +
                  dir + " --resume), which is checked against the checkpoint's physics");
  }
  // A resumed run keeps the name it was started with (summary.json, messages), not its file's ("scene").
  scene::SceneDef s = recorded ? scene::load_run_scene(*path, opt.sets) : load_scene(path, opt.sets);
  if (opt.cycles && opt.seconds) throw Error("give --cycles or --seconds, not both");
  if (opt.cycles) scene::apply_flag(s, "--cycles", "run.cycles", *opt.cycles);
  if (opt.seconds) scene::apply_flag(s, "--seconds", "run.seconds", *opt.seconds);
  if (dir.empty()) dir = "out/" + s.name;
  // Written into only when it is nothing yet or a run's; never over the scene file being read.
  io::check_out_folder(dir, opt.out_dir.empty() ? "the run folder" : "--out");
  if (opt.scene_path && !opt.resume && io::same_file(*opt.scene_path, dir + "/scene.toml"))
    throw Error(*opt.scene_path + " is " + dir +
                "/scene.toml, which the run replaces by the scene it resolves: " +
                "copy the scene elsewhere and run that, or choose another --out");
  return {std::move(s), std::move(dir), recorded};
}

int run(const RunOptions& opt) {
  RunTarget t = run_target(opt);
  scene::SceneDef& s = t.scene;
  if (opt.replicas < 1 || opt.replicas > kMaxReplicas)
    throw Error("--replicas " + std::to_string(opt.replicas) + " is out of range: allowed 1 … " +
                std::to_string(kMaxReplicas));
  const mpi::Comm& comm = mpi::Comm::world();
  if (opt.replica_of) {
    // One member of a replica set (an array job): seeded as --replicas seeds member K, tagged "K of R".
    const int k = opt.replica.value_or(-1), of = *opt.replica_of;
    if (opt.replicas > 1)
      throw Error("give --replicas N (a whole set here) or --replica K --of N (one member), not both");
    if (of < 1 || of > kMaxReplicas)
      throw Error("--of " + std::to_string(of) + " is out of range: allowed 1 … " +
                  std::to_string(kMaxReplicas));
    if (k < 0 || k >= of)
      throw Error("--replica " + std::to_string(k) + " is out of range for --of " + std::to_string(of) +
                  ": members are numbered 0 … " + std::to_string(of - 1));
    if (comm.parallel())
      throw Error("--replica K --of N runs one member in one process; under mpirun use --replicas N instead");
    if (!s.stats_enabled)
      throw Error(
          "--replica K --of N makes a member of a set to merge: enable statistics with --set "
          "stats.enabled=true (or [stats] enabled = true in the scene)");
    RunOptions o = opt;
    o.replica_tag = ReplicaTag{k, of, member_base_seed(t, k, of)};
    s.seed = replica_seed(o.replica_tag->base_seed, k);
    return run_single(o, resolve(s), t.dir);
  }
  if (opt.replica) throw Error("--replica K needs --of N, the size of the set");
  if (opt.replicas > 1) return run_ensemble(opt, s, t.dir);
  if (comm.parallel())
    throw Error("this is an MPI job of " + std::to_string(comm.size()) +
                " ranks, but a single run has nothing to "
                "spread over them: give --replicas N (N ≥ " +
                std::to_string(comm.size()) + ")");
  if (!s.outputs.empty()) return execute_outputs(opt, s, t.dir);
  return run_single(opt, resolve(s), t.dir);
}

int run_single(const RunOptions& opt, const Resolved& r, const std::string& dir) {
  std::optional<SavedStats> ref = reference_for(r);
  if (!ref) ref = resumed_reference(opt, r, dir);
  // A resumed run never writes fewer fields than it had (a field it cannot form now is refused, not dropped).
  const std::vector<std::string> keep =
      opt.resume ? io::indexed_field_names(dir) : std::vector<std::string>{};
  TrajectoryOptions to;
  to.dir = dir;
  to.resume = opt.resume;
  to.progress = to.report = !opt.quiet;
  to.analyse = [&](const stats::StatsSet& set, Outcome) {
    return write_analysis(dir, set, ref ? &*ref : nullptr, r.physics_toml, keep,
                          "; the statistics and checkpoint are saved: vibrobed analyze " + dir +
                              " --reference REFDIR writes them")
        .json;
  };
  // A monitored run (the viewer) leaves Ctrl-C to its monitor, which stops the run through the schedule.
  to.stop = opt.attach ? nullptr : interrupt_flag();
  to.replica = opt.replica_tag;
  Trajectory t(r, to);
  if (opt.attach) opt.attach(t);
  return t.run() == Outcome::interrupted ? 130 : 0;
}

Resolved ReplicaSet::replica(int k) const {
  scene::SceneDef s = scene.scene;
  s.seed = replica_seed(scene.scene.seed, k);
  return resolve(std::move(s));
}

ReplicaResults run_replicas(const ReplicaSet& set, std::span<const int> ids, const ReplicaOptions& o) {
  std::vector<Resolved> scenes;
  for (int k : ids) {
    if (k < 0 || k >= set.count)
      throw Error("replica " + std::to_string(k) + " is not in a set of " + std::to_string(set.count));
    scenes.push_back(set.replica(k));
    Trajectory::check_folder(scenes.back(), set.replica_dir(k), o.resume);
  }
  const std::optional<SavedStats> ref = set_reference(set, o.resume);
  std::vector<std::unique_ptr<Trajectory>> runs;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const int k = ids[i];
    TrajectoryOptions to;
    to.dir = set.replica_dir(k);
    to.resume = o.resume;
    to.progress = i == 0 && o.progress;
    to.stop = o.stop;
    to.replica = ReplicaTag{k, set.count, set.scene.scene.seed};
    // A resumed replica never writes fewer fields than it had (one it cannot form now is refused).
    to.analyse = [dir = to.dir, &ref, physics = scenes[i].physics_toml,
                  keep = o.resume ? io::indexed_field_names(to.dir) : std::vector<std::string>{}](
                     const stats::StatsSet& st, Outcome) {
      return write_analysis(dir, st, ref ? &*ref : nullptr, physics, keep,
                            "; its statistics and checkpoint are saved: vibrobed analyze " + dir +
                                " --reference REFDIR writes them")
          .json;
    };
    if (o.on_checkpoint) to.on_checkpoint = [&o, k](const stats::StatsSet& st) { o.on_checkpoint(k, st); };
    runs.push_back(std::make_unique<Trajectory>(scenes[i], to));
  }
  if (o.started) o.started();
  const std::size_t threads =
      std::min<std::size_t>(ids.size(), o.threads > 0 ? static_cast<std::size_t>(o.threads) : ids.size());
  std::vector<Outcome> outcome(ids.size(), Outcome::complete);
  std::vector<std::exception_ptr> err(ids.size());
  std::mutex mu;
  std::size_t next = 0;
  std::atomic<std::size_t> finished{0};
  {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        while (true) {
          std::size_t i;
          {
            std::lock_guard lk(mu);
            if (next == ids.size()) return;
            i = next++;
          }
          try {
            outcome[i] = runs[i]->run();
          } catch (...) {
            err[i] = std::current_exception();
          }
          ++finished;
        }
      });
    while (o.idle && finished < ids.size()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      o.idle();
    }
    for (auto& t : pool) t.join();
  }
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (err[i]) {
      std::string what;
      try {
        std::rethrow_exception(err[i]);
      } catch (const std::exception& e) {
        what = e.what();
      }
      throw Error("replica " + std::to_string(ids[i]) + " (" + set.replica_dir(ids[i]) + "): " + what);
    }
  ReplicaResults r;
  r.interrupted = std::find(outcome.begin(), outcome.end(), Outcome::interrupted) != outcome.end();
  for (auto& t : runs) r.runs.push_back(t->saved());
  return r;
}

void check_ensemble_scene(const scene::SceneDef& s) {
  if (!s.stats_enabled)
    throw Error(
        "--replicas merges the replicas' statistics: enable them with --set stats.enabled=true (or "
        "[stats] enabled = true in the scene)");
}

EnsembleEstimate ensemble_estimate(const ReplicaSet& set, std::vector<std::uint64_t> hosts, bool resume) {
  if (hosts.empty()) hosts = {0};
  PlanOptions po = plan_options_for(set.dir);
  const Throughput t = po.throughput ? *po.throughput : calibrate_throughput(po.root);
  const Resolved& r = set.scene;
  const std::int64_t end = r.timeline().measure_end;
  const std::int64_t total = r.timeline().settle_steps + end;
  const double particles = r.scene.host_count() + r.scene.intruder_count();
  std::vector<double> cpu_s(static_cast<std::size_t>(set.count));
  double all = 0;
  for (int k = 0; k < set.count; ++k) {
    const nlohmann::json summary =
        resume ? read_json(set.replica_dir(k) + "/summary.json") : nlohmann::json();
    const std::int64_t done =
        summary.is_object() ? std::clamp(summary.value("steps", std::int64_t{0}), std::int64_t{0}, total) : 0;
    cpu_s[k] = trajectory_cost_ns(t, r, end, done, total - done, true) * particles * 1e-9;
    all += cpu_s[k];
  }
  std::map<std::uint64_t, int> machines;
  for (const std::uint64_t h : hosts) ++machines[h];
  // This job's other ranks here are already busy (running their replicas, or waiting in a collective): not
  // other work.
  const double load = std::max(0.0, po.load - (machines[hosts[0]] - 1));
  EnsembleEstimate e;
  e.cpu_s = all;
  e.wall_s = ensemble_wall_s(cpu_s, hosts, po.cores, load);
  char line[512];
  std::snprintf(line, sizeof line,
                "%s, %d replicas on %zu rank(s), %zu machine(s): ~%s of CPU in all, wall time ~%s (%d cores "
                "here, other work busy on %.1f; other machines priced as this one; throughput %s)",
                r.scene.name.c_str(), set.count, hosts.size(), machines.size(), human_seconds(all).c_str(),
                human_seconds(e.wall_s).c_str(), po.cores, load, t.source.c_str());
  e.text = line;
  return e;
}

namespace {

// The set's folder (its scene.toml and merged statistics) is rank 0's while the set runs; each replica locks
// its own. A folder holding a single run is refused.
std::optional<io::RunLock> claim_set_folder(const mpi::Comm& comm, const std::string& dir, int n) {
  for (int r = 0; r < n; ++r) io::check_out_folder(dir + "/replicas/r" + std::to_string(r), "replica folder");
  std::optional<io::RunLock> set_lock;
  if (comm.rank() == 0) set_lock.emplace(dir);
  const std::string own = dir + "/checkpoint/state.ckpt";
  if (io::file_exists(own) && io::read_checkpoint(own).find("world"))
    throw Error(dir + " holds a single run (" + own + "); give --replicas another --out folder");
  return set_lock;
}

// Rank 0: the latest statistics of every replica merged in replica order (replica 0 first, then 1, 2, …: the
// same sums whatever ran where) into the set's folder; complete: the final merge.
nlohmann::json merge_replicas(const ReplicaSet& set, const scene::SceneDef& s,
                              const std::map<int, std::vector<unsigned char>>& latest, const SavedStats* ref,
                              bool complete) {
  SavedStats merged{set.dir,
                    set.scene.physics_toml,
                    set.scene.physics_hash,
                    load_saved_stats(latest.at(0), "replica 0"),
                    {},
                    std::nullopt};
  std::vector<std::string> all_dirs(set.count);
  scene::SceneDef sr = s;
  for (int r = 0; r < set.count; ++r) {
    all_dirs[r] = set.replica_dir(r);
    sr.seed = replica_seed(s.seed, r);
    merged.run_hashes.push_back(scene::physics_hash(sr));
    if (r > 0) merged.set.merge(load_saved_stats(latest.at(r), "replica " + std::to_string(r)));
  }
  return write_merged(set.dir, merged, all_dirs, scene::to_toml(s), ref, complete);
}

// Rank 0's closing lines: where the set went, how long it took against the estimate (< 0: none), and the
// merged statistics' report.
void print_ensemble_report(const ReplicaSet& set, const mpi::Comm& comm, double took_s, double estimate_s,
                           const nlohmann::json& j) {
  const std::string& dir = set.dir;
  const std::string ranks = comm.parallel() ? " on " + std::to_string(comm.size()) + " MPI ranks" : "";
  std::printf("\nvibrobed: %s, %d replicas%s → %s (replica folders in %s/replicas)\n",
              set.scene.scene.name.c_str(), set.count, ranks.c_str(), dir.c_str(), dir.c_str());
  std::printf("  done in %s (estimated %s)\n", human_seconds(took_s).c_str(),
              estimate_s >= 0 ? human_seconds(estimate_s).c_str() : "—");
  if (j.contains("floor_force_balance"))
    std::printf("  floor force / weight = %.4f ± %.4f over %zu cycles\n",
                j["floor_force_balance"]["ratio"].get<double>(),
                j["floor_force_balance"]["ratio_error"].get<double>(),
                j["floor_force_balance"]["cycles"].get<std::size_t>());
  print_stats_report(j["stats"]);
}

}  // namespace

int run_ensemble(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir) {
  mpi::Comm& comm = mpi::Comm::world();
  EnsembleProtocol messages(comm);
  check_ensemble_scene(s);
  const int n = opt.replicas;
  if (comm.size() > n)
    throw Error("this MPI job has " + std::to_string(comm.size()) + " ranks but --replicas " +
                std::to_string(n) + ": give at least one replica per rank (--replicas ≥ mpirun -np)");
  messages.check_same_job(s, n, dir, opt.resume);
  const std::optional<io::RunLock> set_lock = claim_set_folder(comm, dir, n);
  std::vector<int> mine;
  for (int r = comm.rank(); r < n; r += comm.size()) mine.push_back(r);
  const ReplicaSet set{resolve(s), dir, n};
  const std::vector<std::uint64_t> hosts = messages.hosts();  // for the estimate (every rank takes part)
  double estimate_s = -1;
  if (!opt.quiet && comm.rank() == 0) {
    const EnsembleEstimate e = ensemble_estimate(set, hosts, opt.resume);
    std::printf("vibrobed: %s\n", e.text.c_str());
    std::fflush(stdout);
    estimate_s = e.wall_s;
  }
  const auto started_at = std::chrono::steady_clock::now();
  const std::optional<SavedStats> ref = set_reference(set, opt.resume);

  // Partial merges on rank 0, every checkpoint interval once every replica has checkpointed.
  const auto interval = std::chrono::duration<double>(60.0 * s.checkpoint_minutes);
  auto last_merge = std::chrono::steady_clock::now();
  bool news = false;
  ReplicaOptions ro;
  ro.resume = opt.resume;
  ro.progress = !opt.quiet && comm.rank() == 0;
  ro.stop = interrupt_flag();
  ro.started = [&] {
    io::make_dirs(dir);
    if (comm.rank() == 0) io::write_file_atomic(dir + "/scene.toml", scene::to_toml(s));
  };
  ro.on_checkpoint = [&](int r, const stats::StatsSet& st) { messages.keep(r, st); };
  ro.idle = [&] {
    news = messages.forward() || news;
    if (comm.rank() == 0 && news && static_cast<int>(messages.latest().size()) == n &&
        std::chrono::steady_clock::now() - last_merge > interval) {
      merge_replicas(set, s, messages.latest(), ref ? &*ref : nullptr, false);
      last_merge = std::chrono::steady_clock::now();
      news = false;
    }
  };
  ReplicaResults res;
  try {
    res = run_replicas(set, mine, ro);
  } catch (const Error& e) {
    if (comm.parallel()) comm.abort(2, e.what());
    throw;
  }
  messages.forward();  // the snapshots of the final checkpoints are superseded by the final statistics below
  if (comm.rank() != 0) return messages.send_final(res.interrupted, mine, res);
  const bool any_interrupted = messages.collect_finals(res.interrupted, mine, res);
  const int verdict = any_interrupted ? 130 : 0;
  // Partial fields also when interrupted (every replica has checkpointed): "complete": false.
  const nlohmann::json j = merge_replicas(set, s, messages.latest(), ref ? &*ref : nullptr, !any_interrupted);
  messages.send_verdict(verdict);
  if (verdict != 0) return verdict;
  if (!opt.quiet) print_ensemble_report(set, comm, wall_seconds_since(started_at), estimate_s, j);
  return 0;
}

}  // namespace vb::pipeline

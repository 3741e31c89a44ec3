#include "app/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "app/analyze.hpp"
#include "app/outputs.hpp"
#include "app/provenance.hpp"
#include "core/block_error.hpp"
#include "core/bytes.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_lock.hpp"
#include "mpi/comm.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

namespace vb::app {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

using Clock = std::chrono::steady_clock;

// Run bookkeeping that is not world state but must survive a resume.
struct Bookkeeping {
  double wall_seconds = 0;                // accumulated over every process that worked on this run
  double energy_at_measure = 0;           // J
  std::vector<double> cycle_floor_force;  // N, mean floor force of each measured cycle
  double impulse_at_cycle = 0;            // N·s, ledger reading at the last cycle boundary

  void save(ByteWriter& w) const {
    w.put<std::uint32_t>(1);
    w.put(wall_seconds);
    w.put(energy_at_measure);
    w.put_vec(cycle_floor_force);
    w.put(impulse_at_cycle);
  }
  void load(ByteReader& r) {
    if (r.get<std::uint32_t>() != 1) r.fail("unknown run bookkeeping version");
    wall_seconds = r.get<double>();
    energy_at_measure = r.get<double>();
    cycle_floor_force = r.get_vec<double>();
    impulse_at_cycle = r.get<double>();
  }
};

class Runner {
 public:
  // progress: print progress lines; report: print the closing report; reference: the no-intruder run whose
  // statistics supply n̄₀, K̄₀ to this run's analysis (or null).
  Runner(scene::SceneDef s, std::string dir, bool progress, bool report, const SavedStats* reference)
      : scene_(std::move(s)), dir_(std::move(dir)), quiet_(!progress), report_(report), reference_(reference),
        params_(scene::make_world_params(scene_)),
        world_(params_, scene::initial_particles(scene_, params_)) {
    settle_steps_ = std::llround(scene_.settle_seconds / params_.dt);
    measure_start_ = scene_.settle_cycles * params_.steps_per_cycle();
    ckpt_path_ = dir_ + "/checkpoint/state.ckpt";
    if (scene_.stats_enabled) stats_.emplace(stats_config(scene_, params_));
  }

  // A member of a replica set: its tag goes into the checkpoint and the summary.
  void set_replica(const ReplicaTag& t) { replica_ = t; }
  // Called on the simulation thread with the statistics after every checkpoint written (ensembles forward them).
  void set_checkpoint_listener(std::function<void(const stats::StatsSet&)> f) { listener_ = std::move(f); }

  void resume_from(const io::Checkpoint& c) {
    const auto* ws = c.find("world");
    const auto* bk = c.find("run");
    if (c.find("merged"))
      throw Error(dir_ + " holds merged statistics (from vibrobed merge or --replicas), not a run: continue a "
                         "replica set with --replicas N --resume, or resume the runs that were merged");
    if (!ws || !bk) throw Error("checkpoint " + ckpt_path_ + " lacks its world or run section");
    std::optional<ReplicaTag> saved_tag;
    if (const auto* t = c.find("replica")) {
      ByteReader rt(t->data(), t->size(), "checkpoint " + ckpt_path_ + " (replica)");
      saved_tag = ReplicaTag::from(rt);
    }
    if (saved_tag != replica_) {
      auto name = [](const std::optional<ReplicaTag>& t) {
        return t ? "replica " + std::to_string(t->index) + " of a set of " + std::to_string(t->of) : std::string("a single run");
      };
      throw Error("--resume: the run in " + dir_ + " is " + name(saved_tag) + ", not " + name(replica_) +
                  ": resume it as it was started (" +
                  (saved_tag ? "--replica " + std::to_string(saved_tag->index) + " --of " + std::to_string(saved_tag->of) +
                                   ", or --replicas " + std::to_string(saved_tag->of) + " on its set's folder"
                             : std::string("without --replica/--replicas")) +
                  ")");
    }
    ByteReader r(ws->data(), ws->size(), "checkpoint " + ckpt_path_ + " (world)");
    world_.load_state(r);
    ByteReader rb(bk->data(), bk->size(), "checkpoint " + ckpt_path_ + " (run)");
    book_.load(rb);
    const auto* st = c.find("stats");
    if (stats_ && !st)
      throw Error("--resume: the run in " + dir_ + " was started with stats.enabled = false; statistics cannot "
                  "start in the middle of a run: start a new run with them");
    if (!stats_ && st)
      throw Error("--resume: the run in " + dir_ + " collects statistics (stats.enabled = true); resume it with "
                  "the same [stats] settings (its scene.toml)");
    if (stats_) {
      ByteReader rs(st->data(), st->size(), "checkpoint " + ckpt_path_ + " (stats)");
      stats::StatsSet saved = stats::StatsSet::load(rs);
      std::string d = stats_->config().difference(saved.config());
      if (d.empty() && saved.config().block_cycles != stats_->config().block_cycles)
        d = "stats.block_cycles: " + std::to_string(saved.config().block_cycles) + " vs " +
            std::to_string(stats_->config().block_cycles);
      if (!d.empty())
        throw Error("--resume: the statistics in " + dir_ + " were configured differently (" + d +
                    "); resume with the [stats] settings of its scene.toml");
      stats_.emplace(std::move(saved));
    }
    // Measurement state follows from the clock; effects are not state (they only accumulate).
    measuring_ = world_.driving() && world_.drive_step() > measure_start_;
    if (measuring_) world_.set_effects(measuring_effects());
  }

  int run() {
    const std::int64_t target = (scene_.settle_cycles + scene_.cycles) * params_.steps_per_cycle();
    const std::int64_t spc = params_.steps_per_cycle();
    start_wall_ = Clock::now();
    last_ckpt_ = start_wall_;
    last_progress_ = start_wall_;
    steps_at_start_ = world_.step_count();
    const bool tty = ::isatty(STDERR_FILENO);
    while (true) {
      if (!world_.driving()) {
        if (world_.step_count() >= settle_steps_) {
          world_.start_drive();
          continue;
        }
      } else {
        const std::int64_t ds = world_.drive_step();
        if (ds == measure_start_ && !measuring_started()) begin_measurement();
        if (ds >= target) break;
      }
      world_.steps(steps_to_next_event(target));
      if (stats_ && measuring_ && world_.on_slice() && world_.drive_step() > measure_start_)
        stats_->observe(world_.sample(), (world_.drive_step() - measure_start_ - 1) / spc);
      if (world_.driving() && world_.slice() == 0 && measuring_started() &&
          world_.drive_step() > measure_start_) {
        const double imp = world_.ledger().floor_impulse_z;
        book_.cycle_floor_force.push_back((imp - book_.impulse_at_cycle) / params_.period());
        book_.impulse_at_cycle = imp;
      }
      // Every 1024 steps, and after SIGINT/SIGTERM at the end of the batch (at most 256 steps).
      if ((world_.step_count() & 1023) == 0 || g_interrupted) {
        const bool stop = monitor_ && !monitor_->on_tick(world_, stats_ ? &*stats_ : nullptr, measuring_);
        const auto now = Clock::now();
        if (g_interrupted || stop) {
          write_checkpoint(now);
          write_summary(false, true, now);
          std::fprintf(stderr, "\ninterrupted: checkpoint written at step %lld; continue with --resume\n",
                       static_cast<long long>(world_.step_count()));
          return 130;
        }
        if (now - last_ckpt_ > std::chrono::duration<double>(60.0 * scene_.checkpoint_minutes)) {
          write_checkpoint(now);
          write_summary(false, false, now);
        }
        if (!quiet_ && now - last_progress_ > std::chrono::duration<double>(tty ? 0.5 : 10.0)) {
          progress(now, target, tty);
          last_progress_ = now;
        }
      }
    }
    const auto now = Clock::now();
    write_checkpoint(now);
    write_summary(true, true, now);
    if (report_) report();
    return 0;
  }

  const std::optional<stats::StatsSet>& stats() const { return stats_; }
  void set_monitor(RunMonitor* m) { monitor_ = m; }

  std::int64_t driven_cycles_done() const {
    return world_.driving() ? std::max<std::int64_t>(0, world_.drive_step() / params_.steps_per_cycle() -
                                                            scene_.settle_cycles)
                            : 0;
  }

 private:
  // Steps to the next point where the loop has work: a phase slice (samples, cycle bookkeeping, the start of
  // the drive and of the measurement), a multiple of 1024 steps (monitor, checkpoint, progress), the end. The
  // World runs them as one batch (World::steps, one pass over the particles less per step); at most 256, so
  // that SIGINT/SIGTERM is seen within a fraction of a second even in a large bed.
  std::int64_t steps_to_next_event(std::int64_t target) const {
    std::int64_t k = 1024 - (world_.step_count() & 1023);
    if (!world_.driving()) {
      k = std::min(k, settle_steps_ - world_.step_count());
    } else {
      const std::int64_t ds = world_.drive_step(), m = params_.steps_per_slice;
      k = std::min({k, m - ds % m, target - ds});
    }
    return std::clamp<std::int64_t>(k, 1, 256);
  }
  bool measuring_started() const { return measuring_; }
  // The ledger is cheap and on for every measured run; the intruder impulse only when an observer needs it.
  dem::Effects measuring_effects() const {
    return {.ledger = true, .intruder_impulse = stats_ && stats_->needs_impulse()};
  }
  void begin_measurement() {
    world_.set_effects(measuring_effects());
    world_.reset_ledger();
    book_.energy_at_measure = world_.energy();
    book_.impulse_at_cycle = 0;
    book_.cycle_floor_force.clear();
    measuring_ = true;
  }

  double wall_total(Clock::time_point now) const {
    return book_.wall_seconds + std::chrono::duration<double>(now - start_wall_).count();
  }

  void write_checkpoint(Clock::time_point now) {
    io::Checkpoint c;
    c.physics_hash = scene::physics_hash(scene_);
    c.physics_toml = scene::physics_toml(scene_);
    ByteWriter w;
    world_.save_state(w);
    c.sections.emplace_back("world", std::move(w.data()));
    Bookkeeping b = book_;
    b.wall_seconds = wall_total(now);
    ByteWriter wb;
    b.save(wb);
    c.sections.emplace_back("run", std::move(wb.data()));
    if (stats_) {
      fill_balance();
      ByteWriter ws;
      stats_->save(ws);
      c.sections.emplace_back("stats", std::move(ws.data()));
    }
    if (replica_) c.sections.emplace_back("replica", replica_->bytes());
    io::write_checkpoint(ckpt_path_, c);
    last_ckpt_ = now;
    if (listener_ && stats_) listener_(*stats_);
  }

  nlohmann::json summary(bool complete, Clock::time_point now) const {
    using nlohmann::json;
    const auto& p = world_.particles();
    const double weight = world_.total_mass() * params_.gravity;
    const double wall = wall_total(now);
    const double sim = static_cast<double>(world_.step_count()) * params_.dt;
    json j;
    j["scene"] = scene_.name;
    j["producer"] = producer(scene_);
    j["complete"] = complete;
    j["state_hash"] = hex64(world_.state_hash());
    j["physics_hash"] = hex64(scene::physics_hash(scene_));
    if (replica_) j["replica"] = replica_->json();
    j["particles"] = p.size();
    j["hosts"] = scene_.host_count();
    j["intruders"] = scene_.intruder_count();
    j["steps"] = world_.step_count();
    j["dt"] = params_.dt;
    j["steps_per_cycle"] = params_.steps_per_cycle();
    j["sim_seconds"] = sim;
    j["measured_cycles"] = driven_cycles_done();
    j["measured_seconds"] = static_cast<double>(driven_cycles_done()) * params_.period();
    j["wall_seconds"] = wall;
    j["ns_per_particle_step"] = wall / (static_cast<double>(world_.step_count()) * p.size()) * 1e9;
    j["max_overlap_over_d"] = world_.worst_overlap().ratio;
    j["neighbor_rebuilds"] = world_.neighbors().builds();
    if (measuring_ && !book_.cycle_floor_force.empty() && weight > 0) {
      const MeanError f = block_mean_error(book_.cycle_floor_force);
      j["floor_force_balance"] = {{"mean_floor_force_N", f.mean},
                                  {"error_N", f.error},
                                  {"weight_N", weight},
                                  {"ratio", f.mean / weight},
                                  {"ratio_error", f.error / weight},
                                  {"cycles", f.n},
                                  {"n_effective", f.n_effective}};
    }
    if (measuring_) {
      const auto& l = world_.ledger();
      const double de = world_.energy() - book_.energy_at_measure;
      j["energy_balance"] = {{"injected_J", l.floor_work},
                             {"dissipated_J", l.dissipated},
                             {"energy_change_J", de},
                             {"residual_over_injected",
                              l.floor_work != 0 ? (l.floor_work - l.dissipated - de) / l.floor_work : 0.0},
                             {"seconds", l.time}};
    }
    double zc = 0;
    for (Index i = 0; i < p.size(); ++i) zc += p.z[i] * p.mass[i];
    j["center_of_mass_height_m"] = zc / world_.total_mass();
    std::vector<double> iz;
    for (Index i : world_.neighbors().large()) iz.push_back(p.z[i]);
    j["intruder_heights_m"] = iz;
    return j;
  }

  // The ledger of this run as the statistics carry it (merged runs concatenate and add these).
  void fill_balance() {
    stats::Balance& b = stats_->balance;
    b.cycle_floor_force = book_.cycle_floor_force;
    b.weight = world_.total_mass() * params_.gravity;
    if (measuring_) {
      const auto& l = world_.ledger();
      b.injected = l.floor_work;
      b.dissipated = l.dissipated;
      b.energy_change = world_.energy() - book_.energy_at_measure;
      b.seconds = l.time;
    }
  }

  // analyse: also write the fields and the statistics (at the end and on interrupt, not at every checkpoint).
  void write_summary(bool complete, bool analyse, Clock::time_point now) {
    nlohmann::json j = summary(complete, now);
    if (analyse && stats_ && measuring_) {
      fill_balance();
      j["stats"] = write_analysis(dir_, *stats_, reference_, scene::physics_toml(scene_));
    }
    io::write_file_atomic(dir_ + "/summary.json", j.dump(2) + "\n");
    last_summary_ = std::move(j);
  }

  void progress(Clock::time_point now, std::int64_t target, bool tty) const {
    const std::int64_t total = settle_steps_ + target;
    const std::int64_t done = world_.driving() ? settle_steps_ + world_.drive_step() : world_.step_count();
    const double el = std::chrono::duration<double>(now - start_wall_).count();
    const double rate = (world_.step_count() - steps_at_start_) / std::max(el, 1e-9);  // steps / s
    const double eta = (total - done) / std::max(rate, 1e-9);
    std::fprintf(stderr, "%s%5.1f%%  t = %.3f s simulated  %.2f sim s / wall s  ETA %.0f s%s",
                 tty ? "\r" : "", 100.0 * done / std::max<std::int64_t>(total, 1),
                 world_.step_count() * params_.dt, rate * params_.dt, eta, tty ? "   " : "\n");
  }

  void report() const {
    const nlohmann::json& j = last_summary_;
    std::printf("\nvibrobed: %s → %s\n", scene_.name.c_str(), dir_.c_str());
    std::printf("  %lld particles (%d hosts, %d intruders), dt = %.4g s (T/%lld), %lld steps, %.4g s simulated\n",
                static_cast<long long>(world_.particles().size()), scene_.host_count(), scene_.intruder_count(),
                params_.dt, static_cast<long long>(params_.steps_per_cycle()),
                static_cast<long long>(world_.step_count()), j["sim_seconds"].get<double>());
    std::printf("  measured %lld driven cycles after %lld settling cycles; wall %.2f s (%.2f ns per particle-step)\n",
                static_cast<long long>(driven_cycles_done()), static_cast<long long>(scene_.settle_cycles),
                j["wall_seconds"].get<double>(), j["ns_per_particle_step"].get<double>());
    std::printf("  largest overlap %.3g of a diameter; centre of mass at %.2f mm\n",
                j["max_overlap_over_d"].get<double>(), 1e3 * j["center_of_mass_height_m"].get<double>());
    if (j.contains("floor_force_balance")) {
      const auto& f = j["floor_force_balance"];
      std::printf("  floor force / weight = %.4f ± %.4f over %zu cycles\n", f["ratio"].get<double>(),
                  f["ratio_error"].get<double>(), f["cycles"].get<std::size_t>());
    }
    if (j.contains("energy_balance")) {
      const auto& e = j["energy_balance"];
      std::printf("  energy: injected %.4g J, dissipated %.4g J, change %.3g J (residual %.2g of injected)\n",
                  e["injected_J"].get<double>(), e["dissipated_J"].get<double>(),
                  e["energy_change_J"].get<double>(), e["residual_over_injected"].get<double>());
    }
    if (j.contains("stats")) print_stats_report(j["stats"]);
    std::printf("  state_hash %s; summary in %s/summary.json\n", j["state_hash"].get<std::string>().c_str(),
                dir_.c_str());
  }

  scene::SceneDef scene_;
  std::string dir_;
  bool quiet_;
  bool report_;
  const SavedStats* reference_;
  dem::WorldParams params_;
  dem::World world_;
  Bookkeeping book_;
  std::optional<stats::StatsSet> stats_;
  nlohmann::json last_summary_;
  RunMonitor* monitor_ = nullptr;
  std::optional<ReplicaTag> replica_;
  std::function<void(const stats::StatsSet&)> listener_;
  bool measuring_ = false;
  std::int64_t settle_steps_ = 0, measure_start_ = 0, steps_at_start_ = 0;
  std::string ckpt_path_;
  Clock::time_point start_wall_, last_ckpt_, last_progress_;

  friend int vb::app::run_resolved(const RunOptions&, const scene::SceneDef&, const std::string&);
};

}  // namespace

scene::SceneDef resolve_scene(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  return path ? scene::load_scene_file(*path, sets) : scene::default_scene(sets);
}

std::uint64_t replica_seed(std::uint64_t seed, int r) {
  if (r == 0) return seed;
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(r);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return z & ((std::uint64_t{1} << 62) - 1);
}

namespace {

// A run folder taken for this run: its lock (held while the run writes) and the checkpoint to resume from.
struct PreparedDir {
  io::RunLock lock;
  std::optional<io::Checkpoint> checkpoint;
};

// Locks the folder (refusing one that another run is using), then the checks that keep a run folder from
// being overwritten or continued with other physics.
PreparedDir prepare_dir(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir) {
  const std::string ckpt = dir + "/checkpoint/state.ckpt";
  if (opt.resume && !io::file_exists(ckpt))  // before the lock, which would create the folder
    throw Error("--resume: " + ckpt + " does not exist; run without --resume to start this run");
  PreparedDir p{io::RunLock(dir), std::nullopt};
  std::optional<io::Checkpoint>& c = p.checkpoint;
  if (opt.resume) {
    if (!io::file_exists(ckpt))
      throw Error("--resume: " + ckpt + " does not exist; run without --resume to start this run");
    c = io::read_checkpoint(ckpt);
    if (c->physics_hash != scene::physics_hash(s))
      throw Error("--resume: the checkpoint in " + dir + " was made by different physics (" +
                  scene::physics_difference(c->physics_toml, scene::physics_toml(s)) +
                  "); resume with the scene that made it (" + dir + "/scene.toml), or start a new --out");
  } else if (io::file_exists(ckpt)) {
    throw Error(dir + " already holds a run (" + ckpt + "); continue it with --resume, or choose another --out");
  }
  return p;
}

// The reference run whose lab-frame statistics serve an intruder run (stats.reference), checked before any
// simulation starts.
// Also refuses a [stats] section that does not make a grid, before any folder is made.
std::optional<SavedStats> reference_for(const scene::SceneDef& s) {
  if (!s.stats_enabled) return std::nullopt;
  const stats::Config c = stats_config(s, scene::make_world_params(s));
  if (s.stats_reference.empty() || s.intruder_count() == 0) return std::nullopt;
  return load_reference(s.stats_reference, scene::physics_toml(s), c);
}

int run_with_guard(Runner& r, const std::string& dir) {
  try {
    return r.run();
  } catch (const dem::GuardError& e) {
    throw Error(std::string(e.what()) + "\n(the last good checkpoint, if any, is " + dir +
                "/checkpoint/state.ckpt; it was not touched)");
  }
}

// Message tags of an ensemble job (MPI): a replica's statistics after one of its checkpoints, and a rank's
// last word (its replicas' final statistics, or that it was interrupted), and rank 0's verdict.
constexpr int kTagSnapshot = 11, kTagFinal = 12, kTagVerdict = 13;

// One replica's statistics on the wire: u32 replica index, u64 length, the saved StatsSet.
void pack_stats(ByteWriter& w, int r, const std::vector<unsigned char>& saved) {
  w.put<std::uint32_t>(static_cast<std::uint32_t>(r));
  w.put_vec(saved);
}
std::vector<unsigned char> saved_bytes(const stats::StatsSet& st) {
  ByteWriter w;
  st.save(w);
  return w.data();
}
stats::StatsSet load_saved(const std::vector<unsigned char>& b, const std::string& what) {
  ByteReader r(b.data(), b.size(), what);
  return stats::StatsSet::load(r);
}

constexpr int kMaxReplicas = 4096;

// N seeded replicas, each a normal run folder DIR/replicas/r<k> (replica k of N), their statistics merged into
// DIR in replica order. Threads run the replicas of one process (each World stays single-threaded and
// deterministic); in an MPI job (`mpirun -np P`) rank p runs the replicas k with k mod P = p on its threads,
// and rank 0 merges: at every checkpoint interval from the replicas' latest checkpointed statistics (partial
// fields, summary.json "complete": false) and at the end. Merging is always replica 0 first, then 1, 2, …:
// the same sums whatever ran where, so the result is bit-identical to threads alone or to `vibrobed merge` of
// the members. A failing replica ends the whole job with its message; an interrupted one (Ctrl-C, SIGTERM)
// leaves every replica checkpointed for --resume.
int run_replicas(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir) {
  mpi::Comm& comm = mpi::Comm::world();
  if (!s.stats_enabled)
    throw Error("--replicas merges the replicas' statistics: enable them with --set stats.enabled=true (or "
                "[stats] enabled = true in the scene)");
  const int n = opt.replicas;
  if (comm.size() > n)
    throw Error("this MPI job has " + std::to_string(comm.size()) + " ranks but --replicas " + std::to_string(n) +
                ": give at least one replica per rank (--replicas ≥ mpirun -np)");
  {
    // Every rank must run the same job: the same physics, length, replica count, folder and resume.
    Hasher h;
    h.value(scene::physics_hash(s));
    h.value(s.cycles);
    h.value(n);
    h.text(dir);
    h.value(opt.resume);
    const auto all = comm.all_gather(h.digest());
    for (int k = 1; k < comm.size(); ++k)
      if (all[k] != all[0])
        throw Error("rank " + std::to_string(k) + " of this MPI job was given another scene, length, --replicas, "
                    "--out or --resume than rank 0: every rank must run the same command");
  }
  const std::string own = dir + "/checkpoint/state.ckpt";
  if (io::file_exists(own) && io::read_checkpoint(own).find("world"))
    throw Error(dir + " holds a single run (" + own + "); give --replicas another --out folder");
  std::vector<int> mine;
  for (int r = comm.rank(); r < n; r += comm.size()) mine.push_back(r);
  const std::size_t m = mine.size();
  std::vector<scene::SceneDef> scenes(m, s);
  std::vector<std::string> dirs(m);
  const std::optional<SavedStats> ref = reference_for(s);
  std::vector<PreparedDir> prepared;
  for (std::size_t i = 0; i < m; ++i) {
    scenes[i].seed = replica_seed(s.seed, mine[i]);
    dirs[i] = dir + "/replicas/r" + std::to_string(mine[i]);
    prepared.push_back(prepare_dir(opt, scenes[i], dirs[i]));
  }
  const bool talk = !opt.quiet && comm.rank() == 0;
  // The latest checkpointed statistics of each replica of this process, for the partial merges.
  std::mutex snap_mutex;
  std::map<int, std::vector<unsigned char>> fresh;  // replica → saved StatsSet, not yet forwarded
  std::vector<std::unique_ptr<Runner>> runners;
  for (std::size_t i = 0; i < m; ++i) {
    const int r = mine[i];
    io::make_dirs(dirs[i] + "/checkpoint");
    runners.push_back(std::make_unique<Runner>(scenes[i], dirs[i], talk && r == 0, false, ref ? &*ref : nullptr));
    runners[i]->set_replica({r, n, s.seed});
    runners[i]->set_checkpoint_listener([&, r](const stats::StatsSet& st) {
      std::vector<unsigned char> b = saved_bytes(st);
      std::lock_guard<std::mutex> lock(snap_mutex);
      fresh[r] = std::move(b);
    });
    if (prepared[i].checkpoint) {
      runners[i]->resume_from(*prepared[i].checkpoint);
      if (runners[i]->driven_cycles_done() > s.cycles)
        throw Error("--resume: the run in " + dirs[i] + " already has " +
                    std::to_string(runners[i]->driven_cycles_done()) + " measured cycles, more than the " +
                    std::to_string(s.cycles) + " requested");
    }
    io::write_file_atomic(dirs[i] + "/scene.toml", scene::to_toml(scenes[i]));
  }
  if (comm.rank() == 0) io::write_file_atomic(dir + "/scene.toml", scene::to_toml(s));
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  std::vector<int> rc(m, 0);
  std::vector<std::exception_ptr> err(m);
  std::atomic<std::size_t> finished{0};
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < m; ++i)
    threads.emplace_back([&, i] {
      try {
        rc[i] = run_with_guard(*runners[i], dirs[i]);
      } catch (...) {
        err[i] = std::current_exception();
      }
      ++finished;
    });

  // Rank 0: the latest statistics of every replica, and the partial merges made from them.
  std::map<int, std::vector<unsigned char>> latest;
  std::vector<std::string> all_dirs(n);
  for (int r = 0; r < n; ++r) all_dirs[r] = dir + "/replicas/r" + std::to_string(r);
  auto merge_latest = [&](bool complete) {
    SavedStats merged{dir, scene::physics_toml(s), scene::physics_hash(s), load_saved(latest.at(0), "replica 0"),
                      {}, std::nullopt};
    scene::SceneDef sr = s;
    for (int r = 0; r < n; ++r) {
      sr.seed = replica_seed(s.seed, r);
      merged.run_hashes.push_back(scene::physics_hash(sr));
      if (r > 0) merged.set.merge(load_saved(latest.at(r), "replica " + std::to_string(r)));
    }
    return write_merged(dir, merged, all_dirs, scene::to_toml(s), ref ? &*ref : nullptr, complete);
  };
  auto take_fresh = [&] {
    std::map<int, std::vector<unsigned char>> f;
    std::lock_guard<std::mutex> lock(snap_mutex);
    f.swap(fresh);
    return f;
  };
  // Hands this process's fresh snapshots to rank 0 (rank 0 keeps its own, and receives the others'); true when
  // rank 0 got something new.
  auto forward = [&] {
    bool got = false;
    for (auto& [r, b] : take_fresh()) {
      if (comm.rank() == 0) {
        latest[r] = std::move(b);
        got = true;
      } else {
        ByteWriter w;
        pack_stats(w, r, b);
        comm.send(0, kTagSnapshot, w.data());
      }
    }
    if (comm.rank() != 0) return false;
    while (auto msg = comm.poll(kTagSnapshot)) {
      ByteReader rd(msg->bytes.data(), msg->bytes.size(), "a replica's statistics from rank " + std::to_string(msg->source));
      const int r = static_cast<int>(rd.get<std::uint32_t>());
      latest[r] = rd.get_vec<unsigned char>();
      got = true;
    }
    return got;
  };
  const auto interval = std::chrono::duration<double>(60.0 * s.checkpoint_minutes);
  auto last_merge = Clock::now();
  bool news = false;
  while (finished < m) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    news = forward() || news;
    if (comm.rank() == 0 && news && static_cast<int>(latest.size()) == n && Clock::now() - last_merge > interval) {
      merge_latest(false);
      last_merge = Clock::now();
      news = false;
    }
  }
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < m; ++i)
    if (err[i]) {
      std::string what;
      try {
        std::rethrow_exception(err[i]);
      } catch (const std::exception& e) {
        what = e.what();
      }
      const std::string msg = "replica " + std::to_string(mine[i]) + " (" + dirs[i] + "): " + what;
      if (comm.parallel()) comm.abort(2, msg);
      throw Error(msg);
    }
  forward();  // the snapshots of the final checkpoints are superseded by the final statistics below
  const bool interrupted = std::find(rc.begin(), rc.end(), 130) != rc.end();
  // Every rank's last word to rank 0: interrupted or not, and its replicas' final statistics.
  int verdict = 0;
  if (comm.rank() != 0) {
    ByteWriter w;
    w.put<std::uint8_t>(interrupted);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(m));
    for (std::size_t i = 0; i < m; ++i) pack_stats(w, mine[i], saved_bytes(*runners[i]->stats()));
    comm.send(0, kTagFinal, w.data());
    const mpi::Message v = comm.receive(0, kTagVerdict);
    ByteReader rv(v.bytes.data(), v.bytes.size(), "rank 0's verdict");
    return rv.get<std::int32_t>();
  }
  bool any_interrupted = interrupted;
  for (std::size_t i = 0; i < m; ++i) latest[mine[i]] = saved_bytes(*runners[i]->stats());
  for (int left = comm.size() - 1; left > 0;) {
    forward();  // late snapshots: drained, and replaced by the finals
    if (auto msg = comm.poll(kTagFinal)) {
      ByteReader rd(msg->bytes.data(), msg->bytes.size(), "final statistics from rank " + std::to_string(msg->source));
      any_interrupted = any_interrupted || rd.get<std::uint8_t>() != 0;
      const auto count = rd.get<std::uint32_t>();
      for (std::uint32_t q = 0; q < count; ++q) {
        const int r = static_cast<int>(rd.get<std::uint32_t>());
        latest[r] = rd.get_vec<unsigned char>();
      }
      --left;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  verdict = any_interrupted ? 130 : 0;
  // Partial fields also when interrupted (every replica has checkpointed): "complete": false.
  const nlohmann::json j = merge_latest(!any_interrupted);
  for (int k = 1; k < comm.size(); ++k) {
    ByteWriter w;
    w.put<std::int32_t>(verdict);
    comm.send(k, kTagVerdict, w.data());
  }
  if (verdict != 0) return verdict;
  if (!opt.quiet) {
    const std::string ranks = comm.parallel() ? " on " + std::to_string(comm.size()) + " MPI ranks" : "";
    std::printf("\nvibrobed: %s, %d replicas%s → %s (replica folders in %s/replicas)\n", s.name.c_str(), n,
                ranks.c_str(), dir.c_str(), dir.c_str());
    if (j.contains("floor_force_balance"))
      std::printf("  floor force / weight = %.4f ± %.4f over %zu cycles\n",
                  j["floor_force_balance"]["ratio"].get<double>(), j["floor_force_balance"]["ratio_error"].get<double>(),
                  j["floor_force_balance"]["cycles"].get<std::size_t>());
    print_stats_report(j["stats"]);
  }
  return 0;
}

}  // namespace

int run_scene(const RunOptions& opt) {
  std::optional<std::string> path = opt.scene_path;
  std::string dir = opt.out_dir;
  if (opt.resume && !path && !dir.empty() && io::file_exists(dir + "/scene.toml")) path = dir + "/scene.toml";
  scene::SceneDef s = resolve_scene(path, opt.sets);
  if (opt.cycles && opt.seconds) throw Error("give --cycles or --seconds, not both");
  if (opt.cycles) scene::apply_flag(s, "--cycles", "run.cycles", *opt.cycles);
  if (opt.seconds) scene::apply_flag(s, "--seconds", "run.seconds", *opt.seconds);
  if (opt.replicas < 1 || opt.replicas > kMaxReplicas)
    throw Error("--replicas " + std::to_string(opt.replicas) + " is out of range: allowed 1 … " +
                std::to_string(kMaxReplicas));
  if (dir.empty()) dir = "out/" + s.name;
  const mpi::Comm& comm = mpi::Comm::world();
  if (opt.replica_of) {
    // One member of a replica set (an array job): seeded as --replicas seeds member K, tagged "K of R".
    const int k = opt.replica.value_or(-1), of = *opt.replica_of;
    if (opt.replicas > 1) throw Error("give --replicas N (a whole set here) or --replica K --of N (one member), not both");
    if (of < 1 || of > kMaxReplicas)
      throw Error("--of " + std::to_string(of) + " is out of range: allowed 1 … " + std::to_string(kMaxReplicas));
    if (k < 0 || k >= of)
      throw Error("--replica " + std::to_string(k) + " is out of range for --of " + std::to_string(of) +
                  ": members are numbered 0 … " + std::to_string(of - 1));
    if (comm.parallel())
      throw Error("--replica K --of N runs one member in one process; under mpirun use --replicas N instead");
    if (!s.stats_enabled)
      throw Error("--replica K --of N makes a member of a set to merge: enable statistics with --set "
                  "stats.enabled=true (or [stats] enabled = true in the scene)");
    RunOptions o = opt;
    o.replica_tag = ReplicaTag{k, of, s.seed};
    s.seed = replica_seed(s.seed, k);
    return run_resolved(o, s, dir);
  }
  if (opt.replica) throw Error("--replica K needs --of N, the size of the set");
  if (opt.replicas > 1) return run_replicas(opt, s, dir);
  if (comm.parallel())
    throw Error("this is an MPI job of " + std::to_string(comm.size()) + " ranks, but a single run has nothing to "
                "spread over them: give --replicas N (N ≥ " + std::to_string(comm.size()) + ")");
  if (!s.outputs.empty()) return run_outputs(opt, s, dir);
  return run_resolved(opt, s, dir);
}

int run_resolved(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir) {
  const std::optional<SavedStats> ref = reference_for(s);
  const PreparedDir prepared = prepare_dir(opt, s, dir);
  const std::optional<io::Checkpoint>& c = prepared.checkpoint;
  io::make_dirs(dir + "/checkpoint");
  Runner r(s, dir, !opt.quiet, !opt.quiet, ref ? &*ref : nullptr);
  if (opt.replica_tag) r.set_replica(*opt.replica_tag);
  if (c) {
    r.resume_from(*c);
    if (r.driven_cycles_done() > s.cycles)
      throw Error("--resume: the run in " + dir + " already has " + std::to_string(r.driven_cycles_done()) +
                  " measured cycles, more than the " + std::to_string(s.cycles) + " requested");
  }
  io::write_file_atomic(dir + "/scene.toml", scene::to_toml(s));
  r.set_monitor(opt.monitor);
  // A monitored run (the viewer) leaves Ctrl-C to its monitor, which stops the run through on_tick.
  if (!opt.monitor) {
    std::signal(SIGINT, on_sigint);
    std::signal(SIGTERM, on_sigint);
  }
  return run_with_guard(r, dir);
}

}  // namespace vb::app

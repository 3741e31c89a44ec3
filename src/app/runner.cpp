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
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "app/analyze.hpp"
#include "app/outputs.hpp"
#include "core/block_error.hpp"
#include "core/bytes.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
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

  void resume_from(const io::Checkpoint& c) {
    const auto* ws = c.find("world");
    const auto* bk = c.find("run");
    if (c.find("merged"))
      throw Error(dir_ + " holds merged statistics (from vibrobed merge or --replicas), not a run: continue a "
                         "replica set with --replicas N --resume, or resume the runs that were merged");
    if (!ws || !bk) throw Error("checkpoint " + ckpt_path_ + " lacks its world or run section");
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
    io::write_checkpoint(ckpt_path_, c);
    last_ckpt_ = now;
  }

  nlohmann::json summary(bool complete, Clock::time_point now) const {
    using nlohmann::json;
    const auto& p = world_.particles();
    const double weight = world_.total_mass() * params_.gravity;
    const double wall = wall_total(now);
    const double sim = static_cast<double>(world_.step_count()) * params_.dt;
    json j;
    j["scene"] = scene_.name;
    j["complete"] = complete;
    j["state_hash"] = hex64(world_.state_hash());
    j["physics_hash"] = hex64(scene::physics_hash(scene_));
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
      j["stats"] = write_analysis(dir_, *stats_, reference_);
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

// The checkpoint to resume from (with --resume), after the checks that keep a run folder from being
// overwritten or continued with other physics.
std::optional<io::Checkpoint> prepare_dir(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir) {
  const std::string ckpt = dir + "/checkpoint/state.ckpt";
  std::optional<io::Checkpoint> c;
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
  return c;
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

// N seeded replicas on N threads (threads only across replicas: each World stays single-threaded and
// deterministic), each a normal run folder DIR/replicas/r<k>; their statistics merged into DIR.
int run_replicas(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir) {
  if (!s.stats_enabled)
    throw Error("--replicas merges the replicas' statistics: enable them with --set stats.enabled=true (or "
                "[stats] enabled = true in the scene)");
  const std::string own = dir + "/checkpoint/state.ckpt";
  if (io::file_exists(own) && io::read_checkpoint(own).find("world"))
    throw Error(dir + " holds a single run (" + own + "); give --replicas another --out folder");
  const int n = opt.replicas;
  std::vector<scene::SceneDef> scenes(n, s);
  std::vector<std::string> dirs(n);
  std::vector<std::optional<io::Checkpoint>> ckpts(n);
  for (int r = 0; r < n; ++r) {
    scenes[r].seed = replica_seed(s.seed, r);
    dirs[r] = dir + "/replicas/r" + std::to_string(r);
    ckpts[r] = prepare_dir(opt, scenes[r], dirs[r]);
  }
  const std::optional<SavedStats> ref = reference_for(s);
  std::vector<std::unique_ptr<Runner>> runners;
  for (int r = 0; r < n; ++r) {
    io::make_dirs(dirs[r] + "/checkpoint");
    runners.push_back(std::make_unique<Runner>(scenes[r], dirs[r], r == 0 && !opt.quiet, false, ref ? &*ref : nullptr));
    if (ckpts[r]) {
      runners[r]->resume_from(*ckpts[r]);
      if (runners[r]->driven_cycles_done() > s.cycles)
        throw Error("--resume: the run in " + dirs[r] + " already has " +
                    std::to_string(runners[r]->driven_cycles_done()) + " measured cycles, more than the " +
                    std::to_string(s.cycles) + " requested");
    }
    io::write_file_atomic(dirs[r] + "/scene.toml", scene::to_toml(scenes[r]));
  }
  io::write_file_atomic(dir + "/scene.toml", scene::to_toml(s));
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  std::vector<int> rc(n, 0);
  std::vector<std::exception_ptr> err(n);
  {
    std::vector<std::thread> threads;
    for (int r = 0; r < n; ++r)
      threads.emplace_back([&, r] {
        try {
          rc[r] = run_with_guard(*runners[r], dirs[r]);
        } catch (...) {
          err[r] = std::current_exception();
        }
      });
    for (auto& t : threads) t.join();
  }
  for (int r = 0; r < n; ++r)
    if (err[r]) {
      try {
        std::rethrow_exception(err[r]);
      } catch (const Error& e) {
        throw Error("replica " + std::to_string(r) + " (" + dirs[r] + "): " + e.what());
      }
    }
  if (std::find(rc.begin(), rc.end(), 130) != rc.end()) return 130;
  SavedStats merged{dir, scene::physics_toml(scenes[0]), scene::physics_hash(scenes[0]), *runners[0]->stats(),
                    {scene::physics_hash(scenes[0])}};
  for (int r = 1; r < n; ++r) {
    merged.set.merge(*runners[r]->stats());
    merged.run_hashes.push_back(scene::physics_hash(scenes[r]));
  }
  const nlohmann::json j = write_merged(dir, merged, dirs, scene::to_toml(s), ref ? &*ref : nullptr);
  if (!opt.quiet) {
    std::printf("\nvibrobed: %s, %d replicas → %s (replica folders in %s/replicas)\n", s.name.c_str(), n, dir.c_str(),
                dir.c_str());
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
  if (opt.cycles) s.cycles = *opt.cycles;
  if (opt.seconds) s.cycles = std::llround(*opt.seconds * s.frequency);
  if (opt.replicas < 1 || opt.replicas > 4096)
    throw Error("--replicas " + std::to_string(opt.replicas) + " is out of range: allowed 1 … 4096");
  if (dir.empty()) dir = "out/" + s.name;
  if (opt.replicas > 1) return run_replicas(opt, s, dir);
  if (!s.outputs.empty()) return run_outputs(opt, s, dir);
  return run_resolved(opt, s, dir);
}

int run_resolved(const RunOptions& opt, const scene::SceneDef& s, const std::string& dir) {
  std::optional<io::Checkpoint> c = prepare_dir(opt, s, dir);
  const std::optional<SavedStats> ref = reference_for(s);
  io::make_dirs(dir + "/checkpoint");
  Runner r(s, dir, !opt.quiet, !opt.quiet, ref ? &*ref : nullptr);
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

#include "app/runner.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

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
  Runner(scene::SceneDef s, std::string dir, bool quiet)
      : scene_(std::move(s)), dir_(std::move(dir)), quiet_(quiet),
        params_(scene::make_world_params(scene_)),
        world_(params_, scene::initial_particles(scene_, params_)) {
    settle_steps_ = std::llround(scene_.settle_seconds / params_.dt);
    measure_start_ = scene_.settle_cycles * params_.steps_per_cycle();
    ckpt_path_ = dir_ + "/checkpoint/state.ckpt";
  }

  void resume_from(const io::Checkpoint& c) {
    const auto* ws = c.find("world");
    const auto* bk = c.find("run");
    if (!ws || !bk) throw Error("checkpoint " + ckpt_path_ + " lacks its world or run section");
    ByteReader r(ws->data(), ws->size(), "checkpoint " + ckpt_path_ + " (world)");
    world_.load_state(r);
    ByteReader rb(bk->data(), bk->size(), "checkpoint " + ckpt_path_ + " (run)");
    book_.load(rb);
    // Measurement state follows from the clock; effects are not state (they only accumulate).
    measuring_ = world_.driving() && world_.drive_step() > measure_start_;
    if (measuring_) world_.set_effects({.ledger = true, .intruder_impulse = false});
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
      world_.step();
      if (world_.driving() && world_.slice() == 0 && measuring_started() &&
          world_.drive_step() > measure_start_) {
        const double imp = world_.ledger().floor_impulse_z;
        book_.cycle_floor_force.push_back((imp - book_.impulse_at_cycle) / params_.period());
        book_.impulse_at_cycle = imp;
      }
      if ((world_.step_count() & 1023) == 0) {
        const auto now = Clock::now();
        if (g_interrupted) {
          write_checkpoint(now);
          write_summary(false, now);
          std::fprintf(stderr, "\ninterrupted: checkpoint written at step %lld; continue with --resume\n",
                       static_cast<long long>(world_.step_count()));
          return 130;
        }
        if (now - last_ckpt_ > std::chrono::duration<double>(60.0 * scene_.checkpoint_minutes)) {
          write_checkpoint(now);
          write_summary(false, now);
        }
        if (!quiet_ && now - last_progress_ > std::chrono::duration<double>(tty ? 0.5 : 10.0)) {
          progress(now, target, tty);
          last_progress_ = now;
        }
      }
    }
    const auto now = Clock::now();
    write_checkpoint(now);
    write_summary(true, now);
    if (!quiet_) report(now);
    return 0;
  }

  std::int64_t driven_cycles_done() const {
    return world_.driving() ? std::max<std::int64_t>(0, world_.drive_step() / params_.steps_per_cycle() -
                                                            scene_.settle_cycles)
                            : 0;
  }

 private:
  bool measuring_started() const { return measuring_; }
  void begin_measurement() {
    world_.set_effects({.ledger = true, .intruder_impulse = false});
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

  void write_summary(bool complete, Clock::time_point now) const {
    io::write_file_atomic(dir_ + "/summary.json", summary(complete, now).dump(2) + "\n");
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

  void report(Clock::time_point now) const {
    const nlohmann::json j = summary(true, now);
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
    std::printf("  state_hash %s; summary in %s/summary.json\n", j["state_hash"].get<std::string>().c_str(),
                dir_.c_str());
  }

  scene::SceneDef scene_;
  std::string dir_;
  bool quiet_;
  dem::WorldParams params_;
  dem::World world_;
  Bookkeeping book_;
  bool measuring_ = false;
  std::int64_t settle_steps_ = 0, measure_start_ = 0, steps_at_start_ = 0;
  std::string ckpt_path_;
  Clock::time_point start_wall_, last_ckpt_, last_progress_;

  friend int vb::app::run_scene(const RunOptions&);
};

}  // namespace

scene::SceneDef resolve_scene(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  return path ? scene::load_scene_file(*path, sets) : scene::default_scene(sets);
}

int run_scene(const RunOptions& opt) {
  std::optional<std::string> path = opt.scene_path;
  std::string dir = opt.out_dir;
  if (opt.resume && !path && !dir.empty() && io::file_exists(dir + "/scene.toml")) path = dir + "/scene.toml";
  scene::SceneDef s = resolve_scene(path, opt.sets);
  if (opt.cycles && opt.seconds) throw Error("give --cycles or --seconds, not both");
  if (opt.cycles) s.cycles = *opt.cycles;
  if (opt.seconds) s.cycles = std::llround(*opt.seconds * s.frequency);
  if (dir.empty()) dir = "out/" + s.name;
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
  io::make_dirs(dir + "/checkpoint");
  Runner r(s, dir, opt.quiet);
  if (c) {
    r.resume_from(*c);
    if (r.driven_cycles_done() > s.cycles)
      throw Error("--resume: the run in " + dir + " already has " + std::to_string(r.driven_cycles_done()) +
                  " measured cycles, more than the " + std::to_string(s.cycles) + " requested");
  }
  io::write_file_atomic(dir + "/scene.toml", scene::to_toml(s));
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  try {
    return r.run();
  } catch (const dem::GuardError& e) {
    throw Error(std::string(e.what()) + "\n(the last good checkpoint, if any, is " + ckpt + "; it was not touched)");
  }
}

}  // namespace vb::app

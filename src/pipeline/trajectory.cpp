#include "pipeline/trajectory.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>

#include "core/block_error.hpp"
#include "core/bytes.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_lock.hpp"
#include "pipeline/provenance.hpp"
#include "pipeline/stats_io.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {
namespace {

using WallClock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) {
  g_interrupted = true;
}

// Where the scene that made the run in `dir` is: its scene.toml, or the news that the folder has lost it.
std::string scene_record(const std::string& dir) {
  const std::string path = dir + "/scene.toml";
  return io::file_exists(path)
             ? path
             : path + " is missing: the folder has lost it; give the scene file that made the run";
}

}  // namespace

const std::atomic<bool>* interrupt_flag() {
  static const bool installed = [] {
    // A closed terminal or ssh session (SIGHUP) stops the run as Ctrl-C and kill do: with its checkpoint.
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_sigint);
    return true;
  }();
  (void)installed;
  return &g_interrupted;
}

// The analysis at the end of the measured window (on interrupt: of the statistics so far), a step of its own
// whether or not the trajectory has a run folder. With one it runs after the folder's checkpoint (the state
// is on disk while it works, e.g. waits for the reference) and before summary.json, which carries its result.
class Trajectory::AnalysisSink : public Sink {
 public:
  explicit AnalysisSink(Trajectory& t) : t_(t) {}
  Trigger trigger() const override { return Trigger::never(); }
  void end_measurement(const Schedule&, Outcome o) override {
    if (const stats::StatsSet* st = t_.stats()) {
      result_ = t_.opt_.analyse(*st, o);
      ran_ = true;
    }
  }
  bool ran() const { return ran_; }
  const nlohmann::json& result() const { return result_; }

 private:
  Trajectory& t_;
  nlohmann::json result_;
  bool ran_ = false;
};

// The run folder: checkpoints every run.checkpoint_minutes and at the end of the measured window (and on
// interrupt), each with summary.json; the closing report. At the end of the window it works in two steps
// around the analysis: the checkpoint, then (its Closing sink, added after the analysis) summary.json.
class Trajectory::FolderSink : public Sink {
 public:
  explicit FolderSink(Trajectory& t)
      : t_(t), start_(WallClock::now()), last_ckpt_(start_), last_log_(start_) {}
  Trigger trigger() const override { return Trigger::every(1024); }

  void fire(const Schedule&) override {
    if (done_) return;
    const auto now = WallClock::now();
    if (now - last_ckpt_ > std::chrono::duration<double>(60.0 * t_.scene_.scene.checkpoint_minutes)) {
      for (Sink* s : t_.added_) s->sync();
      write_checkpoint(now);
      write_summary(Outcome::interrupted, false, now);
    } else if (t_.book_.cycle_floor_force.size() != logged_rows_ &&
               now - last_log_ > std::chrono::duration<double>(kLogSeconds)) {
      write_log(now);
    }
  }

  void end_measurement(const Schedule&, Outcome) override {
    for (Sink* x : t_.added_) x->sync();
    window_end_ = WallClock::now();
    write_checkpoint(window_end_);
  }

  // The end of the measured window, after the analysis: summary.json with its result, and the report.
  class Closing : public Sink {
   public:
    explicit Closing(FolderSink& f) : f_(f) {}
    Trigger trigger() const override { return Trigger::never(); }
    void end_measurement(const Schedule& s, Outcome o) override { f_.close_window(s, o); }

   private:
    FolderSink& f_;
  };
  Closing& closing() { return closing_; }

  void close_window(const Schedule& s, Outcome o) {
    write_summary(o, true, window_end_);
    done_ = true;
    if (o == Outcome::interrupted)
      std::fprintf(stderr, "\ninterrupted: checkpoint written at step %lld; continue with --resume\n",
                   static_cast<long long>(s.world().step_count()));
    else if (t_.opt_.report)
      report();
  }

  // A stop before the measured window (the undriven settling, the drive's settling cycles) has no
  // end_measurement to checkpoint it: the checkpoint and summary are written here, so --resume goes on from
  // this step bit for bit instead of finding no checkpoint.
  void finish(const Schedule& s, Outcome o) override {
    if (done_ || o != Outcome::interrupted) return;
    for (Sink* x : t_.added_) x->sync();
    const auto now = WallClock::now();
    write_checkpoint(now);
    write_summary(o, false, now);
    done_ = true;
    const dem::World& w = s.world();
    std::fprintf(stderr, "\ninterrupted %s: checkpoint written at step %lld; continue with --resume\n",
                 w.driving() ? "in the drive's settling cycles" : "while the bed settles (undriven)",
                 static_cast<long long>(w.step_count()));
  }

 private:
  double wall_total(WallClock::time_point now) const {
    return t_.book_.wall_seconds + std::chrono::duration<double>(now - start_).count();
  }

  void write_checkpoint(WallClock::time_point now) {
    const dem::World& w = t_.world_;
    io::Checkpoint c;
    c.physics_hash = t_.scene_.physics_hash;
    c.physics_toml = t_.scene_.physics_toml;
    ByteWriter ww;
    w.save_state(ww);
    c.sections.emplace_back("world", std::move(ww.data()));
    RunBook b = t_.book_;
    b.wall_seconds = wall_total(now);
    ByteWriter wb;
    b.save(wb);
    c.sections.emplace_back("run", std::move(wb.data()));
    if (const stats::StatsSet* st = t_.stats()) {
      ByteWriter ws;
      // The last checkpoint's size, or at the first the accumulators' own: saved without growing.
      ws.reserve(stats_bytes_ > 0 ? stats_bytes_
                                  : static_cast<std::size_t>(st->config().accumulator_bytes()) + 4096);
      st->save(ws);
      stats_bytes_ = ws.data().size();
      c.sections.emplace_back("stats", std::move(ws.data()));
    }
    if (t_.opt_.replica) c.sections.emplace_back("replica", t_.opt_.replica->bytes());
    io::write_checkpoint(t_.opt_.dir + "/checkpoint/state.ckpt", c);
    last_ckpt_ = now;
    write_log(now);
    if (t_.opt_.on_checkpoint)
      if (const stats::StatsSet* st = t_.stats()) t_.opt_.on_checkpoint(*st);
  }

  nlohmann::json summary(bool complete, WallClock::time_point now) const {
    using nlohmann::json;
    const dem::World& w = t_.world_;
    const Schedule& sch = *t_.schedule_;
    const scene::SceneDef& sc = t_.scene_.scene;
    const dem::WorldParams& prm = t_.scene_.params;
    const auto& p = w.particles();
    const double weight = w.total_mass() * prm.gravity;
    const double wall = wall_total(now);
    const std::int64_t cycles = sch.measured_cycles();
    json j;
    j["scene"] = sc.name;
    j["producer"] = producer(sc);
    j["complete"] = complete;
    j["state_hash"] = hex64(w.state_hash());
    j["physics_hash"] = hex64(t_.scene_.physics_hash);
    if (t_.opt_.replica) j["replica"] = t_.opt_.replica->json();
    j["particles"] = p.size();
    j["hosts"] = sc.host_count();
    j["intruders"] = sc.intruder_count();
    j["steps"] = w.step_count();
    j["dt"] = prm.dt;
    j["steps_per_cycle"] = prm.steps_per_cycle();
    j["sim_seconds"] = static_cast<double>(w.step_count()) * prm.dt;
    j["measured_cycles"] = cycles;
    j["measured_seconds"] = static_cast<double>(cycles) * prm.period();
    j["wall_seconds"] = wall;
    j["ns_per_particle_step"] = wall / (static_cast<double>(w.step_count()) * p.size()) * 1e9;
    j["max_overlap_over_d"] = w.counters().worst_overlap.ratio;
    j["neighbor_rebuilds"] = w.neighbors().builds();
    const RunBook& book = t_.book_;
    if (sch.measuring_started() && !book.cycle_floor_force.empty() && weight > 0) {
      const MeanError f = block_mean_error(book.cycle_floor_force);
      j["floor_force_balance"] = {{"mean_floor_force_N", f.mean},
                                  {"error_N", f.error},
                                  {"weight_N", weight},
                                  {"ratio", f.mean / weight},
                                  {"ratio_error", f.error / weight},
                                  {"cycles", f.n},
                                  {"n_effective", f.n_effective}};
    }
    if (sch.measuring_started()) {
      const auto& l = w.ledger();
      const double de = w.energy() - book.energy_at_measure;
      j["energy_balance"] = {{"injected_J", l.floor_work},
                             {"dissipated_J", l.dissipated},
                             {"energy_change_J", de},
                             {"residual_over_injected",
                              l.floor_work != 0 ? (l.floor_work - l.dissipated - de) / l.floor_work : 0.0},
                             {"seconds", l.time}};
    }
    j["center_of_mass_height_m"] = center_of_mass_height(w);
    std::vector<double> iz;
    for (Index i : w.neighbors().large()) iz.push_back(p.z[i]);
    j["intruder_heights_m"] = iz;
    if (!t_.block_note_.empty()) j["notes"] = {t_.block_note_};
    return j;
  }

  // analysis: also the analysis's result (at the end and on interrupt, not at every checkpoint). interrupted:
  // not complete (a periodic checkpoint, or a stop).
  void write_summary(Outcome o, bool analysis, WallClock::time_point now) {
    nlohmann::json j = summary(o == Outcome::complete, now);
    if (analysis && t_.analysis_ && t_.analysis_->ran()) j["stats"] = t_.analysis_->result();
    io::write_file_atomic(t_.opt_.dir + "/summary.json", j.dump(2) + "\n");
    t_.summary_ = std::move(j);
  }

  // DIR/log.csv rewritten whole from the rows in memory, atomically: a crash leaves the previous complete
  // file, never a torn row, and rows past the checkpoint a resumed run recomputes are the same bytes. Written
  // with each checkpoint and, for a log to watch, at most every kLogSeconds between them.
  static constexpr double kLogSeconds = 10;  // s of wall time
  void write_log(WallClock::time_point now) {
    const dem::World& w = t_.world_;
    io::write_file_atomic(t_.opt_.dir + "/log.csv", t_.book_.log_csv(w.total_mass() * w.params().gravity));
    logged_rows_ = t_.book_.cycle_floor_force.size();
    last_log_ = now;
  }

  void report() const;

  Trajectory& t_;
  WallClock::time_point start_, last_ckpt_, last_log_;
  WallClock::time_point window_end_;  // the checkpoint at the end of the measured window
  Closing closing_{*this};
  std::size_t logged_rows_ = 0;
  std::size_t stats_bytes_ = 0;  // B, the statistics section of the last checkpoint
  bool done_ = false;
};

// Progress lines on stderr: one rewritten line on a terminal, one line every 10 s otherwise.
class Trajectory::ProgressSink : public Sink {
 public:
  explicit ProgressSink(const Trajectory& t)
      : t_(t),
        start_(WallClock::now()),
        last_(start_),
        steps0_(t.world_.step_count()),
        tty_(::isatty(STDERR_FILENO)) {}
  Trigger trigger() const override { return Trigger::every(1024); }

  void fire(const Schedule& s) override {
    const auto now = WallClock::now();
    if (now - last_ < std::chrono::duration<double>(tty_ ? 0.5 : 10.0)) return;
    last_ = now;
    const dem::World& w = s.world();
    const Timeline& tl = s.timeline();
    const std::int64_t total = tl.settle_steps + tl.end;
    const std::int64_t done = w.driving() ? tl.settle_steps + w.drive_step() : w.step_count();
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = (w.step_count() - steps0_) / std::max(el, 1e-9);  // steps / s
    const double eta = (total - done) / std::max(rate, 1e-9);
    const double dt = w.params().dt;
    std::fprintf(stderr, "%s%5.1f%%  t = %.3f s simulated  %.2f sim s / wall s  ETA %.0f s%s",
                 tty_ ? "\r" : "", 100.0 * done / std::max<std::int64_t>(total, 1), w.step_count() * dt,
                 rate * dt, eta, tty_ ? "   " : "\n");
  }

 private:
  const Trajectory& t_;
  WallClock::time_point start_, last_;
  std::int64_t steps0_;
  bool tty_;
};

void Trajectory::FolderSink::report() const {
  const nlohmann::json& j = t_.summary_;
  const scene::SceneDef& sc = t_.scene_.scene;
  const dem::World& w = t_.world_;
  std::printf("\nvibrobed: %s → %s\n", sc.name.c_str(), t_.opt_.dir.c_str());
  std::printf(
      "  %lld particles (%d hosts, %d intruders), dt = %.4g s (T/%lld), %lld steps, %.4g s simulated\n",
      static_cast<long long>(w.particles().size()), sc.host_count(), sc.intruder_count(), t_.scene_.params.dt,
      static_cast<long long>(t_.scene_.params.steps_per_cycle()), static_cast<long long>(w.step_count()),
      j["sim_seconds"].get<double>());
  std::printf(
      "  measured %lld driven cycles after %lld settling cycles; wall %.2f s (%.2f ns per particle-step)\n",
      static_cast<long long>(t_.schedule_->measured_cycles()), static_cast<long long>(sc.settle_cycles),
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
              t_.opt_.dir.c_str());
}

Trajectory::Trajectory(const Resolved& r, TrajectoryOptions o)
    : scene_(r), opt_(std::move(o)), world_(scene_.params, scene_.initial_particles()), balance_(book_) {
  schedule_ = std::make_unique<Schedule>(world_, scene_.timeline(opt_.end));
  if (scene_.stats) {
    stats_.emplace(*scene_.stats);
    schedule_->add(*stats_);
  }
  balanced_ = !opt_.dir.empty() || scene_.stats.has_value();
  if (balanced_) schedule_->add(balance_);
  if (opt_.stop) schedule_->stop_on(opt_.stop);
  if (opt_.dir.empty()) {
    if (opt_.resume) throw Error("a trajectory without a run folder cannot resume");
    return;
  }
  const std::string ckpt = opt_.dir + "/checkpoint/state.ckpt";
  if (opt_.resume && !io::file_exists(ckpt))  // before the lock, which would create the folder
    throw Error("--resume: " + ckpt + " does not exist; run without --resume to start this run");
  // One process at a time writes into a run folder (the lock is released when the trajectory goes).
  if (!opt_.locked) lock_.emplace(opt_.dir);
  if (opt_.resume) {
    resume_from(ckpt);
  } else if (io::file_exists(ckpt)) {
    throw Error(opt_.dir + " already holds a run (" + ckpt +
                "); continue it with --resume, or choose another --out");
  }
  io::make_dirs(opt_.dir + "/checkpoint");
  // The scene as asked: a block length shortened for a short run is this run's own (the checkpoint, the
  // summary), not the folder's scene, which an extension resumes from.
  scene::SceneDef asked = scene_.scene;
  if (asked.stats_block_cycles_asked > 0) {
    asked.stats_block_cycles = asked.stats_block_cycles_asked;
    if (block_note_.empty() && scene_.stats && scene_.stats->block_cycles != asked.stats_block_cycles)
      block_note_ =
          "stats.block_cycles " + std::to_string(asked.stats_block_cycles) + " → " +
          std::to_string(scene_.stats->block_cycles) + " for this run of " +
          std::to_string(scene_.scene.cycles) + " cycles (shorter than two blocks); scene.toml keeps " +
          std::to_string(asked.stats_block_cycles) + ", and an extension (--resume --cycles N) keeps " +
          std::to_string(scene_.stats->block_cycles) + "-cycle blocks";
  }
  io::write_file_atomic(opt_.dir + "/scene.toml", scene::to_toml(asked));
}

Trajectory::~Trajectory() = default;

void Trajectory::check_folder(const Resolved& r, const std::string& dir, bool resume) {
  const std::string ckpt = dir + "/checkpoint/state.ckpt";
  if (!resume) {
    if (io::file_exists(ckpt))
      throw Error(dir + " already holds a run (" + ckpt +
                  "); continue it with --resume, or choose another --out");
    return;
  }
  if (!io::file_exists(ckpt))
    throw Error("--resume: " + ckpt + " does not exist; run without --resume to start this run");
  const io::Checkpoint c = io::read_checkpoint(ckpt);
  if (c.physics_hash != r.physics_hash)
    throw Error("--resume: the checkpoint in " + dir + " was made by different physics (" +
                scene::physics_difference(c.physics_toml, r.physics_toml) +
                "); resume with the scene that made it (" + scene_record(dir) + "), or start a new --out");
}

void Trajectory::resume_from(const std::string& path) {
  const io::Checkpoint c = io::read_checkpoint(path);
  const std::string& dir = opt_.dir;
  if (c.physics_hash != scene_.physics_hash)
    throw Error("--resume: the checkpoint in " + dir + " was made by different physics (" +
                scene::physics_difference(c.physics_toml, scene_.physics_toml) +
                "); resume with the scene that made it (" + scene_record(dir) + "), or start a new --out");
  const auto* ws = c.find("world");
  const auto* bk = c.find("run");
  if (c.find("merged"))
    throw Error(dir +
                " holds merged statistics (from vibrobed merge or --replicas), not a run: continue a "
                "replica set with --replicas N --resume, or resume the runs that were merged");
  if (!ws || !bk) throw Error("checkpoint " + path + " lacks its world or run section");
  std::optional<ReplicaTag> saved_tag;
  if (const auto* t = c.find("replica")) {
    ByteReader rt(t->data(), t->size(), "checkpoint " + path + " (replica)");
    saved_tag = ReplicaTag::from(rt);
  }
  if (saved_tag != opt_.replica) {
    auto name = [](const std::optional<ReplicaTag>& t) {
      return t ? "replica " + std::to_string(t->index) + " of a set of " + std::to_string(t->of)
               : std::string("a single run");
    };
    throw Error("--resume: the run in " + dir + " is " + name(saved_tag) + ", not " + name(opt_.replica) +
                ": resume it as it was started (" +
                (saved_tag ? "--replica " + std::to_string(saved_tag->index) + " --of " +
                                 std::to_string(saved_tag->of) + ", or --replicas " +
                                 std::to_string(saved_tag->of) + " on its set's folder"
                           : std::string("without --replica/--replicas")) +
                ")");
  }
  ByteReader rw(ws->data(), ws->size(), "checkpoint " + path + " (world)");
  world_.load_state(rw);
  ByteReader rb(bk->data(), bk->size(), "checkpoint " + path + " (run)");
  book_.load(rb);
  const auto* st = c.find("stats");
  if (stats_ && !st)
    throw Error("--resume: the run in " + dir +
                " was started with stats.enabled = false; statistics cannot "
                "start in the middle of a run: start a new run with them");
  if (!stats_ && st)
    throw Error("--resume: the run in " + dir +
                " collects statistics (stats.enabled = true); resume it with "
                "the same [stats] settings (its scene.toml)");
  if (stats_) {
    ByteReader rs(st->data(), st->size(), "checkpoint " + path + " (stats)");
    stats::StatsSet saved = stats::StatsSet::load(rs);
    if (const std::string why = saved.cannot_continue(); !why.empty())
      throw Error("--resume: in " + dir + ", " + why);
    const std::string d = stats_->set().config().difference(saved.config());
    const std::int64_t saved_block = saved.config().block_cycles, asked = stats_->set().config().block_cycles;
    if (d.empty() && saved_block != asked) {
      // Blocks cannot be re-cut: only each block's sums are kept, not its cycles. The run keeps its blocks
      // and says so (stderr, summary.json "notes").
      block_note_ =
          "stats.block_cycles: the statistics in " + dir + " are cut into blocks of " +
          std::to_string(saved_block) + " cycle(s) (its first run was shorter than two blocks of " +
          std::to_string(asked) +
          ", or another value was given), and saved block sums cannot be re-cut, so this run keeps " +
          std::to_string(saved_block) + "-cycle blocks instead of the scene's " + std::to_string(asked) +
          ": its standard errors are too small where successive cycles are correlated; for " +
          std::to_string(asked) + "-cycle blocks run the scene anew into another folder (vibrobed run " +
          dir + "/scene.toml --out NEW --cycles " + std::to_string(scene_.scene.cycles) + ")";
      std::fprintf(stderr, "vibrobed: note: %s\n", block_note_.c_str());
    }
    if (!d.empty())
      throw Error("--resume: the statistics in " + dir + " were configured differently (" + d +
                  "); resume with the [stats] settings of its scene.toml");
    stats_->set() = std::move(saved);
  }
  resumed_ = true;
  const std::int64_t done =
      world_.driving() ? world_.drive_step() / scene_.params.steps_per_cycle() - scene_.scene.settle_cycles
                       : 0;
  if (done > scene_.scene.cycles)
    throw Error("--resume: the run in " + dir + " already has " + std::to_string(done) +
                " measured cycles, more than the " + std::to_string(scene_.scene.cycles) + " requested");
}

void Trajectory::add(Sink& s) {
  if (own_sinks_added_) throw Error("Trajectory::add after run()");
  schedule_->add(s);
  added_.push_back(&s);
}

const nlohmann::json& Trajectory::analysis() const {
  static const nlohmann::json none;
  return analysis_ && analysis_->ran() ? analysis_->result() : none;
}

const stats::StatsSet* Trajectory::stats() {
  if (!stats_) return nullptr;
  if (balanced_) balance_.fill(stats_->set().balance, *schedule_);
  return &stats_->set();
}

SavedStats Trajectory::saved() {
  const stats::StatsSet* st = stats();
  if (!st) throw InternalError("Trajectory::saved: the run in " + opt_.dir + " collects no statistics");
  return {opt_.dir, scene_.physics_toml, scene_.physics_hash, *st, {scene_.physics_hash}, std::nullopt};
}

Outcome Trajectory::run() {
  if (!own_sinks_added_) {
    own_sinks_added_ = true;
    if (!opt_.dir.empty()) {
      folder_ = std::make_unique<FolderSink>(*this);
      schedule_->add(*folder_);
    }
    if (opt_.analyse && stats_) {
      analysis_ = std::make_unique<AnalysisSink>(*this);
      schedule_->add(*analysis_);
    }
    if (folder_) schedule_->add(folder_->closing());
    if (opt_.progress) {
      progress_ = std::make_unique<ProgressSink>(*this);
      schedule_->add(*progress_);
    }
    if (resumed_) schedule_->resumed();
  }
  try {
    return schedule_->run();
  } catch (const dem::GuardError& e) {
    throw Error(std::string(e.what()) + (opt_.dir.empty()
                                             ? std::string()
                                             : "\n(the last good checkpoint, if any, is " + opt_.dir +
                                                   "/checkpoint/state.ckpt; it was not touched)"));
  }
}

}  // namespace vb::pipeline

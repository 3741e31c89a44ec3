#include "serve/serve_live.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "dem/world.hpp"
#include "pipeline/particle_view.hpp"
#include "render/figure.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"
#include "stats/analysis.hpp"

namespace vb::serve {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kSnapshotInterval = std::chrono::milliseconds(50);

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

LiveSource::LiveSource(scene::SceneDef scene, std::string dir, pipeline::RunOptions run, double stats_seconds,
                       bool paused)
    : scene_(std::move(scene)),
      dir_(std::move(dir)),
      run_(std::move(run)),
      stats_seconds_(stats_seconds),
      running_(!paused) {
  run_.attach = [this](pipeline::Trajectory& t) {
    stats_ = t.stats_sink();
    t.add(*this);
  };
  run_.quiet = true;
  run_.out_dir = dir_;
  if (scene_.stats_enabled && !scene_.stats_reference.empty() && scene_.intruder_count() > 0) {
    const stats::Config c = pipeline::stats_config(scene_, scene::make_world_params(scene_));
    reference_ = pipeline::load_reference(scene_.stats_reference, scene::physics_toml(scene_), c);
  }
}

LiveSource::~LiveSource() {
  stop();
}

void LiveSource::start() {
  analysis_ = std::thread([this] { analyse_loop(); });
  sim_ = std::thread([this] {
    int rc = 0;
    std::string err;
    try {
      rc = pipeline::run_single(run_, pipeline::resolve(scene_), dir_);
    } catch (const std::exception& e) {
      err = e.what();
    }
    // The run's own final analysis (written at its end or on stop), when there is one.
    std::shared_ptr<const render::FieldSet> final_fields;
    if (err.empty() && scene_.stats_enabled && std::filesystem::exists(dir_ + "/fields/index.json")) {
      try {
        final_fields = std::make_shared<const render::FieldSet>(render::FieldSet::load(dir_));
      } catch (const std::exception&) {
      }
    }
    std::lock_guard lk(mu_);
    if (final_fields) {
      fields_ = std::move(final_fields);
      ++fields_version_;
    }
    rc_ = err.empty() ? rc : 2;
    error_ = err;
    done_ = true;
    running_ = false;
    cv_.notify_all();
  });
}

void LiveSource::stop() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (sim_.joinable()) sim_.join();
  if (analysis_.joinable()) analysis_.join();
}

bool LiveSource::finished() const {
  std::lock_guard lk(mu_);
  return done_;
}

std::shared_ptr<const render::FieldSet> LiveSource::fields(std::uint64_t* version) {
  std::lock_guard lk(mu_);
  *version = fields_version_;
  return fields_;
}

std::shared_ptr<const viewer::Snapshot> LiveSource::snapshot(std::uint64_t* version) {
  std::lock_guard lk(mu_);
  *version = snapshot_version_;
  return snapshot_;
}

void LiveSource::set_running(bool r) {
  std::lock_guard lk(mu_);
  if (!done_) running_ = r;
  cv_.notify_all();
}

viewer::LiveStatus LiveSource::status() {
  std::lock_guard lk(mu_);
  viewer::LiveStatus s;
  s.running = running_;
  const char* state =
      done_      ? (error_.empty() ? (rc_ == 130 ? "stopped (checkpoint written)" : "finished") : "failed")
      : running_ ? (measuring_ ? "measuring" : "settling")
                 : "paused";
  s.lines.push_back(fmt("t = %.2f s simulated, cycle %.0f", sim_time_, static_cast<double>(cycle_)) + " — " +
                    state);
  if (!error_.empty()) s.lines.push_back(error_);
  if (running_ && sim_rate_ > 0) s.lines.push_back(fmt("%.2f simulated s per wall s", sim_rate_));
  if (samples_ > 0)
    s.lines.push_back(fmt("%.0f samples; fields %.1f s old", static_cast<double>(samples_),
                          std::chrono::duration<double>(Clock::now() - last_stats_).count()));
  if (!reference_ && scene_.intruder_count() > 0)
    s.lines.push_back("(Δn, ΔK need stats.reference: a no-intruder run)");
  for (const auto& n : numbers_) s.lines.push_back(n);
  return s;
}

void LiveSource::fire(const pipeline::Schedule& sched) {
  const dem::World& world = sched.world();
  const stats::StatsSet* stats = stats_ ? &stats_->set() : nullptr;
  const bool measuring = sched.measuring_started();
  const auto now = Clock::now();
  if (now - last_snapshot_ >= kSnapshotInterval) {
    const dem::Sample smp = world.sample();
    const render::ParticleView pv = pipeline::to_particle_view(smp, scene_.frequency);
    auto s = std::make_shared<viewer::Snapshot>();
    s->x.assign(pv.x.begin(), pv.x.end());
    s->z.assign(pv.z.begin(), pv.z.end());
    s->radius.assign(pv.radius.begin(), pv.radius.end());
    s->species.assign(pv.species.begin(), pv.species.end());
    s->theta.assign(pv.theta.begin(), pv.theta.end());
    s->width = pv.width;
    s->floor_z = pv.floor_z;
    s->time = pv.time;
    s->phase = pv.phase;
    s->cycle = pv.cycle;
    std::lock_guard lk(mu_);
    snapshot_ = std::move(s);
    ++snapshot_version_;
    const double t = static_cast<double>(world.step_count()) * world.params().dt;
    if (rate_wall_ != Clock::time_point{} && now - rate_wall_ > std::chrono::seconds(1)) {
      sim_rate_ = (t - rate_sim_) / std::chrono::duration<double>(now - rate_wall_).count();
      rate_wall_ = now;
      rate_sim_ = t;
    } else if (rate_wall_ == Clock::time_point{}) {
      rate_wall_ = now;
      rate_sim_ = t;
    }
    sim_time_ = t;
    cycle_ = smp.cycle;
    measuring_ = measuring;
    last_snapshot_ = now;
  }
  // A copy of the accumulators for the analysis thread, no more often than the analysis can keep up with.
  if (stats && measuring && stats->samples() > 0) {
    std::unique_lock lk(mu_);
    const double interval = std::max(stats_seconds_, 5 * analysis_seconds_);
    if (!analysing_ && !pending_ && now - last_stats_ > std::chrono::duration<double>(interval)) {
      lk.unlock();
      auto copy = std::make_unique<stats::StatsSet>(*stats);
      lk.lock();
      pending_ = std::move(copy);
      last_stats_ = now;
      cv_.notify_all();
    }
  }
  std::unique_lock lk(mu_);
  cv_.wait(lk, [&] { return running_ || stop_; });
  if (stop_) sched.request_stop();
}

void LiveSource::analyse_loop() {
  while (true) {
    std::unique_ptr<stats::StatsSet> set;
    {
      std::unique_lock lk(mu_);
      cv_.wait(lk, [&] { return stop_ || done_ || pending_; });
      if (!pending_) break;
      set = std::move(pending_);
      analysing_ = true;
    }
    const auto t0 = Clock::now();
    std::vector<std::string> numbers;
    std::shared_ptr<const render::FieldSet> fs;
    try {
      stats::Analysis a = stats::analyse(*set, reference_ ? &reference_->set : nullptr);
      // The headline numbers with their errors: what the statistics are converging to.
      for (const char* name : {"halo_depth", "halo_ring_hosts", "cluster_largest_fraction"})
        if (const stats::Scalar* s = a.scalar(name); s && std::isfinite(s->value))
          numbers.push_back(s->name + " = " + fmt("%.4g ± %.2g", s->value, s->error) +
                            (s->unit.empty() ? "" : " " + s->unit));
      fs = std::make_shared<const render::FieldSet>(std::move(a.fields), "live " + dir_);
      for (const char* table : {"force_md_mean", "force_eos_mean"})
        if (const Field* f = fs->find(table); f && f->axes.size() == 1) {
          // The bin nearest 3.5 D among those with data, from the [bin, slice] table beside the mean.
          const Field* by_phase = fs->find(std::string(table).substr(0, std::string(table).size() - 5));
          if (!by_phase) continue;
          const int bin = render::default_bin(*fs, *by_phase);
          if (bin < 0 || static_cast<std::size_t>(bin) >= f->value.size()) continue;
          const double e = f->error.empty() ? NAN : f->error[bin];
          numbers.push_back(std::string(table[6] == 'm' ? "MD" : "EOS") +
                            fmt(" force at %.0f–%.0f D: ", bin, bin + 1.0) +
                            fmt("%+.3f ± %.3f W_I", f->value[bin], e));
        }
    } catch (const std::exception& e) {
      numbers.push_back(std::string("analysis failed: ") + e.what());
    }
    std::lock_guard lk(mu_);
    analysing_ = false;
    analysis_seconds_ = std::chrono::duration<double>(Clock::now() - t0).count();
    numbers_ = std::move(numbers);
    samples_ = set->samples();
    if (fs) {
      fields_ = std::move(fs);
      ++fields_version_;
    }
  }
}

}  // namespace vb::serve

#pragma once
// A live simulation as a viewer source: the run goes on its own thread (the normal run of the scene,
// checkpoints and all), and a sink on its schedule copies the particles every 50 ms and the statistics every
// few seconds; a third thread analyses the copy into fields. The simulation waits only while it is paused or
// while a copy is taken.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pipeline/run.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/stats_io.hpp"
#include "pipeline/trajectory.hpp"
#include "scene/scene_def.hpp"
#include "viewer/source.hpp"

namespace vb::serve {

class LiveSource : public viewer::Source, public pipeline::Sink {
 public:
  LiveSource(scene::SceneDef scene, std::string dir, pipeline::RunOptions run, double stats_seconds,
             bool paused);
  ~LiveSource() override;  // stops the run (checkpoint written) and joins

  void start();
  // Asks the run to stop at its next tick; it writes its checkpoint. Waits for it.
  void stop();
  bool finished() const;
  int exit_status() const { return rc_; }

  std::string label() const override { return "live: " + scene_.name + " → " + dir_; }
  std::string dir() const override { return dir_; }
  std::shared_ptr<const render::FieldSet> fields(std::uint64_t* version) override;
  bool live() const override { return true; }
  std::shared_ptr<const viewer::Snapshot> snapshot(std::uint64_t* version) override;
  viewer::LiveStatus status() override;
  void set_running(bool r) override;

  // Every 1024 steps on the simulation thread: particles, statistics, pause and stop.
  pipeline::Trigger trigger() const override { return pipeline::Trigger::every(1024); }
  void fire(const pipeline::Schedule& s) override;

 private:
  void analyse_loop();

  scene::SceneDef scene_;
  std::string dir_;
  pipeline::RunOptions run_;
  const pipeline::StatsSink* stats_ = nullptr;
  double stats_seconds_;
  std::optional<pipeline::SavedStats> reference_;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool running_ = true, stop_ = false, done_ = false;
  std::string error_;
  int rc_ = 0;
  std::shared_ptr<const viewer::Snapshot> snapshot_;
  std::uint64_t snapshot_version_ = 0, fields_version_ = 0;
  std::shared_ptr<const render::FieldSet> fields_;
  std::unique_ptr<stats::StatsSet> pending_;  // a copy waiting for the analysis thread
  bool analysing_ = false;
  std::vector<std::string> numbers_;  // headline numbers of the last analysis
  double sim_time_ = 0, sim_rate_ = 0, analysis_seconds_ = 0;
  std::int64_t cycle_ = 0, samples_ = 0;
  bool measuring_ = false;
  std::chrono::steady_clock::time_point last_snapshot_{}, last_stats_{}, rate_wall_{};
  double rate_sim_ = 0;
  std::thread sim_, analysis_;
};

}  // namespace vb::serve

#pragma once
// What rides on a trajectory besides its statistics: movie frames (render/frame_sink.hpp) with an optional
// phase-resolved map under the disks, and particle snapshots (io/snapshots.hpp). Both number their outputs by
// drive step, so a resumed trajectory or a second pass continues them and skips what is on disk.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem/sample.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/stats_io.hpp"
#include "render/field_set.hpp"
#include "render/frame_sink.hpp"

namespace vb::pipeline {

class StatsSink;

// The fields a movie's underlay is drawn from at a frame.
class UnderlayFeed {
 public:
  virtual ~UnderlayFeed() = default;
  // null: none (yet).
  virtual const render::FieldSet* fields(const Schedule& s) = 0;
  // What stands behind the map, shown on the frame (e.g. "statistics of 240 cycles, as they accumulate").
  virtual std::string note() const = 0;
};

// Fields that do not change: the finished statistics of this run, or another run's folder.
class FixedFeed : public UnderlayFeed {
 public:
  FixedFeed(const render::FieldSet& f, std::string note) : f_(f), note_(std::move(note)) {}
  const render::FieldSet* fields(const Schedule&) override { return &f_; }
  std::string note() const override { return note_; }

 private:
  const render::FieldSet& f_;
  std::string note_;
};

// The run's own statistics as they accumulate: analysed (with the reference, which `reference` waits for)
// every `every` measured cycles.
class RunningFeed : public UnderlayFeed {
 public:
  RunningFeed(const StatsSink& stats, std::function<const SavedStats*()> reference, int every)
      : stats_(stats), reference_(std::move(reference)), every_(every) {}
  const render::FieldSet* fields(const Schedule& s) override;
  std::string note() const override;

 private:
  const StatsSink& stats_;
  std::function<const SavedStats*()> reference_;
  int every_;
  std::optional<render::FieldSet> current_;
  std::int64_t at_ = -1;
};

// The scene's facts a movie frame needs.
struct MovieScene {
  std::string name;
  double frequency = 30;                                  // Hz
  double amplitude = 0;                                   // m
  double host_diameter = 2e-3, intruder_diameter = 6e-3;  // m
  double width = 0.2;                                     // m, the box
  int intruders = 0;
  static MovieScene of(const scene::SceneDef& s) {
    return {s.name,  s.frequency,       s.amplitude_value(), s.host_diameter, s.intruder_diameter,
            s.width, s.intruder_count()};
  }
};

// The frame sink's options for a movie: its size, rate and look (the bed framed to spec.layers, the hosts
// light over an underlay, a scale bar that fits).
render::FrameSinkOptions movie_sink_options(const MovieJob& job, const MovieScene& scene, bool underlay);

class MovieSink : public Sink {
 public:
  MovieSink(render::Canvas& canvas, const MovieJob& job, const MovieScene& scene, UnderlayFeed* feed,
            bool quiet);
  Trigger trigger() const override { return Trigger::drive_steps(job_.from, job_.to, job_.stride); }
  void fire(const Schedule& s) override;
  void sync() override { sink_.drain(); }
  void finish(const Schedule& s, Outcome o) override;
  std::int64_t rendered() const { return rendered_; }

 private:
  // The map of the frame (a two-intruder map without a bin: the bin of the frame's separation, else the
  // nearest with data), its origin (the intruder it is relative to) and the camera's centre.
  const Field* choose_map(const render::FieldSet& fs, const dem::Sample& s, double& origin,
                          double& camera) const;
  // The colour limits of the whole movie, from the first fields it draws (the figures' rule).
  void fix_limits(const render::FieldSet& fs);

  MovieJob job_;
  MovieScene scene_;
  UnderlayFeed* feed_;
  bool quiet_;
  render::FrameSink sink_;
  render::Underlay under_;
  bool limits_fixed_ = false;
  std::int64_t rendered_ = 0, skipped_ = 0;
  std::vector<double> speed_;
};

class SnapshotSink : public Sink {
 public:
  SnapshotSink(const SnapshotJob& job, double dt, bool quiet);
  Trigger trigger() const override { return Trigger::drive_steps(job_.from, job_.to, job_.stride); }
  void fire(const Schedule& s) override;
  void finish(const Schedule& s, Outcome o) override;

 private:
  std::string part(std::int64_t i) const;
  SnapshotJob job_;
  double dt_;
  bool quiet_;
};

}  // namespace vb::pipeline

#pragma once
// Where a viewer's data comes from: a finished run's folder (fields/ saved by the analysis), or a live
// simulation that keeps producing new statistics and particle positions (src/app/serve_live.cpp). Sources are
// read from the viewer's render thread and fed from elsewhere (the simulation thread): they do their own
// locking and hand out immutable snapshots.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/field_set.hpp"
#include "render/particle_view.hpp"

namespace vb::viewer {

// A copy of the bed's particles at one instant (lab frame), owned.
struct Snapshot {
  std::vector<double> x, z, radius;  // m
  std::vector<std::uint8_t> species;
  std::vector<double> theta;  // rad, each disk's angle (empty: the bed does not rotate)
  double width = 0, floor_z = 0, time = 0, phase = 0;
  std::int64_t cycle = -1;
  render::ParticleView view() const;
};

struct LiveStatus {
  bool running = false;
  std::vector<std::string> lines;
};

class Source {
 public:
  virtual ~Source() = default;
  virtual std::string label() const = 0;  // the panel's first line, e.g. "run out/demo"
  virtual std::string dir() const = 0;    // where views and exports are written
  // The newest fields (null before the first analysis) and their version (increases with every new set).
  virtual std::shared_ptr<const render::FieldSet> fields(std::uint64_t* version) = 0;
  // Live sources: the newest particles and their version; status and run control.
  virtual bool live() const { return false; }
  virtual std::shared_ptr<const Snapshot> snapshot(std::uint64_t* version) {
    *version = 0;
    return nullptr;
  }
  virtual LiveStatus status() { return {}; }
  virtual void set_running(bool) {}
};

// A run folder's saved fields, loaded once. Throws vb::Error (with what to do) when DIR has no fields.
class RunDirSource : public Source {
 public:
  explicit RunDirSource(std::string dir);
  std::string label() const override { return "run " + dir_; }
  std::string dir() const override { return dir_; }
  std::shared_ptr<const render::FieldSet> fields(std::uint64_t* version) override {
    *version = 1;
    return fields_;
  }

 private:
  std::string dir_;
  std::shared_ptr<const render::FieldSet> fields_;
};

}  // namespace vb::viewer

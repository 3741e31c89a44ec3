#include "viewer/source.hpp"

#include <filesystem>

#include "core/error.hpp"

namespace vb::viewer {

render::ParticleView Snapshot::view() const {
  render::ParticleView p;
  p.x = x;
  p.z = z;
  p.radius = radius;
  p.species = species;
  p.theta = theta;
  p.width = width;
  p.floor_z = floor_z;
  p.time = time;
  p.phase = phase;
  p.cycle = cycle;
  return p;
}

RunDirSource::RunDirSource(std::string dir) : dir_(std::move(dir)) {
  if (!std::filesystem::is_directory(dir_))
    throw Error(dir_ + " is not a folder: give a run folder (the --out of vibrobed run) or a scene file");
  if (!std::filesystem::exists(dir_ + "/fields/index.json"))
    throw Error(dir_ +
                " has no fields/index.json: the viewer shows a run's analysed statistics; run it with "
                "statistics on (stats.enabled = true), or serve its scene file to watch it live");
  fields_ = std::make_shared<const render::FieldSet>(render::FieldSet::load(dir_));
}

}  // namespace vb::viewer

#pragma once
#include <string>
#include <vector>

#include "dem/world.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

namespace vb::test {

inline dem::World make_world(const std::string& toml, const std::vector<std::string>& sets = {}) {
  const scene::SceneDef s = scene::load_scene_text(toml, "<test>", sets);
  const dem::WorldParams p = scene::make_world_params(s);
  return dem::World(p, scene::initial_particles(s, p));
}

inline dem::WorldParams make_params(const std::string& toml, const std::vector<std::string>& sets = {}) {
  return scene::make_world_params(scene::load_scene_text(toml, "<test>", sets));
}

}  // namespace vb::test

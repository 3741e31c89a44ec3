#pragma once
// The table of scene keys: one entry per key with its reader, writer, unit, range and meaning. Unknown keys
// are found against this table, docs are generated from it, and the resolved scene is written by it.
#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "keys/keys.hpp"
#include "scene/scene_def.hpp"

namespace vb::scene {

// The scene's keys in the one key mechanism (keys/keys.hpp); `physics`: part of the physics hash.
using KeySpec = keys::Key<SceneDef>;

const std::vector<KeySpec>& key_table();

// The most cycles run.cycles and run.settle_cycles allow (and run.seconds may amount to).
constexpr std::int64_t kMaxCycles = std::int64_t{1} << 40;
// s: the longest run.seconds a scene may ask for (and the plan may answer --target-error with).
constexpr double kMaxRunSeconds = 1e9;
// Throws vb::Error (prefixed by `where`) unless `name` can name a run folder out/NAME: one path component of
// letters, digits, '_', '-', '.' (not first).
void check_scene_name(const std::string& name, const std::string& where);
const std::vector<std::string>& section_names();

}  // namespace vb::scene

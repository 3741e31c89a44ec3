#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene_def.hpp"

namespace vb::scene {

// Parse and validate a scene. `source` names it in messages (a path, or "<built-in default>").
// Unknown sections and keys, wrong types and out-of-range values throw vb::Error naming the key, the value
// and what is allowed (with the nearest valid key for a misspelling).
SceneDef load_scene_text(const std::string& text, const std::string& source,
                         const std::vector<std::string>& overrides = {});
SceneDef load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
// A run folder's DIR/scene.toml (the resolved scene a run wrote): its [scene] name is the run's, kept as
// written — also "default", which load_scene_file would replace by the file's name ("scene").
SceneDef load_run_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// A command-line flag that stands for a scene key (`run --cycles N` is run.cycles = N): the value text is
// read and checked by the key's own reader, and errors name the flag. run.seconds becomes run.cycles.
void apply_flag(SceneDef& s, const std::string& flag, const std::string& key, const std::string& value);

// The largest scene file read (a scene is a small text file; a folder or device is refused too).
constexpr std::uint64_t kMaxSceneBytes = std::uint64_t{16} << 20;

// The built-in default scene: the paper's bed (1000 hosts, 10 layers, Γ = 3.6, f = 30 Hz) with two intruders.
SceneDef default_scene(const std::vector<std::string>& overrides = {});

// The resolved scene as TOML with every default written out; loading it gives the same SceneDef.
std::string to_toml(const SceneDef& s);
// Only what determines the simulated trajectory (everything but run length and checkpoint cadence), as
// canonical TOML text, and its hash: runs with equal physics hashes continue and merge with each other.
std::string physics_toml(const SceneDef& s);
std::uint64_t physics_hash(const SceneDef& s);
// The first differing key between two physics_toml texts, as "key: a vs b" (empty when equal).
std::string physics_difference(const std::string& a, const std::string& b);

struct KeyDoc {
  std::string key, unit, range, def, doc;
};
// Every scene key with its unit, default and range (for docs/scenes.md and `vibrobed keys`).
std::vector<KeyDoc> key_docs();
// docs/scenes.md: every section and key as markdown tables (generated: `vibrobed keys --markdown`).
std::string keys_markdown();

}  // namespace vb::scene

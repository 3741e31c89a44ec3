// Fuzz target: the scene loader. Any text is a scene or one vb::Error; a scene that loads writes a resolved
// TOML that loads again to the same physics (scene/load.hpp's promise). Input: scene text, optionally led by
// one line "--set KEY=VALUE" that is applied as an override.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "scene/load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  if (text.rfind("--set ", 0) == 0) {
    const auto nl = text.find('\n');
    sets.push_back(text.substr(6, nl == std::string::npos ? std::string::npos : nl - 6));
    text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  }
  vb::scene::SceneDef s;
  try {
    s = vb::scene::load_scene_text(text, "fuzz.toml", sets);
  } catch (const vb::Error&) {
    return 0;  // refused with a message: fine
  }
  const std::string resolved = vb::scene::to_toml(s);
  try {
    const vb::scene::SceneDef t = vb::scene::load_scene_text(resolved, "resolved.toml");
    if (vb::scene::physics_hash(t) != vb::scene::physics_hash(s)) std::abort();
  } catch (const vb::Error&) {
    std::abort();  // the resolved scene of a valid scene must load
  }
  return 0;
}

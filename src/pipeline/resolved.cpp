#include "pipeline/resolved.hpp"

#include "core/error.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

namespace vb::pipeline {

Timeline Resolved::timeline(std::int64_t end) const {
  return scene_timeline(scene.settle_seconds, scene.settle_cycles, scene.cycles, params, end);
}

std::vector<dem::ParticleInit> Resolved::initial_particles() const {
  return scene::initial_particles(scene, params);
}

Resolved resolve(scene::SceneDef s) {
  Resolved r;
  r.params = scene::make_world_params(s);
  if (s.stats_enabled) r.stats = stats_config(s, r.params);
  r.physics_toml = scene::physics_toml(s);
  r.physics_hash = scene::physics_hash(s);
  r.scene = std::move(s);
  return r;
}

stats::Config stats_config(const scene::SceneDef& s, const dem::WorldParams& p) {
  stats::Config c;
  c.width = s.width;
  c.hosts = s.host_count();
  c.intruders = s.intruder_count();
  c.host_diameter = s.host_diameter;
  c.host_mass = s.host_mass;
  c.intruder_diameter = s.intruder_diameter;
  c.intruder_mass = s.intruder_mass_value();
  c.gravity = p.gravity;
  c.period = p.period();
  c.slices = p.slices_per_cycle;
  c.pixel = s.stats_pixel;
  c.z_lo = -p.amplitude;  // the floor's lowest position
  c.block_cycles = s.stats_block_cycles;
  c.eos_clip = s.stats_eos_clip;
  c.rotates = p.friction();
  c.obs.lab = c.intruders == 0;
  c.obs.single = c.intruders == 1;
  c.obs.pair = c.intruders == 2;
  c.obs.clusters = c.intruders >= 3;
  if (c.obs.pair && !(c.gravity > 0))
    throw Error("stats with two intruders give forces in intruder weights m_I g: drive.gravity must be > 0");
  c.derive(s.stats_height, s.stats_max_separation, s.held_separation.value_or(0.0));
  return c;
}

scene::SceneDef load_scene(const std::optional<std::string>& path, const std::vector<std::string>& sets) {
  return path ? scene::load_scene_file(*path, sets) : scene::default_scene(sets);
}

std::uint64_t replica_seed(std::uint64_t seed, int r) {
  if (r == 0) return seed;
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(r);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return z & ((std::uint64_t{1} << 62) - 1);
}

}  // namespace vb::pipeline

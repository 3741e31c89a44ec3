#include "scene/scene_def.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/sizes.hpp"

namespace vb::scene {

int SceneDef::host_count() const {
  if (!explicit_particles()) return hosts;
  return static_cast<int>(std::count_if(particles.begin(), particles.end(),
                                        [](const ParticleSpec& p) { return p.species == "host"; }));
}

int SceneDef::intruder_count() const {
  if (!explicit_particles()) return intruders;
  return static_cast<int>(particles.size()) - host_count();
}

double SceneDef::intruder_mass_value() const {
  if (intruder_mass) return *intruder_mass;
  const double ratio = intruder_diameter / host_diameter;
  return host_mass * ratio * ratio;  // equal areal density (2D): mass ∝ diameter²
}

double SceneDef::amplitude_value() const {
  if (!drive) return 0.0;
  if (amplitude) return *amplitude;
  const double omega = 2.0 * std::numbers::pi * frequency;
  return gamma * gravity / (omega * omega);
}

// The skin only trades rebuilds against the length of the lists (no contact is ever missed), so its default
// is the cheaper one for the bed's size. A rebuild's cost per particle grows once the bed no longer fits the
// caches, and the fastest of more disks reaches skin/2 sooner; beds kept sorted by cell (as many particles as
// dem::kSortedFrom or more) therefore get three times the skin. Measured with `bench throughput
// --against-paper` (docs/PERFORMANCE.md, "Wide beds, now"): at 10⁵ disks 0.3 d costs 1.06–1.14× the paper's
// bed, 0.2 d 1.16–1.21×, 0.1 d 1.29×; at 10⁴ every skin from 0.1 to 0.4 d costs the same. Beds below the
// threshold keep 0.1 d and every bit of their trajectories.
double SceneDef::skin_value() const {
  if (skin) return *skin;
  const std::int64_t n = std::int64_t{host_count()} + intruder_count();
  return n >= dem::kSortedFrom ? kWideBedSkin : kSkin;
}

double SceneDef::friction_of(PairType t) const {
  const auto& o = pair_friction[static_cast<int>(t)];
  return o ? *o : friction;
}

bool SceneDef::has_friction() const {
  for (int t = 0; t < 5; ++t)
    if (friction_of(static_cast<PairType>(t)) > 0) return true;
  return false;
}

double SceneDef::restitution_of(PairType t) const {
  const auto& o = pair_restitution[static_cast<int>(t)];
  return o ? *o : restitution;
}

}  // namespace vb::scene

#include "scene/scene_def.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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

double SceneDef::restitution_of(PairType t) const {
  const auto& o = pair_restitution[static_cast<int>(t)];
  return o ? *o : restitution;
}

}  // namespace vb::scene

#pragma once
// From a SceneDef to what the World needs: species, γ per pair type, the time step, the initial particles;
// and the stability report of `vibrobed check`.
#include <string>
#include <vector>

#include "dem/params.hpp"
#include "scene/scene_def.hpp"

namespace vb::scene {

struct PairReport {
  std::string name;
  bool present = false;  // can this pair type occur in the scene?
  double m_eff = 0;      // kg
  double damping = 0;    // kg/s
  double critical = 0;   // kg/s, 2√(k m_eff)
  double restitution = 0;
  double contact_time = 0;  // s
  double tc_over_dt = 0;
  double impact_overlap = 0;  // overlap / smaller diameter at the reference impact speed
  // With friction: μ and the tangential spring's half period π/ω_t,d (s), which dt must also resolve.
  double friction = 0;
  double tangential_time = 0;
  double tangential_over_dt = 0;
};

struct CheckReport {
  std::vector<PairReport> pairs;
  double dt = 0;  // s
  std::int64_t steps_per_slice = 0;
  double impact_speed = 0;    // m/s, reference speed for the impact overlap
  double static_overlap = 0;  // overlap / d at the bottom of a column as tall as the bed
  std::vector<std::string> warnings;
  std::vector<std::string> errors;  // settings that cannot be stable: refused
  bool ok() const { return errors.empty(); }
};

// Bounds on the run's step counts (int64 in the World and the schedule): 10⁸ steps per phase slice is a step
// of 1.7e-11 s at 30 Hz; 2⁶² steps leave every sum of two counts representable.
constexpr double kMaxStepsPerSlice = 1e8;
constexpr double kMaxSteps = 4.611686018427387904e18;

CheckReport check_scene(const SceneDef& s);
// Throws vb::Error with every refusal when the scene cannot be stable.
dem::WorldParams make_world_params(const SceneDef& s);
// The generated bed (seeded) or the explicit list; refuses overlapping or sub-floor initial particles.
std::vector<dem::ParticleInit> initial_particles(const SceneDef& s, const dem::WorldParams& p);

}  // namespace vb::scene

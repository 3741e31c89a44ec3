#include "pipeline/particle_view.hpp"

#include <cmath>

namespace vb::pipeline {

render::ParticleView to_particle_view(const dem::Sample& s, double frequency, std::vector<double>* speed) {
  render::ParticleView v;
  v.x = s.x;
  v.z = s.z;
  v.radius = s.radius;
  v.species = s.species;
  v.theta = s.theta;  // empty without friction: a frictionless bed's frames are drawn as before
  v.width = s.width;
  v.floor_z = s.floor_z;
  v.time = s.time;
  const double cycles = s.time * frequency;
  v.phase = cycles - std::floor(cycles);
  // Within rounding of a whole cycle, the slice clock is the exact answer: use it to avoid a phase of
  // 0.99999.
  if (s.slice == 0) v.phase = 0;
  v.cycle = s.drive_step >= 0 ? s.cycle : -1;
  v.slice = s.slice;
  if (speed) {
    speed->resize(s.vx.size());
    for (std::size_t i = 0; i < s.vx.size(); ++i) (*speed)[i] = std::hypot(s.vx[i], s.vz[i]);
    v.scalar = *speed;
  }
  return v;
}

}  // namespace vb::pipeline

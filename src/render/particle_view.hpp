#pragma once
// What the renderer needs of a particle snapshot, independent of the DEM core: the app adapts dem::Sample to
// it (src/pipeline/particle_view.cpp); tests and benchmarks fill it with synthetic beds.
#include <cstdint>
#include <span>

namespace vb::render {

struct ParticleView {
  std::span<const double> x, z, radius;   // m; x in [0, width)
  std::span<const std::uint8_t> species;  // colour key: 0 hosts, 1 intruders, … (empty: all hosts)
  std::span<const double> scalar;  // per-particle quantity for colouring, e.g. speed (empty: by species)
  std::span<const double> theta;   // rad, the angle each disk turned: drawn as a mark (empty: no rotation)
  double width = 0;                // m, periodic box
  double floor_z = 0;              // m, the floor's height now
  double time = 0;                 // s since the drive started
  double phase = 0;                // ωt / 2π in [0, 1)
  std::int64_t cycle = -1;         // whole cycles since the drive started (−1: not driven)
  int slice = -1;                  // phase slice k when the sample is on one, else −1
};

}  // namespace vb::render

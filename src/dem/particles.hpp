#pragma once
// Particle state as structure of arrays. Hot (touched every step): x, z, vx, vz, ax, az.
// Cold (read at rebuilds, samples and contacts): radius, inverse mass, mass, species.
// Rotation (only with friction, else empty): angular velocity, angular acceleration, angle, inverse moment
// of inertia, and the floor contact's tangential spring (a particle has at most one floor contact).
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace vb::dem {

struct Particles {
  std::vector<double> x, z;      // m; x in [0, W)
  std::vector<double> vx, vz;    // m/s
  std::vector<double> ax, az;    // m/s², acceleration at the current positions
  std::vector<double> radius;    // m
  std::vector<double> inv_mass;  // 1/kg
  std::vector<double> mass;      // kg
  std::vector<std::uint8_t> species;
  std::vector<double> omega;        // rad/s, counter-clockwise in the (x, z) plane
  std::vector<double> alpha;        // rad/s², at the current positions
  std::vector<double> theta;        // rad, the angle turned since the start (a mark on the disk)
  std::vector<double> inv_inertia;  // 1/(kg m²), 1/I = 2/(m r²)
  std::vector<double> xi_floor;     // m, the floor contact's ξ (0 while not touching it)

  bool rotates() const { return !omega.empty(); }

  Index size() const { return static_cast<Index>(x.size()); }
  void resize(std::size_t n) {
    for (auto* v : {&x, &z, &vx, &vz, &ax, &az, &radius, &inv_mass, &mass}) v->assign(n, 0.0);
    species.assign(n, 0);
  }
};

}  // namespace vb::dem

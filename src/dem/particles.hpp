#pragma once
// Particle state as structure of arrays. Hot (touched every step): x, z, vx, vz, ax, az.
// Cold (read at rebuilds, samples and contacts): radius, inverse mass, mass, species.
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

  Index size() const { return static_cast<Index>(x.size()); }
  void resize(std::size_t n) {
    for (auto* v : {&x, &z, &vx, &vz, &ax, &az, &radius, &inv_mass, &mass}) v->assign(n, 0.0);
    species.assign(n, 0);
  }
};

}  // namespace vb::dem

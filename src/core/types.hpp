#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace vb {

using Vec2 = Eigen::Vector2d;  // (x, z) in m, or (vx, vz) in m/s
using Index = std::int32_t;

}  // namespace vb

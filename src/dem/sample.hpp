#pragma once
// What the core streams out after a step: a read-only view of the state plus the clock. Observers consume
// Samples; they never mutate the World.
#include <cstdint>
#include <span>

#include "core/types.hpp"

namespace vb::dem {

struct Sample {
  std::int64_t step = 0;        // total steps since the World was made
  std::int64_t drive_step = 0;  // steps since the drive clock started (−1 before)
  double time = 0;              // s since the drive clock started
  std::int64_t cycle = 0;       // whole cycles since the drive clock started
  int slice = -1;               // phase slice k (ωt = 2πk/slices) when the step lands on one, else −1
  double floor_z = 0;           // m
  double floor_vz = 0;          // m/s
  double width = 0;             // m
  std::span<const double> x, z, vx, vz, radius, mass;
  std::span<const std::uint8_t> species;
  // rad/s and rad: each disk's angular velocity and the angle it turned (empty without friction).
  std::span<const double> omega, theta;
  std::span<const Index> large;  // indices of the large particles (intruders), in slot order
  // Horizontal impulse (N·s) on each large particle from its contacts with hosts, summed over the steps since
  // the previous slice sample (one slice window, T/slices, ending at this sample). Empty unless the
  // intruder-impulse effect is on.
  std::span<const double> impulse_x;
};

}  // namespace vb::dem

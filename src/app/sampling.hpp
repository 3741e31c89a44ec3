#pragma once
// Sample times of movies and snapshot exports must fall on steps: the samples per cycle must be a whole number
// dividing the steps per cycle. Returns the stride in steps, or throws naming `what` (the option or key).
#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"
#include "dem/world.hpp"
#include "scene/scene_def.hpp"

namespace vb::app {

inline std::int64_t sample_stride(double rate, double frequency, std::int64_t steps_per_cycle,
                                  const std::string& what) {
  const double per_cycle = rate / frequency;
  const auto pc = static_cast<std::int64_t>(std::llround(per_cycle));
  if (pc < 1 || std::fabs(per_cycle - static_cast<double>(pc)) > 1e-9 || steps_per_cycle % pc != 0)
    throw Error(what + " = " + format_number(rate, 6) + " samples/s is " + format_number(per_cycle, 6) +
                " per cycle, which must be a whole number dividing the " + std::to_string(steps_per_cycle) +
                " steps per cycle (e.g. " + format_number(20 * frequency, 6) +
                " per second, one per phase slice, or " + format_number(frequency, 6) + ", one per cycle)");
  return steps_per_cycle / pc;
}

// Re-simulations (movies, snapshot exports) follow the scene's own bring-up: undriven settling, then the settling
// cycles of the drive. Leaves the world at the first measured step and returns its drive step.
inline std::int64_t run_to_measurement(dem::World& w, const scene::SceneDef& s) {
  const std::int64_t settle = std::llround(s.settle_seconds / w.params().dt);
  while (w.step_count() < settle) w.step();
  w.start_drive();
  const std::int64_t start = s.settle_cycles * w.params().steps_per_cycle();
  while (w.drive_step() < start) w.step();
  return start;
}

}  // namespace vb::app

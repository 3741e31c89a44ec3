#pragma once
#include <cstdint>

#include "scene/scene_def.hpp"

namespace vb::app {

int check_command(const scene::SceneDef& s);

struct BenchOptions {
  bool json = false;
  bool static_bed = false;
  std::int64_t steps = 0;  // 0: choose from a time budget
  double seconds = 3.0;    // wall seconds of measurement when steps = 0
};
int bench_throughput(const BenchOptions& o);

}  // namespace vb::app

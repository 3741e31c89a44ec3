#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene_def.hpp"

namespace vb::app {

int check_command(const scene::SceneDef& s);

struct BenchOptions {
  bool json = false;
  bool static_bed = false;
  std::int64_t steps = 0;  // 0: choose from a time budget
  double seconds = 3.0;    // wall seconds of measurement when steps = 0
  bool observers = false;  // also time the step with every Fig 1–5 observer attached
  double settle_seconds = -1;  // s of undriven settling first (−1: 0.5, or 1.5 for --static)
  std::int64_t warmup_cycles = 30;  // driven cycles before timing (vibrated bed)
  std::vector<std::string> sets;    // scene overrides, e.g. run.skin=0.2
};
int bench_throughput(const BenchOptions& o);

struct AccuracyOptions {
  bool json = false;
  bool quick = false;     // shortened sweep (minutes)
  std::string markdown;   // also write the markdown table to this file
  std::string plot;       // also draw error against cost into this PNG
};
int bench_accuracy(const AccuracyOptions& o);

}  // namespace vb::app

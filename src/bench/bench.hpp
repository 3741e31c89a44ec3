#pragma once
// `vibrobed bench`: throughput of the step, accuracy against cost (time step, integrator, statistics), the
// renderer's frame rates. The benches are their own library (vb_bench): the program links it, the tests do
// not.
#include <cstdint>
#include <string>
#include <vector>

namespace vb::bench {

struct ThroughputOptions {
  bool json = false;
  bool static_bed = false;
  std::int64_t steps = 0;           // 0: choose from a time budget
  double seconds = 3.0;             // wall seconds of measurement when steps = 0
  bool observers = false;           // also time the step with every Fig 1–5 observer attached
  double settle_seconds = -1;       // s of undriven settling first (−1: 0.5, or 1.5 for --static)
  std::int64_t warmup_cycles = 30;  // driven cycles before timing (vibrated bed)
  std::vector<std::string> sets;    // scene overrides, e.g. run.skin=0.2
  std::string isa;                  // kernel path: baseline, avx2, avx512 ("": the best this CPU runs)
  bool paths = false;               // also time every kernel path and the near lists off, alternating
  bool against_paper = false;       // also time the default scene's bed, alternating, for the cost ratio
  double friction = 0;              // > 0: also time the bed with contact.friction = this, alternating
};
int bench_throughput(const ThroughputOptions& o);

struct AccuracyOptions {
  bool json = false;
  bool quick = false;    // shortened sweep and statistics (under ten minutes together)
  std::string markdown;  // also write the sweep's markdown table to this file
  std::string plot;      // also draw error against cost into this PNG
  std::string only;  // "sweep" (integrators × time steps), "stats" (error against simulated time), "": both
  double stats_seconds = 0;       // s, longest simulated time per statistics quantity (0: 16, or 213 in full)
  std::vector<std::string> sets;  // scene overrides for the statistics part (default: the paper's bed)
  std::string stats_markdown;     // the statistics table, fits and target costs
  std::string stats_plot;         // error against simulated time, log–log, into this PNG
  std::string plan_data;          // the curve the plan uses (assets/accuracy/statistics.json)
  std::string from_data;          // no simulation: the statistics table and plot from this data file
};
int bench_accuracy(const AccuracyOptions& o);

struct RenderOptions {
  bool json = false;
  int frames = 0;      // 0: as many as fit in `seconds`
  double seconds = 3;  // per measurement
  std::string dir;     // where the PNG run writes (default: a temporary folder, removed after)
  int encoders = 2;    // PNG encoder threads of the frame sink
};
int bench_render(const RenderOptions& o);

}  // namespace vb::bench

#pragma once
// The third axis of `vibrobed bench accuracy`: the standard error of the halo depth (one intruder) and of the
// cycle-averaged MD force at 3–4 D (two intruders) against simulated time T, on the paper's bed at the
// default setting. One run per quantity (the halo's with its no-intruder reference beside it, the same
// length, as the runner pairs them); at doubling T the accumulators are analysed by the run's own analysis
// (stats::analyse) and the estimate with its block-averaged standard error recorded; σ(T) = σ₁/√T is fitted
// (statistics_curve.hpp).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/statistics_curve.hpp"

namespace vb::bench {

using pipeline::block_plateau;
using pipeline::BlockLevel;
using pipeline::ErrorFit;
using pipeline::ErrorPoint;
using pipeline::fit_error_curve;
using pipeline::kForceQuantity;
using pipeline::kHaloQuantity;
using pipeline::PlateauChoice;

struct StatsCurveOptions {
  std::vector<std::string> sets;  // scene overrides after the bench's own (the paper's bed by default)
  double seconds = 0;             // s, the longest T per quantity
  std::int64_t block_cycles =
      0;               // cycles per block of the shortest level (0: the scene's stats.block_cycles)
  int levels = 5;      // block lengths 1, 2, 4, … × block_cycles, fed the same samples
  int min_blocks = 8;  // the shortest T, and any level used, holds at least this many blocks
  bool halo = true, force = true;
  bool progress = false;  // a line per point on stderr
};

struct StatsCurveRow {
  std::string quantity;    // kHaloQuantity or kForceQuantity
  double sim_seconds = 0;  // s measured (after settling)
  std::int64_t cycles = 0;
  double value = 0;               // halo depth (fraction) or force (W_I, attraction > 0)
  double standard_error = 0;      // block-averaged, at the level block_plateau chose
  int level = -1;                 // the level block_plateau chose
  std::int64_t block_cycles = 0;  // of that level
  double blocks = 0;              // of that level
  bool plateau = false;           // false: no longer block confirmed the error (a lower bound if they rose)
  std::vector<double> errors;     // the standard error at every level (NaN where a level has too few blocks)
  double samples = 0;             // slice samples behind the value (force: slice windows in the 3–4 D bin)
  double n_effective = 0;         // at the shortest level
  double bin_share = 0;           // force: fraction of the time at 3–4 D (NaN for the halo)
  // Halo: the part of standard_error from the intruder run's ring count alone (the rest is the reference's).
  double error_from_run = 0;
};

struct StatsCurveCost {
  double sim_seconds = 0;
  double cpu_seconds = 0;           // CPU time of the measuring thread (= wall on an idle core)
  double ns_per_particle_step = 0;  // with the observers (and, for the halo, its reference run beside it)
  double cpu_per_sim_second() const { return sim_seconds > 0 ? cpu_seconds / sim_seconds : 0; }
};

struct StatsCurve {
  std::vector<StatsCurveRow> rows;
  // Fitted to the rows with a plateau (all rows, and fit_lower_bound set, when none has one).
  ErrorFit halo, force;
  bool halo_lower_bound = false, force_lower_bound = false;
  StatsCurveCost halo_cost, force_cost;    // the halo's includes its reference run
  double force_bin_share = 0;              // at the longest T
  std::vector<std::int64_t> block_cycles;  // per level
  double max_seconds = 0;
  nlohmann::json bed;  // the bed measured on (hosts, width, Γ, e, integrator, t_c/dt, …)
};

// Throws vb::Error when the options do not make a measurement (T too short for min_blocks blocks at the
// shortest point, a bed too narrow for the 3–4 D bin, a bad --set).
StatsCurve measure_statistics_curve(const StatsCurveOptions& o);

// The "statistics" object of the bench JSON, which is also the plan's data file (with `meta` merged in).
nlohmann::json statistics_json(const StatsCurve& c);
// The curve back from that object (rows, fits, costs), e.g. after merging a new quantity into the data file,
// so that the table and the plot show what the plan will use. Throws vb::Error when it is not such an object.
StatsCurve statistics_from_json(const nlohmann::json& j);
// The second markdown table, the fits and what target errors cost.
std::string statistics_markdown(const StatsCurve& c);
// Error against simulated time, log–log: the measured points and the 1/√T fits.
void plot_statistics_curve(const std::string& path, const StatsCurve& c);
// v through printf's `fmt` ("%.4g"), as the reports and messages above write numbers.
std::string printf_number(const char* fmt, double v);

}  // namespace vb::bench

#pragma once
// The measured statistics curve: how the standard error of the halo depth and of the cycle-averaged MD force
// at 3–4 D falls with simulated time T, σ(T) = σ₁ / √T. `vibrobed bench accuracy` measures it (one run per
// quantity, its accumulators analysed at doubling T) and writes it as a small JSON file
// (assets/accuracy/statistics.json); the plan reads it to say what a target error costs.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace vb::pipeline {

// One measured point: the standard error at T and the number of blocks it came from (which sets its own
// uncertainty: a standard error from B blocks is uncertain by about 1/√(2(B − 1)) of itself).
struct ErrorPoint {
  double seconds = 0;  // s simulated
  double error = 0;    // standard error of the estimate at T
  double blocks = 0;   // blocks behind it
};

// σ(T) fitted to the points, in log–log with weights 2(B − 1) (the inverse variance of ln σ):
//   the 1/√T law, ln σ₁ = weighted mean of ln σ + ½ ln T, and its χ² per degree of freedom;
//   a free power law σ ∝ T^p, the exponent and its error (inflated by √(χ²/dof) when that exceeds 1).
// The points of one run are nested (the accumulators at 2T contain those at T), so they are positively
// correlated and the formal errors are somewhat optimistic; the longest T weighs most, as it should.
struct ErrorFit {
  std::size_t points = 0;
  double sigma1 = 0;            // σ at T = 1 s, in the quantity's unit × √s (NaN: no usable point)
  double sigma1_rel_error = 0;  // relative
  double chi2_per_dof = 0;      // of the 1/√T law (NaN with one point)
  double exponent = 0;          // free fit (NaN with fewer than two distinct T)
  double exponent_error = 0;
};
ErrorFit fit_error_curve(std::span<const ErrorPoint> points);

// The block length to trust, from standard errors of the same estimate with blocks of doubling length
// (level l: blocks 2^l × the shortest): the rule of core/block_error.hpp — the first level after which a
// longer block no longer raises the error beyond twice its own noise (e_l / √(2(B_l − 1))); the larger of the
// two is reported. Levels with fewer than `min_blocks` blocks or no finite error are not used. Without such a
// plateau the longest usable level is reported with plateau = false: then the error is a lower bound (the
// correlation time is not shorter than the blocks) or, with one level only, unchecked.
struct BlockLevel {
  double error = 0;
  double blocks = 0;
};
struct PlateauChoice {
  int level = -1;  // −1: no usable level
  double error = 0;
  bool plateau = false;
};
PlateauChoice block_plateau(std::span<const BlockLevel> levels, double min_blocks);

// The two quantities, as named in the data file, the JSON rows and the plan.
inline constexpr const char* kHaloQuantity = "halo_depth";
inline constexpr const char* kForceQuantity = "force_md_3_4D";

// What the plan needs from the data file.
struct StatisticsData {
  std::string path;
  std::optional<double> halo_sigma1;   // fraction of the density × √s
  std::optional<double> force_sigma1;  // W_I × √s (per simulated second of the whole run, not of the bin)
  double force_bin_share = 0;          // fraction of the force run's time spent at 3–4 D
  double max_seconds = 0;              // longest T measured (of either quantity)
  double halo_max_seconds = 0, force_max_seconds = 0;  // per quantity (0: not recorded)
  std::string measured;                                // date
  // The bed it was measured on (compared with a scene by the plan).
  int hosts = 0;
  double width = 0, gamma = 0, frequency = 0, restitution = 0, restitution_host_intruder = 0, tc_over_dt = 0;
  double intruder_diameter = 0;
  std::string integrator;
  std::int64_t block_cycles = 0;
};

// Reads a data file written by `bench accuracy --write-plan-data`; throws vb::Error naming the file and what
// is wrong (unreadable, not JSON, no quantity with a positive finite sigma1).
StatisticsData read_statistics_data(const std::string& path);

// The committed data file: assets/accuracy/statistics.json found by walking up from the executable's folder
// (build*/src/vibrobed and build*/tests/… sit inside the source tree), then share/vibrobed/accuracy/ beside
// an installed binary, then the source tree the binary was built from. nullopt when none exists.
std::optional<std::string> find_statistics_data();

}  // namespace vb::pipeline

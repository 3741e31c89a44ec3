// Whether the blocks are long enough for the quantities with slow dynamics (issue 23): analysis.hpp,
// block_correlations.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "stats/analysis.hpp"
#include "stats/analysis_fields.hpp"

namespace vb::stats {
namespace {

// Lag-1 autocorrelation of a series (blocks without samples left out of both sums).
double lag1(const std::vector<double>& x) {
  double m = 0;
  int n = 0;
  for (double v : x)
    if (std::isfinite(v)) {
      m += v;
      ++n;
    }
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  m /= n;
  double num = 0, den = 0;
  for (std::size_t b = 0; b < x.size(); ++b) {
    if (!std::isfinite(x[b])) continue;
    den += (x[b] - m) * (x[b] - m);
    if (b + 1 < x.size() && std::isfinite(x[b + 1])) num += (x[b] - m) * (x[b + 1] - m);
  }
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

void judge(Analysis& a, const Config& c, const std::string& name, const std::string& what,
           const std::vector<double>& series) {
  if (series.size() < 5) return;
  const double r1 = lag1(series), sigma = 1.0 / std::sqrt(static_cast<double>(series.size()));
  if (!std::isfinite(r1)) return;
  detail::add_scalar(a, "block_r1_" + name, "", r1, sigma, 0, static_cast<double>(series.size()));
  if (r1 <= 2.0 * sigma) return;
  char b[512];
  std::snprintf(b, sizeof b,
                "blocks of %lld cycles are shorter than the correlation time of %s (lag-1 correlation of its "
                "%zu block means %.2f, > 2/√B = %.2f): its errors, and those of what follows it, are too "
                "small; lengthen stats.block_cycles or run more replicas",
                static_cast<long long>(c.block_cycles), what.c_str(), series.size(), r1, 2.0 * sigma);
  a.notes.push_back(b);
}

}  // namespace

void block_correlations(Analysis& a, const StatsSet& run_in) {
  StatsSet run = run_in;
  run.close_block();
  if (!run.keeps_blocks()) return;
  const Config& c = run.config();
  const auto slices = static_cast<std::size_t>(c.slices);
  if (run.single())
    judge(a, c, "intruder_z", "the intruder's height", run.single()->height().block_means(0, 1, slices, 0));
  if (run.pair()) {
    const PairFrame& p = *run.pair();
    const auto groups = slices * static_cast<std::size_t>(c.bins);
    judge(a, c, "intruder_z_pair", "the pair's left height", p.height().block_means(0, 1, groups, 0));
    // The mean separation per block from its pixel-wide histogram (a held pair's is fixed: nothing to judge).
    if (c.held_separation == 0) {
      std::vector<double> sep;
      for (std::size_t i = 0; i < p.fine().entries(); ++i) {
        const std::vector<double> f = p.fine().block_means(0, 1, 1, i);
        if (sep.empty()) sep.assign(f.size(), 0.0);
        for (std::size_t b = 0; b < f.size(); ++b) sep[b] += (i + 0.5) * c.pixel * f[b];
      }
      judge(a, c, "separation", "the pair's separation", sep);
    }
  }
  if (run.clusters()) {
    judge(a, c, "cluster_nn", "the intruders' nearest-neighbour distance",
          run.clusters()->scalars().block_means(0, 1, 1, 0));
    judge(a, c, "cluster_largest", "the largest cluster", run.clusters()->scalars().block_means(0, 1, 1, 1));
  }
}

}  // namespace vb::stats

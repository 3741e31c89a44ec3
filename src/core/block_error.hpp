#pragma once
// Standard error of the mean of a correlated series by block averaging (Flyvbjerg & Petersen 1989): average
// neighbouring values pairwise, level after level; the naive error of the blocked series grows until blocks
// are longer than the correlation time and then plateaus. We report the estimate where the next level no
// longer rises by more than twice its own noise (among levels with at least `min_blocks` blocks; the last
// level if none), and the effective number of independent samples it implies.
#include <cmath>
#include <cstddef>
#include <vector>

namespace vb {

struct MeanError {
  double mean = 0;
  double error = 0;        // standard error of the mean
  double n_effective = 0;  // N · var / (N · error²): independent samples the error corresponds to
  std::size_t n = 0;
};

inline MeanError block_mean_error(std::vector<double> x, std::size_t min_blocks = 16) {
  MeanError r;
  r.n = x.size();
  if (x.empty()) return r;
  double sum = 0;
  for (double v : x) sum += v;
  r.mean = sum / x.size();
  if (x.size() < 2) return r;
  auto naive = [](const std::vector<double>& y) {
    double m = 0, s2 = 0;
    for (double v : y) m += v;
    m /= y.size();
    for (double v : y) s2 += (v - m) * (v - m);
    return std::sqrt(s2 / (y.size() - 1) / y.size());
  };
  double var = 0;
  for (double v : x) var += (v - r.mean) * (v - r.mean);
  var /= (x.size() - 1);
  // Level estimates and their own uncertainty σ_l ≈ e_l / √(2 (n_l − 1)).
  std::vector<double> est{naive(x)}, sig;
  sig.push_back(est.back() / std::sqrt(2.0 * (x.size() - 1)));
  while (x.size() / 2 >= min_blocks) {
    std::vector<double> y(x.size() / 2);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = 0.5 * (x[2 * i] + x[2 * i + 1]);
    x.swap(y);
    est.push_back(naive(x));
    sig.push_back(est.back() / std::sqrt(2.0 * (x.size() - 1)));
  }
  // The plateau: the first level after which blocking no longer raises the estimate beyond its noise.
  double best = est.back();
  for (std::size_t l = 0; l + 1 < est.size(); ++l) {
    if (est[l + 1] - est[l] < 2.0 * sig[l + 1]) {
      best = std::max(est[l], est[l + 1]);
      break;
    }
  }
  r.error = best;
  r.n_effective = best > 0 ? var / (best * best) : static_cast<double>(r.n);
  return r;
}

}  // namespace vb

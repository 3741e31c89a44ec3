#include "stats/eos.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/rng.hpp"

namespace vb::stats {

double shock_height(const std::vector<double>& k, double z_lo, double pixel) {
  const int n = static_cast<int>(k.size());
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> s(n);
  for (int r = 0; r < n; ++r) {
    const double lo = k[r > 0 ? r - 1 : 0], hi = k[r + 1 < n ? r + 1 : n - 1];
    s[r] = 0.25 * lo + 0.5 * k[r] + 0.25 * hi;
  }
  std::vector<double> g(n, -INFINITY);  // −dK/dz at interior rows
  int best = 1;
  for (int r = 1; r + 1 < n; ++r) {
    g[r] = -(s[r + 1] - s[r - 1]) / (2.0 * pixel);
    if (g[r] > g[best]) best = r;
  }
  double shift = 0;
  if (best - 1 >= 1 && best + 1 <= n - 2) {
    const double a = g[best - 1], b = g[best], c = g[best + 1];
    const double curv = a - 2.0 * b + c;
    if (curv < 0) shift = std::clamp(0.5 * (a - c) / curv, -0.5, 0.5);
  }
  return z_lo + (best + 0.5 + shift) * pixel;
}

ShockEstimate shock_estimate(const std::vector<double>& k, const std::vector<double>& err, double z_lo,
                             double pixel, int draws, std::uint64_t seed) {
  ShockEstimate r;
  r.z = shock_height(k, z_lo, pixel);
  Rng rng(seed);
  std::vector<double> y(k.size());
  double s = 0, s2 = 0;
  for (int d = 0; d < draws; ++d) {
    // Box–Muller on our own engine keeps the draws identical with every standard library.
    for (std::size_t i = 0; i < k.size(); ++i) {
      const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
      const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
      y[i] = k[i] + (std::isfinite(err[i]) ? err[i] : 0.0) * g;
    }
    const double z = shock_height(y, z_lo, pixel);
    s += z;
    s2 += z * z;
  }
  const double m = s / draws;
  r.error = draws > 1 ? std::sqrt(std::max(0.0, (s2 - draws * m * m) / (draws - 1))) : 0.0;
  return r;
}

}  // namespace vb::stats

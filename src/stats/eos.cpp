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

namespace {

// Coefficients c with g[r] = Σ_i c_i K_i for the smoothed central difference of shock_height (edges
// repeated).
std::vector<double> slope_coefficients(int n, int r, double pixel) {
  std::vector<double> c(n, 0.0);
  auto add_smoothed = [&](int row, double w) {  // w · S[row], S = [1, 2, 1]/4 with edge rows repeated
    c[row > 0 ? row - 1 : 0] += 0.25 * w;
    c[row] += 0.5 * w;
    c[row + 1 < n ? row + 1 : n - 1] += 0.25 * w;
  };
  add_smoothed(r + 1, -1.0 / (2.0 * pixel));
  add_smoothed(r - 1, +1.0 / (2.0 * pixel));
  return c;
}

std::vector<double> slopes(const std::vector<double>& k, double pixel) {
  const int n = static_cast<int>(k.size());
  std::vector<double> g(n, -INFINITY);
  for (int r = 1; r + 1 < n; ++r) {
    const std::vector<double> c = slope_coefficients(n, r, pixel);
    double v = 0;
    for (int i = 0; i < n; ++i) v += c[i] * k[i];
    g[r] = v;
  }
  return g;
}

struct Peak {
  int row = -1, col = -1;  // the peak and its key col (−1: none)
  double z = 0;
  bool refined = false;  // the parabola placed it between rows
};

// Rules 2 and 3 on one profile; rows [lo, hi] are the bed.
Peak find_peak(const std::vector<double>& g, int lo, int hi, double z_lo, double pixel) {
  const int n = static_cast<int>(g.size());
  Peak p;
  int best = -1;
  for (int r = std::max(lo + 1, 1); r <= std::min(hi - 1, n - 2); ++r)
    if (best < 0 || g[r] > g[best]) best = r;
  if (best < 0 || !(g[best] > 0) || !(g[best] > g[best - 1] && g[best] > g[best + 1])) return p;
  p.row = best;
  // The key col on each side: the lowest g before the first higher one (or the end of the interior rows).
  auto col = [&](int step) {
    int c = -1;
    for (int r = best + step; r >= 1 && r <= n - 2; r += step) {
      if (g[r] > g[best]) break;
      if (c < 0 || g[r] < g[c]) c = r;
    }
    return c;
  };
  const int a = col(-1), b = col(+1);
  p.col = a < 0 ? b : (b < 0 ? a : (g[a] > g[b] ? a : b));
  double shift = 0;
  const double ga = g[best - 1], gb = g[best], gc = g[best + 1];
  const double curv = ga - 2.0 * gb + gc;
  if (curv < 0 && std::isfinite(curv)) {
    shift = std::clamp(0.5 * (ga - gc) / curv, -0.5, 0.5);
    p.refined = true;
  }
  p.z = z_lo + (best + 0.5 + shift) * pixel;
  return p;
}

}  // namespace

ShockFront shock_front(const std::vector<double>& k, const std::vector<double>& k_err,
                       const std::vector<double>& n, double layer, double z_lo, double pixel, int draws,
                       std::uint64_t seed) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ShockFront f;
  f.z = f.z_error = f.surface = kNaN;
  const int rows = static_cast<int>(k.size());
  if (rows < 3 || n.size() != k.size() || !(layer > 0)) return f;
  int lo = -1;
  for (int r = 0; r < rows && lo < 0; ++r)
    if (n[r] > 0) lo = r;
  double above = 0;
  for (int r = rows - 1; r >= 0; --r) {
    if (n[r] > 0 && above + n[r] >= layer) {
      f.surface = z_lo + (r + 1 - (layer - above) / n[r]) * pixel;
      break;
    }
    above += std::max(0.0, n[r]);
  }
  if (lo < 0 || !std::isfinite(f.surface)) return f;
  int hi = -1;
  for (int r = 0; r < rows; ++r)
    if (z_lo + (r + 0.5) * pixel < f.surface) hi = r;
  const std::vector<double> g = slopes(k, pixel);
  const Peak p = find_peak(g, lo, hi, z_lo, pixel);
  if (p.row < 0) return f;
  f.z = p.z;
  if (p.col >= 0) {
    const std::vector<double> cp = slope_coefficients(rows, p.row, pixel),
                              cc = slope_coefficients(rows, p.col, pixel);
    double var = 0;
    for (int i = 0; i < rows; ++i) {
      const double e = std::isfinite(k_err[i]) ? k_err[i] : 0.0;
      var += std::pow((cp[i] - cc[i]) * e, 2);
    }
    f.prominence = g[p.row] - g[p.col];
    f.prominence_error = std::sqrt(var);
    f.significance = f.prominence_error > 0 ? f.prominence / f.prominence_error : kNaN;
    f.significant = f.prominence_error > 0 && f.significance >= kShockSignificance;
  }
  // The height's error: redrawn profiles (same bed rows), the spread of the heights of those that find a
  // peak.
  Rng rng(seed);
  std::vector<double> y(k.size());
  double s = 0, s2 = 0;
  int found = 0;
  for (int d = 0; d < draws; ++d) {
    // Box–Muller on our own engine keeps the draws identical with every standard library.
    for (std::size_t i = 0; i < k.size(); ++i) {
      const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
      const double gauss = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
      y[i] = k[i] + (std::isfinite(k_err[i]) ? k_err[i] : 0.0) * gauss;
    }
    const Peak q = find_peak(slopes(y, pixel), lo, hi, z_lo, pixel);
    if (q.row < 0) continue;
    s += q.z;
    s2 += q.z * q.z;
    ++found;
  }
  const double m = found ? s / found : 0.0;
  f.z_error = found > 1 ? std::sqrt(std::max(0.0, (s2 - found * m * m) / (found - 1))) : (found ? 0.0 : kNaN);
  // A peak the parabola cannot place (next to the lowest row, where g has no lower neighbour) is known to its
  // row only: at least the spread of a uniform position within it.
  if (!p.refined) f.z_error = std::max(f.z_error, pixel / std::sqrt(12.0));
  return f;
}

}  // namespace vb::stats

#include <gtest/gtest.h>

#include <cmath>

#include "core/block_error.hpp"
#include "core/rng.hpp"

using namespace vb;

// AR(1) series x_t = φ x_{t−1} + ε_t: the variance of the mean of N values is
// σ²_x (1 + φ) / ((1 − φ) N) for N ≫ correlation time, with σ²_x = σ²_ε / (1 − φ²).
TEST(BlockError, MatchesKnownVarianceOfCorrelatedSeries) {
  const double phi = 0.8;
  const std::size_t n = 1 << 16;
  const double expected = std::sqrt(1.0 / (1 - phi * phi) * (1 + phi) / (1 - phi) / n);
  // The estimate is itself noisy: average the ratio over independent series.
  double ratio = 0;
  const int reps = 20;
  Rng rng(7);
  for (int r = 0; r < reps; ++r) {
    std::vector<double> x(n);
    double v = 0;
    for (auto& xi : x) {
      // unit-variance noise from a sum of 12 uniforms
      double e = -6;
      for (int k = 0; k < 12; ++k) e += rng.uniform();
      v = phi * v + e;
      xi = v;
    }
    const MeanError m = block_mean_error(x);
    ratio += m.error / expected;
    EXPECT_GT(m.n_effective, 0.4 * n * (1 - phi) / (1 + phi));
    EXPECT_LT(m.n_effective, 2.5 * n * (1 - phi) / (1 + phi));
  }
  EXPECT_NEAR(ratio / reps, 1.0, 0.12);
}

TEST(BlockError, IndependentSamplesGiveNaiveError) {
  Rng rng(3);
  std::vector<double> x(4096);
  for (auto& v : x) v = rng.uniform();
  const MeanError m = block_mean_error(x);
  EXPECT_NEAR(m.mean, 0.5, 0.02);
  EXPECT_NEAR(m.error, std::sqrt(1.0 / 12 / 4096), 0.3 * std::sqrt(1.0 / 12 / 4096));
}

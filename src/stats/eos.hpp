#pragma once
// The equation of state and the shock front, as pure functions on averaged fields (PHYSICS.md §3).
#include <cstdint>
#include <vector>

namespace vb::stats {

// P = 2 K (n_c + n) / (n_c − n) (Eq. 1 of the paper), n number per area, K horizontal kinetic energy per area.
// Both n and n_c are given per pixel (the ratio is dimensionless) and K in J per pixel, so P = 2 (K / A_px) ·
// (n_c + n) / (n_c − n) in N/m. Near close packing P diverges: n is clipped at clip · n_c (then ∂P/∂n = 0).
struct Pressure {
  double p = 0;      // N/m
  double dp_dn = 0;  // N/m per (host per pixel)
  double dp_dk = 0;  // N/m per (J per pixel)
  bool clipped = false;
};

inline Pressure eos_pressure(double n, double k, double n_c, double clip, double pixel_area) {
  Pressure r;
  const double n_max = clip * n_c;
  if (n > n_max) {
    n = n_max;
    r.clipped = true;
  }
  const double ratio = (n_c + n) / (n_c - n);
  r.p = 2.0 * k / pixel_area * ratio;
  r.dp_dk = 2.0 / pixel_area * ratio;
  // d/dn (n_c + n)/(n_c − n) = 2 n_c / (n_c − n)²
  r.dp_dn = r.clipped ? 0.0 : 2.0 * k / pixel_area * 2.0 * n_c / ((n_c - n) * (n_c - n));
  return r;
}

// Shock front height per slice: the height of the maximum of −dK̄₀/dz (PHYSICS.md §3).
// Smoothing: the x-averaged profile K̄₀(z) is first smoothed along z with the binomial filter [1, 2, 1] / 4
// (edge rows repeated), which removes the row-to-row noise that a derivative amplifies while moving a peak by
// less than a row; −dK/dz is then the central difference at each interior row, the maximum is taken over the
// interior rows and refined to sub-pixel height by the parabola through it and its two neighbours (the shift is
// at most half a row). Returns the height in m (NaN when the profile has fewer than three rows).
double shock_height(const std::vector<double>& k, double z_lo, double pixel);

// The shock height and its standard error by a parametric bootstrap: the profile is redrawn `draws` times with
// independent normal errors per row (σ = `err`, rows taken as uncorrelated), with a fixed seed so that the
// answer is reproducible; the error is the standard deviation of the redrawn heights.
struct ShockEstimate {
  double z = 0;      // m
  double error = 0;  // m
};
ShockEstimate shock_estimate(const std::vector<double>& k, const std::vector<double>& err, double z_lo,
                             double pixel, int draws, std::uint64_t seed);

}  // namespace vb::stats

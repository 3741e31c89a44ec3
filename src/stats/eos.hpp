#pragma once
// The equation of state and the shock front, as pure functions on averaged fields (PHYSICS.md §3).
#include <cstdint>
#include <vector>

namespace vb::stats {

// P = 2 K (n_c + n) / (n_c − n) (Eq. 1 of the paper), n number per area, K horizontal kinetic energy per
// area. Both n and n_c are given per pixel (the ratio is dimensionless) and K in J per pixel, so P = 2 (K /
// A_px) · (n_c + n) / (n_c − n) in N/m. Near close packing P diverges: n is clipped at clip · n_c (then ∂P/∂n
// = 0).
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
// interior rows and refined to sub-pixel height by the parabola through it and its two neighbours (the shift
// is at most half a row). Returns the height in m (NaN when the profile has fewer than three rows).
double shock_height(const std::vector<double>& k, double z_lo, double pixel);

// The shock front the paper marks with arrows (Figs 2, 4): a significant peak of −dK̄₀/dz inside the bed, or
// none. The rule, per slice, on the x-averaged reference profiles K̄₀(z) and n̄₀(z):
//  1. The bed: from the lowest row holding hosts up to the free surface, the height above which one layer's
//     worth of hosts lies (px / d hosts per pixel column: the top layer is the surface). Above it K̄₀ per
//     pixel falls with the density, and that drop is no shock. (A threshold on n̄₀ itself does not work: near
//     the floor n̄₀ per pixel shows layering spikes above close packing.)
//  2. g = −dK/dz of the [1, 2, 1]/4-smoothed profile (as shock_height), at interior rows. The candidate is
//  the
//     largest g strictly inside the bed (above its lowest row, below the highest row whose centre lies under
//     the surface: that row holds the surface's own drop), and it must be positive (K̄₀ falling with height)
//     and a local maximum, above both neighbours; otherwise the steepest descent is the edge of the bed (the
//     surface's drop reaching down) or there is none, and there is no front.
//  3. Its prominence: g at the peak minus the higher of its two key cols, the lowest g between the peak and
//  the
//     first higher g on each side (or the end of the profile). Peak and cols are linear in K̄₀, so the
//     prominence's standard error follows from the rows' errors (rows taken as independent).
//  4. Significant when prominence / error ≥ kShockSignificance (3: the peak is the largest of some fifteen
//  rows,
//     so a 2σ bar would let noise through about once per slice).
// The height is refined by the parabola through the peak and its neighbours; its error comes from a seeded
// parametric bootstrap over the rows' errors (the standard deviation of the redrawn heights that find a
// peak).
inline constexpr double kShockSignificance = 3.0;
struct ShockFront {
  double z = 0, z_error = 0;                    // m (NaN: no peak inside the bed)
  double prominence = 0, prominence_error = 0;  // units of K per metre (0 ± 0 without a peak)
  double significance = 0;                      // prominence / its error (0 without a peak)
  double surface = 0;                           // m, the free surface of rule 1
  bool significant = false;
};
// `layer`: hosts per pixel column in one layer (pixel / host diameter).
ShockFront shock_front(const std::vector<double>& k, const std::vector<double>& k_err,
                       const std::vector<double>& n, double layer, double z_lo, double pixel, int draws,
                       std::uint64_t seed);

}  // namespace vb::stats

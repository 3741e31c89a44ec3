#pragma once
// Colormaps as 256-entry sRGB tables. The CPU lookup here and the shader lookup (the same table uploaded as a
// texture, linearly interpolated) give the same colours, which test_render checks.
//   viridis   perceptually uniform sequential map for n̄, K̄, P
//   coolwarm  Moreland's diverging map (blue–grey–red, built in Msh space) for Δn, ΔK, centred on zero
//   gray      black to white, linear in CIE L*: prints in greyscale like the paper's figures
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/quantities.hpp"
#include "render/geometry.hpp"

namespace vb::render {

enum class ColormapId { viridis, coolwarm, gray };

struct Colormap {
  ColormapId id;
  std::string name;
  bool diverging = false;
  std::array<std::array<float, 3>, 256> table{};  // sRGB 0–1

  // Colour at t ∈ [0, 1] (clamped), linear between table entries.
  Rgba at(double t) const;
  // The table as RGBA bytes, for the shader's texture.
  std::vector<unsigned char> rgba8() const;
};

const Colormap& colormap(ColormapId id);
// The map drawn for a colour policy by default: viridis (sequential) or coolwarm (diverging).
inline ColormapId default_colormap(quantities::Colour c) {
  return c == quantities::Colour::diverging ? ColormapId::coolwarm : ColormapId::viridis;
}
// Throws vb::Error listing the known names.
ColormapId colormap_by_name(const std::string& name);
std::vector<std::string> colormap_names();

// Colour limits, fixed for a whole figure or movie.
struct Limits {
  double lo = 0, hi = 1;
};
// Symmetric ±L around zero: L is the `quantile` of |value| (so a few noisy pixels do not wash out the map),
// rounded up to 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k. NaN and infinities are ignored.
Limits symmetric_limits(const std::vector<double>& values, double quantile = 0.995);
// [0, q] when nothing is negative, else [1 − q, q] quantiles; the upper end rounded up the same way.
Limits sequential_limits(const std::vector<double>& values, double quantile = 0.995);
// A map's colour limits over the values it shows, one rule for figures, movies and the viewer: symmetric
// about zero for a diverging map, the sequential quantiles otherwise; `limit` (a --limit or limit key)
// replaces ±L of a diverging map or the upper end of a sequential one. May be empty (hi ≤ lo): the caller
// says what that means for it.
Limits map_limits(ColormapId map, const std::vector<double>& shown, std::optional<double> limit = {});
// The smallest "nice" number ≥ x > 0.
double nice_ceil(double x);

namespace detail {
extern const float kViridis[256][3];
}

}  // namespace vb::render

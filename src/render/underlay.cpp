#include "render/underlay.hpp"

#include <algorithm>
#include <cmath>

#include "render/colormap.hpp"
#include "render/figure.hpp"
#include "render/map_panel.hpp"

namespace vb::render {

std::vector<int> map_bins(const FieldSet& fs, const std::string& q) {
  std::vector<int> b;
  for (const auto& n : fs.names()) {
    const fields::MapName m = fields::parse_map(n);
    if (m.known && m.intruders == 2 && m.bin >= 0 && fields::map_quantity(m) == q) b.push_back(m.bin);
  }
  return b;
}

double scale_bar_length(double px_per_m, int frame_width) {
  double bar = 1e-3;
  for (double m : {1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2, 1e-1})
    if (m * px_per_m <= frame_width / 8.0) bar = m;
  return bar;
}

void style_underlay(Underlay& u, const fields::MapName& m) {
  u.style.colormap = default_colormap(fields::colour(m));
  if (!m.delta) u.style.fade_below = 0.05f;
  u.follow_intruder = m.intruders > 0;
  u.style.nan_colour = kOccupiedColour;
}

std::optional<Limits> underlay_limits(const FieldSet& fs, const std::string& name, const MovieStyle& st,
                                      ColormapId colormap, std::optional<double> limit) {
  const fields::MapName m = fields::parse_map(name);
  std::vector<const Field*> maps;
  if (m.intruders == 2 && m.bin < 0) {
    const std::string q = fields::map_quantity(m);
    double most = 0;
    for (int b : map_bins(fs, q)) most = std::max(most, fs.find(fields::map_name(q, 2, b))->samples);
    for (int b : map_bins(fs, q))
      if (const Field* f = fs.find(fields::map_name(q, 2, b)); f->samples >= 0.25 * most) maps.push_back(f);
  } else if (const Field* f = fs.find(name)) {
    maps.push_back(f);
  }
  if (maps.empty()) return std::nullopt;
  const bool framed = std::isfinite(st.z_hi);
  std::vector<double> shown;
  for (const Field* f : maps) {
    const Grid g = map_grid(*f, 0);
    double x0 = g.x0, x1 = g.x1, z0 = g.z0, z1 = g.z1;
    if (framed) {
      const double half = 0.5 * (st.z_hi - st.z_lo) * st.width / st.height;
      const double c = 0.5 * right_intruder_x(fs, *f);
      x0 = m.intruders > 0 ? c - half : x0;
      x1 = m.intruders > 0 ? c + half : x1;
      z0 = st.z_lo;
      z1 = st.z_hi;
    }
    std::vector<int> slices(f->axes[0].size());
    for (std::size_t k = 0; k < slices.size(); ++k) slices[k] = static_cast<int>(k);
    const std::vector<double> v = shown_values(fs, *f, slices, x0, x1, z0, z1);
    shown.insert(shown.end(), v.begin(), v.end());
  }
  Limits lim = map_limits(colormap, shown, limit);
  if (!(lim.hi > lim.lo)) lim = {lim.lo, lim.lo + 1};
  return lim;
}

void mark_saturation(Underlay& u, int slice) {
  u.saturated_lo = u.saturated_hi = false;
  const Field& map = *u.field;
  const std::size_t plane = map.axes[1].size() * map.axes[2].size();
  const std::vector<char> mask =
      u.mask_from ? occupied_pixels(*u.mask_from, map, slice) : std::vector<char>(plane, 0);
  for (std::size_t q = 0; q < plane; ++q) {
    if (mask[q]) continue;
    const double v = map.value[slice * plane + q];
    u.saturated_lo |= v < u.style.limits.lo;
    u.saturated_hi |= v > u.style.limits.hi;
  }
}

}  // namespace vb::render

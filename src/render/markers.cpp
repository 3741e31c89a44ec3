#include "render/markers.hpp"

#include <cmath>
#include <vector>

#include "core/format.hpp"

namespace vb::render {

void shock_arrow(Overlay& o, const View& v, double z, Side side, float length_px, Rgba c, double error) {
  if (!std::isfinite(z) || z < std::min(v.z0, v.z1) || z > std::max(v.z0, v.z1)) return;
  const float y = v.to_px_y(z);
  const float dir = side == Side::left ? 1.f : -1.f;  // +1: pointing right, from the left edge
  const float base = side == Side::left ? v.px.x + 1 : v.px.right() - 1;
  const float tip = base + dir * length_px, head = 0.55f * length_px, half = 0.34f * length_px;
  const float shaft = std::max(1.5f, 0.16f * length_px);
  const Rgba halo = Rgba::hex(0xffffff, 0.9f);
  o.line({base, y}, {tip - dir * head, y}, halo, shaft + 2);
  o.triangle_filled({tip + dir * 1.5f, y}, {tip - dir * (head + 1), y - half - 1.5f},
                    {tip - dir * (head + 1), y + half + 1.5f}, halo);
  o.line({base, y}, {tip - dir * head + dir, y}, c, shaft);
  o.triangle_filled({tip, y}, {tip - dir * head, y - half}, {tip - dir * head, y + half}, c);
  if (error > 0 && std::isfinite(error)) {
    // The error bar: ±σ along the edge, at least the shaft's width so that it shows.
    const float e = std::max(0.5f * shaft, std::fabs(v.to_px_y(z + error) - y));
    const float xb = base + dir * 0.5f * shaft, cap = 0.6f * half;
    o.line({xb, y - e}, {xb, y + e}, halo, 3.5f);
    o.line({xb, y - e}, {xb, y + e}, c, 1.5f);
    o.line({xb - cap, y - e}, {xb + cap, y - e}, c, 1.5f);
    o.line({xb - cap, y + e}, {xb + cap, y + e}, c, 1.5f);
  }
}

void intruder_outline(Overlay& o, const View& v, double x, double z, double r, Rgba c, float width,
                      bool dashed) {
  const Vec2f centre = v.to_px(x, z);
  const float rp = static_cast<float>(r) * v.px_per_m_x();
  if (!dashed) return o.circle(centre, rp, c, width);
  const int n = std::max(24, static_cast<int>(rp));
  std::vector<Vec2f> pts;
  for (int i = 0; i <= n; ++i) {
    const float a = 2 * static_cast<float>(M_PI) * i / n;
    pts.push_back({centre.x + rp * std::cos(a), centre.y + rp * std::sin(a)});
  }
  o.dashed_polyline(pts, c, width, std::max(2.f, 0.35f * rp), std::max(1.5f, 0.25f * rp));
}

void colorbar(Canvas& cv, const ColorbarSpec& s) {
  cv.draw_ramp(s.px, s.map, false);
  Overlay& o = cv.overlay();
  const Rgba ink = Rgba::hex(0x1a1a1a);
  o.rect(s.px.inset(-1), ink, 1);
  int decimals = 0;
  const auto ticks = nice_ticks(s.limits.lo, s.limits.hi, 5, &decimals);
  for (double t : ticks) {
    const float x =
        std::round(s.px.x + static_cast<float>((t - s.limits.lo) / (s.limits.hi - s.limits.lo)) * s.px.w) +
        0.5f;
    o.line({x, s.px.bottom()}, {x, s.px.bottom() + 0.35f * s.font}, ink, 1);
    o.text({x, s.px.bottom() + 0.45f * s.font}, s.font, format_decimals(t, decimals), ink, Align::centre);
  }
  // Saturated ends: a triangle in the end colour pointing outwards, outlined like the ramp.
  const Colormap& cm = colormap(s.map);
  const float tw = 0.9f * s.px.h, cy = s.px.centre().y;
  for (int side = 0; side < 2; ++side) {
    if (!(side ? s.saturated_hi : s.saturated_lo)) continue;
    const float base = side ? s.px.right() + 2 : s.px.x - 2, dir = side ? 1.f : -1.f;
    const Vec2f a{base + dir * tw, cy}, b{base, s.px.y - 1}, c{base, s.px.bottom() + 1};
    o.triangle_filled(a, b, c, cm.at(side ? 1.0 : 0.0));
    const std::vector<Vec2f> edge = {a, b, c};
    o.polyline(edge, ink, 1, true);
  }
  if (!s.label.empty())
    o.text({s.px.centre().x, s.px.bottom() + 1.75f * s.font}, 1.1f * s.font, s.label, ink, Align::centre);
}

void shock_line(Overlay& o, const View& v, double z, float arrow_px, Rgba c) {
  if (!std::isfinite(z) || z < std::min(v.z0, v.z1) || z > std::max(v.z0, v.z1)) return;
  const float y = std::round(v.to_px_y(z)) + 0.5f;
  const std::vector<Vec2f> pts = {{v.px.x + arrow_px, y}, {v.px.right(), y}};
  o.dashed_polyline(pts, Rgba::hex(0xffffff, 0.85f), 3.5f, 9, 5);
  o.dashed_polyline(pts, c, 1.5f, 9, 5);
  shock_arrow(o, v, z, Side::left, arrow_px, c);
}

}  // namespace vb::render

#include "render/markers.hpp"

#include <cmath>
#include <vector>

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
    o.text({x, s.px.bottom() + 0.45f * s.font}, s.font, format_number(t, decimals), ink, Align::centre);
  }
  if (!s.label.empty())
    o.text({s.px.centre().x, s.px.bottom() + 1.75f * s.font}, 1.1f * s.font, s.label, ink, Align::centre);
}

}  // namespace vb::render

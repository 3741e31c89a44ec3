#pragma once
// Shared drawing types. Pixel coordinates have their origin at the top-left corner of the image, y down (as
// the images are stored and as ImGui draws); world coordinates are metres with z up.
#include <cstdint>

namespace vb::render {

struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;  // 0–1, straight (not premultiplied) alpha
  Rgba with_alpha(float alpha) const { return {r, g, b, alpha}; }
  static constexpr Rgba hex(std::uint32_t rgb, float alpha = 1) {
    return {((rgb >> 16) & 255) / 255.0f, ((rgb >> 8) & 255) / 255.0f, (rgb & 255) / 255.0f, alpha};
  }
};

struct Vec2f {
  float x = 0, y = 0;
};

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;  // px
  float right() const { return x + w; }
  float bottom() const { return y + h; }
  Vec2f centre() const { return {x + 0.5f * w, y + 0.5f * h}; }
  Rect inset(float d) const { return {x + d, y + d, w - 2 * d, h - 2 * d}; }
};

// A window of the world [x0, x1] × [z0, z1] (m) shown in a pixel rectangle.
struct View {
  Rect px;
  double x0 = 0, x1 = 1, z0 = 0, z1 = 1;
  float to_px_x(double x) const { return px.x + static_cast<float>((x - x0) / (x1 - x0)) * px.w; }
  float to_px_y(double z) const { return px.y + static_cast<float>((z1 - z) / (z1 - z0)) * px.h; }
  Vec2f to_px(double x, double z) const { return {to_px_x(x), to_px_y(z)}; }
  float px_per_m_x() const { return px.w / static_cast<float>(x1 - x0); }
  float px_per_m_z() const { return px.h / static_cast<float>(z1 - z0); }
};

}  // namespace vb::render

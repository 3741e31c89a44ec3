#pragma once
// How the GL layers map a View into clip space and clip to it (internal to the render module).
#include <array>
#include <cmath>

#include "render/geometry.hpp"
#include "render/gl.hpp"

namespace vb::render::detail {

// ndc = world * (sx, sz) + (ox, oz) for a framebuffer fb_w × fb_h px.
inline std::array<float, 4> world_to_ndc(const View& v, int fb_w, int fb_h) {
  const double sx = v.px.w / (v.x1 - v.x0) * 2.0 / fb_w;
  const double sz = v.px.h / (v.z1 - v.z0) * 2.0 / fb_h;
  const double left = v.px.x * 2.0 / fb_w - 1.0;  // ndc of the view's left edge
  const double top = 1.0 - v.px.y * 2.0 / fb_h;   // ndc of the view's top edge
  return {static_cast<float>(sx), static_cast<float>(sz), static_cast<float>(left - v.x0 * sx),
          static_cast<float>(top - v.z1 * sz)};
}

// Scissor to the view's pixels (GL counts rows from the bottom).
inline void scissor_to(const View& v, int fb_h) {
  const int x0 = static_cast<int>(std::floor(v.px.x)), x1 = static_cast<int>(std::ceil(v.px.right()));
  const int y0 = static_cast<int>(std::floor(v.px.y)), y1 = static_cast<int>(std::ceil(v.px.bottom()));
  glEnable(GL_SCISSOR_TEST);
  glScissor(x0, fb_h - y1, x1 - x0, y1 - y0);
}

}  // namespace vb::render::detail

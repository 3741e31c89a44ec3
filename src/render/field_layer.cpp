#include "render/field_layer.hpp"

#include <cmath>

#include "core/error.hpp"
#include "render/gl.hpp"
#include "render/gl_view.hpp"
#include "render/shader.hpp"

namespace vb::render {

FieldLayer::FieldLayer() : program_(std::make_unique<Program>("field.vert", "field.frag")) {
  glGenVertexArrays(1, &vao_);
  glGenTextures(1, &grid_tex_);
}

FieldLayer::~FieldLayer() {
  glDeleteTextures(1, &grid_tex_);
  for (auto& [id, tex] : cmap_tex_) glDeleteTextures(1, &tex);
  glDeleteVertexArrays(1, &vao_);
}

unsigned FieldLayer::colormap_texture(ColormapId id) {
  auto it = cmap_tex_.find(id);
  if (it != cmap_tex_.end()) return it->second;
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  const auto bytes = colormap(id).rgba8();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  cmap_tex_[id] = tex;
  return tex;
}

void FieldLayer::draw(const View& view, const Grid& grid, const FieldStyle& style, int fb_w, int fb_h) {
  if (grid.nx <= 0 || grid.nz <= 0 || grid.values.size() != std::size_t(grid.nx) * grid.nz)
    throw Error("field layer: grid of " + std::to_string(grid.nx) + "×" + std::to_string(grid.nz) + " with " +
                std::to_string(grid.values.size()) + " values");
  if (!(style.limits.hi > style.limits.lo))
    throw Error("field layer: colour limits must satisfy lo < hi (got " + std::to_string(style.limits.lo) +
                ", " + std::to_string(style.limits.hi) + ")");
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, grid_tex_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, grid.nx, grid.nz, 0, GL_RED, GL_FLOAT, grid.values.data());
  const GLint filter = style.smooth ? GL_LINEAR : GL_NEAREST;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, style.periodic_x ? GL_REPEAT : GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, colormap_texture(style.colormap));

  program_->use();
  glUniform1i(program_->uniform("u_grid"), 0);
  glUniform1i(program_->uniform("u_colormap"), 1);
  const auto m = detail::world_to_ndc(view, fb_w, fb_h);
  glUniform4f(program_->uniform("u_world_to_ndc"), m[0], m[1], m[2], m[3]);
  // The area to cover: the grid's extent, or the whole view width when the grid repeats along x.
  const double rx0 = style.periodic_x ? view.x0 : grid.x0, rx1 = style.periodic_x ? view.x1 : grid.x1;
  glUniform4f(program_->uniform("u_rect"), static_cast<float>(rx0), static_cast<float>(grid.z0),
              static_cast<float>(rx1), static_cast<float>(grid.z1));
  glUniform4f(program_->uniform("u_grid_edges"), static_cast<float>(grid.x0), static_cast<float>(grid.z0),
              static_cast<float>(grid.x1), static_cast<float>(grid.z1));
  glUniform2f(program_->uniform("u_limits"), static_cast<float>(style.limits.lo),
              static_cast<float>(style.limits.hi));
  glUniform4f(program_->uniform("u_nan_colour"), style.nan_colour.r, style.nan_colour.g, style.nan_colour.b,
              style.nan_colour.a);
  glUniform1f(program_->uniform("u_alpha"), style.alpha);
  glUniform1f(program_->uniform("u_fade_below"), style.fade_below);
  const Rgba over = style.over.value_or(Rgba{0, 0, 0, 0});
  glUniform4f(program_->uniform("u_over"), over.r, over.g, over.b, style.over ? 1.0f : 0.0f);
  // An opaque map needs no blending, which is a good part of a full-screen draw's cost on llvmpipe.
  const bool opaque = style.over || (style.alpha >= 1 && style.fade_below <= 0 && style.nan_colour.a >= 1);
  if (opaque) {
    glDisable(GL_BLEND);
  } else {
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  detail::scissor_to(view, fb_h);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
  glActiveTexture(GL_TEXTURE0);
}

void FieldLayer::draw_ramp(const Rect& rect, ColormapId map, bool vertical, int fb_w, int fb_h) {
  // 256 samples of t ∈ [0, 1] at pixel centres, drawn over [0, 1] with linear filtering.
  Grid g;
  g.nx = vertical ? 1 : 256;
  g.nz = vertical ? 256 : 1;
  g.values.resize(256);
  for (int i = 0; i < 256; ++i) g.values[i] = static_cast<float>(i / 255.0);
  const double half = 0.5 / 255;
  if (vertical) {
    g.x0 = 0, g.x1 = 1, g.z0 = -half, g.z1 = 1 + half;
  } else {
    g.x0 = -half, g.x1 = 1 + half, g.z0 = 0, g.z1 = 1;
  }
  View v{rect, 0, 1, 0, 1};
  FieldStyle s;
  s.colormap = map;
  s.limits = {0, 1};
  s.smooth = true;
  draw(v, g, s, fb_w, fb_h);
}

}  // namespace vb::render

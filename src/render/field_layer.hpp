#pragma once
// The field layer: a scalar grid uploaded as a float texture and coloured through a colormap in the fragment
// shader (shaders/field.*). Pixelated (nearest, like the paper's maps) or smoothed (bilinear between pixel
// centres); NaN shows a "no data" colour; periodic in x for movie underlays that follow an intruder.
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "render/colormap.hpp"
#include "render/geometry.hpp"

namespace vb::render {

class Program;

// nx × nz values, row-major with z outermost and ascending (row 0 is the lowest row).
struct Grid {
  int nx = 0, nz = 0;
  std::vector<float> values;
  double x0 = 0, x1 = 1, z0 = 0, z1 = 1;  // outer pixel edges (m)
};

struct FieldStyle {
  ColormapId colormap = ColormapId::viridis;
  Limits limits;
  bool smooth = false;
  bool periodic_x = false;  // repeat the grid along x to fill the view
  float alpha = 1;
  // Values in the lowest `fade_below` of the range fade to transparent (0: off): an underlay of n̄ then leaves
  // the empty space above the bed clear instead of painting it with the colormap's low end.
  float fade_below = 0;
  // When set (alpha 1), the field is composited over this colour in the shader and drawn without blending:
  // exact for the first layer over a cleared background, and much cheaper for a full-screen underlay.
  std::optional<Rgba> over;
  Rgba nan_colour = Rgba::hex(0xd0d0d0);
};

class FieldLayer {
 public:
  FieldLayer();
  ~FieldLayer();
  void draw(const View& view, const Grid& grid, const FieldStyle& style, int fb_w, int fb_h);
  // Fills `rect` with the colormap from limits.lo (left, or bottom when vertical) to limits.hi: a colorbar
  // that goes through the same shader as the maps it explains.
  void draw_ramp(const Rect& rect, ColormapId map, bool vertical, int fb_w, int fb_h);

 private:
  unsigned colormap_texture(ColormapId id);
  std::unique_ptr<Program> program_;
  unsigned vao_ = 0, grid_tex_ = 0;
  std::map<ColormapId, unsigned> cmap_tex_;
};

}  // namespace vb::render

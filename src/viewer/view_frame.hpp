#pragma once
// One view as pixels: a phase slice of a map under the camera, the intruder(s) (at their mean height, or the
// live bed's particles), the shock-front arrow, a title line and a colorbar. The interactive viewer draws it
// right of its ImGui panel's column (the panel docked beside the map); `vibrobed render DIR --view` draws it
// alone over the whole image, and with the same inset the two agree pixel for pixel outside the column.
#include <string>
#include <vector>

#include "render/canvas.hpp"
#include "render/field_set.hpp"
#include "render/particle_view.hpp"
#include "viewer/view_state.hpp"

namespace vb::viewer {

// Where the map went, so that pointer drags and the wheel can move the camera.
struct ViewGeometry {
  render::View map;                            // the map's pixel rectangle and the world window it shows
  render::Limits limits;                       // the colour scale used
  std::string field;                           // the field drawn ("" when there was none to draw)
  int slices = 0;                              // of that field
  std::vector<double> x_ticks_mm, z_ticks_mm;  // the axes' ticks (mm in the field's axes)
};

// Draws the view into a frame the caller has begun on `c` (c.begin(v.width, v.height, …)) right of its first
// `inset` px (the interactive viewer's panel column: panel_column); the caller adds its own overlay and
// finishes. `live` (may be null): particles in the lab frame, drawn in the field's frame. Throws vb::Error
// when the field named by `v` is not in `fs`.
ViewGeometry draw_view(render::Canvas& c, const render::FieldSet& fs, const ViewState& v,
                       const render::ParticleView* live, const std::string& status, float inset = 0);

// begin, draw_view, finish: the image `vibrobed render --view` writes (inset 0: the view alone).
io::Image render_view(render::Canvas& c, const render::FieldSet& fs, const ViewState& v,
                      const render::ParticleView* live = nullptr, const std::string& status = "",
                      float inset = 0);

// The camera window the view shows for `v` over field `f` in a map rectangle of w × h px: the fit when
// camera_width ≤ 0.
render::View camera_window(const Field& f, const ViewState& v, const render::Rect& map_px);

// The automatic colour scale of field `f` under the camera window `view`: the figures' and movies' rule, the
// 99.5 % quantile (symmetric_limits for a diverging colormap, else sequential_limits) of every pixel inside
// the window of every phase slice, the pixels the intruders occupy left out (render::shown_values). The
// same for every slice, so that stepping or playing the slices keeps the colour bar fixed.
render::Limits automatic_limits(const render::FieldSet& fs, const Field& f, const render::View& view,
                                bool diverging);

// What the map shows under a frame pixel (px, py) of view `v`: the field's pixel there (nearest, as drawn
// without smoothing) with its value and standard error, and the pointer's x and z in the field's own axes
// (m, from the axes' origins). over_map is false outside the map's rectangle or the field's grid (field and
// slice are still set when the field exists); value and error are NaN where the field has no data or no
// errors; occupied says the pixel is under the intruders' mask (render::occupied_pixels), drawn grey.
struct Probe {
  bool over_map = false;
  std::string field, label, units;  // the field's name, its label ("" → the name) and units
  int slice = 0, slices = 0;
  double x = 0, z = 0;             // the pointer (m)
  std::string x_origin, z_origin;  // what x and z are measured from (the axes' origins; "" unknown)
  int ix = -1, iz = -1;            // the field's pixel
  double value = 0, error = 0;
  bool occupied = false;  // the pixel is one the intruders occupy (drawn grey, left out of the colour scale)
};
Probe probe_view(const render::FieldSet& fs, const ViewState& v, double px, double py, float inset = 0);

// The pixel rectangle of the map inside a view of width × height px whose first `inset` px (a column at the
// left) are the panel's.
render::Rect map_rect(int width, int height, float inset = 0);

// The width of the interactive viewer's panel column in a frame `width` px wide (px): the panel is docked
// there, beside the map, never over it.
float panel_column(int width);

}  // namespace vb::viewer

#pragma once
// One movie frame of the bed: disks (by species or by a per-particle quantity) over an optional map underlay
// (the frame's own phase slice of a phase-resolved map, following the intruder for intruder-relative maps,
// with the shock front of that slice), the floor, and a header with the time, a phase dial or bar, a scale
// bar and colour bars.
#include <limits>
#include <string>

#include "core/field.hpp"
#include "io/png.hpp"
#include "render/canvas.hpp"
#include "render/field_set.hpp"
#include "render/geometry.hpp"
#include "render/particle_view.hpp"

namespace vb::render {

// What a frame shows: the particles (over the underlay, when there is one), the underlay map alone, or the
// map on the left and the particles on the right, each in half the frame's width.
enum class MovieLayout { particles, map, side_by_side };

struct MovieStyle {
  int width = 1280, height = 720;  // px, even (H.264 in yuv420p needs even sizes)
  double z_lo = -4e-3;             // m at the bottom of the view
  // m at the top: the bed framed, its width shown following from the aspect around the frame's camera_x; NaN:
  // the whole box width shown, the top following from the aspect.
  double z_hi = std::numeric_limits<double>::quiet_NaN();
  // < 1: hosts drawn translucent with an outline, so that an underlay reads through them.
  float host_alpha = 1;
  bool colour_by_scalar = false;  // colour disks by ParticleView::scalar instead of species
  std::string scalar_label = "speed [m/s]";
  Limits scalar_limits{0, 0.5};  // fixed for the whole movie
  ColormapId scalar_map = ColormapId::viridis;
  bool dial = true;           // phase dial; false: a phase bar
  double scale_bar_m = 0.01;  // m
  std::string title;          // e.g. the scene name
  MovieLayout layout = MovieLayout::particles;
};

// A map [slice, z, x] drawn under the disks at the frame's phase slice, with limits fixed for the movie.
struct Underlay {
  const Field* field = nullptr;
  FieldStyle style;
  bool follow_intruder =
      false;  // the map's x is relative to an intruder: at x_origin (m), else the first one
  double x_origin = std::numeric_limits<double>::quiet_NaN();
  int slice = -1;                                             // slice shown; −1: the frame's own
  std::string label;                                          // colorbar label with units
  double shock_z = std::numeric_limits<double>::quiet_NaN();  // m, the shock front of the slice (NaN: none)
  bool saturated_lo = false, saturated_hi = false;            // shown values beyond the limits
  // The fields the map comes from: when set, the pixels the intruders occupy (occupied_pixels) are drawn as
  // no data, as in the figures.
  const FieldSet* mask_from = nullptr;
  std::string note;  // e.g. the statistics behind the map, shown under the header
};

// Where a frame's parts go (pure: no drawing): the font and header height (px), the panels' width, the scale
// (px per m), the bed's panel and the map's (the same one unless side by side), the scale bar's length.
struct MovieFrameLayout {
  float font = 0, header = 0, panel_w = 0, ppm = 0, scale_bar_px = 0;
  bool framed = false;  // the bed's height framed (MovieStyle::z_hi), not the whole box width
  View bed, map;
};
// camera_x as for render_movie_frame; box_width: the periodic box's width (m).
MovieFrameLayout movie_frame_layout(const MovieStyle& s, double box_width, double camera_x);

// Throws vb::Error for odd or tiny sizes.
void check_movie_size(int width, int height);

// camera_x: the centre (m) of the framed view (MovieStyle::z_hi set); NaN: the box's centre.
io::Image render_movie_frame(Canvas& c, const ParticleView& p, const MovieStyle& s,
                             const Underlay* u = nullptr,
                             double camera_x = std::numeric_limits<double>::quiet_NaN());

}  // namespace vb::render

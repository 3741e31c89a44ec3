#pragma once
// One movie frame of the bed: disks (by species or by a per-particle quantity) over an optional field
// underlay, the floor, and a header with the time, a phase dial or bar, a scale bar and a colorbar.
#include <string>

#include "core/field.hpp"
#include "io/png.hpp"
#include "render/canvas.hpp"
#include "render/particle_view.hpp"

namespace vb::render {

struct MovieStyle {
  int width = 1280, height = 720;  // px, even (H.264 in yuv420p needs even sizes)
  double z_lo = -4e-3;             // m at the bottom of the view; the top follows from the aspect
  bool colour_by_scalar = false;   // colour disks by ParticleView::scalar instead of species
  std::string scalar_label = "speed [m/s]";
  Limits scalar_limits{0, 0.5};  // fixed for the whole movie
  ColormapId scalar_map = ColormapId::viridis;
  bool dial = true;           // phase dial; false: a phase bar
  double scale_bar_m = 0.01;  // m
  std::string title;          // e.g. the scene name
};

// A map [slice, z, x] drawn under the disks at the frame's phase slice, with limits fixed for the movie.
struct Underlay {
  const Field* field = nullptr;
  FieldStyle style;
  bool follow_intruder = false;  // the map's x is relative to the first intruder (species 1)
  std::string label;             // colorbar label with units
};

// Throws vb::Error for odd or tiny sizes.
void check_movie_size(int width, int height);

io::Image render_movie_frame(Canvas& c, const ParticleView& p, const MovieStyle& s,
                             const Underlay* u = nullptr);

}  // namespace vb::render

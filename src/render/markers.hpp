#pragma once
// Markers on maps: shock-front arrows at the side of a panel and intruder outlines, drawn with the overlay in
// the panel's world coordinates; and a horizontal colorbar whose ramp goes through the field shader.
#include <string>

#include "render/canvas.hpp"

namespace vb::render {

enum class Side { left, right };

// An arrow just inside the panel's `side` edge pointing into the panel at height z (m), outlined in white so
// it shows on any colour, with a bar of ± `error` (m) along the edge when it is positive. Nothing when z is
// not finite or outside the view.
void shock_arrow(Overlay& o, const View& v, double z, Side side, float length_px, Rgba c, double error = 0);

// The outline of a disk of radius r (m) at (x, z), dashed when the position is uncertain (binned).
void intruder_outline(Overlay& o, const View& v, double x, double z, double r, Rgba c, float width,
                      bool dashed);

struct ColorbarSpec {
  Rect px;  // the ramp; ticks and label go below it
  ColormapId map = ColormapId::viridis;
  Limits limits;
  std::string label;  // with units, e.g. "Δn₁ [hosts per pixel]"
  float font = 15;
  // Values beyond the limits were clipped to the end colours: a triangle in that colour marks each such end.
  bool saturated_lo = false, saturated_hi = false;
};
void colorbar(Canvas& c, const ColorbarSpec& s);

// A horizontal marker across the view at height z (m): a dashed line with a white halo and an arrow at the
// left edge (the shock front of a movie frame). Nothing when z is not finite or outside the view.
void shock_line(Overlay& o, const View& v, double z, float arrow_px, Rgba c);

}  // namespace vb::render

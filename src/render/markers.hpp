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
};
void colorbar(Canvas& c, const ColorbarSpec& s);

}  // namespace vb::render

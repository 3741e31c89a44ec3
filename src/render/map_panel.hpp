#pragma once
// One panel of a phase-resolved map: the map's slice in a view, and the intruder(s) at their mean height in
// that slice (the right one of a separation bin translucent with a dashed outline, its position blurred by the
// binning). Figures (Figs 1–4) and the viewer draw their maps through it; each adds its own frame, ticks and
// shock-front arrow.
#include "core/field.hpp"
#include "render/canvas.hpp"
#include "render/field_set.hpp"

namespace vb::render {

struct PanelStyle {
  FieldStyle field;
  bool draw_field = true;
  bool draw_intruders = true;
  bool clip_outline = false;  // clip the dashed outline to the panel (a zoomed view)
};

// Draws into a frame begun on `c`. Intruders are drawn when the fields hold their heights (intruder_z, or
// intruder_z_b<K> of a two-intruder bin); returns false when the map needs them and they are missing.
bool draw_map_panel(Canvas& c, const View& v, const FieldSet& fs, const Field& map, int slice, const PanelStyle& s);

}  // namespace vb::render

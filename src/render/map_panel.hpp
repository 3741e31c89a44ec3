#pragma once
// One panel of a phase-resolved map: the map's slice in a view, and the intruder(s) at their mean heights in
// that slice (the right one of a separation bin translucent with a dashed outline, its position blurred by
// the binning). Figures (Figs 1–4) and the viewer draw their maps through it; each adds its own frame, ticks
// and shock-front arrow. Both mask the pixels the intruders occupy (occupied_pixels, drawn in the field
// style's nan_colour, kOccupiedColour), as movie underlays do: one mask everywhere (core/occupancy.hpp).
#include "core/field.hpp"
#include "render/canvas.hpp"
#include "render/field_set.hpp"

namespace vb::render {

// Pixels the intruders occupy, drawn as no data in figures, movie underlays and the viewer.
inline const Rgba kOccupiedColour = Rgba::hex(0x6e6e6e);

struct PanelStyle {
  FieldStyle field;
  bool draw_field = true;
  bool draw_intruders = true;
  bool clip_outline = false;   // clip the dashed outline to the panel (a zoomed view)
  bool mask_occupied = false;  // the pixels the intruders occupy drawn as no data (occupied_pixels)
};

struct PanelDrawn {
  bool intruders = true;  // false: the map needs intruder heights and the fields lack them
  bool masked = false;    // some pixel was masked as occupied
};

// Draws into a frame begun on `c`. Intruders are drawn when the fields hold their heights (intruder_z, or
// intruder_z_b<K> of a two-intruder bin; its right one at intruder_z2_b<K> where the run wrote it, else at
// the left one's height: right_intruder_heights).
PanelDrawn draw_map_panel(Canvas& c, const View& v, const FieldSet& fs, const Field& map, int slice,
                          const PanelStyle& s);

}  // namespace vb::render

#pragma once
// The viewer's small line-plot pane, below the panel in its column, drawn with the figures' plot helpers
// (render/plot.hpp). In the two-intruder frame of a run with pair forces: the force through the cycle at the
// view's separation bin (F_MD, and F_EOS dashed where the run has it, each with its ±σ band), the view's
// phase slice marked. Otherwise: the view's map along x through the intruder's mean height at the view's
// slice, ± its error (a halo's profile in a Δ map), the camera's centre marked once the camera has moved.
#include <string>

#include "render/field_set.hpp"
#include "render/overlay.hpp"
#include "viewer/view_state.hpp"

namespace vb::viewer {

// What the pane shows: the curves' field names, the bin, the slice marked ("" fields: nothing to plot, and
// `note` says why).
struct PlotPane {
  std::string fields;  // "force_md, force_eos", or the profiled map's name
  int bin = -1;        // the row of the force fields plotted (−1: a profile)
  int slice = -1;      // the slice marked
  int points = 0;      // per curve
  std::string note;    // why there is no curve
};

// The bin the pane plots for view `v`: its separation bin when the view is a two-intruder map, else the bin
// nearest one intruder diameter apart that the force fields hold.
int plot_bin(const Field& force, const ViewState& v);

// Draws the pane into `area` (px) of the frame begun on `o`.
PlotPane draw_plot_pane(render::Overlay& o, const render::FieldSet& fs, const ViewState& v,
                        const render::Rect& area, float font);

}  // namespace vb::viewer

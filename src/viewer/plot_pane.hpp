#pragma once
// The viewer's small line-plot pane, below the panel in its column: the pair force through the cycle at the
// view's separation bin (F_MD, and F_EOS dashed where the run has it, each with its ±σ band), the view's
// phase slice marked, drawn with the figures' plot helpers (render/plot.hpp).
#include <string>

#include "render/field_set.hpp"
#include "render/overlay.hpp"
#include "viewer/view_state.hpp"

namespace vb::viewer {

// What the pane shows: the curves' field names, the bin, the slice marked ("" fields: nothing to plot, and
// `note` says why).
struct PlotPane {
  std::string fields;  // "force_md, force_eos"
  int bin = -1;        // the row of the force fields plotted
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

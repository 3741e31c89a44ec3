#pragma once
// The view in a URL, so that a view can be shared: the page writes the query that /api/state gives
// (view_query) into its address as the view changes, and GET /?QUERY applies it (apply_view_query) before the
// page's first frame is inlined, so that a page opened from a shared address shows that view even when no
// script runs (a headless `chromium --screenshot`).
//   field=dn1           the field (quantity, frame, separation bin: dn2_b3)
//   slice=4             the phase slice k
//   x=, z=, w=          the camera's centre and the width it shows (mm); w=0 fits the field
//   cmap=coolwarm       auto, viridis, coolwarm, gray
//   lo=, hi=            fixed colour limits (both or neither; neither: automatic)
//   smooth=0|1          bilinear between pixel centres
//   panel=0|1           the control panel beside the map
//   plot=0|1            the line-plot pane in the panel's column
// Also the small pieces of the page: the base64 text of a PNG and the page with a frame inlined.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "viewer/view_state.hpp"

namespace vb::render {
class FieldSet;
}

namespace vb::viewer {

// What a URL can set: the view, and the two switches that are the viewer's, not view.toml's.
struct UrlView {
  ViewState view;
  bool panel = true, plot = false;
};

using QueryPairs = std::vector<std::pair<std::string, std::string>>;

// The query (without "?") that reproduces `u`, keys in the order of the list above.
std::string view_query(const UrlView& u);

// Applies the query's keys to `u`; keys it does not name keep their value, except that a query naming the
// field is a whole view: without x/z/w it fits the camera, without lo/hi the limits are automatic. Throws
// vb::Error naming the key, its value and what is allowed (unknown keys, bad numbers, a field `fs` does not
// have, lo ≥ hi).
void apply_view_query(UrlView& u, const QueryPairs& query, const render::FieldSet* fs);

std::string base64(const std::vector<unsigned char>& bytes);

// The page `html` with a frame inlined: its <img id="view"> gets the PNG as a data: URL and the frame's size
// and seq, and the status line says which frame it shows instead of "connecting…".
std::string page_with_frame(const std::string& html, const std::vector<unsigned char>& png, int width,
                            int height, std::uint64_t seq);

}  // namespace vb::viewer

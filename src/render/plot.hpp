#pragma once
// Line plots drawn with the overlay: axes with ticks and labels, solid and dashed curves, error bands, a
// legend, and insets (an inset is another set of axes with a filled background inside the first).
#include <span>
#include <string>
#include <vector>

#include "render/overlay.hpp"

namespace vb::render {

struct Curve {
  std::vector<double> x, y;
  std::vector<double> err;  // ± band around y; empty: none
  Rgba colour = Rgba::hex(0x000000);
  bool dashed = false;
  float width = 2;
  bool markers = false;  // a dot at every point
  std::string label;     // legend entry; empty: not in the legend
};

enum class Corner { top_left, top_right, bottom_left, bottom_right };

struct AxesSpec {
  Rect px;  // the data area; ticks and labels go outside it
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  std::string xlabel, ylabel, title;
  float font = 15;                     // px: tick labels; axis labels are a little larger
  std::vector<double> xticks, yticks;  // empty: chosen automatically
  int xdecimals = -1, ydecimals = -1;  // −1: as the ticks need
  bool zero_line = true;               // dotted y = 0 when inside the range
  bool background = false;             // fill the data area white (insets)
  bool legend = true;
  Corner legend_corner = Corner::top_right;
};

// Size of the legend box for these curves at this font.
Vec2f legend_size(const Overlay& o, std::span<const Curve> curves, float font);
void draw_axes(Overlay& o, const AxesSpec& spec, std::span<const Curve> curves);

// y range covering the curves and their bands, padded by `pad` of the span, zero included when asked.
std::pair<double, double> curves_y_range(std::span<const Curve> curves, double pad, bool include_zero);

// The corner of `area` whose box of `size` px (inset by `margin`) covers the fewest curve points; ties go to
// the earlier corner in `order`. Used to keep legends and insets off the data.
Corner emptiest_corner(const AxesSpec& spec, std::span<const Curve> curves, Vec2f size, float margin,
                       std::span<const Corner> order);
Rect corner_box(const Rect& area, Corner c, Vec2f size, float margin);
// Widens spec's y range (upwards for a top corner, downwards for a bottom one) until no curve point, band
// edges included, lies under the box of `size` px at corner c: a legend or inset never hides data. Returns
// whether the range changed.
bool make_room(AxesSpec& spec, std::span<const Curve> curves, Corner c, Vec2f size, float margin);
// The legend of a one-panel plot: put in the emptiest corner of `order` (margin half the font), the y range
// widened so that it hides no data.
void place_legend(const Overlay& o, AxesSpec& spec, std::span<const Curve> curves, float font,
                  std::span<const Corner> order);

}  // namespace vb::render

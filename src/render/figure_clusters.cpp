// The clustering figure (the paper's many-intruder runs, which it describes without a figure): the fraction
// of intruders in clusters of each size, with its block error, for this run and, when given, the other system
// (0.9 solid, 0.7 dashed, as the force inset).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "render/figure.hpp"
#include "render/plot.hpp"

namespace vb::render {
namespace {

Curve size_curve(const FieldSet& fs, bool dashed, const FieldSet* other) {
  const Field& f = fs.require("cluster_sizes", "the clustering figure");
  if (f.axes.size() != 1) throw Error("field 'cluster_sizes' in " + fs.source() + " is not a [size] series");
  Curve c;
  c.x = f.axes[0].coords;
  c.y = f.value;
  c.err = f.error;
  c.colour = Rgba::hex(0x202020);
  c.dashed = dashed;
  c.width = 1.8f;
  c.markers = true;
  c.label = fs.label().empty() ? run_label(fs, other) : fs.label();
  return c;
}

}  // namespace

io::Image render_cluster_figure(Canvas& cv, const FieldSet& run, const FieldSet* other,
                                const ClusterFigureOptions& opt, FigureLayout* layout) {
  check_cluster_figure(opt);
  const bool run_dashed = other && reduced_restitution(run) && !reduced_restitution(*other);
  std::vector<Curve> curves{size_curve(run, run_dashed, other)};
  if (other) curves.push_back(size_curve(*other, !run_dashed, &run));

  const float font = opt.print.font(std::clamp(opt.width / 60.0f, 11.0f, 18.0f), kPlotFontPt);
  const PlotFrame frame = plot_frame(cv.overlay(), opt.width, opt.height, font, {}, footer_lines(run, other));
  AxesSpec ax;
  ax.px = frame.axes;
  double xmax = 1;
  for (const Curve& c : curves)
    if (!c.x.empty()) xmax = std::max(xmax, c.x.back());
  ax.x0 = 0.5;
  ax.x1 = xmax + 0.5;
  for (int s = 1; s <= static_cast<int>(xmax); s += std::max(1, static_cast<int>(xmax) / 8))
    ax.xticks.push_back(s);
  ax.xdecimals = 0;
  auto [y0, y1] = curves_y_range(curves, 0.1, true);
  ax.y0 = std::min(0.0, y0);
  ax.y1 = y1;
  ax.font = font;
  ax.xlabel = "cluster size (intruders joined by centre distance < D + d: no host fits between)";
  ax.ylabel = "fraction of the intruders";
  char title[160];
  std::snprintf(title, sizeof title, "Intruders in clusters of each size, %.0f intruders",
                run.attr("intruders", NAN, run.find("cluster_sizes")));
  ax.title = title;

  cv.begin(opt.width, opt.height, Rgba::hex(0xffffff), opt.print.line());
  Overlay& o = cv.overlay();
  const Corner order[] = {Corner::top_right, Corner::top_left, Corner::bottom_right, Corner::bottom_left};
  place_legend(o, ax, curves, font, order);
  draw_axes(o, ax, curves);
  draw_plot_notes(o, frame, opt.width, opt.height, layout);
  return cv.finish();
}

void check_cluster_figure(const ClusterFigureOptions& opt) {
  if (opt.width < 300 || opt.width > 8000 || opt.height < 200 || opt.height > 8000)
    throw Error("the clustering figure is " + std::to_string(opt.width) + "×" + std::to_string(opt.height) +
                " px: choose 300–8000 × 200–8000");
}

}  // namespace vb::render

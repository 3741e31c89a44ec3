// The held-pair force curve (issue 24): the cycle-averaged MD force against separation from held pairs, one
// run per separation (points with their block errors), beside the free pair's binned curve (force_md_mean at
// the bins' centres) for each restitution. The held points sit at the held separations; the free pair's at
// its bins' centres, bin 0 (touching intruders) left out as in the inset's range.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "render/figure.hpp"
#include "render/plot.hpp"

namespace vb::render {
namespace {

const Rgba kSeries[2] = {Rgba::hex(0xb2182b), Rgba::hex(0x2166ac)};

double diameter(const FieldSet& fs) {
  return fs.attr("intruder_diameter_m", 6e-3);
}

// The held runs' points, sorted by separation: x = held_separation_m / D, y = force_md_mean's one value.
Curve held_curve(const SweepSeries& s, Rgba colour) {
  struct Point {
    double x, y, e;
  };
  std::vector<Point> pts;
  for (const FieldSet& h : s.held) {
    const Field& m = h.require("force_md_mean", "the held-pair curve");
    if (!h.has_attr("held_separation_m") || m.value.size() != 1)
      throw Error(h.source() +
                  " is not a held pair (no held_separation_m on force_md_mean): run it with "
                  "intruders.held_separation");
    pts.push_back(
        {h.attr("held_separation_m", NAN, &m) / diameter(h), m.value[0], m.error.empty() ? NAN : m.error[0]});
  }
  std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  Curve c;
  for (const Point& p : pts) {
    c.x.push_back(p.x);
    c.y.push_back(p.y);
    c.err.push_back(p.e);
  }
  c.colour = colour;
  c.markers = true;
  c.width = 2;
  c.label = "held, " + (s.label.empty() ? run_label(s.held.front()) : s.label);
  return c;
}

Curve free_curve(const SweepSeries& s, Rgba colour, double x_max) {
  const FieldSet& f = *s.free;
  const Field& m = f.require("force_md_mean", "the free pair's curve");
  Curve c;
  const double d = diameter(f);
  const double w = f.attr("bin_width_m", d, &m);
  for (std::size_t i = 0; i < m.value.size(); ++i) {
    const double x = (m.axes[0].coords[i] + 0.5) * w / d;
    if (x < 1 || x > x_max + 0.5 || !std::isfinite(m.value[i])) continue;
    c.x.push_back(x);
    c.y.push_back(m.value[i]);
    c.err.push_back(m.error.empty() ? NAN : m.error[i]);
  }
  c.colour = colour;
  c.dashed = true;
  c.width = 1.6f;
  c.markers = true;
  c.label = "free pair (binned), " + (s.label.empty() ? run_label(f) : s.label);
  return c;
}

}  // namespace

void check_sweep_figure(const SweepFigureOptions& opt) {
  if (opt.width < 300 || opt.width > 8000 || opt.height < 200 || opt.height > 8000)
    throw Error("the held-pair figure is 300–8000 × 200–8000 px; got " + std::to_string(opt.width) + " × " +
                std::to_string(opt.height));
}

io::Image render_sweep_figure(Canvas& cv, std::span<const SweepSeries> series, const SweepFigureOptions& opt,
                              FigureLayout* layout) {
  check_sweep_figure(opt);
  if (series.empty() || series.size() > 2) throw Error("the held-pair figure draws one or two series");
  std::vector<Curve> curves;
  double x_max = 0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (series[i].held.empty()) throw Error("a held-pair series needs at least one held run");
    curves.push_back(held_curve(series[i], kSeries[i]));
    x_max = std::max(x_max, curves.back().x.back());
  }
  for (std::size_t i = 0; i < series.size(); ++i)
    if (series[i].free) curves.push_back(free_curve(series[i], kSeries[i], x_max));
  const float font = std::clamp(opt.width / 60.0f, 11.0f, 18.0f);
  std::vector<std::string> footer;
  for (const SweepSeries& s : series) {
    const FieldSet& h = s.held.front();
    footer.push_back("Statistics, held, " + run_label(h) + ": " + std::to_string(s.held.size()) +
                     " separations; at " + format_number(h.attr("held_separation_m", NAN) / diameter(h), 3) +
                     " D: " + statistics_text(h.statistics()));
    if (s.free)
      footer.push_back("Statistics, free pair, " + run_label(*s.free) + ": " +
                       statistics_text(s.free->statistics()));
  }
  // Below D + d no host fits between the held intruders at one height; one caught there when they meet cannot
  // leave, as it would from a free pair: shaded, another configuration than the free pair's.
  const FieldSet& first = series[0].held.front();
  const double touch = 1 + first.attr("host_diameter_m", NAN) / diameter(first);
  const PlotFrame frame = plot_frame(
      cv.overlay(), opt.width, opt.height, font,
      {"error bars: ± 1 standard error from blocks; shaded: s < D + d, where no host fits between the held "
       "intruders at one height"},
      footer);
  AxesSpec ax;
  ax.px = frame.axes;
  ax.x0 = 1;
  ax.x1 = std::ceil(x_max + 0.5);
  std::tie(ax.y0, ax.y1) = curves_y_range(curves, 0.1, true);
  ax.font = font;
  ax.xlabel = "horizontal separation / D";
  ax.ylabel = "cycle-averaged force / m_I g";
  ax.title = "Force towards the other intruder (attraction > 0): held pairs and the free pair";
  cv.begin(opt.width, opt.height, Rgba::hex(0xffffff));
  Overlay& o = cv.overlay();
  const Corner order[] = {Corner::top_right, Corner::bottom_right, Corner::top_left, Corner::bottom_left};
  place_legend(o, ax, curves, font, order);
  if (std::isfinite(touch) && touch > ax.x0) {
    const float x1 =
        ax.px.x + static_cast<float>((std::min(touch, ax.x1) - ax.x0) / (ax.x1 - ax.x0)) * ax.px.w;
    o.rect_filled({ax.px.x, ax.px.y, x1 - ax.px.x, ax.px.h}, Rgba::hex(0xececec));
  }
  draw_axes(o, ax, curves);
  draw_plot_notes(o, frame, opt.width, opt.height, layout);
  return cv.finish();
}

}  // namespace vb::render

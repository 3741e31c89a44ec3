// The companion panels (issue 28 §3), laid out as the force figure (one plot on the overlay): the halo's
// profile beside one intruder (dband1_rel_mean against |x|) and the time a pair spent at each separation
// against two uniformly placed, non-interacting intruders (separation_time or separation_hist).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "render/figure.hpp"
#include "render/plot.hpp"

namespace vb::render {
namespace {

const Rgba kInk = Rgba::hex(0x1a1a1a);
const Rgba kRight = Rgba::hex(0x2166ac);
const Rgba kLeft = Rgba::hex(0xb2182b);

// Refuses fields of another intruder count where the run recorded it (the `intruders` physics attribute);
// fields without it (hand-made, older) are drawn when the field itself is there.
void require_intruders(const FieldSet& fs, const Field& f, int want, const std::string& figure) {
  const double n = fs.attr("intruders", NAN, &f);
  if (std::isfinite(n) && static_cast<int>(n) != want)
    throw Error(figure + " is measured around " + std::to_string(want) + " intruder" +
                (want == 1 ? "" : "s") + ", but " + fs.source() + " is a run of " +
                std::to_string(static_cast<int>(n)) +
                ": draw it from a run with intruders.count = " + std::to_string(want));
}

// The caption: the run's physics (physics_label) and, where the footer cannot say it (no summary.json
// statistics), how long it measured from the field's attributes: `cycles` measured cycles × period_s (else
// 1/frequency_hz).
std::string caption(const FieldSet& fs, const Field& f, double cycles) {
  std::string l = physics_label(fs);
  if (fs.statistics().known()) return l;
  const double period = fs.attr("period_s", 1.0 / fs.attr("frequency_hz", NAN, &f), &f);
  if (cycles > 0 && std::isfinite(period)) {
    char b[96];
    std::snprintf(b, sizeof b, "%s%.3g s measured (%.0f cycles)", l.empty() ? "" : ", ", cycles * period,
                  cycles);
    l += b;
  }
  return l;
}

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

void check_size(int w, int h, const std::string& figure) {
  if (w < 300 || w > 8000 || h < 200 || h > 8000)
    throw Error(figure + " is " + std::to_string(w) + "×" + std::to_string(h) +
                " px: choose 300–8000 × 200–8000");
}

}  // namespace

void check_panel_figure(const PanelFigureOptions& opt) {
  check_size(opt.width, opt.height, "the panel figure");
}

io::Image render_halo_profile_figure(Canvas& cv, const FieldSet& run, const PanelFigureOptions& opt,
                                     FigureLayout* layout) {
  check_panel_figure(opt);
  const Field& f = run.require("dband1_rel_mean", "the halo profile (a one-intruder run with a reference)");
  require_intruders(run, f, 1, "the halo profile");
  if (f.axes.size() != 1 || f.axes[0].name != "x")
    throw Error("field 'dband1_rel_mean' in " + run.source() + " is not an [x] series");
  const double d_int = run.attr("intruder_diameter_m", 6e-3, &f);
  const double d_host = run.attr("host_diameter_m", 2e-3, &f);
  const double contact = 0.5 * (d_int + d_host) / d_int;  // in D
  // Out to reach_d, at least 1 D beyond contact, at most the farthest column (W/2 in a run's fields).
  double widest = 0;
  for (double v : f.axes[0].coords) widest = std::max(widest, std::fabs(v) / d_int);
  const double reach = std::max(contact + 0.5, std::min(std::max(contact + 1, opt.reach_d), widest));

  // Both sides of the intruder drawn against |x|, right (x > 0) solid and left (x < 0) dashed: folding them
  // would hide an asymmetry (a drift, a bad frame) that the two sides' agreement within their errors rules
  // out. Columns inside the contact distance (D + d)/2 hold host centres only off the intruder's height
  // (the band is ±D/2 tall): their depletion, tending to −1, is the intruder's own volume, not the halo, and
  // would set the scale; they are left out and the region shaded. x = 0 (the intruder's own column) is
  // neither side.
  Curve right, left;
  const std::vector<double>& x = f.axes[0].coords;
  std::vector<std::pair<double, std::size_t>> l_pts;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double a = std::fabs(x[i]) / d_int;
    if (a < contact - 1e-9 || a > reach + 1e-9 || a < 1e-6) continue;
    if (x[i] > 0) {
      right.x.push_back(a);
      right.y.push_back(f.value[i]);
      right.err.push_back(f.error.empty() ? NAN : f.error[i]);
    } else {
      l_pts.push_back({a, i});
    }
  }
  std::sort(l_pts.begin(), l_pts.end());
  for (const auto& [a, i] : l_pts) {
    left.x.push_back(a);
    left.y.push_back(f.value[i]);
    left.err.push_back(f.error.empty() ? NAN : f.error[i]);
  }
  if (right.x.empty() && left.x.empty())
    throw Error("field 'dband1_rel_mean' in " + run.source() + " has no column beyond the contact distance");
  right.colour = kRight;
  right.label = "right of the intruder (x > 0)";
  left.colour = kLeft;
  left.dashed = true;
  left.label = "left of the intruder (x < 0), mirrored";
  for (Curve* c : {&right, &left}) {
    c->width = 1.6f;
    c->markers = true;
    if (std::all_of(c->err.begin(), c->err.end(), [](double v) { return std::isnan(v); })) c->err.clear();
  }
  std::vector<Curve> curves{right, left};

  const float font = opt.print.font(std::clamp(opt.width / 60.0f, 11.0f, 18.0f), kPlotFontPt);
  const PlotFrame frame = plot_frame(cv.overlay(), opt.width, opt.height, font, {caption(run, f, f.samples)},
                                     footer_lines(run, nullptr));
  AxesSpec ax;
  ax.px = frame.axes;
  ax.font = font;
  ax.x0 = 0;
  ax.x1 = reach;
  auto [y0, y1] = curves_y_range(curves, 0.1, true);
  ax.y0 = y0;
  ax.y1 = y1;
  ax.xlabel = "|x| from the intruder's centre / D";
  ax.ylabel = "Δn₁ / n̄₀ in the intruder's rows";
  ax.title = "The halo beside the intruder, cycle-averaged";

  cv.begin(opt.width, opt.height, Rgba::hex(0xffffff), opt.print.line());
  Overlay& o = cv.overlay();
  const Corner order[] = {Corner::bottom_right, Corner::top_right, Corner::top_left, Corner::bottom_left};
  place_legend(o, ax, curves, font, order);
  // Inside the contact distance, shaded; the contact distance itself marked.
  const float xc = ax.px.x + static_cast<float>(contact / (ax.x1 - ax.x0)) * ax.px.w;
  o.rect_filled({ax.px.x, ax.px.y, xc - ax.px.x, ax.px.h}, Rgba::hex(0xe8e8e8));
  const Vec2f line[2] = {{std::round(xc) + 0.5f, ax.px.y}, {std::round(xc) + 0.5f, ax.px.bottom()}};
  o.dashed_polyline(line, kInk, 1, 4, 3);
  o.text({xc + 0.3f * font, ax.px.y + 0.3f * font}, 0.8f * font, "(D + d)/2: contact", kInk, Align::left,
         VAlign::top);
  draw_axes(o, ax, curves);
  draw_plot_notes(o, frame, opt.width, opt.height, layout);
  return cv.finish();
}

namespace {

// A separation histogram's bins as edges in metres: separation_time's bin numbers K of width bin_width_m
// (K·w … (K+1)·w), or separation_hist's pixel-wide bins given by their centres in metres (centre ± w/2, w
// from pixel_m or the centres' spacing). The statistics put every separation beyond the last whole bin into
// the last one (stats/observers.cpp: min(bins − 1, …)), and separations never exceed W/2 (minimum image): the
// last bin ends at W/2, narrower where W/2 is not a whole number of bins.
void bin_edges(const FieldSet& fs, const Field& f, double half_width, std::vector<double>* lo,
               std::vector<double>* hi) {
  const Axis& a = f.axes[0];
  const std::size_t n = a.size();
  if (a.unit == "m") {
    double w = fs.attr("pixel_m", NAN, &f);
    if (!(w > 0) && n > 1) w = (a.coords.back() - a.coords.front()) / static_cast<double>(n - 1);
    if (!(w > 0)) throw Error("field '" + f.name + "' in " + fs.source() + " has no bin width (pixel_m)");
    for (double c : a.coords) {
      lo->push_back(std::max(0.0, c - 0.5 * w));
      hi->push_back(c + 0.5 * w);
    }
  } else {
    const double w = fs.attr("bin_width_m", fs.attr("intruder_diameter_m", NAN, &f), &f);
    if (!(w > 0)) throw Error("field '" + f.name + "' in " + fs.source() + " has no bin width (bin_width_m)");
    for (double k : a.coords) {
      lo->push_back(k * w);
      hi->push_back((k + 1) * w);
    }
  }
  if (n > 0) hi->back() = std::max(lo->back(), std::min(hi->back(), half_width));
  if (n > 0 && hi->back() < half_width - 1e-12) hi->back() = half_width;  // the last bin takes the rest
}

}  // namespace

io::Image render_separation_figure(Canvas& cv, const FieldSet& run, const PanelFigureOptions& opt,
                                   FigureLayout* layout) {
  check_panel_figure(opt);
  const Field* ft = run.find("separation_time");
  const Field* fh = run.find("separation_hist");
  if (!ft && !fh)
    run.require("separation_time", "the separation figure (separation_time or separation_hist)");
  const Field& f = ft ? *ft : *fh;
  require_intruders(run, f, 2, "the separation histogram");
  if (f.axes.size() != 1 || f.value.empty())
    throw Error("field '" + f.name + "' in " + run.source() + " is not a [bin] series");
  const double width = run.attr("width_m", NAN, &f);
  if (!(width > 0))
    throw Error("field '" + f.name + "' in " + run.source() +
                " has no bed width (attribute width_m): the uniform pair needs it");
  const double half = 0.5 * width, d_int = run.attr("intruder_diameter_m", 6e-3, &f);
  std::vector<double> lo, hi;
  bin_edges(run, f, half, &lo, &hi);

  // Two non-interacting intruders placed independently and uniformly in the periodic bed of width W: their
  // horizontal offset Δx = x₂ − x₁ is uniform on [0, W) (mod W), and the minimum-image separation
  // s = min(Δx, W − Δx) is uniform on [0, W/2] (each s < W/2 comes from two offsets, s and W − s, of equal
  // density 1/W: density 2/W = 1/(W/2)). A bin [lo, hi) of separations then holds the share (hi − lo)/(W/2)
  // of the time: equal for the whole bins of width w (w/(W/2)), smaller for the last, which ends at W/2.
  // (Uniform ignores that hard intruders cannot overlap: at the same height, s < D is excluded; with heights
  // varying, the shortfall below D is a statement about their heights, not a horizontal attraction.) Shares
  // are per bin, as the field's values (the fraction of the measured time, summing to 1).
  Curve measured, uniform;
  for (std::size_t i = 0; i < lo.size(); ++i) {
    const double v = f.value[i], e = f.error.empty() ? NAN : f.error[i];
    const double u = (hi[i] - lo[i]) / half;
    // Steps: each bin drawn flat over its width.
    for (double xx : {lo[i], hi[i]}) {
      measured.x.push_back(xx / d_int);
      measured.y.push_back(v);
      measured.err.push_back(e);
      uniform.x.push_back(xx / d_int);
      uniform.y.push_back(u);
    }
  }
  if (std::all_of(measured.err.begin(), measured.err.end(), [](double v) { return std::isnan(v); }))
    measured.err.clear();
  measured.colour = kInk;
  measured.width = 1.8f;
  measured.label = "the pair: fraction of the measured time per bin";
  uniform.colour = kLeft;
  uniform.dashed = true;
  uniform.width = 1.6f;
  uniform.label = "two uniform, non-interacting intruders: bin width / (W/2)";
  std::vector<Curve> curves{measured, uniform};

  // separation_time's samples count every sample of every slice: cycles = samples / slices.
  const double slices = run.attr("slices", 20, &f);
  const float font = opt.print.font(std::clamp(opt.width / 60.0f, 11.0f, 18.0f), kPlotFontPt);
  const PlotFrame frame = plot_frame(cv.overlay(), opt.width, opt.height, font,
                                     {caption(run, f, f.samples / slices)}, footer_lines(run, nullptr));
  AxesSpec ax;
  ax.px = frame.axes;
  ax.font = font;
  ax.x0 = 0;
  ax.x1 = half / d_int;
  auto [y0, y1] = curves_y_range(curves, 0.1, true);
  ax.y0 = std::min(0.0, y0);
  ax.y1 = y1;
  ax.xlabel = "separation |Δx| of the intruders' centres / D   (W/2 = " + short_number(half / d_int) + " D)";
  ax.ylabel = "fraction of the time in the bin";
  ax.title = ft ? "Time the pair spent at each separation (bins of " + short_number((hi[0] - lo[0]) / d_int) +
                      " D), against a uniform pair"
                : "Time the pair spent at each separation (pixel-wide bins), against a uniform pair";

  cv.begin(opt.width, opt.height, Rgba::hex(0xffffff), opt.print.line());
  Overlay& o = cv.overlay();
  const Corner order[] = {Corner::top_right, Corner::top_left, Corner::bottom_right, Corner::bottom_left};
  place_legend(o, ax, curves, font, order);
  draw_axes(o, ax, curves);
  draw_plot_notes(o, frame, opt.width, opt.height, layout);
  return cv.finish();
}

}  // namespace vb::render

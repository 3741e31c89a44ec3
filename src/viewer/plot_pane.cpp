#include "viewer/plot_pane.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/field_names.hpp"
#include "render/figure.hpp"
#include "render/plot.hpp"

namespace vb::viewer {
namespace {

const render::Rgba kInk = render::Rgba::hex(0x1a1a1a);

// One bin's row of a force field (bin × slice) as a curve over the phase ωt/2π of each slice.
render::Curve force_curve(const Field& f, int row, render::Rgba colour, bool dashed) {
  render::Curve c;
  const std::size_t slices = f.axes[1].size();
  const double offset =
      f.attrs.count("window_phase_offset_slices") ? f.attrs.at("window_phase_offset_slices") : 0;
  for (std::size_t k = 0; k < slices; ++k) {
    const std::size_t o = f.offset({static_cast<std::size_t>(row), k});
    if (!std::isfinite(f.value[o])) continue;
    c.x.push_back((static_cast<double>(k) + offset) / static_cast<double>(slices));
    c.y.push_back(f.value[o]);
    c.err.push_back(f.error.size() == f.value.size() && std::isfinite(f.error[o]) ? f.error[o] : 0);
  }
  c.colour = colour;
  c.dashed = dashed;
  c.width = 1.5f;
  c.markers = !dashed;
  c.label = f.label.empty() ? f.name : f.label;
  return c;
}

bool is_force(const Field* f) {
  return f && f->axes.size() == 2 && f->axes[0].name == "bin" && f->axes[1].name == "slice" &&
         !f->axes[0].coords.empty() && !f->axes[1].coords.empty() && f->value.size() == f->size();
}

int row_of(const Field& f, int bin) {
  const auto& c = f.axes[0].coords;
  int best = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (std::fabs(c[i] - bin) < std::fabs(c[best] - bin)) best = static_cast<int>(i);
  return best;
}

void note_in(render::Overlay& o, const render::Rect& area, float font, const std::string& s) {
  o.text(area.centre(), 0.85f * font, s, render::Rgba::hex(0x666666), render::Align::centre,
         render::VAlign::middle);
}

}  // namespace

int plot_bin(const Field& force, const ViewState& v) {
  const int row = row_of(force, v.intruders == 2 ? v.bin : 1);
  return static_cast<int>(std::lround(force.axes[0].coords[row]));
}

namespace {

// The axes inside the pane: room for tick labels on the left and below, the title above.
render::AxesSpec pane_axes(const render::Rect& area, float font) {
  render::AxesSpec spec;
  const float f = 0.8f * font;
  spec.px = {area.x + 3.6f * f, area.y + 2.0f * f, area.w - 4.6f * f, area.h - 4.6f * f};
  spec.font = f;
  spec.legend_corner = render::Corner::top_right;
  return spec;
}

// A line at x across the axes: where the view is on the plot's axis.
void mark(render::Overlay& o, const render::AxesSpec& spec, double x) {
  if (!(x >= spec.x0 && x <= spec.x1)) return;
  const float px = spec.px.x + static_cast<float>((x - spec.x0) / (spec.x1 - spec.x0)) * spec.px.w;
  o.line({px, spec.px.y}, {px, spec.px.bottom()}, kInk, 1);
}

// The view's map along x through the intruder's mean height at the view's slice (the middle row without
// intruder heights), ± its error, the pixels the intruders occupy left out (as the map greys them).
PlotPane draw_profile(render::Overlay& o, const render::FieldSet& fs, const ViewState& v, const Field& f,
                      const render::Rect& area, float font) {
  PlotPane pane;
  pane.fields = f.name;
  const int slices = static_cast<int>(f.axes[0].size());
  pane.slice = std::clamp(v.slice, 0, slices - 1);
  const auto& zc = f.axes[1].coords;
  const auto& xc = f.axes[2].coords;
  std::size_t row = zc.size() / 2;
  if (const Field* h = render::intruder_heights(fs, f);
      h && h->value.size() == static_cast<std::size_t>(slices)) {
    const double z = h->value[pane.slice];
    for (std::size_t i = 0; i < zc.size(); ++i)
      if (std::fabs(zc[i] - z) < std::fabs(zc[row] - z)) row = i;
  }
  const std::vector<char> occupied = render::occupied_pixels(fs, f, pane.slice);
  render::Curve c;
  for (std::size_t i = 0; i < xc.size(); ++i) {
    const std::size_t at = f.offset({static_cast<std::size_t>(pane.slice), row, i});
    if (!std::isfinite(f.value[at]) || occupied[row * xc.size() + i]) continue;
    c.x.push_back(xc[i] * 1e3);
    c.y.push_back(f.value[at]);
    c.err.push_back(f.error.size() == f.value.size() && std::isfinite(f.error[at]) ? f.error[at] : 0);
  }
  c.colour = render::Rgba::hex(0x1f5fa8);
  c.width = 1.5f;
  pane.points = static_cast<int>(c.x.size());
  if (pane.points < 2) {
    pane.note = "no values along the intruder's row";
    note_in(o, area, font, pane.note);
    return pane;
  }
  render::AxesSpec spec = pane_axes(area, font);
  spec.x0 = xc.front() * 1e3;
  spec.x1 = xc.back() * 1e3;
  std::tie(spec.y0, spec.y1) = render::curves_y_range({&c, 1}, 0.08, fields::parse_map(f.name).delta);
  char title[160];
  std::snprintf(title, sizeof title, "%s at z = %.1f mm [%s]", (f.label.empty() ? f.name : f.label).c_str(),
                zc[row] * 1e3, f.units.c_str());
  spec.title = title;
  spec.xlabel = "x [mm]";
  spec.legend = false;
  render::draw_axes(o, spec, {&c, 1});
  mark(o, spec, v.camera_width > 0 ? v.camera_x * 1e3 : NAN);
  return pane;
}

// The pair force at the view's separation bin through the cycle.
PlotPane draw_force(render::Overlay& o, const render::FieldSet& fs, const ViewState& v, const Field* md,
                    const render::Rect& area, float font) {
  PlotPane pane;
  pane.bin = plot_bin(*md, v);
  const int row = row_of(*md, pane.bin);
  std::vector<render::Curve> curves = {force_curve(*md, row, render::Rgba::hex(0x1f5fa8), false)};
  pane.fields = "force_md";
  const Field* eos = fs.find("force_eos");
  if (is_force(eos) && eos->axes[0].coords == md->axes[0].coords) {
    curves.push_back(force_curve(*eos, row, render::Rgba::hex(0xc0392b), true));
    pane.fields += ", force_eos";
  }
  pane.points = static_cast<int>(curves[0].x.size());
  if (pane.points == 0) {
    pane.note = "no force samples in bin " + std::to_string(pane.bin) + " yet";
    note_in(o, area, font, pane.note);
    return pane;
  }
  render::AxesSpec spec = pane_axes(area, font);
  const float f = spec.font;
  spec.x0 = 0;
  spec.x1 = 1;
  std::tie(spec.y0, spec.y1) = render::curves_y_range(curves, 0.08, true);
  spec.xlabel = "ωt/2π";
  spec.title = "pair force, separation bin " + std::to_string(pane.bin) + " [" + md->units + "]";
  const render::Corner order[] = {render::Corner::top_right, render::Corner::top_left,
                                  render::Corner::bottom_right, render::Corner::bottom_left};
  render::place_legend(o, spec, curves, f, order);
  render::draw_axes(o, spec, curves);
  // The view's slice: where the map's phase lies on the cycle.
  const int slices = static_cast<int>(md->axes[1].size());
  pane.slice = std::clamp(v.slice, 0, slices - 1);
  mark(o, spec, static_cast<double>(pane.slice) / slices);
  return pane;
}

}  // namespace

PlotPane draw_plot_pane(render::Overlay& o, const render::FieldSet& fs, const ViewState& v,
                        const render::Rect& area, float font) {
  o.line({area.x, area.y + 0.5f}, {area.right(), area.y + 0.5f}, render::Rgba::hex(0xb0b0b0), 1);
  const Field* md = fs.find("force_md");
  if (v.intruders == 2 && is_force(md)) return draw_force(o, fs, v, md, area, font);
  const Field* f = fs.find(v.field_name());
  if (f && f->axes.size() == 3) return draw_profile(o, fs, v, *f, area, font);
  PlotPane pane;
  pane.note = "nothing to plot for " + v.field_name();
  note_in(o, area, font, pane.note);
  return pane;
}

}  // namespace vb::viewer

// Rows of phase-slice maps, the layout of the paper's Figs 1–4.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/format.hpp"
#include "core/occupancy.hpp"
#include "render/figure.hpp"
#include "render/map_panel.hpp"
#include "render/markers.hpp"

namespace vb::render {
namespace {

const Rgba kInk = Rgba::hex(0x1a1a1a);

fields::MapName kind_of(const Field& f) {
  return fields::parse_map(f.name);
}

}  // namespace

std::string phase_text(int k, int slices) {
  // ωt = 2πk/slices, written as a multiple of π.
  const double m = 2.0 * k / slices;
  if (k == 0) return "ωt = 0";
  char b[32];
  if (std::fabs(m - 1) < 1e-9) return "ωt = π";
  std::snprintf(b, sizeof b, "ωt = %gπ", std::round(m * 1000) / 1000);
  return b;
}

// Intruder heights of a map's frame: intruder_z, or intruder_z_b<K> for a two-intruder bin.
const Field* intruder_heights(const FieldSet& fs, const Field& map) {
  const fields::MapName kind = fields::parse_map(map.name);
  if (kind.intruders == 0) return nullptr;
  return fs.find(kind.intruders == 2 ? "intruder_z_b" + std::to_string(kind.bin) : "intruder_z");
}

const Field* right_intruder_heights(const FieldSet& fs, const Field& map) {
  const fields::MapName kind = fields::parse_map(map.name);
  if (kind.intruders != 2) return nullptr;
  if (const Field* z2 = fs.find("intruder_z2_b" + std::to_string(kind.bin))) return z2;
  return intruder_heights(fs, map);
}

double right_intruder_x(const FieldSet& fs, const Field& map) {
  const fields::MapName kind = fields::parse_map(map.name);
  if (kind.intruders != 2) return 0;
  // The right intruder of a two-intruder bin sits at the bin's centre (its position is blurred by the
  // binning).
  const double lo = fs.attr("bin_lo_m", NAN, &map), hi = fs.attr("bin_hi_m", NAN, &map);
  return std::isfinite(lo) && std::isfinite(hi)
             ? 0.5 * (lo + hi)
             : (std::max(kind.bin, 0) + 0.5) * fs.attr("intruder_diameter_m", 6e-3, &map);
}

std::vector<char> occupied_pixels(const FieldSet& fs, const Field& f, int k) {
  const fields::MapName kind = fields::parse_map(f.name);
  const std::size_t plane = f.axes[1].size() * f.axes[2].size();
  if (kind.intruders == 0) return std::vector<char>(plane, 0);
  // The statistics' own mask of this frame, where the run wrote it.
  const std::string own = fields::occupancy_name(kind.intruders, kind.bin);
  if (const Field* m = fs.find(own); m && m->axes.size() == 3 && m->axes[1].size() == f.axes[1].size() &&
                                     m->axes[2].size() == f.axes[2].size() &&
                                     k < static_cast<int>(m->axes[0].size())) {
    std::vector<char> mask(plane);
    for (std::size_t i = 0; i < plane; ++i) mask[i] = m->value[static_cast<std::size_t>(k) * plane + i] > 0.5;
    return mask;
  }
  fields::OccupancyInput in = fields::occupancy_input(kind.intruders, kind.bin, f,
                                                      [&](const std::string& name) { return fs.find(name); });
  in.host_diameter = fs.attr("host_diameter_m", 2e-3, &f);
  in.intruder_diameter = fs.attr("intruder_diameter_m", 6e-3, &f);
  in.right_x = right_intruder_x(fs, f);
  in.bin_lo = fs.attr("bin_lo_m", in.right_x - 0.5 * in.intruder_diameter, &f);
  in.bin_hi = fs.attr("bin_hi_m", in.right_x + 0.5 * in.intruder_diameter, &f);
  return fields::occupied_pixels(in, k);
}

std::vector<double> shown_values(const FieldSet& fs, const Field& f, const std::vector<int>& slices,
                                 double x0, double x1, double z0, double z1) {
  const auto& zc = f.axes[1].coords;
  const auto& xc = f.axes[2].coords;
  std::vector<double> shown;
  for (int k : slices) {
    const std::vector<char> mask = occupied_pixels(fs, f, k);
    for (std::size_t iz = 0; iz < zc.size(); ++iz)
      for (std::size_t ix = 0; ix < xc.size(); ++ix)
        if (zc[iz] >= z0 && zc[iz] <= z1 && xc[ix] >= x0 && xc[ix] <= x1 && !mask[iz * xc.size() + ix])
          shown.push_back(f.value[f.offset({static_cast<std::size_t>(k), iz, ix})]);
  }
  return shown;
}

namespace {
// Layout (px): everything scales with the font, which scales with the width (a print figure's: its points at
// its dpi).
struct MapLayout {
  float font, left, gap, right, top, pw;
};
MapLayout map_layout(const MapFigureOptions& opt) {
  const int n = static_cast<int>(opt.slices.size());
  MapLayout l;
  l.font = opt.print.font(std::clamp(opt.width / 95.0f, 10.0f, 20.0f), kMapFontPt);
  l.left = 5.6f * l.font;
  l.gap = 0.9f * l.font;
  l.right = 1.0f * l.font;
  l.top = 2.0f * l.font;
  l.pw = (opt.width - l.left - l.right - (n - 1) * l.gap) / n;
  return l;
}
}  // namespace

void check_map_figure(const MapFigureOptions& opt) {
  if (opt.width < 200 || opt.width > 8000)
    throw Error("figure width " + std::to_string(opt.width) + " px is out of range: 200–8000 px");
  if (opt.slices.empty()) throw Error("--slices is empty: give slice numbers such as 0,4,8,12,16");
  if (map_layout(opt).pw < 20)
    throw Error("figure too narrow for " + std::to_string(opt.slices.size()) +
                " panels (each needs 20 px): raise the width or show fewer slices");
}

bool shock_shown(const FieldSet& fs, int k, double* z, double* error) {
  const Field* shock = fs.find("shock_z");
  const Field* sig = fs.find("shock_significance");
  if (!shock || !sig || shock->axes.size() != 1 || sig->value.size() != shock->value.size()) return false;
  const int n = static_cast<int>(shock->value.size());
  if (k < 0 || k >= n) return false;
  const double threshold = fs.attr("significance_threshold", 3.0, sig);
  if (!(sig->value[k] >= threshold) || !std::isfinite(shock->value[k])) return false;
  *z = shock->value[k];
  *error = shock->error.empty() ? 0.0 : shock->error[k];
  return true;
}

MapFigureModel map_figure_model(const FieldSet& fs, const MapFigureOptions& opt) {
  const Field& f = fs.require(opt.field, "the map figure");
  require_map(f);
  check_map_figure(opt);
  const int nslices = static_cast<int>(f.axes[0].size());
  for (int k : opt.slices)
    if (k < 0 || k >= nslices)
      throw Error("slice " + std::to_string(k) + " is outside field '" + f.name + "' (slices 0–" +
                  std::to_string(nslices - 1) + ")");
  MapFigureModel m;
  m.field = &f;
  const double d_host = fs.attr("host_diameter_m", 2e-3, &f);
  const double d_int = fs.attr("intruder_diameter_m", 6e-3, &f);
  const double sep = right_intruder_x(fs, f);
  const Grid g0 = map_grid(f, opt.slices[0]);
  const double margin = opt.margin_d * d_int;
  m.x0 = std::max(g0.x0, -margin);
  m.x1 = std::min(g0.x1, sep + margin);
  m.z0 = g0.z0;
  m.z1 = std::min(g0.z1, g0.z0 + opt.layers * d_host);
  if (!(m.x1 > m.x0) || !(m.z1 > m.z0))
    throw Error("field '" + f.name + "' has no pixels in the figure's window");
  const MapLayout lay = map_layout(opt);
  m.font = lay.font;
  m.left = lay.left;
  m.gap = lay.gap;
  m.top = lay.top;
  m.pw = lay.pw;
  m.ph = std::round(lay.pw * static_cast<float>((m.z1 - m.z0) / (m.x1 - m.x0)));
  for (std::size_t p = 0; p < opt.slices.size(); ++p)
    m.panels.push_back(
        {{std::round(m.left + p * (m.pw + m.gap)), m.top, std::round(m.pw), m.ph}, m.x0, m.x1, m.z0, m.z1});
  m.x_ticks = nice_ticks(m.x0 * 1e3, m.x1 * 1e3, std::max(3, static_cast<int>(m.pw / (3.2f * m.font))),
                         &m.x_decimals);
  m.z_ticks = nice_ticks(m.z0 * 1e3, m.z1 * 1e3, 4, &m.z_decimals);
  m.x_label = kind_of(f).intruders == 2   ? "x relative to the left intruder [mm]"
              : kind_of(f).intruders == 1 ? "x relative to the intruder [mm]"
                                          : "x [mm]";
  if (kind_of(f).intruders == 2) {
    char b[96];
    std::snprintf(b, sizeof b, "separation %.1f–%.1f D", fs.attr("bin_lo_m", sep - 0.5 * d_int, &f) / d_int,
                  fs.attr("bin_hi_m", sep + 0.5 * d_int, &f) / d_int);
    m.bin_text = b;
  }
  return m;
}

void colour_map_figure(MapFigureModel& m, const FieldSet& fs, const MapFigureOptions& opt) {
  const Field& f = *m.field;
  const fields::MapName kind = kind_of(f);
  const bool shock = fs.find("shock_z") && fs.find("shock_significance");
  m.arrows = opt.arrows == Toggle::on ||
             (opt.arrows == Toggle::automatic && fields::quantity(kind).shock_arrows && shock);
  if (opt.arrows == Toggle::on && !shock)
    throw Error("--arrows needs the fields shock_z and shock_significance, which " + fs.source() +
                " lacks (vibrobed analyze DIR writes them)");
  // Colour limits: fixed for the whole figure, from every shown pixel of every shown slice.
  const std::vector<double> shown = shown_values(fs, f, opt.slices, m.x0, m.x1, m.z0, m.z1);
  m.colormap = opt.colormap.value_or(default_colormap(fields::colour(kind)));
  m.limits = map_limits(m.colormap, shown, opt.limit);
  if (!(m.limits.hi > m.limits.lo))
    throw Error("--limit must be above the field's minimum " + std::to_string(m.limits.lo));
}

std::vector<View> map_figure_panels(const FieldSet& fs, const MapFigureOptions& opt) {
  return map_figure_model(fs, opt).panels;
}

namespace {

// Panel p: the map of its slice, its frame, the shock arrow, the letter and phase above, the x ticks below
// (and the z ticks left of the first). Returns whether intruder pixels were masked.
bool draw_map_panel_at(Canvas& c, const FieldSet& fs, const MapFigureModel& m, const MapFigureOptions& opt,
                       int p) {
  Overlay& o = c.overlay();
  const int n = static_cast<int>(opt.slices.size()), k = opt.slices[p];
  const int nslices = static_cast<int>(m.field->axes[0].size());
  const View& v = m.panels[p];
  const float font = m.font, tick = 0.35f * font, small = 0.85f * font;
  PanelStyle ps;
  ps.field.colormap = m.colormap;
  ps.field.limits = m.limits;
  ps.field.smooth = opt.smooth;
  ps.field.nan_colour = kOccupiedColour;
  ps.mask_occupied = true;
  const bool masked = draw_map_panel(c, v, fs, *m.field, k, ps).masked;
  // On the pixels just outside the data: the outline's path runs half a px inside the rect, so a line of
  // width w covers the w px outside the data when the rect lies (1 + w)/2 outside (1 px on screen).
  o.rect(v.px.inset(-0.5f * (1 + opt.print.line())), kInk, 1);
  double sz, se;
  if (m.arrows && shock_shown(fs, k, &sz, &se))
    shock_arrow(o, v, sz, Side::left, std::min(1.6f * font, 0.3f * m.ph), kInk, se);
  // Panel letter and phase above; shortened when the panel is narrow.
  char title[96];
  std::snprintf(title, sizeof title, "(%c)  k = %d,  %s", 'a' + p, k, phase_text(k, nslices).c_str());
  if (o.text_size(font, title).x > m.pw) std::snprintf(title, sizeof title, "(%c) k = %d", 'a' + p, k);
  o.text({v.px.x, m.top - 0.45f * font}, font, title, kInk, Align::left, VAlign::bottom);
  for (double t : m.x_ticks) {
    const float x = std::round(v.to_px_x(t * 1e-3)) + 0.5f;
    o.line({x, v.px.bottom()}, {x, v.px.bottom() + tick}, kInk, 1);
    // A label reaching into the gap's far half would run into the neighbour's: leave it out.
    const std::string l = format_decimals(t, m.x_decimals);
    const float half = 0.5f * o.text_size(small, l).x;
    const float lo = p == 0 ? 0.0f : v.px.x - 0.4f * m.gap;
    const float hi = p == n - 1 ? static_cast<float>(opt.width) : v.px.right() + 0.4f * m.gap;
    if (x - half >= lo && x + half <= hi)
      o.text({x, v.px.bottom() + tick + 0.1f * font}, small, l, kInk, Align::centre);
  }
  if (p == 0)
    for (double t : m.z_ticks) {
      const float y = std::round(v.to_px_y(t * 1e-3)) + 0.5f;
      o.line({v.px.x - tick, y}, {v.px.x, y}, kInk, 1);
      o.text({v.px.x - tick - 0.25f * font, y}, small, format_decimals(t, m.z_decimals), kInk, Align::right,
             VAlign::middle);
    }
  return masked;
}

// Under the panels: the axis labels, the separation bin, the colour bar and the run's physics.
void draw_map_labels(Canvas& c, const FieldSet& fs, const MapFigureModel& m, int n, bool masked) {
  Overlay& o = c.overlay();
  const Field& f = *m.field;
  const float font = m.font, small = 0.85f * font, left = m.left, top = m.top, ph = m.ph;
  const float panels_w = n * m.pw + (n - 1) * m.gap;
  o.text({left + 0.5f * panels_w, top + ph + 1.5f * font}, font, m.x_label, kInk, Align::centre);
  o.text_vertical({1.0f * font, top + 0.5f * ph}, font, "z [mm]", kInk);
  if (!m.bin_text.empty())
    o.text({left + panels_w, top + ph + 1.5f * font}, font, m.bin_text, kInk, Align::right);
  const float bar_w = std::min(0.5f * panels_w, 40.0f * font), bar_h = 0.9f * font, axis_h = 3.1f * font;
  ColorbarSpec cb;
  cb.px = {std::round(left + 0.5f * (panels_w - bar_w)), std::round(top + ph + axis_h + 0.5f * font),
           std::round(bar_w), std::round(bar_h)};
  cb.map = m.colormap;
  cb.limits = m.limits;
  cb.label = (f.label.empty() ? f.name : f.label) + (f.units.empty() ? "" : " [" + f.units + "]");
  if (masked) cb.label += "   (grey: occupied by the intruder, left out of the colour scale)";
  cb.font = small;
  colorbar(c, cb);
  // The run's physics, from the fields' attributes, left of the axis label where it fits.
  const std::string physics = physics_label(fs);
  const float xlabel_left = left + 0.5f * panels_w - 0.5f * o.text_size(font, m.x_label).x;
  if (!physics.empty() && left + o.text_size(small, physics).x < xlabel_left - font)
    o.text({left, top + ph + 1.5f * font}, small, physics, Rgba::hex(0x555555));
}

}  // namespace

io::Image render_map_figure(Canvas& c, const FieldSet& fs, const MapFigureOptions& opt,
                            FigureLayout* layout) {
  MapFigureModel m = map_figure_model(fs, opt);
  const Field& f = *m.field;
  // Intruder heights and shock fronts, where the run wrote them.
  if (kind_of(f).intruders > 0 && !intruder_heights(fs, f))
    std::fprintf(stderr, "vibrobed: warning: no intruder heights for %s in %s: the intruder is not drawn\n",
                 f.name.c_str(), fs.source().c_str());
  colour_map_figure(m, fs, opt);
  // Under the colour bar: its tick labels and label (2.8 fonts), the footer, a margin.
  const float font = m.font, axis_h = 3.1f * font, bar_h = 0.9f * font;
  const float bar_bottom = std::round(m.top + m.ph + axis_h + 0.5f * font) + std::round(bar_h);
  const TextStack footer =
      stack_lines(c.overlay(), footer_lines(fs, nullptr), 0.8f * font, opt.width - m.left - 0.5f * font);
  const Vec2f footer_at{m.left, bar_bottom + 2.8f * font};
  const int height = static_cast<int>(std::ceil(footer_at.y + footer.height() + 0.6f * font));

  c.begin(opt.width, height, Rgba::hex(0xffffff), opt.print.line());
  const int n = static_cast<int>(opt.slices.size());
  bool masked = false;
  for (int p = 0; p < n; ++p) masked |= draw_map_panel_at(c, fs, m, opt, p);
  draw_map_labels(c, fs, m, n, masked);
  const Rect foot = draw_stack(c.overlay(), footer_at, footer, Rgba::hex(0x555555));
  if (layout) {
    *layout = {};
    layout->width = opt.width;
    layout->height = height;
    layout->font = font;
    layout->body = {0, 0, static_cast<float>(opt.width), footer_at.y};
    layout->footer = foot;
    layout->footer_lines = footer.lines;
  }
  return c.finish();
}

}  // namespace vb::render

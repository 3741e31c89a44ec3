#include "viewer/view_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "render/figure.hpp"
#include "render/map_panel.hpp"
#include "render/markers.hpp"
#include "render/overlay.hpp"

namespace vb::viewer {
namespace {

const render::Rgba kInk = render::Rgba::hex(0x1a1a1a);
const render::Rgba kBackground = render::Rgba::hex(0xffffff);
const render::Rgba kIntruder = render::Rgba::hex(0x141414);

float font_px(int height) {
  return std::clamp(std::round(height / 45.0f), 12.0f, 20.0f);
}

// The live bed in the field's frame: x relative to the (left) intruder, wrapped into one box width around it.
std::vector<render::Disk> live_disks(const render::ParticleView& p, int intruders) {
  std::vector<render::Disk> out;
  double x0 = 0;
  if (intruders > 0) {
    std::vector<double> ix;
    for (std::size_t i = 0; i < p.x.size(); ++i)
      if (!p.species.empty() && p.species[i] == 1) ix.push_back(p.x[i]);
    if (ix.empty()) return out;
    x0 = ix[0];
    // Of a pair, the left one: the other lies less than half a box to its right.
    if (intruders == 2 && ix.size() > 1) {
      double d = std::remainder(ix[1] - ix[0], p.width);
      if (d < 0) x0 = ix[1];
    }
  }
  out.reserve(p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const bool intruder = !p.species.empty() && p.species[i] == 1;
    const double x = intruders > 0 ? std::remainder(p.x[i] - x0, p.width) : p.x[i];
    const render::Rgba fill = intruder ? kIntruder : render::Rgba::hex(0xffffff, 0.18f);
    const bool marked = p.theta.size() == p.x.size();  // rotating disks show their angle
    out.push_back({static_cast<float>(x), static_cast<float>(p.z[i]), static_cast<float>(p.radius[i]), fill,
                   marked, marked ? p.theta[i] : 0.0});
  }
  return out;
}

}  // namespace

render::Rect map_rect(int width, int height, float inset) {
  const float font = font_px(height);
  // Above: the title line; left: the z ticks' labels; below: the x ticks' labels, the scale bar and colorbar.
  const float top = std::round(2.2f * font), bottom = std::round(5.4f * font), left = std::round(3.4f * font);
  return {inset + left, top, static_cast<float>(width) - inset - left,
          static_cast<float>(height) - top - bottom};
}

float panel_column(int width) {
  // Wide enough for the panel's rows of radio buttons at its largest font, never more than half the frame.
  return std::min(std::clamp(std::round(0.3f * width), 260.0f, 400.0f), std::round(0.5f * width));
}

render::View camera_window(const Field& f, const ViewState& v, const render::Rect& px) {
  const render::Grid g = render::map_grid(f, 0);
  double cx = v.camera_x, cz = v.camera_z, w = v.camera_width;
  if (!(w > 0)) {
    // Fit: the whole grid, centred, with square data pixels.
    const double aspect = px.h / px.w;
    w = std::max(g.x1 - g.x0, (g.z1 - g.z0) / aspect) * 1.04;
    cx = 0.5 * (g.x0 + g.x1);
    cz = 0.5 * (g.z0 + g.z1);
  }
  const double h = w * px.h / px.w;
  return {px, cx - 0.5 * w, cx + 0.5 * w, cz - 0.5 * h, cz + 0.5 * h};
}

render::Limits automatic_limits(const render::FieldSet& fs, const Field& f, const render::View& view,
                                bool diverging) {
  std::vector<int> slices(f.axes[0].size());
  for (std::size_t k = 0; k < slices.size(); ++k) slices[k] = static_cast<int>(k);
  const std::vector<double> shown = render::shown_values(fs, f, slices, view.x0, view.x1, view.z0, view.z1);
  render::Limits lim =
      render::map_limits(diverging ? render::ColormapId::coolwarm : render::ColormapId::viridis, shown);
  if (!(lim.hi > lim.lo)) lim = {lim.lo, lim.lo + 1};
  return lim;
}

Probe probe_view(const render::FieldSet& fs, const ViewState& v, double px, double py, float inset) {
  Probe p;
  const Field* f = fs.find(v.field_name());
  if (!f) return p;
  render::require_map(*f);
  p.field = f->name;
  p.label = f->label.empty() ? f->name : f->label;
  p.units = f->units;
  p.slices = static_cast<int>(f->axes[0].size());
  p.slice = std::clamp(v.slice, 0, p.slices - 1);
  p.z_origin = f->axes[1].origin;
  p.x_origin = f->axes[2].origin;
  const render::Rect mr = map_rect(v.width, v.height, inset);
  if (!(px >= mr.x && px < mr.right() && py >= mr.y && py < mr.bottom())) return p;
  const render::View w = camera_window(*f, v, mr);
  p.x = w.x0 + (px - mr.x) / mr.w * (w.x1 - w.x0);
  p.z = w.z1 - (py - mr.y) / mr.h * (w.z1 - w.z0);
  // The grid's pixels are uniform between its outer edges (render::map_grid).
  const render::Grid g = render::map_grid(*f, p.slice);
  const double fx = (p.x - g.x0) / (g.x1 - g.x0) * g.nx, fz = (p.z - g.z0) / (g.z1 - g.z0) * g.nz;
  if (!(fx >= 0 && fx < g.nx && fz >= 0 && fz < g.nz)) return p;
  p.ix = std::min(static_cast<int>(fx), g.nx - 1);
  p.iz = std::min(static_cast<int>(fz), g.nz - 1);
  const std::size_t o = f->offset(
      {static_cast<std::size_t>(p.slice), static_cast<std::size_t>(p.iz), static_cast<std::size_t>(p.ix)});
  p.value = f->value[o];
  p.error = f->error.size() == f->value.size() ? f->error[o] : NAN;
  p.occupied = render::occupied_pixels(fs, *f, p.slice)[static_cast<std::size_t>(p.iz) * g.nx + p.ix] != 0;
  p.over_map = true;
  return p;
}

namespace {

// A shock front in the window, moved (if need be) so that its arrow's head stays whole inside the map: a
// front at the window's top or bottom edge would otherwise draw half its head over the title line or the
// axis.
double clamped_arrow_z(const render::View& view, double z, float length_px) {
  const double lo = std::min(view.z0, view.z1), hi = std::max(view.z0, view.z1);
  if (!std::isfinite(z) || z < lo || z > hi) return z;
  const float half = 0.34f * length_px + 2.5f;
  if (view.px.h <= 2 * half) return z;
  const float y = std::clamp(view.to_px_y(z), view.px.y + half, view.px.bottom() - half);
  return view.z1 - (y - view.px.y) / view.px.h * (view.z1 - view.z0);
}

// The window cut at the field's right edge, when that lies inside it: the shock arrow points at the bed's
// edge from inside the map, not from the empty margin a fitted or panned camera leaves.
render::View arrow_view(const render::View& view, const Field& f) {
  const render::Grid g = render::map_grid(f, 0);
  render::View a = view;
  const float right = view.to_px_x(g.x1);
  if (right > view.px.x + 4 && right < view.px.right()) {
    a.px.w = right - view.px.x;
    a.x1 = g.x1;
  }
  return a;
}

// The map's panel (masked as the figures mask it), a live bed's disks over it and the shock arrow.
void draw_view_map(render::Canvas& c, const render::FieldSet& fs, const Field& f, const ViewState& v,
                   const render::ParticleView* live, const render::View& view, render::ColormapId cmap,
                   render::Limits lim, float font, const render::Rect& mr) {
  const fields::MapName kind = fields::parse_map(f.name);
  render::PanelStyle ps;
  ps.field.colormap = cmap;
  ps.field.limits = lim;
  ps.field.smooth = v.smooth;
  ps.draw_field = v.show_field;
  // A live bed's particles stand in for the intruders at their mean height.
  ps.draw_intruders = v.show_disks && !live;
  ps.clip_outline = true;
  ps.mask_occupied = true;
  ps.field.nan_colour = render::kOccupiedColour;
  draw_map_panel(c, view, fs, f, v.slice, ps);
  if (v.show_disks && live) {
    render::DiskStyle ds;
    ds.edge_px = 1;
    ds.edge = render::Rgba::hex(0x202020, 0.6f);
    const std::vector<render::Disk> disks = live_disks(*live, kind.intruders);
    c.draw_disks(view, disks, ds);
  }
  double shock_z, shock_err;
  if (v.show_arrows && render::shock_shown(fs, v.slice, &shock_z, &shock_err)) {
    const float length = std::min(2.0f * font, 0.3f * mr.h);
    render::shock_arrow(c.overlay(), arrow_view(view, f), clamped_arrow_z(view, shock_z, length),
                        render::Side::right, length, kInk, shock_err);
  }
}

// Title line: the field and the phase on the left, samples or the caller's status on the right.
void draw_view_title(render::Overlay& o, const render::FieldSet& fs, const Field& f, const ViewState& v,
                     const std::string& status, float font, const render::Rect& mr, float x0) {
  using render::Align;
  using render::VAlign;
  const fields::MapName kind = fields::parse_map(f.name);
  const int slices = static_cast<int>(f.axes[0].size());
  const float mid = 0.5f * mr.y;
  char buf[192];
  std::snprintf(buf, sizeof buf, "%s   k = %d of %d,  %s", (f.label.empty() ? f.name : f.label).c_str(),
                v.slice, slices, render::phase_text(v.slice, slices).c_str());
  std::string title = buf;
  if (kind.intruders == 2) {
    const double d_int = fs.attr("intruder_diameter_m", 6e-3, &f);
    std::snprintf(buf, sizeof buf, "   separation %.1f–%.1f D",
                  fs.attr("bin_lo_m", (kind.bin) * d_int, &f) / d_int,
                  fs.attr("bin_hi_m", (kind.bin + 1) * d_int, &f) / d_int);
    title += buf;
  }
  o.text({x0 + font, mid}, font, title, kInk, Align::left, VAlign::middle);
  std::string right = status;
  if (right.empty() && f.samples > 0) {
    std::snprintf(buf, sizeof buf, "%.3g samples per slice", f.samples);
    right = buf;
  }
  // The status goes where it fits beside the title (a narrow view beside the panel has no room for it).
  const float room = static_cast<float>(v.width) - x0 - 3 * font - o.text_size(font, title).x;
  if (!right.empty() && o.text_size(0.85f * font, right).x <= room)
    o.text({static_cast<float>(v.width) - font, mid}, 0.85f * font, right, render::Rgba::hex(0x444444),
           Align::right, VAlign::middle);
  o.line({x0, mr.y - 0.5f}, {static_cast<float>(v.width), mr.y - 0.5f}, render::Rgba::hex(0xb0b0b0), 1);
  o.line({x0, mr.bottom() + 0.5f}, {static_cast<float>(v.width), mr.bottom() + 0.5f},
         render::Rgba::hex(0xb0b0b0), 1);
}

// Axes in mm, as the figures: ticks outside the map's bottom (x) and left (z) edges, in the field's own axes
// (x from the intruder in an intruder frame, z from the floor's mean position).
void draw_view_axes(render::Overlay& o, ViewGeometry& geo, const ViewState& v, const render::View& view,
                    float font, const render::Rect& mr, float x0) {
  using render::Align;
  using render::VAlign;
  const float tick = 0.35f * font, small = 0.8f * font;
  char buf[64];
  int xdec = 0, zdec = 0;
  geo.x_ticks_mm = render::nice_ticks(view.x0 * 1e3, view.x1 * 1e3,
                                      std::max(3, static_cast<int>(mr.w / (5.0f * font))), &xdec);
  geo.z_ticks_mm = render::nice_ticks(view.z0 * 1e3, view.z1 * 1e3,
                                      std::max(2, static_cast<int>(mr.h / (3.5f * font))), &zdec);
  for (double t : geo.x_ticks_mm) {
    const float x = std::round(view.to_px_x(t * 1e-3)) + 0.5f;
    std::snprintf(buf, sizeof buf, "%.*f", xdec, t == 0 ? 0.0 : t);
    const float half = 0.5f * o.text_size(small, buf).x;
    o.line({x, mr.bottom()}, {x, mr.bottom() + tick}, kInk, 1);
    if (x - half >= x0 && x + half <= v.width)
      o.text({x, mr.bottom() + tick + 0.05f * font}, small, buf, kInk, Align::centre);
  }
  for (double t : geo.z_ticks_mm) {
    const float y = std::round(view.to_px_y(t * 1e-3)) + 0.5f;
    std::snprintf(buf, sizeof buf, "%.*f", zdec, t == 0 ? 0.0 : t);
    o.line({mr.x - tick, y}, {mr.x, y}, kInk, 1);
    if (y - 0.5f * small >= mr.y && y + 0.5f * small <= mr.bottom())
      o.text({mr.x - tick - 0.2f * font, y}, small, buf, kInk, Align::right, VAlign::middle);
  }
  o.line({mr.x - 0.5f, mr.y}, {mr.x - 0.5f, mr.bottom()}, render::Rgba::hex(0xb0b0b0), 1);
  o.text({x0 + 0.3f * font, mr.bottom() + tick + 0.05f * font}, small, "mm", render::Rgba::hex(0x444444));
}

// Scale bar (bottom left) and colorbar (bottom centre).
void draw_view_bars(render::Canvas& c, const Field& f, const ViewState& v, const render::View& view,
                    render::ColormapId cmap, render::Limits lim, float font, const render::Rect& mr,
                    float x0) {
  render::Overlay& o = c.overlay();
  const double span = view.x1 - view.x0;
  const double bar_m = render::nice_ceil(span / 8);
  const float bar_px = static_cast<float>(bar_m / span) * mr.w;
  const float by = mr.bottom() + 2.6f * font;
  char buf[64];
  o.line({x0 + font, by}, {x0 + font + bar_px, by}, kInk, 3);
  std::snprintf(buf, sizeof buf, "%g mm", bar_m * 1e3);
  o.text({x0 + font + 0.5f * bar_px, by + 0.4f * font}, 0.85f * font, buf, kInk, render::Align::centre);
  if (!v.show_field) return;
  render::ColorbarSpec cb;
  const float area = static_cast<float>(v.width) - x0;
  // Right of the scale bar, centred in what is left when the area is narrow.
  const float bw = std::round(std::min(0.45f * area, 34.0f * font));
  const float left = std::max(x0 + 0.5f * (area - bw), x0 + 2.5f * font + bar_px);
  cb.px = {std::round(std::min(left, static_cast<float>(v.width) - bw - font)),
           std::round(mr.bottom() + 1.8f * font), bw, std::round(0.8f * font)};
  cb.map = cmap;
  cb.limits = lim;
  cb.label = (f.label.empty() ? f.name : f.label) + (f.units.empty() ? "" : " [" + f.units + "]");
  cb.font = 0.8f * font;
  render::colorbar(c, cb);
}

}  // namespace

ViewGeometry draw_view(render::Canvas& c, const render::FieldSet& fs, const ViewState& v,
                       const render::ParticleView* live, const std::string& status, float inset) {
  ViewGeometry geo;
  const float font = font_px(v.height);
  const render::Rect mr = map_rect(v.width, v.height, inset);
  const Field* f = fs.find(v.field_name());
  if (!f) {
    c.overlay().text(mr.centre(), font, "no field " + v.field_name() + " in " + fs.source(), kInk,
                     render::Align::centre, render::VAlign::middle);
    return geo;
  }
  render::require_map(*f);
  const int slices = static_cast<int>(f->axes[0].size());
  if (v.slice < 0 || v.slice >= slices)
    throw Error("slice " + std::to_string(v.slice) + " is outside field '" + f->name + "' (slices 0–" +
                std::to_string(slices - 1) + ")");
  const render::View view = camera_window(*f, v, mr);
  geo.map = view;
  geo.field = f->name;
  geo.slices = slices;
  const render::ColormapId cmap = v.colormap == "auto"
                                      ? render::default_colormap(fields::colour(fields::parse_map(f->name)))
                                      : render::colormap_by_name(v.colormap);
  const bool diverging = render::colormap(cmap).diverging;
  geo.limits =
      v.auto_limits ? automatic_limits(fs, *f, view, diverging) : render::Limits{v.limit_lo, v.limit_hi};
  draw_view_map(c, fs, *f, v, live, view, cmap, geo.limits, font, mr);
  draw_view_title(c.overlay(), fs, *f, v, status, font, mr, inset);
  draw_view_axes(c.overlay(), geo, v, view, font, mr, inset);
  draw_view_bars(c, *f, v, view, cmap, geo.limits, font, mr, inset);
  return geo;
}

io::Image render_view(render::Canvas& c, const render::FieldSet& fs, const ViewState& v,
                      const render::ParticleView* live, const std::string& status, float inset) {
  if (v.width < 64 || v.height < 64 || v.width > kMaxViewSide || v.height > kMaxViewSide)
    throw Error("view size " + std::to_string(v.width) + "×" + std::to_string(v.height) +
                " is not allowed (64–" + std::to_string(kMaxViewSide) + " px a side)");
  c.begin(v.width, v.height, kBackground);
  draw_view(c, fs, v, live, status, inset);
  return c.finish();
}

}  // namespace vb::viewer

#include "render/movie_frame.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "render/field_set.hpp"
#include "render/figure.hpp"
#include "render/markers.hpp"

namespace vb::render {
namespace {

const Rgba kInk = Rgba::hex(0x1a1a1a);
const Rgba kBackground = Rgba::hex(0xffffff);
const Rgba kHost = Rgba::hex(0x5b84b1);
const Rgba kIntruder = Rgba::hex(0xd9622b);
const Rgba kOther = Rgba::hex(0x7fb069);

Rgba species_colour(std::uint8_t s) {
  return s == 0 ? kHost : (s == 1 ? kIntruder : kOther);
}

void phase_dial(Overlay& o, Vec2f centre, float r, double phase, float font) {
  o.circle_filled(centre, r, Rgba::hex(0xf0f0f0));
  o.circle(centre, r, kInk, 1.5f);
  for (int q = 0; q < 4; ++q) {
    const float a = static_cast<float>(M_PI) * 0.5f * q;
    o.line({centre.x + 0.8f * r * std::sin(a), centre.y - 0.8f * r * std::cos(a)},
           {centre.x + r * std::sin(a), centre.y - r * std::cos(a)}, kInk, 1);
  }
  // Clockwise from the top: ωt = 0 is the floor's lowest point (z_b = −A cos ωt).
  const float a = static_cast<float>(2 * M_PI * phase);
  const Vec2f tip{centre.x + 0.85f * r * std::sin(a), centre.y - 0.85f * r * std::cos(a)};
  o.line(centre, tip, Rgba::hex(0xb2182b), 2.5f);
  o.circle_filled(centre, 2.5f, kInk);
}

void phase_bar(Overlay& o, const Rect& r, double phase) {
  o.rect_filled(r, Rgba::hex(0xf0f0f0));
  o.rect_filled({r.x, r.y, static_cast<float>(phase) * r.w, r.h}, Rgba::hex(0xb2182b, 0.6f));
  o.rect(r, kInk, 1);
  for (int q = 1; q < 4; ++q)
    o.line({r.x + q * 0.25f * r.w, r.bottom()}, {r.x + q * 0.25f * r.w, r.bottom() - 0.4f * r.h}, kInk, 1);
}

}  // namespace

void check_movie_size(int width, int height) {
  if (width < 64 || height < 64 || width > 8192 || height > 8192 || width % 2 || height % 2)
    throw Error("movie frame size " + std::to_string(width) + "×" + std::to_string(height) +
                " is not allowed: both sides must be even (H.264 in yuv420p) and 64–8192 px, e.g. 1280x720");
}

MovieFrameLayout movie_frame_layout(const MovieStyle& s, double box_width, double camera_x) {
  MovieFrameLayout l;
  l.font = std::max(11.0f, std::round(s.height / 40.0f));  // px; readable on small frames too
  l.header = std::round(3.2f * l.font);
  const bool side = s.layout == MovieLayout::side_by_side;
  // Side by side: two panels of half the width, the map's on the left, the same view of the bed in each.
  l.panel_w = side ? std::floor(0.5f * s.width) : static_cast<float>(s.width);
  // px per m: the framed height down the frame (its width following around camera_x; a box narrower than that
  // is shown once, centred, with blank margins), or the whole box width across a panel.
  l.framed = std::isfinite(s.z_hi) && s.z_hi > s.z_lo;
  l.ppm = l.framed ? (s.height - l.header) / static_cast<float>(s.z_hi - s.z_lo)
                   : l.panel_w / static_cast<float>(box_width);
  const double shown_w = std::min(static_cast<double>(l.panel_w / l.ppm), l.framed ? box_width : 1e300);
  const float px_w = l.framed ? static_cast<float>(shown_w) * l.ppm : l.panel_w;
  const double x0 = l.framed ? (std::isfinite(camera_x) ? camera_x : 0.5 * box_width) - 0.5 * shown_w : 0.0;
  auto panel = [&](float left) {
    return View{{left + std::round(0.5f * (l.panel_w - px_w)), l.header, px_w, s.height - l.header},
                x0,
                l.framed ? x0 + shown_w : box_width,
                s.z_lo,
                s.z_lo + (s.height - l.header) / l.ppm};
  };
  l.bed = panel(side ? l.panel_w : 0.0f);
  l.map = side ? panel(0.0f) : l.bed;
  l.scale_bar_px = static_cast<float>(s.scale_bar_m) * l.ppm;
  return l;
}

namespace {

// The underlay's slice (its own, else the frame's), following the intruder for intruder-relative maps.
void draw_underlay(Canvas& c, const ParticleView& p, const Underlay& u, const View& vm) {
  const int ns = static_cast<int>(u.field->axes[0].size());
  const int k = u.slice >= 0   ? u.slice % ns
                : p.slice >= 0 ? p.slice % ns
                               : static_cast<int>(std::lround(p.phase * ns)) % ns;
  Grid g = map_grid(*u.field, k);
  if (u.mask_from) {
    const std::vector<char> mask = occupied_pixels(*u.mask_from, *u.field, k);
    for (std::size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) g.values[i] = NAN;
  }
  FieldStyle st = u.style;
  if (u.follow_intruder) {
    double origin = u.x_origin;
    for (std::size_t i = 0; i < p.species.size() && !std::isfinite(origin); ++i)
      if (p.species[i] == 1) origin = p.x[i];
    if (std::isfinite(origin)) {
      g.x0 += origin;
      g.x1 += origin;
    }
  }
  st.periodic_x = std::fabs((g.x1 - g.x0) - p.width) < 1e-6 * p.width;
  st.over = kBackground;
  c.draw_field(vm, g, st);
}

// Disks, with copies across the periodic seam for those that straddle it (framed: each disk's image nearest
// the view, and its neighbours where they reach into it); each with its rotation mark when the bed rotates.
void draw_bed_disks(Canvas& c, const ParticleView& p, const MovieStyle& s, const MovieFrameLayout& l) {
  std::vector<Disk> disks;
  disks.reserve(p.x.size() + 64);
  const Colormap& cm = colormap(s.scalar_map);
  const bool by_scalar = s.colour_by_scalar && p.scalar.size() == p.x.size();
  const double span = s.scalar_limits.hi - s.scalar_limits.lo;
  const bool see_through = s.host_alpha < 1;
  const bool marked = p.theta.size() == p.x.size() && !p.x.empty();  // rotating disks carry their angle
  const View& v = l.bed;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const std::uint8_t sp = p.species.empty() ? 0 : p.species[i];
    Rgba col = by_scalar && sp == 0 ? cm.at((p.scalar[i] - s.scalar_limits.lo) / span) : species_colour(sp);
    if (see_through && sp == 0) col = col.with_alpha(s.host_alpha);
    const auto z = static_cast<float>(p.z[i]), r = static_cast<float>(p.radius[i]);
    const double theta = marked ? p.theta[i] : 0.0;
    if (l.framed) {
      const double x0 = v.x0;
      const double xr = x0 + (p.x[i] - x0) - p.width * std::floor((p.x[i] - x0) / p.width);
      for (double xi : {xr - p.width, xr, xr + p.width})
        if (xi + p.radius[i] >= v.x0 && xi - p.radius[i] <= v.x1)
          disks.push_back({static_cast<float>(xi), z, r, col, marked, theta});
      continue;
    }
    const auto x = static_cast<float>(p.x[i]);
    disks.push_back({x, z, r, col, marked, theta});
    if (p.x[i] < p.radius[i]) disks.push_back({x + static_cast<float>(p.width), z, r, col, marked, theta});
    if (p.x[i] > p.width - p.radius[i])
      disks.push_back({x - static_cast<float>(p.width), z, r, col, marked, theta});
  }
  DiskStyle ds;
  ds.edge_px = l.ppm * 2e-3f > 8 ? 1.0f : 0.0f;  // outlines only where disks are big enough to show them
  if (see_through) {
    ds.edge_px = std::max(1.0f, std::min(2.0f, l.ppm * 1.5e-4f));
    ds.edge = Rgba::hex(0x1a1a1a, 0.7f);
  }
  if (!disks.empty()) c.draw_disks(v, disks, ds);
}

// The header's left side: title, time, cycle, the phase dial or bar and ωt/2π. Returns where it ends (px).
float draw_header_left(Overlay& o, const ParticleView& p, const MovieStyle& s, const MovieFrameLayout& l) {
  const float font = l.font, mid = 0.5f * l.header;
  char buf[160];
  std::snprintf(buf, sizeof buf, "t = %.4f s", p.time);
  float x = font;
  if (!s.title.empty()) {
    o.text({x, mid}, font, s.title, kInk, Align::left, VAlign::middle);
    x += o.text_size(font, s.title).x + 1.5f * font;
  }
  o.text({x, mid}, font, buf, kInk, Align::left, VAlign::middle);
  x += o.text_size(font, "t = 00.0000 s").x + 1.2f * font;
  if (p.cycle >= 0) {
    std::snprintf(buf, sizeof buf, "cycle %lld", static_cast<long long>(p.cycle));
    o.text({x, mid}, font, buf, Rgba::hex(0x555555), Align::left, VAlign::middle);
    x += o.text_size(font, "cycle 00000").x + 1.2f * font;
  }
  const float dial_r = 0.38f * l.header;
  if (s.dial) {
    phase_dial(o, {x + dial_r, mid}, dial_r, p.phase, font);
    x += 2 * dial_r + 0.6f * font;
  } else {
    phase_bar(o, {x, mid - 0.35f * font, 8 * font, 0.7f * font}, p.phase);
    x += 8.6f * font;
  }
  std::snprintf(buf, sizeof buf, "ωt/2π = %.2f", p.phase);
  o.text({x, mid}, font, buf, kInk, Align::left, VAlign::middle);
  return x + o.text_size(font, buf).x + font;
}

// The header's right side: the scale bar, then the colour bar of whatever is coloured by value, each left out
// rather than overlapping the left side (from left_end px) on a narrow frame.
void draw_header_right(Canvas& c, const MovieStyle& s, const Underlay* u, const MovieFrameLayout& l,
                       bool by_scalar, float left_end) {
  Overlay& o = c.overlay();
  const float font = l.font, mid = 0.5f * l.header, bar_px = l.scale_bar_px;
  float xr = s.width - font;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g mm", s.scale_bar_m * 1e3);
  o.line({xr - bar_px, mid + 0.3f * font}, {xr, mid + 0.3f * font}, kInk, 3);
  o.line({xr - bar_px, mid}, {xr - bar_px, mid + 0.6f * font}, kInk, 1.5f);
  o.line({xr, mid}, {xr, mid + 0.6f * font}, kInk, 1.5f);
  o.text({xr - 0.5f * bar_px, mid - 0.1f * font}, 0.85f * font, buf, kInk, Align::centre, VAlign::bottom);
  xr -= bar_px + 2 * font;
  std::vector<ColorbarSpec> bars;
  if (by_scalar) bars.push_back({{}, s.scalar_map, s.scalar_limits, s.scalar_label, 0.7f * font});
  if (u && u->field)
    bars.push_back(
        {{}, u->style.colormap, u->style.limits, u->label, 0.7f * font, u->saturated_lo, u->saturated_hi});
  for (ColorbarSpec& cb : bars) {
    const float w = std::round(8 * font);
    if (xr - w < left_end) break;
    cb.px = {std::round(xr - w), std::round(0.3f * font), w, std::round(0.6f * font)};
    colorbar(c, cb);
    xr -= w + 2 * font;
  }
  if (u && u->field && !u->note.empty()) {
    const float nf = 0.8f * font;
    const Vec2f ts = o.text_size(nf, u->note);
    o.rect_filled(
        {s.width - ts.x - 1.0f * font, l.header + 0.25f * font, ts.x + 0.6f * font, ts.y + 0.3f * font},
        Rgba::hex(0xffffff, 0.75f));
    o.text({s.width - 0.7f * font, l.header + 0.4f * font}, nf, u->note, kInk, Align::right, VAlign::top);
  }
}

}  // namespace

io::Image render_movie_frame(Canvas& c, const ParticleView& p, const MovieStyle& s, const Underlay* u,
                             double camera_x) {
  check_movie_size(s.width, s.height);
  if (!(p.width > 0)) throw Error("movie frame: the particle view has no box width");
  const MovieFrameLayout l = movie_frame_layout(s, p.width, camera_x);
  const bool map_only = s.layout == MovieLayout::map, side = s.layout == MovieLayout::side_by_side;
  // The header keeps the clear colour: the GL layers are clipped to the bed below it, and the colorbar's ramp
  // is drawn there through GL, so the header cannot be an overlay rectangle painted afterwards.
  c.begin(s.width, s.height, kBackground);
  Overlay& o = c.overlay();
  const bool has_map = u && u->field;
  if (has_map) draw_underlay(c, p, *u, l.map);
  if (!map_only) draw_bed_disks(c, p, s, l);
  if (has_map && std::isfinite(u->shock_z))
    shock_line(o, l.map, u->shock_z, std::min(1.8f * l.font, 0.25f * l.map.px.h), kInk);
  // The floor, then the header's contents.
  const float fy = l.bed.to_px_y(p.floor_z);
  if (fy < s.height) o.rect_filled({0, fy, static_cast<float>(s.width), s.height - fy}, Rgba::hex(0x5a5a5a));
  o.line({0, fy}, {static_cast<float>(s.width), fy}, kInk, 2);
  o.line({0, l.header - 0.5f}, {static_cast<float>(s.width), l.header - 0.5f}, Rgba::hex(0xb0b0b0), 1);
  if (side) o.line({l.panel_w, l.header}, {l.panel_w, static_cast<float>(s.height)}, kInk, 2);
  const float left_end = draw_header_left(o, p, s, l);
  const bool by_scalar = !map_only && s.colour_by_scalar && p.scalar.size() == p.x.size();
  draw_header_right(c, s, u, l, by_scalar, left_end);
  return c.finish();
}

}  // namespace vb::render

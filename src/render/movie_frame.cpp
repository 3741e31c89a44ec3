#include "render/movie_frame.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "render/field_set.hpp"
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

io::Image render_movie_frame(Canvas& c, const ParticleView& p, const MovieStyle& s, const Underlay* u,
                             double camera_x) {
  check_movie_size(s.width, s.height);
  if (!(p.width > 0)) throw Error("movie frame: the particle view has no box width");
  const float font = std::max(11.0f, std::round(s.height / 40.0f));  // px; readable on small frames too
  const float header = std::round(3.2f * font);
  const bool map_only = s.layout == MovieLayout::map, side = s.layout == MovieLayout::side_by_side;
  // Side by side: two panels of half the width, the map's on the left, the same view of the bed in each.
  const float panel_w = side ? std::floor(0.5f * s.width) : static_cast<float>(s.width);
  // px per m: the framed height down the frame (its width following around camera_x; a box narrower than that
  // is shown once, centred, with blank margins), or the whole box width across a panel.
  const bool framed = std::isfinite(s.z_hi) && s.z_hi > s.z_lo;
  const float ppm = framed ? (s.height - header) / static_cast<float>(s.z_hi - s.z_lo)
                           : panel_w / static_cast<float>(p.width);
  const double shown_w = std::min(static_cast<double>(panel_w / ppm), framed ? p.width : 1e300);
  const float px_w = framed ? static_cast<float>(shown_w) * ppm : panel_w;
  const double x0 = framed ? (std::isfinite(camera_x) ? camera_x : 0.5 * p.width) - 0.5 * shown_w : 0.0;
  auto panel = [&](float left) {
    return View{{left + std::round(0.5f * (panel_w - px_w)), header, px_w, s.height - header},
                x0,
                framed ? x0 + shown_w : p.width,
                s.z_lo,
                s.z_lo + (s.height - header) / ppm};
  };
  const View v = panel(side ? panel_w : 0.0f);  // the particles' panel (or the map's alone)
  const View vm = side ? panel(0.0f) : v;       // the map's panel
  // The header keeps the clear colour: the GL layers are clipped to the bed below it, and the colorbar's ramp
  // is drawn there through GL, so the header cannot be an overlay rectangle painted afterwards.
  c.begin(s.width, s.height, kBackground);
  Overlay& o = c.overlay();

  if (u && u->field) {
    const int ns = static_cast<int>(u->field->axes[0].size());
    const int k = u->slice >= 0  ? u->slice % ns
                  : p.slice >= 0 ? p.slice % ns
                                 : static_cast<int>(std::lround(p.phase * ns)) % ns;
    Grid g = map_grid(*u->field, k);
    FieldStyle st = u->style;
    if (u->follow_intruder) {
      double origin = u->x_origin;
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
  // the view, and its neighbours where they reach into it). None on a map-only frame.
  std::vector<Disk> disks;
  disks.reserve(map_only ? 0 : p.x.size() + 64);
  const Colormap& cm = colormap(s.scalar_map);
  const bool by_scalar = !map_only && s.colour_by_scalar && p.scalar.size() == p.x.size();
  const double span = s.scalar_limits.hi - s.scalar_limits.lo;
  const bool see_through = s.host_alpha < 1;
  for (std::size_t i = 0; i < (map_only ? 0 : p.x.size()); ++i) {
    const std::uint8_t sp = p.species.empty() ? 0 : p.species[i];
    Rgba col = by_scalar && sp == 0 ? cm.at((p.scalar[i] - s.scalar_limits.lo) / span) : species_colour(sp);
    if (see_through && sp == 0) col = col.with_alpha(s.host_alpha);
    const auto z = static_cast<float>(p.z[i]), r = static_cast<float>(p.radius[i]);
    if (framed) {
      const double xr = x0 + (p.x[i] - x0) - p.width * std::floor((p.x[i] - x0) / p.width);
      for (double xi : {xr - p.width, xr, xr + p.width})
        if (xi + p.radius[i] >= v.x0 && xi - p.radius[i] <= v.x1)
          disks.push_back({static_cast<float>(xi), z, r, col});
      continue;
    }
    const auto x = static_cast<float>(p.x[i]);
    disks.push_back({x, z, r, col});
    if (p.x[i] < p.radius[i]) disks.push_back({x + static_cast<float>(p.width), z, r, col});
    if (p.x[i] > p.width - p.radius[i]) disks.push_back({x - static_cast<float>(p.width), z, r, col});
  }
  DiskStyle ds;
  ds.edge_px = ppm * 2e-3f > 8 ? 1.0f : 0.0f;  // outlines only where disks are big enough to show them
  if (see_through) {
    ds.edge_px = std::max(1.0f, std::min(2.0f, ppm * 1.5e-4f));
    ds.edge = Rgba::hex(0x1a1a1a, 0.7f);
  }
  if (!disks.empty()) c.draw_disks(v, disks, ds);
  if (u && u->field && std::isfinite(u->shock_z))
    shock_line(o, vm, u->shock_z, std::min(1.8f * font, 0.25f * vm.px.h), kInk);

  // The floor, then the header's contents.
  const float fy = v.to_px_y(p.floor_z);
  if (fy < s.height) o.rect_filled({0, fy, static_cast<float>(s.width), s.height - fy}, Rgba::hex(0x5a5a5a));
  o.line({0, fy}, {static_cast<float>(s.width), fy}, kInk, 2);
  o.line({0, header - 0.5f}, {static_cast<float>(s.width), header - 0.5f}, Rgba::hex(0xb0b0b0), 1);
  if (side) o.line({panel_w, header}, {panel_w, static_cast<float>(s.height)}, kInk, 2);
  const float mid = 0.5f * header;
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
  const float dial_r = 0.38f * header;
  if (s.dial) {
    phase_dial(o, {x + dial_r, mid}, dial_r, p.phase, font);
    x += 2 * dial_r + 0.6f * font;
  } else {
    phase_bar(o, {x, mid - 0.35f * font, 8 * font, 0.7f * font}, p.phase);
    x += 8.6f * font;
  }
  std::snprintf(buf, sizeof buf, "ωt/2π = %.2f", p.phase);
  o.text({x, mid}, font, buf, kInk, Align::left, VAlign::middle);
  x += o.text_size(font, buf).x + font;  // where the left-hand items end

  // Right side: scale bar, then the colorbar of whatever is coloured by value.
  float xr = s.width - font;
  const float bar_px = static_cast<float>(s.scale_bar_m) * ppm;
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
    if (xr - w < x) break;  // no room on a narrow frame: the colour scale is left out rather than overlapped
    cb.px = {std::round(xr - w), std::round(0.3f * font), w, std::round(0.6f * font)};
    colorbar(c, cb);
    xr -= w + 2 * font;
  }
  if (u && u->field && !u->note.empty()) {
    const float nf = 0.8f * font;
    const Vec2f ts = o.text_size(nf, u->note);
    o.rect_filled(
        {s.width - ts.x - 1.0f * font, header + 0.25f * font, ts.x + 0.6f * font, ts.y + 0.3f * font},
        Rgba::hex(0xffffff, 0.75f));
    o.text({s.width - 0.7f * font, header + 0.4f * font}, nf, u->note, kInk, Align::right, VAlign::top);
  }
  return c.finish();
}

}  // namespace vb::render

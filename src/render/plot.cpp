#include "render/plot.hpp"

#include <algorithm>
#include <cmath>

#include "core/format.hpp"

namespace vb::render {
namespace {

const Rgba kInk = Rgba::hex(0x1a1a1a);
const Rgba kGrey = Rgba::hex(0x8c8c8c);

float map_x(const AxesSpec& s, double x) {
  return s.px.x + static_cast<float>((x - s.x0) / (s.x1 - s.x0)) * s.px.w;
}
float map_y(const AxesSpec& s, double y) {
  return s.px.bottom() - static_cast<float>((y - s.y0) / (s.y1 - s.y0)) * s.px.h;
}

void draw_band(Overlay& o, const AxesSpec& s, const Curve& c) {
  const Rgba fill = c.colour.with_alpha(0.2f);
  for (std::size_t i = 0; i + 1 < c.x.size(); ++i) {
    if (!std::isfinite(c.y[i] + c.y[i + 1] + c.err[i] + c.err[i + 1])) continue;
    const Vec2f q[4] = {{map_x(s, c.x[i]), map_y(s, c.y[i] + c.err[i])},
                        {map_x(s, c.x[i + 1]), map_y(s, c.y[i + 1] + c.err[i + 1])},
                        {map_x(s, c.x[i + 1]), map_y(s, c.y[i + 1] - c.err[i + 1])},
                        {map_x(s, c.x[i]), map_y(s, c.y[i] - c.err[i])}};
    o.convex_filled_sharp(q, fill);
  }
}

void draw_curve(Overlay& o, const AxesSpec& s, const Curve& c) {
  // Split at non-finite points, so a missing value leaves a gap instead of a wrong line.
  std::vector<Vec2f> run;
  auto flush = [&] {
    if (c.dashed)
      o.dashed_polyline(run, c.colour, c.width, 4 * c.width + 3, 2.5f * c.width + 1);
    else
      o.polyline(run, c.colour, c.width);
    run.clear();
  };
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (!std::isfinite(c.y[i])) {
      flush();
      continue;
    }
    run.push_back({map_x(s, c.x[i]), map_y(s, c.y[i])});
    if (c.markers) o.circle_filled(run.back(), c.width + 1.5f, c.colour);
  }
  flush();
}

void draw_legend(Overlay& o, const AxesSpec& s, std::span<const Curve> curves) {
  const Vec2f size = legend_size(o, curves, s.font);
  if (size.x <= 0) return;
  const Rect box = corner_box(s.px, s.legend_corner, size, 0.5f * s.font);
  o.rect_filled(box, Rgba::hex(0xffffff, 0.85f));
  o.rect(box, Rgba::hex(0xb0b0b0), 1);
  const float line = 2.2f * s.font, row = 1.35f * s.font, pad = 0.5f * s.font;
  float y = box.y + pad + 0.5f * row;
  for (const Curve& c : curves) {
    if (c.label.empty()) continue;
    const Vec2f a{box.x + pad, y}, b{box.x + pad + line, y};
    const Vec2f seg[2] = {a, b};
    if (c.err.size() == c.y.size())
      o.rect_filled({a.x, y - 0.35f * s.font, line, 0.7f * s.font}, c.colour.with_alpha(0.2f));
    c.dashed ? o.dashed_polyline(seg, c.colour, c.width, 4 * c.width + 3, 2.5f * c.width + 1)
             : o.polyline(seg, c.colour, c.width);
    o.text({b.x + pad, y}, s.font, c.label, kInk, Align::left, VAlign::middle);
    y += row;
  }
}

}  // namespace

Vec2f legend_size(const Overlay& o, std::span<const Curve> curves, float font) {
  float w = 0;
  int n = 0;
  for (const Curve& c : curves)
    if (!c.label.empty()) {
      w = std::max(w, o.text_size(font, c.label).x);
      ++n;
    }
  if (n == 0) return {0, 0};
  return {w + 3.7f * font, n * 1.35f * font + font};
}

Rect corner_box(const Rect& a, Corner c, Vec2f size, float margin) {
  const bool right = c == Corner::top_right || c == Corner::bottom_right;
  const bool bottom = c == Corner::bottom_left || c == Corner::bottom_right;
  return {right ? a.right() - margin - size.x : a.x + margin,
          bottom ? a.bottom() - margin - size.y : a.y + margin, size.x, size.y};
}

Corner emptiest_corner(const AxesSpec& s, std::span<const Curve> curves, Vec2f size, float margin,
                       std::span<const Corner> order) {
  Corner best = order.empty() ? Corner::top_right : order[0];
  long best_hits = -1;
  for (Corner c : order) {
    const Rect b = corner_box(s.px, c, size, margin);
    long hits = 0;
    for (const Curve& cv : curves)
      for (std::size_t i = 0; i + 1 < cv.x.size(); ++i)
        for (int k = 0; k < 8; ++k) {  // points along each segment, with the band's edges
          const double f = k / 8.0;
          const double x = cv.x[i] + f * (cv.x[i + 1] - cv.x[i]), y = cv.y[i] + f * (cv.y[i + 1] - cv.y[i]);
          const double e = cv.err.size() == cv.y.size() ? cv.err[i] + f * (cv.err[i + 1] - cv.err[i]) : 0;
          for (double yy : {y - e, y, y + e}) {
            const float px = map_x(s, x), py = map_y(s, yy);
            hits += px >= b.x && px <= b.right() && py >= b.y && py <= b.bottom();
          }
        }
    if (best_hits < 0 || hits < best_hits) {
      best_hits = hits;
      best = c;
    }
  }
  return best;
}

void place_legend(const Overlay& o, AxesSpec& spec, std::span<const Curve> curves, float font,
                  std::span<const Corner> order) {
  const Vec2f leg = legend_size(o, curves, font);
  spec.legend_corner = emptiest_corner(spec, curves, leg, 0.5f * font, order);
  make_room(spec, curves, spec.legend_corner, leg, 0.5f * font);
}

bool make_room(AxesSpec& s, std::span<const Curve> curves, Corner c, Vec2f size, float margin) {
  const Rect b = corner_box(s.px, c, size, margin);
  const bool bottom = c == Corner::bottom_left || c == Corner::bottom_right;
  // The box's x extent in data units; the data's reach into it (highest top for a top box, lowest bottom
  // else).
  const double xa = s.x0 + (b.x - s.px.x) / s.px.w * (s.x1 - s.x0);
  const double xb = s.x0 + (b.right() - s.px.x) / s.px.w * (s.x1 - s.x0);
  double reach = bottom ? INFINITY : -INFINITY;
  for (const Curve& cv : curves)
    for (std::size_t i = 0; i < cv.x.size(); ++i) {
      if (!(cv.x[i] >= xa && cv.x[i] <= xb) || !std::isfinite(cv.y[i])) continue;
      const double e = cv.err.size() == cv.y.size() && std::isfinite(cv.err[i]) ? cv.err[i] : 0;
      reach = bottom ? std::min(reach, cv.y[i] - e) : std::max(reach, cv.y[i] + e);
    }
  if (!std::isfinite(reach)) return false;
  // f: the share of the plot's height the box and its margin take from its edge. The data must end that far
  // from the edge, with a further 2 % of the span between them.
  const double f = std::min(0.8, (b.h + 2.0 * margin) / s.px.h + 0.02);
  if (!bottom) {
    const double need = (reach - f * s.y0) / (1.0 - f);
    if (need <= s.y1) return false;
    s.y1 = need;
  } else {
    const double need = (reach - f * s.y1) / (1.0 - f);
    if (need >= s.y0) return false;
    s.y0 = need;
  }
  return true;
}

std::pair<double, double> curves_y_range(std::span<const Curve> curves, double pad, bool include_zero) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Curve& c : curves)
    for (std::size_t i = 0; i < c.y.size(); ++i) {
      const double e = c.err.size() == c.y.size() && std::isfinite(c.err[i]) ? c.err[i] : 0;
      if (!std::isfinite(c.y[i])) continue;
      lo = std::min(lo, c.y[i] - e);
      hi = std::max(hi, c.y[i] + e);
    }
  if (include_zero) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  if (!(hi > lo)) return {lo - 1, lo + 1};
  const double p = pad * (hi - lo);
  return {lo - p, hi + p};
}

void draw_axes(Overlay& o, const AxesSpec& s, std::span<const Curve> curves) {
  if (s.background) o.rect_filled(s.px, Rgba::hex(0xffffff));
  int xd = 0, yd = 0;
  std::vector<double> xt = s.xticks.empty() ? nice_ticks(s.x0, s.x1, 5, &xd) : s.xticks;
  std::vector<double> yt = s.yticks.empty() ? nice_ticks(s.y0, s.y1, 5, &yd) : s.yticks;
  if (s.xdecimals >= 0) xd = s.xdecimals;
  if (s.ydecimals >= 0) yd = s.ydecimals;
  if (s.zero_line && s.y0 < 0 && s.y1 > 0) {
    const float y0 = map_y(s, 0);
    const Vec2f z[2] = {{s.px.x, y0}, {s.px.right(), y0}};
    o.dashed_polyline(z, kGrey, 1, 2, 3);
  }
  o.push_clip(s.px.inset(-1));
  for (const Curve& c : curves)
    if (c.err.size() == c.y.size()) draw_band(o, s, c);
  for (const Curve& c : curves) draw_curve(o, s, c);
  o.pop_clip();
  o.rect(s.px.inset(-1), kInk, 1);
  const float tick = 0.4f * s.font;
  float label_w = 0;
  for (double t : xt) {
    const float x = std::round(map_x(s, t)) + 0.5f;
    o.line({x, s.px.bottom()}, {x, s.px.bottom() - tick}, kInk, 1);
    o.text({x, s.px.bottom() + 0.3f * s.font}, s.font, format_decimals(t, xd), kInk, Align::centre);
  }
  for (double t : yt) {
    const float y = std::round(map_y(s, t)) + 0.5f;
    o.line({s.px.x, y}, {s.px.x + tick, y}, kInk, 1);
    const std::string l = format_decimals(t, yd);
    label_w = std::max(label_w, o.text_size(s.font, l).x);
    o.text({s.px.x - 0.4f * s.font, y}, s.font, l, kInk, Align::right, VAlign::middle);
  }
  const float big = 1.1f * s.font;
  if (!s.xlabel.empty())
    o.text({s.px.centre().x, s.px.bottom() + 1.6f * s.font}, big, s.xlabel, kInk, Align::centre);
  if (!s.ylabel.empty())
    o.text_vertical({s.px.x - label_w - 0.6f * s.font - 0.6f * big, s.px.centre().y}, big, s.ylabel, kInk);
  if (!s.title.empty())
    o.text({s.px.x, s.px.y - 0.35f * s.font}, big, s.title, kInk, Align::left, VAlign::bottom);
  if (s.legend) draw_legend(o, s, curves);
}

}  // namespace vb::render

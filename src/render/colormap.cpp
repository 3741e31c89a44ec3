#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace vb::render {
namespace {

// CIE Lab (D65) and sRGB conversions, for the maps built here rather than tabulated.
struct Lab {
  double l, a, b;
};
constexpr double kWhite[3] = {0.95047, 1.0, 1.08883};

double to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}
double lab_f(double t) {
  return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116;
}
double lab_finv(double t) {
  return t * t * t > 216.0 / 24389 ? t * t * t : (116 * t - 16) * 27 / 24389;
}

Lab srgb_to_lab(const std::array<double, 3>& c) {
  const double r = to_linear(c[0]), g = to_linear(c[1]), b = to_linear(c[2]);
  const double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  const double fx = lab_f(x / kWhite[0]), fy = lab_f(y / kWhite[1]), fz = lab_f(z / kWhite[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

std::array<float, 3> lab_to_srgb(const Lab& c) {
  const double fy = (c.l + 16) / 116, fx = fy + c.a / 500, fz = fy - c.b / 200;
  const double x = kWhite[0] * lab_finv(fx), y = kWhite[1] * lab_finv(fy), z = kWhite[2] * lab_finv(fz);
  const double r = 3.2404542 * x - 1.5371385 * y - 0.4985314 * z;
  const double g = -0.9692660 * x + 1.8760108 * y + 0.0415560 * z;
  const double b = 0.0556434 * x - 0.2040259 * y + 1.0572252 * z;
  return {static_cast<float>(to_srgb(r)), static_cast<float>(to_srgb(g)), static_cast<float>(to_srgb(b))};
}

// Moreland (2009), "Diverging Color Maps for Scientific Visualization": interpolate in Msh (polar Lab)
// through an unsaturated white point, adjusting the hue near it so the two halves stay distinct.
struct Msh {
  double m, s, h;
};
Msh to_msh(const Lab& c) {
  const double m = std::sqrt(c.l * c.l + c.a * c.a + c.b * c.b);
  return {m, m > 0 ? std::acos(c.l / m) : 0, std::atan2(c.b, c.a)};
}
Lab from_msh(const Msh& c) {
  return {c.m * std::cos(c.s), c.m * std::sin(c.s) * std::cos(c.h), c.m * std::sin(c.s) * std::sin(c.h)};
}
double adjust_hue(const Msh& sat, double m_unsat) {
  if (sat.m >= m_unsat) return sat.h;
  const double spin = sat.s * std::sqrt(m_unsat * m_unsat - sat.m * sat.m) / (sat.m * std::sin(sat.s));
  return sat.h > -M_PI / 3 ? sat.h + spin : sat.h - spin;
}
std::array<float, 3> diverging(const Msh& lo, const Msh& hi, double t) {
  Msh a = lo, b = hi;
  const double mid = std::max({a.m, b.m, 88.0});
  if (t < 0.5) {
    b = {mid, 0, 0};
    t *= 2;
  } else {
    a = {mid, 0, 0};
    t = 2 * t - 1;
  }
  if (a.s < 0.05 && b.s > 0.05) a.h = adjust_hue(b, a.m);
  if (b.s < 0.05 && a.s > 0.05) b.h = adjust_hue(a, b.m);
  return lab_to_srgb(from_msh({(1 - t) * a.m + t * b.m, (1 - t) * a.s + t * b.s, (1 - t) * a.h + t * b.h}));
}

Colormap make(ColormapId id) {
  Colormap c{id, "", false, {}};
  switch (id) {
    case ColormapId::viridis:
      c.name = "viridis";
      for (int i = 0; i < 256; ++i)
        c.table[i] = {detail::kViridis[i][0], detail::kViridis[i][1], detail::kViridis[i][2]};
      break;
    case ColormapId::coolwarm: {
      c.name = "coolwarm";
      c.diverging = true;
      const Msh blue = to_msh(srgb_to_lab({0.230, 0.299, 0.754})),
                red = to_msh(srgb_to_lab({0.706, 0.016, 0.150}));
      for (int i = 0; i < 256; ++i) c.table[i] = diverging(blue, red, i / 255.0);
      break;
    }
    case ColormapId::gray:
      c.name = "gray";
      for (int i = 0; i < 256; ++i) c.table[i] = lab_to_srgb({100.0 * i / 255, 0, 0});
      break;
  }
  return c;
}

}  // namespace

Rgba Colormap::at(double t) const {
  if (!(t >= 0)) t = 0;  // NaN too
  if (t > 1) t = 1;
  const double u = t * 255;
  const int i = std::min(254, static_cast<int>(u));
  const float f = static_cast<float>(u - i);
  const auto& a = table[i];
  const auto& b = table[i + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), 1};
}

std::vector<unsigned char> Colormap::rgba8() const {
  std::vector<unsigned char> out(256 * 4);
  for (int i = 0; i < 256; ++i) {
    for (int k = 0; k < 3; ++k)
      out[4 * i + k] = static_cast<unsigned char>(std::lround(table[i][k] * 255.0f));
    out[4 * i + 3] = 255;
  }
  return out;
}

const Colormap& colormap(ColormapId id) {
  static const Colormap maps[] = {make(ColormapId::viridis), make(ColormapId::coolwarm),
                                  make(ColormapId::gray)};
  return maps[static_cast<int>(id)];
}

std::vector<std::string> colormap_names() {
  return {"viridis", "coolwarm", "gray"};
}

ColormapId colormap_by_name(const std::string& name) {
  if (name == "viridis") return ColormapId::viridis;
  if (name == "coolwarm" || name == "diverging") return ColormapId::coolwarm;
  if (name == "gray" || name == "grey") return ColormapId::gray;
  throw Error("unknown colormap '" + name +
              "': choose viridis (sequential), coolwarm (diverging, centred on zero) "
              "or gray (greyscale-safe)");
}

Limits map_limits(ColormapId map, const std::vector<double>& shown, std::optional<double> limit) {
  const bool diverging = colormap(map).diverging;
  if (limit && diverging) return {-std::fabs(*limit), std::fabs(*limit)};
  const Limits lim = diverging ? symmetric_limits(shown) : sequential_limits(shown);
  return limit ? Limits{lim.lo, *limit} : lim;
}

double nice_ceil(double x) {
  if (!(x > 0) || !std::isfinite(x)) return 1;
  const double e = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (m * e >= x * (1 - 1e-12)) return m * e;
  return 10 * e;
}

namespace {
// The q-quantile of the finite values (nearest rank); NaN when there are none.
double quantile_of(std::vector<double> v, double q) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}
}  // namespace

Limits symmetric_limits(const std::vector<double>& values, double quantile) {
  std::vector<double> a(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) a[i] = std::fabs(values[i]);
  const double l = nice_ceil(quantile_of(std::move(a), quantile));
  return {-l, l};
}

Limits sequential_limits(const std::vector<double>& values, double quantile) {
  const double lo = quantile_of(values, 0.0), hi = quantile_of(values, quantile);
  if (!std::isfinite(lo)) return {0, 1};
  if (lo >= 0) return {0, nice_ceil(hi)};
  const double qlo = quantile_of(values, 1 - quantile);
  return hi > qlo ? Limits{qlo, hi} : Limits{qlo, qlo + 1};
}

}  // namespace vb::render

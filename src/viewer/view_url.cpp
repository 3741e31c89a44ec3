#include "viewer/view_url.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "render/colormap.hpp"
#include "render/field_set.hpp"

namespace vb::viewer {
namespace {

const char* kKeys = "field, slice, x, z, w, cmap, lo, hi, smooth, panel, plot";

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v == 0 ? 0.0 : v);
  return b;
}

[[noreturn]] void bad(const std::string& key, const std::string& value, const std::string& why) {
  throw Error("the address's " + key + "=" + value + " " + why);
}

double finite_value(const std::string& key, const std::string& value) {
  char* end = nullptr;
  const double d = value.empty() || value.size() > 32 ? NAN : std::strtod(value.c_str(), &end);
  if (!std::isfinite(d) || end != value.c_str() + value.size()) bad(key, value, "is not a finite number");
  return d;
}

int integer_value(const std::string& key, const std::string& value, int lo, int hi) {
  const double d = finite_value(key, value);
  if (d != std::floor(d) || d < lo || d > hi)
    bad(key, value, "must be an integer " + std::to_string(lo) + "–" + std::to_string(hi));
  return static_cast<int>(d);
}

bool switch_value(const std::string& key, const std::string& value) {
  if (value == "1" || value == "true") return true;
  if (value == "0" || value == "false") return false;
  bad(key, value, "must be 0 or 1");
}

// The field `name` into the view; it must be a map `fs` has (any map name without fields yet).
void set_field(ViewState& v, const std::string& name, const render::FieldSet* fs) {
  const fields::MapName m = fields::parse_map(name);
  if (!m.known || (m.intruders == 2 && m.bin < 0))
    bad("field", name, "is not a map name (n0, dn1, dk2_b3, …)");
  if (fs && !fs->find(name)) {
    std::string maps;
    for (const auto& n : fs->names())
      if (fields::parse_map(n).known) maps += (maps.empty() ? "" : ", ") + n;
    bad("field", name, "is not in " + fs->source() + " (it has " + maps + ")");
  }
  v.quantity = fields::map_quantity(m);
  v.intruders = m.intruders;
  if (m.intruders == 2) v.bin = m.bin;
}

}  // namespace

std::string view_query(const UrlView& u) {
  const ViewState& v = u.view;
  std::string q = "field=" + v.field_name() + "&slice=" + std::to_string(v.slice);
  if (v.camera_width > 0)
    q += "&x=" + number_text(v.camera_x * 1e3) + "&z=" + number_text(v.camera_z * 1e3) +
         "&w=" + number_text(v.camera_width * 1e3);
  else
    q += "&w=0";
  q += "&cmap=" + v.colormap;
  if (!v.auto_limits) q += "&lo=" + number_text(v.limit_lo) + "&hi=" + number_text(v.limit_hi);
  q += std::string("&smooth=") + (v.smooth ? "1" : "0") + "&panel=" + (u.panel ? "1" : "0") +
       "&plot=" + (u.plot ? "1" : "0");
  return q;
}

void apply_view_query(UrlView& u, const QueryPairs& query, const render::FieldSet* fs) {
  ViewState& v = u.view;
  bool camera = false;
  std::optional<double> lo, hi;
  for (const auto& [key, value] : query) {
    if (key == "field") {
      set_field(v, value, fs);
    } else if (key == "slice") {
      v.slice = integer_value(key, value, 0, 1000000);
    } else if (key == "x" || key == "z" || key == "w") {
      const double mm = finite_value(key, value);
      if (key == "w" && mm < 0) bad(key, value, "must be ≥ 0 (0 fits the field)");
      (key == "x" ? v.camera_x : key == "z" ? v.camera_z : v.camera_width) = mm * 1e-3;
      camera = true;
    } else if (key == "cmap") {
      if (value != "auto") render::colormap_by_name(value);  // throws listing the names
      v.colormap = value;
    } else if (key == "lo" || key == "hi") {
      (key == "lo" ? lo : hi) = finite_value(key, value);
    } else if (key == "smooth" || key == "panel" || key == "plot") {
      (key == "smooth" ? v.smooth : key == "panel" ? u.panel : u.plot) = switch_value(key, value);
    } else {
      bad(key, value, std::string("is not a view key (the address may hold ") + kKeys + ")");
    }
  }
  if (lo.has_value() != hi.has_value()) bad(lo ? "lo" : "hi", "", "needs its partner: give both lo and hi");
  if (lo) {
    if (!(*hi > *lo)) bad("hi", number_text(*hi), "must be above lo=" + number_text(*lo));
    v.auto_limits = false;
    v.limit_lo = *lo;
    v.limit_hi = *hi;
  }
  // An address that names the field is a whole view: what it leaves out is the default (fit, automatic).
  if (std::any_of(query.begin(), query.end(), [](const auto& p) { return p.first == "field"; })) {
    if (!camera) v.camera_width = 0;
    if (!lo) v.auto_limits = true;
  }
  if (fs) {
    const Available a = available(*fs, v);
    if (a.slices > 0 && v.slice >= a.slices)
      bad("slice", std::to_string(v.slice), "is past the field's last slice " + std::to_string(a.slices - 1));
  }
}

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned v = static_cast<unsigned>(bytes[i]) << 16;
    if (n > 1) v |= static_cast<unsigned>(bytes[i + 1]) << 8;
    if (n > 2) v |= bytes[i + 2];
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string page_with_frame(const std::string& html, const std::vector<unsigned char>& png, int width,
                            int height, std::uint64_t seq) {
  std::string page = html;
  const std::string marker = "data-first-frame";
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) return page;
  page.replace(at, marker.size(),
               "src=\"data:image/png;base64," + base64(png) + "\" width=\"" + std::to_string(width) +
                   "\" height=\"" + std::to_string(height) + "\" data-seq=\"" + std::to_string(seq) + "\"");
  const std::string connecting = "connecting…";
  if (const std::size_t c = page.find(connecting); c != std::string::npos)
    page.replace(c, connecting.size(), "frame " + std::to_string(seq));
  return page;
}

}  // namespace vb::viewer

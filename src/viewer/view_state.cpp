#include "viewer/view_state.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "keys/keys.hpp"
#include "render/colormap.hpp"
#include "render/field_set.hpp"

namespace vb::viewer {
namespace {

const std::vector<std::string>& kQuantities = fields::quantities();

// A map the viewer can show: a known [d]{n,k,p}{0,1,2}[_bK] name with three axes.
bool is_map(const Field& f) {
  const fields::MapName k = fields::parse_map(f.name);
  return k.known && f.axes.size() == 3 && (k.intruders < 2 || k.bin >= 0);
}

}  // namespace

std::string ViewState::field_name() const {
  return fields::map_name(quantity, intruders, intruders == 2 ? bin : -1);
}

Available available(const render::FieldSet& fs, const ViewState& v) {
  Available a;
  std::set<int> frames, bins;
  std::set<std::string> qs;
  for (const auto& name : fs.names()) {
    const Field* f = fs.find(name);
    if (!f || !is_map(*f)) continue;
    const fields::MapName k = fields::parse_map(name);
    frames.insert(k.intruders);
    if (k.intruders != v.intruders) continue;
    if (k.intruders == 2) bins.insert(k.bin);
    if (k.intruders < 2 || k.bin == v.bin) qs.insert(fields::map_quantity(k));
  }
  for (const auto& q : kQuantities)
    if (qs.count(q)) a.quantities.push_back(q);
  a.frames.assign(frames.begin(), frames.end());
  a.bins.assign(bins.begin(), bins.end());
  if (const Field* f = fs.find(v.field_name()); f && is_map(*f))
    a.slices = static_cast<int>(f->axes[0].size());
  return a;
}

bool settle_on_field(const render::FieldSet& fs, ViewState& v) {
  Available a = available(fs, v);
  if (a.frames.empty()) return false;
  if (std::find(a.frames.begin(), a.frames.end(), v.intruders) == a.frames.end()) {
    // The richest frame there is: intruder frames hold the Δ maps.
    v.intruders = a.frames.back();
    a = available(fs, v);
  }
  if (v.intruders == 2 && std::find(a.bins.begin(), a.bins.end(), v.bin) == a.bins.end()) {
    // The bin nearest the one asked for.
    int best = a.bins.front();
    for (int b : a.bins)
      if (std::abs(b - v.bin) < std::abs(best - v.bin)) best = b;
    v.bin = best;
    a = available(fs, v);
  }
  if (std::find(a.quantities.begin(), a.quantities.end(), v.quantity) == a.quantities.end()) {
    v.quantity = a.quantities.empty() ? "n" : a.quantities.front();
    a = available(fs, v);
  }
  if (a.slices > 0) v.slice = ((v.slice % a.slices) + a.slices) % a.slices;
  return a.slices > 0;
}

namespace {

// A finite number (a camera position, a colour limit).
keys::Key<ViewState> finite(std::string sec, std::string key, double ViewState::*m, std::string unit,
                            std::string doc) {
  keys::Key<ViewState> k{sec, key, unit, "finite", doc, {}, {}, false};
  k.read = [m](ViewState& v, const toml::node& n, const std::string& w) {
    const double x = keys::read_number(n, w);
    if (!std::isfinite(x)) keys::bad(w, "must be a finite number");
    v.*m = x;
  };
  k.write = [m, key](const ViewState& v, toml::table& t) { t.insert(key, v.*m); };
  return k;
}

// view.toml's keys, in the order it is written.
const std::vector<keys::Key<ViewState>>& view_keys() {
  using V = ViewState;
  static const std::vector<keys::Key<V>> k = {
      keys::text<V>("field", "quantity", &V::quantity, kQuantities, "", fields::quantity_list(), false),
      keys::integer<V>("field", "intruders", &V::intruders, 0, 2, "", "frame: 0 (lab), 1, 2", false),
      keys::integer<V>("field", "bin", &V::bin, 0, 1000000, "", "separation bin of two-intruder maps", false),
      keys::integer<V>("field", "slice", &V::slice, 0, 1000000, "", "phase slice k", false),
      keys::text<V>("color", "map", &V::colormap, {}, "", "auto, viridis, coolwarm, gray", false),
      keys::boolean<V>("color", "auto_limits", &V::auto_limits, "limits from every slice of the field",
                       false),
      finite("color", "lo", &V::limit_lo, "", "lower colour limit"),
      finite("color", "hi", &V::limit_hi, "", "upper colour limit"),
      keys::boolean<V>("color", "smooth", &V::smooth, "bilinear between pixel centres", false),
      keys::boolean<V>("layers", "field", &V::show_field, "the map", false),
      keys::boolean<V>("layers", "disks", &V::show_disks, "the intruders (or a live bed's particles)", false),
      keys::boolean<V>("layers", "arrows", &V::show_arrows, "the shock-front arrow", false),
      finite("camera", "x", &V::camera_x, "m", "centre of the view"),
      finite("camera", "z", &V::camera_z, "m", "centre of the view"),
      finite("camera", "width", &V::camera_width, "m", "width shown; 0 fits the field"),
      keys::integer<V>("image", "width", &V::width, 64, kMaxViewSide, "px", "image width", false),
      keys::integer<V>("image", "height", &V::height, 64, kMaxViewSide, "px", "image height", false),
  };
  return k;
}

const std::vector<std::string>& view_sections() {
  static const std::vector<std::string> s = {"field", "color", "layers", "camera", "image"};
  return s;
}

}  // namespace

std::string view_to_toml(const ViewState& v) {
  std::ostringstream o;
  o << "# vibrobed view: replay with `vibrobed render DIR --view THIS_FILE`\n";
  std::string section;
  for (const auto& k : view_keys()) {
    if (k.section != section) {
      o << (section.empty() ? "" : "\n") << "[" << k.section << "]\n";
      section = k.section;
    }
    toml::table t;
    k.write(v, t);
    o << k.key << " = " << keys::toml_text(*t.get(k.key)) << "  # " << k.doc
      << (k.unit.empty() ? "" : " (" + k.unit + ")") << "\n";
  }
  return o.str();
}

ViewState view_from_toml(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ":" << e.source().begin.line << ": not valid TOML: " << e.description();
    throw Error(o.str());
  }
  ViewState v;
  for (const auto& [sec, node] : root) {
    const std::string s(sec.str());
    const auto& secs = view_sections();
    if (std::find(secs.begin(), secs.end(), s) == secs.end() || !node.is_table())
      throw Error(source + ": unknown section [" + s +
                  "]; a view has [field], [color], [layers], [camera], [image]");
    keys::read_table(
        v, *node.as_table(), view_keys(), s,
        [&](const std::string& key, const toml::node&) { return source + ": " + s + "." + key; },
        [&](const std::string& key, const toml::node&, const std::string& near) {
          std::string allowed;
          for (const auto& k : view_keys())
            if (k.section == s) allowed += (allowed.empty() ? "" : ", ") + k.key;
          return source + ": unknown key " + s + "." + key +
                 (near.empty() ? "" : "; did you mean " + s + "." + near + "?") + " (allowed: " + allowed +
                 ")";
        });
  }
  if (v.colormap != "auto") render::colormap_by_name(v.colormap);  // throws listing the names
  if (!v.auto_limits && !(v.limit_hi > v.limit_lo)) throw Error(source + ": color.hi must be above color.lo");
  if (v.camera_width < 0) throw Error(source + ": camera.width must be ≥ 0 (0 fits the field)");
  return v;
}

ViewState read_view(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read the view file " + path + ": give the view.toml that Save view wrote");
  std::ostringstream s;
  s << in.rdbuf();
  return view_from_toml(s.str(), path);
}

}  // namespace vb::viewer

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
    if (k.intruders < 2 || k.bin == v.bin) qs.insert((k.delta ? "d" : "") + std::string(1, k.quantity));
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

std::string view_to_toml(const ViewState& v) {
  std::ostringstream o;
  o.precision(17);
  auto b = [](bool x) { return x ? "true" : "false"; };
  o << "# vibrobed view: replay with `vibrobed render DIR --view THIS_FILE`\n"
    << "[field]\nquantity = \"" << v.quantity << "\"  # n, k, p, dn, dk\nintruders = " << v.intruders
    << "  # frame: 0 (lab), 1, 2\nbin = " << v.bin
    << "  # separation bin of two-intruder maps\nslice = " << v.slice << "\n\n[color]\nmap = \"" << v.colormap
    << "\"  # auto, viridis, coolwarm, gray\nauto_limits = " << b(v.auto_limits) << "\nlo = " << v.limit_lo
    << "\nhi = " << v.limit_hi << "\nsmooth = " << b(v.smooth) << "\n\n[layers]\nfield = " << b(v.show_field)
    << "\ndisks = " << b(v.show_disks) << "\narrows = " << b(v.show_arrows)
    << "\n\n[camera]  # m; width 0 fits the field\nx = " << v.camera_x << "\nz = " << v.camera_z
    << "\nwidth = " << v.camera_width << "\n\n[image]  # px\nwidth = " << v.width << "\nheight = " << v.height
    << "\n";
  return o.str();
}

namespace {

class Reader {
 public:
  Reader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {
    static const std::map<std::string, std::set<std::string>> kKeys = {
        {"field", {"quantity", "intruders", "bin", "slice"}},
        {"color", {"map", "auto_limits", "lo", "hi", "smooth"}},
        {"layers", {"field", "disks", "arrows"}},
        {"camera", {"x", "z", "width"}},
        {"image", {"width", "height"}}};
    for (const auto& [sec, node] : root) {
      const std::string s(sec.str());
      const auto it = kKeys.find(s);
      if (it == kKeys.end() || !node.is_table())
        throw Error(source_ + ": unknown section [" + s +
                    "]; a view has [field], [color], [layers], [camera], " + "[image]");
      for (const auto& [key, _] : *node.as_table())
        if (!it->second.count(std::string(key.str()))) {
          std::string allowed;
          for (const auto& k : it->second) allowed += (allowed.empty() ? "" : ", ") + k;
          throw Error(source_ + ": unknown key " + s + "." + std::string(key.str()) +
                      " (allowed: " + allowed + ")");
        }
    }
  }
  template <class T>
  void get(const char* sec, const char* key, T& out) const {
    const toml::node* n = root_.at_path(std::string(sec) + "." + key).node();
    if (!n) return;  // absent: the default
    if constexpr (std::is_same_v<T, bool>) {
      if (!n->is_boolean()) fail(sec, key, "true or false");
      out = n->as_boolean()->get();
    } else if constexpr (std::is_same_v<T, int>) {
      if (!n->is_integer()) fail(sec, key, "an integer");
      const std::int64_t v = n->as_integer()->get();
      if (v < -1000000 || v > 1000000) fail(sec, key, "an integer of reasonable size");
      out = static_cast<int>(v);
    } else if constexpr (std::is_same_v<T, double>) {
      if (!n->is_number()) fail(sec, key, "a number");
      out = n->is_integer() ? static_cast<double>(n->as_integer()->get()) : n->as_floating_point()->get();
      if (!std::isfinite(out)) fail(sec, key, "a finite number");
    } else {
      if (!n->is_string()) fail(sec, key, "a string");
      out = n->as_string()->get();
    }
  }
  [[noreturn]] void fail(const char* sec, const char* key, const std::string& what) const {
    throw Error(source_ + ": " + sec + "." + key + " must be " + what);
  }

 private:
  const toml::table& root_;
  std::string source_;
};

}  // namespace

ViewState view_from_toml(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ":" << e.source().begin.line << ": not valid TOML: " << e.description();
    throw Error(o.str());
  }
  const Reader r(root, source);
  ViewState v;
  r.get("field", "quantity", v.quantity);
  r.get("field", "intruders", v.intruders);
  r.get("field", "bin", v.bin);
  r.get("field", "slice", v.slice);
  r.get("color", "map", v.colormap);
  r.get("color", "auto_limits", v.auto_limits);
  r.get("color", "lo", v.limit_lo);
  r.get("color", "hi", v.limit_hi);
  r.get("color", "smooth", v.smooth);
  r.get("layers", "field", v.show_field);
  r.get("layers", "disks", v.show_disks);
  r.get("layers", "arrows", v.show_arrows);
  r.get("camera", "x", v.camera_x);
  r.get("camera", "z", v.camera_z);
  r.get("camera", "width", v.camera_width);
  r.get("image", "width", v.width);
  r.get("image", "height", v.height);
  if (std::find(kQuantities.begin(), kQuantities.end(), v.quantity) == kQuantities.end())
    throw Error(source + ": field.quantity = \"" + v.quantity + "\" is not one of n, k, p, dn, dk");
  if (v.intruders < 0 || v.intruders > 2) r.fail("field", "intruders", "0, 1 or 2");
  if (v.bin < 0) r.fail("field", "bin", "≥ 0");
  if (v.slice < 0) r.fail("field", "slice", "≥ 0");
  if (v.colormap != "auto") render::colormap_by_name(v.colormap);  // throws listing the names
  if (!v.auto_limits && !(v.limit_hi > v.limit_lo)) r.fail("color", "hi", "above color.lo");
  if (v.camera_width < 0) r.fail("camera", "width", "≥ 0 (0 fits the field)");
  if (v.width < 64 || v.width > kMaxViewSide) r.fail("image", "width", "64–4096 px");
  if (v.height < 64 || v.height > kMaxViewSide) r.fail("image", "height", "64–4096 px");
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

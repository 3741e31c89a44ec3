#include "core/field_names.hpp"

#include <cctype>
#include <cstdlib>

#include "core/error.hpp"

namespace vb::fields {

MapName parse_map(const std::string& name) {
  // ^(d?)(STEM)([012])(?:_b([0-9]+))?$, STEM a row of the quantity table (the longest that fits)
  MapName k;
  std::size_t i = 0;
  const bool delta = i < name.size() && name[i] == 'd';
  if (delta) ++i;
  const quantities::Quantity* q = nullptr;
  for (const quantities::Quantity& r : quantities::all())
    if (name.compare(i, r.stem.size(), r.stem) == 0 && i + r.stem.size() < name.size() &&
        name[i + r.stem.size()] >= '0' && name[i + r.stem.size()] <= '2' &&
        (!q || r.stem.size() > q->stem.size()))
      q = &r;
  if (!q || (delta && q->delta_label.empty())) return k;
  i += q->stem.size();
  const char f = name[i];
  ++i;
  int bin = -1;
  if (i < name.size()) {
    if (name.compare(i, 2, "_b") != 0 || i + 2 >= name.size()) return k;
    const std::string digits = name.substr(i + 2);
    for (char c : digits)
      if (!std::isdigit(static_cast<unsigned char>(c))) return k;
    if (digits.size() > 9) return k;
    bin = std::atoi(digits.c_str());
  }
  k.known = true;
  k.delta = delta;
  k.quantity = std::string(q->stem);
  k.intruders = f - '0';
  k.bin = bin;
  return k;
}

const std::vector<std::string>& quantities() {
  return quantities::map_quantities();
}

std::string quantity_label(const std::string& q) {
  const bool delta = !q.empty() && q[0] == 'd' && !quantities::find(q);
  const quantities::Quantity* r = quantities::find(delta ? q.substr(1) : q);
  if (!r) return q;
  return std::string(delta ? r->delta_label : r->label);
}

std::string quantity_list() {
  std::string s;
  for (const std::string& q : quantities()) s += (s.empty() ? "" : ", ") + q;
  return s;
}

const quantities::Quantity& quantity(const MapName& m) {
  const quantities::Quantity* q = quantities::find(m.quantity);
  if (!q) throw InternalError("fields::quantity: '" + m.quantity + "' is not in the quantity table");
  return *q;
}

quantities::Colour colour(const MapName& m) {
  return m.delta ? quantities::Colour::diverging : quantity(m).colour;
}

std::string map_quantity(const MapName& m) {
  std::string q = m.delta ? "d" : "";
  q += m.quantity;
  return q;
}

std::string map_name(const std::string& quantity, int intruders, int bin) {
  std::string n = quantity + std::to_string(intruders);
  if (bin >= 0) n += "_b" + std::to_string(bin);
  return n;
}

std::string profile_name(const std::string& stem) {
  return stem + "0_z";
}

bool is_profile(const std::string& name) {
  for (const quantities::Quantity& q : quantities::all())
    if (q.component >= 0 && name == profile_name(std::string(q.stem))) return true;
  return false;
}

Need need(const std::string& field) {
  if (field == "force" || field.rfind("force_md", 0) == 0) return {2, false, false, true, false};
  if (field.rfind("force_eos", 0) == 0) return {2, false, false, false, false};
  // The companion panels: the band's cycle-averaged Δn₁/n̄₀ (against the reference), the pair's separation
  // time (no reference).
  if (field == "halo_profile") return {1, false, true, false, false};
  if (field == "separation") return {2, false, false, false, false};
  // The clustering figure: intruders in clusters of each size (the clusters observer runs from 3 on).
  if (field == "clusters") return {3, true, false, false, false};
  const MapName m = parse_map(field);
  if (!m.known) return {};
  // n0, k0, p0 are the reference itself when the scene has intruders.
  return {m.intruders, false, m.delta || m.intruders == 0, false, true};
}

std::string maps_text(int intruders) {
  std::vector<std::string> names;
  for (const quantities::Quantity& q : quantities::all()) names.push_back(map_name(std::string(q.stem), 0));
  if (intruders == 1 || intruders == 2) {
    for (const quantities::Quantity& q : quantities::all())
      names.push_back(map_name(std::string(q.stem), intruders));
    for (const quantities::Quantity& q : quantities::all())
      if (!q.delta_label.empty()) names.push_back(map_name(std::string("d").append(q.stem), intruders));
  }
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return intruders == 2 ? s + " (two-intruder maps with _b<K>, or the bin nearest 3.5 D)" : s;
}

std::string figure_fields_text() {
  std::string plain, delta;
  for (const quantities::Quantity& q : quantities::all()) {
    plain += (plain.empty() ? "" : ", ") + std::string(q.stem);
    if (!q.delta_label.empty()) delta += (delta.empty() ? "d" : ", d") + std::string(q.stem);
  }
  return "a map (" + plain + " in the frame of 0, 1 or 2 intruders: n0, k1, …; " + delta +
         " in the frame of 1 or 2: dn1, dk2, …; two-intruder maps take a bin), force, clusters, halo_profile "
         "or separation";
}

int nearest_default_bin(const std::vector<int>& have) {
  int best = -1;
  for (int b : have)
    if (best < 0 || std::abs(b - kDefaultBin) < std::abs(best - kDefaultBin) ||
        (std::abs(b - kDefaultBin) == std::abs(best - kDefaultBin) && b < best))
      best = b;
  return best;
}

}  // namespace vb::fields

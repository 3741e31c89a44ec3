#include "core/field_names.hpp"

#include <cctype>
#include <cstdlib>

namespace vb::fields {

MapName parse_map(const std::string& name) {
  // ^(d?)([nkp])([012])(?:_b([0-9]+))?$
  MapName k;
  std::size_t i = 0;
  const bool delta = i < name.size() && name[i] == 'd';
  if (delta) ++i;
  if (i >= name.size()) return k;
  const char q = name[i];
  if (q != 'n' && q != 'k' && q != 'p') return k;
  if (i + 1 >= name.size()) return k;
  const char f = name[i + 1];
  if (f < '0' || f > '2') return k;
  i += 2;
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
  k.quantity = q;
  k.intruders = f - '0';
  k.bin = bin;
  return k;
}

const std::vector<std::string>& quantities() {
  static const std::vector<std::string> q = {"n", "k", "p", "dn", "dk"};
  return q;
}

std::string map_quantity(const MapName& m) {
  std::string q;
  if (m.delta) q += 'd';
  q += m.quantity;
  return q;
}

std::string map_name(const std::string& quantity, int intruders, int bin) {
  std::string n = quantity + std::to_string(intruders);
  if (bin >= 0) n += "_b" + std::to_string(bin);
  return n;
}

Need need(const std::string& field) {
  if (field == "force" || field.rfind("force_md", 0) == 0) return {2, false, true, false};
  if (field.rfind("force_eos", 0) == 0) return {2, false, false, false};
  // The companion panels: the band's cycle-averaged Δn₁/n̄₀ (against the reference), the pair's separation
  // time (no reference).
  if (field == "halo_profile") return {1, true, false, false};
  if (field == "separation") return {2, false, false, false};
  const MapName m = parse_map(field);
  if (!m.known) return {};
  // n0, k0, p0 are the reference itself when the scene has intruders.
  return {m.intruders, m.delta || m.intruders == 0, false, true};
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

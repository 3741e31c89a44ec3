#include "core/occupancy.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace vb::fields {
namespace {

double at(const std::vector<double>& v, int k) {
  return k >= 0 && k < static_cast<int>(v.size()) ? v[k] : NAN;
}

std::size_t nearest_row(const std::vector<double>& zc, double z) {
  std::size_t row = 0;
  for (std::size_t r = 0; r < zc.size(); ++r)
    if (std::fabs(zc[r] - z) < std::fabs(zc[row] - z)) row = r;
  return row;
}

// The candidate pixels: within reach and below the density threshold (or, without densities, within the
// geometric exclusion of the intruders' mean positions).
std::vector<char> candidates(const OccupancyInput& in, int k, bool data) {
  const auto& zc = in.z;
  const auto& xc = in.x;
  std::vector<char> mask(zc.size() * xc.size(), 0);
  const double px = std::max(xc[1] - xc[0], zc[1] - zc[0]);
  const double contact = 0.5 * (in.intruder_diameter + in.host_diameter);
  auto reach = [&](double x) {
    if (std::fabs(x) - 0.5 * px < contact) return true;
    return in.intruders == 2 && x + 0.5 * px > in.bin_lo - contact && x - 0.5 * px < in.bin_hi + contact;
  };
  const double zl = at(in.heights, k);
  const double z2 = in.right_heights.empty() ? zl : at(in.right_heights, k);
  const double excl = contact + px;
  for (std::size_t r = 0; r < zc.size(); ++r)
    for (std::size_t a = 0; a < xc.size(); ++a) {
      if (!reach(xc[a])) continue;
      bool m;
      if (data) {
        const double nr = in.n->value[in.n->offset({static_cast<std::size_t>(k), r, a})];
        const double n0 = in.n0z->value[static_cast<std::size_t>(k) * zc.size() + r];
        m = n0 > 0 && 1.0 - nr / n0 > kOccupiedFraction;
      } else {
        if (!std::isfinite(zl)) continue;
        m = std::hypot(xc[a], zc[r] - zl) < excl ||
            (in.intruders == 2 && std::fabs(xc[a] - in.right_x) < excl + 0.5 * in.intruder_diameter &&
             std::fabs(zc[r] - z2) < excl);
      }
      mask[r * xc.size() + a] = m;
    }
  return mask;
}

}  // namespace

OccupancyInput occupancy_input(int intruders, int bin, const Field& map,
                               const std::function<const Field*(const std::string&)>& find) {
  OccupancyInput in;
  in.intruders = intruders;
  in.z = map.axes[1].coords;
  in.x = map.axes[2].coords;
  const std::string b = intruders == 2 ? "_b" + std::to_string(bin) : "";
  in.n = find(intruders == 2 ? "n2" + b : "n1");
  in.n0z = find("n0_z");
  if (const Field* iz = find("intruder_z" + b)) in.heights = iz->value;
  if (const Field* iz2 = intruders == 2 ? find("intruder_z2" + b) : nullptr) in.right_heights = iz2->value;
  return in;
}

std::vector<char> occupied_pixels(const OccupancyInput& in, int k) {
  const auto& zc = in.z;
  const auto& xc = in.x;
  if (in.intruders == 0 || zc.size() < 2 || xc.size() < 2) return std::vector<char>(zc.size() * xc.size(), 0);
  const bool data = in.n && in.n0z && in.n->axes.size() == 3 && in.n->axes[1].size() == zc.size() &&
                    in.n->axes[2].size() == xc.size() && in.n0z->axes.size() == 2 &&
                    in.n0z->axes[1].size() == zc.size() && k < static_cast<int>(in.n->axes[0].size()) &&
                    k < static_cast<int>(in.n0z->axes[0].size());
  const std::vector<char> mask = candidates(in, k, data);
  const double zl = at(in.heights, k);
  if (!data || !std::isfinite(zl)) return mask;
  const double z2 = in.right_heights.empty() ? zl : at(in.right_heights, k);
  const double px = std::max(xc[1] - xc[0], zc[1] - zc[0]);
  std::vector<char> joined(mask.size(), 0);
  std::vector<std::size_t> todo;
  const std::size_t row = nearest_row(zc, zl);
  for (std::size_t a = 0; a < xc.size(); ++a)
    if (std::fabs(xc[a]) <= 0.5 * px * (1 + 1e-9) && mask[row * xc.size() + a])
      todo.push_back(row * xc.size() + a);
  if (in.intruders == 2 && std::isfinite(z2)) {
    const std::size_t row2 = nearest_row(zc, z2);
    for (std::size_t a = 0; a < xc.size(); ++a)
      if (xc[a] >= in.bin_lo && xc[a] < in.bin_hi && mask[row2 * xc.size() + a])
        todo.push_back(row2 * xc.size() + a);
  }
  while (!todo.empty()) {
    const std::size_t i = todo.back();
    todo.pop_back();
    if (joined[i]) continue;
    joined[i] = 1;
    const std::size_t r = i / xc.size(), a = i % xc.size();
    if (r > 0 && mask[i - xc.size()]) todo.push_back(i - xc.size());
    if (r + 1 < zc.size() && mask[i + xc.size()]) todo.push_back(i + xc.size());
    if (a > 0 && mask[i - 1]) todo.push_back(i - 1);
    if (a + 1 < xc.size() && mask[i + 1]) todo.push_back(i + 1);
  }
  return joined;
}

}  // namespace vb::fields

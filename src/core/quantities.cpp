#include "core/quantities.hpp"

#include <algorithm>

namespace vb::quantities {
namespace {

// The error of every map entry is the one-sigma standard error of its mean from block averages (the blocks'
// spread; stats/block_sums.hpp); a Δ map adds the reference profile's in quadrature (independent runs).
constexpr Quantity kTable[] = {
    {"n", "n̄", "", "Δn", "hosts per pixel", 1.0, 0,
     "host centres in the pixel, averaged over the samples of the slice", Colour::sequential, false},
    {"k", "K̄", "", "ΔK", "µJ per pixel", 1e6, 1,
     "horizontal kinetic energy ½ m v_x² of the hosts in the pixel, summed per sample and averaged",
     Colour::sequential, true},
    {"p", "P", " (EOS)", "", "N/m", 1.0, -1,
     "the paper's equation of state P = 2 K (n_c + n) / (n_c − n) from n̄ and K̄ (Eq. 1, PHYSICS.md)",
     Colour::sequential, false},
    {"kz", "K̄z", "", "ΔKz", "µJ per pixel", 1e6, 2,
     "vertical kinetic energy ½ m v_z² of the hosts in the pixel (lab frame: the drive's motion included), "
     "summed per sample and averaged",
     Colour::sequential, false},
    {"kr", "K̄r", "", "ΔKr", "µJ per pixel", 1e6, 3,
     "rotational kinetic energy ½ I ω² = ¼ m r² ω² of the hosts in the pixel (I = ½ m r²), summed per sample "
     "and averaged; only when the disks rotate (contact.friction > 0)",
     Colour::sequential, false, true},
};

}  // namespace

std::span<const Quantity> all() {
  return kTable;
}

const Quantity* find(std::string_view stem) {
  for (const Quantity& q : kTable)
    if (q.stem == stem) return &q;
  return nullptr;
}

int accumulated_components(bool rotates) {
  int n = 0;
  for (const Quantity& q : kTable)
    if (accumulated(q, rotates)) n = std::max(n, q.component + 1);
  return n;
}

const std::vector<std::string>& map_quantities() {
  static const std::vector<std::string> q = [] {
    std::vector<std::string> v;
    for (const Quantity& r : kTable) v.emplace_back(r.stem);
    for (const Quantity& r : kTable)
      if (!r.delta_label.empty()) v.push_back(std::string("d").append(r.stem));
    return v;
  }();
  return q;
}

std::string_view frame_subscript(int intruders) {
  static constexpr std::string_view kSub[] = {"₀", "₁", "₂"};
  return intruders >= 0 && intruders <= 2 ? kSub[intruders] : std::string_view();
}

}  // namespace vb::quantities

#pragma once
// The pixels the intruders occupy, one rule for every output (issue 28 §1): the statistics write it as a
// field per frame (occupied1, occupied2_b<K>), and the figures, movie underlays, the viewer and the Python
// loader read that field; render::occupied_pixels applies the same rule to fields written before it existed.
//
// A pixel is occupied in slice k when it lies within the intruders' reach (its near edge closer than the
// contact distance (D + d)/2 to the left intruder's centre column, or to anywhere in the right one's bin) and
// the run's density in the same frame is more than kOccupiedFraction below the reference n̄₀(z): the intruder
// covers the pixel centre a fraction 1 − n̄/n̄₀ of the time (no host centre fits under it), and a tenth is
// twice the depth of the paper's halo, which is therefore never masked. Only what is joined (side by side) to
// the pixels at an intruder's mean height in its own columns counts: elsewhere a 10 % dip is noise. Without
// the densities, the pixels within (D + d)/2 + a pixel of the intruders' mean positions.
#include <functional>
#include <string>
#include <vector>

#include "core/field.hpp"

namespace vb::fields {

constexpr double kOccupiedFraction = 0.1;

struct OccupancyInput {
  int intruders = 1;                  // 1, or 2 (a pair in one separation bin)
  std::vector<double> z, x;           // m, the map's pixel centres (x from the left intruder's centre)
  double host_diameter = 2e-3;        // m, d
  double intruder_diameter = 6e-3;    // m, D
  double right_x = 0;                 // m, the right intruder's centre (two intruders: its bin's centre)
  double bin_lo = 0, bin_hi = 0;      // m, the right intruder's bin (two intruders)
  const Field* n = nullptr;           // the frame's density [slice, z, x] (n1, n2_b<K>), or null
  const Field* n0z = nullptr;         // the reference n̄₀ [slice, z], or null
  std::vector<double> heights;        // m per slice, the (left) intruder's mean height; empty: unknown
  std::vector<double> right_heights;  // m per slice, the right one's (two intruders); empty: the left one's
};

// The mask's field name for a frame: occupied1 (one intruder), occupied2_b<K> (the pair in bin K); "" for the
// lab frame, which no intruder occupies.
inline std::string occupancy_name(int intruders, int bin) {
  if (intruders == 1) return "occupied1";
  if (intruders == 2) return "occupied2_b" + std::to_string(bin);
  return "";
}

// The rule's inputs that come from the frame's own fields, found by name through `find` (null when absent):
// its density (n1, n2_b<K>), the reference n̄₀ (n0_z) and the intruder heights (intruder_z[_b<K>],
// intruder_z2_b<K>), on the grid of `map` (any map of that frame). The geometry (diameters, the right
// intruder's bin) is the caller's, from wherever it keeps the attributes.
OccupancyInput occupancy_input(int intruders, int bin, const Field& map,
                               const std::function<const Field*(const std::string&)>& find);

// [z][x] of slice k, 1 where occupied.
std::vector<char> occupied_pixels(const OccupancyInput& in, int k);

}  // namespace vb::fields

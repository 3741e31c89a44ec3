#pragma once
// What the statistics of one run measure and on which grid: everything the analysis needs besides the sums,
// so that accumulators saved with a checkpoint can be analysed, merged and compared without the scene.
//
// The grid (docs/PHYSICS.md §3, docs/ARCHITECTURE.md "Statistics"): square pixels of side `pixel` (2 mm), 20
// phase slices per cycle.
//   rows     z: row r covers [z_lo + r·px, z_lo + (r+1)·px), z_lo = −A (the floor's lowest position), so the
//   bottom
//              layer at rest (z = −A + d/2) sits on the centre of row 0 when px = d;
//   lab      x: column a covers [a·px, (a+1)·px) of [0, W);
//   relative x: column a covers [(a − h − ½)·px, (a − h + ½)·px) of x − x_I (periodic), h = nx/2 (integer
//              division), so the intruder centre is the centre of column h and the coordinate of column a is
//              (a − h)·px. With D an odd number of pixels (6 mm = 3 px) the intruder covers whole columns.
// A host is counted in the pixel that holds its centre; lower edges belong to the pixel.
#include <cmath>
#include <cstdint>
#include <string>

#include "core/bytes.hpp"

namespace vb::stats {

// Which observers a run carries (docs/ARCHITECTURE.md; a scene measures only what it calls for).
struct Observers {
  bool lab = false;       // lab frame, for the no-intruder reference (Figs 1–4 reference, shock front)
  bool single = false;    // relative to intruder slot 0 (Figs 1, 2; halo depth)
  bool pair = false;      // separation-binned, relative to the left one of slots 0 and 1 (Figs 3–5)
  bool clusters = false;  // many intruders: nearest-neighbour distance, cluster sizes
};

// Limits of what a scene may ask the statistics to allocate (checked by Config::derive before any run).
constexpr double kMaxGridSide = 1e5;    // pixels per side, separation bins
constexpr double kMaxStatsBytes = 8e9;  // B, peak memory of the statistics

struct Config {
  // The bed (copied from the scene so that analysis needs nothing else).
  double width = 0;  // m, periodic in x
  int hosts = 0;
  int intruders = 0;
  double host_diameter = 0;      // m
  double host_mass = 0;          // kg
  double intruder_diameter = 0;  // m
  double intruder_mass = 0;      // kg
  double gravity = 0;            // m/s²
  double period = 0;             // s, one drive cycle
  int slices = 20;               // phase slices per cycle
  // The grid and the estimators.
  double pixel = 0.002;  // m
  double z_lo = 0;       // m, lower edge of row 0
  int nx = 0, nz = 0;    // columns across W, rows up to z_lo + nz·px
  int bins = 0;          // separation bins with maps and forces (bin K: separation in [K·D, (K+1)·D))
  // A held pair (intruders.held_separation, m; 0: free): one bin, the one its separation lies in, numbered
  // first_bin so that its fields carry the free pair's names (…_b3 for 3–4 D).
  double held_separation = 0;
  int first_bin = 0;
  int total_bins = 0;              // bins covering separations 0 … W/2 (the occupancy histogram)
  int fine_bins = 0;               // pixel-wide separation bins 0 … W/2
  std::int64_t block_cycles = 50;  // cycles per block of the standard errors
  double eos_clip = 0.95;          // EOS: n clipped at eos_clip · n_c
  // The disks rotate (contact.friction > 0): the maps add the rotational energy. Not saved with the
  // configuration (a frictionless run's files keep every byte): loaded observers take it from their maps'
  // component count.
  bool rotates = false;
  Observers obs;

  double window() const { return period / slices; }                   // s, one slice window
  double intruder_weight() const { return intruder_mass * gravity; }  // N, W_I = m_I g
  // Hexagonal close packing, n_c = 2 / (√3 d²), in hosts per pixel (1.1547 for d = px = 2 mm).
  double n_c_per_pixel() const {
    return 2.0 / (std::sqrt(3.0) * host_diameter * host_diameter) * pixel * pixel;
  }
  int half() const { return nx / 2; }  // column of the intruder in relative frames
  // Offset (columns) of "the pixel just left / right of the intruder": the first column whose centre lies
  // outside the intruder, floor(D / 2px) + 1 (2 for D = 6 mm, px = 2 mm: that pixel spans 3–5 mm).
  int eos_offset() const { return static_cast<int>(std::floor(0.5 * intruder_diameter / pixel)) + 1; }
  double z_centre(int r) const { return z_lo + (r + 0.5) * pixel; }
  double lab_x_centre(int a) const { return (a + 0.5) * pixel; }
  double rel_x_centre(int a) const { return (a - half()) * pixel; }

  // Derives the grid from width, pixel, the requested height and the reach of the mapped separation bins
  // (0: all of 0 … W/2). Throws vb::Error naming the key when they do not make a grid, or when the statistics
  // would need more than kMaxStatsBytes (peak_bytes), naming the keys and the memory.
  // A held pair maps only its own separation (held_separation > 0): one bin.
  void derive(double height, double max_separation, double held = 0);
  // The bin (0 … bins − 1) of a separation, −1 beyond the mapped ones; a held pair's always 0.
  int bin_of(double sep) const;
  int bin_label(int k) const { return first_bin + k; }  // the separation bin K of mapped bin k
  // Bytes the observers' accumulators hold (block_sums.hpp: five sums per value).
  double accumulator_bytes() const;
  // The most the statistics take at once: the accumulators, their serialised copy while a checkpoint is
  // written, and the analysed fields (values and errors).
  double peak_bytes() const;

  void save(ByteWriter& w) const;
  static Config load(ByteReader& r);
  // The first difference that keeps two runs' statistics from being merged ("" when they can be).
  std::string difference(const Config& o) const;
  // The first difference of grid or bed that keeps `ref` from serving as this run's reference ("" when it
  // can).
  std::string reference_difference(const Config& ref) const;
};

// Binning, as pure functions (tests/stats check the edges and the seam).
// Lab column of x ∈ [0, W); values at W (rounding) go to the last column.
inline int lab_column(double x, const Config& c) {
  const int a = static_cast<int>(std::floor(x / c.pixel));
  return a < 0 ? 0 : (a >= c.nx ? c.nx - 1 : a);
}
// Row of z: −1 below the grid, nz at or above its top.
inline int grid_row(double z, const Config& c) {
  const double t = std::floor((z - c.z_lo) / c.pixel);
  return t < 0 ? -1 : (t >= c.nz ? c.nz : static_cast<int>(t));
}
// Column of x in the frame centred on x0, periodic in W.
inline int relative_column(double x, double x0, const Config& c) {
  const long j = static_cast<long>(std::floor((x - x0) / c.pixel + 0.5)) + c.half();
  const long m = j % c.nx;
  return static_cast<int>(m < 0 ? m + c.nx : m);
}

// Two intruders a, b (slots 0, 1) at x_a, x_b ∈ [0, W): the left one is the one with the other on its right
// at a minimum-image distance ≤ W/2 (slot 0 when the separation is exactly W/2).
struct PairGeometry {
  int left = 0, right = 1;  // slots
  double separation = 0;    // m, in [0, W/2]
};
inline PairGeometry pair_geometry(double xa, double xb, double width) {
  double d = xb - xa;  // a → b going right, wrapped to [0, W)
  if (d < 0) d += width;
  if (d >= width) d -= width;
  if (d <= 0.5 * width) return {0, 1, d};
  return {1, 0, width - d};
}
// Bin K of a separation: [K·D, (K+1)·D); separations beyond the last bin give −1.
inline int separation_bin(double sep, double bin_width, int bins) {
  const int k = static_cast<int>(std::floor(sep / bin_width));
  return k >= 0 && k < bins ? k : -1;
}

}  // namespace vb::stats

#include "stats/config.hpp"

#include <cstdio>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/quantities.hpp"

namespace vb::stats {

namespace {

// Bytes of one BlockSums (block_sums.hpp): five sums per value, the cross term with two components, four per
// group.
double sums_bytes(double groups, double entries, double components) {
  return 8.0 * (groups * entries * (5.0 * components + (components >= 2 ? 1.0 : 0.0)) + 4.0 * groups);
}

std::string gigabytes(double b) {
  char t[32];
  std::snprintf(t, sizeof t, b >= 1e12 ? "%.1f TB" : "%.1f GB", b >= 1e12 ? b / 1e12 : b / 1e9);
  return t;
}

}  // namespace

double Config::accumulator_bytes() const {
  // Components per pixel: the quantity table's accumulated rows (n, K_x, K_z; K_r when the disks rotate).
  const double mc = quantities::accumulated_components(rotates);
  const double px = static_cast<double>(nx) * nz, sl = slices, scratch = 8.0 * mc * px;
  double b = 0;
  if (obs.lab) b += sums_bytes(sl, px, mc) + sums_bytes(sl, nz, mc) + scratch;
  // The shapes of observers.cpp's constructors (maps, heights, rings, bands, forces, gaps, histograms,
  // nulls).
  if (obs.single)
    b += sums_bytes(sl, px, mc) + sums_bytes(sl, 1, 1) + sums_bytes(sl + 1, 1, 1) +
         sums_bytes(sl + 1, nx, 1) + 8.0 * (2 * sl * nz + nx) + scratch;
  if (obs.pair)
    b += sums_bytes(sl * bins, px, mc) + sums_bytes(sl * bins, 1, 1) + sums_bytes((sl + 1) * bins, 1, 1) +
         sums_bytes((sl + 1) * bins, 3, 1) + sums_bytes(1, total_bins, 1) + sums_bytes(1, fine_bins, 1) +
         8.0 * (total_bins + fine_bins) + scratch;
  if (obs.clusters)
    b += sums_bytes(1, 2, 1) + sums_bytes(1, intruders, 1) + sums_bytes(sl, 1, 1) + sums_bytes(1, 16, 1) +
         16.0 * intruders;
  // The intruders' mobility (its lags and the ring of recent positions, observers.hpp Mobility) and the
  // period check (parity × slice).
  if (intruders > 0 && (obs.single || obs.pair || obs.clusters))
    b += sums_bytes(8, 1, 1) + 8.0 * (129.0 * (intruders + 1) + 2.0 * intruders);
  b += sums_bytes(2 * sl, 1, 1);
  return b;
}

double Config::peak_bytes() const {
  // Map groups: the lab or single frame's slices, or every slice of every mapped separation bin.
  const double groups = obs.pair ? static_cast<double>(slices) * bins : (obs.lab || obs.single ? slices : 0);
  // The analysis writes every quantity's map per group and the Δ maps against the reference, value and error.
  double maps = 0;
  for (const quantities::Quantity& q : quantities::all())
    if (quantities::accumulated(q, rotates)) maps += q.delta_label.empty() ? 1 : 2;
  const double fields = groups * nx * nz * maps * 2 * 8.0;
  return 2 * accumulator_bytes() + fields;  // the accumulators, their copy in a checkpoint being written
}

int Config::bin_of(double sep) const {
  if (held_separation > 0) return 0;
  return separation_bin(sep, intruder_diameter, bins);
}

void Config::derive(double height, double max_separation, double held) {
  if (!(pixel > 0)) throw Error("stats.pixel must be positive (m), e.g. 0.002");
  // Counts are checked as doubles before they become ints: a tiny pixel must give an error, not an overflow.
  const double cols = width / pixel, rows = std::ceil(height / pixel - 1e-9);
  if (!(cols <= kMaxGridSide) || !(rows <= kMaxGridSide))
    throw Error("stats.pixel = " + format_number(pixel, 6) + " m makes a grid of " + format_number(cols, 6) +
                " × " + format_number(rows, 6) + " pixels over bed.width × stats.height (at most " +
                format_number(kMaxGridSide, 6) + " per side): raise stats.pixel (the paper's is 0.002 m)");
  nx = static_cast<int>(std::llround(cols));
  // The periodic relative frames need the columns to tile the width exactly.
  if (nx < 3 || std::fabs(cols - nx) > 1e-9 * cols)
    throw Error("stats.pixel = " + format_number(pixel, 10) +
                " m does not divide bed.width = " + format_number(width, 10) +
                " m into a whole number (≥ 3) of columns; choose a pixel side W/n, e.g. " +
                format_number(width / std::max(3.0, std::round(cols)), 10) + " m");
  nz = static_cast<int>(rows);
  if (nz < 1)
    throw Error("stats.height = " + format_number(height, 10) + " m is less than one pixel; raise it");
  const double half_width = 0.5 * width;
  const double bin_width = intruder_diameter > 0 ? intruder_diameter : pixel;
  const double all_bins = std::ceil(half_width / bin_width - 1e-9),
               fine = std::ceil(half_width / pixel - 1e-9);
  if (!(all_bins <= kMaxGridSide))
    throw Error("intruders.diameter = " + format_number(intruder_diameter, 6) + " m makes " +
                format_number(all_bins, 6) + " separation bins across bed.width / 2 (at most " +
                format_number(kMaxGridSide, 6) +
                "): the statistics bin separations by the intruder diameter");
  total_bins = std::max(1, static_cast<int>(all_bins));
  fine_bins = std::max(1, static_cast<int>(fine));
  const double reach = max_separation > 0 ? std::min(max_separation, half_width) : half_width;
  bins =
      obs.pair ? std::max(1, std::min(total_bins, static_cast<int>(std::ceil(reach / bin_width - 1e-9)))) : 0;
  held_separation = obs.pair ? held : 0;
  first_bin = 0;
  if (held_separation > 0) {
    first_bin = std::min(total_bins - 1, static_cast<int>(std::floor(held_separation / bin_width)));
    bins = 1;
  }
  if (block_cycles < 1) throw Error("stats.block_cycles must be at least 1");
  if (!(eos_clip > 0 && eos_clip < 1)) throw Error("stats.eos_clip must lie in (0, 1), e.g. 0.95");
  // Refused before any run starts: the plan and the run both derive the grid here.
  if (const double b = peak_bytes(); b > kMaxStatsBytes) {
    std::string grid = format_number(nx, 6) + " × " + format_number(nz, 6) + " pixels × " +
                       std::to_string(slices) + " slices";
    if (obs.pair) grid += " × " + std::to_string(bins) + " separation bins (stats.max_separation)";
    throw Error("the statistics would need about " + gigabytes(b) + " of memory (" + grid +
                " from stats.pixel = " + format_number(pixel, 6) +
                " m and stats.height = " + format_number(height, 6) + " m), more than the " +
                gigabytes(kMaxStatsBytes) + " vibrobed allows: raise stats.pixel, lower stats.height" +
                (obs.pair ? std::string(" or stats.max_separation") : std::string()));
  }
}

void Config::save(ByteWriter& w) const {
  w.put<std::uint32_t>(2);  // layout version (2: the held pair's separation and bin)
  for (double v : {width, host_diameter, host_mass, intruder_diameter, intruder_mass, gravity, period, pixel,
                   z_lo, eos_clip})
    w.put(v);
  for (int v : {hosts, intruders, slices, nx, nz, bins, total_bins, fine_bins}) w.put(v);
  w.put(block_cycles);
  for (bool b : {obs.lab, obs.single, obs.pair, obs.clusters}) w.put<std::uint8_t>(b);
  w.put(held_separation);
  w.put(first_bin);
}

Config Config::load(ByteReader& r) {
  const auto version = r.get<std::uint32_t>();
  if (version != 1 && version != 2) r.fail("unknown statistics configuration version");
  Config c;
  for (double* v : {&c.width, &c.host_diameter, &c.host_mass, &c.intruder_diameter, &c.intruder_mass,
                    &c.gravity, &c.period, &c.pixel, &c.z_lo, &c.eos_clip})
    *v = r.get<double>();
  for (int* v : {&c.hosts, &c.intruders, &c.slices, &c.nx, &c.nz, &c.bins, &c.total_bins, &c.fine_bins})
    *v = r.get<int>();
  c.block_cycles = r.get<std::int64_t>();
  for (bool* b : {&c.obs.lab, &c.obs.single, &c.obs.pair, &c.obs.clusters}) *b = r.get<std::uint8_t>() != 0;
  if (version >= 2) {
    c.held_separation = r.get<double>();
    c.first_bin = r.get<int>();
  }
  if (!(c.held_separation >= 0) || c.first_bin < 0 || c.first_bin + c.bins > std::max(1, c.total_bins))
    r.fail("implausible held-pair separation or first bin");
  if (c.slices < 1 || c.nx < 1 || c.nz < 1 || c.bins < 0 || c.total_bins < 1 || c.fine_bins < 1 ||
      c.nx > 1 << 20 || c.nz > 1 << 20 || c.bins > 1 << 16 || c.slices > 1 << 12)
    r.fail("implausible statistics grid");
  return c;
}

std::string Config::reference_difference(const Config& o) const {
  auto d = [](const char* what, double a, double b) {
    return a == b ? std::string()
                  : std::string(what) + ": " + format_number(a, 10) + " vs " + format_number(b, 10);
  };
  for (const std::string& s :
       {d("bed.width (m)", width, o.width), d("bed.host_diameter (m)", host_diameter, o.host_diameter),
        d("bed.host_mass (kg)", host_mass, o.host_mass), d("bed.hosts", hosts, o.hosts),
        d("drive period (s)", period, o.period), d("phase slices", slices, o.slices),
        d("stats.pixel (m)", pixel, o.pixel), d("grid bottom z_lo = −A (m)", z_lo, o.z_lo),
        d("grid rows (stats.height / stats.pixel)", nz, o.nz), d("grid columns", nx, o.nx)})
    if (!s.empty()) return s;
  return "";
}

std::string Config::difference(const Config& o) const {
  if (auto s = reference_difference(o); !s.empty()) return s;
  auto d = [](const char* what, double a, double b) {
    return a == b ? std::string()
                  : std::string(what) + ": " + format_number(a, 10) + " vs " + format_number(b, 10);
  };
  for (const std::string& s :
       {d("intruders.count", intruders, o.intruders),
        d("intruders.diameter (m)", intruder_diameter, o.intruder_diameter),
        d("intruders.mass (kg)", intruder_mass, o.intruder_mass),
        d("drive.gravity (m/s²)", gravity, o.gravity),
        d("separation bins (stats.max_separation)", bins, o.bins), d("stats.eos_clip", eos_clip, o.eos_clip),
        d("intruders.held_separation (m)", held_separation, o.held_separation),
        d("lab-frame observer", obs.lab, o.obs.lab), d("single-intruder observer", obs.single, o.obs.single),
        d("two-intruder observer", obs.pair, o.obs.pair),
        d("cluster observer", obs.clusters, o.obs.clusters)})
    if (!s.empty()) return s;
  // Blocks of different lengths still merge: each block is one sample of the block-average error.
  return "";
}

}  // namespace vb::stats

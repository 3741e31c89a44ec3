#pragma once
// The pieces analysis.cpp builds Fields from, shared with the two-intruder part (analysis_pair.cpp): axes
// with their origins, maps, profiles and EOS pressure from block sums, series, scalars. Internal to vb_stats.
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "stats/analysis.hpp"

namespace vb::stats::detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMicro = 1e6;  // J → µJ

// Where a map's slice k lives: group g0 + k · stride of `b`.
struct MapSource {
  const BlockSums* b;
  std::size_t g0, stride;
  std::size_t group(int k) const { return g0 + static_cast<std::size_t>(k) * stride; }
};

std::size_t plane(const Config& c);
Axis slice_axis(const Config& c);
Axis z_axis(const Config& c);
Axis x_axis(const Config& c, bool relative);
Axis bin_axis(int bins, int first = 0);  // coordinates first … first + bins − 1
double median(std::vector<double> v);
void common_attrs(Field& f, const Config& c);
Field map_field(const std::string& name, const std::string& label, const std::string& units, const Config& c,
                bool relative, const MapSource& src, std::size_t comp, double scale);
Field pressure_field(const std::string& name, const std::string& label, const Config& c, bool relative,
                     const MapSource& src);
// The run map − the reference profile broadcast along x (the Δ maps).
Field delta_field(const std::string& name, const std::string& label, const Field& map, const Field& profile,
                  const Config& c);
Field series_field(const std::string& name, const std::string& label, const std::string& units, Axis axis);
// Per-slice means of a one-entry BlockSums, groups g0 + k · stride.
Field slice_series(const std::string& name, const std::string& label, const std::string& units,
                   const Config& c, const BlockSums& b, std::size_t g0, std::size_t stride);
void add_scalar(Analysis& a, std::string name, std::string unit, double v, double e, double neff, double n);

// The reference's x-averaged profiles [slice, z], one per accumulated component (n̄₀(z), K̄₀(z), …): what the
// Δ maps are taken against.
using Profiles = std::vector<Field>;

// The maps of one frame (0, 1 or 2 intruders; `suffix` "_b3" or "") from the quantity table
// (core/quantities.hpp): with the reference's profiles, the Δ map of every quantity that has one, then every
// quantity's map (P from n̄ and K̄). A quantity the statistics did not accumulate (written before it was
// added) is left out, with a note in `a` that names `whose` statistics they are.
std::vector<Field> frame_maps(Analysis& a, const Config& c, const MapSource& src, int frame,
                              const std::string& suffix, const Profiles* profiles,
                              std::string_view whose = "these statistics");

// Reference fields (n0, k0, p0, …, and the profiles the Δ maps are taken against) from a lab-frame observer:
// the run's own, or (`of_reference`) its reference's, which the notes then name.
void reference_fields(Analysis& a, const Config& c, const LabFrame& lab, Profiles& profiles,
                      bool of_reference = false);

// The two-intruder fields (analysis_pair.cpp): Δn₂, ΔK₂ and P₂ per separation bin, the MD and EOS forces and
// their variants, the gap contrast, the time spent per separation.
void pair_fields(Analysis& a, const Config& c, const PairFrame& pf, const Profiles* profiles);

// The intruders' occupancy mask of every intruder frame (occupied1, occupied2_b<K>: core/occupancy.hpp), from
// the frame's n map, the reference's n̄₀(z) and the intruder heights, once the frames' fields exist.
void occupancy_fields(Analysis& a, const Config& c);

}  // namespace vb::stats::detail

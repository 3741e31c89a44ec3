#pragma once
// Field: an analysed result as an n-dimensional array with physical axes, units and a standard error per
// entry. The contract between `stats` (which makes Fields), `io` (which writes and reads them as NPY +
// index.json) and `render` (which draws them). Maps are [slice][z][x]; phase series are [slice] or
// [bin][slice].
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace vb {

struct Axis {
  std::string name;            // "slice", "z", "x", "bin", ...
  std::string unit;            // "m", "", ...
  std::vector<double> coords;  // coordinate of each index (bin centres for pixel axes)
  std::string origin;          // what the coordinate is measured from (index.json "origin"; "" unknown)
  std::size_t size() const { return coords.size(); }
};

struct Field {
  std::string name;                  // file stem, e.g. "dn1"
  std::string label;                 // for plots, e.g. "Δn₁"
  std::string units;                 // e.g. "hosts per pixel"
  std::vector<Axis> axes;            // outermost first
  std::vector<double> value, error;  // row-major; error empty or the same size as value
  double samples = 0;                // samples averaged into each entry (per slice where it varies: the mean)
  double n_effective = 0;            // effective independent samples behind the errors (0: unknown)
  std::map<std::string, double> attrs;  // extra numbers (bin edges, intruder diameter, clip counts, ...)
  // Jackknife replicas (docs/ARCHITECTURE.md, "Statistics"): replica j is this field computed again with one
  // block of one independent run left out, row-major [j][entry] (jack.size() = J · size()). `jack_groups`
  // counts the replicas of each independent run, in order (the run's blocks, then its reference's), so the
  // error of any quantity q derived from the field is
  //     σ² = Σ_g (B_g − 1) / B_g · Σ_{j ∈ g} (q_j − q̄_g)²,
  // which carries every covariance between entries. NaN in a replica: that entry cannot be formed without the
  // block (a bin seen only there) or its accumulator keeps no blocks (the large maps). Empty: no replicas.
  std::vector<double> jack{};
  std::vector<int> jack_groups{};
  std::size_t replicas() const {
    std::size_t n = 0;
    for (int g : jack_groups) n += static_cast<std::size_t>(g);
    return n;
  }

  std::vector<std::size_t> shape() const {
    std::vector<std::size_t> s;
    for (const auto& a : axes) s.push_back(a.size());
    return s;
  }
  std::size_t size() const {
    std::size_t n = 1;
    for (const auto& a : axes) n *= a.size();
    return axes.empty() ? 0 : n;
  }
  // Row-major offset of a multi-index given outermost first.
  std::size_t offset(std::initializer_list<std::size_t> idx) const {
    std::size_t o = 0, k = 0;
    for (std::size_t i : idx) o = o * axes[k++].size() + i;
    return o;
  }
};

}  // namespace vb

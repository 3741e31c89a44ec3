#include "pipeline/snapshot_phases.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/format.hpp"

namespace vb::pipeline {

std::vector<std::int64_t> phase_offsets(const std::vector<double>& phases, std::int64_t spc,
                                        const std::string& at) {
  std::vector<std::int64_t> off;
  for (double p : phases) off.push_back(std::llround(p * static_cast<double>(spc)) % spc);
  std::sort(off.begin(), off.end());
  if (std::adjacent_find(off.begin(), off.end()) != off.end())
    throw Error(at + ".phases: two phases fall on the same step of the " + std::to_string(spc) +
                "-step cycle (phases are rounded to a step, 1/" + std::to_string(spc) +
                " of a cycle): give phases further apart");
  return off;
}

void plan_phase_snapshots(SnapshotJob& j, std::int64_t spc, const std::string& at) {
  const std::vector<std::int64_t> off = phase_offsets(j.spec.phases, spc, at);
  std::int64_t g = spc;
  for (std::int64_t o : off) g = std::gcd(g, o);
  j.stride = g;
  const std::int64_t span = j.to - j.from;
  const auto in_last = std::count_if(off.begin(), off.end(), [&](std::int64_t o) { return o <= span % spc; });
  j.count = span / spc * static_cast<std::int64_t>(off.size()) + in_last;
}

std::int64_t snapshot_index(const SnapshotJob& j, std::int64_t spc, std::int64_t step) {
  const std::int64_t d = step - j.from;
  if (d < 0 || step > j.to) return -1;
  if (j.spec.phases.empty()) return d % j.stride == 0 ? d / j.stride : -1;
  const std::vector<std::int64_t> off = phase_offsets(j.spec.phases, spc, "export");
  const auto it = std::find(off.begin(), off.end(), d % spc);
  if (it == off.end()) return -1;
  return d / spc * static_cast<std::int64_t>(off.size()) + (it - off.begin());
}

std::int64_t snapshot_step(const SnapshotJob& j, std::int64_t spc, std::int64_t i) {
  if (j.spec.phases.empty()) return j.from + i * j.stride;
  const std::vector<std::int64_t> off = phase_offsets(j.spec.phases, spc, "export");
  const auto n = static_cast<std::int64_t>(off.size());
  return j.from + i / n * spc + off[static_cast<std::size_t>(i % n)];
}

}  // namespace vb::pipeline

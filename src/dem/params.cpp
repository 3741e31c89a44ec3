#include "dem/params.hpp"

#include <algorithm>
#include <cmath>

namespace vb::dem {

std::int64_t steps_per_slice_for(double period, int slices, double dt_max) {
  const double slice = period / slices;
  auto m = static_cast<std::int64_t>(std::ceil(slice / dt_max));
  // ceil can land one short through rounding; the definition is dt ≤ dt_max.
  while (slice / static_cast<double>(m) > dt_max) ++m;
  return std::max<std::int64_t>(m, 1);
}

double shortest_contact_time(const WorldParams& p, const std::vector<bool>& present) {
  double tc = INFINITY;
  const int s = p.species_count();
  for (int a = 0; a < s; ++a) {
    if (!present[a]) continue;
    tc = std::min(tc, p.floor[a].contact_time);
    for (int b = a; b < s; ++b)
      if (present[b]) tc = std::min(tc, p.pair_of(a, b).contact_time);
  }
  return tc;
}

}  // namespace vb::dem

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/rng.hpp"
#include "helpers.hpp"

using namespace vb;

// The Verlet list must contain every pair within r_i + r_j + skin (minimum image), with intruders handled by
// their own search, compared against brute force on random positions including the seam.
TEST(NeighborList, MatchesBruteForce) {
  dem::WorldParams p = test::make_params("[bed]\nhosts = 10\n[intruders]\ncount = 0\n");
  Rng rng(11);
  std::vector<dem::ParticleInit> init;
  for (int i = 0; i < 400; ++i) init.push_back({rng.uniform(0, p.width), rng.uniform(0, 0.03), 0, 0, 0});
  for (int i = 0; i < 6; ++i)
    init.push_back({i < 2 ? rng.uniform(0, 0.004) : rng.uniform(0, p.width), rng.uniform(0, 0.03), 0, 0, 1});
  p.max_overlap_ratio = 0.5;
  dem::World w(p, init);
  std::set<std::pair<int, int>> listed;
  for (const auto* l : {&w.neighbors().small_pairs(), &w.neighbors().large_pairs()})
    for (std::size_t q = 0; q < l->size(); ++q) {
      const int a = std::min(l->i[q], l->j[q]), b = std::max(l->i[q], l->j[q]);
      EXPECT_TRUE(listed.insert({a, b}).second) << "pair listed twice " << a << " " << b;
    }
  const auto& s = w.particles();
  int expected = 0;
  for (int i = 0; i < s.size(); ++i)
    for (int j = i + 1; j < s.size(); ++j) {
      double dx = std::fabs(s.x[i] - s.x[j]);
      dx = std::min(dx, p.width - dx);
      const double dz = s.z[i] - s.z[j], cut = s.radius[i] + s.radius[j] + p.skin;
      if (dx * dx + dz * dz < cut * cut) {
        ++expected;
        EXPECT_TRUE(listed.count({i, j})) << "missing pair " << i << " " << j;
      }
    }
  EXPECT_EQ(static_cast<int>(listed.size()), expected);
  EXPECT_GT(expected, 100);
}

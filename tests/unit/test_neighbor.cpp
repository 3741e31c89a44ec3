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

// A bed of dem::kSortedFrom disks or more is stored sorted by cell: a pair's particles lie close in
// storage, the large particles keep their slots, and sample() still exports the particles in the order they
// were given, each with its own position and velocity (checked against where each started, a few steps
// later).
TEST(NeighborList, SortedBedExportsTheGivenOrder) {
  const std::string scene = "[bed]\nhosts = 9000\nwidth = 2.25\n[intruders]\ncount = 3\n";
  const scene::SceneDef s = scene::load_scene_text(scene, "<test>");
  const dem::WorldParams p = scene::make_world_params(s);
  const std::vector<dem::ParticleInit> init = scene::initial_particles(s, p);
  ASSERT_GE(static_cast<Index>(init.size()), dem::kSortedFrom);
  dem::World w(p, init);
  for (int k = 0; k < 50; ++k) w.step();
  const dem::Sample smp = w.sample();
  ASSERT_EQ(smp.x.size(), init.size());
  int moved_slots = 0;
  for (Index k = 0; k < w.particles().size(); ++k) {
    const Index i = w.id(k);
    moved_slots += i != k;
    EXPECT_EQ(smp.x[i], w.particles().x[k]);
    EXPECT_EQ(smp.vz[i], w.particles().vz[k]);
  }
  EXPECT_GT(moved_slots, 1000) << "the bed must have been re-ordered";
  for (std::size_t i = 0; i < init.size(); ++i) {
    EXPECT_EQ(smp.species[i], init[i].species);
    double dx = std::fabs(smp.x[i] - init[i].x);
    dx = std::min(dx, p.width - dx);
    ASSERT_LT(std::hypot(dx, smp.z[i] - init[i].z), 1e-4) << "particle " << i << " is not where it started";
  }
  for (const Index b : smp.large) EXPECT_EQ(w.id(b), b) << "large particles keep their slots";
  // Pairs refer to particles close in storage: within a few rows of cells.
  const auto& l = w.neighbors().small_pairs();
  Index far = 0;
  for (std::size_t q = 0; q < l.size(); ++q) far = std::max(far, std::abs(l.i[q] - l.j[q]));
  const double cells_per_row = p.width / w.neighbors().cell();
  EXPECT_LT(far, 3 * cells_per_row) << "pairs more than three rows of cells apart in storage";
}

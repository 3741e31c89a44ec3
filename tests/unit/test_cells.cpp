// Cell grids whose memory follows the particle count (issue #14.6), and the linear initial overlap check
// (issue #14.7).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/rng.hpp"
#include "dem/bed.hpp"
#include "dem/cells.hpp"
#include "helpers.hpp"

using namespace vb;

namespace {
std::vector<std::pair<Index, Index>> pairs_of(const dem::CellGrid& g) {
  std::vector<std::pair<Index, Index>> out;
  g.for_each_pair([&](Index a, Index b) { out.emplace_back(a, b); });
  return out;
}

// Resident memory of this process (bytes), from /proc/self/statm.
double resident_bytes() {
  std::ifstream f("/proc/self/statm");
  double pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE));
}
}  // namespace

// The sparse layout (taken when a particle flies far above) visits the same pairs in the same order as the
// dense one: the order fixes the force summation, so a build must not depend on which layout it used.
TEST(CellGrid, SparseLayoutKeepsTheDenseOrder) {
  Rng rng(5);
  const double w = 0.05, cell = 0.0022;
  std::vector<double> x, z;
  std::vector<Index> items;
  for (int i = 0; i < 600; ++i) {
    x.push_back(rng.uniform(0, w));
    z.push_back(rng.uniform(0, 0.02));
    items.push_back(2 * i);  // items need not be contiguous or start at 0
    x.push_back(0);
    z.push_back(0);
  }
  dem::CellGrid dense, sparse;
  dense.bin(x.data(), z.data(), items, w, cell);
  ASSERT_FALSE(dense.sparse());
  x.push_back(0.5 * w);
  z.push_back(1e4);  // 10 km up: no neighbours, but a dense grid would need 10⁸ cells
  items.push_back(static_cast<Index>(x.size()) - 1);
  sparse.bin(x.data(), z.data(), items, w, cell);
  ASSERT_TRUE(sparse.sparse());
  EXPECT_EQ(pairs_of(dense), pairs_of(sparse));
  EXPECT_GT(pairs_of(dense).size(), 500u);
  EXPECT_LT(sparse.bytes(), 64 * items.size());
  for (int k = 0; k < 50; ++k) {
    const double px = rng.uniform(0, w), pz = rng.uniform(-0.005, 0.025), reach = rng.uniform(0.001, 0.006);
    std::vector<Index> a, b;
    dense.for_each_near(px, pz, reach, [&](Index i) { a.push_back(i); });
    sparse.for_each_near(px, pz, reach, [&](Index i) { b.push_back(i); });
    EXPECT_EQ(a, b);
  }
}

// #14.6: a fast particle in a 1000 m wide bed made every rebuild allocate a grid over the full width and
// height (a few MB per step, growing as it rose). It must run in memory bounded by the particle count.
TEST(CellGrid, FastParticleInAWideBedKeepsMemoryBounded) {
  std::string scene = "[bed]\nwidth = 1000\n";
  for (int i = 0; i < 400; ++i)
    scene += "[[particle]]\nx = " + std::to_string(1.0 + 0.0025 * i) + "\nz = 0.002\n";
  scene += "[[particle]]\nx = 600\nz = 0.002\nvz = 1000\n";
  dem::World w = test::make_world(scene);
  const double rss0 = resident_bytes();
  const std::int64_t builds0 = w.neighbors().builds();
  for (int s = 0; s < 3000; ++s) {
    w.step();
    if (s % 100 == 0) {
      ASSERT_LT(resident_bytes() - rss0, 256e6) << "memory grows with the fast particle's height";
    }
  }
  EXPECT_GT(w.particles().z.back(), 5.0) << "the particle must have risen far above the bed";
  EXPECT_GE(w.neighbors().builds() - builds0, 3000) << "every step moves it past the skin";
  EXPECT_LT(w.neighbors().bytes(), 400u * 401u) << "neighbour list memory must follow the particle count";
}

// The initial overlap check agrees with testing every pair, across the seam and with intruders.
TEST(InitialOverlap, MatchesAllPairs) {
  const dem::WorldParams p = test::make_params("[bed]\nhosts = 10\nwidth = 0.03\n");
  for (int trial = 0; trial < 20; ++trial) {
    Rng rng(100 + trial);
    std::vector<dem::ParticleInit> ps;
    for (int i = 0; i < 150; ++i)
      ps.push_back({rng.uniform(-0.03, 0.06), rng.uniform(0.0, 0.03), 0, 0, i % 25 == 0 ? 1 : 0});
    double worst = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double ri = p.species[ps[i].species].radius;
      worst = std::max(worst, (ri - (ps[i].z + p.amplitude)) / (2 * ri));
      for (std::size_t j = i + 1; j < ps.size(); ++j) {
        const double rj = p.species[ps[j].species].radius;
        double dx = std::fmod(std::fabs(ps[i].x - ps[j].x), p.width);
        dx = std::min(dx, p.width - dx);
        const double dz = ps[i].z - ps[j].z;
        worst = std::max(worst, (ri + rj - std::sqrt(dx * dx + dz * dz)) / (2 * std::min(ri, rj)));
      }
    }
    const auto r = dem::worst_overlap(p, ps, -p.amplitude);
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(r->ratio, worst, 1e-12) << "trial " << trial;
  }
}

// #14.7: the check was all pairs (120 000 hosts took 31 s, the key's maximum of 2 M would take hours). It
// must test a bounded number of pairs per particle, and still find an overlap between the first and last
// particle.
TEST(InitialOverlap, LinearInTheBedSize) {
  const dem::WorldParams p =
      test::make_params("[bed]\nhosts = 200000\nwidth = 20\n[intruders]\ncount = 40\n");
  Rng rng(3);
  dem::BedSpec spec;
  spec.hosts = 200000;
  spec.intruders = 40;
  std::vector<dem::ParticleInit> ps = dem::generate_bed(p, spec, rng);
  std::int64_t tested = 0;
  EXPECT_FALSE(dem::worst_overlap(p, ps, -p.amplitude, &tested).has_value())
      << "a generated bed is overlap-free";
  const auto n = static_cast<double>(ps.size());
  EXPECT_LT(static_cast<double>(tested), 10 * n) << "pairs tested per particle must stay bounded";
  EXPECT_GT(static_cast<double>(tested), n) << "the neighbours must be tested";
  ps.back() = ps.front();  // an intruder on top of host 0, at the other end of the list
  ps.back().species = 1;
  const auto r = dem::worst_overlap(p, ps, -p.amplitude);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->i, 0);
  EXPECT_EQ(r->j, static_cast<Index>(ps.size()) - 1);
}

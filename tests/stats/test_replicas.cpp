// Kept blocks and the jackknife (issue 23): leaving a block out equals never having fed it; merging and
// saving keep the blocks; the replicas of a linear mean give exactly its batch-means error, and those of a
// derived number carry the covariance that quadrature misses; statistics of an older layout get no replicas.
#include <gtest/gtest.h>

#include <cmath>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "stats/analysis.hpp"
#include "stats/block_sums.hpp"
#include "stats/stats_set.hpp"
#include "synthetic.hpp"

using namespace vb;

namespace {

using test::random_bed;

// `cycles` cycles from `first`, skipping the cycles of block `skip` (blocks of c.block_cycles cycles).
void feed(stats::StatsSet& set, std::uint64_t seed, int cycles, int intruders, std::int64_t skip = -1) {
  Rng rng(seed);
  for (std::int64_t c = 0; c < cycles; ++c)
    for (int k = 0; k < 20; ++k) {
      const test::SyntheticBed bed = random_bed(rng, intruders);
      if (c / set.config().block_cycles != skip) set.observe(bed.sample(k), c);
    }
}

// Jackknife error of entry i of `f` from its replicas (Field::jack).
double jack_error(const Field& f, std::size_t i) {
  double var = 0;
  std::size_t j0 = 0;
  for (int g : f.jack_groups) {
    double mean = 0;
    for (int j = 0; j < g; ++j) mean += f.jack[(j0 + j) * f.size() + i];
    mean /= g;
    double ss = 0;
    for (int j = 0; j < g; ++j) ss += std::pow(f.jack[(j0 + j) * f.size() + i] - mean, 2);
    var += (g - 1.0) / g * ss;
    j0 += static_cast<std::size_t>(g);
  }
  return std::sqrt(var);
}

}  // namespace

TEST(StatsReplicas, LeavingABlockOutEqualsNeverFeedingIt) {
  for (int intruders : {1, 2}) {
    const stats::Config c = test::small_config(
        intruders == 1 ? stats::Observers{.single = true} : stats::Observers{.pair = true}, intruders);
    const int cycles = 6 * c.block_cycles;
    stats::StatsSet all(c), without(c);
    feed(all, 5, cycles, intruders);
    feed(without, 5, cycles, intruders, 2);
    all.close_block();
    ASSERT_TRUE(all.keeps_blocks());
    const stats::StatsSet dropped = all.without_block(2);
    EXPECT_EQ(dropped.blocks(), without.blocks());
    const stats::Analysis a = stats::analyse(dropped, nullptr), b = stats::analyse(without, nullptr);
    int compared = 0;
    for (const Field& fb : b.fields) {
      const Field* fa = a.find(fb.name);
      ASSERT_NE(fa, nullptr) << fb.name;
      // Displacements over lags that span the block are no samples of it: leaving it out keeps them, a run
      // never fed it has none (test_motion.cpp checks that it drops the block's own samples).
      if (fb.name == "intruder_msd_x") continue;
      for (std::size_t i = 0; i < fb.value.size(); ++i) {
        if (std::isnan(fb.value[i])) continue;
        EXPECT_NEAR(fa->value[i], fb.value[i], 1e-9 * (std::fabs(fb.value[i]) + 1e-6))
            << fb.name << "[" << i << "]";
        ++compared;
      }
    }
    EXPECT_GT(compared, 100);
  }
}

// An accumulator too large to keep its blocks (the two-intruder maps of the paper's grid) turns stale when a
// block is left out: NaN estimates, never the whole run's values passed off as a replica.
TEST(StatsReplicas, AnAccumulatorWithoutBlocksTurnsStale) {
  stats::BlockSums big(1, stats::BlockSums::kKeepBlocksMax + 1), small(3, 4);
  EXPECT_FALSE(big.keeps_blocks());
  EXPECT_TRUE(small.keeps_blocks());
  std::vector<double> v(big.entries(), 1.0);
  for (int b = 0; b < 3; ++b) {
    big.add(0, v.data());
    big.close_block(true);
  }
  EXPECT_EQ(big.estimate(0, 7).mean, 1.0);
  big.drop_block(1);
  EXPECT_TRUE(big.stale());
  EXPECT_TRUE(std::isnan(big.estimate(0, 7).mean));
  EXPECT_THROW(small.drop_block(0), InternalError);  // no such block: a caller's bug, not the user's input
}

TEST(StatsReplicas, MergedAndSavedStatisticsKeepTheirBlocks) {
  const stats::Config c = test::small_config({.single = true}, 1);
  stats::StatsSet a(c), b(c);
  feed(a, 7, 3 * c.block_cycles, 1);
  feed(b, 8, 2 * c.block_cycles, 1);
  a.merge(b);
  ByteWriter w;
  a.save(w);
  ByteReader r(w.data().data(), w.data().size(), "saved");
  const stats::StatsSet loaded = stats::StatsSet::load(r);
  EXPECT_TRUE(loaded.keeps_blocks());
  EXPECT_EQ(loaded.blocks(), 5);
  // The last block of the union is b's last one: leaving it out of both gives the same analysis.
  const stats::Analysis x = stats::analyse(loaded.without_block(4), nullptr);
  const stats::Analysis y = stats::analyse(a.without_block(4), nullptr);
  const Field* fx = x.find("band1_mean");
  const Field* fy = y.find("band1_mean");
  ASSERT_TRUE(fx && fy);
  for (std::size_t i = 0; i < fx->value.size(); ++i) EXPECT_EQ(fx->value[i], fy->value[i]);
  // An older layout keeps no blocks: it analyses, gets no replicas, and says so.
  ByteWriter w3;
  a.save(w3, 3);
  ByteReader r3(w3.data().data(), w3.data().size(), "layout 3");
  const stats::StatsSet old = stats::StatsSet::load(r3);
  EXPECT_FALSE(old.keeps_blocks());
  EXPECT_THROW(old.without_block(0), Error);
  stats::Analysis an = stats::analyse(old, nullptr);
  stats::add_replicas(an, old, nullptr);
  for (const Field& f : an.fields) EXPECT_TRUE(f.jack.empty()) << f.name;
  bool noted = false;
  for (const auto& n : an.notes) noted = noted || n.find("layout 4") != std::string::npos;
  EXPECT_TRUE(noted);
  // Merged with an older layout, the union keeps none either.
  stats::StatsSet both = a;
  both.merge(old);
  EXPECT_FALSE(both.keeps_blocks());
}

// With equal block weights the jackknife of a mean is exactly the batch-means error, σ² = Σ (x_b − x̄)² /
// (B (B − 1)); a derived difference of two entries that share their noise has a jackknife error far below
// the two errors in quadrature.
TEST(StatsReplicas, JackknifeEqualsBatchMeansAndCarriesCovariance) {
  const stats::Config c = test::small_config({.single = true}, 1);
  stats::StatsSet set(c);
  feed(set, 9, 8 * c.block_cycles, 1);
  stats::Analysis a = stats::analyse(set, nullptr);
  stats::add_replicas(a, set, nullptr);
  const Field* z = a.find("intruder_z");  // one sample per slice and cycle: equal block weights
  ASSERT_NE(z, nullptr);
  ASSERT_EQ(z->jack_groups, std::vector<int>{8});
  for (std::size_t k = 0; k < z->size(); ++k) EXPECT_NEAR(jack_error(*z, k), z->error[k], 1e-9 * z->error[k]);
  // The band's cycle average against slice 0 of itself: q = mean − 1.0001·mean shares all its noise.
  const Field* band = a.find("band1_mean");
  ASSERT_NE(band, nullptr);
  ASSERT_FALSE(band->jack.empty());
  const std::size_t i = band->size() / 2;
  Field q = *band;
  for (std::size_t j = 0; j < q.jack.size(); ++j) q.jack[j] = band->jack[j] * (1 - 1.0001);
  const double quadrature = std::hypot(band->error[i], 1.0001 * band->error[i]);
  EXPECT_LT(jack_error(q, i), 1e-3 * quadrature);
  EXPECT_NEAR(jack_error(q, i), 1e-4 * jack_error(*band, i), 1e-9);
  // Scalars with an error get replicas too; counts do not.
  for (const auto& s : a.scalars) EXPECT_EQ(s.jack.empty(), !(s.error > 0 || std::isnan(s.error))) << s.name;
}

// Blocks shorter than the height's correlation time are named: a height that wanders over ten blocks gives
// block means with a lag-1 correlation far above 2/√B; heights drawn afresh every cycle do not.
TEST(StatsReplicas, BlocksShorterThanTheHeightsCorrelationTimeAreNamed) {
  const stats::Config c = test::small_config({.single = true}, 1);
  for (bool slow : {false, true}) {
    stats::StatsSet set(c);
    Rng rng(3);
    const int blocks = 24;
    for (std::int64_t cy = 0; cy < blocks * c.block_cycles; ++cy)
      for (int k = 0; k < 20; ++k) {
        test::SyntheticBed bed = random_bed(rng, 0);
        const double z = slow ? 0.008 + 0.002 * std::sin(2 * M_PI * cy / (10.0 * c.block_cycles))
                              : rng.uniform(0.006, 0.01);
        bed.intruder(0.01, z);
        set.observe(bed.sample(k), cy);
      }
    stats::Analysis a = stats::analyse(set, nullptr);
    stats::block_correlations(a, set);
    const stats::Scalar* r1 = a.scalar("block_r1_intruder_z");
    ASSERT_NE(r1, nullptr);
    EXPECT_NEAR(r1->error, 1 / std::sqrt(24.0), 1e-12);
    bool named = false;
    for (const auto& n : a.notes) named = named || n.find("the intruder's height") != std::string::npos;
    EXPECT_EQ(named, slow) << r1->value;
    if (slow) {
      EXPECT_GT(r1->value, 0.7);
    }
  }
}

// The error a field's entry takes from its replicas (issue 23): their jackknife where they move it; where no
// replica moves it (the shock front pinned at the lowest row it resolves: the published two07's k = 0 and 1,
// whose 108 replicas all equal the value) the propagated error, pixel/√12, stays; so it does where a replica
// cannot form it (NaN).
TEST(StatsReplicas, APinnedValueKeepsItsPropagatedError) {
  const std::vector<int> groups{4};
  // Two entries per replica: entry 0 moves (±1 about 10), entry 1 is pinned at 2.
  const std::vector<double> jack{11, 2, 9, 2, 11, 2, 9, 2};
  const double jk = std::sqrt(3.0 / 4.0 * 4.0);  // (B − 1)/B Σ (q − q̄)², q̄ = 10
  EXPECT_NEAR(stats::adopted_error(jack, groups, 2, 0, 10, 0.5), jk, 1e-12);
  EXPECT_EQ(stats::adopted_error(jack, groups, 2, 1, 2, 5.77e-4), 5.77e-4);
  // A pinned value with no propagated error has none: 0 either way.
  EXPECT_EQ(stats::adopted_error(jack, groups, 2, 1, 2, 0), 0);
  std::vector<double> gap = jack;
  gap[2] = NAN;
  EXPECT_EQ(stats::adopted_error(gap, groups, 2, 0, 10, 0.5), 0.5);
}

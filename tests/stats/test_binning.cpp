// Binning, frames and observers on hand-made Samples with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "stats/analysis.hpp"
#include "stats/observers.hpp"
#include "stats/stats_set.hpp"
#include "synthetic.hpp"

using namespace vb;
using stats::Config;

namespace {
Config lab_config() {
  return test::small_config({.lab = true}, 0);
}
}  // namespace

TEST(StatsBinning, LabPixelEdgesBelongToTheUpperPixel) {
  const Config c = lab_config();
  EXPECT_EQ(c.nx, 10);
  EXPECT_EQ(c.nz, 10);
  EXPECT_EQ(stats::lab_column(0.0, c), 0);
  EXPECT_EQ(stats::lab_column(0.004, c), 2);                       // 0.004 / 0.002 is exactly 2
  EXPECT_EQ(stats::lab_column(std::nextafter(0.004, 0.0), c), 1);  // just below the edge
  EXPECT_EQ(stats::lab_column(0.02 - 1e-12, c), 9);
  EXPECT_EQ(stats::grid_row(0.0, c), 0);
  EXPECT_EQ(stats::grid_row(0.006, c), 3);
  EXPECT_EQ(stats::grid_row(std::nextafter(0.006, 0.0), c), 2);
  EXPECT_EQ(stats::grid_row(-1e-9, c), -1);
  EXPECT_EQ(stats::grid_row(0.02, c), c.nz);  // at the top: above the grid
}

TEST(StatsBinning, RelativeFrameIsCentredAndPeriodic) {
  const Config c = lab_config();
  const int h = c.half();
  EXPECT_EQ(h, 5);
  EXPECT_DOUBLE_EQ(c.rel_x_centre(h), 0.0);
  // Edges at ±px/2 around the intruder (x0 = 0 keeps x − x0 exact): the lower edge belongs to the pixel.
  EXPECT_EQ(stats::relative_column(0.0, 0.0, c), h);
  EXPECT_EQ(stats::relative_column(0.001, 0.0, c), h + 1);
  EXPECT_EQ(stats::relative_column(std::nextafter(0.001, 0.0), 0.0, c), h);
  EXPECT_EQ(stats::relative_column(0.0, 0.001, c), h);  // x − x0 = −px/2: the lower edge of column h
  EXPECT_EQ(stats::relative_column(0.0105 - 0.0041, 0.0105, c), h - 2);
  // Across the seam: the same relative positions with the intruder near x = 0 or near x = W.
  for (double rel : {-0.0093, -0.0041, -0.0017, 0.0, 0.0017, 0.0041, 0.0089}) {
    const double away = 0.01, near0 = 0.0005, nearW = 0.0195;
    auto wrap = [&](double x) { return x < 0 ? x + c.width : (x >= c.width ? x - c.width : x); };
    const int col = stats::relative_column(wrap(away + rel), away, c);
    EXPECT_EQ(stats::relative_column(wrap(near0 + rel), near0, c), col) << rel;
    EXPECT_EQ(stats::relative_column(wrap(nearW + rel), nearW, c), col) << rel;
  }
}

TEST(StatsBinning, LeftIntruderAndSeparationBins) {
  const double w = 0.2;
  auto g = stats::pair_geometry(0.01, 0.03, w);
  EXPECT_EQ(g.left, 0);
  EXPECT_NEAR(g.separation, 0.02, 1e-15);
  g = stats::pair_geometry(0.03, 0.01, w);  // slot 1 is on the left
  EXPECT_EQ(g.left, 1);
  EXPECT_NEAR(g.separation, 0.02, 1e-15);
  g = stats::pair_geometry(0.19, 0.01, w);  // slot 0 is left of slot 1 across the seam
  EXPECT_EQ(g.left, 0);
  EXPECT_NEAR(g.separation, 0.02, 1e-15);
  g = stats::pair_geometry(0.05, 0.16, w);  // 0.11 to the right is 0.09 to the left
  EXPECT_EQ(g.left, 1);
  EXPECT_NEAR(g.separation, 0.09, 1e-15);
  EXPECT_EQ(stats::pair_geometry(0.0, 0.1, w).left, 0);  // exactly W/2: slot 0
  const double D = 0.006;
  EXPECT_EQ(stats::separation_bin(3 * D, D, 10), 3);
  EXPECT_EQ(stats::separation_bin(std::nextafter(3 * D, 0.0), D, 10), 2);
  EXPECT_EQ(stats::separation_bin(10 * D, D, 10), -1);
}

TEST(StatsObservers, LabFrameCountsAndKineticEnergyPerSlice) {
  const Config c = lab_config();
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  bed.host(0.0030, 0.0050, 0.2);   // column 1, row 2
  bed.host(0.0039, 0.0041, -0.1);  // same pixel
  bed.host(0.0195, 0.0001, 0.0);   // column 9, row 0
  bed.host(0.0100, 0.0300, 1.0);   // above the grid
  set.observe(bed.sample(3), 0);
  set.observe(bed.sample(3), 1);
  const auto& m = set.lab()->map();
  EXPECT_EQ(m.weight(3), 2);
  EXPECT_EQ(m.weight(4), 0);  // slice assignment: only slice 3 saw samples
  const std::size_t p = 2 * c.nx + 1;
  EXPECT_DOUBLE_EQ(m.estimate(3, p, 0).mean, 2.0);
  EXPECT_DOUBLE_EQ(m.estimate(3, p, 1).mean, 0.5 * 0.003 * (0.04 + 0.01));
  EXPECT_DOUBLE_EQ(m.estimate(3, 9, 0).mean, 1.0);
  EXPECT_DOUBLE_EQ(m.estimate(3, 0, 0).mean, 0.0);
  EXPECT_DOUBLE_EQ(set.lab()->overflow(), 2.0);
  // The profile is the row averaged over the 10 columns.
  EXPECT_DOUBLE_EQ(set.lab()->profile().estimate(3, 2, 0).mean, 0.2);
}

// The vertical kinetic energy per pixel (the quantity table's kz row): ½ m v_z² summed per sample, apart from
// the horizontal one, in the map, the profile and the analysis's kz0 / kz0_z (µJ).
TEST(StatsObservers, LabFrameKeepsTheVerticalKineticEnergyApart) {
  const Config c = lab_config();
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  bed.host(0.0030, 0.0050, 0.2, -0.5);  // column 1, row 2
  bed.host(0.0039, 0.0041, 0.0, 0.3);   // same pixel
  bed.host(0.0195, 0.0001, 0.1, 0.0);   // column 9, row 0
  for (int b = 0; b < 2; ++b) {
    set.observe(bed.sample(3), b);
    set.close_block();
  }
  const auto& m = set.lab()->map();
  ASSERT_EQ(m.components(), 3u);
  const std::size_t p = 2 * c.nx + 1;
  EXPECT_DOUBLE_EQ(m.estimate(3, p, 1).mean, 0.5 * 0.003 * 0.04);
  EXPECT_DOUBLE_EQ(m.estimate(3, p, 2).mean, 0.5 * 0.003 * (0.25 + 0.09));
  EXPECT_DOUBLE_EQ(m.estimate(3, 9, 2).mean, 0.0);
  EXPECT_DOUBLE_EQ(set.lab()->profile().estimate(3, 2, 2).mean, 0.5 * 0.003 * 0.34 / 10);
  const stats::Analysis a = stats::analyse(set, nullptr);
  const Field* kz = a.find("kz0");
  const Field* kzz = a.find("kz0_z");
  ASSERT_TRUE(kz && kzz);
  EXPECT_EQ(kz->units, "µJ per pixel");
  EXPECT_NEAR(kz->value[kz->offset({3, 2, 1})], 1e6 * 0.5 * 0.003 * 0.34, 1e-9);
  EXPECT_NEAR(kzz->value[kzz->offset({3, 2})], 1e6 * 0.5 * 0.003 * 0.034, 1e-9);
  EXPECT_NEAR(a.find("k0")->value[kz->offset({3, 2, 1})], 1e6 * 0.5 * 0.003 * 0.04, 1e-9);
}

TEST(StatsObservers, SingleFrameFollowsTheIntruderAcrossTheSeam) {
  const Config c = test::small_config({.single = true}, 1);
  stats::StatsSet set(c);
  // The same configuration twice: intruder at 10 mm, and shifted by 9.5 mm so that it sits at 19.5 mm.
  for (double shift : {0.0, 0.0095}) {
    test::SyntheticBed bed;
    auto wrap = [&](double x) { return std::fmod(x + shift, c.width); };
    bed.intruder(wrap(0.010), 0.009);
    bed.host(wrap(0.0141), 0.0031);  // 4.1 mm right: column h + 2, row 1
    bed.host(wrap(0.0035), 0.0031);  // 6.5 mm left: column h − 3 (pixel [−7, −5) mm)
    set.observe(bed.sample(0), shift > 0 ? 1 : 0);
  }
  const auto& m = set.single()->map();
  const int h = c.half();
  EXPECT_DOUBLE_EQ(m.estimate(0, 1 * c.nx + h + 2, 0).mean, 1.0);
  EXPECT_DOUBLE_EQ(m.estimate(0, 1 * c.nx + h - 3, 0).mean, 1.0);
  EXPECT_DOUBLE_EQ(m.estimate(0, 1 * c.nx + h, 0).mean, 0.0);
  EXPECT_DOUBLE_EQ(set.single()->height().estimate(0, 0).mean, 0.009);
}

TEST(StatsObservers, HaloRingCountsHostsBetweenItsRadii) {
  const Config c = test::small_config({.single = true}, 1);
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  bed.intruder(0.010, 0.009);  // centre of column h and of row 4 (rows span 8–10 mm)
  bed.host(0.0165, 0.0091);    // pixel centre (+6 mm, 0): 6 mm from the intruder, in the ring [5, 9] mm
  bed.host(0.0125, 0.0091);    // pixel centre (+2 mm, 0): inside the inner radius
  bed.host(0.0005, 0.0031);    // pixel (−10 mm, 3 mm): > 9 mm → outside
  set.observe(bed.sample(2), 0);
  const auto& s = *set.single();
  EXPECT_DOUBLE_EQ(s.ring().estimate(2, 0).mean, 1.0);
  EXPECT_DOUBLE_EQ(s.ring().estimate(c.slices, 0).mean, 1.0);  // the all-slices group
  // Ring pixels per row, counted by brute force over every pixel centre of the grid.
  double pixels = 0;
  for (int r = 0; r < c.nz; ++r) {
    for (int a = -5; a <= 4; ++a) {
      const double dx = a * 0.002, dz = c.z_centre(r) - 0.009, d = std::hypot(dx, dz);
      pixels += d >= 0.005 && d <= 0.009;
    }
  }
  double counted = 0;
  for (int r = 0; r < c.nz; ++r) counted += s.ring_rows()[2 * c.nz + r];
  EXPECT_DOUBLE_EQ(counted, pixels);
}

TEST(StatsObservers, PairFrameUsesTheLeftIntruderAndBothImpulses) {
  const Config c = test::small_config({.pair = true}, 2);
  ASSERT_EQ(c.bins, 2);
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  // Slot 1 at 4 mm is left of slot 0 at 11 mm (separation 7 mm: bin 1 of 6 mm bins).
  bed.intruder(0.011, 0.009, -2e-4);
  bed.intruder(0.004, 0.007, 3e-4);
  bed.host(0.0081, 0.0011, 0.1);  // 4.1 mm right of the left intruder: column h + 2
  set.observe(bed.sample(5), 0);
  const auto& pf = *set.pair();
  const std::size_t g = pf.group(5, 1);
  EXPECT_EQ(pf.maps().weight(g), 1);
  EXPECT_EQ(pf.maps().weight(pf.group(5, 0)), 0);
  EXPECT_DOUBLE_EQ(pf.maps().estimate(g, 0 * c.nx + c.half() + 2, 0).mean, 1.0);
  EXPECT_DOUBLE_EQ(pf.height().estimate(g, 0).mean, 0.007);
  ASSERT_TRUE(pf.has_right_height());
  EXPECT_DOUBLE_EQ(pf.right_height().estimate(g, 0).mean, 0.009);  // slot 0, the other one
  EXPECT_EQ(pf.right_height().weight(pf.group(5, 0)), 0);
  // Each intruder's impulse per window, in intruder weights, towards the other: +x from the left one (3e-4),
  // −x from the right one (−2e-4 along x: 2e-4 towards the left one); force() is their mean.
  const double scale = 1 / c.window() / (0.027 * 9.81), left = 3e-4 * scale, right = 2e-4 * scale;
  const double expected = 0.5 * (left + right);
  EXPECT_NEAR(pf.force().estimate(g, 0).mean, expected, 1e-12 * expected);
  EXPECT_NEAR(pf.force().estimate(c.slices * c.bins + 1, 0).mean, expected, 1e-12 * expected);
  ASSERT_TRUE(pf.has_sides());
  EXPECT_NEAR(pf.sides().estimate(g, 0).mean, left, 1e-12 * left);
  EXPECT_NEAR(pf.sides().estimate(g, 1).mean, right, 1e-12 * right);
  EXPECT_NEAR(pf.sides().estimate(c.slices * c.bins + 1, 2).mean, left - right, 1e-12 * left);
  EXPECT_DOUBLE_EQ(pf.occupancy().estimate(0, 1).mean, 1.0);
  EXPECT_DOUBLE_EQ(pf.fine().estimate(0, 3).mean, 1.0);  // 7 mm in 2 mm bins
  // Without the impulse log the force cannot be measured: refused, not silently zero.
  bed.impulse.clear();
  EXPECT_THROW(set.observe(bed.sample(5), 0), Error);
}

TEST(StatsObservers, ClustersJoinIntrudersCloserThanDPlusD) {
  const Config c = test::small_config({.clusters = true}, 3);
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  bed.intruder(0.001, 0.009);
  bed.intruder(0.0185, 0.009);  // 2.5 mm away across the seam (< D + d = 8 mm): same cluster
  bed.intruder(0.010, 0.009);   // 8.5 mm and 9 mm away: alone
  set.observe(bed.sample(0), 0);
  const auto& cl = *set.clusters();
  EXPECT_NEAR(cl.scalars().estimate(0, 0).mean, (0.0025 + 0.0025 + 0.0085) / 3, 1e-15);
  EXPECT_DOUBLE_EQ(cl.scalars().estimate(0, 1).mean, 2.0 / 3);
  EXPECT_DOUBLE_EQ(cl.sizes().estimate(0, 0).mean, 1.0 / 3);  // one intruder alone
  EXPECT_DOUBLE_EQ(cl.sizes().estimate(0, 1).mean, 2.0 / 3);  // two in a pair
}

// The band: hosts per pixel in the rows whose centres lie within D/2 of the intruder's height, per relative
// column.
TEST(StatsObservers, SingleFrameBandCountsTheIntrudersRows) {
  const Config c = test::small_config({.single = true}, 1);
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  bed.intruder(0.0105,
               0.0099);  // rows 3, 4, 5 have centres 7, 9, 11 mm: within 3 mm of 9.9 mm; row 6 (13 mm) not
  bed.host(0.0145, 0.0071);  // row 3, 4 mm right of the intruder: column h + 2
  bed.host(0.0146, 0.0119);  // row 5, same column
  bed.host(0.0065, 0.0101);  // row 5, 4 mm left: column h − 2
  bed.host(0.0145, 0.0131);  // row 6: outside the band
  set.observe(bed.sample(3), 0);
  const auto& sf = *set.single();
  const int h = c.half();
  for (std::size_t g : {std::size_t(3), std::size_t(c.slices)}) {
    EXPECT_DOUBLE_EQ(sf.band().estimate(g, h + 2).mean, 2.0 / 3) << g;
    EXPECT_DOUBLE_EQ(sf.band().estimate(g, h - 2).mean, 1.0 / 3) << g;
    EXPECT_DOUBLE_EQ(sf.band().estimate(g, h).mean, 0.0) << g;
  }
  EXPECT_EQ(sf.band().weight(4), 0);
  for (int r = 0; r < c.nz; ++r)
    EXPECT_DOUBLE_EQ(sf.band_rows()[3 * c.nz + r], r >= 3 && r <= 5 ? 1.0 / 3 : 0.0) << r;
}

// The gap: hosts per pixel area between the intruders and in equal regions just outside them, in the band of
// their mean height; between − outside with the same samples.
TEST(StatsObservers, PairFrameGapComparesBetweenWithOutside) {
  Config c = test::small_config({.pair = true}, 2);
  c.width = 0.1;
  c.derive(0.02, 0.03);
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  bed.width = 0.1;
  // Separation 16 mm (bin 2): gap g = 10 mm. Left outer region x ∈ [0.091, 0.101) wraps over the seam.
  bed.intruder(0.020, 0.0100);
  bed.intruder(0.004, 0.0104);  // slot 1 is the left one; mean height 10.2 mm, band 7.2 … 13.2 mm
  bed.host(0.010, 0.0102);      // between (x ∈ [0.007, 0.017))
  bed.host(0.016, 0.0080);      // between
  bed.host(0.0005, 0.0120);     // outside left (wrapped: x − u0 = 0.0095 < g)
  bed.host(0.026, 0.0110);      // outside right ([0.023, 0.033))
  bed.host(0.024, 0.0140);      // right region but above the band
  bed.host(0.040, 0.0100);      // beyond the outer regions
  set.observe(bed.sample(7), 0);
  const auto& pf = *set.pair();
  const double pixels = 0.010 * 0.006 / (0.002 * 0.002);  // one region: 15 pixel areas
  for (std::size_t g : {pf.group(7, 2), std::size_t(c.slices * c.bins + 2)}) {
    EXPECT_NEAR(pf.gap().estimate(g, 0).mean, 2 / pixels, 1e-12) << g;
    EXPECT_NEAR(pf.gap().estimate(g, 1).mean, 2 / (2 * pixels), 1e-12) << g;
    EXPECT_NEAR(pf.gap().estimate(g, 2).mean, 2 / pixels - 1 / pixels, 1e-12) << g;
  }
  // Intruders overlapping in x leave no gap: no sample.
  stats::StatsSet set2(c);
  test::SyntheticBed close = bed;
  close.x[1] = 0.016;  // 4 mm from the other: separation < D
  set2.observe(close.sample(7), 0);
  EXPECT_EQ(set2.pair()->gap().weight(set2.pair()->group(7, 0)), 0);
}

// The null of the cluster observer: two non-interacting intruders with independent uniform x on a ring of
// width W are linked (|Δx| < D + d at equal heights) with probability 2 (D + d) / W.
TEST(StatsObservers, ClusterNullMatchesIndependentUniformIntruders) {
  Config c = test::small_config({.clusters = true}, 2);
  c.width = 0.1;
  c.derive(0.02, 0);
  stats::StatsSet set(c);
  test::SyntheticBed bed;
  bed.width = 0.1;
  bed.intruder(0.010, 0.009);
  bed.intruder(0.060, 0.009);  // 50 mm apart: never a cluster
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    dem::Sample smp = bed.sample(i % c.slices);
    smp.step = i;
    set.observe(smp, i / c.slices);
  }
  const auto& nl = set.clusters()->null();
  const double p = 2 * (c.intruder_diameter + c.host_diameter) / c.width;  // 0.16
  const double sigma = std::sqrt(p * (1 - p) / n);
  EXPECT_DOUBLE_EQ(nl.estimate(0, stats::Clusters::kClustered).mean, 0.0);
  EXPECT_NEAR(nl.estimate(0, stats::Clusters::kClusteredNull).mean, p, 4 * sigma);
  EXPECT_NEAR(nl.estimate(0, stats::Clusters::kClusteredExcess).mean, -p, 4 * sigma);
  // The same trajectory gives the same draws (seeded by step and positions): a second set agrees exactly.
  stats::StatsSet again(c);
  for (int i = 0; i < 100; ++i) {
    dem::Sample smp = bed.sample(i % c.slices);
    smp.step = i;
    again.observe(smp, i / c.slices);
  }
  stats::StatsSet first(c);
  for (int i = 0; i < 100; ++i) {
    dem::Sample smp = bed.sample(i % c.slices);
    smp.step = i;
    first.observe(smp, i / c.slices);
  }
  EXPECT_EQ(first.clusters()->null().sum(0, stats::Clusters::kClusteredNull),
            again.clusters()->null().sum(0, stats::Clusters::kClusteredNull));
}

// Impulse windows: every step's host–intruder impulse falls into exactly one slice window, so the windows of
// a whole collision add up to the intruder's momentum change (velocity Verlet: Δv = Σ dt a once the contact
// has begun and ended inside the observed steps).
TEST(StatsObservers, ImpulseWindowsAddUpToTheMomentumChange) {
  dem::World w = test::make_world(
      "[drive]\ngravity = 0\namplitude = 0\n"
      "[[particle]]\nspecies = \"intruder\"\nx = 0.05\nz = 0.05\n"
      "[[particle]]\nspecies = \"intruder\"\nx = 0.08\nz = 0.05\n"
      "[[particle]]\nx = 0.04\nz = 0.0505\nvx = 0.5\n");
  w.set_effects({.ledger = false, .intruder_impulse = true});
  stats::Config c = test::small_config({.pair = true}, 2);
  c.width = 0.2;
  c.period = w.params().period();
  c.derive(0.08, 0);
  stats::StatsSet set(c);
  w.start_drive();
  const double v0 = w.particles().vx[0];
  std::int64_t cycle = 0;
  int windows_with_force = 0;
  for (std::int64_t s = 0; s < 2 * w.params().steps_per_cycle(); ++s) {
    w.step();
    if (!w.on_slice()) continue;
    const dem::Sample smp = w.sample();
    windows_with_force += smp.impulse_x[0] != 0;
    set.observe(smp, cycle);
    if (w.slice() == 0) ++cycle;
  }
  ASSERT_GT(windows_with_force, 0);
  ASSERT_EQ(w.particles().vx[0] == v0, false) << "the host never hit the left intruder";
  // The left intruder's own force (sides() entry 0), and the mean of both (force()): the right one was never
  // hit, so the mean carries half of it.
  const auto& pf = *set.pair();
  double total = 0, mean = 0;  // Σ over windows of F · window, in N·s
  for (int K = 0; K < c.bins; ++K) {
    total += pf.sides().sum(c.slices * c.bins + K, 0) * c.window() * c.intruder_weight();
    mean += pf.force().sum(c.slices * c.bins + K, 0) * c.window() * c.intruder_weight();
  }
  const double dp = 0.027 * (w.particles().vx[0] - v0);
  EXPECT_NEAR(total, dp, 1e-9 * std::fabs(dp));
  EXPECT_NEAR(mean, 0.5 * dp, 1e-9 * std::fabs(dp));
}

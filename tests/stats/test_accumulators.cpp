// Accumulators: standard errors against known variances, merging, saving; the EOS, the shock front and the
// force sign conventions on hand-made fields.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "stats/analysis.hpp"
#include "stats/block_sums.hpp"
#include "stats/eos.hpp"
#include "stats/stats_set.hpp"
#include "synthetic.hpp"

using namespace vb;

namespace {

using test::normal;
using test::random_bed;

void feed(stats::StatsSet& set, std::uint64_t seed, std::int64_t first_cycle, int cycles, int intruders) {
  Rng rng(seed);
  for (std::int64_t c = first_cycle; c < first_cycle + cycles; ++c)
    for (int k = 0; k < 20; ++k) set.observe(random_bed(rng, intruders).sample(k), c);
}

std::vector<unsigned char> bytes_of(const stats::StatsSet& s) {
  ByteWriter w;
  s.save(w);
  return w.data();
}

// Every field of two analyses agrees to rounding (merging adds sums in another order). The intruders' squared
// displacement over lags is the exception: a lag that spans the two halves exists only in the run fed both
// (a merged set has no displacement from one member's end to the other's start: Mobility).
void expect_same_analysis(const stats::Analysis& a, const stats::Analysis& b) {
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (std::size_t i = 0; i < a.fields.size(); ++i) {
    const Field &fa = a.fields[i], &fb = b.fields[i];
    ASSERT_EQ(fa.name, fb.name);
    if (fa.name == "intruder_msd_x") continue;
    ASSERT_EQ(fa.value.size(), fb.value.size());
    ASSERT_EQ(fa.error.size(), fb.error.size()) << fa.name;  // counts carry none
    EXPECT_EQ(fa.samples, fb.samples) << fa.name;
    for (std::size_t j = 0; j < fa.value.size(); ++j) {
      const double ea = j < fa.error.size() ? fa.error[j] : 0.0, eb = j < fb.error.size() ? fb.error[j] : 0.0;
      for (auto [x, y] : {std::pair{fa.value[j], fb.value[j]}, std::pair{ea, eb}}) {
        if (std::isnan(x)) {
          EXPECT_TRUE(std::isnan(y)) << fa.name << "[" << j << "]";
        } else {
          EXPECT_NEAR(x, y, 1e-11 * (std::fabs(x) + 1e-300) + 1e-300) << fa.name << "[" << j << "]";
        }
      }
    }
  }
}

}  // namespace

// AR(1) series x_t = φ x_{t−1} + ε_t: the variance of the mean of N values is σ²_x (1 + φ)/((1 − φ) N),
// σ²_x = σ²_ε / (1 − φ²), for blocks much longer than the correlation time (here 64 vs ~9 samples).
TEST(StatsErrors, BlockErrorMatchesKnownVarianceOfCorrelatedSeries) {
  const double phi = 0.8;
  const int n = 1 << 14, block = 64;
  const double expected = std::sqrt(1.0 / (1 - phi * phi) * (1 + phi) / (1 - phi) / n);
  Rng rng(11);
  double ratio = 0, neff = 0;
  const int reps = 30;
  for (int r = 0; r < reps; ++r) {
    stats::BlockSums b(1, 1);
    double v = 0;
    for (int t = 0; t < n; ++t) {
      v = phi * v + normal(rng);
      b.add(0, v);
      if ((t + 1) % block == 0) b.close_block(true);
    }
    const stats::Estimate e = b.estimate(0, 0);
    ratio += e.error / expected;
    neff += e.n_effective;
  }
  EXPECT_NEAR(ratio / reps, 1.0, 0.08);
  // Effective samples: N (1 − φ)/(1 + φ) ≈ 1820 of 16384.
  EXPECT_NEAR(neff / reps / (n * (1 - phi) / (1 + phi)), 1.0, 0.2);
}

// A bin visited a random part of the time (the separation bins): the ratio estimator's error over blocks with
// varying weights matches the scatter of the estimate over independent repetitions.
TEST(StatsErrors, VaryingBlockWeightsGiveTheTrueScatter) {
  Rng rng(5);
  const int reps = 300, blocks = 40, per_block = 50;
  double s = 0, s2 = 0, err2 = 0;
  for (int r = 0; r < reps; ++r) {
    stats::BlockSums b(2, 1);
    for (int k = 0; k < blocks; ++k) {
      const double p_in = rng.uniform(0.05, 0.6);  // the time in the bin drifts from block to block
      for (int t = 0; t < per_block; ++t) b.add(rng.uniform() < p_in ? 0 : 1, 3.0 + normal(rng));
      b.close_block(true);
    }
    const stats::Estimate e = b.estimate(0, 0);
    s += e.mean;
    s2 += e.mean * e.mean;
    err2 += e.error * e.error;
  }
  const double scatter = std::sqrt(s2 / reps - (s / reps) * (s / reps));
  EXPECT_NEAR(std::sqrt(err2 / reps) / scatter, 1.0, 0.12);
}

TEST(StatsErrors, OneBlockHasNoError) {
  stats::BlockSums b(2, 1);
  for (int t = 0; t < 10; ++t) b.add(0, t);
  b.close_block(true);
  b.add(1, 1.0);  // group 1 only in the second block
  b.close_block(true);
  EXPECT_TRUE(std::isfinite(b.estimate(0, 0).mean));
  EXPECT_TRUE(std::isnan(b.estimate(1, 0).error)) << "a group seen in one block only has no error estimate";
}

TEST(StatsMerge, TwoHalvesEqualOneAccumulatorFedBoth) {
  for (int intruders : {0, 1, 2}) {
    stats::Observers obs{.lab = intruders == 0, .single = intruders == 1, .pair = intruders == 2};
    stats::Config c = test::small_config(obs, intruders);
    c.block_cycles = 3;
    c.derive(0.02, 0);
    stats::StatsSet whole(c), a(c), b(c);
    feed(whole, 1, 0, 9, intruders);
    feed(whole, 2, 9, 9, intruders);  // cycle 9 starts a new block: the same blocks as the halves
    feed(a, 1, 0, 9, intruders);
    feed(b, 2, 9, 9, intruders);
    stats::StatsSet m = a;
    m.merge(b);
    EXPECT_EQ(m.samples(), whole.samples());
    EXPECT_EQ(m.blocks(), whole.blocks());
    expect_same_analysis(stats::analyse(m, nullptr), stats::analyse(whole, nullptr));
  }
}

TEST(StatsMerge, IsAssociative) {
  const stats::Config c = test::small_config({.pair = true}, 2);
  stats::StatsSet a(c), b(c), d(c);
  feed(a, 7, 0, 4, 2);
  feed(b, 8, 0, 5, 2);
  feed(d, 9, 0, 3, 2);
  stats::StatsSet left = a, bc = b;
  left.merge(b);
  left.merge(d);  // (a + b) + d
  bc.merge(d);
  stats::StatsSet right = a;
  right.merge(bc);  // a + (b + d)
  EXPECT_EQ(left.runs(), 3);
  EXPECT_EQ(left.blocks(), right.blocks());
  expect_same_analysis(stats::analyse(left, nullptr), stats::analyse(right, nullptr));
}

TEST(StatsMerge, RefusesDifferentConfigurationsNamingThem) {
  const stats::Config c = test::small_config({.pair = true}, 2);
  stats::Config other = c;
  other.intruder_diameter = 0.004;
  other.derive(0.02, 0);
  stats::StatsSet a(c), b(other);
  try {
    a.merge(b);
    FAIL() << "merged statistics of different intruders";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("intruders.diameter"), std::string::npos) << e.what();
  }
  stats::Config taller = c;
  taller.derive(0.03, 0);
  try {
    a.merge(stats::StatsSet(taller));
    FAIL() << "merged statistics of different grids";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stats.height"), std::string::npos) << e.what();
  }
}

// Save, load, continue: bit for bit the same as never stopping (the checkpoint's "stats" section).
TEST(StatsMerge, SavedStatisticsContinueBitForBit) {
  const stats::Config c = test::small_config({.single = true}, 1);
  stats::StatsSet whole(c), part(c);
  Rng r1(3), r2(3);
  for (int cyc = 0; cyc < 6; ++cyc)
    for (int k = 0; k < 20; ++k) {
      whole.observe(random_bed(r1, 1).sample(k), cyc);
      if (cyc == 3 && k == 7) {  // mid-block, mid-cycle
        const auto b = bytes_of(part);
        ByteReader r(b.data(), b.size(), "test");
        part = stats::StatsSet::load(r);
      }
      part.observe(random_bed(r2, 1).sample(k), cyc);
    }
  EXPECT_EQ(bytes_of(whole), bytes_of(part));
  auto b = bytes_of(whole);
  b.resize(b.size() - 9);
  ByteReader r(b.data(), b.size(), "truncated");
  EXPECT_THROW(stats::StatsSet::load(r), Error);
}

// The right intruder's height per bin and slice (layout 3), and statistics written before it (layout 2):
// they load, analyse (without intruder_z2_b<K>) and merge, but cannot be continued.
TEST(StatsMerge, RightHeightAndLayoutTwoStatistics) {
  const stats::Config c = test::small_config({.pair = true}, 2);
  stats::StatsSet set(c);
  feed(set, 11, 0, 12, 2);
  const stats::Analysis a = stats::analyse(set, nullptr);
  int right = 0;
  for (const Field& f : a.fields) {
    if (f.name.rfind("intruder_z_b", 0) != 0) continue;
    const std::string bin = f.name.substr(std::string("intruder_z_b").size());
    const Field* z2 = a.find("intruder_z2_b" + bin);
    ASSERT_NE(z2, nullptr) << f.name;
    ASSERT_EQ(z2->value.size(), f.value.size());
    for (int k = 0; k < c.slices; ++k) {
      const auto g = set.pair()->group(k, std::stoi(bin));
      EXPECT_EQ(z2->value[k], set.pair()->right_height().estimate(g, 0).mean);
      EXPECT_NE(z2->value[k], f.value[k]);  // random heights: the two differ
    }
    ++right;
  }
  EXPECT_GT(right, 0);

  // Layout 2: without the pair's right-height flag and sums (and the kept blocks of layout 4).
  ByteWriter w2;
  set.save(w2, 2);
  const std::vector<unsigned char> old = w2.data();
  ByteReader r(old.data(), old.size(), "layout 2");
  stats::StatsSet loaded = stats::StatsSet::load(r);
  EXPECT_FALSE(loaded.pair()->has_right_height());
  EXPECT_NE(loaded.cannot_continue().find("layout 2"), std::string::npos) << loaded.cannot_continue();
  EXPECT_TRUE(set.cannot_continue().empty());
  Rng more(1);
  EXPECT_THROW(loaded.observe(random_bed(more, 2).sample(0), 12), Error);
  // Its analysis: every field of the new one but the right heights (and layout 4's mobility and period
  // check), the same numbers; the occupancy masks differ where the right intruder's joined pixels follow its
  // own height, which layout 2 does not have.
  stats::Analysis without = a;
  std::erase_if(without.fields, [](const Field& f) {
    return f.name.rfind("intruder_z2_b", 0) == 0 || f.name.rfind("occupied2_b", 0) == 0 ||
           f.name == "intruder_msd_x" || f.name.rfind("com_z_", 0) == 0 ||
           f.name.rfind("force_md_left", 0) == 0 || f.name.rfind("force_md_right", 0) == 0 ||
           f.name.rfind("force_md_asymmetry", 0) == 0 || f.name.rfind("gap_k_", 0) == 0;
  });
  stats::Analysis old_analysis = stats::analyse(loaded, nullptr);
  std::erase_if(old_analysis.fields, [](const Field& f) { return f.name.rfind("occupied2_b", 0) == 0; });
  expect_same_analysis(old_analysis, without);
  // Layout 4: the right height and kept blocks, without both intruders' forces (layout 5): it analyses with
  // the mean force it holds, and a note says whose force that is.
  ByteWriter w4;
  set.save(w4, 4);
  ByteReader r4(w4.data().data(), w4.data().size(), "layout 4");
  const stats::StatsSet four = stats::StatsSet::load(r4);
  EXPECT_TRUE(four.pair()->has_right_height());
  EXPECT_FALSE(four.pair()->has_sides());
  EXPECT_TRUE(set.pair()->has_sides());
  const stats::Analysis a4 = stats::analyse(four, nullptr);
  EXPECT_EQ(a4.find("force_md_left_mean"), nullptr);
  bool noted = false;
  for (const auto& n : a4.notes) noted = noted || n.find("left intruder's alone") != std::string::npos;
  EXPECT_TRUE(noted);
  // Saved again (the current layout, flag 0) it stays without; merged with a full set the union has none
  // either way.
  const auto again = bytes_of(loaded);
  ByteReader r2(again.data(), again.size(), "again");
  EXPECT_FALSE(stats::StatsSet::load(r2).pair()->has_right_height());
  stats::StatsSet ab = set, ba = loaded;
  ab.merge(loaded);
  ba.merge(set);
  EXPECT_FALSE(ab.pair()->has_right_height());
  EXPECT_FALSE(ba.pair()->has_right_height());
  expect_same_analysis(stats::analyse(ab, nullptr), stats::analyse(ba, nullptr));
  stats::StatsSet both = set;
  both.merge(set);
  EXPECT_TRUE(both.pair()->has_right_height());
}

TEST(StatsEos, PressureAndClipping) {
  const double nc = 2.0 / std::sqrt(3.0), area = 4e-6;
  EXPECT_NEAR(nc, 1.1547, 1e-4);
  const stats::Pressure p = stats::eos_pressure(0.5, 1e-6, nc, 0.95, area);
  EXPECT_NEAR(p.p, 2 * (1e-6 / area) * (nc + 0.5) / (nc - 0.5), 1e-12);
  EXPECT_FALSE(p.clipped);
  // The derivatives against finite differences.
  const double h = 1e-6;
  EXPECT_NEAR(p.dp_dn,
              (stats::eos_pressure(0.5 + h, 1e-6, nc, 0.95, area).p -
               stats::eos_pressure(0.5 - h, 1e-6, nc, 0.95, area).p) /
                  (2 * h),
              1e-5 * p.dp_dn);
  EXPECT_NEAR(p.dp_dk, p.p / 1e-6, 1e-9 * p.dp_dk);
  const stats::Pressure q = stats::eos_pressure(1.2, 1e-6, nc, 0.95, area);
  EXPECT_TRUE(q.clipped);
  EXPECT_NEAR(q.p, 2 * 0.25 * (1.95 / 0.05), 1e-9);
  EXPECT_EQ(q.dp_dn, 0.0);
}

TEST(StatsEos, ShockFrontIsTheSteepestDescentOfK) {
  // A kinetic-energy step falling off around z* (logistic): −dK/dz peaks at z*, also between pixel centres.
  for (double zs : {0.0110, 0.0117, 0.0123}) {
    std::vector<double> k(20);
    for (int r = 0; r < 20; ++r) {
      const double z = (r + 0.5) * 0.002;
      k[r] = 5.0 / (1.0 + std::exp((z - zs) / 0.0025)) + 0.3;
    }
    EXPECT_NEAR(stats::shock_height(k, 0.0, 0.002), zs, 0.25 * 0.002) << zs;
  }
}

// The shock front rule (eos.hpp): a peak of −dK/dz inside the bed is found, with its prominence; the free
// surface's drop is not a front; a peak within the noise is not significant.
namespace {
struct Profile {
  std::vector<double> k, err, n;
};
// 20 rows of 2 mm, ten layers of hosts (n = 1 per pixel) with a density tail above row 9; K ∝ n, plus a
// front: a K step of height `step` falling off around zs.
Profile bed_profile(double step, double zs, double noise) {
  Profile p;
  for (int r = 0; r < 20; ++r) {
    const double z = (r + 0.5) * 0.002;
    p.n.push_back(r < 9 ? 1.0 : std::exp(-(r - 8.0)));
    p.k.push_back(p.n.back() * (2.0 + step / (1.0 + std::exp((z - zs) / 0.002))));
    p.err.push_back(noise);
  }
  return p;
}
}  // namespace

TEST(StatsEos, ShockFrontInsideTheBed) {
  const Profile p = bed_profile(5.0, 0.009, 0.01);
  const stats::ShockFront f = stats::shock_front(p.k, p.err, p.n, 1.0, 0.0, 0.002, 50, 1);
  // One layer (1 host per pixel column) lies above the surface: rows 9… hold Σ e^-(r-8) ≈ 0.58, so the
  // surface lies inside row 8, 0.42 of a pixel below its top.
  EXPECT_NEAR(f.surface, 0.002 * (9 - 0.418), 1e-4);
  EXPECT_NEAR(f.z, 0.009, 0.001);
  EXPECT_TRUE(f.significant) << f.significance;
  EXPECT_GT(f.prominence, 0);
  // Noise-free rows: the prominence error is linear in them, so 100× the error is 100× less significant.
  const Profile q = bed_profile(5.0, 0.009, 1.0);
  const stats::ShockFront g = stats::shock_front(q.k, q.err, q.n, 1.0, 0.0, 0.002, 50, 1);
  EXPECT_NEAR(g.prominence, f.prominence, 1e-9 * f.prominence);
  EXPECT_NEAR(g.significance * 100, f.significance, 1e-6 * f.significance);
}

TEST(StatsEos, NoShockFrontWhereOnlyTheSurfaceDrops) {
  // K ∝ n with a uniform temperature: −dK/dz is largest where the density falls, at the surface.
  const Profile p = bed_profile(0.0, 0.0, 0.01);
  const stats::ShockFront f = stats::shock_front(p.k, p.err, p.n, 1.0, 0.0, 0.002, 50, 1);
  EXPECT_FALSE(std::isfinite(f.z));
  EXPECT_FALSE(f.significant);
  EXPECT_EQ(f.prominence, 0.0);
  // A front at the surface row is the surface's drop, not a front inside the bed.
  const Profile s = bed_profile(5.0, 0.019, 0.01);
  EXPECT_FALSE(stats::shock_front(s.k, s.err, s.n, 1.0, 0.0, 0.002, 50, 1).significant);
}

TEST(StatsEos, AShockPeakWithinTheNoiseIsNotSignificant) {
  // A step of 2 against row errors of 0.2: the peak is found (and would be significant with errors of 0.01)
  // but its prominence is below 3σ.
  const Profile p = bed_profile(2.0, 0.009, 0.2);
  const stats::ShockFront f = stats::shock_front(p.k, p.err, p.n, 1.0, 0.0, 0.002, 50, 1);
  EXPECT_TRUE(std::isfinite(f.z));
  EXPECT_LT(f.significance, stats::kShockSignificance);
  EXPECT_FALSE(f.significant);
  const Profile q = bed_profile(2.0, 0.009, 0.01);
  EXPECT_TRUE(stats::shock_front(q.k, q.err, q.n, 1.0, 0.0, 0.002, 50, 1).significant);
}

// Sign conventions on hand-made fields: hosts with kinetic energy in the pixel just left of the left intruder
// push it towards the other: EOS force positive (attraction); an impulse towards the other: MD force
// positive.
TEST(StatsEos, AttractionIsPositive) {
  for (int side : {-1, +1}) {
    stats::Config c = test::small_config({.pair = true}, 2);
    c.width = 0.06;
    c.derive(0.02, 0);
    stats::StatsSet set(c);
    for (int cyc = 0; cyc < 2; ++cyc)
      for (int k = 0; k < 20; ++k) {
        test::SyntheticBed bed;
        bed.width = 0.06;
        bed.intruder(0.010, 0.009, side * 1e-5);   // left, impulse towards (+1) or away from (−1) the other
        bed.intruder(0.031, 0.009, -side * 1e-5);  // 21 mm right (bin 3), its mirror image
        const double vx = 0.1 + 0.01 * cyc;
        bed.host(0.010 + side * 0.0045 * -1, 0.0091, vx);  // the pixel just left (side −1: just right)
        set.observe(bed.sample(k), cyc);
      }
    const stats::Analysis a = stats::analyse(set, nullptr);
    const Field* eos = a.find("force_eos");
    const Field* md = a.find("force_md");
    ASSERT_TRUE(eos && md);
    const double fe = eos->value[eos->offset({3, 4})], fm = md->value[md->offset({3, 4})];
    EXPECT_EQ(fe > 0, side > 0) << "EOS force " << fe << " with hosts on side " << -side;
    EXPECT_EQ(fm > 0, side > 0) << "MD force " << fm;
    // The EOS force is (P_left − P_right) D / W_I with P from the one host pixel.
    const double k_host = 0.5 * 0.003 * (0.1 * 0.1 + 0.11 * 0.11) / 2;  // K̄ of the pixel over the two cycles
    const double p = 2 * k_host / 4e-6 * (c.n_c_per_pixel() + 1) / (c.n_c_per_pixel() - 1);
    EXPECT_NEAR(std::fabs(fe), p * 0.006 / (0.027 * 9.81), 1e-9 * p);
    EXPECT_NEAR(fm, side * 1e-5 / c.window() / (0.027 * 9.81), 1e-9);
  }
}

// The band against the reference: where the reference puts one host in every pixel of the intruder's three
// rows and the run lacks one host in one column, Δn₁ there is −1/3 per pixel and Δn₁/n̄₀ = −1/3.
TEST(StatsAnalysis, BandDepletionAgainstTheReferenceOverTheSameRows) {
  const stats::Config cr = test::small_config({.lab = true}, 0);
  const stats::Config cs = test::small_config({.single = true}, 1);
  stats::StatsSet ref(cr), run(cs);
  const double x0 = 0.0105, z0 = 0.0099;  // rows 3, 4, 5 (centres 7, 9, 11 mm)
  for (int cyc = 0; cyc < 2; ++cyc)
    for (int k = 0; k < 20; ++k) {
      test::SyntheticBed full, one;
      one.intruder(x0, z0);
      for (int r = 3; r <= 5; ++r)
        for (int a = 0; a < cr.nx; ++a) {
          const double x = (a + 0.5) * 0.002, z = (r + 0.5) * 0.002;
          full.host(x, z);
          const int col = stats::relative_column(x, x0, cs);
          if (!(col == cs.half() + 2 && r == 4)) one.host(x, z);
        }
      ref.observe(full.sample(k), cyc);
      run.observe(one.sample(k), cyc);
    }
  const stats::Analysis a = stats::analyse(run, &ref);
  const Field* d = a.find("dband1");
  const Field* rel = a.find("dband1_rel_mean");
  ASSERT_TRUE(d && rel);
  const int h = cs.half();
  EXPECT_NEAR(d->value[d->offset({4, std::size_t(h + 2)})], -1.0 / 3, 1e-12);
  EXPECT_NEAR(d->value[d->offset({4, std::size_t(h + 3)})], 0.0, 1e-12);
  EXPECT_NEAR(rel->value[h + 2], -1.0 / 3, 1e-12);
  EXPECT_NEAR(rel->value[h - 3], 0.0, 1e-12);
}

// Issue 14, defect 2: the memory the plan reports and Config::derive bounds is what the observers allocate.
// The saved accumulators (every sum, no scratch) are an independent measure of it: the estimate must follow
// them.
TEST(MemoryBound, TheEstimateFollowsWhatTheObserversHold) {
  struct Case {
    stats::Observers obs;
    int intruders;
  };
  for (const Case& k : {Case{{true, false, false, false}, 0}, Case{{false, true, false, false}, 1},
                        Case{{false, false, true, false}, 2}, Case{{false, false, false, true}, 5}}) {
    const stats::Config c = test::small_config(k.obs, k.intruders);
    const stats::StatsSet set(c);
    ByteWriter w;
    set.save(w);
    const double saved = static_cast<double>(w.data().size()), est = c.accumulator_bytes();
    // The estimate adds the scratch grids (2 × nz × nx doubles) and leaves out the save's small headers.
    EXPECT_GT(est + 1024, 0.9 * saved)
        << k.intruders << " intruders: saved " << saved << " B, estimated " << est;
    EXPECT_LT(est, 1.1 * saved + 16.0 * c.nx * c.nz + 4096) << k.intruders << " intruders";
    EXPECT_GE(c.peak_bytes(), 2 * est);
  }
}

TEST(MemoryBound, AGridBeyondTheLimitIsRefusedNamingTheKeys) {
  stats::Config c = test::small_config({false, false, true, false}, 2);
  c.pixel = 2e-5;  // 1000 × 1000 pixels, 20 slices, 2 bins: ~18 GB
  try {
    c.derive(0.02, 0);
    FAIL() << "a grid needing " << c.peak_bytes() << " B was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stats.pixel"), std::string::npos) << m;
    EXPECT_NE(m.find("GB"), std::string::npos) << m;
  }
  c.pixel = 1e-300;  // a pixel count no int holds: an error, not an overflow
  EXPECT_THROW(c.derive(0.02, 0), Error);
}

// Issue 23: Fig 4's ΔK₂ between and outside the pair from the gap accumulator's own blocks (PairFrame::gap_k,
// statistics layout 7). A synthetic bed puts hosts of known v_x between the intruders, just outside them and
// where neither region reaches; the K gap is then known exactly, and its block errors are the batch-means
// error of the per-block values. Statistics of layout 6 load, analyse, resume and merge without it; the Fig 4
// contrast claims judge the K gap where a run has it and the maps' dk2_contrast where it has not.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "claims_synth.hpp"
#include "core/bytes.hpp"
#include "stats/analysis.hpp"
#include "stats/claims.hpp"
#include "stats/stats_set.hpp"
#include "synthetic.hpp"

using namespace vb;

namespace {

constexpr int kBlocks = 6;
constexpr double kHostMass = 0.003;  // kg, SyntheticBed::host
// Intruders at x = 15 and 36 mm, both at z = 8 mm: separation 21 mm (bin 3 of D = 6 mm), gap g = 15 mm. The
// regions (u from the left outer region's edge): outside left [−3, 12) mm (wrapped), between [18, 33) mm,
// outside right [39, 54) mm, each g · D = 90 mm² = 22.5 pixel areas (2 mm pixels); the band 5 … 11 mm.
constexpr double kXL = 0.015, kXR = 0.036, kZ = 0.008, kPixelsPerRegion = 22.5;

// The bed 60 mm wide (30 columns, 5 separation bins), the small grid's rows.
stats::Config wide_config() {
  stats::Config c = test::small_config({.pair = true}, 2);
  c.width = 0.06;
  c.derive(0.02, 0);
  return c;
}

// Block b's host speeds (m/s): two hosts between at ±v_b, one outside on each side at v_b and one more on
// the right at u_b = 0.2 (b odd) or 0: between and outside move together from block to block, so the
// contrast's error is not their errors in quadrature.
double v_between(int b) {
  return 0.5 + 0.1 * b;
}
double u_out(int b) {
  return b % 2 ? 0.2 : 0.0;
}

test::SyntheticBed bed_of(int b) {
  test::SyntheticBed bed;
  bed.width = 0.06;
  bed.intruder(kXL, kZ);
  bed.intruder(kXR, kZ);
  bed.host(0.020, 0.007, v_between(b));
  bed.host(0.030, 0.010, -v_between(b));
  bed.host(0.059, 0.006, v_between(b));  // the left outer region, across the periodic seam
  bed.host(0.045, 0.009, -v_between(b));
  bed.host(0.050, 0.007, u_out(b));
  // Counted nowhere: above the band, inside an intruder's columns, beyond the right outer region.
  bed.host(0.025, 0.0115, 5.0);
  bed.host(0.0135, 0.008, 5.0);
  bed.host(0.056, 0.008, 5.0);
  return bed;
}

stats::StatsSet fed(int first_block, int blocks) {
  stats::StatsSet s(wide_config());
  for (int b = first_block; b < first_block + blocks; ++b)
    for (int k = 0; k < 20; ++k) s.observe(bed_of(b).sample(k), b);
  return s;
}

// The K gap's entries of block b in µJ per pixel area: between, outside, between − outside.
std::array<double, 3> k_of_block(int b) {
  const double half_m = 0.5 * kHostMass * 1e6;
  const double between = half_m * 2 * v_between(b) * v_between(b) / kPixelsPerRegion;
  const double outside =
      half_m * (2 * v_between(b) * v_between(b) + u_out(b) * u_out(b)) / (2 * kPixelsPerRegion);
  return {between, outside, between - outside};
}

// Batch means over blocks 0 … B − 1 of entry q: the mean and σ = √(Σ (x_b − x̄)² / (B (B − 1))).
std::pair<double, double> batch_means(int q) {
  double m = 0, ss = 0;
  for (int b = 0; b < kBlocks; ++b) m += k_of_block(b)[q] / kBlocks;
  for (int b = 0; b < kBlocks; ++b) ss += std::pow(k_of_block(b)[q] - m, 2);
  return {m, std::sqrt(ss / (kBlocks * (kBlocks - 1.0)))};
}

const char* const kFields[3] = {"gap_k_between", "gap_k_outside", "gap_k_contrast"};

bool has_note(const stats::Analysis& a, const std::string& part) {
  for (const auto& n : a.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(StatsGapK, KnownSpeedsGiveTheKGapAndItsBatchMeansErrors) {
  const stats::StatsSet s = fed(0, kBlocks);
  ASSERT_TRUE(s.pair()->has_gap_k());
  stats::Analysis a = stats::analyse(s, nullptr);
  stats::add_replicas(a, s, nullptr);
  EXPECT_FALSE(has_note(a, "no K gap"));
  // Block 0: between 2 · ½ m (0.5 m/s)² / 22.5 = 33.3 µJ per pixel area, outside the same over 45.
  EXPECT_NEAR(k_of_block(0)[0], 100.0 / 3, 1e-12);
  EXPECT_NEAR(k_of_block(0)[1], 50.0 / 3, 1e-12);
  const int bin = 3;
  for (int q = 0; q < 3; ++q) {
    const Field* f = a.find(kFields[q]);
    const Field* fm = a.find(std::string(kFields[q]) + "_mean");
    ASSERT_TRUE(f && fm) << kFields[q];
    EXPECT_EQ(f->units, "µJ per pixel");
    const auto [mean, sigma] = batch_means(q);
    for (int k : {0, 4, 8, 19}) {
      const std::size_t i = f->offset({std::size_t(bin), std::size_t(k)});
      EXPECT_NEAR(f->value[i], mean, 1e-9 * std::fabs(mean)) << kFields[q] << " k = " << k;
      EXPECT_NEAR(f->error[i], sigma, 1e-9 * sigma) << kFields[q] << " k = " << k;
    }
    EXPECT_NEAR(fm->value[bin], mean, 1e-9 * std::fabs(mean)) << kFields[q];
    EXPECT_NEAR(fm->error[bin], sigma, 1e-9 * sigma) << kFields[q];
    // The bins the pair never visits have no value.
    EXPECT_TRUE(std::isnan(fm->value[1])) << kFields[q];
    // Replicas, one per block: the error becomes theirs, which for a mean is the batch-means one.
    ASSERT_EQ(fm->jack_groups, std::vector<int>{kBlocks}) << kFields[q];
  }
  // Between and outside move together: the contrast's own error is below their errors in quadrature.
  const Field& c = *a.find("gap_k_contrast_mean");
  EXPECT_LT(c.error[bin], 0.5 * std::hypot(batch_means(0).second, batch_means(1).second));
  // The density gap from the same samples: 2 hosts over 22.5 pixel areas between, 3 over 45 outside.
  const Field& n = *a.find("gap_contrast_mean");
  EXPECT_NEAR(n.value[bin], 2 / 22.5 - 3 / 45.0, 1e-12);
}

TEST(StatsGapK, LayoutSixStatisticsHaveNoKGapAndGoOnWithout) {
  const stats::StatsSet s = fed(0, kBlocks);
  ByteWriter w6;
  s.save(w6, 6);
  ByteReader r6(w6.data().data(), w6.data().size(), "layout 6");
  stats::StatsSet old = stats::StatsSet::load(r6);
  ASSERT_FALSE(old.pair()->has_gap_k());
  const stats::Analysis a = stats::analyse(old, nullptr), full = stats::analyse(s, nullptr);
  for (const char* name : kFields) {
    EXPECT_EQ(a.find(name), nullptr) << name;
    EXPECT_EQ(a.find(std::string(name) + "_mean"), nullptr) << name;
  }
  EXPECT_TRUE(has_note(a, "no K gap"));
  // Every other field as the layout-7 analysis has it (same fields, same numbers).
  EXPECT_EQ(a.fields.size() + 6, full.fields.size());
  for (const Field& f : a.fields) {
    const Field* g = full.find(f.name);
    ASSERT_NE(g, nullptr) << f.name;
    ASSERT_EQ(f.value.size(), g->value.size()) << f.name;
    for (std::size_t i = 0; i < f.value.size(); ++i) {
      if (!std::isnan(f.value[i])) {
        EXPECT_EQ(f.value[i], g->value[i]) << f.name << "[" << i << "]";
      }
    }
  }
  // A resume goes on without the K gap (not refused): the density gap takes the new samples.
  EXPECT_TRUE(old.cannot_continue().empty()) << old.cannot_continue();
  const double before = old.pair()->gap().weight(old.pair()->group(4, 3));
  for (int k = 0; k < 20; ++k) old.observe(bed_of(kBlocks).sample(k), kBlocks);
  old.close_block();
  EXPECT_FALSE(old.pair()->has_gap_k());
  EXPECT_EQ(old.pair()->gap().weight(old.pair()->group(4, 3)), before + 1);
  // Saved again in this layout it stays without (flag 0); merged with a layout-7 set the union drops it,
  // whichever comes first.
  ByteWriter w7;
  old.save(w7);
  ByteReader r7(w7.data().data(), w7.data().size(), "again");
  EXPECT_FALSE(stats::StatsSet::load(r7).pair()->has_gap_k());
  stats::StatsSet ab = fed(0, 3), ba = old;
  ab.merge(old);
  ba.merge(fed(0, 3));
  EXPECT_FALSE(ab.pair()->has_gap_k());
  EXPECT_FALSE(ba.pair()->has_gap_k());
  // Two layout-7 sets keep it, and their union's K gap is both sets' blocks.
  stats::StatsSet both = fed(0, 3);
  both.merge(fed(3, 3));
  ASSERT_TRUE(both.pair()->has_gap_k());
  const Field& m = *stats::analyse(both, nullptr).find("gap_k_contrast_mean");
  EXPECT_NEAR(m.value[3], batch_means(2).first, 1e-9 * std::fabs(batch_means(2).first));
  EXPECT_NEAR(m.error[3], batch_means(2).second, 1e-9 * batch_means(2).second);
  // A layout-7 set saves and loads its K gap.
  ByteWriter wn;
  s.save(wn);
  ByteReader rn(wn.data().data(), wn.data().size(), "layout 7");
  const stats::StatsSet again = stats::StatsSet::load(rn);
  ASSERT_TRUE(again.pair()->has_gap_k());
  EXPECT_EQ(again.pair()->gap_k().estimate(again.pair()->group(4, 3), 2).mean,
            s.pair()->gap_k().estimate(s.pair()->group(4, 3), 2).mean);
}

// ΔK₂ between and outside against the reference (gap_dk_*): a run that holds exactly the reference's hosts
// (one in every pixel of rows 0–4, row r at v_x = 0.2 (r + 1) m/s), plus one host between the intruders at
// 1 m/s in a row every band covers, with the pair at 5 mm in even blocks (band rows 1–3) and 7 mm in odd ones
// (rows 2–4). The regions are 7 columns wide (separation 20 mm, gap 14 mm) and the band 3 rows high, so each
// block's K gap less the reference over the same rows is exactly that host's ½ m v² / 21 pixel areas between
// and 0 outside: zero block errors, while gap_k_between itself moves with the rows.
TEST(StatsGapK, AgainstTheReferenceTheBandsRowsCancelBlockByBlock) {
  stats::Config cr = test::small_config({.lab = true}, 0);
  cr.width = 0.06;
  cr.derive(0.02, 0);
  const stats::Config cs = wide_config();
  stats::StatsSet ref(cr), run(cs);
  auto layered = [&](test::SyntheticBed& b) {
    b.width = 0.06;
    for (int r = 0; r <= 4; ++r)
      for (int a = 0; a < cr.nx; ++a) b.host((a + 0.5) * 0.002, (r + 0.5) * 0.002, 0.2 * (r + 1));
  };
  for (int cyc = 0; cyc < kBlocks; ++cyc)
    for (int k = 0; k < 20; ++k) {
      test::SyntheticBed full, two;
      layered(full);
      layered(two);
      const double z = cyc % 2 ? 0.007 : 0.005;
      two.intruder(0.015, z);
      two.intruder(0.035, z);
      two.host(0.025, 0.0055, 1.0);
      ref.observe(full.sample(k), cyc);
      run.observe(two.sample(k), cyc);
    }
  ref.close_block();
  run.close_block();
  const stats::Analysis a = stats::analyse(run, &ref);
  const Field* between = a.find("gap_dk_between");
  const Field* outside = a.find("gap_dk_outside");
  const Field* bm = a.find("gap_dk_between_mean");
  const Field* om = a.find("gap_dk_outside_mean");
  const Field* raw = a.find("gap_k_between_mean");
  ASSERT_TRUE(between && outside && bm && om && raw);
  const double extra = 0.5 * kHostMass * 1.0 * 1e6 / 21;  // 71.4 µJ per pixel area
  const int bin = 3;
  for (int k : {0, 4, 8}) {
    const std::size_t i = between->offset({std::size_t(bin), std::size_t(k)});
    EXPECT_NEAR(between->value[i], extra, 1e-9 * extra) << k;
    EXPECT_NEAR(between->error[i], 0, 1e-9 * extra) << k;
    EXPECT_NEAR(outside->value[i], 0, 1e-9 * extra) << k;
    EXPECT_NEAR(outside->error[i], 0, 1e-9 * extra) << k;
  }
  EXPECT_NEAR(bm->value[bin], extra, 1e-9 * extra);
  EXPECT_NEAR(bm->error[bin], 0, 1e-9 * extra);
  EXPECT_NEAR(om->value[bin], 0, 1e-9 * extra);
  EXPECT_NEAR(om->error[bin], 0, 1e-9 * extra);
  // The K gap itself: rows 1–3 (½ m (0.4² + 0.6² + 0.8²) / 3 = 580 µJ) and rows 2–4 (½ m (0.6² + 0.8² + 1²)
  // / 3 = 1000 µJ) in turn, its batch-means error half their difference over √(B − 1).
  const double k13 = 0.5 * kHostMass * 1e6 * (0.16 + 0.36 + 0.64) / 3 + extra;
  const double k24 = 0.5 * kHostMass * 1e6 * (0.36 + 0.64 + 1.0) / 3 + extra;
  EXPECT_NEAR(raw->value[bin], 0.5 * (k13 + k24), 1e-9 * k24);
  EXPECT_NEAR(raw->error[bin], 0.5 * (k24 - k13) / std::sqrt(kBlocks - 1.0), 1e-9 * k24);
  // Without a reference there is nothing to take the expectation from.
  EXPECT_EQ(stats::analyse(run, nullptr).find("gap_dk_between"), nullptr);
}

namespace {

// The two-intruder run of the Fig 4 claims: the maps' ΔK₂ tables with propagated errors (no replicas) at
// `map_sign` × (−2 at k = 4, +2 at k = 8) ± 0.5, and, unless `with_gap` is false, gap_k_contrast at
// `gap_sign` × (−1 at k = 4, +1 at k = 8) with 12 block replicas of spread ± 0.1, and gap_dk_between and
// gap_dk_outside the same.
test::Synth fig4_run(double map_sign, double gap_sign, bool with_gap) {
  test::Synth r("two", 2, 0.9);
  auto f = [=](int, int k) { return test::Entry{map_sign * (k == 4 ? -2.0 : (k == 8 ? 2.0 : 0.0)), 0.5}; };
  r.table("dk2_between", f).table("dk2_contrast", f).table("dk2_outside", f);
  r.scalar("blocks", 12, 0);
  if (!with_gap) return r;
  auto g = [=](int, int k) { return test::Entry{gap_sign * (k == 4 ? -1.0 : (k == 8 ? 1.0 : 0.0)), 0.1}; };
  for (const char* name : {"gap_k_contrast", "gap_dk_between", "gap_dk_outside"}) {
    r.table(name, g);
    // Replicas j = 0 … 11 of a mean over 12 blocks whose block values are v + d_j, Σ d_j = 0: each replica
    // v − d_j / 11, so the jackknife error is √(Σ d_j² / (12 · 11)) = 0.1.
    Field& t = r.run.fields.back();
    const int B = 12;
    for (int j = 0; j < B; ++j) {
      const double d = (j % 2 ? 1 : -1) * 0.1 * std::sqrt(B * (B - 1.0) / B);
      for (double v : t.value) t.jack.push_back(v - d / (B - 1));
    }
    t.jack_groups = {B};
  }
  return r;
}

const stats::Claim& claim(const std::string& id) {
  for (const auto& c : stats::paper_claims())
    if (c.id == id) return c;
  throw std::runtime_error("no claim " + id);
}

}  // namespace

TEST(ClaimsGapK, TheFig4ContrastsComeFromTheKGapWhereTheRunHasIt) {
  using stats::Verdict;
  for (const char* id : {"fig4b_more_negative", "fig4c_positive", "fig4c_more_positive"}) {
    // The maps say the opposite of the gap: the verdict follows the gap.
    const test::Synth gap_holds = fig4_run(-1, 1, true), gap_fails = fig4_run(1, -1, true);
    const auto ra = stats::evaluate_claim(claim(id), {&gap_holds.run});
    const auto rr = stats::evaluate_claim(claim(id), {&gap_fails.run});
    EXPECT_EQ(ra.verdict, Verdict::reproduced) << id << ": " << ra.note;
    EXPECT_EQ(rr.verdict, Verdict::contradicted) << id << ": " << rr.note;
    // The headline is the gap's ±1 with its replicas' error (0.1, ν = 11); the maps' contrast (±2 ± 0.5,
    // propagated) beside it.
    ASSERT_GE(ra.numbers.size(), 2u) << id;
    EXPECT_NE(ra.numbers[0].name.find("gap accumulator"), std::string::npos) << ra.numbers[0].name;
    EXPECT_NEAR(std::fabs(ra.numbers[0].value), 1.0, 1e-12) << id;
    EXPECT_NEAR(ra.numbers[0].error, 0.1, 1e-9) << id;
    EXPECT_EQ(ra.numbers[0].origin.source, "blocks (jackknife, 12)") << id;
    EXPECT_NEAR(ra.numbers[0].origin.dof, 11, 1e-9) << id;
    EXPECT_NE(ra.numbers[1].name.find("propagated"), std::string::npos) << ra.numbers[1].name;
    EXPECT_NEAR(std::fabs(ra.numbers[1].value), 2.0, 1e-12) << id;
    EXPECT_EQ(ra.numbers[1].origin.source.rfind("propagated", 0), 0u) << ra.numbers[1].origin.source;
    EXPECT_NEAR(std::fabs(ra.conditions[0].value), 1.0, 1e-12) << id;
    EXPECT_EQ(ra.note.find("no K gap"), std::string::npos) << ra.note;
    // Without the K gap (statistics before layout 7): the maps' contrast, with a note.
    const test::Synth old = fig4_run(1, 0, false);
    const auto ro = stats::evaluate_claim(claim(id), {&old.run});
    EXPECT_EQ(ro.verdict, Verdict::reproduced) << id << ": " << ro.note;
    EXPECT_NEAR(std::fabs(ro.numbers[0].value), 2.0, 1e-12) << id;
    EXPECT_NE(ro.numbers[0].name.find("propagated"), std::string::npos) << ro.numbers[0].name;
    EXPECT_NE(ro.note.find("no K gap"), std::string::npos) << ro.note;
  }
}

// The intruders' mobility and the period-1 check (issue 23; stats/observers.hpp Mobility, PeriodCheck): known
// displacements and heights on hand-made samples, resume and old layouts, and the claims' new clauses.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "claims_synth.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "stats/analysis.hpp"
#include "stats/claims.hpp"
#include "stats/stats_set.hpp"
#include "synthetic.hpp"

using namespace vb;
using stats::Verdict;

namespace {

constexpr double kW = 0.02;  // m, the synthetic bed's width
constexpr int kSlices = 20;

std::vector<unsigned char> bytes_of(const stats::StatsSet& s, std::uint32_t layout = 4) {
  ByteWriter w;
  s.save(w, layout);
  return w.data();
}
stats::StatsSet loaded(const std::vector<unsigned char>& b) {
  ByteReader r(b.data(), b.size(), "test");
  return stats::StatsSet::load(r);
}

// Two intruders whose x (unwrapped) is x_of(i, t) at sample time t (s), wrapped into [0, W); hosts at rest at
// height z_host.
void feed(stats::StatsSet& set, int cycles, const std::function<double(int, double)>& x_of,
          const std::function<double(std::int64_t, int)>& z_host = nullptr, std::int64_t first = 0) {
  const double dt = set.config().period / kSlices;
  for (std::int64_t c = first; c < first + cycles; ++c)
    for (int k = 0; k < kSlices; ++k) {
      // Slice 0 closes cycle c (StatsSet::observe): it comes after slices 1 … 19.
      const int slice = (k + 1) % kSlices;
      const double t = (static_cast<double>(c) * kSlices + k + 1) * dt;
      test::SyntheticBed bed;
      for (int i = 0; i < 2; ++i) {
        double x = std::fmod(x_of(i, t), kW);
        if (x < 0) x += kW;
        bed.intruder(x, 0.008);
      }
      const double zh = z_host ? z_host(c, slice) : 0.004;
      for (int h = 0; h < 10; ++h) bed.host(0.001 + 0.002 * h, zh);
      set.observe(bed.sample(slice), c);
    }
}

stats::Config pair_config(std::int64_t block_cycles) {
  stats::Config c = test::small_config({.pair = true}, 2);
  c.block_cycles = block_cycles;
  return c;
}

}  // namespace

// Constant velocity across the seam, many times round: MSD = (v τ)² exactly (to rounding) at every lag.
TEST(Mobility, ConstantVelocityAcrossTheSeamGivesTheSquaredDistance) {
  stats::StatsSet set(pair_config(20));
  const double v = 0.013;  // m/s: 0.4 mm per cycle, 22 µm per slice; 300 cycles wrap the bed 6 times
  feed(set, 300, [&](int i, double t) { return 0.003 + 0.009 * i + (i ? -v : v) * t; });
  const stats::Analysis a = stats::analyse(set, nullptr);
  const Field* msd = a.find("intruder_msd_x");
  ASSERT_NE(msd, nullptr);
  ASSERT_EQ(msd->value.size(), static_cast<std::size_t>(stats::Mobility::kLags));
  for (int g = 0; g < stats::Mobility::kLags; ++g) {
    const double tau = static_cast<double>(stats::Mobility::lag(g)) * set.config().period;
    EXPECT_DOUBLE_EQ(msd->axes[0].coords[g], tau);
    EXPECT_NEAR(msd->value[g], v * v * tau * tau, 1e-9 * v * v * tau * tau) << "lag " << g;
  }
  const stats::Scalar* d = a.scalar("intruder_diffusion_x");
  ASSERT_NE(d, nullptr);
  const double tau = 128 * set.config().period;
  EXPECT_NEAR(d->value, v * v * tau / 2, 1e-9 * v * v * tau);
  EXPECT_EQ(d->unit, "m²/s");
}

// A random walk of steps ±s per slice: MSD(L cycles) = 20 L s², within 8 % at lags 1 … 16 over 8000 cycles
// (about 4 % expected) and within 3σ of its quoted error at every lag; the diffusion coefficient s² / (2 dt).
TEST(Mobility, RandomWalkGivesAnMsdLinearInTheLag) {
  stats::StatsSet set(pair_config(400));
  Rng rng(7);
  const double s = 1e-4;  // m per slice
  double x[2] = {0.001, 0.011};
  double last_t = -1;
  feed(set, 8000, [&](int i, double t) {
    if (i == 0 && t != last_t) {
      for (double& xi : x) xi += rng.uniform() < 0.5 ? -s : s;
      last_t = t;
    }
    return x[i];
  });
  const stats::Analysis a = stats::analyse(set, nullptr);
  const Field* msd = a.find("intruder_msd_x");
  ASSERT_NE(msd, nullptr);
  for (int g = 0; g < stats::Mobility::kLags; ++g) {
    const double expect = kSlices * static_cast<double>(stats::Mobility::lag(g)) * s * s;
    if (g <= 4) {
      EXPECT_NEAR(msd->value[g] / expect, 1.0, 0.08) << "lag " << stats::Mobility::lag(g);
    }
    EXPECT_LT(std::fabs(msd->value[g] - expect), 3 * msd->error[g]) << "lag " << stats::Mobility::lag(g);
  }
  const double dt = set.config().period / kSlices, diff = s * s / (2 * dt);
  const stats::Scalar* d = a.scalar("intruder_diffusion_x");
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->value / diff, 1.0, 0.35);
  EXPECT_GT(d->error, 0);
  EXPECT_LT(std::fabs(d->value - diff), 3 * d->error);
}

// A bed whose hosts sit 1 mm higher in odd cycles: even − odd is the centre of mass's shift at every slice; a
// steady bed gives exactly zero.
TEST(PeriodCheck, AlternatingBedHasAnEvenOddDifferenceASteadyOneNone) {
  auto still = [](int i, double) { return 0.005 + 0.01 * i; };
  for (const double shift : {0.0, 0.001}) {
    stats::StatsSet set(pair_config(10));
    feed(set, 100, still, [&](std::int64_t c, int k) { return 0.004 + 0.0005 * k / 20.0 + (c % 2) * shift; });
    const stats::Analysis a = stats::analyse(set, nullptr);
    const Field* d = a.find("com_z_even_minus_odd");
    const Field* p = a.find("com_z_parity");
    ASSERT_NE(d, nullptr);
    ASSERT_NE(p, nullptr);
    ASSERT_EQ(p->value.size(), 2u * kSlices);
    // Hosts carry 10 × 3 g of the 10 × 3 g + 2 × 27 g: the centre of mass moves by 30/84 of the hosts' shift.
    const double com_shift = shift * 30.0 / 84.0;
    for (int k = 0; k < kSlices; ++k) {
      EXPECT_NEAR(d->value[k], -com_shift, 1e-12) << "slice " << k;
      EXPECT_NEAR(p->value[k] - p->value[kSlices + k], d->value[k], 1e-15);
    }
    const stats::Scalar* rms = a.scalar("com_z_period2_rms");
    ASSERT_NE(rms, nullptr);
    EXPECT_NEAR(rms->value, com_shift, 1e-12);
  }
}

// Noise alone: even − odd within its error (|z| < 4 at each slice) and the RMS near its noise floor.
TEST(PeriodCheck, NoiseAloneIsConsistentWithPeriodOne) {
  stats::StatsSet set(pair_config(10));
  Rng rng(5);
  feed(
      set, 400, [](int i, double) { return 0.005 + 0.01 * i; },
      [&](std::int64_t, int) { return 0.004 + 0.001 * rng.uniform(); });
  const stats::Analysis a = stats::analyse(set, nullptr);
  const Field* d = a.find("com_z_even_minus_odd");
  ASSERT_NE(d, nullptr);
  for (int k = 0; k < kSlices; ++k) EXPECT_LT(std::fabs(d->value[k] / d->error[k]), 4.0) << k;
  const double rms = a.scalar("com_z_period2_rms")->value, noise = a.scalar("com_z_period2_noise")->value;
  EXPECT_GT(rms / noise, 0.5);
  EXPECT_LT(rms / noise, 1.6);
}

// Saved mid-block and mid-cycle and loaded, the statistics continue bit for bit (the ring of recent positions
// included); old layouts load without the new accumulators and still continue; a merged set cannot.
TEST(Mobility, ResumeIsBitForBitOldLayoutsLoadAndMergedSetsCannotContinue) {
  auto walk = [](int i, double t) { return 0.004 + 0.008 * i + 0.003 * std::sin(7 * t + i) + 0.02 * t; };
  stats::StatsSet whole(pair_config(7)), part(pair_config(7));
  feed(whole, 200, walk);
  feed(part, 150, walk);
  stats::StatsSet resumed = loaded(bytes_of(part));
  EXPECT_EQ(resumed.cannot_continue(), "");
  feed(resumed, 50, walk, nullptr, 150);
  EXPECT_EQ(bytes_of(whole), bytes_of(resumed));
  ASSERT_TRUE(whole.mobility());
  EXPECT_GT(whole.mobility()->msd().estimate(7, 0).samples, 0);  // the 128-cycle lag spans the resume

  for (std::uint32_t layout : {2u, 3u}) {
    const stats::StatsSet old = loaded(bytes_of(part, layout));
    EXPECT_FALSE(old.mobility()) << layout;
    EXPECT_FALSE(old.period()) << layout;
    const stats::Analysis a = stats::analyse(old, nullptr);
    EXPECT_EQ(a.find("intruder_msd_x"), nullptr);
    EXPECT_EQ(a.find("com_z_even_minus_odd"), nullptr);
    stats::StatsSet u = part;
    u.merge(old);
    EXPECT_FALSE(u.mobility());
  }
  // The version of layout 4 before these accumulators ended at the ledger: it loads without them.
  std::vector<unsigned char> b = bytes_of(part);
  ByteWriter tail;
  part.mobility()->save(tail);
  part.period()->save(tail);
  b.resize(b.size() - tail.data().size() - 2);
  const stats::StatsSet pre = loaded(b);
  EXPECT_FALSE(pre.mobility());

  stats::StatsSet merged = part;
  merged.merge(part);
  EXPECT_NE(merged.cannot_continue().find("merged set"), std::string::npos) << merged.cannot_continue();
  EXPECT_DOUBLE_EQ(merged.mobility()->msd().weight(0), 2 * part.mobility()->msd().weight(0));
  EXPECT_THROW(feed(merged, 1, walk, nullptr, 150), Error);
}

// Leaving a block out works like the other accumulators: the estimate is that of the other blocks.
TEST(Mobility, LeavingABlockOutRemovesItsSamples) {
  auto wobble = [](int i, double t) { return 0.004 + 0.008 * i + 0.002 * std::sin(3 * t * (i + 1)); };
  stats::StatsSet set(pair_config(10));
  feed(set, 60, wobble);
  const stats::StatsSet without = set.without_block(2);
  const auto& m = set.mobility()->msd();
  const auto& w = without.mobility()->msd();
  EXPECT_LT(w.weight(0), m.weight(0));
  EXPECT_DOUBLE_EQ(m.weight(0) - w.weight(0), 10);  // one sample per cycle at lag 1
  EXPECT_NE(w.estimate(0, 0).mean, m.estimate(0, 0).mean);
  EXPECT_DOUBLE_EQ(without.period()->com().weight(0), set.period()->com().weight(0) - 5);
}

// ---- the claims' new clauses
namespace {

// Two intruders of the paper's bed (claims_synth.hpp).
std::map<std::string, double> physics(double e, double gamma, double layers) {
  return test::physics(2, e, gamma, layers);
}

stats::ClaimRun run_of(const std::string& dir, double e, double gamma, double layers) {
  stats::ClaimRun r;
  r.dir = dir;
  r.fields.push_back(
      Field{"meta", "", "", {Axis{"i", "", {0}, ""}}, {0}, {0}, 0, 0, physics(e, gamma, layers)});
  r.scalars["cycles"] = {"cycles", "", 3000, 0, 0, 0};
  return r;
}

// force_md_mean [bin] with `at3` at 3–4 D; force_md [bin, slice] a pulse a cos(φ − θ) + c.
void forces(stats::ClaimRun& r, double at3, double a, double theta) {
  Field mean{"force_md_mean", "", "intruder weights", {Axis{"bin", "", {}, ""}}, {}, {}, 0, 0, {}};
  for (int b = 0; b < 8; ++b) {
    mean.axes[0].coords.push_back(b);
    mean.value.push_back(b == 3 ? at3 : 0.0);
    mean.error.push_back(0.003);
  }
  Field t{"force_md",
          "",
          "intruder weights",
          {Axis{"bin", "", {}, ""}, Axis{"slice", "", {}, ""}},
          {},
          {},
          0,
          0,
          {{"window_phase_offset_slices", -0.5}}};
  for (int b = 0; b < 8; ++b) t.axes[0].coords.push_back(b);
  for (int k = 0; k < 20; ++k) t.axes[1].coords.push_back(k);
  for (int b = 0; b < 8; ++b)
    for (int k = 0; k < 20; ++k) {
      t.value.push_back(0.02 + a * std::cos(2 * std::numbers::pi * (k - 0.5) / 20 - theta));
      t.error.push_back(0.005);
    }
  r.fields.push_back(mean);
  r.fields.push_back(t);
}

// com_z_parity (a 10 mm excursion through the cycle) and com_z_even_minus_odd = d ± e at every slice.
void period(stats::ClaimRun& r, double d, double e) {
  Field p{
      "com_z_parity", "", "m", {Axis{"parity", "", {0, 1}, ""}, Axis{"slice", "", {}, ""}}, {}, {}, 0, 0, {}};
  Field diff{"com_z_even_minus_odd", "", "m", {Axis{"slice", "", {}, ""}}, {}, {}, 0, 0, {}};
  for (int k = 0; k < 20; ++k) {
    p.axes[1].coords.push_back(k);
    diff.axes[0].coords.push_back(k);
    diff.value.push_back(d);
    diff.error.push_back(e);
  }
  for (int par = 0; par < 2; ++par)
    for (int k = 0; k < 20; ++k) {
      p.value.push_back(0.02 + 0.005 * std::cos(2 * std::numbers::pi * k / 20) + (par ? -d : 0.0));
      p.error.push_back(e);
    }
  r.fields.push_back(p);
  r.fields.push_back(diff);
  r.scalars["com_z_period2_rms"] = {"com_z_period2_rms", "m", std::fabs(d), e, 0, 0};
  r.scalars["com_z_period2_noise"] = {"com_z_period2_noise", "m", e, 0, 0, 0};
}

stats::ClaimResult claim(const std::vector<stats::ClaimRun>& runs, const std::string& id) {
  for (const auto& r : stats::evaluate_claims(runs))
    if (r.id == id) return r;
  ADD_FAILURE() << "no result for " << id;
  return {};
}

}  // namespace

// The deep bed: the force clauses hold (no interaction) and the mobility clause decides the verdict.
TEST(ClaimsMotion, DeepBedMobilityClauseGivesEachVerdict) {
  auto deep = [](double dd, double de) {
    stats::ClaimRun rd = run_of("deep", 0.9, 3.6, 30), r10 = run_of("two", 0.9, 3.6, 10);
    forces(rd, 0.001, 0.08, 1.0);
    forces(r10, 0.03, 0.08, 1.0);
    if (dd >= 0) {
      rd.scalars["intruder_diffusion_x"] = {"intruder_diffusion_x", "m²/s", dd, de, 0, 0};
      r10.scalars["intruder_diffusion_x"] = {"intruder_diffusion_x", "m²/s", 1e-6, 0.05e-6, 0, 0};
    }
    return claim({rd, r10}, "deep_no_interaction");
  };
  EXPECT_EQ(deep(0.1e-6, 0.05e-6).verdict, Verdict::reproduced);
  EXPECT_EQ(deep(0.9e-6, 0.05e-6).verdict, Verdict::contradicted);
  const stats::ClaimResult u = deep(0.45e-6, 0.1e-6);
  EXPECT_EQ(u.verdict, Verdict::undecided);
  bool clause = false;
  for (const auto& c : u.conditions)
    if (c.text.find("move less freely") != std::string::npos) {
      clause = true;
      EXPECT_DOUBLE_EQ(c.effect, -0.5e-6);
    }
  EXPECT_TRUE(clause);
  // Runs before this version: the force alone decides, and a note says the mobility is not recorded.
  const stats::ClaimResult old = deep(-1, 0);
  EXPECT_EQ(old.verdict, Verdict::reproduced);
  EXPECT_NE(old.note.find("not recorded"), std::string::npos) << old.note;
}

// Γ = 6: the period-1 prerequisite leaves a weaker-force verdict standing when even − odd is small, unjudges
// it when the bed is period-2, waits when the errors are too large, and is noted when the field is missing.
TEST(ClaimsMotion, Gamma6PeriodOnePrerequisite) {
  auto g6 = [](double d, double e, bool field) {
    stats::ClaimRun r6 = run_of("g6", 0.9, 6, 10), r3 = run_of("two", 0.9, 3.6, 10);
    forces(r6, 0.01, 0.05, 1.0);
    forces(r3, 0.03, 0.1, 1.0);
    if (field) period(r6, d, e);
    return claim({r6, r3}, "gamma6_weaker");
  };
  const stats::ClaimResult ok = g6(0.0001, 0.0001, true);
  EXPECT_EQ(ok.verdict, Verdict::reproduced) << ok.note;
  const stats::ClaimResult doubled = g6(0.003, 0.0001, true);  // 3 mm against a 10 mm excursion's 0.5 mm
  EXPECT_EQ(doubled.verdict, Verdict::undecided);
  EXPECT_NE(doubled.note.find("period-1"), std::string::npos) << doubled.note;
  EXPECT_EQ(doubled.decide_note, "never at these values (a prerequisite fails)");
  const stats::ClaimResult noisy = g6(0.0001, 0.001, true);
  EXPECT_EQ(noisy.verdict, Verdict::undecided);
  const stats::ClaimResult old = g6(0, 0, false);
  EXPECT_EQ(old.verdict, Verdict::reproduced);
  EXPECT_NE(old.note.find("period-1 not checked (runs before this version)"), std::string::npos) << old.note;
}

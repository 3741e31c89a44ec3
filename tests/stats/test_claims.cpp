// The claims (stats/claims.hpp): the conditions' verdicts and decision times, the systems runs are classified
// into, the choice of runs, and every claim of the paper on synthetic fields built to give each verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>

#include "claims_synth.hpp"
#include "stats/claims.hpp"

using namespace vb;
using stats::Verdict;

namespace {

using test::Entry;
using test::harmonic;
using test::kD;
using test::kPeriod;
using test::physics;
using test::Synth;

auto at_bin3(double v, double e) {
  return [=](int b) { return std::pair{b == 3 ? v : 0.0, e}; };
}
}  // namespace

TEST(Claims, ConditionsHoldFailOrWaitWithTheTimeThatDecidesThem) {
  const stats::ClaimOptions o;
  EXPECT_EQ(stats::cond_greater("", 3, 1, 0, o).verdict, Verdict::reproduced);
  EXPECT_EQ(stats::cond_greater("", -3, 1, 0, o).verdict, Verdict::contradicted);
  const auto u = stats::cond_greater("", 1, 1, 0, o);
  EXPECT_EQ(u.verdict, Verdict::undecided);
  // The time is a power calculation (σ ∝ 1/√T): with no effect stated, the measured z = 1 is the effect,
  // seen at z_hold = 2 with 84 % power when σ = 1/(2 + 1): 9× the time. Within 1σ (z = 0.5) the side is
  // unknown: no time.
  EXPECT_NEAR(u.decide_factor, 9.0, 1e-12);
  EXPECT_TRUE(std::isnan(stats::cond_less("", 0.5, 1, 0, o).decide_factor));
  // The effect the paper states (priced when judged): −2 against "below 0" heads for holding at σ = 2/3,
  // (3/2)² = 2.25×; +1 against it heads for failing at σ = 1/3, 9×.
  auto led = stats::with_effect(stats::cond_less("", -0.5, 1, 0, o), -2);
  stats::judge(led);
  EXPECT_NEAR(led.decide_factor, 2.25, 1e-12);
  auto against = stats::with_effect(stats::cond_less("", 0.5, 1, 0, o), 1);
  stats::judge(against);
  EXPECT_NEAR(against.decide_factor, 9.0, 1e-12);
  // Another error exponent: σ ∝ T^−¼ needs (3/1)^4.
  stats::ClaimOptions slow;
  slow.error_exponent = -0.25;
  EXPECT_NEAR(stats::cond_greater("", 1, 1, 0, slow).decide_factor, 81.0, 1e-12);
  // A stricter failing bar (many looks).
  EXPECT_EQ(stats::cond_less("", 2.5, 1, 0, o, 3.0).verdict, Verdict::undecided);
  EXPECT_EQ(stats::cond_less("", 3.5, 1, 0, o, 3.0).verdict, Verdict::contradicted);
  // Intervals: inside by 2σ on both sides, outside by 2σ, or not yet; inside, both edges must clear.
  EXPECT_EQ(stats::cond_between("", 3, 0.5, 1.5, 6, o).verdict, Verdict::reproduced);
  EXPECT_EQ(stats::cond_between("", 10, 1, 1.5, 6, o).verdict, Verdict::contradicted);
  const auto b = stats::cond_between("", 3, 1, 1.5, 6, o);
  EXPECT_EQ(b.verdict, Verdict::undecided);
  // Inside: the nearer edge (1.5 away) must be cleared by 2σ at 84 % power, σ = 1.5/3: 4×.
  EXPECT_NEAR(b.decide_factor, 4.0, 1e-12);
  // No error: undecided without a time; an exact zero error decides by the side.
  EXPECT_EQ(stats::cond_greater("", 1, NAN, 0, o).verdict, Verdict::undecided);
  EXPECT_TRUE(std::isnan(stats::cond_greater("", 1, NAN, 0, o).decide_factor));
  EXPECT_EQ(stats::cond_less("", 0, 0, 1, o).verdict, Verdict::reproduced);
  // All of them: one failure decides, else the slowest undecided one (unknown when one is unknown).
  const auto all =
      stats::cond_all("", {stats::cond_greater("", 3, 1, 0, o), u, stats::cond_less("", 1.5, 1, 0, o)});
  EXPECT_EQ(all.verdict, Verdict::undecided);
  EXPECT_NEAR(all.decide_factor, 9.0, 1e-12);
  EXPECT_TRUE(std::isnan(stats::cond_all("", {u, stats::cond_less("", 0.5, 1, 0, o)}).decide_factor));
  EXPECT_EQ(stats::cond_all("", {u, stats::cond_greater("", -3, 1, 0, o)}).verdict, Verdict::contradicted);
}

TEST(Claims, RunsAreClassifiedByTheirPhysics) {
  stats::System base;
  base.intruders = 2;
  stats::System e07 = base;
  e07.e = 0.7;
  EXPECT_TRUE(stats::in_system(stats::run_physics(Synth("a", 2, 0.9).run), base));
  EXPECT_FALSE(stats::in_system(stats::run_physics(Synth("a", 2, 0.9).run), e07));
  EXPECT_TRUE(stats::in_system(stats::run_physics(Synth("a", 2, 0.7).run), e07));
  // Only host–intruder at 0.7 is not the paper's 0.7 system.
  Synth half("h", 2, 0.7);
  half.run.fields[0].attrs["restitution_intruder_intruder"] = 0.9;
  std::string why;
  EXPECT_FALSE(stats::in_system(stats::run_physics(half.run), e07, &why));
  EXPECT_NE(why.find("intruder"), std::string::npos) << why;
  // Γ, depth, count; the bed alone takes any intruders and intruder restitution.
  EXPECT_FALSE(stats::in_system(stats::run_physics(Synth("g", 2, 0.9, 6).run), base));
  EXPECT_FALSE(stats::in_system(stats::run_physics(Synth("d", 2, 0.9, 3.6, 30).run), base));
  stats::System deep = base;
  deep.deep = true;
  EXPECT_TRUE(stats::in_system(stats::run_physics(Synth("d", 2, 0.9, 3.6, 30).run), deep));
  EXPECT_FALSE(stats::in_system(stats::run_physics(Synth("o", 1, 0.9).run), base));
  stats::System many = base;
  many.intruders = 3;
  EXPECT_TRUE(stats::in_system(stats::run_physics(Synth("m", 12, 0.9).run), many));
  stats::System bed;
  bed.bed_only = true;
  EXPECT_TRUE(stats::in_system(stats::run_physics(Synth("r", 0, 0.7).run), bed));
  // Friction (issue 25): every system of the paper is frictionless, the bed alone too.
  Synth rough("f", 2, 0.9);
  rough.run.physics["friction"] = 0.3;
  EXPECT_FALSE(stats::in_system(stats::run_physics(rough.run), base, &why));
  EXPECT_NE(why.find("friction μ = 0.3"), std::string::npos) << why;
  Synth rough_bed("fr", 0, 0.9);
  rough_bed.run.physics["friction"] = 0.3;
  EXPECT_FALSE(stats::in_system(stats::run_physics(rough_bed.run), bed));
  // Without attributes: not classified, and says why.
  stats::ClaimRun bare;
  EXPECT_FALSE(stats::in_system(stats::run_physics(bare), bed, &why));
  EXPECT_NE(why.find("analyze"), std::string::npos);
}

// Issue 27: every physics key that defines the paper's systems is compared, each difference named; the
// resolved scene's physics (ClaimRun::physics) wins over older fields' raw drive.gamma attribute.
TEST(Claims, EveryDifferingPhysicsKeyIsNamed) {
  stats::System base;
  base.intruders = 2;
  Synth narrow("w", 2, 0.9);
  narrow.run.fields[0].attrs["width_m"] = 0.04;
  narrow.run.fields[0].attrs["gravity_m_s2"] = 1.62;
  narrow.run.fields[0].attrs["stiffness_n_m"] = 1e5;
  narrow.run.fields[0].attrs["host_mass_kg"] = 0.003;
  narrow.run.fields[0].attrs["intruder_mass_kg"] = 0.054;
  const auto d = stats::system_differences(stats::run_physics(narrow.run), base);
  ASSERT_EQ(d.size(), 4u) << ::testing::PrintToString(d);
  EXPECT_NE(d[0].find("gravity = 1.62"), std::string::npos) << d[0];
  EXPECT_NE(d[1].find("contact.stiffness = 1e+05"), std::string::npos) << d[1];
  EXPECT_NE(d[2].find("bed width 0.04 m"), std::string::npos) << d[2];
  EXPECT_NE(d[3].find("intruder mass = 0.054"), std::string::npos) << d[3];
  // Many intruders may run wider than the paper's bed, never narrower.
  stats::System many = base;
  many.intruders = 3;
  Synth wide("m", 12, 0.9);
  wide.run.fields[0].attrs["width_m"] = 0.4;
  EXPECT_TRUE(stats::in_system(stats::run_physics(wide.run), many));
  EXPECT_FALSE(stats::in_system(stats::run_physics(wide.run), base));
  // An undriven bed is no system; the resolved scene's Γ overrides the fields' raw key.
  Synth still("s", 2, 0.9);
  still.run.fields[0].attrs["drive"] = 0;
  std::string why;
  EXPECT_FALSE(stats::in_system(stats::run_physics(still.run), base, &why));
  EXPECT_NE(why.find("not driven"), std::string::npos) << why;
  Synth by_amplitude("a", 2, 0.9);
  EXPECT_TRUE(stats::in_system(stats::run_physics(by_amplitude.run), base));
  by_amplitude.run.physics["gamma"] = 6.157;
  EXPECT_FALSE(stats::in_system(stats::run_physics(by_amplitude.run), base, &why));
  EXPECT_NE(why.find("Γ = 6.157"), std::string::npos) << why;
}

// Every claim against fields built for each verdict: tests/stats/test_claims_rules.cpp.

TEST(Claims, AClaimWithoutItsRunIsNotRunAndNamesThePreset) {
  const auto results = stats::evaluate_claims({Synth("one", 1, 0.9).run});
  for (const auto& r : results) {
    if (r.id != "inset_repulsive") continue;
    EXPECT_EQ(r.verdict, Verdict::not_run);
    EXPECT_NE(r.note.find("paper-two-e07"), std::string::npos) << r.note;
  }
  // A run of the system that lacks a field the claim reads is named.
  const auto r2 = stats::evaluate_claims({Synth("two", 2, 0.9).run});
  for (const auto& r : r2)
    if (r.id == "fig3_merge") {
      EXPECT_EQ(r.verdict, Verdict::not_run);
      EXPECT_NE(r.note.find("two has no gap_contrast_mean"), std::string::npos) << r.note;
    }
}

TEST(Claims, AComparisonWithoutItsScaleIsNotJudged) {
  // The all-0.9 system does not cluster (its excess over the null is negative by 5σ): "no clustering at 0.7"
  // has no scale, whatever the 0.7 system does; likewise a deep bed against a ten-layer bed that does not
  // attract (a range of a halo that is not there: test_claims_rules.cpp).
  Synth r7("many07", 12, 0.7), r9("many", 12, 0.9);
  r9.scalar("cluster_clustered_fraction_excess", -0.1, 0.02);
  r7.scalar("cluster_clustered_fraction_excess", -0.3, 0.01);
  Synth rd("deep", 2, 0.9, 3.6, 30), r10("two", 2, 0.9);
  r10.series("force_md_mean", 8, at_bin3(-0.03, 0.003));
  rd.series("force_md_mean", 8, at_bin3(0.0, 0.002));
  const auto results = stats::evaluate_claims({r7.run, r9.run, rd.run, r10.run});
  int seen = 0;
  for (const auto& r : results)
    if (r.id == "clustering_07" || r.id == "deep_no_interaction") {
      ++seen;
      EXPECT_EQ(r.verdict, Verdict::undecided) << r.id;
      EXPECT_TRUE(std::isinf(r.decide_factor)) << r.id;
      EXPECT_NE(r.note.find("not judged"), std::string::npos) << r.id << ": " << r.note;
    }
  EXPECT_EQ(seen, 2);
}

TEST(Claims, TheLongestRunOfASystemIsUsed) {
  Synth short_run("short", 2, 0.9, 3.6, 10, 50), long_run("long", 2, 0.9, 3.6, 10, 500);
  // The curve over the separations, every bin the same (inset_attractive reads the pair's time per bin too).
  auto occupancy = [](int) { return std::pair{1.0 / 17, 0.001}; };
  auto flat = [](double v) { return [=](int) { return std::pair{v, 0.005}; }; };
  short_run.series("force_md_mean", 8, flat(-0.02)).series("separation_time", 17, occupancy);
  long_run.series("force_md_mean", 8, flat(0.02)).series("separation_time", 17, occupancy);
  const auto results = stats::evaluate_claims({short_run.run, long_run.run});
  for (const auto& r : results)
    if (r.id == "inset_attractive") {
      ASSERT_EQ(r.runs.size(), 1u);
      EXPECT_EQ(r.runs[0], "long");
      EXPECT_EQ(r.verdict, Verdict::reproduced);
    }
}

TEST(Claims, FirstHarmonicAndAgreementRecoverKnownValues) {
  Synth r("two", 2, 0.9);
  r.table("force_md", harmonic(0.02, 0.1, 1.0, 0.01), -0.5);
  const Field& md = r.run.fields.back();
  const stats::Harmonic h = stats::first_harmonic(md, 3, -0.5);
  EXPECT_NEAR(h.mean.value, 0.02, 1e-12);
  EXPECT_NEAR(h.amplitude.value, 0.1, 1e-12);
  EXPECT_NEAR(h.phase.value, 1.0, 1e-12);
  EXPECT_NEAR(h.peak.value, 0.12, 1e-12);
  // Errors: 20 independent slices of σ = 0.01 give σ_c = 0.01/√20 and σ_A = σ √(2/20).
  EXPECT_NEAR(h.mean.error, 0.01 / std::sqrt(20.0), 1e-12);
  EXPECT_NEAR(h.amplitude.error, 0.01 * std::sqrt(0.1), 1e-9);
  EXPECT_NEAR(h.phase.error, 0.01 * std::sqrt(0.1) / 0.1, 1e-9);
  Synth e("two", 2, 0.9);
  e.table("force_eos_window", [](int b, int k) {
    return std::pair{1.5 * harmonic(0.02, 0.1, 1.0, 0)(b, k).first, 0.01};
  });
  const stats::Agreement g = stats::eos_md_agreement(md, e.run.fields.back(), 3);
  EXPECT_NEAR(g.correlation.value, 1.0, 1e-12);
  // Noise-free values with equal errors: the calibrated slope is 1.5 Σ M² / Σ (M² − σ_M²), exactly.
  double m2 = 0;
  for (int k = 0; k < 20; ++k) m2 += std::pow(md.value[md.offset({3, std::size_t(k)})], 2);
  EXPECT_NEAR(g.slope.value, 1.5 * m2 / (m2 - 20 * 1e-4), 1e-9);
  EXPECT_GT(g.chi2_per_slice.value, 0);
}

TEST(Claims, ResultsDocExplainsEveryRule) {
  // docs/RESULTS.md carries the rules as `vibrobed claims --markdown` writes them (scripts/reproduce-paper
  // regenerates it with the table of the runs).
  const std::string path = std::string(VB_TEST_DATA) + "/../../docs/RESULTS.md";
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_TRUE(f) << path;
  std::string doc;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) doc.append(buf, n);
  std::fclose(f);
  EXPECT_NE(doc.find(stats::claims_method_markdown()), std::string::npos)
      << "docs/RESULTS.md lacks the current \"How a claim is judged\": regenerate it (vibrobed claims "
         "--markdown)";
  for (const auto& c : stats::paper_claims())
    EXPECT_NE(doc.find(c.rule), std::string::npos)
        << "docs/RESULTS.md lacks the rule of " << c.id << ": regenerate it (vibrobed claims --markdown)";
}

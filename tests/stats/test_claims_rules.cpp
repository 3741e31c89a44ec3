// The paper's claims posed as the paper means them (issue 23 §2; stats/claims_paper.cpp): every claim gives
// each verdict on synthetic fields built for it, and the measures the rules derive from the fields
// (stats/claims_measures.hpp) recover known values: the halo against the run's far field, the range's zero
// crossing, the pair force's curve over the visited separations, the matched filter's lag and strength.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "claims_synth.hpp"
#include "stats/claims.hpp"
#include "stats/claims_measures.hpp"

using namespace vb;
using stats::Verdict;

namespace {

using test::Entry;
using test::harmonic;
using test::kD;
using test::kPeriod;
using test::kPixel;
using test::physics;
using test::Synth;

// A band: `near` over the columns 4 … 10 mm from the intruder, `far` beyond 6 D, `mid` between, the
// intruder's own columns −1 (it excludes the hosts).
auto halo(double near, double mid, double far, double e) {
  return [=](double x, int) {
    const double a = std::fabs(x);
    if (a < 0.004) return Entry{-1.0, e};
    return Entry{a <= 0.010 ? near : (a < 0.037 ? mid : far), e};
  };
}
// A step: `inside` out to |x| < edge (m), `outside` beyond.
auto step(double edge, double inside, double outside, double e) {
  return [=](double x, int) {
    const double a = std::fabs(x);
    return Entry{a < 0.004 ? -1.0 : (a < edge - 1e-9 ? inside : outside), e};
  };
}

// Attraction `amp` over k = 3 … 6, repulsion `rep` over windows r0 … r0 + 3.
auto pulse(double amp, double rep, int r0, double e) {
  return [=](int, int k) {
    const double v = k >= 3 && k <= 6 ? amp : (k >= r0 && k <= r0 + 3 ? rep : 0.0);
    return Entry{v, e};
  };
}
// A cycle-averaged curve: `bin0` at stacked intruders, `f` at every bin ≥ 1.
auto curve(double bin0, double f, double e) {
  return [=](int b) { return Entry{b == 0 ? bin0 : f, e}; };
}
auto uniform_time(int) {
  return Entry{1.0 / 17, 0.001};
}
auto at_bin3(double v, double e) {
  return [=](int b) { return Entry{b == 3 ? v : 0.0, e}; };
}

// EOS snapshots at phases k and their window averages ½(F(k−1) + F(k)), a · 0.1 cos(φ − 1 − δ) at bin 3.
void eos_pixel(Synth& s, const std::string& snapshot, const std::string& window, double a, double delta,
               double e) {
  auto snap = [=](int, int k) {
    return Entry{a * 0.1 * std::cos(2 * std::numbers::pi * k / 20 - 1.0 - delta), e};
  };
  s.table(snapshot, snap);
  s.table(window, [=](int b, int k) {
    return Entry{0.5 * (snap(b, k).first + snap(b, (k + 19) % 20).first), e / std::sqrt(2.0)};
  });
}
Synth fig5_run(double a_paper, double a_rows, double delta, double e_eos) {
  Synth r("two", 2, 0.9);
  r.table("force_md", harmonic(0, 0.1, 1.0, 0.001));
  eos_pixel(r, "force_eos", "force_eos_window", a_paper, delta, e_eos);
  eos_pixel(r, "force_eos_rows", "force_eos_rows_window", a_rows, delta, e_eos);
  return r;
}

using Runs = std::vector<Synth>;
// For each claim and verdict, the runs (one per system the claim needs, in its order).
std::map<std::string, std::function<Runs(Verdict)>> scenarios() {
  std::map<std::string, std::function<Runs(Verdict)>> s;
  s["fig1_depletion"] = [](Verdict v) {
    Synth r("one", 1, 0.9);
    // 3 mm pixels' error 0.003: a slice's contrast is ± 0.0016; 0.03 is ± 0.016 (1.9σ for −0.03).
    const double e = v == Verdict::undecided ? 0.03 : 0.003;
    r.band([=](double x, int k) {
      const double near = v == Verdict::contradicted && k == 7 ? 0.036 : -0.024;
      return halo(near, 0.006, 0.006, e)(x, k);
    });
    return Runs{r};
  };
  s["fig1_depletion_size"] = [](Verdict v) {
    Synth r("one", 1, 0.9);
    const double c = v == Verdict::reproduced ? -0.05 : v == Verdict::contradicted ? -0.01 : -0.03;
    r.band(halo(0.006 + c, 0.006, 0.006, v == Verdict::undecided ? 0.03 : 0.003));
    return Runs{r};
  };
  s["fig1_range"] = [](Verdict v) {
    Synth r("one", 1, 0.9);
    // Crossings at 20 mm (3.3 D), about 49 mm (past 6 D: the far field mixes both levels), 36 mm (6 D, on
    // the edge).
    if (v == Verdict::reproduced) r.band(step(0.020, -0.02, 0.0, 1e-4));
    if (v == Verdict::contradicted) r.band(step(0.050, -0.02, 0.02, 1e-4));
    if (v == Verdict::undecided) r.band(step(0.036, -0.02, 0.0, 1e-4));
    return Runs{r};
  };
  s["fig1_excess"] = [](Verdict v) {
    Synth r("one", 1, 0.9);
    const double mid = v == Verdict::reproduced ? 0.016 : v == Verdict::contradicted ? -0.004 : 0.007;
    r.band(halo(-0.02, mid, 0.006, 0.003));  // 3–6 D against the far field: ± 0.0008
    return Runs{r};
  };
  // The front on any run of the bed (here two intruders at e = 0.7: the reference is the same bed): rising
  // 2 mm per slice, prominent (100 ± 5) to k = 10, gone after; each claim's own failure, or a 2σ reading.
  auto shock = [](Verdict v, const std::string& which) {
    Synth r("ref", 2, 0.7);
    const bool fail = v == Verdict::contradicted, open = v == Verdict::undecided;
    r.series("shock_z", 20, [=](int k) {
      const bool gone = k > 10 || (fail && which == "front" && k == 8);
      const double z = fail && which == "rising" && k == 8 ? 0.004 : 0.002 + 0.002 * k;
      return Entry{gone ? NAN : z, open && which == "rising" ? 0.006 : 1e-4};
    });
    r.series("shock_prominence", 20, [=](int k) {
      if (open && which == "dissipated" && k == 12) return Entry{45.0, 5.0};  // 45 − 50 ± 5.6
      if (k > 10 && !(fail && which == "dissipated")) return Entry{0.0, 0.0};
      if (fail && which == "front" && k == 8) return Entry{0.0, 0.0};
      if (open && which == "front" && k == 4) return Entry{10.0, 5.0};  // 2σ: not the 3σ a front needs
      return Entry{100.0, 5.0};
    });
    r.series("shock_significance", 20, [](int) { return Entry{0.0, 0.0}; });
    r.run.fields.back().attrs["significance_threshold"] = 3;
    return Runs{r};
  };
  s["shock_front"] = [=](Verdict v) { return shock(v, "front"); };
  s["shock_rising"] = [=](Verdict v) { return shock(v, "rising"); };
  s["shock_dissipated"] = [=](Verdict v) { return shock(v, "dissipated"); };
  s["fig3_merge"] = [](Verdict v) {
    Synth r("two", 2, 0.9);
    r.series("gap_contrast_mean", 8,
             at_bin3(v == Verdict::reproduced     ? -0.02
                     : v == Verdict::contradicted ? 0.02
                                                  : -0.005,
                     0.005));
    return Runs{r};
  };
  // Fig 4 at 3–4 D: ΔK₂ between and between − outside at k = 4 (−2) and k = 8 (+2), `flip` reversing one.
  auto fig4 = [](Verdict v, const char* flipped) {
    Synth r("two", 2, 0.9);
    const double e = v == Verdict::undecided ? 2.0 : 0.5;
    auto f = [=](const char* name) {
      const double flip = v == Verdict::contradicted && std::string(name) == flipped ? -1 : 1;
      return [=](int, int k) { return Entry{flip * (k == 4 ? -2.0 : (k == 8 ? 2.0 : 0.0)), e}; };
    };
    r.table("dk2_between", f("dk2_between"))
        .table("dk2_contrast", f("dk2_contrast"))
        .table("dk2_outside", f("dk2_outside"));
    return Runs{r};
  };
  s["fig4b_more_negative"] = [=](Verdict v) { return fig4(v, "dk2_contrast"); };
  s["fig4c_positive"] = [=](Verdict v) { return fig4(v, "dk2_between"); };
  s["fig4c_more_positive"] = [=](Verdict v) { return fig4(v, "dk2_contrast"); };
  // Attraction 0.1 over k = 3 … 6, repulsion −0.1 over k = 7 … 10; contradicted: both reversed.
  auto fig5 = [](Verdict v) {
    Synth r("two", 2, 0.9);
    const double sign = v == Verdict::contradicted ? -1 : 1;
    r.table("force_md", pulse(0.1 * sign, -0.1 * sign, 7, v == Verdict::undecided ? 0.2 : 0.01));
    return Runs{r};
  };
  s["fig5_early_attraction"] = fig5;
  s["fig5_late_repulsion"] = fig5;
  s["fig5_shape"] = [](Verdict v) {
    // r = cos δ: 1 (the same pulse), 0 (a quarter cycle apart), 0.7 with errors that leave it open.
    if (v == Verdict::reproduced) return Runs{fig5_run(1.2, 1.0, 0, 0.002)};
    if (v == Verdict::contradicted) return Runs{fig5_run(1.2, 1.0, std::numbers::pi / 2, 0.002)};
    return Runs{fig5_run(1.2, 1.0, std::acos(0.7), 0.1)};
  };
  s["fig5_scale"] = [](Verdict v) {
    if (v == Verdict::reproduced) return Runs{fig5_run(1.2, 1.0, 0, 0.002)};
    if (v == Verdict::contradicted) return Runs{fig5_run(5.0, 4.0, 0, 0.002)};
    return Runs{fig5_run(0.5, 0.6, 0, 0.05)};
  };
  s["inset_attractive"] = [](Verdict v) {
    Synth r("two", 2, 0.9);
    const double f = v == Verdict::reproduced ? 0.02 : v == Verdict::contradicted ? -0.02 : 0.002;
    r.series("force_md_mean", 8, curve(-0.5, f, 0.005)).series("separation_time", 17, uniform_time);
    return Runs{r};
  };
  s["inset_repulsive"] = [](Verdict v) {
    Synth r("two07", 2, 0.7);
    const double f = v == Verdict::reproduced ? -0.02 : v == Verdict::contradicted ? 0.02 : -0.002;
    r.series("force_md_mean", 8, curve(0.5, f, 0.005)).series("separation_time", 17, uniform_time);
    return Runs{r};
  };
  s["e07_no_halo"] = [](Verdict v) {
    Synth r7("one07", 1, 0.7), r9("one", 1, 0.9);
    r9.band(halo(-0.024, 0.006, 0.006, 0.003));  // c₉ = −0.03
    const double c7 = v == Verdict::reproduced ? 0.0 : v == Verdict::contradicted ? -0.03 : -0.013;
    r7.band(halo(0.006 + c7, 0.006, 0.006, 0.003));
    return Runs{r7, r9};
  };
  s["e07_early_weaker"] = [](Verdict v) {
    Synth r7("two07", 2, 0.7), r9("two", 2, 0.9);
    const double e = v == Verdict::undecided ? 0.2 : 0.005, shift = v == Verdict::contradicted ? 0.05 : -0.05;
    r9.table("force_md", pulse(0.1, -0.1, 7, e));
    // Beyond 5 D the shift has the other sign: not judged there.
    r7.table("force_md", [=](int b, int k) {
      const bool is_early = k >= 3 && k <= 6;
      return Entry{pulse(0.1, -0.1, 7, e)(b, k).first + (is_early ? (b <= 4 ? shift : -shift) : 0.0), e};
    });
    return Runs{r7, r9};
  };
  s["e07_repulsion_stronger"] = [](Verdict v) {
    Synth r7("two07", 2, 0.7), r9("two", 2, 0.9);
    const double e = v == Verdict::undecided ? 0.4 : 0.005;
    r9.table("force_md", pulse(0.1, -0.1, 7, e));
    // Reproduced: deeper and later (k = 9 … 12), which fixed late windows k = 7 … 10 would average away.
    if (v == Verdict::contradicted)
      r7.table("force_md", pulse(0.1, -0.05, 7, e));
    else
      r7.table("force_md", pulse(0.1, -0.2, 9, e));
    return Runs{r7, r9};
  };
  s["e07_net_shift"] = [](Verdict v) {
    Synth r7("two07", 2, 0.7), r9("two", 2, 0.9);
    const double e = v == Verdict::undecided ? 0.02 : 0.003;
    r9.series("force_md_mean", 8, curve(0.5, 0.02, e));
    r7.series("force_md_mean", 8, curve(0.5, v == Verdict::contradicted ? 0.04 : -0.02, e));
    return Runs{r7, r9};
  };
  s["clustering_09"] = [](Verdict v) {
    Synth r("many", 12, 0.9);
    const double x = v == Verdict::reproduced ? 0.2 : v == Verdict::contradicted ? -0.2 : 0.02;
    r.scalar("cluster_clustered_fraction_excess", x, 0.02).scalar("cluster_largest_fraction_excess", x, 0.02);
    return Runs{r};
  };
  s["clustering_07"] = [](Verdict v) {
    Synth r7("many07", 12, 0.7), r9("many", 12, 0.9);
    r9.scalar("cluster_clustered_fraction_excess", 0.3, 0.02);
    r7.scalar("cluster_clustered_fraction_excess",
              v == Verdict::reproduced     ? 0.01
              : v == Verdict::contradicted ? 0.3
                                           : 0.14,
              0.01);
    return Runs{r7, r9};
  };
  // Γ = 6 against Γ = 3.6: amplitude a6 and lag (windows) of the Γ = 6 waveform, its windows' error e6.
  auto gamma6 = [](double a6, double lag, double e6) {
    Synth r6("g6", 2, 0.9, 6), r3("two", 2, 0.9);
    r3.table("force_md", harmonic(0.02, 0.1, 1.0, 0.005));
    r6.table("force_md", harmonic(0.02, a6, 1.0 + 2 * std::numbers::pi * lag / 20, e6));
    return Runs{r6, r3};
  };
  s["gamma6_weaker"] = [=](Verdict v) {
    if (v == Verdict::reproduced) return gamma6(0.05, 1, 0.005);
    if (v == Verdict::contradicted) return gamma6(0.2, 1, 0.005);
    return gamma6(0.095, 1, 0.05);
  };
  s["gamma6_later"] = [=](Verdict v) {
    if (v == Verdict::reproduced) return gamma6(0.08, 2, 0.005);
    if (v == Verdict::contradicted) return gamma6(0.08, -2, 0.005);
    return gamma6(0.08, 0.5, 0.08);
  };
  s["gamma6_attraction"] = [=](Verdict v) {
    if (v == Verdict::reproduced) return gamma6(0.05, 1, 0.005);
    if (v == Verdict::contradicted) return gamma6(0.2, 1, 0.005);
    return gamma6(0.095, 1, 0.05);
  };
  s["gamma6_e07"] = [](Verdict v) {
    Synth r9("g6", 2, 0.9, 6), r7("g607", 2, 0.7, 6);
    const double e = v == Verdict::undecided ? 0.04 : 0.005;
    r9.series("force_md_mean", 8, curve(0.5, 0.02, 0.005)).series("separation_time", 17, uniform_time);
    r7.series("force_md_mean", 8, curve(0.5, v == Verdict::contradicted ? 0.02 : -0.02, e))
        .series("separation_time", 17, uniform_time);
    return Runs{r9, r7};
  };
  s["deep_no_interaction"] = [](Verdict v) {
    Synth rd("deep", 2, 0.9, 3.6, 30), r10("two", 2, 0.9);
    r10.series("force_md_mean", 8, at_bin3(v == Verdict::undecided ? 0.004 : 0.03, 0.003));
    rd.series("force_md_mean", 8, at_bin3(v == Verdict::contradicted ? 0.03 : 0.001, 0.002));
    return Runs{rd, r10};
  };
  return s;
}

stats::ClaimResult result_of(const std::vector<stats::ClaimResult>& results, const std::string& id) {
  const auto it = std::find_if(results.begin(), results.end(), [&](const auto& r) { return r.id == id; });
  EXPECT_NE(it, results.end()) << id;
  return it == results.end() ? stats::ClaimResult{} : *it;
}
std::vector<stats::ClaimResult> judge(const Runs& runs) {
  std::vector<stats::ClaimRun> plain;
  for (const auto& r : runs) plain.push_back(r.run);
  return stats::evaluate_claims(plain);
}
const stats::Number* number_named(const stats::ClaimResult& r, const std::string& start) {
  for (const auto& n : r.numbers)
    if (n.name.rfind(start, 0) == 0) return &n;
  return nullptr;
}

// A claim's second measurement on held pairs (id + "_held"): its base claim's scenario with every run a held
// pair 3.5 D apart.
Runs held_runs(Runs runs) {
  for (Synth& s : runs) s.run.fields[0].attrs["held_separation_m"] = 0.021;
  return runs;
}
Runs scenario_of(const std::map<std::string, std::function<Runs(Verdict)>>& sc, const std::string& id,
                 Verdict v) {
  const std::string held = "_held";
  if (id.size() > held.size() && id.compare(id.size() - held.size(), held.size(), held) == 0)
    return held_runs(sc.at(id.substr(0, id.size() - held.size()))(v));
  return sc.at(id)(v);
}
bool has_scenario(const std::map<std::string, std::function<Runs(Verdict)>>& sc, const std::string& id) {
  return sc.count(id) || (id.size() > 5 && id.ends_with("_held") && sc.count(id.substr(0, id.size() - 5)));
}

}  // namespace

TEST(ClaimRules, EveryClaimGivesEachVerdictOnFieldsBuiltForIt) {
  const auto sc = scenarios();
  for (const auto& c : stats::paper_claims()) {
    ASSERT_TRUE(has_scenario(sc, c.id)) << "no synthetic scenario for claim " << c.id;
    for (Verdict v : {Verdict::reproduced, Verdict::contradicted, Verdict::undecided}) {
      const auto results = judge(scenario_of(sc, c.id, v));
      const auto& r = result_of(results, c.id);
      EXPECT_EQ(r.verdict, v) << c.id << ": expected " << stats::verdict_name(v) << ", got "
                              << stats::verdict_name(r.verdict) << " (" << r.note << ")";
      EXPECT_EQ(r.runs.size(), c.systems.size()) << c.id;
      if (v == Verdict::undecided) {
        // A power calculation: the effect the rule states, or the measured value beyond 1σ; else unknown.
        // (A value that falls short of an effect the runs would already show is not priced by more time.)
        const bool short_of_effect = r.decide_note.find("falls short") != std::string::npos;
        if (!short_of_effect &&
            (std::fabs(r.lean_z) >= 1 || r.decide_note.find("effect unknown") == std::string::npos)) {
          EXPECT_GT(r.decide_seconds, 100) << c.id << ": the runs are 100 s long; " << r.decide_note;
        }
        EXPECT_NE(stats::heading_text(r).find("towards"), std::string::npos) << c.id;
      }
    }
  }
}

TEST(ClaimRules, TheHaloIsMeasuredAgainstTheRunsOwnFarField) {
  // Δn₁/n̄₀ = +0.01 next to the intruder looks like no depletion against n̄₀, but the far field sits at +0.03
  // (the intruder raises the bed): a depletion of 2 % that persists, smaller than the paper's 5 % by 2.5.
  Synth r("one", 1, 0.9);
  r.band(halo(0.01, 0.03, 0.03, 0.002));
  const auto results = judge({r});
  const auto& dep = result_of(results, "fig1_depletion");
  EXPECT_EQ(dep.verdict, Verdict::reproduced) << dep.note;
  ASSERT_FALSE(dep.numbers.empty());
  EXPECT_NEAR(dep.numbers[0].value, -0.02, 1e-12);
  // The contrast's error: 4 columns next to it and 63 far ones of ± 0.002 each.
  EXPECT_NEAR(dep.numbers[0].error, 0.002 * std::sqrt(1.0 / 4 + 1.0 / 63), 1e-12);
  const stats::Number* far = number_named(dep, "the far field");
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->value, 0.03, 1e-12);
  const stats::Number* n0 = number_named(dep, "Δn₁/n̄₀ next to the intruder (against n̄₀)");
  ASSERT_TRUE(n0);
  EXPECT_NEAR(n0->value, 0.01, 1e-12);
  const auto& size = result_of(results, "fig1_depletion_size");
  EXPECT_EQ(size.verdict, Verdict::contradicted);
  const stats::Number* factor = number_named(size, "the paper's 5 % over the measured");
  ASSERT_TRUE(factor);
  EXPECT_NEAR(factor->value, 2.5, 1e-9);
  EXPECT_NE(size.note.find("smaller than the paper's 5 %, by a factor 2.5"), std::string::npos) << size.note;
  // The excess further out is the far field's level itself: nothing above it.
  const auto& excess = result_of(results, "fig1_excess");
  EXPECT_NEAR(excess.numbers[0].value, 0.0, 1e-12);
  EXPECT_EQ(excess.verdict, Verdict::undecided);
}

TEST(ClaimRules, TheRangeIsTheZeroCrossingAgainstTheFarField) {
  // A linear rise from −0.02 at the intruder through the far field's +0.005 at 24 mm = 4 D (out to 30 mm):
  // linear interpolation between columns is exact on a line.
  Synth r("one", 1, 0.9);
  r.band([](double x, int) {
    const double a = std::fabs(x);
    return Entry{a < 0.004 ? -1.0 : 0.005 + (a < 0.03 ? -0.02 + 0.02 * a / 0.024 : 0.0), 1e-5};
  });
  const auto results = judge({r});
  const auto& range = result_of(results, "fig1_range");
  EXPECT_NEAR(range.numbers[0].value, 4.0, 1e-6);
  EXPECT_EQ(range.numbers[0].unit, "D");
  EXPECT_LT(range.numbers[0].error, 0.01);
  EXPECT_EQ(range.verdict, Verdict::reproduced);
  // No depletion next to the intruder: the range is not judged (a prerequisite), never contradicted.
  Synth flat("one", 1, 0.9);
  flat.band(halo(0.01, 0.0, 0.0, 0.001));
  const auto& none = result_of(judge({flat}), "fig1_range");
  EXPECT_EQ(none.verdict, Verdict::undecided);
  EXPECT_NE(none.note.find("not judged"), std::string::npos) << none.note;
}

TEST(ClaimRules, NoHaloAtPointSevenIsMeasuredAgainstTheNineSystemsHalo) {
  // The 0.9 system's halo is 1 % only: a 0.7 contrast of −0.8 % is more than half of it (contradicted),
  // though a fixed −2.5 % bar would call it no halo.
  Synth r7("one07", 1, 0.7), r9("one", 1, 0.9);
  r9.band(halo(-0.004, 0.006, 0.006, 0.001));
  r7.band(halo(-0.002, 0.006, 0.006, 0.001));
  const auto& r = result_of(judge({r7, r9}), "e07_no_halo");
  EXPECT_EQ(r.verdict, Verdict::contradicted);
  EXPECT_NEAR(r.numbers[2].value, -0.008 + 0.005, 1e-12);
  // The power calculation's effect: no reduction at 0.7, so c₇ − ½ c₉ = −½ c₉.
  EXPECT_NEAR(r.conditions.back().effect, 0.005, 1e-12);
}

TEST(ClaimRules, TheInsetCurveIsJudgedOverTheVisitedSeparationsWithoutBinZero) {
  // Bin 0 (touching) strongly attractive, bins 1–7 repulsive except one: the curve, time-weighted, is
  // repulsive. Weights 0.3 at bin 1 (F = −0.03), 0.1 at bins 2–7 (F = −0.01, bin 5 +0.02):
  //   (0.3 · −0.03 + 0.1 · (5 · −0.01 + 0.02)) / 0.9 = −0.012 / 0.9.
  Synth r("two07", 2, 0.7);
  r.series("force_md_mean", 8, [](int b) {
    return Entry{b == 0 ? 0.9 : b == 1 ? -0.03 : b == 5 ? 0.02 : -0.01, 0.002};
  });
  r.series("separation_time", 17, [](int b) { return Entry{b == 1 ? 0.3 : 0.1, 0.001}; });
  const auto& res = result_of(judge({r}), "inset_repulsive");
  EXPECT_NEAR(res.numbers[0].value, -0.012 / 0.9, 1e-12);
  EXPECT_NEAR(res.numbers[0].error, 0.002 * std::sqrt(0.09 + 6 * 0.01) / 0.9, 1e-12);
  EXPECT_EQ(res.verdict, Verdict::reproduced);
  const stats::Number* down = number_named(res, "bins repulsive by 2σ");
  ASSERT_TRUE(down);
  EXPECT_EQ(down->value, 6);
  // Time at 1–5 D: 0.3 + 3 · 0.1 = 0.6 against a uniform pair's 4 · 6 mm / 100 mm = 0.24.
  const stats::Number* together = number_named(res, "time at 1–5 D against a uniform pair");
  ASSERT_TRUE(together);
  EXPECT_NEAR(together->value, 0.6 / 0.24, 1e-12);
  // A bin without an error (seen in fewer than two blocks) is no part of the curve.
  Synth sparse("two07", 2, 0.7);
  sparse.series("force_md_mean", 8, [](int b) { return Entry{b == 2 ? 5.0 : -0.01, b == 2 ? NAN : 0.002}; });
  sparse.series("separation_time", 17, uniform_time);
  EXPECT_NEAR(result_of(judge({sparse}), "inset_repulsive").numbers[0].value, -0.01, 1e-12);
}

TEST(ClaimRules, AnAgreementThatHangsOnThePixelIsNotJudged) {
  // Slope 1.0 at the paper's pixel, 0.2 over the rows: which pixel is "the" pixel decides the verdict, so
  // neither verdict is given; the spread between the choices is reported.
  const auto& r = result_of(judge({fig5_run(1.0, 0.2, 0, 0.002)}), "fig5_scale");
  EXPECT_EQ(r.verdict, Verdict::undecided);
  EXPECT_NE(r.note.find("not judged"), std::string::npos) << r.note;
  // The windows' trapezoid of a · 0.1 cos: slope a cos(π/20) against the MD force, noise-free.
  EXPECT_NEAR(r.numbers[0].value, std::cos(std::numbers::pi / 20), 2e-3);
  EXPECT_NEAR(r.numbers[1].value, 0.2 * std::cos(std::numbers::pi / 20), 2e-3);
  const stats::Number* spread = number_named(r, "spread over the pixel choices");
  ASSERT_TRUE(spread);
  EXPECT_NEAR(spread->value, 0.8 * std::cos(std::numbers::pi / 20), 3e-3);
}

TEST(ClaimRules, MeasuresRecoverKnownValues) {
  Synth r("one", 1, 0.9);
  r.band(halo(0, 0, 0, 0.1));
  const Field& mean = r.run.fields.back();
  // 4 … 10 mm: the pixels wholly inside are centred at 6 and 8 mm, both sides; beyond 6 D = 36 mm, those
  // centred at 38 … 100 mm (32 on the left, with the antipode) and 38 … 98 mm (31).
  EXPECT_EQ(stats::columns_at(mean, 0.004, 0.010).size(), 4u);
  EXPECT_EQ(stats::far_columns(mean, 0.036).size(), 63u);
  // The redrawn error of a mean of 20 entries of ± 0.1 is 0.1/√20; 400 draws estimate it to ± 3.5 %.
  stats::Series s{std::vector<double>(20, 1.0), std::vector<double>(20, 0.1)};
  const double e = stats::redrawn_error({s}, [](const std::vector<stats::Series>& in) {
    double m = 0;
    for (double v : in[0].value) m += v / 20;
    return m;
  });
  EXPECT_NEAR(e, 0.1 / std::sqrt(20.0), 0.15 * 0.1 / std::sqrt(20.0));
  // Matched filter: half the pulse two windows later gives lag 2 and strength ½ (noise-free template); a
  // sinusoid 1.5 windows later gives 1.5 exactly (the parabola through a cosine's symmetric pair).
  stats::Series t, f, g;
  for (int k = 0; k < 20; ++k) {
    const auto p = pulse(0.1, -0.1, 7, 0)(3, k);
    t.value.push_back(p.first);
    t.error.push_back(0);
    f.value.push_back(0.5 * pulse(0.1, -0.1, 7, 0)(3, (k + 18) % 20).first);
    f.error.push_back(0);
    g.value.push_back(std::cos(2 * std::numbers::pi * (k - 1.5) / 20));
    g.error.push_back(0);
  }
  const stats::Matched m = stats::matched_filter(f, t);
  EXPECT_NEAR(m.lag.value, 2.0, 1e-9);
  EXPECT_EQ(m.shift, 2);
  EXPECT_NEAR(m.strength.value, 0.5, 1e-12);
  stats::Series c;
  for (int k = 0; k < 20; ++k) {
    c.value.push_back(std::cos(2 * std::numbers::pi * k / 20));
    c.error.push_back(0);
  }
  EXPECT_NEAR(stats::matched_filter(g, c).lag.value, 1.5, 1e-9);
  EXPECT_NEAR(stats::matched_filter(c, g).lag.value, -1.5, 1e-9);
}

// Held pairs are a second measurement, never the free pair's: the same runs marked held leave the free claim
// not run and give the held one its verdict; a held run's one bin (coordinate 3) is read at index 3.
TEST(ClaimRules, AHeldPairIsASecondMeasurementNeverTheFreePairs) {
  const auto sc = scenarios();
  const auto results = judge(held_runs(sc.at("e07_net_shift")(Verdict::reproduced)));
  EXPECT_EQ(result_of(results, "e07_net_shift").verdict, Verdict::not_run);
  EXPECT_EQ(result_of(results, "e07_net_shift_held").verdict, Verdict::reproduced);
  const auto free = judge(sc.at("e07_net_shift")(Verdict::reproduced));
  EXPECT_EQ(result_of(free, "e07_net_shift").verdict, Verdict::reproduced);
  EXPECT_EQ(result_of(free, "e07_net_shift_held").verdict, Verdict::not_run);

  stats::ClaimRun r;
  Field f{"force_md_mean", "", "intruder weights", {Axis{"bin", "", {3}, ""}}, {0.01}, {0.002}, 0, 0, {}};
  f.attrs["held_separation_m"] = 0.021;
  f.jack = {0.011, 0.009};
  f.jack_groups = {2};
  r.fields.push_back(f);
  stats::pad_held_bins(r);
  const Field& p = r.fields[0];
  ASSERT_EQ(p.axes[0].coords, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_TRUE(std::isnan(p.value[0]) && std::isnan(p.error[2]));
  EXPECT_EQ(p.value[3], 0.01);
  EXPECT_EQ(p.error[3], 0.002);
  ASSERT_EQ(p.jack.size(), 8u);
  EXPECT_EQ(p.jack[3], 0.011);
  EXPECT_EQ(p.jack[7], 0.009);
  EXPECT_TRUE(std::isnan(p.jack[4]));
}

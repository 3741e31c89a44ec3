// The claims' errors (stats/claims.hpp, claims_errors.cpp): jackknife over the runs' block replicas,
// Student's t, first looks, the heading, and the power calculation that names the bottleneck run. Synthetic
// ClaimRuns with replicas built by hand, where the answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/rng.hpp"
#include "stats/claims.hpp"
#include "stats/claims_errors.hpp"

using namespace vb;
using stats::Verdict;

namespace {

constexpr double kPeriod = 1.0 / 30;

// A run of `blocks` block means of `n` entries: the field's value is their mean, its error the batch-means
// error, and its replicas the means with one block left out (jack_groups = {blocks}).
struct Blocked {
  stats::ClaimRun run;
  Blocked(const std::string& dir, double seconds) {
    run.dir = dir;
    Field meta{"meta", "", "", {Axis{"i", "", {0}, ""}}, {0}, {0}, 0, 0, {{"period_s", kPeriod}}};
    run.fields.push_back(meta);
    run.scalars["cycles"] = {"cycles", "", seconds / kPeriod, 0, 0, 0};
  }
  // blocks[b][i]: block b's mean of entry i.
  Blocked& field(const std::string& name, const std::vector<std::vector<double>>& blocks) {
    const std::size_t B = blocks.size(), n = blocks[0].size();
    Field f{name, name, "", {Axis{"i", "", {}, ""}}, {}, {}, 0, 0, {}};
    for (std::size_t i = 0; i < n; ++i) {
      f.axes[0].coords.push_back(static_cast<double>(i));
      double m = 0, v = 0;
      for (const auto& b : blocks) m += b[i] / B;
      for (const auto& b : blocks) v += (b[i] - m) * (b[i] - m);
      f.value.push_back(m);
      f.error.push_back(std::sqrt(v / (B * (B - 1.0))));
    }
    for (std::size_t j = 0; j < B; ++j)
      for (std::size_t i = 0; i < n; ++i) f.jack.push_back((f.value[i] * B - blocks[j][i]) / (B - 1.0));
    f.jack_groups = {static_cast<int>(B)};
    run.fields.push_back(f);
    return *this;
  }
  // The same with a reference's blocks added (a Δ field): the run's blocks, then the reference's, named.
  Blocked& field_with_reference(const std::vector<double>& own, const std::vector<double>& ref,
                                const std::string& ref_name) {
    const double B = own.size(), R = ref.size();
    double mo = 0, mr = 0, vo = 0, vr = 0;
    for (double x : own) mo += x / B;
    for (double x : ref) mr += x / R;
    for (double x : own) vo += (x - mo) * (x - mo) / (B * (B - 1));
    for (double x : ref) vr += (x - mr) * (x - mr) / (R * (R - 1));
    Field f{"f", "f", "", {Axis{"i", "", {0}, ""}}, {mo + mr}, {std::sqrt(vo + vr)}, 0, 0, {}};
    for (double x : own) f.jack.push_back((mo * B - x) / (B - 1) + mr);
    for (double x : ref) f.jack.push_back(mo + (mr * R - x) / (R - 1));
    f.jack_groups = {static_cast<int>(B), static_cast<int>(R)};
    run.fields.push_back(f);
    run.jack_sources = {run.dir, ref_name};
    return *this;
  }
  // A scalar without replicas (the published runs' case) and the run's block count.
  Blocked& plain(const std::string& name, double v, double e) {
    run.scalars[name] = {name, "", v, e, 0, 0};
    return *this;
  }
  Blocked& blocks(int b) { return plain("blocks", b, 0); }
};

// Normal draws.
std::vector<std::vector<double>> draws(std::size_t blocks, std::size_t n, double mean, double sd,
                                       unsigned seed, double corr = 0) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::vector<double>> out(blocks, std::vector<double>(n));
  for (auto& b : out) {
    const double common = g(gen);
    for (auto& x : b) x = mean + sd * (std::sqrt(corr) * common + std::sqrt(1 - corr) * g(gen));
  }
  return out;
}

// A claim of entry 0 of field `f` of each of its runs: q = Σ_r sign_r · f_r[0] (+ sign2 · f[1] of run 0),
// "q > 0".
stats::Claim claim_of(std::size_t runs, double sign1 = 1, double entry1 = 0, double effect = NAN) {
  stats::Claim c;
  c.id = "synthetic";
  c.systems.resize(runs);
  c.presets.resize(runs);
  c.needs.resize(runs);
  c.evaluate = [=](const stats::ClaimInput& in, stats::ClaimResult& r) {
    double q = 0, v = 0;
    for (const auto* run : in.runs) {
      const Field* f = run->find("f");
      q += f->value[0];
      v += f->error[0] * f->error[0];
    }
    if (entry1 != 0) {
      const Field* f = in.runs[0]->find("f");
      q += sign1 * f->value[1];
      v += f->error[1] * f->error[1];  // in quadrature: the rule knows no covariance
    }
    r.numbers.push_back({"q", q, std::sqrt(v), ""});
    r.conditions.push_back(stats::with_effect(
        stats::cond_greater("q > 0", q, std::sqrt(v), 0, in.options ? *in.options : stats::ClaimOptions{}),
        effect));
  };
  return c;
}

}  // namespace

TEST(ClaimErrors, StudentTMatchesTables) {
  // Two-sided 5 % points: t(10) = 2.228, t(2) = 4.303, t(30) = 2.042 (standard tables, 4 digits).
  EXPECT_NEAR(stats::student_t_cdf(2.228, 10), 0.975, 5e-5);
  EXPECT_NEAR(stats::student_t_cdf(4.303, 2), 0.975, 5e-5);
  EXPECT_NEAR(stats::student_t_cdf(2.042, 30), 0.975, 5e-5);
  EXPECT_NEAR(stats::student_t_cdf(-2.228, 10), 0.025, 5e-5);
  // ν = 1 is Cauchy: F = ½ + atan(t)/π; ν = 2 has F = ½ + t / (2 √(t² + 2)), exactly.
  EXPECT_NEAR(stats::student_t_cdf(3, 1), 0.5 + std::atan(3.0) / M_PI, 1e-12);
  EXPECT_NEAR(stats::student_t_cdf(7, 2), 0.5 + 7 / (2 * std::sqrt(51.0)), 1e-12);
  // Large ν: the normal less its first correction, φ(t) (t³ + t)/(4ν) (the next is O(ν⁻²), 1e-9 here).
  const double phi = std::exp(-1.96 * 1.96 / 2) / std::sqrt(2 * M_PI);
  EXPECT_NEAR(stats::student_t_cdf(1.96, 1e4),
              0.5 * std::erfc(-1.96 / std::sqrt(2.0)) - phi * (std::pow(1.96, 3) + 1.96) / 4e4, 1e-8);
  EXPECT_NEAR(stats::student_t_cdf(1.96, 1e9), 0.5 * std::erfc(-1.96 / std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(stats::normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(stats::normal_quantile(1e-10), -6.361340902404056, 1e-9);
  // Normal-equivalent z: the same tail. 4.303 at ν = 2 is the normal 1.95996; t is z at ν = ∞; the sign
  // follows t; a t far out keeps its precision (ν = 2, t = 1e4: tail ≈ 1/(2 t²) = 5e-9, z ≈ 5.7).
  EXPECT_NEAR(stats::t_to_z(4.303, 2), 1.95996, 2e-4);
  EXPECT_NEAR(stats::t_to_z(-2.228, 10), -1.95996, 2e-4);
  EXPECT_DOUBLE_EQ(stats::t_to_z(1.5, INFINITY), 1.5);
  EXPECT_NEAR(stats::t_to_z(1e4, 2), -stats::normal_quantile(0.5 * (1 - 1e4 / std::sqrt(1e8 + 2))), 1e-6);
  EXPECT_TRUE(std::isnan(stats::t_to_z(1, 0)));
}

TEST(ClaimErrors, TheJackknifeOfAMeanIsTheBatchMeansError) {
  // The jackknife of a linear quantity reproduces the batch-means error exactly ((B − 1)/B Σ (q_j − q̄)² =
  // Σ (x_b − x̄)² / (B (B − 1))), with ν = B − 1.
  Blocked r("run", 400);
  r.field("f", draws(40, 2, 0.01, 0.05, 1));
  const Field& f = r.run.fields.back();
  const auto res = stats::evaluate_claim(claim_of(1), {&r.run});
  ASSERT_EQ(res.numbers.size(), 1u);
  EXPECT_NEAR(res.numbers[0].error, f.error[0], 1e-12 * f.error[0]);
  EXPECT_NEAR(res.numbers[0].origin.dof, 39, 1e-9);
  EXPECT_EQ(res.numbers[0].origin.source, "blocks (jackknife, 40)");
  EXPECT_EQ(res.conditions[0].origin.source, "blocks (jackknife, 40)");
  EXPECT_EQ(res.blocks, 40);
  // Judged with t at 39 dof: z a little below t.
  const double t = f.value[0] / f.error[0];
  EXPECT_NEAR(res.conditions[0].t, t, 1e-9 * std::fabs(t));
  EXPECT_NEAR(res.conditions[0].z, stats::t_to_z(t, 39), 1e-9);
}

TEST(ClaimErrors, CorrelatedEntriesAndIndependentRuns) {
  // f[0] − f[1] with a correlation of 0.8 between the entries: the rule's quadrature overstates its error by
  // √(1/(1 − ρ)) ≈ 2.2; the jackknife gives the spread of the difference itself.
  Blocked r("run", 400);
  const auto blocks = draws(40, 2, 0.0, 0.05, 2, 0.8);
  r.field("f", blocks);
  std::vector<double> diff;
  for (const auto& b : blocks) diff.push_back(b[0] - b[1]);
  double m = 0, v = 0;
  for (double x : diff) m += x / 40;
  for (double x : diff) v += (x - m) * (x - m);
  const double batch = std::sqrt(v / (40 * 39.0));
  const auto res = stats::evaluate_claim(claim_of(1, -1, 1), {&r.run});
  EXPECT_NEAR(res.numbers[0].error, batch, 1e-12);
  const Field& f = r.run.fields.back();
  EXPECT_LT(res.numbers[0].error, 0.7 * std::hypot(f.error[0], f.error[1]));
  // Two independent runs: their variances add, each run's share is its own, ν from Welch–Satterthwaite.
  Blocked a("a", 400), b("b", 100);
  a.field("f", draws(40, 1, 0.01, 0.05, 3));
  b.field("f", draws(10, 1, 0.01, 0.05, 4));
  const double ea = a.run.fields.back().error[0], eb = b.run.fields.back().error[0];
  const auto two = stats::evaluate_claim(claim_of(2), {&a.run, &b.run});
  EXPECT_NEAR(two.numbers[0].error, std::hypot(ea, eb), 1e-12);
  const auto& shares = two.numbers[0].origin.shares;
  ASSERT_EQ(shares.size(), 2u);
  EXPECT_NEAR(shares[0].variance, ea * ea, 1e-15);
  EXPECT_NEAR(shares[1].variance, eb * eb, 1e-15);
  const double nu = std::pow(ea * ea + eb * eb, 2) / (std::pow(ea, 4) / 39 + std::pow(eb, 4) / 9);
  EXPECT_NEAR(two.numbers[0].origin.dof, nu, 1e-9 * nu);
  // The same run used twice (a shared reference) leaves its blocks out together: the error doubles.
  const auto same = stats::evaluate_claim(claim_of(2), {&a.run, &a.run});
  EXPECT_NEAR(same.numbers[0].error, 2 * ea, 1e-12);
}

TEST(ClaimErrors, RunsSharingAReferenceLeaveItsBlocksOutTogether) {
  // q = f_a + f_b, each with the same reference's mean added: its variance counts (2σ_r)² when shared, not
  // 2σ_r² as for two references; a reference of 5 blocks does not make a run of 20 a first look.
  auto column = [](std::size_t n, double sd, unsigned seed) {
    std::vector<double> v;
    for (const auto& b : draws(n, 1, 0, sd, seed)) v.push_back(b[0]);
    return v;
  };
  const auto xa = column(20, 0.05, 12), xb = column(20, 0.05, 13), ref = column(5, 0.05, 14);
  auto var_of = [](const std::vector<double>& x) {
    double m = 0, v = 0;
    for (double y : x) m += y / x.size();
    for (double y : x) v += (y - m) * (y - m) / (x.size() * (x.size() - 1.0));
    return v;
  };
  const double va = var_of(xa), vb = var_of(xb), vr = var_of(ref);
  Blocked a("a", 200), b("b", 200), b2("b2", 200);
  a.field_with_reference(xa, ref, "ref");
  b.field_with_reference(xb, ref, "ref");
  b2.field_with_reference(xb, ref, "another ref");
  const auto shared = stats::evaluate_claim(claim_of(2), {&a.run, &b.run});
  EXPECT_NEAR(shared.numbers[0].error, std::sqrt(va + vb + 4 * vr), 1e-12);
  EXPECT_EQ(shared.numbers[0].origin.shares.size(), 3u);
  const auto apart = stats::evaluate_claim(claim_of(2), {&a.run, &b2.run});
  EXPECT_NEAR(apart.numbers[0].error, std::sqrt(va + vb + 2 * vr), 1e-12);
  EXPECT_EQ(shared.blocks, 20);
  EXPECT_NE(shared.verdict, Verdict::first_look);
  // ν: the reference's 4 degrees of freedom weigh by its share.
  const double v = va + vb + 4 * vr, nu = v * v / (va * va / 19 + vb * vb / 19 + 16 * vr * vr / 4);
  EXPECT_NEAR(shared.numbers[0].origin.dof, nu, 1e-9 * nu);
}

TEST(ClaimErrors, FewerThanTenBlocksIsAFirstLookThatLeans) {
  // 5 blocks with q at 5σ: a reproduced claim at ten blocks, a first look at five.
  auto with_blocks = [](int B, unsigned seed) {
    Blocked r("run", 10.0 * B);
    auto d = draws(B, 1, 0, 0.05, seed);
    double m = 0;
    for (const auto& b : d) m += b[0] / B;
    double v = 0;
    for (const auto& b : d) v += (b[0] - m) * (b[0] - m);
    const double se = std::sqrt(v / (B * (B - 1.0)));
    for (auto& b : d) b[0] += 5 * se - m;  // the mean at +5σ
    r.field("f", d);
    return r;
  };
  const Blocked five = with_blocks(5, 5), twelve = with_blocks(12, 6);
  const auto r5 = stats::evaluate_claim(claim_of(1), {&five.run});
  EXPECT_EQ(r5.verdict, Verdict::first_look);
  EXPECT_EQ(r5.blocks, 5);
  EXPECT_EQ(stats::verdict_text(r5), "first look (5 blocks)");
  EXPECT_GT(r5.lean_z, 0);
  EXPECT_NE(stats::heading_text(r5).find("towards reproduced"), std::string::npos) << stats::heading_text(r5);
  // Its condition holds at t = 5 with 4 dof (z = 2.6), but the claim waits for ten blocks: 2× the run.
  EXPECT_EQ(r5.conditions[0].verdict, Verdict::reproduced);
  EXPECT_NEAR(r5.conditions[0].z, stats::t_to_z(5, 4), 1e-9);
  EXPECT_NEAR(r5.decide_factor, 2.0, 1e-12);
  EXPECT_NEAR(r5.decide_seconds, 100, 1e-9);
  EXPECT_EQ(stats::evaluate_claim(claim_of(1), {&twelve.run}).verdict, Verdict::reproduced);
}

TEST(ClaimErrors, WithoutReplicasThePropagatedErrorStaysWithBlocksDof) {
  // The published runs' case: no replicas; the rule's error stays, ν = blocks − 1, and the note says so. At
  // 3 blocks a 2.5σ value is undecided and a first look (t = 2.5 with 2 dof is z = 1.52, not 2.5).
  Blocked r("run", 90);
  r.blocks(3);
  Field f{"f", "f", "", {Axis{"i", "", {0, 1}, ""}}, {0.025, 0}, {0.01, 0.01}, 0, 0, {}};
  r.run.fields.push_back(f);
  const auto res = stats::evaluate_claim(claim_of(1), {&r.run});
  EXPECT_NEAR(res.numbers[0].error, 0.01, 1e-15);
  EXPECT_EQ(res.numbers[0].origin.source, "propagated (no blocks exported)");
  EXPECT_NEAR(res.conditions[0].origin.dof, 2, 0);
  // ν = 2: the tail is ½ (1 − t/√(t² + 2)) exactly.
  EXPECT_NEAR(res.conditions[0].z, -stats::normal_quantile(0.5 * (1 - 2.5 / std::sqrt(8.25))), 1e-9);
  EXPECT_EQ(res.conditions[0].verdict, Verdict::undecided);
  EXPECT_EQ(res.verdict, Verdict::first_look);
  EXPECT_NE(res.error_note.find("propagated (no blocks exported)"), std::string::npos) << res.error_note;
  // A run with replicas next to one without: what depends on the run without stays propagated.
  Blocked a("a", 400);
  a.field("f", draws(40, 1, 0.01, 0.05, 7));
  Blocked b("b", 400);
  b.blocks(40);
  b.run.fields.push_back(f);
  const auto mixed = stats::evaluate_claim(claim_of(2), {&a.run, &b.run});
  EXPECT_EQ(mixed.numbers[0].origin.source, "propagated (no blocks exported for b)");
  EXPECT_NEAR(mixed.numbers[0].error, std::hypot(a.run.fields.back().error[0], 0.01), 1e-12);
  // Two runs without replicas: the propagated variance is split by leaving each run's errors out (0.01² and
  // 0.02² here), ν by Welch–Satterthwaite over their blocks (40 and 3), and the time names the bottleneck.
  Blocked c("c", 400), d("d", 30);
  c.blocks(40);
  d.blocks(3);
  c.run.fields.push_back(f);
  Field fd = f;
  fd.value = {0.03, 0};
  fd.error = {0.02, 0.02};
  d.run.fields.push_back(fd);
  const auto split = stats::evaluate_claim(claim_of(2), {&c.run, &d.run});
  const auto& sh = split.numbers[0].origin.shares;
  ASSERT_EQ(sh.size(), 2u);
  EXPECT_NEAR(sh[0].variance, 1e-4, 1e-12);
  EXPECT_NEAR(sh[1].variance, 4e-4, 1e-12);
  EXPECT_NEAR(split.numbers[0].origin.dof, 25e-8 / (1e-8 / 39 + 16e-8 / 2), 1e-9);
  // q = 0.055 ± 0.0224 heads for holding (z ≥ 1): σ_req = 0.055/3, d alone must bring 4e-4 to σ_req² − 1e-4
  // (1.7×); being a first look, d also needs ten blocks, 10/3×, which is more.
  ASSERT_EQ(split.verdict, Verdict::first_look);
  EXPECT_EQ(split.decide_run, "d");
  const double req = 0.055 / 3, fac = 4e-4 / (req * req - 1e-4);
  EXPECT_NEAR(fac, 1.694, 1e-3);
  EXPECT_NEAR(split.decide_factor, 10.0 / 3, 1e-12);
  EXPECT_NEAR(split.decide_seconds, 100, 1e-9);
  // At 12 blocks and q = 0.04 (t = 1.79, ν = 16.9: undecided) it is no first look: the power calculation
  // alone, σ_req = 0.04/3.
  d.blocks(12);
  d.run.fields.back().value[0] = 0.015;
  const auto powered = stats::evaluate_claim(claim_of(2), {&c.run, &d.run});
  ASSERT_EQ(powered.verdict, Verdict::undecided);
  EXPECT_EQ(powered.decide_run, "d");
  const double req2 = std::pow(0.04 / 3, 2), fac2 = 4e-4 / (req2 - 1e-4);
  EXPECT_NEAR(powered.decide_factor, fac2, 1e-9 * fac2);
  EXPECT_NEAR(powered.decide_seconds, 30 * fac2, 1e-6 * fac2);
}

TEST(ClaimErrors, ANaNReplicaKeepsThePropagatedError) {
  Blocked r("run", 400);
  r.field("f", draws(20, 1, 0.01, 0.05, 8));
  Field& f = r.run.fields.back();
  f.jack[3] = NAN;  // entry 0 cannot be formed without block 3
  const auto res = stats::evaluate_claim(claim_of(1), {&r.run});
  EXPECT_EQ(res.numbers[0].origin.source, "propagated (a replica of run gives no value)");
  EXPECT_NEAR(res.numbers[0].error, f.error[0], 0);
  EXPECT_NEAR(res.numbers[0].origin.dof, 19, 0);  // ν from the run's blocks (its replicas' groups)
  // A rule that turns a missing input into a number (a count of finite entries of a field without replicas:
  // 0 in every replica, 2 in full) is caught by the replicas' mean, not given a zero error.
  Field plain{"g", "g", "", {Axis{"i", "", {0, 1}, ""}}, {1, 2}, {0.1, 0.1}, 0, 0, {}};
  r.run.fields.push_back(plain);
  stats::Claim count;
  count.id = "count";
  count.systems.resize(1);
  count.presets.resize(1);
  count.needs.resize(1);
  count.evaluate = [](const stats::ClaimInput& in, stats::ClaimResult& out) {
    double n = 0;
    for (double v : in.runs[0]->find("g")->value) n += std::isfinite(v);
    out.numbers.push_back({"finite entries", n, NAN, ""});
  };
  const auto counted = stats::evaluate_claim(count, {&r.run});
  EXPECT_EQ(counted.numbers[0].origin.source,
            "propagated (the replicas of run do not scatter about the value)");
  EXPECT_TRUE(std::isnan(counted.numbers[0].error));
}

TEST(ClaimErrors, TheBottleneckRunAndTheSecondsItNeeds) {
  // q = a + b at z ≈ 1, with b's variance 9× a's: the power calculation (no effect stated: the measured q,
  // |z| ≥ 1) needs σ_req = q / 3; the bottleneck is b, which alone must bring its variance to σ_req² − v_a.
  Blocked a("a", 400), b("b", 100);
  auto da = draws(40, 1, 0, 0.05, 9), db = draws(40, 1, 0, 0.15, 10);
  a.field("f", da);
  b.field("f", db);
  const double ea = a.run.fields.back().error[0], eb = b.run.fields.back().error[0];
  const double sigma = std::hypot(ea, eb);
  // Shift b's blocks so that q = 1.2 σ.
  const double shift = 1.2 * sigma - (a.run.fields.back().value[0] + b.run.fields.back().value[0]);
  for (auto& x : db) x[0] += shift;
  b.run.fields.pop_back();
  b.field("f", db);
  const auto res = stats::evaluate_claim(claim_of(2), {&a.run, &b.run});
  ASSERT_EQ(res.verdict, Verdict::undecided);
  EXPECT_NEAR(res.lean_z, stats::t_to_z(1.2, res.conditions[0].origin.dof), 1e-9);
  EXPECT_NE(stats::heading_text(res).find("towards reproduced"), std::string::npos);
  const double req = res.numbers[0].value / 3;
  ASSERT_GT(req * req, ea * ea) << "the test needs b alone to be able to reach σ_req";
  const double f = eb * eb / (req * req - ea * ea);
  EXPECT_EQ(res.decide_run, "b");
  EXPECT_NEAR(res.decide_factor, f, 1e-9 * f);
  EXPECT_NEAR(res.decide_seconds, 100 * f, 1e-6 * f);
  // With the effect the paper states far below the measured value, b alone cannot: every run, one factor.
  const auto small = stats::evaluate_claim(claim_of(2, 1, 0, 0.1 * sigma), {&a.run, &b.run});
  EXPECT_EQ(small.decide_run, "every run");
  EXPECT_NEAR(small.decide_factor, std::pow(sigma / (0.1 * sigma / 3), 2), 1e-6 * small.decide_factor);
  ASSERT_EQ(small.decide_runs.size(), 2u);
  EXPECT_NEAR(small.decide_runs[0].seconds, 400 * small.decide_factor, 1e-6 * small.decide_runs[0].seconds);
  // An effect far beyond the measured value would already show: the measured value prices it instead.
  const auto large = stats::evaluate_claim(claim_of(2, 1, 0, 10 * sigma), {&a.run, &b.run});
  EXPECT_EQ(large.decide_run, "b");
  EXPECT_NEAR(large.decide_factor, f, 1e-9 * f);
  EXPECT_NE(large.decide_note.find("priced from the measured value"), std::string::npos) << large.decide_note;
  // Within 1σ and no effect stated: the effect is unknown, no time, but the heading is there.
  const auto vague = stats::evaluate_claim(claim_of(2, 1, 0), {&a.run, &a.run});
  if (std::fabs(vague.lean_z) < 1) {
    EXPECT_TRUE(std::isnan(vague.decide_seconds));
    EXPECT_NE(vague.decide_note.find("effect unknown"), std::string::npos) << vague.decide_note;
  }
}

TEST(ClaimErrors, AConditionIsJudgedAgainAfterItsErrorChanges) {
  // A rule whose own error is 10× too large: undecided by it, reproduced by the spread over blocks; every
  // slice of a cond_all is judged again.
  Blocked r("run", 400);
  auto d = draws(40, 3, 0, 0.05, 11);
  for (auto& b : d)
    for (auto& x : b) x += 0.05;  // 0.05 against a block-mean error of ≈ 0.008
  r.field("f", d);
  stats::Claim c;
  c.id = "slices";
  c.systems.resize(1);
  c.presets.resize(1);
  c.needs.resize(1);
  c.evaluate = [](const stats::ClaimInput& in, stats::ClaimResult& res) {
    const Field* f = in.runs[0]->find("f");
    std::vector<stats::Condition> parts;
    for (std::size_t k = 0; k < 3; ++k)
      parts.push_back(stats::cond_greater("slice", f->value[k], 10 * f->error[k], 0, *in.options));
    res.conditions.push_back(stats::cond_all("every slice", parts));
  };
  stats::ClaimRun no_replicas = r.run;
  no_replicas.fields.back().jack.clear();
  no_replicas.fields.back().jack_groups.clear();
  EXPECT_EQ(stats::evaluate_claim(c, {&no_replicas}).verdict, Verdict::undecided);
  const auto plain = stats::evaluate_claim(c, {&r.run});
  ASSERT_EQ(plain.conditions[0].parts.size(), 3u);
  EXPECT_EQ(plain.verdict, Verdict::reproduced);
  for (const auto& p : plain.conditions[0].parts) {
    EXPECT_EQ(p.verdict, Verdict::reproduced);
    EXPECT_EQ(p.origin.source, "blocks (jackknife, 40)");
  }
}

// Blocking from pseudo-values: independent block values give a flat σ against block length; block values that
// follow a slow wave (correlated over many blocks) give a σ that still rises, and the note says so.
TEST(ClaimErrors, BlockingAnalysisNamesBlocksShorterThanTheCorrelationTime) {
  const int B = 32;
  for (bool slow : {false, true}) {
    Rng rng(4);
    std::vector<double> x(B);
    for (int b = 0; b < B; ++b)
      x[b] = slow ? std::sin(2 * M_PI * b / 16.0) + 0.1 * (rng.uniform() - 0.5) : rng.uniform() - 0.5;
    double mean = 0;
    for (double v : x) mean += v / B;
    // The leave-one-out means of a linear statistic: q_j = (B x̄ − x_j) / (B − 1).
    std::vector<double> q;
    for (double v : x) q.push_back((B * mean - v) / (B - 1.0));
    const std::string note = stats::blocking_note("run", mean, q);
    EXPECT_NE(note.find("σ at 1×, 2×, 4×"), std::string::npos) << note;
    EXPECT_EQ(note.find("shorter than its correlation time") != std::string::npos, slow) << note;
  }
  EXPECT_TRUE(stats::blocking_note("run", 0.0, std::vector<double>(5, 0.0)).empty());  // under 8 blocks
}

// A run whose blocks the analysis found too short for a slow quantity says so on every claim that uses it.
TEST(ClaimErrors, ARunsBlockNotesReachItsClaims) {
  Blocked r("slow", 400);
  r.field("f", draws(40, 2, 0.01, 0.05, 1));
  r.run.block_notes = {"blocks of 30 cycles are shorter than the correlation time of the pair's separation"};
  const auto res = stats::evaluate_claim(claim_of(1), {&r.run});
  EXPECT_NE(res.note.find("slow: blocks of 30 cycles are shorter"), std::string::npos) << res.note;
}

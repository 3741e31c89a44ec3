// The measured statistics curve: the σ(T) = σ₁/√T fit on synthetic data with known exponents, and the plan
// reading the data file (its estimate follows the file; without one it falls back to PHYSICS.md §6).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/statistics_curve.hpp"
#include "scene/load.hpp"

using namespace vb;

namespace {

// Unit-variance noise from a sum of 12 uniforms.
double gauss(Rng& rng) {
  double e = -6;
  for (int k = 0; k < 12; ++k) e += rng.uniform();
  return e;
}

std::string data_file(const std::string& name, double halo, double force) {
  const std::string path = testing::TempDir() + "/" + name;
  nlohmann::json j = {
      {"fits",
       {{"halo_depth", {{"sigma1", halo}}}, {"force_md_3_4D", {{"sigma1", force}, {"bin_share", 0.4}}}}},
      {"max_sim_seconds", 213.3},
      {"measured", "test"},
      {"bed",
       {{"hosts", 1000},
        {"width_m", 0.2},
        {"intruder_diameter_m", 0.006},
        {"gamma", 3.6},
        {"frequency_hz", 30},
        {"restitution", 0.9},
        {"restitution_host_intruder", 0.9},
        {"integrator", "velocity_verlet"},
        {"tc_over_dt", 50}}}};
  std::ofstream(path) << j.dump(2);
  return path;
}

pipeline::Plan plan_with(const std::string& text, std::optional<std::string> data,
                         std::optional<double> target = {}) {
  pipeline::PlanOptions o;
  o.root = testing::TempDir() + "/curve_plan_root";
  o.statistics_data = std::move(data);
  o.target_error = target;
  return pipeline::make_plan(scene::load_scene_text(text, "s.toml"), o.root + "/run", o);
}

const std::string kOne = "[intruders]\ncount = 1\n[run]\nseconds = 100\n[[figure]]\nfield = \"dn1\"\n";
const std::string kTwo = "[run]\nseconds = 100\n[[figure]]\nfield = \"force\"\n";

}  // namespace

TEST(ErrorCurveFit, ExactPowerLawsGiveTheirExponent) {
  for (double p : {-0.5, -0.3, -0.7}) {
    std::vector<pipeline::ErrorPoint> pts;
    for (double t = 4; t <= 256; t *= 2) pts.push_back({t, 0.08 * std::pow(t, p), t});
    const pipeline::ErrorFit f = pipeline::fit_error_curve(pts);
    EXPECT_EQ(f.points, pts.size());
    EXPECT_NEAR(f.exponent, p, 1e-12);
    if (p == -0.5) {
      EXPECT_NEAR(f.sigma1, 0.08, 1e-12);
      EXPECT_NEAR(f.chi2_per_dof, 0, 1e-20);
    } else {
      EXPECT_GT(f.chi2_per_dof, 1.0);  // the 1/√T law does not hold: said so
    }
  }
}

// Nested estimates as one run makes them: the standard error of the mean of the first B blocks (block means
// of σ_b, one block per 2 s), at doubling B. σ(T) = σ_b / √(T / 2 s), so σ₁ = σ_b √2 and the exponent −½; the
// fit must find both within its stated errors (4σ, over 40 seeded runs on average and one by one).
TEST(ErrorCurveFit, NestedBlockErrorsFollowOneOverRootT) {
  Rng rng(11);
  const double sb = 0.05, block_s = 2.0;
  double mean_p = 0, mean_s1 = 0;
  const int runs = 40;
  for (int r = 0; r < runs; ++r) {
    std::vector<double> blocks(512);
    for (auto& b : blocks) b = sb * gauss(rng);
    std::vector<pipeline::ErrorPoint> pts;
    for (std::size_t n = 8; n <= blocks.size(); n *= 2) {
      double m = 0, v = 0;
      for (std::size_t i = 0; i < n; ++i) m += blocks[i] / n;
      for (std::size_t i = 0; i < n; ++i) v += std::pow(blocks[i] - m, 2) / (n - 1);
      pts.push_back({n * block_s, std::sqrt(v / n), static_cast<double>(n)});
    }
    const pipeline::ErrorFit f = pipeline::fit_error_curve(pts);
    EXPECT_LT(std::fabs(f.exponent + 0.5), 4 * f.exponent_error + 0.02) << "run " << r;
    EXPECT_LT(std::fabs(f.sigma1 / (sb * std::sqrt(block_s)) - 1), 4 * f.sigma1_rel_error + 0.02)
        << "run " << r;
    mean_p += f.exponent / runs;
    mean_s1 += f.sigma1 / runs;
  }
  EXPECT_NEAR(mean_p, -0.5, 0.03);
  EXPECT_NEAR(mean_s1 / (sb * std::sqrt(block_s)), 1.0, 0.03);
}

TEST(ErrorCurveFit, SkipsPointsWithoutAnError) {
  const std::vector<pipeline::ErrorPoint> pts = {{10, NAN, 5}, {20, 0.01, 1}, {40, 0.02, 8}, {0, 0.01, 8}};
  const pipeline::ErrorFit f = pipeline::fit_error_curve(pts);
  EXPECT_EQ(f.points, 1u);
  EXPECT_NEAR(f.sigma1, 0.02 * std::sqrt(40.0), 1e-12);
  EXPECT_TRUE(std::isnan(f.exponent));
  EXPECT_EQ(pipeline::fit_error_curve({}).points, 0u);
}

// The block length: the first doubling that no longer raises the error beyond twice its noise.
TEST(BlockPlateau, PicksTheFirstLevelThatStopsRising) {
  const std::vector<pipeline::BlockLevel> rising_then_flat = {
      {0.01, 24}, {0.02, 12}, {0.021, 6}, {0.0205, 3}};
  const pipeline::PlateauChoice a = pipeline::block_plateau(rising_then_flat, 4);
  EXPECT_EQ(a.level,
            2);  // 0.02 → 0.021 is within noise; the larger of the two; the 3-block level is not used
  EXPECT_DOUBLE_EQ(a.error, 0.021);
  EXPECT_TRUE(a.plateau);
  const std::vector<pipeline::BlockLevel> rising = {{0.01, 64}, {0.02, 32}, {0.04, 16}};
  const pipeline::PlateauChoice b = pipeline::block_plateau(rising, 4);
  EXPECT_EQ(b.level, 2);
  EXPECT_FALSE(b.plateau);  // a lower bound
  const std::vector<pipeline::BlockLevel> one = {{0.01, 64}};
  EXPECT_FALSE(pipeline::block_plateau(one, 4).plateau);
  EXPECT_EQ(pipeline::block_plateau(one, 4).level, 0);
  const std::vector<pipeline::BlockLevel> none = {{NAN, 64}, {0.01, 32}};
  EXPECT_EQ(pipeline::block_plateau(none, 4).level, -1);
  EXPECT_TRUE(std::isnan(pipeline::block_plateau(none, 4).error));
}

TEST(PlanStatisticsCurve, EstimateFollowsTheDataFile) {
  const auto a = plan_with(kOne, data_file("curve_a.json", 0.2, 0.3));
  EXPECT_NEAR(a.halo_depth_error, 0.2 / std::sqrt(100.0), 1e-12);
  EXPECT_NE(a.error_source.find("measured curve"), std::string::npos) << a.error_source;
  EXPECT_NE(a.error_source.find("curve_a.json"), std::string::npos) << a.error_source;
  EXPECT_TRUE(a.error_notes.empty()) << a.error_notes[0];  // the paper's bed: nothing to warn about
  const auto b = plan_with(kOne, data_file("curve_b.json", 0.1, 0.3), 0.005);
  EXPECT_NEAR(b.halo_depth_error, 0.01, 1e-12);
  ASSERT_TRUE(b.seconds_for_target);
  EXPECT_NEAR(*b.seconds_for_target, std::pow(0.1 / 0.005, 2), 1e-9);
  EXPECT_EQ(b.target_quantity, "halo_depth");
  EXPECT_FALSE(b.force_error);  // one intruder: no force
  const nlohmann::json j = pipeline::plan_json(b);
  EXPECT_NE(j["error_source"].get<std::string>().find("curve_b.json"), std::string::npos);
  EXPECT_NE(pipeline::plan_text(b).find("curve_b.json"), std::string::npos);
}

// The bench's choice for the plan (sigma1_plan: the fit or, above it, the longest run) wins over the fit.
TEST(PlanStatisticsCurve, PlanSigmaWinsOverTheFit) {
  const std::string path = testing::TempDir() + "/curve_plan_sigma.json";
  std::ofstream(path) << R"({"fits": {"halo_depth": {"sigma1": 0.1, "sigma1_plan": 0.2}}})";
  const auto p = plan_with(kOne, path);
  EXPECT_NEAR(p.halo_depth_error, 0.02, 1e-12);
}

TEST(PlanStatisticsCurve, TwoIntrudersUseTheForceCurve) {
  const auto p = plan_with(kTwo, data_file("curve_c.json", 0.2, 0.3), 0.01);
  ASSERT_TRUE(p.force_error);
  EXPECT_NEAR(*p.force_error, 0.03, 1e-12);
  EXPECT_EQ(p.target_quantity, "force_md_3_4D");
  EXPECT_NEAR(*p.seconds_for_target, 900, 1e-9);
  EXPECT_NE(pipeline::plan_text(p).find("force at 3–4 D standard error ~0.0300 W_I"), std::string::npos)
      << pipeline::plan_text(p);
  // The share of time at 3–4 D carries over only as a note.
  bool share = false;
  for (const auto& n : p.error_notes) share |= n.find("0.40 of the time at 3–4 D") != std::string::npos;
  EXPECT_TRUE(share);
}

TEST(PlanStatisticsCurve, FallsBackToThePhysicsConstants) {
  const auto p = plan_with(kOne, std::string(), 0.005);
  // PHYSICS.md §6: 0.05 / 6 at 200 s, 1/√T.
  EXPECT_NEAR(p.halo_depth_error, 0.05 / 6 * std::sqrt(200.0 / 100.0), 1e-12);
  EXPECT_NEAR(*p.seconds_for_target, 200 * std::pow(0.05 / 6 / 0.005, 2), 1e-9);
  EXPECT_NE(p.error_source.find("PHYSICS.md"), std::string::npos) << p.error_source;
  EXPECT_NE(pipeline::plan_text(p).find("PHYSICS.md"), std::string::npos);
  // Two intruders without a force curve: the halo's stands in, as before the curve existed.
  const auto q = plan_with(kTwo, std::string(), 0.005);
  EXPECT_FALSE(q.force_error);
  EXPECT_EQ(q.target_quantity, "halo_depth");
}

TEST(PlanStatisticsCurve, AnotherBedIsNoted) {
  const auto p = plan_with("[bed]\nhosts = 500\n" + kOne, data_file("curve_d.json", 0.2, 0.3));
  ASSERT_FALSE(p.error_notes.empty());
  EXPECT_NE(p.error_notes[0].find("bed.hosts 500 vs 1000"), std::string::npos) << p.error_notes[0];
}

TEST(PlanStatisticsCurve, BadFilesAreRefusedByName) {
  const std::string bad = testing::TempDir() + "/curve_bad.json";
  std::ofstream(bad) << "{\"fits\": {\"halo_depth\": {\"sigma1\": -1}}}";
  try {
    plan_with(kOne, bad);
    FAIL() << "a negative sigma1 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("curve_bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sigma1"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "not json";
  EXPECT_THROW(plan_with(kOne, bad), Error);
  EXPECT_THROW(plan_with(kOne, testing::TempDir() + "/no_such_curve.json"), Error);
  EXPECT_THROW(plan_with(kOne, std::string(), -0.01), Error);
}

// The committed curve, when the tree has one, is what the plan finds by default and it is readable.
TEST(PlanStatisticsCurve, CommittedCurveIsFoundAndValid) {
  const std::string committed = std::string(VB_TEST_DATA) + "/../../assets/accuracy/statistics.json";
  if (!std::filesystem::exists(committed)) GTEST_SKIP() << "no committed curve in this tree";
  const auto found = pipeline::find_statistics_data();
  ASSERT_TRUE(found);
  EXPECT_EQ(std::filesystem::canonical(*found), std::filesystem::canonical(committed));
  const pipeline::StatisticsData d = pipeline::read_statistics_data(*found);
  EXPECT_TRUE(d.halo_sigma1 && d.force_sigma1);
  const auto p = plan_with(kOne, std::nullopt);
  EXPECT_NE(p.error_source.find("measured curve"), std::string::npos) << p.error_source;
}

// The statistics axis of `bench accuracy` on a short real run: a shallow bed (120 hosts, 60 mm: four layers,
// one intruder, its reference beside it), 16 simulated seconds in blocks of 5 cycles, the halo depth analysed
// at 4, 8 and 16 s.
//
// What is asserted and why: the standard error at 4T must be about half that at T. A standard error from B
// blocks is itself uncertain by ~1/√(2(B − 1)) of itself; with 24 blocks at 4 s and 96 at 16 s the ratio
// σ(16 s)/σ(4 s) is 0.5 within ±0.08 (1σ; the nested points are positively correlated, which only narrows
// it). The tolerance 0.5 ± 0.25 is three of those. Seeds 1–5 gave 0.44–0.56. The bed is shallow on purpose:
// in the paper's ten layers (and in a 200-host, 40 mm bed) the intruder's depth wanders over seconds, the
// halo's correlation time is then longer than these runs and σ·√T still grows between 4 and 16 s (measured:
// ratio 0.94 for the 40 mm bed); with four layers the intruder stays at the surface and 1/√T holds from a few
// seconds on. The run is seeded and deterministic, so this cannot flake. About 12 s of CPU.
#include <gtest/gtest.h>

#include <cmath>

#include "bench/bench_accuracy_stats.hpp"
#include "core/error.hpp"

using namespace vb;

TEST(StatisticsCurveRun, HaloErrorHalvesAtFourTimesTheTime) {
  bench::StatsCurveOptions o;
  o.sets = {"bed.hosts=120", "bed.width=0.06"};
  o.seconds = 16;
  o.block_cycles = 5;
  o.min_blocks = 24;  // the shortest point: 120 cycles = 4 s
  o.levels = 1;       // the plain block error at one block length: the ratio below is about that estimator
  o.force = false;
  const bench::StatsCurve c = bench::measure_statistics_curve(o);
  ASSERT_EQ(c.rows.size(), 3u);
  EXPECT_NEAR(c.rows[0].sim_seconds, 4.0, 1e-9);
  EXPECT_NEAR(c.rows[2].sim_seconds, 16.0, 1e-9);
  for (const auto& r : c.rows) {
    SCOPED_TRACE(r.sim_seconds);
    EXPECT_EQ(r.quantity, "halo_depth");
    EXPECT_TRUE(std::isfinite(r.value));
    EXPECT_GT(r.standard_error, 0);
    EXPECT_TRUE(std::isfinite(r.standard_error));
    EXPECT_GT(r.samples, 0);
    EXPECT_NEAR(r.blocks, r.cycles / 5.0, 1e-9);
    EXPECT_EQ(r.block_cycles, 5);
  }
  const double ratio = c.rows[2].standard_error / c.rows[0].standard_error;
  EXPECT_NEAR(ratio, 0.5, 0.25) << "σ(4 s) = " << c.rows[0].standard_error
                                << ", σ(16 s) = " << c.rows[2].standard_error;
  EXPECT_GT(c.halo.sigma1, 0);
  EXPECT_EQ(c.halo.points, 3u);
  EXPECT_EQ(c.force.points, 0u);
  EXPECT_GT(c.halo_cost.cpu_seconds, 0);
  // The JSON rows and fit the bench prints and the plan reads.
  const nlohmann::json j = bench::statistics_json(c);
  EXPECT_EQ(j["rows"].size(), 3u);
  EXPECT_NEAR(j["fits"]["halo_depth"]["sigma1"].get<double>(), c.halo.sigma1, 1e-12);
  EXPECT_FALSE(j["fits"].contains("force_md_3_4D"));
}

TEST(StatisticsCurveRun, TooShortForItsBlocksIsRefused) {
  bench::StatsCurveOptions o;
  o.sets = {"bed.hosts=200", "bed.width=0.04"};
  o.seconds = 0.5;
  o.block_cycles = 5;
  o.min_blocks = 4;
  try {
    bench::measure_statistics_curve(o);
    FAIL() << "0.5 s in blocks of 5 cycles was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fewer than 4 blocks"), std::string::npos) << e.what();
  }
}

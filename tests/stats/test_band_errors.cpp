// Issue 23: the band's and the ring's errors against the reference come from each block's own sums. Where the
// intruder's height changes from block to block, its band and ring cover rows of another density and the
// run's count changes with the reference's expectation over the same rows; a run that holds exactly the
// reference's hosts has Δ = 0 in every block, so its Δ errors are zero, while n̄₁ in the band itself varies.
// The errors propagated from σ(n̄₁) and σ(E) apart (before) were as large as σ(n̄₁) / E.
#include <gtest/gtest.h>

#include "stats/analysis.hpp"
#include "stats/stats_set.hpp"
#include "synthetic.hpp"

using namespace vb;

TEST(BandErrors, TheRowsMovingWithTheIntruderCancelAgainstTheReference) {
  const stats::Config cr = test::small_config({.lab = true}, 0);
  const stats::Config cs = test::small_config({.single = true}, 1);
  stats::StatsSet ref(cr), run(cs);
  // One host in every pixel of rows 0–4 (centres 1 … 9 mm), none above: a density step the band crosses.
  auto layered = [&](test::SyntheticBed& b) {
    for (int r = 0; r <= 4; ++r)
      for (int a = 0; a < cr.nx; ++a) b.host((a + 0.5) * 0.002, (r + 0.5) * 0.002);
  };
  for (int cyc = 0; cyc < 6; ++cyc)  // a block per cycle (block_cycles = 1)
    for (int k = 0; k < 20; ++k) {
      test::SyntheticBed full, one;
      layered(full);
      layered(one);
      // Band rows 1–3 (n̄ = 1) in even blocks, rows 3–5 (n̄ = 2/3) in odd ones.
      one.intruder(0.0105, cyc % 2 ? 0.009 : 0.005);
      ref.observe(full.sample(k), cyc);
      run.observe(one.sample(k), cyc);
    }
  const stats::Analysis a = stats::analyse(run, &ref);
  const Field* band = a.find("band1_mean");
  const Field* d = a.find("dband1_mean");
  const Field* rel = a.find("dband1_rel_mean");
  const Field* rel_k = a.find("dband1_rel");
  const stats::Scalar* halo = a.scalar("halo_depth");
  ASSERT_TRUE(band && d && rel && rel_k && halo);
  for (int i = 0; i < cs.nx; ++i) {
    // The band itself moves between 1 and 2/3 from block to block: σ = (1/6) / √6 · √(6/5) ≈ 0.075.
    EXPECT_NEAR(band->error[i], 1.0 / 6 / std::sqrt(5.0), 1e-9) << i;
    EXPECT_NEAR(d->value[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(d->error[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(rel->value[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(rel->error[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(rel_k->error[rel_k->offset({3, std::size_t(i)})], 0.0, 1e-12) << i;
  }
  EXPECT_NEAR(halo->value, 0.0, 1e-12);
  EXPECT_NEAR(halo->error, 0.0, 1e-12);
}

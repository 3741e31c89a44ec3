// The step's data-parallel kernels: every instruction-set path gives the same bits, and the near lists (which
// only decide which Verlet pairs are tested each step) leave the trajectory bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "dem/kernels.hpp"
#include "helpers.hpp"

using namespace vb;
namespace k = vb::dem::kernels;

namespace {
std::vector<k::Isa> supported_paths() {
  std::vector<k::Isa> out;
  for (k::Isa isa : {k::Isa::Baseline, k::Isa::Avx2, k::Isa::Avx512})
    if (k::isa_supported(isa)) out.push_back(isa);
  return out;
}

// Restores the default path when a test ends.
struct PathGuard {
  ~PathGuard() { k::use_isa(k::best_isa()); }
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A violent bed (Γ = 6: fast particles, the near lists refreshed by the speed check) with both effects on.
struct Trajectory {
  std::uint64_t hash = 0;
  dem::Ledger ledger;
  std::vector<double> impulse;  // the intruder impulse log at every slice
  std::int64_t steps = 0, near_refreshes = 0;
};

// Tiled steps' counters (WorldCounters::tiled_steps, tiled_redone, segment_refreshes, segment_outgrown).
struct TileCounts {
  std::int64_t tiled = 0, redone = 0, segment_refreshes = 0, outgrown = 0;
};

TileCounts tile_counts(const dem::World& w) {
  const dem::WorldCounters& c = w.counters();
  return {c.tiled_steps, c.tiled_redone, c.segment_refreshes, c.segment_outgrown};
}

Trajectory run(bool near_lists, bool tiles = true, int hosts = 300, int steps = 40000,
               TileCounts* counts = nullptr, double near_margin = 0) {
  dem::World w = test::make_world("[bed]\nhosts = " + std::to_string(hosts) +
                                  "\nwidth = " + std::to_string(0.04 * hosts / 300) +
                                  "\n[intruders]\ncount = 2\ndiameter = 0.005\n[drive]\ngamma = 6\n");
  dem::WorldTuning tuning = w.tuning();
  tuning.near_lists = near_lists;
  tuning.tiles = tiles;
  if (near_margin > 0) tuning.near_margin = near_margin;
  w.set_tuning(tuning);
  w.set_effects({.ledger = true, .intruder_impulse = true});
  Trajectory t;
  w.steps(steps / 2);  // fused: the tiles' sweep also does the pending second half kick
  w.start_drive();
  const std::int64_t r0 = w.counters().near_refreshes;
  for (int s = 0; s < steps; ++s) {
    w.step();
    if (w.on_slice()) {
      const dem::Sample smp = w.sample();
      t.impulse.insert(t.impulse.end(), smp.impulse_x.begin(), smp.impulse_x.end());
    }
  }
  t.hash = w.state_hash();
  t.ledger = w.ledger();
  t.steps = steps;
  if (counts) *counts = tile_counts(w);
  t.near_refreshes = w.counters().near_refreshes - r0;
  return t;
}

void expect_same(const Trajectory& a, const Trajectory& b, const std::string& what) {
  EXPECT_EQ(a.hash, b.hash) << what;
  EXPECT_TRUE(same_bits(a.ledger.floor_impulse_z, b.ledger.floor_impulse_z)) << what;
  EXPECT_TRUE(same_bits(a.ledger.floor_work, b.ledger.floor_work)) << what;
  EXPECT_TRUE(same_bits(a.ledger.dissipated, b.ledger.dissipated)) << what;
  ASSERT_EQ(a.impulse.size(), b.impulse.size()) << what;
  for (std::size_t q = 0; q < a.impulse.size(); ++q)
    ASSERT_TRUE(same_bits(a.impulse[q], b.impulse[q])) << what << ", impulse sample " << q;
}
}  // namespace

TEST(Kernels, EveryInstructionSetGivesTheSameTrajectory) {
  PathGuard guard;
  const auto paths = supported_paths();
  // On a CPU with the baseline path only there is nothing to compare: say so rather than pass.
  if (paths.size() < 2) GTEST_SKIP() << "this CPU runs only the baseline path: no second path to compare";
  k::use_isa(k::Isa::Baseline);
  const Trajectory ref = run(true);
  for (k::Isa isa : paths) {
    if (isa == k::Isa::Baseline) continue;
    k::use_isa(isa);
    expect_same(ref, run(true), std::string("path ") + k::isa_name(isa));
  }
  std::printf("compared paths:");
  for (k::Isa isa : paths) std::printf(" %s", k::isa_name(isa));
  std::printf("\n");
}

TEST(Kernels, NearListsLeaveTheTrajectoryBitIdentical) {
  const Trajectory with = run(true), without = run(false);
  expect_same(with, without, "near lists on vs off");
  EXPECT_EQ(without.near_refreshes, without.steps) << "off: the whole Verlet list every step";
  EXPECT_LT(with.near_refreshes, with.steps / 2) << "the near lists must have been used";
  EXPECT_GT(with.near_refreshes, 100) << "the speed bound must have been exercised";
}

// The near margin is skin/8, at most d/80 (dem::default_near_fraction): the paper's skin of 0.1 d gets
// skin/8, a skin of 0.2 d skin/16. It decides only which pairs are tested: a bed stepped with a margin four
// times narrower or wider, staged and tiled, follows the same trajectory, with the near lists remade more or
// less often.
TEST(Kernels, NearMarginLeavesTheTrajectoryBitIdentical) {
  const auto fraction = [](const std::string& skin) {
    return test::make_world("[run]\nskin = " + skin + "\n").tuning().near_margin;
  };
  EXPECT_EQ(fraction("0.1"), 1.0 / 8);
  EXPECT_EQ(fraction("0.05"), 1.0 / 8);
  EXPECT_DOUBLE_EQ(fraction("0.2"), 1.0 / 16);
  EXPECT_DOUBLE_EQ(fraction("0.5"), 1.0 / 40);
  {
    dem::World w = test::make_world("");
    dem::WorldTuning none = w.tuning();
    none.near_margin = 0;
    EXPECT_THROW(w.set_tuning(none), Error);
  }
  for (const bool tiles : {false, true}) {
    TileCounts c, c_narrow, c_wide;
    const Trajectory ref = run(true, tiles, 9000, 3000, &c);
    const Trajectory narrow = run(true, tiles, 9000, 3000, &c_narrow, 1.0 / 64);
    const Trajectory wide = run(true, tiles, 9000, 3000, &c_wide, 1.0 / 4);
    expect_same(ref, narrow, tiles ? "tiled, margin skin/64" : "staged, margin skin/64");
    expect_same(ref, wide, tiles ? "tiled, margin skin/4" : "staged, margin skin/4");
    if (tiles) {
      EXPECT_GT(c_narrow.segment_refreshes, c.segment_refreshes);
      EXPECT_LT(c_wide.segment_refreshes, c.segment_refreshes);
    } else {
      EXPECT_GT(narrow.near_refreshes, ref.near_refreshes);
      EXPECT_LT(wide.near_refreshes, ref.near_refreshes);
    }
  }
}

// A bed of 9000 disks is stepped a tile at a time (dem/tiles.cpp); the trajectory, ledger and impulse log are
// those of the staged step, including the steps whose sweep finds a rebuild due and the segments of the near
// list remade because a particle outgrew their bound.
TEST(Kernels, TilesLeaveTheTrajectoryBitIdentical) {
  TileCounts c, c_off;
  const Trajectory on = run(true, true, 9000, 4000, &c);
  const Trajectory off = run(true, false, 9000, 4000, &c_off);
  expect_same(on, off, "tiles on vs off");
  EXPECT_EQ(c_off.tiled, 0);
  EXPECT_GT(c.tiled, on.steps) << "most steps of settling and drive must have been tiled";
  EXPECT_GT(c.redone, 10) << "the sweep's checks must have sent steps back to the staged stages";
  EXPECT_GT(c.outgrown, 0) << "particles must have outgrown segments' speed bounds";
  std::printf("tiled %lld of %lld steps, %lld redone staged; %lld segment refreshes, %lld of them outgrown\n",
              static_cast<long long>(c.tiled), static_cast<long long>(on.steps * 3 / 2),
              static_cast<long long>(c.redone), static_cast<long long>(c.segment_refreshes),
              static_cast<long long>(c.outgrown));
}

// The touching test at the seam and exactly at half the width agrees with the force loop's minimum image on
// every path.
TEST(Kernels, TouchingPassAgreesWithTheMinimumImage) {
  PathGuard guard;
  const double w = 0.02, rs = 0.002;
  Rng rng(9);
  std::vector<double> x, z;
  std::vector<Index> pi, pj;
  for (int q = 0; q < 4000; ++q) {
    const double a = rng.uniform(0, w), gap = rng.uniform(-0.0025, 0.0025);
    x.push_back(a);
    x.push_back(std::fmod(a + gap + w, w));
    z.push_back(0.01);
    z.push_back(0.01 + rng.uniform(-0.0005, 0.0005) * (q % 3));
    pi.push_back(2 * q);
    pj.push_back(2 * q + 1);
  }
  x.push_back(0.0);
  x.push_back(0.5 * w);  // |dx| = W/2 exactly: no wrap either way
  z.push_back(0.0);
  z.push_back(0.0);
  pi.push_back(static_cast<Index>(x.size()) - 2);
  pj.push_back(static_cast<Index>(x.size()) - 1);
  std::vector<std::uint32_t> expected;
  for (std::size_t q = 0; q < pi.size(); ++q) {
    double dx = x[pi[q]] - x[pj[q]];
    dx = dx > 0.5 * w ? dx - w : dx;
    dx = dx < -0.5 * w ? dx + w : dx;
    const double dz = z[pi[q]] - z[pj[q]];
    if (dx * dx + dz * dz < rs * rs) expected.push_back(static_cast<std::uint32_t>(q));
  }
  ASSERT_GT(expected.size(), 500u);
  for (k::Isa isa : supported_paths()) {
    k::use_isa(isa);
    std::vector<std::uint32_t> touch(pi.size());
    const std::size_t n = k::find_touching({.i = pi.data(),
                                            .j = pj.data(),
                                            .n = pi.size(),
                                            .x = x.data(),
                                            .z = z.data(),
                                            .radius = nullptr,
                                            .rs = rs,
                                            .width = w},
                                           touch.data());
    touch.resize(n);
    EXPECT_EQ(touch, expected) << k::isa_name(isa);
  }
}

// World::steps(n) fuses the second half kick into the next sweep: the state after it is that of n step()
// calls, bit for bit, and also when a guard stops the run in the middle of a batch.
TEST(Kernels, BatchedStepsEqualSingleSteps) {
  const char* bed = "[bed]\nhosts = 200\nwidth = 0.03\n[intruders]\ncount = 1\n[drive]\ngamma = 4\n";
  dem::World a = test::make_world(bed), b = test::make_world(bed);
  a.start_drive();
  b.start_drive();
  for (int s = 0; s < 7919; ++s) a.step();
  for (const int k : {1, 2, 255, 256, 1000, 6405}) b.steps(k);
  ASSERT_EQ(b.step_count(), 7919);
  EXPECT_EQ(a.state_hash(), b.state_hash());
  // A guard that trips while bodies are in contact (the overlap bound set below the bed's own overlaps).
  const std::vector<std::string> tight = {"run.max_overlap=0.002"};
  dem::World c = test::make_world(bed, tight), d = test::make_world(bed, tight);
  std::int64_t at_c = -1, at_d = -1;
  try {
    for (int s = 0; s < 200000; ++s) c.step();
  } catch (const dem::GuardError&) {
    at_c = c.step_count();
  }
  try {
    d.steps(200000);
  } catch (const dem::GuardError&) {
    at_d = d.step_count();
  }
  ASSERT_GT(at_c, 0) << "the guard must trip";
  EXPECT_EQ(at_c, at_d);
  EXPECT_EQ(c.state_hash(), d.state_hash()) << "the batch must leave a complete state when a guard stops it";
}

// Rows of disks at rest, a little apart, fall onto the floor. Their speeds grow from nothing, so a segment's
// bound (made at rest it would last 2^20 steps) is outgrown again and again before it runs out, and the
// second row closes a gap wider than the near margin before any particle has moved the half skin that forces
// a rebuild: a segment kept past its bound would miss those contacts. Tiled and staged give the same bits.
TEST(Kernels, TiledNearSegmentsFollowParticlesThatSpeedUp) {
  dem::WorldParams p = test::make_params("[bed]\nhosts = 8400\n[intruders]\ncount = 0\n");
  const double r = p.species[0].radius, d = 2 * r, floor = -p.amplitude;
  const int per_row = 2100, rows = 4;
  p.width = per_row * 1.5 * d;
  std::vector<dem::ParticleInit> init;
  for (int row = 0; row < rows; ++row)
    for (int k = 0; k < per_row; ++k)
      init.push_back({.x = (k + 0.5) * 1.5 * d, .z = floor + r + p.skin / 4 + row * (d + 3 * p.skin / 16)});
  auto fall = [&](bool tiles, TileCounts& c) {
    dem::World w(p, init);
    w.set_tuning({.near_lists = true, .tiles = tiles, .near_margin = w.tuning().near_margin});
    double closest = INFINITY;  // m, of the first two rows' disks one above the other, the least distance
    for (int chunk = 0; chunk < 80; ++chunk) {
      w.steps(50);
      const dem::Sample s = w.sample();
      for (int k = 0; k < per_row; ++k) closest = std::min(closest, s.z[per_row + k] - s.z[k]);
    }
    EXPECT_LT(closest, d) << "the second row must have come down onto the first";
    EXPECT_GT(closest, 0.9 * d) << "and not through it";
    c = tile_counts(w);
    std::printf("closest %.4g d\n", closest / d);
    return w.state_hash();
  };
  TileCounts on, off;
  EXPECT_EQ(fall(true, on), fall(false, off));
  EXPECT_EQ(off.tiled, 0);
  EXPECT_GT(on.tiled, 3900);
  EXPECT_GT(on.outgrown, 20) << "the falling rows must outgrow their segments' bounds";
  std::printf("%lld segment refreshes, %lld of them outgrown, %lld steps redone staged\n",
              static_cast<long long>(on.segment_refreshes), static_cast<long long>(on.outgrown),
              static_cast<long long>(on.redone));
}

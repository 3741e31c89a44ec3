// PHYSICS.md §5.4: a static bed's overlaps match m g × (particles above) / k.
#include <gtest/gtest.h>

#include <sstream>

#include "helpers.hpp"

using namespace vb;

// A column of N frictionless disks at one x under gravity: contact i (between disk i and i+1, counting from
// the floor as contact −1) carries the weight of the N − 1 − i disks above it, so δ_i = m g (N − 1 − i) / k
// and the floor overlap is m g N / k. The disks start touching; the dashpots bring the column to rest.
TEST(StaticBed, ColumnOverlapsMatchWeightAbove) {
  const int n = 12;
  std::ostringstream t;
  t.precision(17);
  t << "[drive]\nenabled = false\n[bed]\nwidth = 0.02\n";
  for (int i = 0; i < n; ++i) t << "[[particle]]\nx = 0.01\nz = " << 0.001 + 0.002 * i << "\n";
  dem::World w = test::make_world(t.str());
  // The slowest mode of the chain decays at ≈ (γ/2m)(π/(2N+1))² ≈ 7 /s: 2.5 s leaves ~1e-8 of the start.
  for (int s = 0; s < 1000000; ++s) w.step();
  const auto& p = w.particles();
  const double mg_k = 0.003 * 9.81 / 1e6;
  EXPECT_NEAR(p.radius[0] - (p.z[0] - w.floor_z()), mg_k * n, 1e-6 * mg_k * n);
  for (int i = 0; i + 1 < n; ++i) {
    const double ov = p.radius[i] + p.radius[i + 1] - (p.z[i + 1] - p.z[i]);
    EXPECT_NEAR(ov, mg_k * (n - 1 - i), 1e-6 * mg_k * n) << "contact above disk " << i;
  }
}

// A settled generated bed: the largest floor overlap is within a factor of the column estimate for its depth.
TEST(StaticBed, SettledBedBottomOverlap) {
  dem::World w =
      test::make_world("[bed]\nhosts = 200\nwidth = 0.04\n[intruders]\ncount = 0\n[run]\nseed = 3\n");
  for (int s = 0; s < 600000; ++s) w.step();  // 1.5 s of settling
  const auto& p = w.particles();
  double worst_floor = 0, ke = 0;
  for (int i = 0; i < p.size(); ++i) {
    worst_floor = std::max(worst_floor, p.radius[i] - (p.z[i] - w.floor_z()));
    ke += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vz[i] * p.vz[i]);
  }
  // 10 layers; a hexagonal column loads each bottom disk with ≈ its column's weight.
  const double column = 0.003 * 9.81 * 10 / 1e6;
  EXPECT_GT(worst_floor, 0.5 * column);
  EXPECT_LT(worst_floor, 2.5 * column);
  // At rest: kinetic energy a tiny fraction of the energy m g d that moving one disk by one layer costs.
  EXPECT_LT(ke, 1e-3 * p.size() * 0.003 * 9.81 * 0.002) << "the bed must be at rest";
}

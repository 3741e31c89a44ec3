// PHYSICS.md §5.2 and §5.3: momentum and energy balance in the vibrated steady state.
#include <gtest/gtest.h>

#include <cmath>

#include "core/block_error.hpp"
#include "helpers.hpp"

using namespace vb;

namespace {
// A 10-layer bed 40 mm wide (200 hosts, one intruder), settled and driven into its steady state.
struct DrivenBed {
  dem::World w =
      test::make_world("[bed]\nhosts = 200\nwidth = 0.04\n[intruders]\ncount = 1\n[run]\nseed = 5\n");
  DrivenBed() {
    for (int s = 0; s < 100000; ++s) w.step();
    w.start_drive();
    for (std::int64_t s = 0; s < 20 * w.params().steps_per_cycle(); ++s) w.step();
    w.set_effects({.ledger = true, .intruder_impulse = false});
    w.reset_ledger();
  }
};
}  // namespace

TEST(Balance, CycleAveragedFloorForceEqualsWeight) {
  DrivenBed bed;
  dem::World& w = bed.w;
  const double weight = w.total_mass() * 9.81;
  const vb::Vec2 p0 = w.momentum();
  const double e0 = w.energy();
  std::vector<double> per_cycle;
  double last = 0;
  const int cycles = 80;
  for (int c = 0; c < cycles; ++c) {
    for (std::int64_t s = 0; s < w.params().steps_per_cycle(); ++s) w.step();
    per_cycle.push_back((w.ledger().floor_impulse_z - last) / w.params().period());
    last = w.ledger().floor_impulse_z;
  }
  const MeanError f = block_mean_error(per_cycle);
  // The statistical check: within 4 standard errors, and the error itself small enough that it could fail.
  EXPECT_LT(f.error, 0.03 * weight);
  EXPECT_NEAR(f.mean, weight, 4 * f.error + 1e-3 * weight) << "floor force " << f.mean << " ± " << f.error;
  // The exact identity: floor impulse − weight × time = change of vertical momentum, up to the O(dt F) end
  // terms of the trapezoidal impulse sum.
  const double t = w.ledger().time;
  const double dp = w.momentum().y() - p0.y();
  EXPECT_NEAR(w.ledger().floor_impulse_z - weight * t, dp, 1e-5 * weight * t);
  // Energy: injected = dissipated + change of mechanical energy, within the integrator's O(dt²) error.
  const auto& l = w.ledger();
  const double de = w.energy() - e0;
  EXPECT_GT(l.floor_work, 0);
  EXPECT_NEAR(l.floor_work - l.dissipated, de, 0.01 * l.floor_work)
      << "injected " << l.floor_work << " dissipated " << l.dissipated << " change " << de;
}

// PHYSICS.md §5.6: a single ball on the vibrating floor follows free flight between impacts.
TEST(Balance, BouncingBallFollowsFreeFlight) {
  dem::World w = test::make_world("[drive]\ngamma = 2\n[[particle]]\nx = 0.1\nz = 0.002\n");
  w.start_drive();
  const auto& p = w.particles();
  const double dt = w.params().dt;
  int checked = 0;
  bool flying = false;
  double z0 = 0, v0 = 0;
  int steps = 0;
  for (int s = 0; s < 200000; ++s) {
    w.step();
    const bool touching = p.z[0] - p.radius[0] < w.floor_z();
    if (!touching && !flying) {
      flying = true;
      z0 = p.z[0];
      v0 = p.vz[0];
      steps = 0;
    } else if (!touching && flying) {
      ++steps;
      const double t = steps * dt;
      ASSERT_NEAR(p.z[0], z0 + v0 * t - 0.5 * 9.81 * t * t, 1e-9 + 1e-9 * t);
      ASSERT_NEAR(p.vz[0], v0 - 9.81 * t, 1e-9);
      ++checked;
    } else {
      flying = false;
    }
  }
  EXPECT_GT(checked, 10000);
}

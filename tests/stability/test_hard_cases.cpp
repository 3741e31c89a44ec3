// Hard cases (CTest label `stability`): each asserts outcomes — no non-finite value, no particle lost or
// below the floor, overlap below its stated bound, momentum and energy balance within stated tolerances — or
// a refusal with a clear message before the first step.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/block_error.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"

using namespace vb;

namespace {

struct Outcome {
  double max_overlap = 0;  // of the smaller diameter
  double force_ratio = 0;  // cycle-averaged floor force / weight
  double force_ratio_error = 0;
  double energy_residual = 0;  // (injected − dissipated − ΔE) / injected
  double lowest_gap = 1e9;     // m, min over samples of (z − r − floor)
  double highest = 0;          // m
};

void check_state(const dem::World& w, Outcome& o) {
  const auto& p = w.particles();
  for (int i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(std::isfinite(p.x[i]) && std::isfinite(p.z[i]) && std::isfinite(p.vx[i]) &&
                std::isfinite(p.vz[i]))
        << "particle " << i;
    ASSERT_GE(p.x[i], 0.0);
    ASSERT_LT(p.x[i], w.params().width);
    o.lowest_gap = std::min(o.lowest_gap, p.z[i] - p.radius[i] - w.floor_z());
    o.highest = std::max(o.highest, p.z[i]);
  }
}

// Settle, drive `warm` cycles, then measure `cycles` cycles with the ledger on.
Outcome drive(const std::string& scene, int warm, int cycles, double settle_seconds = 0.2) {
  dem::World w = test::make_world(scene);
  Outcome o;
  const auto settle = static_cast<std::int64_t>(settle_seconds / w.params().dt);
  for (std::int64_t s = 0; s < settle; ++s) w.step();
  w.start_drive();
  const std::int64_t spc = w.params().steps_per_cycle();
  for (std::int64_t s = 0; s < warm * spc; ++s) w.step();
  w.set_effects({.ledger = true, .intruder_impulse = true});
  w.reset_ledger();
  const double e0 = w.energy();
  std::vector<double> force;
  double last = 0;
  for (int c = 0; c < cycles; ++c) {
    for (std::int64_t s = 0; s < spc; ++s) {
      w.step();
      if (s % 137 == 0) check_state(w, o);
    }
    force.push_back((w.ledger().floor_impulse_z - last) / w.params().period());
    last = w.ledger().floor_impulse_z;
  }
  const double weight = w.total_mass() * w.params().gravity;
  const MeanError f = block_mean_error(force, 4);
  o.force_ratio = f.mean / weight;
  o.force_ratio_error = f.error / weight;
  const auto& l = w.ledger();
  o.energy_residual = (l.floor_work - l.dissipated - (w.energy() - e0)) / l.floor_work;
  o.max_overlap = w.counters().worst_overlap.ratio;
  return o;
}

// Stated tolerances per case: the largest overlap (of the smaller diameter), the standard error the
// floor-force ratio must reach over the measured cycles (so that its 4σ check can fail), and the
// energy-balance residual.
struct Bounds {
  double overlap = 0.05;
  double force_error = 0.1;
  double energy = 0.02;
};

void expect_balanced(const Outcome& o, const Bounds& b) {
  EXPECT_LT(o.max_overlap, b.overlap);
  EXPECT_GT(o.lowest_gap, -0.001) << "a particle's centre went below the floor";
  EXPECT_NEAR(o.force_ratio, 1.0, 4 * o.force_ratio_error + 0.01) << "± " << o.force_ratio_error;
  EXPECT_LT(o.force_ratio_error, b.force_error);
  EXPECT_LT(std::fabs(o.energy_residual), b.energy);
}

std::string err_of(const std::string& scene) {
  try {
    test::make_world(scene);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The paper's bed (1000 hosts) at strong driving. The landing of the whole bed compresses the bottom layer
// about twice as much as a binary impact at 2Aω (what `vibrobed check` estimates): bounds 5 % (Γ = 6), 8 % (Γ
// = 10).
TEST(HardCases, Gamma6PaperBed) {
  expect_balanced(drive("[drive]\ngamma = 6\n[intruders]\ncount = 2\n", 5, 10), {});
}

TEST(HardCases, Gamma10PaperBed) {
  const Outcome o = drive("[drive]\ngamma = 10\n[intruders]\ncount = 2\n", 5, 10);
  expect_balanced(o, {.overlap = 0.08});
  EXPECT_GT(o.highest, 0.03) << "at Γ = 10 the bed is thrown well above its rest height";
}

// 30 layers (a Leidenfrost state), 60 mm wide to stay cheap. Cycle-to-cycle floor forces vary strongly in the
// deep bed (period doubling at Γ = 6), so 30 measured cycles reach only a ~15 % error.
TEST(HardCases, DeepBed30Layers) {
  expect_balanced(
      drive("[bed]\nhosts = 900\nwidth = 0.06\n[intruders]\ncount = 1\n[drive]\ngamma = 6\n", 5, 30, 0.3),
      {.force_error = 0.3});
}

// 90 disks on a 200 mm floor: few, independent bounces, so the per-cycle floor force is very noisy.
TEST(HardCases, SingleLayer) {
  expect_balanced(drive("[bed]\nhosts = 90\n[intruders]\ncount = 0\n", 5, 100), {.force_error = 0.3});
}

// e = 0.3: the half-step damping of velocity Verlet leaves a larger energy-balance residual (stated: 3 %).
TEST(HardCases, LowRestitution) {
  expect_balanced(drive("[bed]\nhosts = 200\nwidth = 0.04\n[contact]\nrestitution = 0.3\n", 5, 20),
                  {.energy = 0.03});
}

// A 20 mm intruder (mass ratio 100) resting on the floor across the periodic seam.
TEST(HardCases, MassRatio100AtSeamAndFloor) {
  std::ostringstream t;
  t << "[bed]\nhosts = 300\nwidth = 0.06\n[intruders]\ncount = 1\ndiameter = 0.02\npositions = [[0.0, "
       "0.0092]]\n";
  expect_balanced(drive(t.str(), 5, 20), {});
}

// e = 1, no drive, no gravity: a dense gas of 60 disks conserves energy over 10⁶ steps. Stated drift: below
// 2e-4 of the energy (velocity Verlet conserves a shadow energy; what is left are O((ω dt)²) terms of open
// contacts).
TEST(HardCases, ElasticGasConservesEnergy) {
  std::ostringstream t;
  t.precision(17);
  t << "[drive]\nenabled = false\ngravity = 0\n[contact]\nrestitution = 1\n[bed]\nwidth = 0.03\n";
  Rng rng(17);
  for (int k = 0; k < 60; ++k) {
    const double x = 0.0025 * (k % 12) + 0.001, z = 0.003 + 0.0025 * (k / 12);
    t << "[[particle]]\nx = " << x << "\nz = " << z << "\nvx = " << rng.uniform(-0.5, 0.5)
      << "\nvz = " << rng.uniform(-0.1, 0.1) << "\n";
  }
  dem::World w = test::make_world(t.str());
  const double e0 = w.energy();
  double worst = 0;
  for (int s = 0; s < 1000000; ++s) {
    w.step();
    if (s % 10000 == 0) worst = std::max(worst, std::fabs(w.energy() / e0 - 1));
  }
  EXPECT_LT(worst, 2e-4);
  EXPECT_LT(std::fabs(w.energy() / e0 - 1), 2e-4);
  EXPECT_GT(w.counters().worst_overlap.ratio, 1e-3) << "the gas must have collided";
}

TEST(HardCases, OverdampedPairRefused) {
  const std::string e = err_of("[contact]\ndamping_host_floor = 500\n");
  EXPECT_NE(e.find("overdamped"), std::string::npos) << e;
  EXPECT_NE(e.find("contact.damping_host_floor"), std::string::npos) << e;
}

// A particle launched upward at 5 m/s rises v²/2g ≈ 1.27 m above the bed and comes back: never lost or
// wrapped.
TEST(HardCases, LaunchedParticleReturns) {
  dem::World w = test::make_world("[drive]\nenabled = false\n[[particle]]\nx = 0.1\nz = 0.0011\nvz = 5\n");
  double top = 0;
  bool back = false;
  for (int s = 0; s < 600000 && !back; ++s) {
    w.step();
    top = std::max(top, w.particles().z[0]);
    back = top > 1.0 && w.particles().z[0] < 0.002;
  }
  EXPECT_NEAR(top, 0.0011 + 25.0 / (2 * 9.81), 1e-4);
  EXPECT_TRUE(back);
}

// A row of disks at 9–10 m/s (4 % of a diameter per step) crossing the seam hundreds of times and colliding
// at 1 m/s relative speed: momentum kept to rounding, nothing escapes [0, W).
TEST(HardCases, FastSeamCrossings) {
  std::ostringstream t;
  t.precision(17);
  t << "[drive]\nenabled = false\ngravity = 0\n[bed]\nwidth = 0.02\n";
  for (int k = 0; k < 6; ++k)
    t << "[[particle]]\nx = " << 0.0033 * k + 0.001 << "\nz = 0.01\nvx = " << (k % 2 ? 9.0 : 10.0) << "\n";
  dem::World w = test::make_world(t.str());
  const double p0 = w.momentum().x();
  Outcome o;
  for (int s = 0; s < 50000; ++s) {
    w.step();
    if (s % 50 == 0) check_state(w, o);
  }
  EXPECT_NEAR(w.momentum().x(), p0, 1e-12);
  EXPECT_LT(w.counters().worst_overlap.ratio, 0.05);
  EXPECT_GT(w.counters().worst_overlap.ratio, 0.005) << "they must have collided";
}

TEST(HardCases, OverlappingInitialParticlesRefused) {
  const std::string e = err_of("[[particle]]\nx = 0.05\nz = 0.01\n[[particle]]\nx = 0.051\nz = 0.01\n");
  EXPECT_NE(e.find("[[particle]] 0 and [[particle]] 1"), std::string::npos) << e;
}

TEST(HardCases, TimeStepWarnedAndRefused) {
  auto r = scene::check_scene(scene::load_scene_text("[run]\ntc_over_dt = 5\n", "s"));
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_NE(err_of("[run]\ntc_over_dt = 1.2\n").find("not stable"), std::string::npos);
  // k raised tenfold with dt fixed: warned, and the run itself stays within its guards.
  r = scene::check_scene(scene::load_scene_text("[contact]\nstiffness = 1e7\n[run]\ndt = 2.43e-6\n", "s"));
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_NE(err_of("[contact]\nstiffness = 1e9\n[run]\ndt = 2.43e-6\n").find("not stable"),
            std::string::npos);
}

// A long vibrated run in a shortened form (a 40-disk bed, 600 cycles, 8e6 steps; scripts/long-run does 1e5
// cycles of the paper's bed): the momentum balance does not drift between the first and the second half.
TEST(HardCases, LongRunMomentumBalanceDoesNotDrift) {
  const std::string bed = "[bed]\nhosts = 40\nwidth = 0.008\n[intruders]\ncount = 0\n";
  dem::World w = test::make_world(bed);
  for (int s = 0; s < 40000; ++s) w.step();
  w.start_drive();
  w.set_effects({.ledger = true, .intruder_impulse = false});
  const std::int64_t spc = w.params().steps_per_cycle();
  for (std::int64_t s = 0; s < 10 * spc; ++s) w.step();
  const double weight = w.total_mass() * 9.81;
  std::vector<double> half[2];
  double last = w.ledger().floor_impulse_z;
  for (int c = 0; c < 600; ++c) {
    for (std::int64_t s = 0; s < spc; ++s) w.step();
    half[c / 300].push_back((w.ledger().floor_impulse_z - last) / w.params().period() / weight);
    last = w.ledger().floor_impulse_z;
  }
  const MeanError a = block_mean_error(half[0]), b = block_mean_error(half[1]);
  EXPECT_NEAR(a.mean, 1.0, 4 * a.error + 1e-3);
  EXPECT_NEAR(b.mean, 1.0, 4 * b.error + 1e-3);
  EXPECT_NEAR(a.mean, b.mean, 4 * std::hypot(a.error, b.error) + 1e-3);
  EXPECT_LT(w.counters().worst_overlap.ratio, 0.05);
}

// Friction (issue 25): the paper's bed at Γ = 6 with μ = 0.5 everywhere, the disks spinning: balanced as the
// frictionless bed, the ledger now including the tangential dissipation and rotation.
TEST(HardCases, FrictionalPaperBedGamma6) {
  expect_balanced(drive("[contact]\nfriction = 0.5\n[drive]\ngamma = 6\n[intruders]\ncount = 2\n", 5, 10),
                  {});
}

// A dense frictional pile (10 layers, μ = 0.5) comes to rest under gravity: the springs hold it still (no
// creep, no jitter), every disk within a µm/s of rest and the bottom contacts at their static overlap.
TEST(HardCases, FrictionalPileComesToRest) {
  dem::World w = test::make_world(
      "[bed]\nhosts = 300\nwidth = 0.03\n[intruders]\ncount = 0\n[contact]\nfriction = 0.5\n[drive]\n"
      "enabled = false\n[run]\nseed = 3\n");
  for (std::int64_t s = 0; s < static_cast<std::int64_t>(1.5 / w.params().dt); ++s) w.step();
  Outcome o;
  check_state(w, o);
  double vmax = 0, wmax = 0;
  const auto& p = w.particles();
  for (int i = 0; i < p.size(); ++i) {
    vmax = std::max(vmax, std::hypot(p.vx[i], p.vz[i]));
    wmax = std::max(wmax, std::fabs(p.omega[i] * p.radius[i]));
  }
  EXPECT_LT(vmax, 1e-3) << "m/s";
  EXPECT_LT(wmax, 1e-3) << "m/s at the rim";
  EXPECT_GT(o.lowest_gap, -2e-6);  // m: the bottom layer's overlap with the floor stays static-sized
  EXPECT_LT(w.counters().worst_overlap.ratio, 0.02);
}

// Extremes of the Coulomb limit against the floor: a disk spinning at 10 m/s rim speed, with μ = 10 (it
// sticks at once) and μ = 0.01 (it slides for 34 s): finite throughout, and it ends rolling at a third of the
// rim speed either way.
TEST(HardCases, FastSpinAgainstTheFloorAtTheCoulombExtremes) {
  for (double mu : {10.0, 0.01}) {
    std::ostringstream t;
    t.precision(17);
    t << "[drive]\nenabled = false\n[contact]\nfriction = " << mu
      << "\n[[particle]]\nx = 0.1\nz = 0.00099997\nomega = 10000\n";
    dem::World w = test::make_world(t.str());
    const double seconds = mu > 1 ? 0.05 : 0.1;
    for (std::int64_t s = 0; s < static_cast<std::int64_t>(seconds / w.params().dt); ++s) w.step();
    Outcome o;
    check_state(w, o);
    const auto& p = w.particles();
    if (mu > 1) {
      EXPECT_NEAR(p.vx[0], -10.0 / 3, 0.01) << "μ = " << mu;
      EXPECT_NEAR(p.vx[0] + p.omega[0] * p.radius[0], 0.0, 1e-4) << "μ = " << mu;
    } else {
      // Still sliding: v = −μ g t, ω r = 10 − 2 μ g t.
      EXPECT_NEAR(p.vx[0], -mu * 9.81 * 0.1, 1e-4) << "μ = " << mu;
      EXPECT_NEAR(p.omega[0] * p.radius[0], 10.0 - 2 * mu * 9.81 * 0.1, 1e-4) << "μ = " << mu;
    }
    EXPECT_GT(o.lowest_gap, -1e-6);
  }
}

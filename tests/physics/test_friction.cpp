// Issue 25 §1–§2: friction and rotation against the closed forms of the linear tangential law
// (docs/PHYSICS.md §2b, dem/contact.hpp), and what must hold exactly: angular momentum, the energy ledger,
// resume bit for bit, and nothing of it in a frictionless scene.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/bytes.hpp"
#include "core/rng.hpp"
#include "dem/contact.hpp"
#include "dem/sizes.hpp"
#include "helpers.hpp"
#include "scene/load.hpp"

using namespace vb;

namespace {

constexpr double kG = 9.81;

// One disk resting on the floor (overlap m g / k, no drive) with velocity vx and spin omega.
dem::World disk_on_floor(double mu, double vx, double omega) {
  const double r = 0.001, m = 0.003, k = 1e6;
  std::ostringstream t;
  t.precision(17);
  t << "[drive]\nenabled = false\n[contact]\nfriction = " << mu
    << "\n[[particle]]\nx = 0.1\nz = " << r - m * kG / k << "\nvx = " << vx << "\nomega = " << omega << "\n";
  return test::make_world(t.str());
}

// The slip speed of a disk on the floor: its contact point's velocity along x, v_x + ω r (0 when it rolls).
double slip(const dem::World& w) {
  const auto& p = w.particles();
  return p.vx[0] + p.omega[0] * p.radius[0];
}

// Steps for `seconds` of simulated time.
void run_for(dem::World& w, double seconds) {
  const auto n = static_cast<std::int64_t>(std::llround(seconds / w.params().dt));
  for (std::int64_t s = 0; s < n; ++s) w.step();
}

// Steps until the disk rolls (|slip| below 1e-4 of `scale`); returns the time taken (s).
double roll(dem::World& w, double scale) {
  for (int s = 0; s < 2000000; ++s) {
    w.step();
    if (std::fabs(slip(w)) < 1e-4 * scale) return static_cast<double>(s + 1) * w.params().dt;
  }
  return INFINITY;
}

// How long the linear law takes after the Coulomb phase: once the dashpot's γ_t |slip| drops below μ m g the
// contact sticks and the last of the slip decays through the tangential spring and dashpot, over a few
// m/γ_t (0.8 ms for the paper's host against the floor).
constexpr double kSettleSlip = 2e-3;  // s

}  // namespace

// A disk sliding without spin rolls at v = 2/3 v0 after t = v0 / (3 μ g) (I = ½ m r²): the friction μ m g
// slows it at μ g and spins it up at 2 μ g / r, so its slip v + ω r falls at 3 μ g.
TEST(Friction, ASlidingDiskRollsAtTwoThirdsOfItsSpeed) {
  for (double mu : {0.1, 0.3, 0.5}) {
    const double v0 = 0.1, t_exact = v0 / (3 * mu * kG);
    dem::World w = disk_on_floor(mu, v0, 0);
    run_for(w, 0.5 * t_exact);
    EXPECT_NEAR(w.particles().vx[0], v0 - mu * kG * 0.5 * t_exact, 1e-3 * v0) << "μ = " << mu;
    EXPECT_NEAR(slip(w), 0.5 * v0, 1e-3 * v0) << "μ = " << mu;
    const double t = 0.5 * t_exact + roll(w, v0);
    EXPECT_GT(t, 0.99 * t_exact) << "μ = " << mu;
    EXPECT_LT(t, t_exact + kSettleSlip) << "μ = " << mu;
    run_for(w, 0.01);
    EXPECT_NEAR(w.particles().vx[0], 2.0 / 3.0 * v0, 1e-3 * v0) << "μ = " << mu;
    EXPECT_NEAR(slip(w), 0.0, 1e-4 * v0);
  }
}

// A disk spinning at ω0 without moving rolls off at v = −ω0 r / 3 (counter-clockwise spin drives it to −x).
TEST(Friction, ASpinningDiskRollsOffAtAThirdOfItsRimSpeed) {
  const double w0 = 300, r = 0.001, mu = 0.3, t_exact = w0 * r / (3 * mu * kG);
  dem::World w = disk_on_floor(mu, 0, w0);
  const double t = roll(w, w0 * r);
  EXPECT_GT(t, 0.99 * t_exact);
  EXPECT_LT(t, t_exact + kSettleSlip);
  run_for(w, 0.01);
  EXPECT_NEAR(w.particles().vx[0], -w0 * r / 3, 1e-3 * w0 * r);
  EXPECT_NEAR(w.particles().omega[0], w0 / 3, 1e-3 * w0);
}

namespace {

struct Oblique {
  double vn_in, vt_in, vn_out, vt_out;  // m/s: relative normal and contact-point tangential velocities
  double l_in, l_out, l_scale;          // kg m²/s: angular momentum before and after, and its scale
  double e;                             // the pair type's normal restitution
};

// Two disks of species a and b meet without gravity at relative normal speed vn and relative tangential
// speed vt (no spin), along a random normal.
Oblique oblique(const char* a, const char* b, double mu, double vn, double vt, Rng& rng,
                double tc_over_dt = 50) {
  const double ra = std::string(a) == "host" ? 0.001 : 0.003, rb = std::string(b) == "host" ? 0.001 : 0.003;
  const double th = rng.uniform(0, 2 * std::numbers::pi), nx = std::cos(th), nz = std::sin(th);
  const double tx = -nz, tz = nx, d = ra + rb + 1e-7;
  std::ostringstream t;
  t.precision(17);
  t << "[drive]\nenabled = false\ngravity = 0\n[contact]\nrestitution = 0.8\nfriction = " << mu
    << "\n[run]\ntc_over_dt = " << tc_over_dt << "\n";
  auto particle = [&](const char* sp, double side) {
    t << "[[particle]]\nspecies = \"" << sp << "\"\nx = " << 0.1 + side * 0.5 * d * nx
      << "\nz = " << 0.05 + side * 0.5 * d * nz << "\nvx = " << side * 0.5 * (-vn * nx + vt * tx)
      << "\nvz = " << side * 0.5 * (-vn * nz + vt * tz) << "\n";
  };
  particle(a, 1);
  particle(b, -1);
  dem::World w = test::make_world(t.str());
  const auto& p = w.particles();
  // Relative normal velocity along n (j to i) and tangential velocity of the contact points along t.
  auto rel = [&](double& g, double& un, double& ut) {
    const double dx = p.x[0] - p.x[1], dz = p.z[0] - p.z[1], r = std::sqrt(dx * dx + dz * dz);
    const double ex = dx / r, ez = dz / r, dvx = p.vx[0] - p.vx[1], dvz = p.vz[0] - p.vz[1];
    g = r - p.radius[0] - p.radius[1];
    un = dvx * ex + dvz * ez;
    ut = -dvx * ez + dvz * ex - (p.omega[0] * p.radius[0] + p.omega[1] * p.radius[1]);
  };
  Oblique o{};
  double g;
  rel(g, o.vn_in, o.vt_in);
  o.l_in = w.angular_momentum();
  o.l_scale = p.mass[0] * 0.1 * vn + p.mass[1] * 0.1 * vn;
  // The impact is what the velocities are along the centre line when the disks meet (in free flight the
  // tangential motion turns that line a little).
  bool touched = false;
  for (int s = 0; s < 2000000; ++s) {
    double un, ut;
    rel(g, un, ut);
    if (!touched) o.vn_in = un, o.vt_in = ut;
    w.step();
    rel(g, o.vn_out, o.vt_out);
    if (g < 0) touched = true;
    if (touched && g > 0) break;
  }
  o.l_out = w.angular_momentum();
  o.e = w.params().pair_of(p.species[0], p.species[1]).restitution;
  return o;
}

// ∫|F_n| dt / m_eff over a linear spring-dashpot impact at approach speed v (the normal force is tensile
// after F_n = kδ + γδ' crosses zero at ω_d t* = π − atan(γ ω_d / (k − γβ))): v (1 − e) − 2 δ'(t*).
double normal_impulse_magnitude(const dem::PairCoeffs& c, double v) {
  const double beta = c.damping / (2 * c.m_eff), wd = std::sqrt(c.stiffness / c.m_eff - beta * beta);
  const double ts = (std::numbers::pi - std::atan(c.damping * wd / (c.stiffness - c.damping * beta))) / wd;
  const double ddelta = v * std::exp(-beta * ts) * (std::cos(wd * ts) - beta / wd * std::sin(wd * ts));
  return v * (1 - c.restitution) - 2 * ddelta;
}

}  // namespace

// Sticking (|v_t/v_n| ≤ 3μ with the default k_t = k/3, γ_t = γ/3): F_t/F_n stays −(v_t/v_n)/3, the contact
// never slides, and the tangential restitution is the normal one, v_t' = −e v_t, for every pair type.
TEST(Friction, AnImpactThatSticksReversesItsTangentialVelocityByE) {
  Rng rng(7);
  const char* pairs[3][2] = {{"host", "host"}, {"host", "intruder"}, {"intruder", "intruder"}};
  for (const auto& pr : pairs)
    for (double ratio : {0.2, 0.5, 0.85}) {  // of 3μ = 0.9
      const Oblique o = oblique(pr[0], pr[1], 0.3, 1e-3, ratio * 0.9 * 1e-3, rng, 200);
      EXPECT_NEAR(-o.vn_out / o.vn_in, o.e, 0.002) << pr[0] << "–" << pr[1];
      EXPECT_NEAR(-o.vt_out / o.vt_in, o.e, 0.003) << pr[0] << "–" << pr[1] << " v_t/v_n = " << ratio * 0.9;
    }
}

// Sliding (|v_t/v_n| well above 3μ): F_t = ∓μ|F_n| throughout, so the contact points' tangential velocity
// drops by 3 μ ∫|F_n| dt / m_eff (1/m_t = 3/m_eff for disks), across impact angles.
TEST(Friction, AnImpactThatSlidesLosesThreeMuTimesTheNormalImpulse) {
  Rng rng(8);
  const char* pairs[3][2] = {{"host", "host"}, {"host", "intruder"}, {"intruder", "intruder"}};
  for (const auto& pr : pairs)
    for (double ratio : {2.0, 4.0, 8.0}) {
      const double mu = 0.1, vn = 2e-4;
      const Oblique o = oblique(pr[0], pr[1], mu, vn, ratio * vn, rng, 200);
      const dem::WorldParams p = test::make_params(
          "[drive]\nenabled = false\ngravity = 0\n[contact]\nrestitution = 0.8\nfriction = 0.1\n");
      const int sa = std::string(pr[0]) == "host" ? 0 : 1, sb = std::string(pr[1]) == "host" ? 0 : 1;
      const double expect = o.vt_in - 3 * mu * normal_impulse_magnitude(p.pair_of(sa, sb), -o.vn_in);
      EXPECT_NEAR(o.vt_out, expect, 0.003 * (o.vt_in - expect))
          << pr[0] << "–" << pr[1] << " ratio " << ratio;
    }
}

// The contact's torques cancel the orbital torque of its tangential force (lever arms summing to the
// centre distance): without gravity and floor the total angular momentum is conserved to round-off.
TEST(Friction, AngularMomentumIsConservedInACollision) {
  Rng rng(9);
  for (double ratio : {0.5, 4.0}) {
    const Oblique o = oblique("host", "intruder", 0.3, 0.05, ratio * 0.05, rng);
    EXPECT_NEAR(o.l_out, o.l_in, 1e-12 * o.l_scale) << "ratio " << ratio;
    EXPECT_GT(std::fabs(o.vt_out - o.vt_in), 0.1 * std::fabs(o.vt_in));  // friction did act
  }
}

namespace {
const char* kFrictionalBed =
    "[bed]\nhosts = 200\nwidth = 0.04\n[intruders]\ncount = 1\n[contact]\nfriction = 0.3\n"
    "[run]\nseed = 5\n";
}

// The ledger with friction: floor work = dissipation (normal and tangential) + the change of mechanical
// energy (with rotation and the tangential springs), within the integrator's O(dt²) error, in the driven bed.
TEST(Friction, TheEnergyLedgerClosesWithRotationAndFriction) {
  dem::World w = test::make_world(kFrictionalBed);
  for (int s = 0; s < 60000; ++s) w.step();
  w.start_drive();
  for (std::int64_t s = 0; s < 10 * w.params().steps_per_cycle(); ++s) w.step();
  w.set_effects({.ledger = true, .intruder_impulse = false});
  w.reset_ledger();
  const double e0 = w.energy();
  double spin = 0;
  for (std::int64_t s = 0; s < 20 * w.params().steps_per_cycle(); ++s) {
    w.step();
    if (s % 100 == 0)
      for (double om : w.particles().omega) spin += om * om;
  }
  const auto& l = w.ledger();
  const double de = w.energy() - e0;
  EXPECT_GT(spin, 0);  // the disks turn
  EXPECT_GT(l.floor_work, 0);
  EXPECT_NEAR(l.floor_work - l.dissipated, de, 0.01 * l.floor_work)
      << "injected " << l.floor_work << " dissipated " << l.dissipated << " change " << de;
}

// A checkpoint in the middle (springs alive, lists rebuilt on both sides) continues bit for bit.
TEST(Friction, AResumedFrictionalBedIsTheUninterruptedOne) {
  dem::World a = test::make_world(kFrictionalBed);
  for (int s = 0; s < 30000; ++s) a.step();
  a.start_drive();
  for (int s = 0; s < 3000; ++s) a.step();
  ByteWriter wr;
  a.save_state(wr);
  for (int s = 0; s < 6000; ++s) a.step();
  dem::World b = test::make_world(kFrictionalBed);
  ByteReader rd(wr.data().data(), wr.data().size(), "state");
  b.load_state(rd);
  for (int s = 0; s < 6000; ++s) b.step();
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_GT(a.neighbors().builds(), 3);
  double spin = 0;
  for (double om : a.particles().omega) spin = std::max(spin, std::fabs(om));
  EXPECT_GT(spin, 1.0);  // rad/s: the disks turn
}

// A bed wide enough to be kept sorted by cell (dem::kSortedFrom): the springs follow the particles through
// the re-sorts (keyed by their given indices) and a resumed run is still the uninterrupted one.
TEST(Friction, AResumedWideFrictionalBedIsTheUninterruptedOne) {
  const char* scene = "[bed]\nhosts = 9000\nwidth = 1.8\n[intruders]\ncount = 2\n[contact]\nfriction = 0.3\n";
  dem::World a = test::make_world(scene);
  for (int s = 0; s < 4000; ++s) a.step();
  ByteWriter wr;
  a.save_state(wr);
  const std::int64_t builds = a.neighbors().builds();
  for (int s = 0; s < 8000; ++s) a.step();
  dem::World b = test::make_world(scene);
  ByteReader rd(wr.data().data(), wr.data().size(), "state");
  b.load_state(rd);
  for (int s = 0; s < 8000; ++s) b.step();
  EXPECT_EQ(a.state_hash(), b.state_hash());
  // A re-sort at every dem::kSortEvery-th build: the second stretch passes at least one.
  EXPECT_GT(a.neighbors().builds() / dem::kSortEvery, builds / dem::kSortEvery)
      << "builds " << builds << " → " << a.neighbors().builds();
  int moved = 0;
  for (Index k = 0; k < a.particles().size(); ++k) moved += a.id(k) != k;
  EXPECT_GT(moved, 1000) << "the bed is stored sorted";
}

// μ = 0 is the frictionless model: nothing of it stored, the resolved scene and the physics hash as before.
TEST(Friction, AFrictionlessSceneStoresAndWritesNothingOfIt) {
  const scene::SceneDef s = scene::load_scene_text("[bed]\nhosts = 50\nwidth = 0.02\n", "<test>", {});
  EXPECT_EQ(scene::physics_toml(s).find("friction"), std::string::npos);
  EXPECT_EQ(scene::physics_toml(s).find("tangential"), std::string::npos);
  const scene::SceneDef z =
      scene::load_scene_text("[contact]\nfriction = 0\n[bed]\nhosts = 50\nwidth = 0.02\n", "<test>", {});
  EXPECT_EQ(scene::physics_hash(z), scene::physics_hash(s));
  dem::World w = test::make_world("[bed]\nhosts = 50\nwidth = 0.02\n");
  EXPECT_FALSE(w.particles().rotates());
  EXPECT_TRUE(w.sample().omega.empty());
  const scene::SceneDef f = scene::load_scene_text("[contact]\nfriction = 0.2\n", "<test>", {});
  EXPECT_NE(scene::physics_toml(f).find("friction_host_floor = 0.2"), std::string::npos);
  EXPECT_NE(scene::physics_hash(f), scene::physics_hash(scene::load_scene_text("", "<test>", {})));
}

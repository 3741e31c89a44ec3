// PHYSICS.md §5.5: a contact across the periodic seam equals the same contact away from it.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "helpers.hpp"

using namespace vb;

namespace {
std::string pair_scene(double xa, double xb, double vx) {
  std::ostringstream t;
  t.precision(17);
  t << "[drive]\nenabled = false\ngravity = 0\n[bed]\nwidth = 0.02\n";
  t << "[[particle]]\nx = " << xa << "\nz = 0.01\nvx = " << vx << "\nvz = 0.01\n";
  t << "[[particle]]\nspecies = \"intruder\"\nx = " << xb << "\nz = 0.0105\nvx = " << -vx << "\n";
  return t.str();
}
}  // namespace

TEST(Seam, ContactAcrossTheSeamEqualsContactAwayFromIt) {
  // Host left of the intruder by 4.3 mm centre to centre; first pair straddles x = 0, second sits mid-box.
  dem::World across = test::make_world(pair_scene(0.0195, 0.0195 + 0.0043 - 0.02, 0.2));
  dem::World inside = test::make_world(pair_scene(0.0075, 0.0075 + 0.0043, 0.2));
  for (int s = 0; s < 1500; ++s) {
    across.step();
    inside.step();
  }
  const auto& a = across.particles();
  const auto& b = inside.particles();
  EXPECT_GT(across.counters().worst_overlap.ratio, 1e-3) << "the particles must have collided";
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(a.vx[i], b.vx[i], 1e-9);
    EXPECT_NEAR(a.vz[i], b.vz[i], 1e-9);
    double dx = std::fmod(a.x[i] - b.x[i] - 0.012 + 0.04, 0.02);  // the set-ups differ by a shift of 0.012 m
    EXPECT_NEAR(std::min(dx, 0.02 - dx), 0.0, 1e-9);
    EXPECT_NEAR(a.z[i], b.z[i], 1e-9);
  }
}

TEST(Seam, CrossingKeepsMomentumAndWraps) {
  std::ostringstream t;
  t << "[drive]\nenabled = false\ngravity = 0\n[bed]\nwidth = 0.02\n[[particle]]\nx = 0.0199\nz = 0.01\nvx = "
       "3.0\n"
       "[[particle]]\nx = 0.0001\nz = 0.005\nvx = -4.0\n";
  dem::World w = test::make_world(t.str());
  const vb::Vec2 p0 = w.momentum();
  for (int s = 0; s < 20000; ++s) {
    w.step();
    for (int i = 0; i < 2; ++i) {
      ASSERT_GE(w.particles().x[i], 0.0);
      ASSERT_LT(w.particles().x[i], 0.02);
    }
  }
  EXPECT_EQ(w.momentum().x(), p0.x());
  EXPECT_EQ(w.particles().vx[0], 3.0);
}

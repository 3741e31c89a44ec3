#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace vb;

namespace {
std::uint64_t run_hash(const std::string& scene, int settle, int driven) {
  dem::World w = test::make_world(scene);
  for (int s = 0; s < settle; ++s) w.step();
  w.start_drive();
  for (int s = 0; s < driven; ++s) w.step();
  return w.state_hash();
}
const char* kBed = "[bed]\nhosts = 150\nwidth = 0.03\n[intruders]\ncount = 2\ndiameter = 0.004\n";
}  // namespace

TEST(Determinism, SameSeedSameStateHash) {
  const std::string a = std::string(kBed) + "[run]\nseed = 42\n";
  const std::string b = std::string(kBed) + "[run]\nseed = 43\n";
  const auto h1 = run_hash(a, 20000, 20000);
  EXPECT_EQ(h1, run_hash(a, 20000, 20000));
  EXPECT_NE(h1, run_hash(b, 20000, 20000));
}

TEST(Determinism, EffectsDoNotChangeTheTrajectory) {
  dem::World a = test::make_world(kBed), b = test::make_world(kBed);
  b.set_effects({.ledger = true, .intruder_impulse = true});
  a.start_drive();
  b.start_drive();
  for (int s = 0; s < 30000; ++s) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.state_hash(), b.state_hash());
}

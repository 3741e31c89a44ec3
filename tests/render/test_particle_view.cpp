// pipeline::to_particle_view: a dem::Sample seen by the renderer.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "pipeline/particle_view.hpp"

TEST(ParticleView, AdaptsASampleOfADrivenBed) {
  const char* toml = "[bed]\nhosts = 40\nwidth = 0.02\n[intruders]\ncount = 1\ndiameter = 0.004\n";
  vb::dem::World w = vb::test::make_world(toml);
  for (int i = 0; i < 2000; ++i) w.step();
  w.start_drive();
  const std::int64_t spc = w.params().steps_per_cycle();
  for (std::int64_t i = 0; i < spc + spc / 4; ++i) w.step();  // 1¼ cycles
  const vb::dem::Sample s = w.sample();
  std::vector<double> speed;
  const vb::render::ParticleView v = vb::pipeline::to_particle_view(s, 30, &speed);
  EXPECT_EQ(v.x.size(), 41u);
  EXPECT_EQ(v.x.data(), s.x.data());  // a view, not a copy
  EXPECT_EQ(v.species.size(), 41u);
  EXPECT_NEAR(v.width, 0.02, 1e-15);
  EXPECT_EQ(v.cycle, 1);
  EXPECT_EQ(v.slice, 5);
  EXPECT_NEAR(v.phase, 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(v.floor_z, s.floor_z);
  ASSERT_EQ(v.scalar.size(), 41u);
  EXPECT_DOUBLE_EQ(v.scalar[3], std::hypot(s.vx[3], s.vz[3]));
  EXPECT_TRUE(vb::pipeline::to_particle_view(s, 30).scalar.empty());
}

// Issue 25 §3: a rotating bed's angles reach the renderer (the marks), a frictionless bed's do not.
TEST(ParticleView, CarriesTheAnglesOfARotatingBedOnly) {
  const char* toml = "[bed]\nhosts = 40\nwidth = 0.02\n";
  vb::dem::World plain = vb::test::make_world(toml);
  vb::dem::World rotating = vb::test::make_world(std::string(toml) + "[contact]\nfriction = 0.3\n");
  for (int i = 0; i < 2000; ++i) rotating.step();
  EXPECT_TRUE(vb::pipeline::to_particle_view(plain.sample(), 30).theta.empty());
  const vb::dem::Sample s = rotating.sample();
  const vb::render::ParticleView v = vb::pipeline::to_particle_view(s, 30);
  ASSERT_EQ(v.theta.size(), s.x.size());      // 40 hosts and the default intruders
  EXPECT_EQ(v.theta.data(), s.theta.data());  // a view, not a copy
}

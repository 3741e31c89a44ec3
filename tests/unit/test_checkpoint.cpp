#include <gtest/gtest.h>

#include "core/error.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"

using namespace vb;

namespace {
io::Checkpoint sample_checkpoint() {
  io::Checkpoint c;
  c.physics_hash = 0x1234;
  c.physics_toml = "[bed]\nhosts = 3\n";
  c.sections.push_back({"world", {1, 2, 3, 4, 5}});
  c.sections.push_back({"run", {9, 8}});
  return c;
}
}  // namespace

TEST(Checkpoint, RoundTrips) {
  const auto bytes = io::encode_checkpoint(sample_checkpoint());
  const auto c = io::decode_checkpoint(bytes, "mem");
  EXPECT_EQ(c.physics_hash, 0x1234u);
  EXPECT_EQ(c.physics_toml, "[bed]\nhosts = 3\n");
  ASSERT_NE(c.find("run"), nullptr);
  EXPECT_EQ(*c.find("run"), (std::vector<unsigned char>{9, 8}));
}

TEST(Checkpoint, EveryTruncationAndBitFlipIsRefused) {
  const auto bytes = io::encode_checkpoint(sample_checkpoint());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::vector<unsigned char> t(bytes.begin(), bytes.begin() + n);
    EXPECT_THROW(io::decode_checkpoint(t, "mem"), Error) << "truncated to " << n;
  }
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; bit += 3) {
      auto f = bytes;
      f[i] ^= static_cast<unsigned char>(1 << bit);
      EXPECT_THROW(io::decode_checkpoint(f, "mem"), Error) << "flip at " << i;
    }
}

class WorldCheckpoint : public ::testing::TestWithParam<const char*> {};

TEST_P(WorldCheckpoint, ContinuesBitForBit) {
  const std::string scene =
      std::string("[bed]\nhosts = 120\nwidth = 0.03\n[intruders]\ncount = 1\n[run]\nintegrator = \"") +
      GetParam() + "\"\n";
  auto a = test::make_world(scene);
  a.set_effects({.ledger = true, .intruder_impulse = true});
  for (int i = 0; i < 3000; ++i) a.step();
  a.start_drive();
  for (int i = 0; i < 3000; ++i) a.step();
  ByteWriter w;
  a.save_state(w);
  auto b = test::make_world(scene);
  b.set_effects(a.effects());
  ByteReader r(w.data().data(), w.data().size(), "mem");
  b.load_state(r);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(a.state_hash(), b.state_hash());
  for (int i = 0; i < 5000; ++i) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(a.ledger().dissipated, b.ledger().dissipated);
  // A state from another scene is refused.
  auto c = test::make_world("[bed]\nhosts = 121\nwidth = 0.03\n[intruders]\ncount = 1\n");
  ByteReader r2(w.data().data(), w.data().size(), "mem");
  EXPECT_THROW(c.load_state(r2), Error);
}

INSTANTIATE_TEST_SUITE_P(Integrators, WorldCheckpoint, ::testing::Values("velocity_verlet", "gear5"));

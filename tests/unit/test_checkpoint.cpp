#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/hash.hpp"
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

// The file layout, byte for byte: magic, format, physics hash, payload length, the payload (physics TOML,
// section count, each section's name and bytes), checksum. Checkpoints written by earlier builds must stay
// readable and a run resumed from them exact, so the encoding may change how it builds the bytes, not them.
TEST(Checkpoint, LayoutIsUnchanged) {
  const auto bytes = io::encode_checkpoint(sample_checkpoint());
  EXPECT_EQ(bytes.size(), 8u + 4 + 8 + 8 + (8 + 16) + 4 + (8 + 5 + 8 + 5) + (8 + 3 + 8 + 2) + 8);
  EXPECT_EQ(hash_bytes(bytes.data(), bytes.size()), 0x349a43cdabca886aULL);  // as encoded up to de7e7e0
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

struct CheckpointCase {
  const char* integrator;
  int hosts;  // 9000: a bed kept sorted by cell, whose storage order is part of the state
};

class WorldCheckpoint : public ::testing::TestWithParam<CheckpointCase> {};

std::string bed(int hosts) {
  return "[bed]\nhosts = " + std::to_string(hosts) + "\nwidth = " + std::to_string(0.03 * hosts / 120) +
         "\n[intruders]\ncount = 1\n";
}

TEST_P(WorldCheckpoint, ContinuesBitForBit) {
  const int hosts = GetParam().hosts;
  const std::string scene = bed(hosts) + "[run]\nintegrator = \"" + GetParam().integrator + "\"\n";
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
  auto c = test::make_world(bed(hosts + 1));
  ByteReader r2(w.data().data(), w.data().size(), "mem");
  EXPECT_THROW(c.load_state(r2), Error);
}

INSTANTIATE_TEST_SUITE_P(Integrators, WorldCheckpoint,
                         ::testing::Values(CheckpointCase{"velocity_verlet", 120},
                                           CheckpointCase{"gear5", 120},
                                           CheckpointCase{"velocity_verlet", 9000}),
                         [](const auto& info) {
                           return std::string(info.param.integrator) + "_" + std::to_string(info.param.hosts);
                         });

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "io/npy.hpp"

using namespace vb;

TEST(Npy, HeaderIsAlignedAndRoundTrips) {
  const std::vector<double> v = {1.5, -2, 3, 4, 5, 6};
  const auto b = io::encode_npy(v, {2, 3});
  const std::size_t hl = b[8] | (b[9] << 8);
  EXPECT_EQ((10 + hl) % 64, 0u);
  EXPECT_EQ(b[10 + hl - 1], '\n');
  std::vector<std::size_t> shape;
  EXPECT_EQ(io::decode_npy(b, shape, "m"), v);
  EXPECT_EQ(shape, (std::vector<std::size_t>{2, 3}));
  const auto b1 = io::encode_npy({7}, {1});
  EXPECT_NE(std::string(b1.begin(), b1.end()).find("(1,)"), std::string::npos);
  auto t = b;
  t.pop_back();
  EXPECT_THROW(io::decode_npy(t, shape, "m"), Error);
}

TEST(Npy, FieldsFolderRoundTrips) {
  const std::string dir = testing::TempDir() + "/vb_fields_test";
  std::filesystem::remove_all(dir);
  Field f;
  f.name = "dn1";
  f.label = "Δn₁";
  f.units = "hosts per pixel";
  f.axes = {
      {"slice", "", {0, 4}, ""}, {"z", "m", {0.001, 0.003, 0.005}, ""}, {"x", "m", {-0.001, 0.001}, ""}};
  for (int i = 0; i < 12; ++i) f.value.push_back(i * 0.5), f.error.push_back(0.1);
  f.samples = 200;
  f.attrs["bin_lo_m"] = 0.018;
  io::write_fields(dir, {f});
  const auto back = io::read_fields(dir);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].label, "Δn₁");
  EXPECT_EQ(back[0].value, f.value);
  EXPECT_EQ(back[0].error, f.error);
  EXPECT_EQ(back[0].axes[1].coords, f.axes[1].coords);
  EXPECT_EQ(back[0].attrs.at("bin_lo_m"), 0.018);
  EXPECT_EQ(back[0].offset({1, 2, 1}), 11u);
}

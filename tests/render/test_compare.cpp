// Image comparison: RMS, largest channel difference, differing pixels, tolerance and the diff image.
#include <gtest/gtest.h>

#include <cmath>

#include "render/compare.hpp"

using vb::io::Image;
using vb::render::compare_images;

namespace {
Image flat(int w, int h, int channels, std::uint8_t v) {
  Image img(w, h, channels);
  std::fill(img.pixels.begin(), img.pixels.end(), v);
  if (channels == 4)
    for (int i = 3; i < static_cast<int>(img.pixels.size()); i += 4) img.pixels[i] = 255;
  return img;
}
}  // namespace

TEST(Compare, IdenticalImagesAreEqualAcrossChannelCounts) {
  const auto r = compare_images(flat(10, 6, 3, 90), flat(10, 6, 4, 90));
  EXPECT_TRUE(r.same_size);
  EXPECT_EQ(r.rms, 0);
  EXPECT_EQ(r.max_diff, 0);
  EXPECT_EQ(r.differing, 0);
  EXPECT_EQ(r.pixels, 60);
  EXPECT_TRUE(vb::render::within(r, {}));
}

TEST(Compare, OneChangedPixelIsCountedAndMeasured) {
  Image a = flat(10, 10, 3, 100), b = a;
  b.at(3, 7)[1] = 110;
  Image diff;
  const auto r = compare_images(a, b, &diff);
  EXPECT_EQ(r.differing, 1);
  EXPECT_EQ(r.max_diff, 10);
  EXPECT_NEAR(r.rms, std::sqrt(100.0 / (4 * 100)), 1e-12);
  EXPECT_FALSE(vb::render::within(r, {0.4, 9}));
  EXPECT_FALSE(vb::render::within(r, {0.6, 9}));
  EXPECT_FALSE(vb::render::within(r, {0.4, 10}));
  EXPECT_TRUE(vb::render::within(r, {0.6, 10}));
  // The diff image marks the pixel in red and leaves the rest grey.
  ASSERT_EQ(diff.width, 10);
  EXPECT_GT(diff.at(3, 7)[0], diff.at(3, 7)[1] + 50);
  EXPECT_EQ(diff.at(0, 0)[0], diff.at(0, 0)[1]);
}

TEST(Compare, AlphaCounts) {
  Image a = flat(4, 4, 4, 50), b = a;
  b.at(0, 0)[3] = 0;
  EXPECT_EQ(compare_images(a, b).max_diff, 255);
}

TEST(Compare, DifferentSizesNeverPass) {
  const auto r = compare_images(flat(10, 6, 3, 0), flat(6, 10, 3, 0));
  EXPECT_FALSE(r.same_size);
  EXPECT_FALSE(vb::render::within(r, {1e9, 255}));
  EXPECT_EQ(r.width_b, 6);
}

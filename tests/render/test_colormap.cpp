// Colormap tables, limits, tick and number formatting.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "render/colormap.hpp"
#include "render/overlay.hpp"

using namespace vb::render;

namespace {
// CIE L* of an sRGB colour, to check the maps' lightness.
double lightness(const Rgba& c) {
  auto lin = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  const double y = 0.2126729 * lin(c.r) + 0.7151522 * lin(c.g) + 0.0721750 * lin(c.b);
  return y > 216.0 / 24389 ? 116 * std::cbrt(y) - 16 : 24389.0 / 27 * y;
}
}  // namespace

TEST(Colormap, ViridisMatchesThePublishedTable) {
  const Colormap& v = colormap(ColormapId::viridis);
  const Rgba lo = v.at(0), hi = v.at(1), mid = v.at(128 / 255.0);
  EXPECT_NEAR(lo.r, 0.267004, 1e-6);
  EXPECT_NEAR(lo.g, 0.004874, 1e-6);
  EXPECT_NEAR(lo.b, 0.329415, 1e-6);
  EXPECT_NEAR(hi.r, 0.993248, 1e-6);
  EXPECT_NEAR(hi.g, 0.906157, 1e-6);
  EXPECT_NEAR(hi.b, 0.143936, 1e-6);
  EXPECT_NEAR(mid.r, 0.127568, 1e-5);  // entry 128
  EXPECT_NEAR(mid.g, 0.566949, 1e-5);
  // Halfway between two entries is their mean.
  const Rgba half = v.at(0.5 / 255);
  EXPECT_NEAR(half.g, 0.5 * (0.004874 + 0.009605), 1e-6);
  EXPECT_EQ(v.at(-3).r, lo.r);
  EXPECT_EQ(v.at(NAN).r, lo.r);
  EXPECT_EQ(v.at(7).b, hi.b);
}

TEST(Colormap, CoolwarmIsMorelandsDivergingMapCentredOnGrey) {
  const Colormap& c = colormap(ColormapId::coolwarm);
  EXPECT_TRUE(c.diverging);
  EXPECT_NEAR(c.at(0).r, 0.230, 2e-3);
  EXPECT_NEAR(c.at(0).g, 0.299, 2e-3);
  EXPECT_NEAR(c.at(0).b, 0.754, 2e-3);
  EXPECT_NEAR(c.at(1).r, 0.706, 2e-3);
  EXPECT_NEAR(c.at(1).g, 0.016, 2e-3);
  EXPECT_NEAR(c.at(1).b, 0.150, 2e-3);
  // The centre is an unsaturated light grey (L* 88 in Moreland's construction: sRGB ≈ 0.865).
  const Rgba m = c.at(127.5 / 255);
  EXPECT_NEAR(m.r, m.g, 0.02);
  EXPECT_NEAR(m.g, m.b, 0.03);
  EXPECT_NEAR(lightness(m), 88, 1.5);
  // Equal distances from the centre have equal lightness, so ±Δ read the same.
  for (double t : {0.0, 0.1, 0.25, 0.4}) EXPECT_NEAR(lightness(c.at(t)), lightness(c.at(1 - t)), 2.0) << t;
}

TEST(Colormap, GreyscaleSafeMapsHaveMonotonicLightness) {
  for (ColormapId id : {ColormapId::gray, ColormapId::viridis}) {
    const Colormap& c = colormap(id);
    double prev = -1;
    for (int i = 0; i < 256; ++i) {
      const double l = lightness(c.at(i / 255.0));
      EXPECT_GT(l, prev) << c.name << " entry " << i;
      prev = l;
    }
  }
  EXPECT_NEAR(lightness(colormap(ColormapId::gray).at(0.5)), 50, 0.5);  // linear in L*
}

TEST(Colormap, NamesAndTextureBytes) {
  EXPECT_EQ(colormap_by_name("viridis"), ColormapId::viridis);
  EXPECT_EQ(colormap_by_name("diverging"), ColormapId::coolwarm);
  EXPECT_EQ(colormap_by_name("grey"), ColormapId::gray);
  EXPECT_THROW(colormap_by_name("jet"), vb::Error);
  const auto bytes = colormap(ColormapId::viridis).rgba8();
  ASSERT_EQ(bytes.size(), 1024u);
  EXPECT_EQ(bytes[0], 68);  // 0.267004 × 255 = 68.09
  EXPECT_EQ(bytes[3], 255);
}

TEST(Limits, SymmetricRoundedAndRobustToOutliers) {
  EXPECT_DOUBLE_EQ(symmetric_limits({-0.03, 0.047, NAN}).hi, 0.05);
  EXPECT_DOUBLE_EQ(symmetric_limits({-0.03, 0.047}).lo, -0.05);
  std::vector<double> v(1000, 0.01);
  v[17] = -4.0;  // one noisy pixel must not set the scale
  EXPECT_DOUBLE_EQ(symmetric_limits(v).hi, 0.01);
  EXPECT_DOUBLE_EQ(sequential_limits({0.1, 0.93, 0.4}).lo, 0);
  EXPECT_DOUBLE_EQ(sequential_limits({0.1, 0.93, 0.4}).hi, 1.0);
  EXPECT_DOUBLE_EQ(nice_ceil(0.0231), 0.025);
  EXPECT_DOUBLE_EQ(nice_ceil(7), 8);
  EXPECT_DOUBLE_EQ(nice_ceil(8.5), 10);
}

TEST(Ticks, NiceSteps) {
  int d = -1;
  auto t = nice_ticks(-0.05, 0.05, 5, &d);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t[0], -0.04);
  EXPECT_EQ(t[2], 0.0);
  EXPECT_EQ(d, 2);
  t = nice_ticks(0, 20, 5, &d);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[1], 5);
  EXPECT_EQ(d, 0);
  nice_ticks(0, 1, 4, &d);
  EXPECT_EQ(d, 2);  // step 0.25
}

TEST(Ticks, NumbersUseATrueMinusAndNoNegativeZero) {
  EXPECT_EQ(vb::format_decimals(-1.5, 1), "\u22121.5");
  EXPECT_EQ(vb::format_decimals(-0.0001, 2), "0.00");
  EXPECT_EQ(vb::format_decimals(2, 0), "2");
}

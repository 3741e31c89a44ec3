// The movie underlay's presentation policy (render/underlay.hpp), pure functions of the style and the
// fields: the scale bar's length, the colour map and fade by quantity, saturation of a slice.
#include <gtest/gtest.h>

#include "core/field_names.hpp"
#include "render/colormap.hpp"
#include "render/underlay.hpp"

using namespace vb::render;

TEST(Underlay, ScaleBarIsTheLongestOneTwoFiveNoLongerThanAnEighthOfTheFrame) {
  // 1280 px wide: an eighth is 160 px. At 20 000 px/m, 5 mm is 100 px and 1 cm 200 px.
  EXPECT_DOUBLE_EQ(scale_bar_length(20000, 1280), 5e-3);
  // At 8000 px/m: 2 cm is 160 px exactly (allowed), 5 cm 400 px.
  EXPECT_DOUBLE_EQ(scale_bar_length(8000, 1280), 2e-2);
  // Even a tiny frame keeps the shortest bar, 1 mm; a huge view caps at 10 cm.
  EXPECT_DOUBLE_EQ(scale_bar_length(1e6, 64), 1e-3);
  EXPECT_DOUBLE_EQ(scale_bar_length(10, 1280), 1e-1);
}

TEST(Underlay, StyleFollowsTheQuantityTableAndTheMapKind) {
  Underlay d;
  style_underlay(d, vb::fields::parse_map("dk2"));
  EXPECT_EQ(d.style.colormap, ColormapId::coolwarm);  // a Δ map: diverging, no fade
  EXPECT_FLOAT_EQ(d.style.fade_below, Underlay{}.style.fade_below);
  EXPECT_TRUE(d.follow_intruder);
  Underlay n;
  style_underlay(n, vb::fields::parse_map("n0"));
  EXPECT_EQ(n.style.colormap, default_colormap(vb::fields::colour(vb::fields::parse_map("n0"))));
  EXPECT_FLOAT_EQ(n.style.fade_below, 0.05f);  // the empty air above the bed fades out
  EXPECT_FALSE(n.follow_intruder);             // a lab-frame map stays put
}

TEST(Underlay, SaturationLooksAtTheShownSliceOnly) {
  vb::Field f;
  f.name = "dn1";
  f.axes = {{"slice", "", {0, 1}, ""}, {"z", "m", {0, 1}, ""}, {"x", "m", {0, 1}, ""}};
  f.value = {0.0, 0.1, -0.1, 0.2,   // slice 0: inside ±0.5
             0.0, 0.9, -0.7, 0.0};  // slice 1: both ends beyond
  Underlay u;
  u.field = &f;
  u.style.limits = {-0.5, 0.5};
  mark_saturation(u, 0);
  EXPECT_FALSE(u.saturated_lo);
  EXPECT_FALSE(u.saturated_hi);
  mark_saturation(u, 1);
  EXPECT_TRUE(u.saturated_lo);
  EXPECT_TRUE(u.saturated_hi);
}

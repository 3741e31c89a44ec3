// Issue 25 §3: the rotation mark. A marked disk differs from the unmarked one only along the radial line at
// its angle θ (dark on a light fill, light on a dark one), the line turns with θ, a θ of hundreds of turns
// lands where its remainder does, and a movie frame changes only when the bed carries angles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "golden.hpp"
#include "render/movie_frame.hpp"
#include "synthetic/synthetic.hpp"

using namespace vb::render;
using vb::test::canvas;

namespace {

constexpr int kSize = 200;                                 // px
constexpr int kCentre = 100;                               // px, the disk's centre (x and y)
const View kView{{0, 0, kSize, kSize}, 0, 0.02, 0, 0.02};  // 10 px per mm
constexpr float kRadius = 0.008f;                          // m: 80 px

// One disk of `fill` at the view's centre; marked at θ (rad) unless θ is NaN.
vb::io::Image disk(Rgba fill, double theta) {
  Canvas& c = canvas();
  c.begin(kSize, kSize, Rgba::hex(0xffffff));
  Disk d{0.01f, 0.01f, kRadius, fill};
  d.mark = !std::isnan(theta);
  d.theta = d.mark ? theta : 0.0;
  const Disk ds[] = {d};
  c.draw_disks(kView, ds, {});
  return c.finish();
}

int grey(const vb::io::Image& im, int x, int y) {
  return im.at(x, y)[0];
}

// The pixels where two images differ.
std::vector<std::pair<int, int>> differing(const vb::io::Image& a, const vb::io::Image& b) {
  std::vector<std::pair<int, int>> out;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int k = 0; k < a.channels; ++k)
        if (a.at(x, y)[k] != b.at(x, y)[k]) {
          out.emplace_back(x, y);
          break;
        }
  return out;
}

}  // namespace

TEST(RotationMark, ALineFromTheCentreAtThetaAndNothingElse) {
  const Rgba light = Rgba::hex(0xd0d0d0);
  const vb::io::Image plain = disk(light, NAN), east = disk(light, 0),
                      north = disk(light, 0.5 * std::numbers::pi);
  // θ = 0 points to +x (right); θ = π/2 to +z, up (image rows run down). 50 px out along the ray the line is
  // ink (≤ 0.08·255 blended at 90 %: < 50), opposite it the fill (0xd0 = 208) is untouched.
  EXPECT_LT(grey(east, kCentre + 50, kCentre), 50);
  EXPECT_EQ(grey(east, kCentre - 50, kCentre), grey(plain, kCentre - 50, kCentre));
  EXPECT_EQ(grey(east, kCentre, kCentre - 50), grey(plain, kCentre, kCentre - 50));
  EXPECT_LT(grey(north, kCentre, kCentre - 50), 50);
  EXPECT_EQ(grey(north, kCentre + 50, kCentre), grey(plain, kCentre + 50, kCentre));
  // Every changed pixel lies on the ray: at most half the width (0.06 r = 4.8 px) plus the anti-aliased pixel
  // and the pixel centres' half pixel across it, and not behind the centre by more than that.
  const auto changed = differing(plain, east);
  EXPECT_GT(changed.size(), 80u * 8u);  // 80 px long, about 9.6 px wide
  for (const auto& [x, y] : changed) {
    EXPECT_LE(std::abs(y + 0.5 - kCentre), 4.8 + 1.0) << x << ", " << y;
    EXPECT_GE(x + 0.5 - kCentre, -1.0) << x << ", " << y;
  }
}

TEST(RotationMark, ContrastsWithDarkFillsAndKeepsItsAngleOverManyTurns) {
  const vb::io::Image dark = disk(Rgba::hex(0x141414), 0);
  EXPECT_GT(grey(dark, kCentre + 50, kCentre), 200);
  EXPECT_LT(grey(dark, kCentre - 50, kCentre), 40);
  // 300 turns on: the angle reduced in double before the GPU sees it, so the line is where θ = π/2 puts it
  // (a float sine of 1886 rad would be off by ~1e-4 rad: 0.01 px at the rim, also fine; a wrong reduction
  // not).
  const Rgba light = Rgba::hex(0xd0d0d0);
  const vb::io::Image once = disk(light, 0.5 * std::numbers::pi);
  const vb::io::Image many = disk(light, 0.5 * std::numbers::pi + 600 * std::numbers::pi);
  for (const auto& [x, y] : differing(once, many))
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(once.at(x, y)[k] - many.at(x, y)[k]), 2) << x << ", " << y;
}

TEST(RotationMark, MovieFramesChangeOnlyWithAngles) {
  const vb::synthetic::SyntheticBed bed = vb::synthetic::synthetic_bed(200, 2);
  MovieStyle s;
  s.width = 512;
  s.height = 288;
  ParticleView v = bed.view(0.5, 0.8);
  const vb::io::Image plain = render_movie_frame(canvas(), v, s);
  const std::vector<double> zero(v.x.size(), 0.0), half(v.x.size(), std::numbers::pi);
  v.theta = zero;
  const vb::io::Image east = render_movie_frame(canvas(), v, s);
  v.theta = half;
  const vb::io::Image west = render_movie_frame(canvas(), v, s);
  EXPECT_FALSE(differing(plain, east).empty());
  EXPECT_FALSE(differing(east, west).empty());
  // A θ array of the wrong length (not this bed's) marks nothing: the frame is the unmarked one.
  const std::vector<double> short_theta(v.x.size() - 1, 0.0);
  v.theta = short_theta;
  EXPECT_TRUE(differing(plain, render_movie_frame(canvas(), v, s)).empty());
}

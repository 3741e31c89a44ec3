// Issue 25 §3: the viewer's live bed shows rotation. Over the same field, a live bed with angles differs from
// the same bed without them, the marks turn with θ, and a bed without angles draws the frame it always drew.
#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "golden.hpp"
#include "synthetic/synthetic.hpp"
#include "viewer/view_frame.hpp"
#include "viewer/view_state.hpp"

using namespace vb;

namespace {

std::size_t differing_pixels(const io::Image& a, const io::Image& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); i += static_cast<std::size_t>(a.channels))
    for (int k = 0; k < a.channels; ++k)
      if (a.pixels[i + k] != b.pixels[i + k]) {
        ++n;
        break;
      }
  return n;
}

}  // namespace

TEST(ViewerMarks, ALiveBedWithAnglesShowsThem) {
  const render::FieldSet fs(synthetic::synthetic_fields(0.9), "synthetic");
  viewer::ViewState v;
  v.width = 512;
  v.height = 400;
  v.camera_width = 0.03;  // m: zoomed in on the intruder, so hosts are large enough to carry marks
  const synthetic::SyntheticBed bed = synthetic::synthetic_bed(300, 1);
  render::ParticleView live = bed.view(0.5, 0.25);
  render::Canvas& c = test::canvas();
  const io::Image plain = viewer::render_view(c, fs, v, &live);
  EXPECT_EQ(differing_pixels(plain, viewer::render_view(c, fs, v, &live)), 0u);  // deterministic
  const std::vector<double> east(live.x.size(), 0.0), west(live.x.size(), std::numbers::pi);
  live.theta = east;
  const io::Image marked = viewer::render_view(c, fs, v, &live);
  live.theta = west;
  const io::Image turned = viewer::render_view(c, fs, v, &live);
  // Each mark is ~0.12 r × r: hundreds of pixels over the visible disks; none without angles.
  EXPECT_GT(differing_pixels(plain, marked), 200u);
  EXPECT_GT(differing_pixels(marked, turned), 200u);
}

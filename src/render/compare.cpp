#include "render/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace vb::render {

CompareResult compare_images(const io::Image& a0, const io::Image& b0, io::Image* diff) {
  CompareResult r;
  r.width_a = a0.width;
  r.height_a = a0.height;
  r.width_b = b0.width;
  r.height_b = b0.height;
  r.same_size = a0.width == b0.width && a0.height == b0.height;
  if (!r.same_size) return r;
  // Read in place, a missing alpha as 255: no 4-channel copies (two inputs of 16 Mpixel would be 128 MB
  // more).
  const io::Image &a = a0, &b = b0;
  r.pixels = std::int64_t(a.width) * a.height;
  if (diff) *diff = io::Image(a.width, a.height, 3);
  double sum = 0;
  for (std::int64_t i = 0; i < r.pixels; ++i) {
    const std::uint8_t* pa = a.pixels.data() + a.channels * i;
    const std::uint8_t* pb = b.pixels.data() + b.channels * i;
    const std::uint8_t p[4] = {pa[0], pa[1], pa[2], a.channels == 4 ? pa[3] : std::uint8_t{255}};
    const std::uint8_t q[4] = {pb[0], pb[1], pb[2], b.channels == 4 ? pb[3] : std::uint8_t{255}};
    int m = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(int(p[c]) - int(q[c]));
      sum += double(d) * d;
      m = std::max(m, d);
    }
    r.max_diff = std::max(r.max_diff, m);
    r.differing += m > 0;
    if (diff) {
      std::uint8_t* o = diff->pixels.data() + 3 * i;
      const int grey = (p[0] * 54 + p[1] * 183 + p[2] * 19) >> 8;
      const float faded = 200 + 55 * grey / 255.0f;
      const float w = m > 0 ? std::min(1.0f, 0.3f + m / 64.0f) : 0.0f;
      o[0] = static_cast<std::uint8_t>(faded + w * (255 - faded));
      o[1] = static_cast<std::uint8_t>(faded * (1 - w));
      o[2] = static_cast<std::uint8_t>(faded * (1 - w));
    }
  }
  r.rms = std::sqrt(sum / (4.0 * static_cast<double>(r.pixels)));
  return r;
}

bool within(const CompareResult& r, const Tolerance& t) {
  return r.same_size && r.rms <= t.rms && r.max_diff <= t.max;
}

}  // namespace vb::render

#pragma once
// Image comparison on decoded pixels (so different PNG encodings of one image compare equal): RMS and largest
// channel difference over RGBA (0–255; an image without alpha counts as opaque), the number of pixels that
// differ at all, and a diff image. Used by `vibrobed compare` and by the golden-image tests.
#include <cstdint>

#include "io/png.hpp"

namespace vb::render {

struct CompareResult {
  bool same_size = false;
  int width_a = 0, height_a = 0, width_b = 0, height_b = 0;
  double rms = 0;              // over every channel of every pixel, 0–255 scale
  int max_diff = 0;            // largest channel difference, 0–255
  std::int64_t differing = 0;  // pixels with any channel different
  std::int64_t pixels = 0;
};

struct Tolerance {
  double rms = 0;  // pass when rms ≤ this …
  int max = 0;     // … and max_diff ≤ this
};

// `diff`, when given and the sizes match, becomes a faded copy of `a` with differing pixels in red (stronger
// for larger differences).
CompareResult compare_images(const io::Image& a, const io::Image& b, io::Image* diff = nullptr);
bool within(const CompareResult& r, const Tolerance& t);

}  // namespace vb::render

#pragma once
// PNG files through libpng: 8-bit RGB or RGBA images, encoded with a chosen zlib level (movie frames use a
// fast one), decoded from any PNG libpng reads (palette, grey, 16-bit are converted to 8-bit), written
// atomically.
#include <cstdint>
#include <string>
#include <vector>

namespace vb::io {

// Pixels row-major, top row first, `channels` bytes per pixel (3 = RGB, 4 = RGBA).
struct Image {
  int width = 0, height = 0, channels = 4;
  std::vector<std::uint8_t> pixels;

  Image() = default;
  Image(int w, int h, int c) : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c, 0) {}
  std::uint8_t* at(int x, int y) { return pixels.data() + (std::size_t(y) * width + x) * channels; }
  const std::uint8_t* at(int x, int y) const {
    return pixels.data() + (std::size_t(y) * width + x) * channels;
  }
};

struct PngOptions {
  // zlib level 0–9 with libpng's adaptive filter choice. Movie frames use `fast`: level 1 and no filter,
  // which on 1280×720 renders (flat colours, anti-aliased edges) measured 4–5× faster than level 6 and
  // smaller than level 1 with the Sub, Up or Paeth filters.
  int level = 6;
  bool fast = false;
  static PngOptions movie() { return {1, true}; }
};

// The largest PNG read (decode_png refuses larger headers before allocating; read_png larger files).
constexpr std::uint32_t kMaxPngSide = 16384;
constexpr std::uint64_t kMaxPngPixels = std::uint64_t{64} << 20;  // 64 Mpixel: 256 MB as RGBA
constexpr std::uint64_t kMaxPngFileBytes = std::uint64_t{256} << 20;

std::vector<unsigned char> encode_png(const Image& img, const PngOptions& opt = {});
// `what` names the source in error messages. RGBA when the file has alpha (or a transparent colour), else
// RGB. A header claiming more than `max_pixels` (at most kMaxPngPixels) is refused before any pixel memory
// is taken, naming the source, its size in bytes and the image's, and ending with `raise` (how a caller
// lets its user raise a lower limit, e.g. "raise the limit with --max-pixels") when it is not empty.
Image decode_png(const std::vector<unsigned char>& bytes, const std::string& what,
                 std::uint64_t max_pixels = kMaxPngPixels, const std::string& raise = "");

void write_png(const std::string& path, const Image& img, const PngOptions& opt = {});
Image read_png(const std::string& path, std::uint64_t max_pixels = kMaxPngPixels,
               const std::string& raise = "");

// The same image with `channels` channels (alpha 255 added, or dropped).
Image with_channels(const Image& img, int channels);

}  // namespace vb::io

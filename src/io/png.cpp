#include "io/png.hpp"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstring>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace vb::io {
namespace {

struct WriteState {
  std::vector<unsigned char>* out;
  char message[256];
};

extern "C" void png_write_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* s = static_cast<WriteState*>(png_get_io_ptr(png));
  s->out->insert(s->out->end(), data, data + n);
}
extern "C" void png_flush_nothing(png_structp) {}
// libpng reports errors through a callback that must not return: keep the message and jump back to
// encode_png.
extern "C" void png_on_error(png_structp png, png_const_charp msg) {
  auto* s = static_cast<WriteState*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "%s", msg);
  png_longjmp(png, 1);
}
extern "C" void png_on_warning(png_structp, png_const_charp) {}

void check_image(const Image& img, const char* what) {
  if (img.width <= 0 || img.height <= 0 || (img.channels != 3 && img.channels != 4) ||
      img.pixels.size() != std::size_t(img.width) * img.height * img.channels)
    throw Error(std::string(what) +
                ": image must be 8-bit RGB or RGBA with width × height × channels bytes (got " +
                std::to_string(img.width) + "×" + std::to_string(img.height) + "×" +
                std::to_string(img.channels) + ", " + std::to_string(img.pixels.size()) + " bytes)");
}

// Runs libpng's writer; returns false (message in s) on a libpng error. Kept free of C++ objects with
// destructors between setjmp and the calls that may jump.
bool run_writer(const Image& img, const PngOptions& opt, WriteState& s) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s, png_on_error, png_on_warning);
  if (!png) {
    std::snprintf(s.message, sizeof s.message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(img.height);
  for (int y = 0; y < img.height; ++y) rows[y] = const_cast<png_bytep>(img.at(0, y));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (!info) png_error(png, "out of memory");
  png_set_write_fn(png, &s, png_write_bytes, png_flush_nothing);
  png_set_IHDR(png, info, img.width, img.height, 8,
               img.channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (opt.fast) {
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  } else {
    png_set_compression_level(png, opt.level < 0 ? 0 : (opt.level > 9 ? 9 : opt.level));
  }
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<unsigned char> encode_png(const Image& img, const PngOptions& opt) {
  check_image(img, "encode_png");
  std::vector<unsigned char> out;
  out.reserve(img.pixels.size() / 4);
  WriteState s{&out, {0}};
  if (!run_writer(img, opt, s)) throw Error(std::string("PNG encoding failed: ") + s.message);
  return out;
}

Image decode_png(const std::vector<unsigned char>& bytes, const std::string& what, std::uint64_t max_pixels,
                 const std::string& raise) {
  max_pixels = std::min(max_pixels, kMaxPngPixels);
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&pi, bytes.data(), bytes.size()))
    throw Error(what + " is not a readable PNG (" + pi.message + ")");
  // The header's size is checked before any pixel memory is taken: a small file may claim 65535² pixels, or
  // inflate (a decompression bomb) to gigabytes.
  if (pi.width > kMaxPngSide || pi.height > kMaxPngSide || std::uint64_t{pi.width} * pi.height > max_pixels) {
    const std::uint64_t px = std::uint64_t{pi.width} * pi.height;
    const std::string dims = std::to_string(pi.width) + "×" + std::to_string(pi.height);
    // Past the hard limits no flag helps.
    const bool hard = px > kMaxPngPixels || pi.width > kMaxPngSide || pi.height > kMaxPngSide;
    png_image_free(&pi);
    throw Error(what + " (" + std::to_string(bytes.size()) + " bytes) claims " + dims + " = " +
                std::to_string(px) + " pixels (" + std::to_string(px * 4 >> 20) +
                " MB as RGBA), more than vibrobed reads here (at most " + std::to_string(kMaxPngSide) +
                " per side and " + std::to_string(max_pixels) + " pixels)" +
                (raise.empty() || hard ? std::string() : ": " + raise));
  }
  const bool alpha = (pi.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  pi.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  Image img(static_cast<int>(pi.width), static_cast<int>(pi.height), alpha ? 4 : 3);
  if (!png_image_finish_read(&pi, nullptr, img.pixels.data(), 0, nullptr)) {
    const std::string why = pi.message;
    png_image_free(&pi);
    throw Error(what + " is a damaged PNG (" + why + ")");
  }
  return img;
}

void write_png(const std::string& path, const Image& img, const PngOptions& opt) {
  write_file_atomic(path, encode_png(img, opt));
}

Image read_png(const std::string& path, std::uint64_t max_pixels, const std::string& raise) {
  return decode_png(read_file(path, kMaxPngFileBytes, "PNG image"), path, max_pixels, raise);
}

Image with_channels(const Image& img, int channels) {
  if (img.channels == channels) return img;
  Image out(img.width, img.height, channels);
  const std::size_t n = std::size_t(img.width) * img.height;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* s = img.pixels.data() + i * img.channels;
    std::uint8_t* d = out.pixels.data() + i * channels;
    for (int c = 0; c < 3; ++c) d[c] = s[c];
    if (channels == 4) d[3] = img.channels == 4 ? s[3] : 255;
  }
  return out;
}

}  // namespace vb::io

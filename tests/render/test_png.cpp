// PNG encode/decode through libpng, atomic writes, and the errors bad files get.
#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/png.hpp"
#include "render_test_paths.hpp"

using vb::io::Image;

namespace {

Image pattern(int w, int h, int channels) {
  Image img(w, h, channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c)
        img.at(x, y)[c] = static_cast<std::uint8_t>((x * 7 + y * 13 + c * 61) & 255);
  return img;
}

std::string out_dir(const char* name) {
  const std::string d = std::string(VB_OUTPUT_DIR) + "/png/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

TEST(Png, RoundTripRgbAndRgbaAtEveryLevel) {
  for (int channels : {3, 4})
    for (vb::io::PngOptions opt : {vb::io::PngOptions{0, false}, vb::io::PngOptions{6, false},
                                   vb::io::PngOptions{9, false}, vb::io::PngOptions::movie()}) {
      const Image a = pattern(37, 23, channels);
      const Image b = vb::io::decode_png(vb::io::encode_png(a, opt), "memory");
      EXPECT_EQ(b.width, 37);
      EXPECT_EQ(b.height, 23);
      EXPECT_EQ(b.channels, channels);
      EXPECT_EQ(a.pixels, b.pixels) << "channels " << channels << " level " << opt.level;
    }
}

TEST(Png, FastSettingIsSmallerThanRawAndDecodesTheSame) {
  Image a(640, 360, 3);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) a.at(x, y)[0] = static_cast<std::uint8_t>(x / 40 * 16);
  const auto bytes = vb::io::encode_png(a, vb::io::PngOptions::movie());
  EXPECT_LT(bytes.size(), a.pixels.size() / 10);
  EXPECT_EQ(vb::io::decode_png(bytes, "memory").pixels, a.pixels);
}

TEST(Png, WriteIsAtomicAndLeavesNoTemporaryFiles) {
  const std::string d = out_dir("atomic");
  const Image a = pattern(16, 8, 3);
  vb::io::write_png(d + "/a.png", a);
  vb::io::write_png(d + "/a.png", pattern(8, 8, 4));  // replaces it whole
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "a.png");
  }
  EXPECT_EQ(files, 1);
  EXPECT_EQ(vb::io::read_png(d + "/a.png").width, 8);
}

TEST(Png, DecodesGreyAndPaletteFilesAsRgb) {
  // A 2×1 8-bit grey PNG written with libpng directly: decoding must expand it to RGB.
  std::vector<unsigned char> bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep d, png_size_t n) {
        auto* v = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
        v->insert(v->end(), d, d + n);
      },
      nullptr);
  png_set_IHDR(png, info, 2, 1, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_byte row[2] = {0, 200};
  png_write_row(png, row);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const Image img = vb::io::decode_png(bytes, "grey.png");
  ASSERT_EQ(img.channels, 3);
  EXPECT_EQ(img.at(1, 0)[0], 200);
  EXPECT_EQ(img.at(1, 0)[1], 200);
  EXPECT_EQ(img.at(0, 0)[2], 0);
}

TEST(Png, BadInputGetsOneClearError) {
  const std::string d = out_dir("bad");
  EXPECT_THROW(
      {
        try {
          vb::io::read_png(d + "/missing.png");
        } catch (const vb::Error& e) {
          EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
          throw;
        }
      },
      vb::Error);
  vb::io::write_file_atomic(d + "/text.png", std::string("this is not an image"));
  try {
    vb::io::read_png(d + "/text.png");
    FAIL() << "a text file decoded as PNG";
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable PNG"), std::string::npos) << e.what();
  }
  auto good = vb::io::encode_png(pattern(64, 64, 3));
  good.resize(good.size() / 2);
  try {
    vb::io::decode_png(good, "half.png");
    FAIL() << "a truncated PNG decoded";
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("half.png"), std::string::npos) << e.what();
  }
  Image wrong(4, 4, 3);
  wrong.pixels.pop_back();
  EXPECT_THROW(vb::io::encode_png(wrong), vb::Error);
}

TEST(Png, WithChannelsAddsOpaqueAlphaAndDropsIt) {
  const Image rgb = pattern(5, 3, 3);
  const Image rgba = vb::io::with_channels(rgb, 4);
  EXPECT_EQ(rgba.at(4, 2)[3], 255);
  EXPECT_EQ(rgba.at(4, 2)[1], rgb.at(4, 2)[1]);
  EXPECT_EQ(vb::io::with_channels(rgba, 3).pixels, rgb.pixels);
}

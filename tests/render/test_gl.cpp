// The off-screen context and the GL layers: it fails loudly, the shader colormap matches the CPU table, and
// the same inputs give the same pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "golden.hpp"
#include "render/figure.hpp"
#include "render/gl.hpp"
#include "synthetic/synthetic.hpp"

using namespace vb::render;
using namespace vb::synthetic;
using vb::test::canvas;

TEST(GlContext, ReportsAnLlvmpipeCoreContext) {
  const std::string r = canvas().gl().renderer();
  std::printf("GL_RENDERER: %s; GL_VERSION: %s\n", r.c_str(), canvas().gl().version().c_str());
  EXPECT_FALSE(r.empty());
  EXPECT_NE(r.find("llvmpipe"), std::string::npos) << "the image tests pin GALLIUM_DRIVER=llvmpipe";
  EXPECT_NE(canvas().gl().version().find("Core Profile"), std::string::npos);
}

TEST(GlContext, BlankFrameIsRefused) {
  canvas().begin(64, 32, Rgba::hex(0x336699));
  try {
    canvas().finish();
    FAIL() << "a frame with nothing drawn was accepted";
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("blank"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("llvmpipe"), std::string::npos) << e.what();
  }
}

TEST(GlContext, GlErrorsAndBadSizesThrow) {
  canvas().begin(32, 32, Rgba::hex(0xffffff));
  glEnable(0x1234);  // not a capability: GL_INVALID_ENUM
  canvas().overlay().text({2, 2}, 13, "x", Rgba{});
  EXPECT_THROW(canvas().finish(), vb::Error);
  EXPECT_THROW(canvas().begin(0, 10, Rgba{}), vb::Error);
  EXPECT_THROW(canvas().begin(20000, 10, Rgba{}), vb::Error);
  // The canvas still works afterwards.
  canvas().begin(32, 32, Rgba::hex(0xffffff));
  canvas().overlay().text({2, 2}, 13, "ok", Rgba{});
  EXPECT_EQ(canvas().finish().width, 32);
}

TEST(FieldLayer, ShaderColoursMatchTheCpuColormap) {
  for (ColormapId id : {ColormapId::viridis, ColormapId::coolwarm, ColormapId::gray}) {
    // 64 values across the limits, one texel per 4 px wide column.
    Grid g;
    g.nx = 64;
    g.nz = 1;
    g.x0 = 0, g.x1 = 1, g.z0 = 0, g.z1 = 1;
    for (int i = 0; i < 64; ++i) g.values.push_back(static_cast<float>(-2 + 4.0 * i / 63));
    FieldStyle s;
    s.colormap = id;
    s.limits = {-2, 2};
    canvas().begin(256, 8, Rgba::hex(0xffffff));
    canvas().draw_field({{0, 0, 256, 8}, 0, 1, 0, 1}, g, s);
    const vb::io::Image img = canvas().finish();
    for (int i = 0; i < 64; ++i) {
      const Rgba want = colormap(id).at(i / 63.0);
      const std::uint8_t* px = img.at(4 * i + 2, 4);
      EXPECT_NEAR(px[0], want.r * 255, 2.0) << colormap(id).name << " value " << i;
      EXPECT_NEAR(px[1], want.g * 255, 2.0) << colormap(id).name << " value " << i;
      EXPECT_NEAR(px[2], want.b * 255, 2.0) << colormap(id).name << " value " << i;
    }
  }
}

TEST(FieldLayer, NanShowsTheNoDataColourAndRowsGoUp) {
  Grid g;
  g.nx = 2;
  g.nz = 2;
  g.values = {0.f, NAN, 1.f, 1.f};  // row 0 is the bottom row
  FieldStyle s;
  s.limits = {0, 1};
  s.nan_colour = Rgba::hex(0xff00ff);
  canvas().begin(20, 20, Rgba::hex(0xffffff));
  canvas().draw_field({{0, 0, 20, 20}, 0, 1, 0, 1}, g, s);
  const vb::io::Image img = canvas().finish();
  const std::uint8_t* bottom_right = img.at(15, 15);
  EXPECT_EQ(bottom_right[0], 255);
  EXPECT_EQ(bottom_right[1], 0);
  const Rgba top = colormap(ColormapId::viridis).at(1);
  EXPECT_NEAR(img.at(5, 5)[1], top.g * 255, 2);
}

TEST(Figures, SameFieldsGiveTheSamePixels) {
  const FieldSet fs(synthetic_fields(), "synthetic");
  MapFigureOptions o;
  o.field = "dk1";
  o.width = 400;
  const vb::io::Image a = render_map_figure(canvas(), fs, o);
  render_force_figure(canvas(), fs, nullptr, {});  // other state in between
  const vb::io::Image b = render_map_figure(canvas(), fs, o);
  EXPECT_EQ(a.pixels, b.pixels);
}

TEST(Figures, BadRequestsNameTheProblem) {
  const FieldSet fs(synthetic_fields(), "runs/a");
  MapFigureOptions o;
  o.field = "dn7";
  try {
    render_map_figure(canvas(), fs, o);
    FAIL();
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no field 'dn7'"), std::string::npos) << e.what();
  }
  o.field = "dn1";
  o.slices = {0, 25};
  EXPECT_THROW(render_map_figure(canvas(), fs, o), vb::Error);
  o.slices = {0};
  o.field = "shock_z";
  EXPECT_THROW(render_map_figure(canvas(), fs, o), vb::Error);
  ForceFigureOptions f;
  f.bin = 40;
  EXPECT_THROW(render_force_figure(canvas(), fs, nullptr, f), vb::Error);
}

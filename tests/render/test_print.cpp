// Figures for print (issue 28 §3): a width in inches or mm lays the figure out with fonts in points at its
// dpi (the text of a 7 in figure at 300 dpi is pt × 300/72 px high, not the screen layout's 10–20 px) and its
// lines a fraction of a point; a width in px keeps the screen layout (the golden figures). Through the
// command: the accepted forms, and one error naming a bad value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "golden.hpp"
#include "io/npy.hpp"
#include "io/png.hpp"
#include "render/figure.hpp"
#include "synthetic/synthetic.hpp"

using namespace vb::render;
using vb::test::canvas;

namespace {

const FieldSet& fields() {
  static const FieldSet fs = [] {
    FieldSet f(vb::synthetic::synthetic_fields(0.9), "synthetic");
    f.set_statistics(vb::test::golden_statistics(30, 3));
    return f;
  }();
  return fs;
}

bool ink(const vb::io::Image& img, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * img.width + x) * img.channels;
  return img.pixels[i] < 110 && img.pixels[i + 1] < 110 && img.pixels[i + 2] < 110;
}

// Rows [y0, y1) × columns [x0, x1) of `img`: the height in px from the first row with dark ink to the last.
int ink_height(const vb::io::Image& img, int x0, int x1, int y0, int y1) {
  int first = -1, last = -1;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (ink(img, x, y)) {
        if (first < 0) first = y;
        last = y;
        break;
      }
  return first < 0 ? 0 : last - first + 1;
}

// Dark columns side by side left of `x` in row `y` (the panel's frame line).
int frame_width(const vb::io::Image& img, int x, int y) {
  int n = 0;
  for (int i = x - 1; i >= 0 && ink(img, i, y); --i) ++n;
  return n;
}

struct Drawn {
  vb::io::Image img;
  FigureLayout layout;
  View panel;
};

Drawn draw_map(int width, int dpi) {
  MapFigureOptions o;
  o.field = "dn1";
  o.width = width;
  o.print.dpi = dpi;
  Drawn d;
  d.img = render_map_figure(canvas(), fields(), o, &d.layout);
  d.panel = map_figure_panels(fields(), o)[0];
  return d;
}

// The panel title "(a)  k = 0,  ωt = 0" above panel (a): its ink, parentheses top to bottom, is 0.77 of the
// font's px size in DejaVu Sans (the parentheses span 0.89 em; ImGui's size is ascent − descent, 1.16 em).
double title_ink_over_font(const Drawn& d) {
  const int x0 = static_cast<int>(d.panel.px.x), x1 = static_cast<int>(d.panel.px.right());
  const int y1 = static_cast<int>(d.panel.px.y) - 2 * static_cast<int>(std::ceil(d.layout.font / 10));
  return ink_height(d.img, x0, x1, 0, y1) / static_cast<double>(d.layout.font);
}

}  // namespace

TEST(PrintFigure, SevenInchesAt300DpiHasItsFontInPoints) {
  // 7 in at 300 dpi = 2100 px; the map's base font is kMapFontPt = 8.5 pt = 8.5 × 300/72 = 35.4 px, where the
  // screen layout of the same 2100 px caps it at 20 px (4.8 pt printed at 7 in).
  const Drawn print = draw_map(2100, 300);
  EXPECT_EQ(print.img.width, 2100);
  EXPECT_NEAR(print.layout.font, 8.5 * 300 / 72, 1e-3);
  const Drawn screen = draw_map(2100, 0);
  EXPECT_NEAR(screen.layout.font, 20.0, 1e-3);
  // Measured from the pixels: the title's ink height, 0.77 of the font size (±10 %: antialiasing, rounding
  // of the glyph origin), i.e. 27 px for 8.5 pt at 300 dpi — and the same share of the font on screen.
  EXPECT_NEAR(title_ink_over_font(print), 0.77, 0.08);
  EXPECT_NEAR(title_ink_over_font(screen), 0.77, 0.08);
  const double pt = title_ink_over_font(print) * print.layout.font * 72 / 300 / 0.77;
  EXPECT_NEAR(pt, 8.5, 0.85) << "the title printed at 7 in is " << pt << " pt";
  // The layout, not only the resolution: the print figure is taller for its larger text.
  EXPECT_GT(print.img.height, screen.img.height + 30);
}

TEST(PrintFigure, LinesScaleWithTheDpi) {
  // A 1 px screen line is 1/96 in: at 300 dpi 3.1 px, the frame ceil(3.1) = 4 px wide at most, at least 3.
  const Drawn print = draw_map(2100, 300);
  const int y = static_cast<int>(print.panel.px.centre().y);
  const int w = frame_width(print.img, static_cast<int>(print.panel.px.x), y);
  EXPECT_GE(w, 3);
  EXPECT_LE(w, 4);
  const Drawn screen = draw_map(2100, 0);
  EXPECT_EQ(frame_width(screen.img, static_cast<int>(screen.panel.px.x),
                        static_cast<int>(screen.panel.px.centre().y)),
            1);
}

TEST(PrintFigure, ThePlotsTakeTheirFontInPoints) {
  // 180 mm at 600 dpi = 4252 px; the plots' base font kPlotFontPt = 7.5 pt = 62.5 px.
  FieldSet run(vb::synthetic::synthetic_fields(0.9), "synthetic");
  run.set_statistics(vb::test::golden_statistics(30, 3));
  ForceFigureOptions o;
  o.width = 4252;
  o.height = 2835;
  o.print.dpi = 600;
  FigureLayout l;
  const vb::io::Image img = render_force_figure(canvas(), run, nullptr, o, &l);
  EXPECT_EQ(img.width, 4252);
  EXPECT_NEAR(l.font, 7.5 * 600 / 72, 1e-3);
  o.print.dpi = 0;
  render_force_figure(canvas(), run, nullptr, o, &l);
  EXPECT_NEAR(l.font, 18.0, 1e-3);  // the screen layout's cap
}

namespace {

struct CommandResult {
  int status;
  std::string output;
};

CommandResult run(const std::string& args) {
  const std::string cmd = std::string(VB_BINARY) + " " + args + " 2>&1";
  CommandResult r{-1, ""};
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace

TEST(PrintFigure, TheCommandTakesInchesMillimetresAndPx) {
  const std::string d = std::string(VB_OUTPUT_DIR) + "/cli/print";
  std::filesystem::remove_all(d);
  vb::io::write_fields(d + "/a", vb::synthetic::synthetic_fields(0.9));
  vb::test::write_summary(d + "/a", vb::test::golden_statistics(30, 3));
  CommandResult r = run("render " + d + "/a --field dn1 --width 7in --out " + d + "/in.png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(vb::io::read_png(d + "/in.png").width, 2100);
  r = run("render " + d + "/a --field dn1 --width 180mm --dpi 150 --out " + d + "/mm.png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(vb::io::read_png(d + "/mm.png").width, 1063);  // 180/25.4 × 150 = 1062.99
  r = run("render " + d + "/a --field force --width 7in --out " + d + "/force.png");
  ASSERT_EQ(r.status, 0) << r.output;
  const vb::io::Image force = vb::io::read_png(d + "/force.png");
  EXPECT_EQ(force.width, 2100);
  EXPECT_EQ(force.height, 1400);  // a print width without a height: 2/3 of it
  // px as before (the golden figure), also written with its unit.
  r = run("render " + d + "/a --field dn1 --width 512px --out " + d + "/px.png");
  ASSERT_EQ(r.status, 0) << r.output;
  vb::test::expect_golden("figure_dn1", vb::io::read_png(d + "/px.png"));
  // Bad units: one error naming the value and the accepted forms, before any figure is drawn.
  r = run("render " + d + "/a --field dn1 --width 7inch --out " + d + "/bad.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'7inch' is not a figure size"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"180mm\""), std::string::npos) << r.output;
  r = run("render " + d + "/a --field dn1 --width 40in --out " + d + "/bad.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--width = 1016 mm at 300 dpi is 12000 px"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(d + "/bad.png"));
  // A saved view replays the viewer's layout in px.
  r = run("render " + d + "/a --view " + d + "/view.toml --width 7in --out " + d + "/bad.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--view replays the viewer's own layout"), std::string::npos) << r.output;
}

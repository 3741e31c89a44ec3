// [[figure]] sizes (issue 28 §3): a width in px, inches or millimetres; a print size checked against the
// renderer's 200 … 8000 px at its dpi when the scene is read, not after the run; one error for a bad value.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "pipeline/plan.hpp"
#include "scene/load.hpp"

using namespace vb;

namespace {

scene::FigureSpec figure_of(const std::string& keys) {
  return scene::load_scene_text("[[figure]]\nfield = \"dn1\"\n" + keys, "s.toml").outputs.figures.at(0);
}

std::string error_of(const std::string& keys) {
  try {
    figure_of(keys);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FigureSize, InchesMillimetresAndPx) {
  scene::FigureSpec f = figure_of("width = \"7in\"\n");
  EXPECT_NEAR(f.width_mm, 177.8, 1e-9);
  EXPECT_EQ(f.width, 0);
  scene::FigurePixels p = scene::figure_pixels(f);
  EXPECT_EQ(p.width, 2100);  // 7 in × 300 dpi, the default
  EXPECT_EQ(p.dpi, 300);
  f = figure_of("width = \"180mm\"\nheight = \"120mm\"\ndpi = 600\n");
  p = scene::figure_pixels(f);
  EXPECT_EQ(p.width, 4252);  // 180/25.4 × 600 = 4251.97
  EXPECT_EQ(p.height, 2835);
  EXPECT_EQ(p.dpi, 600);
  // px, as a number or with its unit: a screen figure (dpi 0), whatever the dpi key says.
  p = scene::figure_pixels(figure_of("width = 1500\ndpi = 600\n"));
  EXPECT_EQ(p.width, 1500);
  EXPECT_EQ(p.dpi, 0);
  p = scene::figure_pixels(figure_of("width = \"1500px\"\n"));
  EXPECT_EQ(p.width, 1500);
  EXPECT_EQ(p.dpi, 0);
}

TEST(FigureSize, BadSizesGetOneErrorNamingTheKeyAndTheForms) {
  const std::string unit = error_of("width = \"7 inches\"\n");
  EXPECT_NE(unit.find("figure[0].width (line 3) = '7 inches' is not a figure size"), std::string::npos)
      << unit;
  EXPECT_NE(unit.find("inches (\"7in\") or millimetres (\"180mm\")"), std::string::npos) << unit;
  EXPECT_NE(error_of("width = \"-3in\"\n").find("is not a figure size"), std::string::npos);
  EXPECT_NE(error_of("width = \"100px\"\n").find("is not a figure size"), std::string::npos);
  // 30 in at 300 dpi is 9000 px: refused when the scene is read.
  const std::string big = error_of("width = \"30in\"\n");
  EXPECT_NE(big.find("figure[0].width = 762 mm at 300 dpi is 9000 px, outside 200 … 8000 px"),
            std::string::npos)
      << big;
  EXPECT_NE(error_of("width = \"7in\"\ndpi = 10\n").find("figure[0].dpi"), std::string::npos);
}

// The plan checks a print figure's panels at its print layout before the run: 30 mm at 300 dpi is 354 px,
// too narrow for five panels under an 8.5 pt font (35 px), though a 354 px screen figure (10 px font) fits.
TEST(FigureSize, ThePlanRefusesAPrintFigureTooNarrowForItsPanels) {
  const std::string bed = "[bed]\nhosts = 60\nwidth = 0.04\n[[figure]]\nfield = \"n0\"\nwidth = ";
  pipeline::PlanOptions o;
  o.root = testing::TempDir() + "/plan_root";
  const auto plan = [&](const std::string& width) {
    return pipeline::make_plan(scene::load_scene_text(bed + width + "\n", "s.toml"), o.root + "/run", o);
  };
  EXPECT_NO_THROW(plan("354"));
  try {
    plan("\"30mm\"");
    ADD_FAILURE() << "a 30 mm figure of five panels was planned";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("figure[0]: figure too narrow for 5 panels"), std::string::npos)
        << e.what();
  }
}

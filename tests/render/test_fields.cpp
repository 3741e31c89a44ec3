// The Field side of the renderer: names, maps, series, the embedded shaders and the synthetic inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "render/field_set.hpp"
#include "render/figure.hpp"
#include "render/frame_sink.hpp"
#include "render/shader.hpp"
#include "render_test_paths.hpp"
#include "synthetic/synthetic.hpp"

using namespace vb::render;
using namespace vb::synthetic;

TEST(Shaders, EmbeddedSourcesAreTheFilesInShaders) {
  const auto names = shader_names();
  for (const char* n : {"disk.vert", "disk.frag", "field.vert", "field.frag"}) {
    ASSERT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    std::ifstream in(std::string(VB_SOURCE_DIR) + "/shaders/" + n);
    std::stringstream file;
    file << in.rdbuf();
    EXPECT_EQ(std::string(shader_source(n)), file.str()) << n << " differs from its embedded copy";
    EXPECT_EQ(std::string(shader_source(n)).rfind("#version 330 core", 0), 0u) << n;
  }
  try {
    shader_source("nope.frag");
    FAIL();
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("disk.vert"), std::string::npos) << e.what();
  }
}

TEST(FieldNames, ParseKindIntrudersAndBin) {
  using vb::fields::parse_map;
  auto k = parse_map("dk2_b3");
  EXPECT_TRUE(k.known && k.delta);
  EXPECT_EQ(k.quantity, "k");
  EXPECT_EQ(k.intruders, 2);
  EXPECT_EQ(k.bin, 3);
  k = parse_map("n0");
  EXPECT_TRUE(k.known && !k.delta);
  EXPECT_EQ(k.intruders, 0);
  EXPECT_EQ(k.bin, -1);
  for (const char* bad : {"shock_z", "dn3", "d", "dn", "n0_b", "n2_b3x", "n2_", "xk1", ""})
    EXPECT_FALSE(parse_map(bad).known) << bad;
  EXPECT_EQ(vb::fields::map_name("dk", 2, 3), "dk2_b3");
  EXPECT_EQ(vb::fields::map_name("n", 0), "n0");
}

// The grammar comes from the quantity table: a stem of two letters parses (the longest stem that fits), a
// quantity without a Δ map has no "d" name, and a profile is not a map.
TEST(FieldNames, StemsFromTheQuantityTable) {
  using namespace vb::fields;
  auto k = parse_map("dkz2_b3");
  EXPECT_TRUE(k.known && k.delta);
  EXPECT_EQ(k.quantity, "kz");
  EXPECT_EQ(k.intruders, 2);
  EXPECT_EQ(k.bin, 3);
  EXPECT_EQ(parse_map("kz0").quantity, "kz");
  EXPECT_EQ(parse_map("k1").quantity, "k");
  for (const char* bad : {"kz0_z", "k0_z", "dp1", "kz", "kz3", "kzz1", "dkz"})
    EXPECT_FALSE(parse_map(bad).known) << bad;
  EXPECT_TRUE(is_profile("kz0_z") && is_profile("n0_z") && !is_profile("p0_z") && !is_profile("kz0"));
  EXPECT_EQ(quantity(parse_map("kz1")).units, "µJ per pixel");
  EXPECT_EQ(quantity_label("dkz"), "ΔKz");
  EXPECT_EQ(quantity_label("p"), "P");
  EXPECT_EQ(quantity_list(), "n, k, p, kz, kr, dn, dk, dkz, dkr");
  EXPECT_TRUE(colour(parse_map("dn1")) == vb::quantities::Colour::diverging);
  EXPECT_TRUE(colour(parse_map("kz1")) == vb::quantities::Colour::sequential);
  EXPECT_TRUE(quantity(parse_map("k0")).shock_arrows && !quantity(parse_map("kz0")).shock_arrows);
  // Every accumulated row has its own component, 0 … accumulated_components(true) − 1; a bed that does not
  // rotate accumulates n, K_x, K_z only (issue 25: its statistics unchanged).
  EXPECT_EQ(vb::quantities::accumulated_components(false), 3);
  EXPECT_EQ(vb::quantities::accumulated_components(true), 4);
  EXPECT_TRUE(vb::quantities::find("kr")->rotation && !vb::quantities::find("kz")->rotation);
  std::vector<int> seen(vb::quantities::accumulated_components(true), 0);
  for (const auto& q : vb::quantities::all()) {
    EXPECT_NE(q.stem.front(), 'd') << q.stem << ": 'd' is the Δ prefix";
    if (q.component >= 0) ++seen[q.component];
  }
  for (int c : seen) EXPECT_EQ(c, 1);
}

// What an output naming a field needs, and the default bin.
TEST(FieldNames, NeedsAndTheDefaultBin) {
  using namespace vb::fields;
  EXPECT_EQ(need("dn1").intruders, 1);
  EXPECT_TRUE(need("dn1").reference && need("dn1").map);
  EXPECT_FALSE(need("k1").reference);
  EXPECT_TRUE(need("n0").reference) << "n0 of an intruder scene is the reference itself";
  EXPECT_TRUE(need("force").impulse && !need("force").map);
  EXPECT_FALSE(need("force_eos_mean").impulse);
  EXPECT_LT(need("halo").intruders, 0);
  EXPECT_EQ(nearest_default_bin({0, 1, 5, 6}), 1);
  EXPECT_EQ(nearest_default_bin({2, 4}), 2) << "the lower one on a tie";
  EXPECT_EQ(nearest_default_bin({}), -1);
}

TEST(FieldSet, MissingFieldNamesWhatIsThere) {
  const FieldSet fs(synthetic_fields(), "out/x");
  EXPECT_NE(fs.find("dn1"), nullptr);
  try {
    fs.require("dq1", "the test");
    FAIL();
  } catch (const vb::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("out/x/fields"), std::string::npos) << m;
    EXPECT_NE(m.find("dn1"), std::string::npos) << m;
  }
  EXPECT_DOUBLE_EQ(fs.attr("intruder_diameter_m", 0), 6e-3);
  EXPECT_DOUBLE_EQ(fs.attr("no_such", 7), 7);
}

TEST(FieldSet, MapGridEdgesAndSeries) {
  const FieldSet fs(synthetic_fields(), "synthetic");
  const vb::Field& f = fs.require("dn1", "test");
  const Grid g = map_grid(f, 4);
  EXPECT_EQ(g.nx, 100);
  EXPECT_EQ(g.nz, 30);
  EXPECT_NEAR(g.x0, -0.1, 1e-12);  // half a pixel beyond the first centre
  EXPECT_NEAR(g.z1, 0.059, 1e-12);
  EXPECT_FLOAT_EQ(g.values[31], static_cast<float>(f.value[f.offset({4, 0, 31})]));
  EXPECT_THROW(map_grid(f, 20), vb::Error);
  EXPECT_THROW(require_map(fs.require("shock_z", "test")), vb::Error);
  EXPECT_EQ(series(fs.require("shock_z", "test")).size(), 20u);
  EXPECT_EQ(series(fs.require("force_md", "test"), 3).size(), 20u);
  EXPECT_THROW(series(fs.require("force_md", "test"), 99), vb::Error);
  EXPECT_THROW(series(fs.require("force_md", "test")), vb::Error);  // a table needs its bin
}

TEST(Synthetic, InputsAreDeterministic) {
  const auto a = synthetic_fields(), b = synthetic_fields();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].value.size(), b[i].value.size());
    // Bitwise, so that NaN (no shock front) compares equal to itself.
    EXPECT_EQ(std::memcmp(a[i].value.data(), b[i].value.data(), a[i].value.size() * sizeof(double)), 0)
        << a[i].name;
  }
  const auto s = synthetic_bed(), t = synthetic_bed();
  EXPECT_EQ(s.x, t.x);
  EXPECT_EQ(s.x.size(), 1002u);
  EXPECT_NE(synthetic_fields(0.7)[synthetic_fields(0.7).size() - 3].value, a[a.size() - 3].value);
}

TEST(FrameSink, FindsProgramsOnPath) {
  EXPECT_NE(find_on_path("sh"), "");
  EXPECT_EQ(find_on_path("vibrobed-no-such-program"), "");
}

TEST(FieldSet, DefaultBinHoldsThreeAndAHalfDiametersInEitherBinConvention) {
  FieldSet fs(synthetic_fields(), "synthetic");
  const vb::Field& t = fs.require("force_md", "test");
  EXPECT_EQ(t.axes[0].unit, "");  // bin numbers, as src/stats writes them
  EXPECT_EQ(default_bin(fs, t), 3);
  vb::Field metres = t;  // bin centres in metres
  metres.axes[0].unit = "m";
  for (std::size_t k = 0; k < metres.axes[0].size(); ++k) metres.axes[0].coords[k] = (k + 0.5) * 6e-3;
  EXPECT_EQ(default_bin(fs, metres), 3);
  EXPECT_EQ(run_label(fs), "e = 0.9");
  fs.set_label("run A");
  EXPECT_EQ(fs.label(), "run A");
}

// The map figure's layout model is pure (no GL): the window is the margin beyond the intruders and the
// layers asked for, the panels tile the width with square data pixels, the ticks lie inside the window, and
// the colour policy comes from the quantity table (diverging and symmetric for a Δ map; arrows for K maps
// where the shock front exists).
TEST(MapFigureModel, WindowPanelsTicksAndColourFromTheOptions) {
  const FieldSet fs(synthetic_fields(), "synthetic");
  MapFigureOptions o;
  o.field = "dk2_b3";
  o.width = 1000;
  o.layers = 10;
  o.margin_d = 2;
  MapFigureModel m = map_figure_model(fs, o);
  const vb::Field& f = fs.require("dk2_b3", "the test");
  const double d = fs.attr("intruder_diameter_m", 6e-3, &f), dh = fs.attr("host_diameter_m", 2e-3, &f);
  const Grid g = map_grid(f, 0);
  EXPECT_DOUBLE_EQ(m.x0, std::max(g.x0, -2 * d));
  EXPECT_DOUBLE_EQ(m.x1, std::min(g.x1, right_intruder_x(fs, f) + 2 * d));
  EXPECT_DOUBLE_EQ(m.z0, g.z0);
  EXPECT_DOUBLE_EQ(m.z1, std::min(g.z1, g.z0 + 10 * dh));
  ASSERT_EQ(m.panels.size(), o.slices.size());
  for (std::size_t p = 1; p < m.panels.size(); ++p)
    EXPECT_NEAR(m.panels[p].px.x - m.panels[p - 1].px.x, m.pw + m.gap, 1.0);  // tiled, rounded to px
  EXPECT_LE(m.panels.back().px.right(), o.width);
  // Square data pixels: px per m the same across and up.
  EXPECT_NEAR(m.panels[0].px_per_m_x() / m.panels[0].px_per_m_z(), 1.0, 2.0 / m.ph);
  for (double t : m.x_ticks) EXPECT_TRUE(t >= m.x0 * 1e3 - 1e-9 && t <= m.x1 * 1e3 + 1e-9) << t;
  for (double t : m.z_ticks) EXPECT_TRUE(t >= m.z0 * 1e3 - 1e-9 && t <= m.z1 * 1e3 + 1e-9) << t;
  EXPECT_EQ(m.x_label, "x relative to the left intruder [mm]");
  EXPECT_NE(m.bin_text.find("separation 3.0–4.0 D"), std::string::npos) << m.bin_text;

  colour_map_figure(m, fs, o);
  EXPECT_EQ(m.colormap, ColormapId::coolwarm);
  EXPECT_DOUBLE_EQ(m.limits.lo, -m.limits.hi);  // a Δ map: symmetric about zero
  EXPECT_EQ(m.arrows, fs.find("shock_z") != nullptr && fs.find("shock_significance") != nullptr);
  o.arrows = Toggle::off;
  colour_map_figure(m, fs, o);
  EXPECT_FALSE(m.arrows);
  o.limit = 0.25;
  colour_map_figure(m, fs, o);
  EXPECT_DOUBLE_EQ(m.limits.hi, 0.25);
}

// Figures, movie underlays and the viewer mask what the run's own occupancy field says (occupied1,
// occupied2_b<K>, written by the analysis); fields from before it get the same rule applied on the spot.
TEST(Occupancy, TheRunsOwnMaskIsWhatEveryDrawingMasks) {
  const FieldSet before(synthetic_fields(), "synthetic");
  const vb::Field& dn1 = before.require("dn1", "the test");
  const std::vector<char> rule = occupied_pixels(before, dn1, 4);
  int n_rule = 0;
  for (char c : rule) n_rule += c;
  EXPECT_GT(n_rule, 0);  // the synthetic intruder's disk

  std::vector<vb::Field> with = synthetic_fields();
  vb::Field own = before.require("n1", "the test");
  own.name = "occupied1";
  own.error.clear();
  std::fill(own.value.begin(), own.value.end(), 0.0);
  const std::size_t plane = own.axes[1].size() * own.axes[2].size();
  own.value[4 * plane + 7] = 1.0;  // one pixel of slice 4
  with.push_back(own);
  const FieldSet after(with, "synthetic with its mask");
  const std::vector<char> read = occupied_pixels(after, after.require("dn1", "the test"), 4);
  for (std::size_t i = 0; i < read.size(); ++i) EXPECT_EQ(read[i] != 0, i == 7) << i;
  // The lab frame has no intruder to mask.
  for (char c : occupied_pixels(after, after.require("n0", "the test"), 4)) EXPECT_EQ(c, 0);
}

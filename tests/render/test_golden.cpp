// Golden images of every layer and figure type from fixed synthetic inputs (tests/golden/, ≤ 512 px).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "golden.hpp"
#include "render/figure.hpp"
#include "render/markers.hpp"
#include "render/movie_frame.hpp"
#include "render/plot.hpp"
#include "synthetic/synthetic.hpp"

using namespace vb::render;
using namespace vb::synthetic;
using vb::test::canvas;
using vb::test::expect_golden;

namespace {
const Rgba kInk = Rgba::hex(0x1a1a1a);
FieldSet with_stats(FieldSet fs, const RunStatistics& s) {
  fs.set_statistics(s);
  return fs;
}
const FieldSet& fields() {
  static const FieldSet fs =
      with_stats(FieldSet(synthetic_fields(0.9), "synthetic"), vb::test::golden_statistics(30, 3));
  return fs;
}
const FieldSet& fields_e07() {
  static const FieldSet fs =
      with_stats(FieldSet(synthetic_fields(0.7), "synthetic-e07"), vb::test::golden_statistics(5, 1));
  return fs;
}
}  // namespace

TEST(GoldenLayer, Disks) {
  // Sizes from below a pixel to large, species colours, translucency, outlines, and an anisotropic view.
  Canvas& c = canvas();
  c.begin(320, 160, Rgba::hex(0xfafaf8));
  const View v{{0, 0, 320, 160}, 0, 0.04, 0, 0.02};
  std::vector<Disk> d;
  for (int i = 0; i < 12; ++i)
    d.push_back(
        {0.002f + 0.003f * i, 0.004f, 0.0001f + 0.00012f * i * i, Rgba::hex(i % 2 ? 0x5b84b1 : 0xd9622b)});
  d.push_back({0.012f, 0.013f, 0.005f, Rgba::hex(0x2166ac, 0.6f)});
  d.push_back({0.017f, 0.013f, 0.005f, Rgba::hex(0xb2182b, 0.6f)});
  DiskStyle edged;
  edged.edge_px = 1.5f;
  c.draw_disks(v, d, edged);
  const View squashed{{220, 90, 100, 70}, 0, 0.01, 0, 0.01};
  const Disk e[] = {{0.005f, 0.005f, 0.004f, Rgba::hex(0x7fb069)}};
  c.draw_disks(squashed, e, {});
  expect_golden("layer_disks", c.finish());
}

TEST(GoldenLayer, FieldPixelatedWithNan) {
  Canvas& c = canvas();
  const Grid g = map_grid(fields().require("dn1", "test"), 4);
  Grid holes = g;
  for (int i = 40; i < 60; i += 3) holes.values[8 * 100 + i] = NAN;  // row 8: z = 16 mm
  FieldStyle s;
  s.colormap = ColormapId::coolwarm;
  s.limits = {-0.05, 0.05};
  c.begin(400, 200, Rgba::hex(0xffffff));
  c.draw_field({{0, 0, 400, 120}, -0.05, 0.05, 0, 0.03}, holes, s);
  s.colormap = ColormapId::gray;
  c.draw_field({{0, 130, 400, 70}, -0.1, 0.1, 0, 0.06}, g, s);
  expect_golden("layer_field_pixels", c.finish());
}

TEST(GoldenLayer, FieldSmoothAndPeriodic) {
  Canvas& c = canvas();
  Grid g = map_grid(fields().require("k0", "test"), 2);
  FieldStyle s;
  s.limits = {0, 30};
  s.smooth = true;
  c.begin(400, 200, Rgba::hex(0xffffff));
  c.draw_field({{0, 0, 200, 200}, -0.02, 0.02, 0, 0.04}, g, s);
  // A repeating underlay shifted by 30 mm, faded at low values, composited over the background.
  g.x0 += 0.03;
  g.x1 += 0.03;
  s.smooth = false;
  s.periodic_x = true;
  s.fade_below = 0.2f;
  s.over = Rgba::hex(0xffffff);
  c.draw_field({{210, 0, 190, 200}, 0, 0.2, 0, 0.06}, g, s);
  expect_golden("layer_field_smooth", c.finish());
}

TEST(GoldenLayer, MarkersAndColorbar) {
  Canvas& c = canvas();
  c.begin(360, 220, Rgba::hex(0xffffff));
  const View v{{40, 20, 280, 120}, -0.03, 0.03, 0, 0.02};
  FieldStyle s;
  s.colormap = ColormapId::coolwarm;
  s.limits = {-2, 2};
  c.draw_field(v, map_grid(fields().require("dk1", "test"), 4), s);
  Overlay& o = c.overlay();
  o.rect(v.px, kInk);
  shock_arrow(o, v, 0.015, Side::left, 22, kInk);
  shock_arrow(o, v, 0.005, Side::right, 22, kInk);
  shock_arrow(o, v, 0.5, Side::left, 22, kInk);  // outside the view: not drawn
  intruder_outline(o, v, -0.01, 0.01, 0.003, kInk, 1.5f, false);
  intruder_outline(o, v, 0.012, 0.01, 0.003, kInk, 1.5f, true);
  colorbar(c, {{60, 160, 240, 12}, ColormapId::coolwarm, {-2, 2}, "ΔK₁ [µJ per pixel]", 12});
  expect_golden("layer_markers", c.finish());
}

TEST(GoldenLayer, LinePlotWithBandsLegendAndInset) {
  Canvas& c = canvas();
  c.begin(480, 320, Rgba::hex(0xffffff));
  Curve a, b, m;
  for (int i = 0; i <= 40; ++i) {
    const double x = i * 0.5;
    a.x.push_back(x);
    a.y.push_back(std::sin(x / 3));
    a.err.push_back(0.1 + 0.05 * std::cos(x));
    b.x.push_back(x);
    b.y.push_back(0.7 * std::cos(x / 3));
  }
  a.colour = Rgba::hex(0x2166ac);
  a.label = "solid with band";
  b.colour = Rgba::hex(0xb2182b);
  b.dashed = true;
  b.label = "dashed";
  b.y[10] = NAN;  // a gap
  for (int i = 0; i < 6; ++i) {
    m.x.push_back(i);
    m.y.push_back(0.3 - 0.1 * i);
  }
  m.markers = true;
  m.label = "inset";
  AxesSpec ax;
  ax.px = {70, 30, 390, 240};
  ax.x0 = 0, ax.x1 = 20, ax.y0 = -1.3, ax.y1 = 1.3;
  ax.xlabel = "x label";
  ax.ylabel = "y label (rotated)";
  ax.title = "title";
  ax.font = 12;
  const Curve curves[] = {a, b};
  draw_axes(c.overlay(), ax, curves);
  AxesSpec in;
  in.px = {330, 190, 110, 60};
  in.x0 = 0, in.x1 = 5, in.y0 = -0.3, in.y1 = 0.4;
  in.font = 9;
  in.background = true;
  in.legend = false;
  const Curve inset[] = {m};
  draw_axes(c.overlay(), in, inset);
  expect_golden("layer_plot", c.finish());
}

TEST(GoldenLayer, Text) {
  Canvas& c = canvas();
  c.begin(360, 160, Rgba::hex(0xffffff));
  Overlay& o = c.overlay();
  o.line({180, 0}, {180, 160}, Rgba::hex(0xcccccc));
  o.text({180, 10}, 11, "left 11 px", kInk, Align::left);
  o.text({180, 30}, 15, "centre 15 px", kInk, Align::centre);
  o.text({180, 50}, 18, "right 18 px", kInk, Align::right);
  o.text({180, 95}, 22, "Δn₁ ΔK₂ µJ ωt = 0.4π −0.5 ± n̄₀", Rgba::hex(0xb2182b), Align::centre, VAlign::middle);
  o.text({10, 150}, 13, "bottom-aligned", kInk, Align::left, VAlign::bottom);
  o.text_vertical({340, 80}, 15, "vertical text ↑", kInk);
  expect_golden("layer_text", c.finish());
}

TEST(GoldenFigure, Fig1DensityHalo) {
  MapFigureOptions o;
  o.field = "dn1";
  o.width = 512;
  expect_golden("figure_dn1", render_map_figure(canvas(), fields(), o));
}

TEST(GoldenFigure, Fig2KineticEnergyWithShockArrows) {
  MapFigureOptions o;
  o.field = "dk1";
  o.width = 512;
  expect_golden("figure_dk1", render_map_figure(canvas(), fields(), o));
}

TEST(GoldenFigure, Fig3TwoIntrudersDensity) {
  MapFigureOptions o;
  o.field = "dn2_b3";
  o.width = 512;
  expect_golden("figure_dn2", render_map_figure(canvas(), fields(), o));
}

TEST(GoldenFigure, Fig4TwoIntrudersKineticEnergy) {
  MapFigureOptions o;
  o.field = "dk2_b3";
  o.width = 512;
  expect_golden("figure_dk2", render_map_figure(canvas(), fields(), o));
}

// The right intruder of a bin at its own mean height (intruder_z2_b<K>) where the fields have it; fields
// without it (the goldens above, the published results) keep it at the left one's height.
TEST(FigureMap, TwoIntrudersDrawTheRightOneAtItsOwnHeight) {
  const FieldSet& before = fields();
  const vb::Field& zl = before.require("intruder_z_b3", "the test");
  vb::Field z2 = zl;
  z2.name = "intruder_z2_b3";
  z2.label = "right intruder height";
  for (double& z : z2.value) z += 9e-3;  // m: 1.5 D above the left one, inside the window
  std::vector<vb::Field> with = synthetic_fields(0.9);
  with.push_back(z2);
  const FieldSet after = with_stats(FieldSet(with, "synthetic, both heights"), before.statistics());
  MapFigureOptions o;
  o.field = "dn2_b3";
  o.width = 512;
  const vb::io::Image old_img = render_map_figure(canvas(), before, o);
  const vb::io::Image new_img = render_map_figure(canvas(), after, o);
  const std::vector<View> panels = map_figure_panels(after, o);
  ASSERT_EQ(panels.size(), o.slices.size());
  const double sep = right_intruder_x(after, after.require(o.field, "the test"));
  auto grey = [](const vb::io::Image& im, Vec2f p) {
    const std::uint8_t* c = im.at(static_cast<int>(p.x), static_cast<int>(p.y));
    return (c[0] + c[1] + c[2]) / 3.0;
  };
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const int k = o.slices[p];
    const Vec2f own = panels[p].to_px(sep, z2.value[k]), left_height = panels[p].to_px(sep, zl.value[k]);
    const Vec2f left = panels[p].to_px(0.0, zl.value[k]);
    // The translucent dark disk (alpha 0.45 of #141414) darkens what is under it by ≥ 0.45 of its distance
    // from #141414: ≥ 40 levels over the lightest (white-ish) or the masked grey (#6e6e6e) pixels.
    EXPECT_LT(grey(new_img, own), grey(old_img, own) - 30) << "slice " << k << ": no disk at its own height";
    EXPECT_GT(grey(new_img, left_height), grey(old_img, left_height) + 30)
        << "slice " << k << ": still drawn at the left one's height";
    EXPECT_EQ(grey(new_img, left), grey(old_img, left)) << "slice " << k << ": the left one moved";
  }
}

TEST(GoldenFigure, SequentialMapSmoothGreyOtherSlices) {
  MapFigureOptions o;
  o.field = "n0";
  o.slices = {2, 12};
  o.width = 400;
  o.colormap = ColormapId::gray;
  o.smooth = true;
  o.limit = 1.0;
  expect_golden("figure_n0_gray", render_map_figure(canvas(), fields(), o));
}

TEST(GoldenFigure, Fig5ForceWithInsetOfBothRestitutions) {
  ForceFigureOptions o;
  o.width = 512;
  o.height = 340;
  expect_golden("figure_force", render_force_figure(canvas(), fields(), &fields_e07(), o));
}

TEST(GoldenMovie, FrameWithUnderlayAndSpeedColours) {
  const SyntheticBed bed = synthetic_bed();
  Underlay u;
  u.field = &fields().require("n0", "test");
  u.style.colormap = ColormapId::gray;
  u.style.limits = {0, 1};
  u.style.alpha = 0.5f;
  u.style.fade_below = 0.05f;
  u.label = "n̄₀ [hosts per pixel]";
  MovieStyle s;
  s.width = 512;
  s.height = 288;
  s.colour_by_scalar = true;
  s.title = "golden";
  expect_golden("movie_frame", render_movie_frame(canvas(), bed.view(1.2345, 0.35), s, &u));
}

// The frame a movie with an underlay makes: the bed framed (15 host diameters high, the camera on the pair),
// hosts translucent and outlined over the frame's own phase slice of ΔK₂ (relative to the left intruder), the
// shock front of that slice, a colour bar with units whose high end saturates, and the statistics' note.
TEST(GoldenMovie, FrameWithThePhaseMapAndTheShockFront) {
  const SyntheticBed bed = synthetic_bed();
  const int k = 7;
  Underlay u;
  u.field = &fields().require("dk2_b3", "test");
  u.style.colormap = ColormapId::coolwarm;
  u.style.limits = {-0.3, 0.3};
  u.saturated_hi = true;
  u.follow_intruder = true;
  u.x_origin = bed.x[0];
  u.slice = k;
  u.shock_z = series(fields().require("shock_z", "test"))[k];
  u.label = "ΔK₂ [µJ per pixel]";
  u.note = "statistics of 750 cycles";
  MovieStyle s;
  s.width = 512;
  s.height = 288;
  s.z_lo = -3e-3;
  s.z_hi = 0.029;
  s.host_alpha = 0.15f;
  s.scale_bar_m = 5e-3;
  s.title = "golden";
  const double camera = bed.x[0] + 0.5 * (bed.x[1] - bed.x[0]);
  expect_golden("movie_frame_map",
                render_movie_frame(canvas(), bed.view(k / 600.0, k / 20.0), s, &u, camera));
}

TEST(GoldenMovie, FrameWithPhaseBarBySpecies) {
  const SyntheticBed bed = synthetic_bed();
  MovieStyle s;
  s.width = 512;
  s.height = 288;
  s.dial = false;
  expect_golden("movie_frame_bar", render_movie_frame(canvas(), bed.view(0.5, 0.8), s));
}

// The companion panels (issue 28 §3): the halo's profile beside one intruder, both sides, and the pair's
// separation time against a uniform pair, laid out as the force figure.
TEST(GoldenFigure, HaloProfileBothSidesWithContactDistance) {
  const FieldSet one =
      with_stats(FieldSet(synthetic_halo_fields(), "synthetic-one"), vb::test::golden_statistics(15, 1));
  PanelFigureOptions o;
  o.width = 512;
  o.height = 340;
  expect_golden("figure_halo_profile", render_halo_profile_figure(canvas(), one, o));
}

TEST(GoldenFigure, SeparationTimeAgainstAUniformPair) {
  const FieldSet two =
      with_stats(FieldSet(synthetic_pair_fields(), "synthetic-two"), vb::test::golden_statistics(15, 1));
  PanelFigureOptions o;
  o.width = 512;
  o.height = 340;
  expect_golden("figure_separation", render_separation_figure(canvas(), two, o));
}

namespace {
std::string panel_error(const FieldSet& fs, bool halo) {
  try {
    PanelFigureOptions o;
    halo ? render_halo_profile_figure(canvas(), fs, o) : render_separation_figure(canvas(), fs, o);
  } catch (const vb::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// A run without the panel's field, or of the other intruder count, is refused with one message naming what
// is missing; separation_hist serves where separation_time is missing.
TEST(FigurePanels, RunWithoutTheFieldIsRefusedWithOneClearError) {
  const std::string halo = panel_error(fields(), true);
  EXPECT_NE(halo.find("no field 'dband1_rel_mean' in synthetic/fields (needed for the halo profile"),
            std::string::npos)
      << halo;
  const std::string sep = panel_error(FieldSet(synthetic_halo_fields(), "one"), false);
  EXPECT_NE(sep.find("no field 'separation_time' in one/fields (needed for the separation figure"),
            std::string::npos)
      << sep;
  const std::string count = panel_error(FieldSet(synthetic_pair_fields(), "two"), true);
  EXPECT_NE(count.find("no field 'dband1_rel_mean'"), std::string::npos) << count;
  std::vector<vb::Field> wrong = synthetic_halo_fields();
  for (vb::Field& f : wrong) f.attrs["intruders"] = 2;
  const std::string c2 = panel_error(FieldSet(wrong, "two"), true);
  EXPECT_NE(c2.find("measured around 1 intruder, but two is a run of 2: draw it from a run with "
                    "intruders.count = 1"),
            std::string::npos)
      << c2;
  std::vector<vb::Field> hist_only = synthetic_pair_fields();
  hist_only.erase(hist_only.begin());  // separation_time
  EXPECT_EQ(panel_error(FieldSet(hist_only, "hist"), false), "");
}

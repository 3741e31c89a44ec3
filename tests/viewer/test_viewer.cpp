// The viewer without a transport: view.toml round trip and errors, input parsing, scripted ImGui input
// (a recorded event sequence) changing the view, the frame against a golden image, and the saved view
// replaying to identical pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "golden.hpp"
#include "render/figure.hpp"
#include "synthetic/synthetic.hpp"
#include "viewer/input.hpp"
#include "viewer/view_state.hpp"
#include "viewer/viewer.hpp"

using namespace vb;
using namespace vb::viewer;

namespace {

std::shared_ptr<const render::FieldSet> synthetic_set() {
  static auto fs = std::make_shared<const render::FieldSet>(synthetic::synthetic_fields(0.9), "synthetic");
  return fs;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string out_dir(const std::string& name) {
  const std::string d = std::string(VB_OUTPUT_DIR) + "/viewer/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

ViewState small_view() {
  ViewState v;
  v.width = 512;
  v.height = 400;
  return v;
}

// The centre of a control of the panel, from the viewer's state.
std::pair<float, float> centre_of(const Viewer& v, const std::string& widget) {
  const auto w = v.state_json()["widgets"];
  if (!w.contains(widget)) throw std::runtime_error("no widget " + widget + " in the panel");
  const auto r = w[widget];
  return {r[0].get<float>() + 0.5f * r[2].get<float>(), r[1].get<float>() + 0.5f * r[3].get<float>()};
}

nlohmann::json click(float x, float y) {
  return nlohmann::json::array({{{"type", "move"}, {"x", x}, {"y", y}},
                                {{"type", "down"}, {"x", x}, {"y", y}, {"button", 0}},
                                {{"type", "up"}, {"x", x}, {"y", y}, {"button", 0}}});
}

}  // namespace

TEST(ViewToml, RoundTripsEveryKey) {
  ViewState v;
  v.quantity = "dk";
  v.intruders = 2;
  v.bin = 4;
  v.slice = 7;
  v.colormap = "gray";
  v.auto_limits = false;
  v.limit_lo = -0.25;
  v.limit_hi = 0.125;
  v.smooth = true;
  v.show_arrows = false;
  v.camera_x = 0.0123456789012345;
  v.camera_z = -0.001;
  v.camera_width = 0.05;
  v.width = 640;
  v.height = 480;
  EXPECT_EQ(view_from_toml(view_to_toml(v), "t"), v);
}

TEST(ViewToml, RefusesBadInputWithTheKeyNamed) {
  auto msg = [](const std::string& text) {
    try {
      view_from_toml(text, "v.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(msg("[field]\nquantiy = \"dn\"\n").find("unknown key field.quantiy"), std::string::npos);
  EXPECT_NE(msg("[camra]\nx = 1\n").find("unknown section [camra]"), std::string::npos);
  EXPECT_NE(msg("[field]\nquantity = \"q\"\n").find("field.quantity"), std::string::npos);
  EXPECT_NE(msg("[field]\nslice = \"4\"\n").find("field.slice must be an integer"), std::string::npos);
  EXPECT_NE(msg("[color]\nauto_limits = false\nlo = 1\nhi = 0\n").find("color.hi"), std::string::npos);
  EXPECT_NE(msg("[color]\nlo = nan\n").find("color.lo must be a finite number"), std::string::npos);
  EXPECT_NE(msg("[image]\nwidth = 100000\n").find("image.width"), std::string::npos);
  EXPECT_NE(msg("[color]\nmap = \"jet\"\n").find("jet"), std::string::npos);
  EXPECT_NE(msg("[field\n").find("not valid TOML"), std::string::npos);
}

TEST(Input, ParsesAndRefusesWithTheEventNamed) {
  const auto ev = parse_events_text(
      R"({"events": [{"type": "move", "x": 10, "y": 5000}, {"type": "key_down", "key": "ArrowLeft", "ctrl": true}]})",
      100, 80);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].y, 79);  // clamped to the frame
  EXPECT_TRUE(ev[1].ctrl);
  auto msg = [](const std::string& text) {
    try {
      parse_events_text(text, 100, 80);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(msg("[{\"type\": \"jump\"}]").find("event 0: unknown type"), std::string::npos);
  EXPECT_NE(msg("[{\"type\": \"move\", \"x\": 1}]").find("lacks \"y\""), std::string::npos);
  EXPECT_NE(msg("[{\"type\": \"down\", \"x\": 1, \"y\": 1, \"button\": 9}]").find("button"),
            std::string::npos);
  EXPECT_NE(msg("{\"events\": 3}").find("array of events"), std::string::npos);
  EXPECT_NE(msg("[1, 2").find("not valid JSON"), std::string::npos);
  std::string many = "[";
  for (std::size_t i = 0; i <= kMaxEvents; ++i)
    many += std::string(i ? "," : "") + "{\"type\":\"move\",\"x\":1,\"y\":1}";
  EXPECT_NE(msg(many + "]").find("too many events"), std::string::npos);
}

// A recorded session (tests/data/viewer/script.json): choose ΔK, click the phase slider at slice 3, step to
// slice 4 with the arrow key, drag the map, zoom with the wheel. VB_REGENERATE=1 records it anew from the
// panel's layout (after a deliberate change of the panel).
TEST(ViewerScript, RecordedInputSelectsSliceAndFieldAndMovesTheCamera) {
  render::Canvas& c = vb::test::canvas();
  const std::string dir = out_dir("script");
  Viewer v(c, small_view(), dir, "synthetic run");
  v.set_fields(synthetic_set());
  v.frame();
  const std::string script = std::string(VB_TEST_DATA) + "/viewer/script.json";
  if (vb::test::regenerate()) {
    nlohmann::json ev = nlohmann::json::array();
    auto add = [&](const nlohmann::json& a) {
      for (const auto& e : a) ev.push_back(e);
    };
    const auto [qx, qy] = centre_of(v, "quantity_dk");
    add(click(qx, qy));
    // Slice 3 of 20 on the slider: ImGui 1.86 maps the grab's travel (the frame less 2 px of padding a side
    // and one grab of width/20) linearly onto 0…19.
    const auto r = v.state_json()["widgets"]["slice_frame"];
    const float travel = r[2].get<float>() - 4, grab = travel / 20;
    const float x3 = r[0].get<float>() + 2 + 0.5f * grab + (travel - grab) * 3.0f / 19;
    add(click(x3, r[1].get<float>() + 0.5f * r[3].get<float>()));
    add({{{"type", "move"}, {"x", 400}, {"y", 200}}});
    add({{{"type", "key_down"}, {"key", "ArrowRight"}}, {{"type", "key_up"}, {"key", "ArrowRight"}}});
    // The drag and the zoom keep the intruder and its halo (near x = 370, y = 215 px) in view.
    add({{{"type", "down"}, {"x", 400}, {"y", 200}, {"button", 0}},
         {{"type", "move"}, {"x", 420}, {"y", 210}},
         {{"type", "move"}, {"x", 440}, {"y", 220}},
         {{"type", "up"}, {"x", 440}, {"y", 220}, {"button", 0}}});
    add({{{"type", "wheel"}, {"x", 400}, {"y", 230}, {"dy", 2}}});
    std::ofstream(script) << ev.dump(1) << "\n";
    std::printf("recorded %s\n", script.c_str());  // and goes on: its golden image is rewritten below
  }
  const std::vector<InputEvent> events = parse_events_text(read_text(script), 512, 400);
  const ViewState before = v.state();
  v.apply(events);
  const ViewState& after = v.state();
  EXPECT_EQ(after.quantity, "dk") << "the ΔK radio button was not clicked: has the panel's layout changed? "
                                     "VB_REGENERATE=1 records the script anew";
  EXPECT_EQ(after.slice, 4) << "slider to 3, then → to 4";
  ASSERT_GT(after.camera_width, 0) << "the drag resolves the fitted camera";
  // Dragged 40 px right and 20 px down: the world moved with the pointer, then zoomed 0.85² about it.
  EXPECT_LT(after.camera_width, 0.8 * 1.04 * 0.2);
  EXPECT_NE(after.camera_x, before.camera_x);
  vb::test::expect_golden("viewer_script", v.frame());
}

TEST(ViewerScript, SavedViewReplaysToTheSamePixelsOutsideThePanel) {
  render::Canvas& c = vb::test::canvas();
  const std::string dir = out_dir("replay");
  Viewer v(c, small_view(), dir, "synthetic run");
  v.set_fields(synthetic_set());
  v.frame();
  const auto [bx, by] = centre_of(v, "quantity_n");
  auto e = click(bx, by);
  const auto [sx, sy] = centre_of(v, "save_view");
  for (const auto& x : click(sx, sy)) e.push_back(x);
  v.apply(parse_events(e, 512, 400));
  ASSERT_TRUE(std::filesystem::exists(dir + "/view.toml")) << v.message();
  const ViewState saved = read_view(dir + "/view.toml");
  EXPECT_EQ(saved.quantity, "n");
  EXPECT_EQ(saved, v.state());

  // The view drawn from the file right of the panel's column is what the viewer showed beside its panel,
  // pixel for pixel; the panel is docked in that column, never over the map.
  const io::Image shown = v.frame();
  const render::Rect panel = v.panel_rect();
  EXPECT_EQ(panel.x, 0);
  EXPECT_EQ(panel.w, panel_column(shown.width));
  EXPECT_LE(panel.right(), map_rect(shown.width, shown.height, panel_column(shown.width)).x);
  const io::Image batch = render_view(c, *synthetic_set(), saved, nullptr, "", panel_column(shown.width));
  ASSERT_EQ(batch.width, shown.width);
  ASSERT_EQ(batch.height, shown.height);
  long differing = 0;
  for (int y = 0; y < shown.height; ++y)
    for (int x = 0; x < shown.width; ++x) {
      if (x >= panel.x - 1 && x <= panel.right() + 1 && y >= panel.y - 1 && y <= panel.bottom() + 1) continue;
      if (!std::equal(shown.at(x, y), shown.at(x, y) + 3, batch.at(x, y))) ++differing;
    }
  EXPECT_EQ(differing, 0);
  // And the panel's Export figure writes the view alone, what `vibrobed render --view` gives for the file.
  const std::string png = v.export_figure();
  const io::Image exported = io::read_png(png);
  Viewer replay(c, saved, dir, "synthetic run");
  replay.set_fields(synthetic_set());
  EXPECT_EQ(exported.pixels, io::with_channels(replay.view_image(), exported.channels).pixels);
}

TEST(ViewerScript, ExportFramesWritesEverySlice) {
  render::Canvas& c = vb::test::canvas();
  const std::string dir = out_dir("frames");
  ViewState s = small_view();
  s.width = 256;
  s.height = 200;
  Viewer v(c, s, dir, "synthetic run");
  v.set_fields(synthetic_set());
  const auto files = v.export_frames();
  EXPECT_EQ(files.size(), 20u);
  for (const auto& f : files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
}

// The automatic colour limit is the figures' rule over every phase slice (render::shown_values: the pixels
// the intruders occupy left out), so stepping or playing the slices keeps the colour bar fixed; a limit the
// user set still wins.
TEST(ViewerLimits, AutomaticLimitIsTheFiguresRuleOverEverySlice) {
  render::Canvas& c = vb::test::canvas();
  const auto fs = synthetic_set();
  Viewer v(c, small_view(), out_dir("limits"), "synthetic run");
  v.set_fields(fs);
  const Field& f = *fs->find(v.state().field_name());
  const int slices = static_cast<int>(f.axes[0].size());
  const render::View w =
      camera_window(f, v.state(), map_rect(v.state().width, v.state().height, panel_column(v.state().width)));
  // Two slices whose own limits differ: the per-slice rule would change the colour bar between them.
  auto own = [&](int k) {
    return render::symmetric_limits(render::shown_values(*fs, f, {k}, w.x0, w.x1, w.z0, w.z1));
  };
  int a = 0, b = -1;
  for (int k = 1; k < slices && b < 0; ++k)
    if (own(k).hi != own(a).hi) b = k;
  ASSERT_GE(b, 0) << "the synthetic field's slices all have the same limit: the test shows nothing";
  std::vector<int> all(slices);
  for (int k = 0; k < slices; ++k) all[k] = k;
  const render::Limits rule =
      render::symmetric_limits(render::shown_values(*fs, f, all, w.x0, w.x1, w.z0, w.z1));
  for (int k : {a, b}) {
    v.state().slice = k;
    v.frame();
    const auto lim = v.state_json()["limits"];
    EXPECT_DOUBLE_EQ(lim[0].get<double>(), rule.lo) << "slice " << k << " of " << f.name;
    EXPECT_DOUBLE_EQ(lim[1].get<double>(), rule.hi) << "slice " << k << " of " << f.name;
  }
  v.state().auto_limits = false;
  v.state().limit_lo = -0.25;
  v.state().limit_hi = 0.5;
  v.frame();
  EXPECT_EQ(v.state_json()["limits"], nlohmann::json::array({-0.25, 0.5}));
}

// The probe under a pixel centre of the synthetic map: that pixel's value and error, the pointer's x and z in
// the field's axes, the slice; not over the map outside it or over the panel.
TEST(ViewerProbe, APixelOfTheMapGivesItsValueErrorAndPosition) {
  render::Canvas& c = vb::test::canvas();
  const auto fs = synthetic_set();
  Viewer v(c, small_view(), out_dir("probe"), "synthetic run");
  v.set_fields(fs);
  v.state().slice = 5;
  v.frame();
  const Field& f = *fs->find(v.state().field_name());
  ASSERT_EQ(f.error.size(), f.value.size()) << "the synthetic map has no errors";
  const render::Rect mr = map_rect(v.state().width, v.state().height, panel_column(v.state().width));
  const render::View w = camera_window(f, v.state(), mr);
  const auto& zc = f.axes[1].coords;
  const auto& xc = f.axes[2].coords;
  const std::size_t ix = xc.size() * 4 / 5, iz = zc.size() / 2;
  const double px = mr.x + (xc[ix] - w.x0) / (w.x1 - w.x0) * mr.w;
  const double py = mr.y + (w.z1 - zc[iz]) / (w.z1 - w.z0) * mr.h;
  const render::Rect pr = v.panel_rect();
  ASSERT_FALSE(px >= pr.x && px < pr.right() && py >= pr.y && py < pr.bottom()) << "under the panel";
  const Probe p = v.probe(px, py);
  ASSERT_TRUE(p.over_map);
  EXPECT_EQ(p.ix, static_cast<int>(ix));
  EXPECT_EQ(p.iz, static_cast<int>(iz));
  const std::size_t o = f.offset({5, iz, ix});
  EXPECT_EQ(p.value, f.value[o]);
  EXPECT_EQ(p.error, f.error[o]);
  EXPECT_NE(p.value, f.value[f.offset({6, iz, ix})]) << "the probe must read the shown slice";
  EXPECT_EQ(p.slice, 5);
  EXPECT_EQ(p.field, f.name);
  EXPECT_NEAR(p.x, xc[ix], 1e-9);
  EXPECT_NEAR(p.z, zc[iz], 1e-9);
  const nlohmann::json j = probe_json(p);
  EXPECT_NEAR(j["x_mm"].get<double>(), xc[ix] * 1e3, 1e-6);
  EXPECT_NEAR(j["z_mm"].get<double>(), zc[iz] * 1e3, 1e-6);
  EXPECT_EQ(j["value"].get<double>(), f.value[o]);
  EXPECT_EQ(j["error"].get<double>(), f.error[o]);
  EXPECT_EQ(j["occupied"].get<bool>(), render::occupied_pixels(*fs, f, 5)[iz * xc.size() + ix] != 0);
  // Over a pixel the intruder occupies (the view's probe, the panel aside): occupied, as the figures mask it.
  const std::vector<char> mask = render::occupied_pixels(*fs, f, 5);
  Probe on;
  for (std::size_t i = 0; i < mask.size() && !on.over_map; ++i) {
    if (!mask[i]) continue;
    const double qx = mr.x + (xc[i % xc.size()] - w.x0) / (w.x1 - w.x0) * mr.w;
    const double qy = mr.y + (w.z1 - zc[i / xc.size()]) / (w.z1 - w.z0) * mr.h;
    on = probe_view(*fs, v.state(), qx, qy, panel_column(v.state().width));
  }
  ASSERT_TRUE(on.over_map) << "no masked pixel of the synthetic intruder is in view: " << f.name << ", "
                           << std::count(mask.begin(), mask.end(), 1) << " masked, window x " << w.x0 << " … "
                           << w.x1 << ", z " << w.z0 << " … " << w.z1;
  EXPECT_TRUE(on.occupied) << "pixel " << on.ix << ", " << on.iz;
  EXPECT_TRUE(probe_json(on)["occupied"].get<bool>());
  EXPECT_FALSE(v.probe(px, 2).over_map) << "the title line";
  EXPECT_FALSE(v.probe(pr.x + 4, pr.y + 4).over_map) << "the panel";
}

// The map's axes are ticked in mm in the field's own axes, as the figures', and follow the camera.
TEST(ViewerAxes, TicksInMillimetresSpanTheCameraWindow) {
  render::Canvas& c = vb::test::canvas();
  const auto fs = synthetic_set();
  Viewer v(c, small_view(), out_dir("axes"), "synthetic run");
  v.set_fields(fs);
  const Field& f = *fs->find(v.state().field_name());
  const render::Rect mr = map_rect(v.state().width, v.state().height, panel_column(v.state().width));
  auto check = [&](std::size_t nx, std::size_t nz) {
    v.frame();
    const auto t = v.state_json()["ticks_mm"];
    const render::View w = camera_window(f, v.state(), mr);
    ASSERT_GE(t["x"].size(), nx);
    ASSERT_GE(t["z"].size(), nz);
    for (const auto& x : t["x"]) {
      EXPECT_GE(x.get<double>(), w.x0 * 1e3 - 1e-9);
      EXPECT_LE(x.get<double>(), w.x1 * 1e3 + 1e-9);
    }
    for (const auto& z : t["z"]) {
      EXPECT_GE(z.get<double>(), w.z0 * 1e3 - 1e-9);
      EXPECT_LE(z.get<double>(), w.z1 * 1e3 + 1e-9);
    }
  };
  check(3, 2);
  v.state().camera_x = 0.01;
  v.state().camera_z = 0.02;
  v.state().camera_width = 0.02;
  check(3, 2);
  EXPECT_GE(v.state_json()["ticks_mm"]["x"][0].get<double>(), 0.0) << "zoomed to x = 0–20 mm";
}

// A view written as an address's query and read back is the same view (camera to 1e-6 of a mm); keys the
// query does not name keep their value; a new field without a camera refits it.
TEST(ViewerUrl, QueryRoundTripsTheView) {
  const auto fs = synthetic_set();
  UrlView u;
  u.view.quantity = "dk";
  u.view.intruders = 2;
  u.view.bin = 3;
  u.view.slice = 7;
  u.view.camera_x = 0.0123456;
  u.view.camera_z = -0.004;
  u.view.camera_width = 0.05;
  u.view.colormap = "viridis";
  u.view.auto_limits = false;
  u.view.limit_lo = -0.25;
  u.view.limit_hi = 0.75;
  u.view.smooth = true;
  u.panel = false;
  u.plot = true;
  ASSERT_TRUE(fs->find(u.view.field_name())) << u.view.field_name();
  const std::string q = view_query(u);
  EXPECT_EQ(q,
            "field=dk2_b3&slice=7&x=12.3456&z=-4&w=50&cmap=viridis&lo=-0.25&hi=0.75&smooth=1&panel=0&plot=1");
  QueryPairs pairs;
  for (std::size_t a = 0; a < q.size();) {
    const std::size_t amp = std::min(q.find('&', a), q.size()), eq = q.find('=', a);
    pairs.emplace_back(q.substr(a, eq - a), q.substr(eq + 1, amp - eq - 1));
    a = amp + 1;
  }
  UrlView back;
  apply_view_query(back, pairs, fs.get());
  EXPECT_NEAR(back.view.camera_x, u.view.camera_x, 1e-9);
  EXPECT_NEAR(back.view.camera_z, u.view.camera_z, 1e-9);
  back.view.camera_x = u.view.camera_x;
  back.view.camera_z = u.view.camera_z;
  EXPECT_EQ(back.view, u.view);
  EXPECT_EQ(back.panel, u.panel);
  EXPECT_EQ(back.plot, u.plot);
  apply_view_query(back, {{"field", "n0"}}, fs.get());
  EXPECT_EQ(back.view.field_name(), "n0");
  EXPECT_EQ(back.view.camera_width, 0) << "a new field without a camera fits it";
  EXPECT_TRUE(back.view.auto_limits) << "a new field without lo and hi has automatic limits";
  EXPECT_EQ(back.view.slice, 7);
  EXPECT_THROW(apply_view_query(back, {{"field", "n0"}, {"w", "-1"}}, fs.get()), Error);
  EXPECT_THROW(apply_view_query(back, {{"cmap", "jet"}}, fs.get()), Error);
  EXPECT_EQ(base64({'M', 'a', 'n'}), "TWFu");
  EXPECT_EQ(base64({'M', 'a'}), "TWE=");
  EXPECT_EQ(base64({'M'}), "TQ==");
}

// The plot pane: in the two-intruder frame F_MD and F_EOS through the cycle at the view's separation bin,
// every slice a point, the view's slice marked; else the map's profile; toggled by the panel's checkbox and
// drawn only inside the panel's column.
TEST(ViewerPlot, ThePaneShowsThePairForceThroughTheCycleInThePanelColumn) {
  render::Canvas& c = vb::test::canvas();
  const auto fs = synthetic_set();
  Viewer v(c, small_view(), out_dir("plot"), "synthetic run");
  v.set_fields(fs);
  v.frame();
  EXPECT_EQ(v.state_json()["plot"]["points"], 0);
  const auto [px, py] = centre_of(v, "plot");
  v.apply(parse_events(click(px, py), 512, 400));
  ASSERT_TRUE(v.plot_on()) << "the line plot checkbox did not switch the pane on";
  v.state().intruders = 2;
  v.state().bin = 3;
  v.state().slice = 6;
  const io::Image with = v.frame();
  const auto p = v.state_json()["plot"];
  EXPECT_EQ(p["fields"], "force_md, force_eos");
  EXPECT_EQ(p["bin"], 3);
  EXPECT_EQ(p["slice"], 6);
  EXPECT_EQ(p["points"], 20);
  // The pane's pixels changed, and only inside the column's lower part: the map right of it is the view's.
  const float column = panel_column(512);
  long inside = 0, outside = 0;
  v.set_plot(false);
  const io::Image off = v.frame();
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x) {
      if (std::equal(with.at(x, y), with.at(x, y) + 3, off.at(x, y))) continue;
      (x < column ? inside : outside)++;
    }
  EXPECT_GT(inside, 500) << "the pane drew almost nothing";
  EXPECT_EQ(outside, 0) << "the pane reached past the panel's column";

  // In the one-intruder frame: the map's profile along x at the intruder's height, one point per pixel of
  // the row (100) less those the intruder occupies.
  v.set_plot(true);
  v.state().intruders = 1;
  v.state().quantity = "dn";
  v.frame();
  const auto q = v.state_json()["plot"];
  EXPECT_EQ(q["fields"], "dn1");
  EXPECT_EQ(q["bin"], -1);
  EXPECT_EQ(q["slice"], 6);
  EXPECT_GE(q["points"].get<int>(), 90);
  EXPECT_LT(q["points"].get<int>(), 100) << "the occupied pixels must be left out";
}

// The shock arrow points at the field's right edge from inside the map, not from the empty margin of a
// zoomed-out camera: with the camera showing twice the field's width, its dark pixels lie left of the field's
// edge (the error bar's cap may reach 3 px past it), none in the margin beyond.
TEST(ViewerArrow, TheShockArrowPointsAtTheFieldsEdgeFromInsideTheMap) {
  render::Canvas& c = vb::test::canvas();
  const auto fs = synthetic_set();
  Viewer v(c, small_view(), out_dir("arrow"), "synthetic run");
  v.set_fields(fs);
  const Field& f = *fs->find(v.state().field_name());
  double z = NAN, err = 0;
  int k = 0;
  while (k < 20 && !render::shock_shown(*fs, k, &z, &err)) ++k;
  ASSERT_LT(k, 20) << "the synthetic run has no shock front to mark";
  const render::Grid g = render::map_grid(f, 0);
  v.state().slice = k;
  v.state().camera_x = 0.5 * (g.x0 + g.x1);
  v.state().camera_z = z;
  v.state().camera_width = 2 * (g.x1 - g.x0);
  const io::Image img = v.frame();
  const render::Rect mr = map_rect(img.width, img.height, panel_column(img.width));
  const render::View w = camera_window(f, v.state(), mr);
  const float edge = w.to_px_x(g.x1), y = w.to_px_y(z);
  ASSERT_LT(edge, mr.right() - 40) << "the camera does not leave a margin right of the field";
  auto dark = [&](float x0, float x1) {
    long n = 0;
    for (int py = static_cast<int>(y) - 8; py <= static_cast<int>(y) + 8; ++py)
      for (int px = static_cast<int>(x0); px < static_cast<int>(x1); ++px) {
        const unsigned char* p = img.at(px, py);
        if (p[0] < 80 && p[1] < 80 && p[2] < 80) ++n;
      }
    return n;
  };
  EXPECT_GT(dark(edge - 30, edge), 20) << "no arrow left of the field's edge";
  EXPECT_EQ(dark(edge + 4, mr.right()), 0) << "the arrow is drawn in the margin beyond the field";
}

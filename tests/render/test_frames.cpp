// The movie frame sink: numbering from 0, even sizes, atomic files, resume skips existing frames, the encoder
// thread's output equals a direct render, the ffmpeg fallback command and its crf, frames deleted only after
// a made movie (keep_frames = false); the map-only and side-by-side frame layouts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "golden.hpp"
#include "render/field_set.hpp"
#include "render/frame_sink.hpp"
#include "render/movie_frame.hpp"
#include "synthetic/synthetic.hpp"

using namespace vb::render;
using namespace vb::synthetic;
using vb::test::canvas;

namespace {
std::string fresh_dir(const char* name) {
  const std::string d = std::string(VB_OUTPUT_DIR) + "/frames/" + name;
  std::filesystem::remove_all(d);
  return d;
}
}  // namespace

TEST(FrameSink, WritesNumberedFramesAndSkipsThemOnResume) {
  const SyntheticBed bed = synthetic_bed();
  FrameSinkOptions o;
  o.dir = fresh_dir("resume");
  o.style.width = 320;
  o.style.height = 180;
  o.make_movie = false;
  o.queue_depth = 2;
  {
    FrameSink sink(canvas(), o);
    for (int i = 0; i < 5; ++i) sink.push(bed.view(i / 600.0, i / 20.0));
    EXPECT_EQ(sink.finish(), "");
    EXPECT_EQ(sink.written(), 5);
    EXPECT_EQ(sink.skipped(), 0);
  }
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(std::filesystem::exists(o.dir + "/frames/frame_0000" + std::to_string(i) + ".png"));
  EXPECT_FALSE(std::filesystem::exists(o.dir + "/frames/frame_00005.png"));
  const auto stamp = std::filesystem::last_write_time(o.dir + "/frames/frame_00002.png");
  {
    FrameSink sink(canvas(), o);
    for (int i = 0; i < 7; ++i) sink.push(bed.view(i / 600.0, i / 20.0));
    sink.finish();
    EXPECT_EQ(sink.skipped(), 5);
    EXPECT_EQ(sink.written(), 2);
  }
  EXPECT_EQ(std::filesystem::last_write_time(o.dir + "/frames/frame_00002.png"), stamp);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(o.dir + "/frames")) {
    ++files;
    EXPECT_EQ(e.path().extension(), ".png") << "left behind: " << e.path();
  }
  EXPECT_EQ(files, 7);
  // What the encoder thread wrote is exactly what the renderer drew.
  const vb::io::Image direct = render_movie_frame(canvas(), bed.view(6 / 600.0, 6 / 20.0), o.style);
  const vb::io::Image saved = vb::io::read_png(o.dir + "/frames/frame_00006.png");
  EXPECT_EQ(saved.width, 320);
  EXPECT_EQ(saved.pixels, direct.pixels);
}

TEST(FrameSink, RefusesOddSizesAndPrintsTheFfmpegCommand) {
  FrameSinkOptions o;
  o.dir = fresh_dir("odd");
  o.style.width = 321;
  EXPECT_THROW(FrameSink(canvas(), o), vb::Error);
  o.style.width = 320;
  o.style.height = 180;
  o.fps = 24;
  FrameSink sink(canvas(), o);
  const std::string cmd = sink.ffmpeg_line();
  EXPECT_NE(cmd.find("-framerate 24"), std::string::npos) << cmd;
  EXPECT_NE(cmd.find("frame_%05d.png"), std::string::npos) << cmd;
  EXPECT_NE(cmd.find("-c:v libx264 -pix_fmt yuv420p"), std::string::npos) << cmd;
  EXPECT_NE(cmd.find(o.dir + "/movie.mp4"), std::string::npos) << cmd;
  // crf 23 by default (ffmpeg's own; 18 made the demo 8 Mb/s), the option otherwise.
  EXPECT_NE(cmd.find(" -crf 23 "), std::string::npos) << cmd;
  o.crf = 30;
  EXPECT_NE(FrameSink(canvas(), o).ffmpeg_line().find(" -crf 30 "), std::string::npos);
  o.crf = 52;
  EXPECT_THROW(FrameSink(canvas(), o), vb::Error);
}

// keep_frames = false deletes the frames once movie.mp4 is in place, and only then: a sink closed before
// finish() (an interrupted run) keeps them, and a resumed sink skips them and makes the movie.
TEST(FrameSink, DeletesFramesOnlyAfterTheMovieIsMade) {
  const SyntheticBed bed = synthetic_bed();
  FrameSinkOptions o;
  o.dir = fresh_dir("keep_frames");
  o.style.width = 160;
  o.style.height = 90;
  o.keep_frames = false;
  {
    FrameSink sink(canvas(), o);
    for (int i = 0; i < 3; ++i) sink.push(bed.view(i / 600.0, i / 20.0));
    sink.drain();
  }  // interrupted: no finish()
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(std::filesystem::exists(o.dir + "/frames/frame_0000" + std::to_string(i) + ".png"));
  if (find_on_path("ffmpeg").empty())
    GTEST_SKIP() << "ffmpeg is not installed: the deletion after an encode is not tried";
  FrameSink sink(canvas(), o);
  for (int i = 0; i < 6; ++i) sink.push(bed.view(i / 600.0, i / 20.0));
  const std::string movie = sink.finish();
  EXPECT_EQ(sink.skipped(), 3);
  ASSERT_EQ(movie, o.dir + "/movie.mp4");
  EXPECT_GT(std::filesystem::file_size(movie), 0u);
  EXPECT_FALSE(std::filesystem::exists(o.dir + "/frames")) << "the frames were kept";
  EXPECT_FALSE(std::filesystem::exists(o.dir + "/movie.mp4.part"));
}

TEST(FrameSink, EncoderErrorsReachTheCaller) {
  FrameSinkOptions o;
  o.dir = fresh_dir("unwritable");
  o.style.width = 160;
  o.style.height = 90;
  o.make_movie = false;
  FrameSink sink(canvas(), o);
  // Replace the frames folder by a file: every write fails (for root too), on the encoder thread.
  std::filesystem::remove_all(o.dir + "/frames");
  std::FILE* f = std::fopen((o.dir + "/frames").c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  const SyntheticBed bed = synthetic_bed();
  try {
    for (int i = 0; i < 20; ++i) sink.push(bed.view(0, 0));
    sink.finish();
    FAIL() << "frames into an unwritable folder did not fail";
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write"), std::string::npos) << e.what();
  }
}

namespace {

// Pixels of the frame's rectangle [x0, x1) × [y0, y1) that have exactly colour `hex` (opaque).
int pixels_of(const vb::io::Image& img, std::uint32_t hex, int x0, int x1, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = img.at(x, y);
      n += p[0] == (hex >> 16) && p[1] == ((hex >> 8) & 0xff) && p[2] == (hex & 0xff);
    }
  return n;
}

}  // namespace

// movie.layout: map is the underlay alone (no disk anywhere, the map's colours in the bed), side_by_side the
// map on the left exactly as a map-only frame of half the width draws it, and the disks on the right.
TEST(MovieFrame, MapAloneAndSideBySide) {
  const SyntheticBed bed = synthetic_bed();
  const FieldSet fs(synthetic_fields(0.9), "synthetic");
  Underlay u = synthetic_underlay(fs);
  MovieStyle s;
  s.width = 512;
  s.height = 288;
  s.z_lo = -3e-3;
  s.z_hi = 0.029;
  s.title = "layout";
  const double camera = bed.x[0] + 0.5 * (bed.x[1] - bed.x[0]);
  const auto view = bed.view(7 / 600.0, 7 / 20.0);
  const std::uint32_t intruder = 0xd9622b, host = 0x5b84b1;  // movie_frame.cpp's species colours
  const int header = 36;  // 3.2 × the font of a 288 px frame (11 px), rounded; the bed lies below it

  const vb::io::Image particles = render_movie_frame(canvas(), view, s, &u, camera);
  EXPECT_GT(pixels_of(particles, intruder, 0, 512, header, 288), 500);
  EXPECT_GT(pixels_of(particles, host, 0, 512, header, 288), 500);

  s.layout = MovieLayout::map;
  const vb::io::Image map = render_movie_frame(canvas(), view, s, &u, camera);
  EXPECT_EQ(map.width, 512);
  EXPECT_EQ(map.height, 288);
  EXPECT_EQ(pixels_of(map, intruder, 0, 512, header, 288), 0) << "a map-only frame drew the intruders";
  EXPECT_EQ(pixels_of(map, host, 0, 512, header, 288), 0) << "a map-only frame drew the hosts";
  EXPECT_LT(pixels_of(map, 0xffffff, 0, 512, header, 288), 512 * (288 - header) / 2) << "no map drawn";

  s.layout = MovieLayout::side_by_side;
  const vb::io::Image side = render_movie_frame(canvas(), view, s, &u, camera);
  EXPECT_EQ(side.width, 512);
  EXPECT_EQ(side.height, 288);
  EXPECT_EQ(pixels_of(side, intruder, 0, 255, header, 288), 0) << "disks in the map's panel";
  EXPECT_GT(pixels_of(side, intruder, 257, 512, header, 288), 500) << "no intruders in the particles' panel";
  EXPECT_GT(pixels_of(side, host, 257, 512, header, 288), 500) << "hosts are opaque beside the map";
  // The map's panel is the map-only frame of half the width, up to the divider (and a grey level at the end
  // of the floor's anti-aliased line, which stops at 256 px in the narrower frame).
  s.layout = MovieLayout::map;
  s.width = 256;
  const vb::io::Image half = render_movie_frame(canvas(), view, s, &u, camera);
  int differ = 0;
  for (int y = header + 1; y < 288; ++y)
    for (int x = 0; x < 254; ++x)
      for (int c = 0; c < 3; ++c) differ += std::abs(side.at(x, y)[c] - half.at(x, y)[c]) > 2;
  EXPECT_EQ(differ, 0);
}

// The frame's layout is pure (no GL): a framed bed is scaled by its height below the header and centred on
// the camera; side by side, the map's panel is the left half and the bed's the right, the same view in each.
TEST(MovieFrame, LayoutFramesTheBedAroundTheCameraAndSplitsSideBySide) {
  MovieStyle s;
  s.width = 1280;
  s.height = 720;
  s.z_lo = -4e-3;
  s.z_hi = 0.026;  // 30 mm framed
  s.scale_bar_m = 0.005;
  const double box = 0.2;  // m, wider than the framed view
  const MovieFrameLayout l = movie_frame_layout(s, box, 0.05);
  EXPECT_FLOAT_EQ(l.font, 18.0f);  // round(720/40)
  EXPECT_FLOAT_EQ(l.header, std::round(3.2f * 18.0f));
  ASSERT_TRUE(l.framed);
  EXPECT_NEAR(l.ppm, (720 - l.header) / 0.030, 1e-6 * l.ppm);  // float px per m
  const double shown = 1280 / l.ppm;                           // m across the frame
  EXPECT_NEAR(l.bed.x0, 0.05 - 0.5 * shown, 1e-9);
  EXPECT_NEAR(l.bed.x1, 0.05 + 0.5 * shown, 1e-9);
  EXPECT_NEAR(l.bed.z0, -4e-3, 1e-12);
  EXPECT_NEAR(l.bed.z1, 0.026, 1e-6);
  EXPECT_FLOAT_EQ(l.bed.px.y, l.header);
  EXPECT_NEAR(l.scale_bar_px, 0.005 * l.ppm, 1e-3);
  EXPECT_EQ(l.map.px.x, l.bed.px.x);  // one panel: the map is under the disks

  s.layout = MovieLayout::side_by_side;
  const MovieFrameLayout sl = movie_frame_layout(s, box, 0.05);
  EXPECT_FLOAT_EQ(sl.panel_w, 640.0f);
  EXPECT_NEAR(sl.map.px.x, 0.0f, 1e-4);
  EXPECT_NEAR(sl.bed.px.x, 640.0f, 1e-4);
  EXPECT_DOUBLE_EQ(sl.map.x0, sl.bed.x0);
  EXPECT_DOUBLE_EQ(sl.map.x1, sl.bed.x1);

  // Unframed: the whole box across the panel.
  MovieStyle w;
  const MovieFrameLayout wl = movie_frame_layout(w, box, 0.05);
  ASSERT_FALSE(wl.framed);
  EXPECT_NEAR(wl.ppm, 1280 / box, 1e-6 * wl.ppm);
  EXPECT_DOUBLE_EQ(wl.bed.x0, 0.0);
  EXPECT_DOUBLE_EQ(wl.bed.x1, box);
}

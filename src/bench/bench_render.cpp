// `vibrobed bench render`: frames per second of a 1280×720 movie frame of the 1002-disk bed with a field
// underlay and the overlay, rendered alone and written as PNG through the frame sink; and the time to draw a
// five-panel figure. Inputs are synthetic and fixed, so runs compare.
#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench/bench.hpp"
#include "core/clock.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "render/figure.hpp"
#include "render/frame_sink.hpp"
#include "synthetic/synthetic.hpp"
#include "viewer/server.hpp"
#include "viewer/session.hpp"
#include "viewer/viewer.hpp"

namespace vb::bench {
namespace {

using Clock = std::chrono::steady_clock;

// Frame i of the benchmark: 600 samples per simulated second, as in a slow-motion movie.
render::ParticleView frame_view(const synthetic::SyntheticBed& bed, int i) {
  return bed.view(i / 600.0, (i % 20) / 20.0);
}

struct ViewerTimes {
  double fps = 0, live_fps = 0, png_kib = 0, http_ms = 0;
};

// The interactive viewer's frames (input applied, view and panel rendered, PNG-encoded), alone and with a
// live bed's particles, and the round trip of an input event through the HTTP server to the frame that shows
// it.
ViewerTimes bench_viewer(render::Canvas& canvas, const render::FieldSet& fields,
                         const synthetic::SyntheticBed& bed, const RenderOptions& o) {
  ViewerTimes t;
  viewer::ViewState vs;
  vs.quantity = "dk";
  const std::string dir = (std::filesystem::temp_directory_path() / "vibrobed-bench-viewer").string();
  auto fs = std::make_shared<const render::FieldSet>(fields);
  std::size_t bytes = 0;
  auto run = [&](const render::ParticleView* live) {
    viewer::Viewer v(canvas, vs, dir, "bench");
    v.set_fields(fs);
    v.set_particles(live);
    v.frame();
    int n = 0;
    const auto t0 = Clock::now();
    while (o.frames > 0 ? n < o.frames : wall_seconds_since(t0) < o.seconds) {
      viewer::InputEvent move, wheel;
      move.x = wheel.x = 400 + 300 * static_cast<float>(std::sin(0.1 * n));
      move.y = wheel.y = 400;
      wheel.type = viewer::EventType::wheel;
      wheel.dy = 0.05f;
      v.apply({move, wheel});
      bytes += io::encode_png(v.frame(), io::PngOptions::movie()).size();
      ++n;
    }
    return std::pair{n / wall_seconds_since(t0), n};
  };
  const auto [fps, n1] = run(nullptr);
  t.fps = fps;
  t.png_kib = bytes / 1024.0 / n1;
  const render::ParticleView pv = frame_view(bed, 0);
  t.live_fps = run(&pv).first;

  // HTTP round trip, on a session of its own (its own render thread and context).
  render::FieldSet copy = fields;
  struct Fixed : viewer::Source {
    std::shared_ptr<const render::FieldSet> f;
    std::string label() const override { return "bench"; }
    std::string dir() const override { return dir_; }
    std::shared_ptr<const render::FieldSet> fields(std::uint64_t* v) override {
      *v = 1;
      return f;
    }
    std::string dir_;
  };
  auto src = std::make_unique<Fixed>();
  src->f = fs;
  src->dir_ = dir;
  viewer::Session session(std::move(src), vs);
  session.start();
  viewer::ServerOptions so;
  so.port = 0;
  viewer::Server server(session, so);
  const int port = server.bind();
  std::thread th([&] { server.run(); });
  httplib::Client c("127.0.0.1", port);
  std::vector<double> ms;
  const auto t0 = Clock::now();
  while (ms.size() < 200 && (ms.size() < 5 || wall_seconds_since(t0) < o.seconds)) {
    const auto a = Clock::now();
    auto r = c.Post("/api/input",
                    R"([{"type":"key_down","key":"ArrowRight"},{"type":"key_up","key":"ArrowRight"}])",
                    "application/json");
    if (!r || r->status != 200) break;
    const std::uint64_t ticket = nlohmann::json::parse(r->body)["ticket"];
    std::uint64_t seq = 0, got = 0;
    while (got < ticket) {
      auto f = c.Get(("/api/frame?after=" + std::to_string(seq) + "&wait=5000").c_str());
      if (!f || f->status != 200) break;
      seq = std::stoull(f->get_header_value("X-Frame-Seq"));
      got = std::stoull(f->get_header_value("X-Input-Ticket"));
    }
    ms.push_back(wall_seconds_since(a) * 1e3);
  }
  server.stop();
  th.join();
  session.stop();
  std::filesystem::remove_all(dir);
  if (!ms.empty()) {
    std::sort(ms.begin(), ms.end());
    t.http_ms = ms[ms.size() / 2];
  }
  return t;
}

struct PngTimes {
  int frames = 0;
  double fps = 0;
  std::uintmax_t bytes = 0;
};

// Frames written as PNG through the movie's frame sink (into o.dir/frames, or a temporary folder removed
// after), for the budget of frames or seconds.
PngTimes png_throughput(render::Canvas& canvas, const synthetic::SyntheticBed& bed,
                        const render::MovieStyle& style, const render::Underlay& under,
                        const RenderOptions& o, const std::function<bool(int, double)>& budget) {
  const bool temp = o.dir.empty();
  const std::string dir =
      temp
          ? (std::filesystem::temp_directory_path() / ("vibrobed-bench-render-" + std::to_string(::getpid())))
                .string()
          : o.dir;
  std::filesystem::remove_all(dir + "/frames");
  PngTimes t;
  {
    render::FrameSinkOptions so;
    so.dir = dir;
    so.style = style;
    so.make_movie = false;
    so.encoders = o.encoders;
    render::FrameSink sink(canvas, so);
    const auto t0 = Clock::now();
    while (budget(t.frames, wall_seconds_since(t0))) sink.push(frame_view(bed, t.frames++), &under);
    sink.finish();
    t.fps = t.frames / wall_seconds_since(t0);
    for (const auto& e : std::filesystem::directory_iterator(dir + "/frames")) t.bytes += e.file_size();
  }
  if (temp) std::filesystem::remove_all(dir);
  return t;
}

struct FigureTimes {
  io::Image figure;
  double ms = 0, png_ms = 0;  // to render the five-panel dk1 figure; to encode it as PNG
};

FigureTimes figure_times(render::Canvas& canvas, const render::FieldSet& fields) {
  render::MapFigureOptions mo;
  mo.field = "dk1";
  render::render_map_figure(canvas, fields, mo);
  const int reps = 3;
  FigureTimes t;
  auto t0 = Clock::now();
  for (int i = 0; i < reps; ++i) t.figure = render::render_map_figure(canvas, fields, mo);
  t.ms = wall_seconds_since(t0) / reps * 1e3;
  t0 = Clock::now();
  for (int i = 0; i < reps; ++i) io::encode_png(t.figure);
  t.png_ms = wall_seconds_since(t0) / reps * 1e3;
  return t;
}

}  // namespace

int bench_render(const RenderOptions& o) {
  if (o.frames < 0 || !(o.seconds > 0) || o.encoders < 1)
    throw Error("--frames must be ≥ 0, --seconds > 0 and --encoders ≥ 1");
  render::Canvas canvas;
  const synthetic::SyntheticBed bed = synthetic::synthetic_bed();
  const render::FieldSet fields(synthetic::synthetic_fields(), "synthetic");
  const render::Underlay under = synthetic::synthetic_underlay(fields);
  render::MovieStyle style;
  style.title = "bench";

  for (int i = 0; i < 3; ++i) render::render_movie_frame(canvas, frame_view(bed, i), style, &under);
  auto budget = [&](int done, double el) { return o.frames > 0 ? done < o.frames : el < o.seconds; };

  int n_render = 0;
  const auto t0 = Clock::now();
  while (budget(n_render, wall_seconds_since(t0)))
    render::render_movie_frame(canvas, frame_view(bed, n_render++), style, &under);
  const double render_fps = n_render / wall_seconds_since(t0);
  const PngTimes png = png_throughput(canvas, bed, style, under, o, budget);
  const FigureTimes fig = figure_times(canvas, fields);
  const ViewerTimes vt = bench_viewer(canvas, fields, bed, o);

  const char* lp = std::getenv("LP_NUM_THREADS");
  nlohmann::json j = {{"benchmark", "render"},
                      {"render_fps", render_fps},
                      {"png_fps", png.fps},
                      {"figure_ms", fig.ms},
                      {"figure_png_ms", fig.png_ms},
                      {"viewer_fps", vt.fps},
                      {"viewer_live_fps", vt.live_fps},
                      {"viewer_png_kib", vt.png_kib},
                      {"viewer_http_latency_ms", vt.http_ms},
                      {"target_render_fps", 60},
                      {"target_png_fps", 30},
                      {"frames_render", n_render},
                      {"frames_png", png.frames},
                      {"png_kib_per_frame", png.frames ? png.bytes / 1024.0 / png.frames : 0.0},
                      {"settings",
                       {{"width", style.width},
                        {"height", style.height},
                        {"disks", bed.x.size()},
                        {"underlay", "n0 map 100×30, viridis, alpha 0.85"},
                        {"overlay", "header: time, cycle, phase dial, scale bar, colorbar (ImGui)"},
                        {"png", "zlib level 1, no filter, RGB, fsync per frame"},
                        {"encoder_threads", o.encoders},
                        {"queue_depth", render::FrameSinkOptions{}.queue_depth},
                        {"figure", "dk1, five panels, 1500 px wide"},
                        {"viewer",
                         "1280×800 view of dk1 with the ImGui panel, PNG level 1; live: + 1002 disks; "
                         "HTTP: ArrowRight posted to /api/input until the frame with its ticket arrives"},
                        {"renderer", canvas.gl().renderer()},
                        {"gl_version", canvas.gl().version()},
                        {"lp_num_threads", lp ? lp : "unset (llvmpipe uses one thread per core)"},
                        {"cores", std::thread::hardware_concurrency()}}}};
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("bench render (%d×%d, %zu disks + field underlay + overlay; %s; LP_NUM_THREADS=%s)\n",
              style.width, style.height, bed.x.size(), canvas.gl().renderer().c_str(), lp ? lp : "unset");
  std::printf("  render only:     %6.1f frames/s (%d frames; target ≥ 60)\n", render_fps, n_render);
  std::printf(
      "  written as PNG:  %6.1f frames/s (%d frames, %.0f KiB each, %d encoder threads; target ≥ 30)\n",
      png.fps, png.frames, j["png_kib_per_frame"].get<double>(), o.encoders);
  std::printf("  five-panel figure: %.1f ms to render (%d×%d), %.1f ms more to encode as PNG\n", fig.ms,
              fig.figure.width, fig.figure.height, fig.png_ms);
  std::printf(
      "  viewer (1280×800 + panel, PNG): %.1f frames/s, %.1f with a live bed; %.0f KiB a frame; input → "
      "frame over HTTP %.1f ms (median)\n",
      vt.fps, vt.live_fps, vt.png_kib, vt.http_ms);
  return 0;
}

}  // namespace vb::bench

// `vibrobed movie`: simulate a scene and stream its Samples into the frame sink (frames/frame_%05d.png, then
// movie.mp4). Frames already in the folder are skipped without rendering: the simulation is deterministic, so
// a rerun of an interrupted movie only renders what is missing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "app/particle_view.hpp"
#include "app/render_commands.hpp"
#include "app/runner.hpp"
#include "app/sampling.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "dem/world.hpp"
#include "render/field_set.hpp"
#include "render/frame_sink.hpp"
#include "scene/physics.hpp"

namespace vb::app {
namespace {

void parse_size(const std::string& s, int& w, int& h) {
  char x = 0;
  if (std::sscanf(s.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X'))
    throw Error("--size must look like 1280x720 (got '" + s + "')");
  render::check_movie_size(w, h);
}

}  // namespace

int movie_command(const MovieOptions& o) {
  scene::SceneDef s = resolve_scene(o.scene_path, o.sets);
  render::FrameSinkOptions so;
  parse_size(o.size, so.style.width, so.style.height);
  // The bound of [[movie]] seconds: simulated time recorded (a larger value would overflow the step count).
  if (!(o.seconds > 0 && o.seconds <= 1e5))
    throw Error("--seconds " + format_number(o.seconds, 6) + " is out of range: allowed > 0 … 100000 (s)");
  if (!(o.fps > 0)) throw Error("--fps must be positive");
  so.dir = o.out_dir.empty() ? "out/" + s.name : o.out_dir;
  so.fps = o.fps;
  so.make_movie = o.mp4;
  so.style.title = s.name;
  so.style.dial = !o.bar;
  so.style.colour_by_scalar = o.speed;
  so.style.z_lo = -s.amplitude_value() - 2e-3;

  const dem::WorldParams prm = scene::make_world_params(s);
  // Sample times must fall on steps: the samples per cycle must divide the steps per cycle.
  const std::int64_t spc = prm.steps_per_cycle();
  const std::int64_t stride = sample_stride(o.rate, s.frequency, spc, o.rate_name);

  std::optional<render::FieldSet> fields;
  render::Underlay under;
  if (!o.underlay.empty()) {
    fields = render::FieldSet::load(o.fields.empty() ? so.dir : o.fields);
    under.field = &fields->require(o.underlay, "the movie underlay");
    render::require_map(*under.field);
    const render::FieldKind k = render::parse_field_name(o.underlay);
    under.style.colormap = k.delta ? render::ColormapId::coolwarm : render::ColormapId::viridis;
    under.style.limits = k.delta ? render::symmetric_limits(under.field->value)
                                 : render::sequential_limits(under.field->value);
    under.style.alpha = 0.85f;
    if (!k.delta) under.style.fade_below = 0.05f;
    under.follow_intruder = k.intruders > 0;
    under.label = (under.field->label.empty() ? under.field->name : under.field->label) +
                  (under.field->units.empty() ? "" : " [" + under.field->units + "]");
  }

  dem::World w(prm, scene::initial_particles(s, prm));
  const std::int64_t start = run_to_measurement(w, s);
  const std::int64_t end = start + std::llround(o.seconds * s.frequency) * spc;

  render::Canvas canvas;
  render::FrameSink sink(canvas, so);
  if (!o.quiet)
    std::fprintf(stderr, "vibrobed movie: %s, %lld frames at %g samples/s → %s/frames (OpenGL on %s)\n",
                 s.name.c_str(), static_cast<long long>((end - start) / stride), o.rate, so.dir.c_str(),
                 canvas.gl().renderer().c_str());
  std::vector<double> speed;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto last = t0;
  double render_s = 0;  // wall time the simulation waited for frames (rendering, and a full encoder queue)
  for (std::int64_t ds = w.drive_step(); ds < end; ds = w.drive_step()) {
    if ((ds - start) % stride == 0) {
      const auto r0 = Clock::now();
      sink.push(to_particle_view(w.sample(), s.frequency, o.speed ? &speed : nullptr),
                under.field ? &under : nullptr);
      render_s += std::chrono::duration<double>(Clock::now() - r0).count();
    }
    w.step();
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && now - last > std::chrono::seconds(5)) {
      std::fprintf(stderr, "  %lld frames (%lld skipped), t = %.3f s\n",
                   static_cast<long long>(sink.frames()), static_cast<long long>(sink.skipped()),
                   w.sample().time);
      last = now;
    }
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::string movie = sink.finish();
  if (!o.quiet) {
    std::printf("vibrobed movie: %lld frames (%lld rendered, %lld already there) in %s/frames%s%s\n",
                static_cast<long long>(sink.frames()), static_cast<long long>(sink.frames() - sink.skipped()),
                static_cast<long long>(sink.skipped()), so.dir.c_str(),
                movie.empty() ? "" : "; movie: ", movie.c_str());
    std::printf("  %.2f s wall for %g simulated s: %.2f s stepping, %.2f s in frames (%.1f ms each)\n",
                total_s, o.seconds, total_s - render_s, render_s,
                1e3 * render_s / std::max<std::int64_t>(1, sink.frames()));
  }
  return 0;
}

}  // namespace vb::app

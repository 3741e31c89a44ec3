// Command-line wiring of the renderer's subcommands (kept out of main.cpp, which only registers and
// dispatches).
#include <CLI/CLI.hpp>
#include <cmath>

#include "app/render_commands.hpp"

namespace vb::app {

RenderCli::RenderCli(CLI::App& app, CLI::App& bench) {
  render_limit_ = NAN;
  render_cmd_ =
      app.add_subcommand("render", "draw the paper's figures from a run's saved fields (no simulation)");
  auto* r = render_cmd_;
  r->add_option("dir", render_.dir, "run folder holding fields/")->required();
  r->add_option("--field", render_.field,
                "field to draw: a map (dn1, dk1, n0, p1, dn2_b3, …), 'force' for Fig 5 or 'clusters' "
                "(default: every figure)");
  r->add_option("--slices", render_.slices, "phase slices of the panels")->delimiter(',');
  r->add_option(
      "--bin", render_.bin,
      "separation bin of two-intruder maps and the force figure (default: the one with data nearest 3–4 D)");
  r->add_option("--out,-o", render_.out, "PNG to write (default DIR/figures/NAME.png)");
  r->add_option("--with", render_.with, "second run folder for the force inset (e.g. host–intruder e = 0.7)");
  r->add_option("--labels", render_.labels,
                "legend names of DIR and --with (default: from their physics attributes)")
      ->delimiter(',');
  r->add_option("--width", render_.width, "figure width in px");
  r->add_option("--height", render_.height, "figure height in px (force figure)");
  r->add_option("--colormap", render_.colormap, "viridis, coolwarm or gray (default: coolwarm for Δ maps)");
  r->add_option("--limit", render_limit_, "colour limit: ±L for Δ maps, the top for the others");
  r->add_flag("--smooth", render_.smooth, "interpolate between pixel centres instead of drawing pixels");
  r->add_option("--arrows", render_.arrows, "shock-front arrows: auto, on or off");
  r->add_option("--layers", render_.layers, "height shown, in host diameters");
  r->add_option("--margin", render_.margin, "width shown beyond the intruders, in intruder diameters");
  r->add_option("--view", render_.view,
                "replay a view.toml saved by the viewer (vibrobed serve) to the same image");

  compare_cmd_ = app.add_subcommand("compare", "compare two PNG images; exit 0 within tolerance, 1 if not");
  auto* c = compare_cmd_;
  c->add_option("a", compare_.a, "first image")->required();
  c->add_option("b", compare_.b, "second image")->required();
  c->add_option("--diff", compare_.diff, "write a diff image here");
  c->add_option("--rms", compare_.rms, "largest RMS channel difference allowed (0–255 scale; default 0)");
  c->add_option("--max", compare_.max, "largest single channel difference allowed (default 0)");
  c->add_option("--max-pixels", compare_.max_pixels,
                "largest image read, in pixels (default 16777216 = 16 Mpixel; at most 67108864 = 64 Mpixel)");

  bench_cmd_ =
      bench.add_subcommand("render", "frames per second of 1280×720 movie frames and a five-panel figure");
  bench_cmd_->add_flag("--json", bench_.json, "print JSON");
  bench_cmd_->add_option("--frames", bench_.frames, "frames per measurement (default: --seconds of them)");
  bench_cmd_->add_option("--seconds", bench_.seconds, "wall seconds per measurement");
  bench_cmd_->add_option("--dir", bench_.dir, "keep the PNG frames here (default: a temporary folder)");
  bench_cmd_->add_option("--encoders", bench_.encoders, "PNG encoder threads");

  movie_cmd_ =
      app.add_subcommand("movie", "simulate a scene and write movie frames (and movie.mp4 with ffmpeg)");
  auto* m = movie_cmd_;
  scene::MovieSpec& mv = movie_.movie;
  m->add_option("scene", movie_scene_, "scene file (TOML); default: the built-in scene");
  m->add_option("--set", movie_.sets, "override a scene key")->take_all();
  m->add_option("--out,-o", movie_.out_dir, "output folder (default out/<scene name>)");
  // Any of these replaces the scene's [[movie]] sections by one movie made from the flags.
  movie_flags_ = {m->add_option("--start", mv.start, "simulated seconds after measurement begins"),
                  m->add_option("--seconds", mv.seconds, "simulated seconds to record"),
                  m->add_option("--rate", mv.rate, "samples per simulated second (600: one per phase slice)"),
                  m->add_option("--fps", mv.fps, "playback frames per second of movie.mp4"),
                  m->add_option("--size", mv.size, "frame size, even, e.g. 1280x720"),
                  m->add_flag("--speed", mv.speed, "colour hosts by speed"),
                  m->add_flag("--bar", mv.bar, "phase bar instead of the dial"),
                  m->add_option("--underlay", mv.underlay,
                                "map under the disks (dk2, dn1, n0, …): this run's statistics, or --fields"),
                  m->add_option("--underlay-statistics", mv.underlay_statistics,
                                "final (a second pass) or running (as they accumulate)"),
                  m->add_option("--layers", mv.layers, "height shown in host diameters (0: the whole width)"),
                  m->add_flag("--no-mp4", movie_no_mp4_, "frames only")};
  m->add_option("--fields", movie_.fields, "run folder whose fields/ the underlay is drawn from");
  m->add_flag("--quiet,-q", movie_.quiet, "no progress");
}

std::optional<int> RenderCli::dispatch() {
  if (*render_cmd_) {
    if (!std::isnan(render_limit_)) render_.limit = render_limit_;
    return render_command(render_);
  }
  if (*compare_cmd_) return compare_command(compare_);
  if (*bench_cmd_) return bench::bench_render(bench_);
  if (*movie_cmd_) {
    if (!movie_scene_.empty()) movie_.scene_path = movie_scene_;
    movie_.movie.mp4 = !movie_no_mp4_;
    for (const CLI::Option* f : movie_flags_) movie_.flags |= f->count() > 0;
    return movie_command(movie_);
  }
  return std::nullopt;
}

}  // namespace vb::app

// Command-line wiring of the renderer's subcommands (kept out of main.cpp, which only registers and
// dispatches).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>

#include "app/render_commands.hpp"
#include "scene/outputs.hpp"

namespace vb::app {

RenderCli::RenderCli(CLI::App& app, CLI::App& bench) {
  render_cmd_ =
      app.add_subcommand("render", "draw the paper's figures from a run's saved fields (no simulation)");
  auto* r = render_cmd_;
  r->add_option("dir", render_.dir, "run folder holding fields/")->required();
  r->add_option("--field", render_.field,
                "field to draw: a map (dn1, dk1, n0, p1, dn2_b3, …), 'force' for Fig 5 or 'clusters' "
                "(default: every figure)");
  r->add_option("--slices", render_.slices, "phase slices of the panels")->delimiter(',');
  r->add_option("--out,-o", render_.out, "PNG to write (default DIR/figures/NAME.png)");
  r->add_option("--with", render_.with, "second run folder for the force inset (e.g. host–intruder e = 0.7)");
  r->add_option("--labels", render_.labels,
                "legend names of DIR and --with (default: from their physics attributes)")
      ->delimiter(',');
  r->add_flag("--smooth", render_.smooth, "interpolate between pixel centres instead of drawing pixels");
  // The figure's numbers and choices as text, each read by its [[figure]] key's reader in dispatch().
  const std::pair<const char*, const char*> figure_flags[] = {
      {"bin",
       "separation bin of two-intruder maps and the force figure (default: the one with data nearest "
       "3–4 D)"},
      {"width", "figure width in px"},
      {"height", "figure height in px (force figure)"},
      {"colormap", "viridis, coolwarm or gray (default: coolwarm for Δ maps)"},
      {"limit", "colour limit: ±L for Δ maps, the top for the others"},
      {"arrows", "shock-front arrows: auto, on or off"},
      {"layers", "height shown, in host diameters"},
      {"margin", "width shown beyond the intruders, in intruder diameters"}};
  for (const auto& [key, doc] : figure_flags)
    render_flags_.push_back(
        {key, std::string("--") + key, r->add_option(std::string("--") + key, render_text_[key], doc)});
  r->add_option("--view", render_.view,
                "replay a view.toml saved by the viewer (vibrobed serve) to the same image");

  sweep_cmd_ = app.add_subcommand(
      "render-sweep",
      "draw the held-pair force curve from held runs (one per separation) beside the free pair's");
  auto* sw = sweep_cmd_;
  sw->add_option("--held", sweep_.held, "held-pair run folders, one per separation")->required();
  sw->add_option("--free", sweep_.free, "the free pair's run folder of the same physics");
  sw->add_option("--held-with", sweep_.held_with, "a second series' held runs (e.g. e = 0.7)");
  sw->add_option("--free-with", sweep_.free_with, "the second series' free pair");
  sw->add_option("--labels", sweep_.labels, "legend names of the series (default: their physics)")
      ->delimiter(',');
  sw->add_option("--out,-o", sweep_.out, "PNG to write")->required();
  sw->add_option("--width", sweep_.width, "figure width in px");
  sw->add_option("--height", sweep_.height, "figure height in px");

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
  m->add_option("scene", movie_scene_, "scene file (TOML); default: the built-in scene");
  m->add_option("--set", movie_.sets, "override a scene key")->take_all();
  m->add_option("--out,-o", movie_.out_dir, "output folder (default out/<scene name>)");
  // Any of these replaces the scene's [[movie]] sections by one movie made from the flags.
  const std::pair<const char*, const char*> text_flags[] = {
      {"start", "simulated seconds after measurement begins"},
      {"seconds", "simulated seconds to record"},
      {"rate", "samples per simulated second (600: one per phase slice)"},
      {"fps", "playback frames per second of movie.mp4"},
      {"size", "frame size, even, e.g. 1280x720"},
      {"underlay", "map under the disks (dk2, dn1, n0, …): this run's statistics, or --fields"},
      {"underlay_statistics", "final (a second pass) or running (as they accumulate)"},
      {"layers", "height shown in host diameters (0: the whole width)"}};
  for (const auto& [key, doc] : text_flags) {
    std::string flag = std::string("--") + key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    movie_flags_.push_back({key, flag, m->add_option(flag, movie_text_[key], doc)});
  }
  movie_flags_.push_back({"speed", "--speed", m->add_flag("--speed", movie_speed_, "colour hosts by speed")});
  movie_flags_.push_back({"bar", "--bar", m->add_flag("--bar", movie_bar_, "phase bar instead of the dial")});
  movie_flags_.push_back({"mp4", "--no-mp4", m->add_flag("--no-mp4", movie_no_mp4_, "frames only")});
  m->add_option("--fields", movie_.fields, "run folder whose fields/ the underlay is drawn from");
  m->add_flag("--quiet,-q", movie_.quiet, "no progress");
}

std::optional<int> RenderCli::dispatch() {
  if (*render_cmd_) {
    scene::FigureSpec f;
    for (const CliFlag& c : render_flags_) {
      if (c.option->count() == 0) continue;
      scene::apply_figure_flag(f, c.flag, c.key, render_text_[c.key]);
      if (c.key == "bin") render_.bin = f.bin;
      if (c.key == "width") render_.width = f.width;
      if (c.key == "height") render_.height = f.height;
      if (c.key == "colormap") render_.colormap = f.colormap;
      if (c.key == "limit") render_.limit = f.limit;
      if (c.key == "arrows") render_.arrows = f.arrows;
      if (c.key == "layers") render_.layers = f.layers;
      if (c.key == "margin") render_.margin = f.margin;
    }
    return render_command(render_);
  }
  if (*compare_cmd_) return compare_command(compare_);
  if (*sweep_cmd_) return render_sweep_command(sweep_);
  if (*bench_cmd_) return bench::bench_render(bench_);
  if (*movie_cmd_) {
    if (!movie_scene_.empty()) movie_.scene_path = movie_scene_;
    for (const CliFlag& f : movie_flags_)
      if (f.option->count() > 0)
        movie_.flags.push_back(
            {f.flag, f.key,
             movie_text_.count(f.key) ? movie_text_[f.key] : (f.key == "mp4" ? "false" : "true")});
    return movie_command(movie_);
  }
  return std::nullopt;
}

}  // namespace vb::app

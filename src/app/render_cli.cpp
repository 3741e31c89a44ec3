// The renderer's registrations: render, render-sweep, compare, movie and `bench render`, each its flags and
// what runs when it is given (main.cpp only registers and dispatches).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <map>
#include <memory>

#include "app/command_table.hpp"
#include "app/render_commands.hpp"
#include "core/error.hpp"
#include "scene/outputs.hpp"

namespace vb::app {
namespace {

// A flag that stands for an output key: the key, the flag's name, its option (its text read by that key's
// reader after parsing).
struct CliFlag {
  std::string key, flag;
  CLI::Option* option;
};

void add_render(CLI::App& app, CommandTable& table) {
  struct Options {
    RenderOptions render;
    std::map<std::string, std::string> text;  // the figure flags as text, key → value
    std::vector<CliFlag> flags;
  };
  auto o = std::make_shared<Options>();
  auto* r =
      app.add_subcommand("render", "draw the paper's figures from a run's saved fields (no simulation)");
  r->add_option("dir", o->render.dir, "run folder holding fields/")->required();
  r->add_option("--field", o->render.field,
                "field to draw: a map (dn1, dk1, n0, p1, dn2_b3, …), 'force' for Fig 5 or 'clusters' "
                "(default: every figure)");
  r->add_option("--slices", o->render.slices, "phase slices of the panels")->delimiter(',');
  r->add_option("--out,-o", o->render.out, "PNG to write (default DIR/figures/NAME.png)");
  r->add_option("--with", o->render.with,
                "second run folder for the force inset (e.g. host–intruder e = 0.7)");
  r->add_option("--labels", o->render.labels,
                "legend names of DIR and --with (default: from their physics attributes)")
      ->delimiter(',');
  r->add_flag("--smooth", o->render.smooth, "interpolate between pixel centres instead of drawing pixels");
  const std::pair<const char*, const char*> figure_flags[] = {
      {"bin",
       "separation bin of two-intruder maps and the force figure (default: the one with data nearest "
       "3–4 D)"},
      {"width", "figure width: px (1500), or a print width in inches (7in) or mm (180mm), fonts in points"},
      {"height", "figure height of the plots: px, in or mm"},
      {"dpi", "px per inch of a print width or height (default 300)"},
      {"colormap", "viridis, coolwarm or gray (default: coolwarm for Δ maps)"},
      {"limit", "colour limit: ±L for Δ maps, the top for the others"},
      {"arrows", "shock-front arrows: auto, on or off"},
      {"layers", "height shown, in host diameters"},
      {"margin", "width shown beyond the intruders, in intruder diameters"}};
  for (const auto& [key, doc] : figure_flags)
    o->flags.push_back(
        {key, std::string("--") + key, r->add_option(std::string("--") + key, o->text[key], doc)});
  r->add_option("--view", o->render.view,
                "replay a view.toml saved by the viewer (vibrobed serve) to the same image");
  table.add(r, [o] {
    scene::FigureSpec f;
    RenderOptions& ro = o->render;
    for (const CliFlag& c : o->flags) {
      if (c.option->count() == 0) continue;
      scene::apply_figure_flag(f, c.flag, c.key, o->text[c.key]);
      if (c.key == "bin") ro.bin = f.bin;
      if (c.key == "width") {
        ro.width = f.width;
        ro.width_mm = f.width_mm;
      }
      if (c.key == "height") {
        ro.height = f.height;
        ro.height_mm = f.height_mm;
      }
      if (c.key == "dpi") ro.dpi = f.dpi;
      if (c.key == "colormap") ro.colormap = f.colormap;
      if (c.key == "limit") ro.limit = f.limit;
      if (c.key == "arrows") ro.arrows = f.arrows;
      if (c.key == "layers") ro.layers = f.layers;
      if (c.key == "margin") ro.margin = f.margin;
    }
    f.width_mm = ro.width_mm;
    f.height_mm = ro.height_mm;
    f.dpi = ro.dpi;
    scene::figure_pixels(f, "--width", "--height");  // a print size too large in px, before any work
    if (!ro.view.empty() && (ro.width_mm > 0 || ro.height_mm > 0))
      throw Error("--view replays the viewer's own layout: give --width in px (e.g. 1500), not in or mm");
    return render_command(ro);
  });
}

void add_render_sweep(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<SweepOptions>();
  auto* sw = app.add_subcommand(
      "render-sweep",
      "draw the held-pair force curve from held runs (one per separation) beside the free pair's");
  sw->add_option("--held", o->held, "held-pair run folders, one per separation")->required();
  sw->add_option("--free", o->free, "the free pair's run folder of the same physics");
  sw->add_option("--held-with", o->held_with, "a second series' held runs (e.g. e = 0.7)");
  sw->add_option("--free-with", o->free_with, "the second series' free pair");
  sw->add_option("--labels", o->labels, "legend names of the series (default: their physics)")
      ->delimiter(',');
  sw->add_option("--out,-o", o->out, "PNG to write")->required();
  sw->add_option("--width", o->width, "figure width in px");
  sw->add_option("--height", o->height, "figure height in px");
  table.add(sw, [o] { return render_sweep_command(*o); });
}

void add_compare(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<CompareOptions>();
  auto* c = app.add_subcommand("compare", "compare two PNG images; exit 0 within tolerance, 1 if not");
  c->add_option("a", o->a, "first image")->required();
  c->add_option("b", o->b, "second image")->required();
  c->add_option("--diff", o->diff, "write a diff image here");
  c->add_option("--rms", o->rms, "largest RMS channel difference allowed (0–255 scale; default 0)");
  c->add_option("--max", o->max, "largest single channel difference allowed (default 0)");
  c->add_option("--max-pixels", o->max_pixels,
                "largest image read, in pixels (default 16777216 = 16 Mpixel; at most 67108864 = 64 Mpixel)");
  table.add(c, [o] { return compare_command(*o); });
}

void add_bench_render(CLI::App& bench, CommandTable& table) {
  auto o = std::make_shared<bench::RenderOptions>();
  auto* b =
      bench.add_subcommand("render", "frames per second of 1280×720 movie frames and a five-panel figure");
  b->add_flag("--json", o->json, "print JSON");
  b->add_option("--frames", o->frames, "frames per measurement (default: --seconds of them)");
  b->add_option("--seconds", o->seconds, "wall seconds per measurement");
  b->add_option("--dir", o->dir, "keep the PNG frames here (default: a temporary folder)");
  b->add_option("--encoders", o->encoders, "PNG encoder threads");
  table.add(b, [o] { return bench::bench_render(*o); });
}

void add_movie(CLI::App& app, CommandTable& table) {
  struct Options {
    MovieOptions movie;
    std::string scene;
    bool no_mp4 = false, speed = false, bar = false;
    std::map<std::string, std::string> text;  // the movie flags as text, read by the [[movie]] keys' readers
    std::vector<CliFlag> flags;
  };
  auto o = std::make_shared<Options>();
  auto* m =
      app.add_subcommand("movie", "simulate a scene and write movie frames (and movie.mp4 with ffmpeg)");
  m->add_option("scene", o->scene, "scene file (TOML); default: the built-in scene");
  m->add_option("--set", o->movie.sets, "override a scene key")->take_all();
  m->add_option("--out,-o", o->movie.out_dir, "output folder (default out/<scene name>)");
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
    o->flags.push_back({key, flag, m->add_option(flag, o->text[key], doc)});
  }
  o->flags.push_back({"speed", "--speed", m->add_flag("--speed", o->speed, "colour hosts by speed")});
  o->flags.push_back({"bar", "--bar", m->add_flag("--bar", o->bar, "phase bar instead of the dial")});
  o->flags.push_back({"mp4", "--no-mp4", m->add_flag("--no-mp4", o->no_mp4, "frames only")});
  m->add_option("--fields", o->movie.fields, "run folder whose fields/ the underlay is drawn from");
  m->add_flag("--quiet,-q", o->movie.quiet, "no progress");
  table.add(m, [o] {
    if (!o->scene.empty()) o->movie.scene_path = o->scene;
    for (const CliFlag& f : o->flags)
      if (f.option->count() > 0)
        o->movie.flags.push_back(
            {f.flag, f.key, o->text.count(f.key) ? o->text[f.key] : (f.key == "mp4" ? "false" : "true")});
    return movie_command(o->movie);
  });
}

}  // namespace

void add_render_commands(CLI::App& app, CLI::App& bench, CommandTable& table) {
  add_render(app, table);
  add_render_sweep(app, table);
  add_compare(app, table);
  add_bench_render(bench, table);
  add_movie(app, table);
}

}  // namespace vb::app

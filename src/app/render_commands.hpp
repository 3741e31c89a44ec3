#pragma once
// The renderer's subcommands: render (figures from saved Fields), render-sweep, compare (images), movie.
// Their registration on the command line is add_render_commands (app/command_table.hpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/bench.hpp"
#include "scene/outputs.hpp"

namespace vb::app {

struct RenderOptions {
  std::string dir;    // run folder holding fields/
  std::string field;  // empty: every standard figure the folder has
  std::vector<int> slices = {0, 4, 8, 12, 16};
  int bin = -1;                        // separation bin (two-intruder maps, force figure); −1: 3–4 D
  std::string out;                     // PNG path (one figure only); default DIR/figures/NAME.png
  std::string with;                    // a second run for the force inset (e.g. e = 0.7)
  std::vector<std::string> labels;     // legend names of DIR and --with, e.g. "e = 0.9", "e = 0.7"
  int width = 0, height = 0;           // px; 0: the figure's default
  double width_mm = 0, height_mm = 0;  // a print size (--width 7in); dpi its px per inch
  int dpi = 300;
  std::string colormap;  // empty: by field kind
  std::optional<double> limit;
  bool smooth = false;
  std::string arrows = "auto";  // auto, on, off
  int layers = 15;
  double margin = 3.5;  // intruder diameters
  std::string view;     // a view.toml (from the viewer's Save view): draw that view instead of the figures
};
int render_command(const RenderOptions& o);

// An image file a command writes (render --out, compare --diff) is PNG, so its name must end in .png (any
// case): x.pdf or x.svg would get PNG bytes under the wrong name. Refused naming the flag.
void check_png_name(const std::string& path, const std::string& flag);

struct CompareOptions {
  std::string a, b, diff;
  double rms = 0;
  int max = 0;
  // Pixels an input may have: the default keeps compare under about 200 MB (two RGBA inputs and an RGB
  // diff); --max-pixels raises it up to io::kMaxPngPixels (64 Mpixel, about 1 GB).
  static constexpr std::uint64_t kDefaultMaxPixels = std::uint64_t{16} << 20;
  std::uint64_t max_pixels = kDefaultMaxPixels;
};
int compare_command(const CompareOptions& o);

// `vibrobed movie SCENE`: the scene's [[movie]] sections (or one movie from the flags, which replace them),
// planned and executed like `vibrobed run` (an underlay of this scene's statistics runs them; --fields draws
// it from another run's).
struct MovieOptions {
  std::optional<std::string> scene_path;
  std::vector<std::string> sets;
  std::string out_dir;  // default out/<scene>
  // One movie from the flags instead of the scene's, when any was given: (flag, movie key, value text) in
  // the order the key table reads them, each through its key's reader.
  struct Flag {
    std::string flag, key, value;
  };
  std::vector<Flag> flags;
  std::string fields;  // folder holding the underlay's fields/ (default: this run's statistics)
  bool quiet = false;
};
int movie_command(const MovieOptions& o);

// `vibrobed render-sweep`: the held-pair force curve (issue 24) from held runs, one per separation, beside
// the free pair's binned curve, for one restitution or two (--held-with, --free-with).
struct SweepOptions {
  std::vector<std::string> held, held_with;
  std::string free, free_with;
  std::vector<std::string> labels;  // legend names of the two series
  std::string out;                  // PNG to write
  int width = 900, height = 600;
};
int render_sweep_command(const SweepOptions& o);

}  // namespace vb::app

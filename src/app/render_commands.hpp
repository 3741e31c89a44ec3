#pragma once
// The renderer's subcommands: render (figures from saved Fields), compare (images), bench render, movie.
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace vb::app {

struct RenderOptions {
  std::string dir;    // run folder holding fields/
  std::string field;  // empty: every standard figure the folder has
  std::vector<int> slices = {0, 4, 8, 12, 16};
  int bin = -1;                     // separation bin (two-intruder maps, force figure); −1: 3–4 D
  std::string out;                  // PNG path (one figure only); default DIR/figures/NAME.png
  std::string with;                 // a second run for the force inset (e.g. e = 0.7)
  std::vector<std::string> labels;  // legend names of DIR and --with, e.g. "e = 0.9", "e = 0.7"
  int width = 0, height = 0;        // px; 0: the figure's default
  std::string colormap;             // empty: by field kind
  std::optional<double> limit;
  bool smooth = false;
  std::string arrows = "auto";  // auto, on, off
  int layers = 15;
  double margin = 3.5;  // intruder diameters
  std::string view;     // a view.toml (from the viewer's Save view): draw that view instead of the figures
};
int render_command(const RenderOptions& o);

struct CompareOptions {
  std::string a, b, diff;
  double rms = 0;
  int max = 0;
};
int compare_command(const CompareOptions& o);

struct BenchRenderOptions {
  bool json = false;
  int frames = 0;      // 0: as many as fit in `seconds`
  double seconds = 3;  // per measurement
  std::string dir;     // where the PNG run writes (default: a temporary folder, removed after)
  int encoders = 2;    // PNG encoder threads of the frame sink
};
int bench_render(const BenchRenderOptions& o);

struct MovieOptions {
  std::optional<std::string> scene_path;
  std::vector<std::string> sets;
  std::string out_dir;  // default out/<scene>
  double seconds = 1;   // driven seconds recorded
  double rate = 600;    // samples per simulated second (600 = one per phase slice)
  std::string rate_name = "--rate";  // what errors about the rate name (a scene's movie: [[movie]] rate)
  double fps = 30;
  std::string size = "1280x720";
  bool speed = false;    // colour hosts by speed
  bool bar = false;      // phase bar instead of the dial
  std::string underlay;  // field name under the disks, from --fields
  std::string fields;    // folder holding fields/ (default: --out)
  bool mp4 = true;
  bool quiet = false;
};
int movie_command(const MovieOptions& o);

// Registers render, compare, movie and `bench render` on the command line; after parsing, dispatch() runs the
// one that was chosen (nullopt when none of these was).
class RenderCli {
 public:
  RenderCli(CLI::App& app, CLI::App& bench);
  std::optional<int> dispatch();

 private:
  RenderOptions render_;
  double render_limit_ = 0;
  CompareOptions compare_;
  BenchRenderOptions bench_;
  MovieOptions movie_;
  std::string movie_scene_;
  bool movie_no_mp4_ = false;
  CLI::App *render_cmd_ = nullptr, *compare_cmd_ = nullptr, *bench_cmd_ = nullptr, *movie_cmd_ = nullptr;
};

}  // namespace vb::app

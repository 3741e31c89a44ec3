#pragma once
// What a scene asks to be produced: [[figure]], [[movie]] and [[export]] sections. None of these keys is
// physics (they never enter the physics hash); the plan (pipeline/plan.hpp) derives from them what to
// simulate.
#include <optional>
#include <string>
#include <vector>

namespace vb::scene {

// One figure drawn from the run's fields, with the options of `vibrobed render`.
struct FigureSpec {
  std::string field = "dn2";                    // map field (dn1, dk2, n0, …) or "force" (Fig 5)
  std::vector<int> slices = {0, 4, 8, 12, 16};  // phase slices of the panels
  int bin = -1;                 // separation bin of two-intruder maps; −1: the one nearest 3.5 D with data
  std::string file;             // PNG name under DIR/figures/ (default: the field's name)
  std::string colormap;         // "": by field kind
  std::optional<double> limit;  // colour limit
  bool smooth = false;
  std::string arrows = "auto";         // shock-front arrows: auto, on, off
  int layers = 15;                     // height shown, host diameters
  double margin = 3.5;                 // width shown beyond the intruders, intruder diameters
  int width = 0, height = 0;           // px; 0: the figure's default
  double width_mm = 0, height_mm = 0;  // a print size ("7in", "180mm"); 0: none (the side in px above)
  int dpi = 300;                       // px per inch of a print size
  std::string with;                    // a second run folder for the force inset (e.g. e = 0.7)
  std::vector<std::string> labels;     // legend names of this run and `with`
};

// A figure's size in px and how it is laid out: dpi 0 is a screen figure (its font follows the width in px);
// dpi > 0 a print figure (fonts in points, lines in a fraction of a point at that dpi). width, height 0: the
// figure's default (a print figure's height then follows from its width).
struct FigurePixels {
  int width = 0, height = 0;
  int dpi = 0;
};
// Throws vb::Error naming the side (`width_name`, `height_name`: "figure[0].width", "--width") when a print
// size comes to fewer than 200 or more than 8000 px at its dpi.
FigurePixels figure_pixels(const FigureSpec& f, const std::string& width_name = "figure.width",
                           const std::string& height_name = "figure.height");
// A figure side as written: px (an integer, or "1500px"), inches ("7in") or millimetres ("180mm"); sets
// *px or *mm (the other 0). Throws vb::Error naming `where`, the value and the accepted forms.
void read_figure_side(const std::string& text, const std::string& where, int* px, double* mm);

// A slow-motion movie of the scene (frames/ and movie.mp4): it rides on the run's own trajectory when its
// window lies inside it; an underlay of the finished statistics takes a second pass after the analysis.
struct MovieSpec {
  double start = 0;               // s after measurement begins (whole cycles)
  double seconds = 1;             // s simulated
  double rate = 600;              // samples per simulated second (600: one per phase slice at 30 Hz)
  double fps = 30;                // playback frames per second
  std::string size = "1280x720";  // px, even
  bool speed = false;             // colour hosts by speed
  bool bar = false;               // phase bar instead of the dial
  std::string underlay;  // map drawn under the disks (dk2, dn1, n0, …: the frame's own phase slice)
  std::string underlay_statistics = "final";  // final: a second pass; running: as they accumulate (one pass)
  int underlay_cycles = 30;                   // running: measured cycles between updates of the map
  std::optional<double> limit;  // colour limit of the underlay (default: the figures' rule, fixed per movie)
  int layers = 15;              // height shown, host diameters above the floor's lowest position (0: all)
  bool mp4 = true;              // also movie.mp4 when ffmpeg is installed
  int crf = 23;                 // H.264 constant rate factor of movie.mp4 (0 lossless … 51 worst)
  bool keep_frames = true;      // false: the frames are deleted once movie.mp4 is made (only then)
  std::string layout = "particles";  // particles, map (the underlay alone), side_by_side (map | particles)
};

// Fields written out for other tools (DIR/export/).
struct ExportSpec {
  std::string format = "npy";       // npy: the fields' .npy files; vti: the maps as VTK images; vtk, lammps:
                                    // particle snapshots
  std::vector<std::string> fields;  // npy, vti: empty means every field (vti: every map) the run wrote
  double seconds = 1;               // vtk, lammps: s simulated after settling
  double rate = 30;                 // vtk, lammps: snapshots per simulated second
  double start = 0;                 // vtk, lammps: s after measurement begins (whole cycles)
  std::vector<double> phases;  // vtk, lammps: drive phases ωt/2π in [0, 1) of every cycle (replaces rate)
  std::string encoding = "binary";  // vtk: binary (appended raw data) or ascii
  bool snapshots() const { return format == "vtk" || format == "lammps"; }
};

struct Outputs {
  std::vector<FigureSpec> figures;
  std::vector<MovieSpec> movies;
  std::vector<ExportSpec> exports;
  bool empty() const { return figures.empty() && movies.empty() && exports.empty(); }
};

// The output sections, in the order documented.
const std::vector<std::string>& output_sections();
struct OutputKeyDoc {
  std::string key, unit, def, range, doc;  // key as "figure.field"
};
std::vector<OutputKeyDoc> output_key_docs();
// The markdown of the output sections for docs/scenes.md.
std::string output_keys_markdown();

// Why movie `index` cannot be made as laid out (layout map or side_by_side without an underlay), naming
// the keys and the fix; "" when it can.
std::string movie_layout_problem(const MovieSpec& m, std::size_t index);

// A command-line flag that stands for a [[movie]] key (`movie --start 2` is movie.start = 2): the value text
// is read and checked by the key's own reader, and errors name the flag ("--start -5 (movie.start) …").
void apply_movie_flag(MovieSpec& m, const std::string& flag, const std::string& key,
                      const std::string& value);
// The same for a [[figure]] key (`render --limit 0.02` is figure.limit = 0.02).
void apply_figure_flag(FigureSpec& f, const std::string& flag, const std::string& key,
                       const std::string& value);

}  // namespace vb::scene

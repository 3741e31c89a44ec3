// The output sections [[figure]], [[movie]], [[export]] in the one key mechanism (keys/keys.hpp): a key table
// per section (reader, writer, unit, range, meaning; defaults written from a default-made spec), so that
// unknown keys get the nearest valid one and docs/scenes.md is generated.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/format.hpp"
#include "core/frame_size.hpp"
#include "keys/keys.hpp"
#include "scene/outputs_read.hpp"

namespace vb::scene {
namespace {

using keys::bad;
using keys::read_bool;
using keys::read_integer;
using keys::read_ranged;
using keys::read_text;

// No upper bound but the finite numbers.
constexpr double kUnbounded = std::numeric_limits<double>::max();

std::string line_of(const toml::node& n) {
  const auto& src = n.source();
  return src.begin.line ? " (line " + std::to_string(src.begin.line) + ")" : "";
}

// A key read by `read` into a spec, written (for the docs' defaults) by `write`.
template <class Spec>
keys::Key<Spec> key(std::string sec, std::string key, std::string unit, std::string range, std::string doc,
                    std::function<void(Spec&, const toml::node&, const std::string&)> read,
                    std::function<void(const Spec&, toml::table&)> write) {
  return {std::move(sec), std::move(key),  std::move(unit),  std::move(range),
          std::move(doc), std::move(read), std::move(write), false};
}

// A positive number up to `hi` (a duration, a rate).
template <class Spec>
keys::Key<Spec> positive(std::string sec, std::string k, double Spec::*m, double hi, std::string unit,
                         std::string doc) {
  return keys::number<Spec>(std::move(sec), std::move(k), m, 0, hi, true, std::move(unit), std::move(doc),
                            false);
}

// A figure side in px: 0 (the default) or what the renderer draws (render/figure.hpp: 200 … 8000); or a
// print size in inches or millimetres, as a string ("7in", "180mm").
void figure_side(const toml::node& n, const std::string& where, int* px, double* mm) {
  if (n.is_string()) return read_figure_side(read_text(n, where), where, px, mm);
  const int v = static_cast<int>(read_integer(n, where, 0, 8000));
  if (v != 0 && v < 200)
    bad(where, "= " + std::to_string(v) + " is out of range: allowed 0 (default) or 200 … 8000");
  *px = v;
  *mm = 0;
}

void write_figure_side(toml::table& t, const char* key, int px, double mm) {
  if (mm > 0)
    t.insert(key, format_number(mm, 10) + "mm");
  else
    t.insert(key, px);
}

// A list of names (strings).
std::vector<std::string> names(const toml::node& n, const std::string& where, std::size_t max,
                               const std::string& fix) {
  const auto* a = n.as_array();
  if (!a || a->size() > max) bad(where, fix);
  std::vector<std::string> v;
  for (const auto& x : *a) v.push_back(read_text(x, where));
  return v;
}

toml::array array_of(const std::vector<std::string>& v) {
  toml::array a;
  for (const auto& x : v) a.push_back(x);
  return a;
}

const std::vector<keys::Key<FigureSpec>>& figure_keys() {
  using F = FigureSpec;
  static const std::vector<keys::Key<F>> k = {
      key<F>(
          "figure", "field", "", "field name",
          "field drawn: a map (" + fields::quantity_list() +
              " with the frame 0, 1 or 2: dn1, dk2, kz1, n0, …; two-intruder maps take the bin), 'force' "
              "(Fig 5), 'clusters' (3 or more intruders: the fraction in clusters of each size), "
              "'halo_profile' "
              "(one intruder: the band's Δn₁/n̄₀ against the distance from it) or 'separation' (two: the time "
              "per separation bin against a uniform pair)",
          [](F& f, const toml::node& n, const std::string& w) {
            f.field = read_text(n, w);
            if (f.field.empty()) bad(w, "is empty: name a field, e.g. dn2 or force");
          },
          [](const F& f, toml::table& t) { t.insert("field", f.field); }),
      key<F>(
          "figure", "slices", "", "slices of a cycle",
          "phase slices k of the panels (ωt = 2πk/slices per cycle)",
          [](F& f, const toml::node& n, const std::string& w) {
            const auto* a = n.as_array();
            if (!a || a->empty()) bad(w, "must be a non-empty list of slices, e.g. [0, 4, 8, 12, 16]");
            f.slices.clear();
            for (const auto& e : *a) f.slices.push_back(static_cast<int>(read_integer(e, w, 0, 1000000)));
          },
          [](const F& f, toml::table& t) {
            toml::array a;
            for (int s : f.slices) a.push_back(s);
            t.insert("slices", a);
          }),
      keys::integer<F>("figure", "bin", &F::bin, -1, 100000, "",
                       "separation bin of two-intruder maps (-1: the bin nearest 3.5 D that has data)",
                       false),
      key<F>(
          "figure", "file", "", "file name", "PNG name under DIR/figures/ (default: the field's name)",
          [](F& f, const toml::node& n, const std::string& w) {
            // Checked here, not when the figure is drawn after the whole run: one PNG file name in
            // DIR/figures.
            f.file = read_text(n, w);
            const std::string& v = f.file;
            if (v.find('/') != std::string::npos || v.find('\\') != std::string::npos || v == "." ||
                v == "..")
              bad(w, "= '" + v + "' must be a plain file name (no folder), e.g. \"fig3.png\"");
            if (!v.empty() && (v.size() < 5 || v.compare(v.size() - 4, 4, ".png") != 0 || v.front() == '.'))
              bad(w, "= '" + v + "' must be a PNG file name ending in .png, e.g. \"fig3.png\"");
          },
          [](const F& f, toml::table& t) { t.insert("file", f.file); }),
      keys::text<F>("figure", "colormap", &F::colormap, {"", "viridis", "coolwarm", "gray"},
                    "viridis | coolwarm | gray", "colormap ('': coolwarm for Δ maps, viridis otherwise)",
                    false),
      keys::opt_number<F>("figure", "limit", &F::limit, 0, kUnbounded, true, "",
                          "colour limit: ±L for Δ maps, the top for the others (default: 99.5 % quantile)",
                          false),
      keys::boolean<F>("figure", "smooth", &F::smooth,
                       "interpolate between pixel centres instead of drawing pixels", false),
      keys::text<F>("figure", "arrows", &F::arrows, {"auto", "on", "off"}, "", "shock-front arrows on K maps",
                    false),
      keys::integer<F>("figure", "layers", &F::layers, 1, 1000, "d", "height shown, in host diameters",
                       false),
      keys::number<F>("figure", "margin", &F::margin, 0, 1000, false, "D",
                      "width shown beyond the intruders, in intruder diameters", false),
      key<F>(
          "figure", "width", "px, in or mm", "0, 200 … 8000 px, or \"7in\", \"180mm\"",
          "figure width (0: the figure's default); in inches or mm a print figure: fonts in points at `dpi`",
          [](F& f, const toml::node& n, const std::string& w) { figure_side(n, w, &f.width, &f.width_mm); },
          [](const F& f, toml::table& t) { write_figure_side(t, "width", f.width, f.width_mm); }),
      key<F>(
          "figure", "height", "px, in or mm", "0, 200 … 8000 px, or \"4.5in\", \"120mm\"",
          "figure height of the plots: force, halo_profile, separation (0: its default; with a print width, "
          "2/3 of it)",
          [](F& f, const toml::node& n, const std::string& w) { figure_side(n, w, &f.height, &f.height_mm); },
          [](const F& f, toml::table& t) { write_figure_side(t, "height", f.height, f.height_mm); }),
      keys::integer<F>("figure", "dpi", &F::dpi, 72, 1200, "1/in",
                       "px per inch of a print width or height (in, mm); px sizes ignore it", false),
      keys::text<F>(
          "figure", "with", &F::with, {}, "folder",
          "second run folder for the force inset, e.g. the e = 0.7 run (relative to the working directory)",
          false),
      key<F>(
          "figure", "labels", "", "one or two names",
          "legend names of this run and of `with` (default: from the runs' physics attributes, e.g. e = 0.9 "
          "and "
          "e_HI = e_II = 0.7)",
          [](F& f, const toml::node& n, const std::string& w) {
            f.labels = names(n, w, 2, "must be a list of one or two names");
          },
          [](const F& f, toml::table& t) { t.insert("labels", array_of(f.labels)); }),
  };
  return k;
}

const std::vector<keys::Key<MovieSpec>>& movie_keys() {
  using M = MovieSpec;
  static const std::vector<keys::Key<M>> k = {
      keys::number<M>("movie", "start", &M::start, 0, 1e5, false, "s",
                      "where the movie begins, in simulated seconds after measurement begins (whole cycles)",
                      false),
      positive<M>("movie", "seconds", &M::seconds, 1e5, "s", "simulated time recorded"),
      positive<M>("movie", "rate", &M::rate, 1e6, "1/s",
                  "samples per simulated second (a whole number per cycle dividing the steps per cycle)"),
      positive<M>("movie", "fps", &M::fps, 1000, "1/s", "playback frames per second of movie.mp4"),
      key<M>(
          "movie", "size", "px", "WxH, even", "frame size",
          [](M& m, const toml::node& n, const std::string& w) {
            m.size = read_text(n, w);
            if (!parse_frame_size(m.size)) bad(w, "= '" + m.size + "' must look like 1280x720");
          },
          [](const M& m, toml::table& t) { t.insert("size", m.size); }),
      keys::boolean<M>("movie", "speed", &M::speed, "colour hosts by speed", false),
      keys::boolean<M>("movie", "bar", &M::bar, "phase bar instead of the dial", false),
      keys::text<M>(
          "movie", "underlay", &M::underlay, {}, "map name",
          "map drawn under the disks at the frame's phase slice (dk2, dn1, kz1, n0, …; a two-intruder map "
          "without _b<K> shows the bin of the frame's separation), with the shock front of that slice",
          false),
      keys::text<M>("movie", "underlay_statistics", &M::underlay_statistics, {"final", "running"}, "",
                    "final: the finished statistics, drawn in a second pass after the analysis; running: the "
                    "statistics as they accumulate (one pass; the movie must lie inside the measured window)",
                    false),
      keys::integer<M>("movie", "underlay_cycles", &M::underlay_cycles, 1, 100000, "",
                       "running: measured cycles between updates of the map", false),
      keys::opt_number<M>(
          "movie", "limit", &M::limit, 0, kUnbounded, true, "",
          "colour limit of the underlay: ±L for Δ maps, the top for the others (default: the "
          "figures' rule, fixed for the whole movie; values beyond it saturate, marked on the colour "
          "bar)",
          false),
      keys::integer<M>(
          "movie", "layers", &M::layers, 0, 1000, "d",
          "height shown, in host diameters above the floor's lowest position; the camera then follows "
          "the intruders (0: the whole width, the height following from the frame's aspect)",
          false),
      keys::boolean<M>("movie", "mp4", &M::mp4,
                       "also encode movie.mp4 (when ffmpeg is installed; else the command is printed)",
                       false),
      keys::integer<M>("movie", "crf", &M::crf, 0, 51, "",
                       "H.264 quality of movie.mp4 (ffmpeg -crf: 0 lossless, 23 ffmpeg's default, 51 worst; "
                       "lower is larger and sharper)",
                       false),
      keys::text<M>(
          "movie", "layout", &M::layout, {"particles", "map", "side_by_side"}, "",
          "particles: the disks (over the underlay, when there is one); map: the underlay map alone, "
          "with its colour bar; side_by_side: the map on the left, the disks on the right, each half "
          "the frame's width (map and side_by_side need an underlay)",
          false),
      keys::boolean<M>("movie", "keep_frames", &M::keep_frames,
                       "keep the PNG frames; false deletes them once movie.mp4 is written (only after a "
                       "successful encode: an interrupted or failed movie keeps them to resume from)",
                       false),
  };
  return k;
}

const std::vector<keys::Key<ExportSpec>>& export_keys() {
  using E = ExportSpec;
  static const std::vector<keys::Key<E>> k = {
      keys::text<E>(
          "export", "format", &E::format, {"npy", "vti", "vtk", "lammps"}, "",
          "npy: the fields as NumPy arrays with index.json; vti: each map as VTK image data for ParaView "
          "(<map>_NNN.vti per phase slice, spacing the pixel size in m, origin the first pixel centre, "
          "arrays <map> and <map>_error; <map>.pvd with the phase ωt/2π as time); vtk: particle snapshots "
          "(.vtp each, particles.pvd; arrays id, radius, velocity, species; field data TIME, step, floor_z, "
          "floor_vz) "
          "for ParaView; lammps: dump text for OVITO and LAMMPS (units si; columns id type x y z vx vy vz fx "
          "fy fz radius: height is y, f the force of that step, m·a; the box's y lower bound is the "
          "floor's height); in DIR/export/<format>/",
          false),
      keys::number<E>(
          "export", "start", &E::start, 0, 1e5, false, "s",
          "vtk, lammps: first snapshot, in simulated seconds after measurement begins (whole cycles)", false),
      keys::text<E>("export", "encoding", &E::encoding, {"binary", "ascii"}, "",
                    "vtk: binary (appended raw data, compact and exact) or ascii (readable text, 17 digits)",
                    false),
      positive<E>("export", "seconds", &E::seconds, 1e5, "s", "vtk, lammps: simulated time of snapshots"),
      positive<E>(
          "export", "rate", &E::rate, 1e6, "1/s",
          "vtk, lammps: snapshots per simulated second (a whole number per cycle dividing the steps per "
          "cycle)"),
      key<E>(
          "export", "phases", "ωt/2π", "[0, 1) each, distinct",
          "vtk, lammps: snapshots at these drive phases of every cycle of the window, e.g. [0, 0.25, 0.5] "
          "(each rounded to the nearest step; instead of one every 1/rate s; [] : by rate)",
          [](E& e, const toml::node& n, const std::string& w) {
            const auto* a = n.as_array();
            if (!a || a->empty()) bad(w, "must be a list of phases ωt/2π in [0, 1), e.g. [0, 0.25, 0.5]");
            e.phases.clear();
            for (const auto& x : *a) {
              const double p = keys::read_number(x, w);
              if (!(p >= 0 && p < 1))
                bad(w, "holds " + format_number(p, 6) + ": a phase ωt/2π is in [0, 1), e.g. [0, 0.25, 0.5]");
              if (std::find(e.phases.begin(), e.phases.end(), p) != e.phases.end())
                bad(w, "holds " + format_number(p, 6) + " twice: give each phase once");
              e.phases.push_back(p);
            }
          },
          [](const E& e, toml::table& t) {
            toml::array a;
            for (double p : e.phases) a.push_back(p);
            t.insert("phases", a);
          }),
      key<E>(
          "export", "fields", "", "field names",
          "npy, vti: fields to export (empty: every field the run wrote; vti: every map)",
          [](E& e, const toml::node& n, const std::string& w) {
            e.fields = names(n, w, SIZE_MAX, "must be a list of field names, e.g. [\"dn1\", \"force_md\"]");
          },
          [](const E& e, toml::table& t) { t.insert("fields", array_of(e.fields)); }),
  };
  return k;
}

template <class Spec>
std::vector<Spec> read_list(const std::string& sec, const std::vector<keys::Key<Spec>>& table,
                            const toml::node& n, const std::string& source) {
  const toml::array* a = n.as_array();
  if (!a || !a->is_array_of_tables())
    throw Error(source + ": " + sec + " must be written as [[" + sec + "]] tables (one per " + sec + ")");
  std::vector<Spec> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    Spec spec;
    keys::read_table(
        spec, *(*a)[i].as_table(), table, sec,
        [&](const std::string& key, const toml::node& kv) {
          return source + ": " + sec + "[" + std::to_string(i) + "]." + key + line_of(kv);
        },
        [&](const std::string& key, const toml::node& kv, const std::string& near) {
          return source + ": unknown key " + sec + "." + key + " in [[" + sec + "]] " + std::to_string(i) +
                 line_of(kv) + (near.empty() ? "" : "; did you mean " + sec + "." + near + "?");
        });
    out.push_back(spec);
  }
  return out;
}

// The docs of a section's keys, defaults as a default-made spec writes them.
template <class Spec>
void add_docs(std::vector<OutputKeyDoc>& out, const std::string& sec,
              const std::vector<keys::Key<Spec>>& table) {
  const Spec def;
  for (const auto& k : table)
    out.push_back({sec + "." + k.key, k.unit, keys::value_text(k, def), k.range, k.doc});
}

}  // namespace

const std::vector<std::string>& output_sections() {
  static const std::vector<std::string> s = {"figure", "movie", "export"};
  return s;
}

void read_figure_side(const std::string& text, const std::string& where, int* px, double* mm) {
  const auto fail = [&] {
    bad(where, "= '" + text +
                   "' is not a figure size: give px (1500 or \"1500px\", 200 … 8000), inches (\"7in\") or "
                   "millimetres (\"180mm\")");
  };
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    fail();
  }
  const std::string unit = text.substr(used);
  if (!(v > 0) || !std::isfinite(v)) fail();
  *px = 0;
  *mm = 0;
  if (unit == "in") {
    *mm = 25.4 * v;
  } else if (unit == "mm") {
    *mm = v;
  } else if (unit == "px" && std::floor(v) == v && v >= 200 && v <= 8000) {
    *px = static_cast<int>(v);
  } else {
    fail();
  }
}

FigurePixels figure_pixels(const FigureSpec& f, const std::string& width_name,
                           const std::string& height_name) {
  FigurePixels p{f.width, f.height, 0};
  if (!(f.width_mm > 0) && !(f.height_mm > 0)) return p;
  p.dpi = f.dpi;
  const auto side = [&](double mm, const std::string& name) {
    const double px = std::round(mm / 25.4 * f.dpi);
    if (px < 200 || px > 8000)
      throw Error(name + " = " + format_number(mm, 4) + " mm at " + std::to_string(f.dpi) + " dpi is " +
                  format_number(px, 6) + " px, outside 200 … 8000 px: change the size or the dpi");
    return static_cast<int>(px);
  };
  if (f.width_mm > 0) p.width = side(f.width_mm, width_name);
  if (f.height_mm > 0) p.height = side(f.height_mm, height_name);
  return p;
}

void read_output_section(Outputs& o, const std::string& section, const toml::node& n,
                         const std::string& source) {
  if (section == "figure") {
    o.figures = read_list(section, figure_keys(), n, source);
    for (std::size_t i = 0; i < o.figures.size(); ++i)
      figure_pixels(o.figures[i], source + ": figure[" + std::to_string(i) + "].width",
                    source + ": figure[" + std::to_string(i) + "].height");
  } else if (section == "movie") {
    o.movies = read_list(section, movie_keys(), n, source);
    for (std::size_t i = 0; i < o.movies.size(); ++i)
      if (const std::string why = movie_layout_problem(o.movies[i], i); !why.empty())
        throw Error(source + ": " + why);
  } else if (section == "export") {
    o.exports = read_list(section, export_keys(), n, source);
    for (std::size_t i = 0; i < o.exports.size(); ++i)
      if (!o.exports[i].phases.empty() && !o.exports[i].snapshots())
        throw Error(source + ": export[" + std::to_string(i) +
                    "].phases chooses when particle snapshots are taken; " + "format = \"" +
                    o.exports[i].format +
                    "\" writes the fields: use format = \"vtk\" or \"lammps\", or leave phases out");
  } else {
    throw Error(source + ": [[" + section + "]] is not an output section");
  }
}

namespace {

template <class Spec>
void apply_output_flag(Spec& spec, const std::vector<keys::Key<Spec>>& table, const std::string& section,
                       const std::string& flag, const std::string& key, const std::string& value) {
  const auto it = std::find_if(table.begin(), table.end(), [&](const auto& k) { return k.key == key; });
  if (it == table.end()) throw Error("apply_output_flag: no [[" + section + "]] key " + key);
  const std::string where = flag + " " + value + " (" + section + "." + key + ")";
  const toml::table holder = parse_value(value, where);
  it->read(spec, *holder.get("v"), where);
}

}  // namespace

void apply_movie_flag(MovieSpec& m, const std::string& flag, const std::string& key,
                      const std::string& value) {
  apply_output_flag(m, movie_keys(), "movie", flag, key, value);
}

void apply_figure_flag(FigureSpec& f, const std::string& flag, const std::string& key,
                       const std::string& value) {
  apply_output_flag(f, figure_keys(), "figure", flag, key, value);
}

std::string movie_layout_problem(const MovieSpec& m, std::size_t index) {
  if (m.layout == "particles" || !m.underlay.empty()) return "";
  const std::string at = "movie[" + std::to_string(index) + "]";
  return at + ".layout = '" + m.layout + "' shows the underlay map, but " + at +
         ".underlay is not set: name a map, e.g. underlay = \"dn1\" (or n0), or use layout = \"particles\"";
}

std::vector<OutputKeyDoc> output_key_docs() {
  std::vector<OutputKeyDoc> out;
  add_docs(out, "figure", figure_keys());
  add_docs(out, "movie", movie_keys());
  add_docs(out, "export", export_keys());
  return out;
}

std::string output_keys_markdown() {
  std::ostringstream o;
  o << "\n# Outputs\n\n"
       "Output sections are arrays of tables (`[[figure]]`, `[[movie]]`, `[[export]]`, each may repeat). "
       "They say "
       "what a run produces; `vibrobed plan SCENE` shows what that takes (the reference run a Δ figure "
       "needs, the "
       "statistics, the movie's re-simulation, the cost). None of these keys is physics: changing a figure "
       "never "
       "re-runs a simulation whose results are already on disk.\n\n"
       "```toml\n[[figure]]\nfield = \"dn2\"       # Δn₂ panels of the bin nearest 3.5 D\nslices = [0, 4, 8, "
       "12, 16]\n\n"
       "[[movie]]\nseconds = 1.5        # simulated\nrate = 600           # samples per simulated second\n"
       "fps = 30\nsize = \"960x540\"\n```\n";
  std::string section;
  for (const auto& d : output_key_docs()) {
    const std::string sec = d.key.substr(0, d.key.find('.'));
    if (sec != section) {
      section = sec;
      o << "\n## [[" << sec << "]]\n\n| key | unit | default | range | meaning |\n|---|---|---|---|---|\n";
    }
    o << "| `" << d.key << "` | " << d.unit << " | " << d.def << " | " << d.range << " | " << d.doc << " |\n";
  }
  return o.str();
}

}  // namespace vb::scene

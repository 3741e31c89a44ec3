// The output sections [[figure]], [[movie]], [[export]]: one small key table per section (reader, unit,
// default, range, meaning), so that unknown keys get the nearest valid one and docs/scenes.md is generated.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "core/error.hpp"
#include "scene/outputs_read.hpp"

namespace vb::scene {
namespace {

std::string line_of(const toml::node& n) {
  const auto& src = n.source();
  return src.begin.line ? " (line " + std::to_string(src.begin.line) + ")" : "";
}

double number(const toml::node& n, const std::string& where, double lo, double hi) {
  double v;
  if (auto d = n.value_exact<double>())
    v = *d;
  else if (auto i = n.value_exact<std::int64_t>())
    v = static_cast<double>(*i);
  else
    throw Error(where + " must be a number");
  if (!(v >= lo && v <= hi)) {
    std::ostringstream o;
    o << where << " = " << v << " is out of range: allowed " << lo << " … " << hi;
    throw Error(o.str());
  }
  return v;
}

int integer(const toml::node& n, const std::string& where, int lo, int hi) {
  const double v = number(n, where, lo, hi);
  if (std::floor(v) != v) throw Error(where + " must be an integer");
  return static_cast<int>(v);
}

bool boolean(const toml::node& n, const std::string& where) {
  if (auto b = n.value_exact<bool>()) return *b;
  throw Error(where + " must be true or false");
}

std::string text(const toml::node& n, const std::string& where,
                 const std::vector<std::string>& allowed = {}) {
  auto v = n.value_exact<std::string>();
  if (!v) throw Error(where + " must be a string");
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
    std::string a;
    for (const auto& x : allowed) a += (a.empty() ? "" : ", ") + (x.empty() ? "\"\"" : x);
    throw Error(where + " = '" + *v + "' is not allowed: choose one of " + a);
  }
  return *v;
}

// A figure side in px: 0 (the default) or what the renderer draws (render/figure.hpp: 200 … 8000).
int figure_side(const toml::node& n, const std::string& where) {
  const int v = integer(n, where, 0, 8000);
  if (v != 0 && v < 200) throw Error(where + " = " + std::to_string(v) + " is out of range: allowed 0 (default) or 200 … 8000");
  return v;
}

template <class Spec>
struct OutKey {
  std::string key, unit, def, range, doc;
  std::function<void(Spec&, const toml::node&, const std::string&)> read;
};

const std::vector<OutKey<FigureSpec>>& figure_keys() {
  using F = FigureSpec;
  static const std::vector<OutKey<F>> k = {
      {"field", "", "'dn2'", "field name",
       "field drawn: a map (dn1, dk1, dn2, dk2, n0, k0, p1, …; two-intruder maps take the bin) or 'force' "
       "(Fig 5)",
       [](F& f, const toml::node& n, const std::string& w) {
         f.field = text(n, w);
         if (f.field.empty()) throw Error(w + " is empty: name a field, e.g. dn2 or force");
       }},
      {"slices", "", "[0, 4, 8, 12, 16]", "0 … 19 each", "phase slices k of the panels (ωt = 2πk/20)",
       [](F& f, const toml::node& n, const std::string& w) {
         const auto* a = n.as_array();
         if (!a || a->empty()) throw Error(w + " must be a non-empty list of slices, e.g. [0, 4, 8, 12, 16]");
         f.slices.clear();
         for (const auto& e : *a) f.slices.push_back(integer(e, w, 0, 19));
       }},
      {"bin", "", "-1", "-1 … 100000",
       "separation bin of two-intruder maps (-1: the bin nearest 3.5 D that has data)",
       [](F& f, const toml::node& n, const std::string& w) { f.bin = integer(n, w, -1, 100000); }},
      {"file", "", "''", "file name", "PNG name under DIR/figures/ (default: the field's name)",
       [](F& f, const toml::node& n, const std::string& w) {
         f.file = text(n, w);
         if (f.file.find('/') != std::string::npos)
           throw Error(w + " = '" + f.file + "' must be a bare file name");
       }},
      {"colormap", "", "''", "viridis | coolwarm | gray",
       "colormap ('': coolwarm for Δ maps, viridis otherwise)",
       [](F& f, const toml::node& n, const std::string& w) {
         f.colormap = text(n, w, {"", "viridis", "coolwarm", "gray"});
       }},
      {"limit", "", "(derived)", "> 0",
       "colour limit: ±L for Δ maps, the top for the others (default: 99.5 % quantile)",
       [](F& f, const toml::node& n, const std::string& w) { f.limit = number(n, w, 1e-300, 1e300); }},
      {"smooth", "", "false", "true/false", "interpolate between pixel centres instead of drawing pixels",
       [](F& f, const toml::node& n, const std::string& w) { f.smooth = boolean(n, w); }},
      {"arrows", "", "'auto'", "auto | on | off", "shock-front arrows on K maps",
       [](F& f, const toml::node& n, const std::string& w) {
         f.arrows = text(n, w, {"auto", "on", "off"});
       }},
      {"layers", "d", "15", "1 … 1000", "height shown, in host diameters",
       [](F& f, const toml::node& n, const std::string& w) { f.layers = integer(n, w, 1, 1000); }},
      {"margin", "D", "3.5", "0 … 1000", "width shown beyond the intruders, in intruder diameters",
       [](F& f, const toml::node& n, const std::string& w) { f.margin = number(n, w, 0, 1000); }},
      {"width", "px", "0", "0, or 200 … 8000", "figure width (0: the figure's default)",
       [](F& f, const toml::node& n, const std::string& w) { f.width = figure_side(n, w); }},
      {"height", "px", "0", "0, or 200 … 8000", "figure height of the force figure (0: its default)",
       [](F& f, const toml::node& n, const std::string& w) { f.height = figure_side(n, w); }},
      {"with", "", "''", "folder",
       "second run folder for the force inset, e.g. the e = 0.7 run (relative to the working directory)",
       [](F& f, const toml::node& n, const std::string& w) { f.with = text(n, w); }},
      {"labels", "", "[]", "one or two names",
       "legend names of this run and of `with`, e.g. [\"e = 0.9\", \"e = 0.7\"]",
       [](F& f, const toml::node& n, const std::string& w) {
         const auto* a = n.as_array();
         if (!a || a->size() > 2) throw Error(w + " must be a list of one or two names");
         f.labels.clear();
         for (const auto& x : *a) f.labels.push_back(text(x, w));
       }},
  };
  return k;
}

const std::vector<OutKey<MovieSpec>>& movie_keys() {
  using M = MovieSpec;
  static const std::vector<OutKey<M>> k = {
      {"start", "s", "0", "0 … 100000",
       "where the movie begins, in simulated seconds after measurement begins (whole cycles)",
       [](M& m, const toml::node& n, const std::string& w) { m.start = number(n, w, 0, 1e5); }},
      {"seconds", "s", "1", "> 0 … 100000", "simulated time recorded",
       [](M& m, const toml::node& n, const std::string& w) {
         m.seconds = number(n, w, 0, 1e5);
         if (!(m.seconds > 0)) throw Error(w + " must be positive");
       }},
      {"rate", "1/s", "600", "> 0 … 1000000",
       "samples per simulated second (a whole number per cycle dividing the steps per cycle)",
       [](M& m, const toml::node& n, const std::string& w) {
         m.rate = number(n, w, 0, 1e6);
         if (!(m.rate > 0)) throw Error(w + " must be positive");
       }},
      {"fps", "1/s", "30", "> 0 … 1000", "playback frames per second of movie.mp4",
       [](M& m, const toml::node& n, const std::string& w) {
         m.fps = number(n, w, 0, 1000);
         if (!(m.fps > 0)) throw Error(w + " must be positive");
       }},
      {"size", "px", "'1280x720'", "WxH, even", "frame size",
       [](M& m, const toml::node& n, const std::string& w) {
         m.size = text(n, w);
         int a = 0, b = 0;
         char x = 0;
         if (std::sscanf(m.size.c_str(), "%d%c%d", &a, &x, &b) != 3 || (x != 'x' && x != 'X') || a <= 0 ||
             b <= 0)
           throw Error(w + " = '" + m.size + "' must look like 1280x720");
       }},
      {"speed", "", "false", "true/false", "colour hosts by speed",
       [](M& m, const toml::node& n, const std::string& w) { m.speed = boolean(n, w); }},
      {"bar", "", "false", "true/false", "phase bar instead of the dial",
       [](M& m, const toml::node& n, const std::string& w) { m.bar = boolean(n, w); }},
      {"underlay", "", "''", "map name",
       "map drawn under the disks at the frame's phase slice (dk2, dn1, n0, …; a two-intruder map without _b<K> "
       "shows the bin of the frame's separation), with the shock front of that slice",
       [](M& m, const toml::node& n, const std::string& w) { m.underlay = text(n, w); }},
      {"underlay_statistics", "", "'final'", "final | running",
       "final: the finished statistics, drawn in a second pass after the analysis; running: the statistics as "
       "they accumulate (one pass; the movie must lie inside the measured window)",
       [](M& m, const toml::node& n, const std::string& w) {
         m.underlay_statistics = text(n, w, {"final", "running"});
       }},
      {"underlay_cycles", "", "30", "1 … 100000", "running: measured cycles between updates of the map",
       [](M& m, const toml::node& n, const std::string& w) { m.underlay_cycles = integer(n, w, 1, 100000); }},
      {"limit", "", "(derived)", "> 0",
       "colour limit of the underlay: ±L for Δ maps, the top for the others (default: the figures' rule, fixed "
       "for the whole movie; values beyond it saturate, marked on the colour bar)",
       [](M& m, const toml::node& n, const std::string& w) { m.limit = number(n, w, 1e-300, 1e300); }},
      {"layers", "d", "15", "0 … 1000",
       "height shown, in host diameters above the floor's lowest position; the camera then follows the "
       "intruders (0: the whole width, the height following from the frame's aspect)",
       [](M& m, const toml::node& n, const std::string& w) { m.layers = integer(n, w, 0, 1000); }},
      {"mp4", "", "true", "true/false",
       "also encode movie.mp4 (when ffmpeg is installed; else the command is printed)",
       [](M& m, const toml::node& n, const std::string& w) { m.mp4 = boolean(n, w); }},
  };
  return k;
}

const std::vector<OutKey<ExportSpec>>& export_keys() {
  using E = ExportSpec;
  static const std::vector<OutKey<E>> k = {
      {"format", "", "'npy'", "npy | vtk | lammps",
       "npy: the fields as NumPy arrays with index.json; vtk: particle snapshots (.vtp each, particles.pvd, "
       "arrays radius, velocity, species) for ParaView; lammps: dump text for OVITO; in DIR/export/<format>/",
       [](E& e, const toml::node& n, const std::string& w) {
         e.format = text(n, w, {"npy", "vtk", "lammps"});
       }},
      {"start", "s", "0", "0 … 100000",
       "vtk, lammps: first snapshot, in simulated seconds after measurement begins (whole cycles)",
       [](E& e, const toml::node& n, const std::string& w) { e.start = number(n, w, 0, 1e5); }},
      {"encoding", "", "'binary'", "binary | ascii",
       "vtk: binary (appended raw data, compact and exact) or ascii (readable text, 17 digits)",
       [](E& e, const toml::node& n, const std::string& w) { e.encoding = text(n, w, {"binary", "ascii"}); }},
      {"seconds", "s", "1", "> 0 … 100000", "vtk, lammps: simulated time of snapshots",
       [](E& e, const toml::node& n, const std::string& w) {
         e.seconds = number(n, w, 0, 1e5);
         if (!(e.seconds > 0)) throw Error(w + " must be positive");
       }},
      {"rate", "1/s", "30", "> 0 … 1000000",
       "vtk, lammps: snapshots per simulated second (a whole number per cycle dividing the steps per cycle)",
       [](E& e, const toml::node& n, const std::string& w) {
         e.rate = number(n, w, 0, 1e6);
         if (!(e.rate > 0)) throw Error(w + " must be positive");
       }},
      {"fields", "", "[]", "field names", "fields to export (empty: every field the run wrote)",
       [](E& e, const toml::node& n, const std::string& w) {
         const auto* a = n.as_array();
         if (!a) throw Error(w + " must be a list of field names, e.g. [\"dn1\", \"force_md\"]");
         e.fields.clear();
         for (const auto& x : *a) e.fields.push_back(text(x, w));
       }},
  };
  return k;
}

template <class Spec>
std::vector<Spec> read_list(const std::string& sec, const std::vector<OutKey<Spec>>& keys,
                            const toml::node& n, const std::string& source) {
  const toml::array* a = n.as_array();
  if (!a || !a->is_array_of_tables())
    throw Error(source + ": " + sec + " must be written as [[" + sec + "]] tables (one per " + sec + ")");
  std::vector<Spec> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& t = *(*a)[i].as_table();
    Spec spec;
    for (auto&& [kk, kv] : t) {
      const std::string key(kk.str());
      const std::string where = source + ": " + sec + "[" + std::to_string(i) + "]." + key + line_of(kv);
      const auto it = std::find_if(keys.begin(), keys.end(), [&](const auto& k) { return k.key == key; });
      if (it == keys.end()) {
        std::vector<std::string> names;
        for (const auto& k : keys) names.push_back(k.key);
        const std::string near = nearest(key, names);
        throw Error(source + ": unknown key " + sec + "." + key + " in [[" + sec + "]] " + std::to_string(i) +
                    line_of(kv) + (near.empty() ? "" : "; did you mean " + sec + "." + near + "?"));
      }
      it->read(spec, kv, where);
    }
    out.push_back(spec);
  }
  return out;
}

template <class Spec>
void add_docs(std::vector<OutputKeyDoc>& out, const std::string& sec, const std::vector<OutKey<Spec>>& keys) {
  for (const auto& k : keys) out.push_back({sec + "." + k.key, k.unit, k.def, k.range, k.doc});
}

}  // namespace

const std::vector<std::string>& output_sections() {
  static const std::vector<std::string> s = {"figure", "movie", "export"};
  return s;
}

void read_output_section(Outputs& o, const std::string& section, const toml::node& n,
                         const std::string& source) {
  if (section == "figure") {
    o.figures = read_list(section, figure_keys(), n, source);
  } else if (section == "movie") {
    o.movies = read_list(section, movie_keys(), n, source);
  } else if (section == "export") {
    o.exports = read_list(section, export_keys(), n, source);
  } else {
    throw Error(source + ": [[" + section + "]] is not an output section");
  }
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

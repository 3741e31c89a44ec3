// `vibrobed render DIR`: the paper's figures from the Fields a run saved, without simulating.
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/render_commands.hpp"
#include "core/error.hpp"
#include "core/field_names.hpp"
#include "io/atomic_file.hpp"
#include "io/run_folder.hpp"
#include "io/run_lock.hpp"
#include "pipeline/figures.hpp"
#include "render/figure.hpp"
#include "viewer/source.hpp"
#include "viewer/view_frame.hpp"

namespace vb::app {
namespace {

// The PNG written, its folder made first, and its name and size said.
void write_image(const std::string& path, const io::Image& img) {
  if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty())
    io::make_dirs(parent.string());
  io::write_png(path, img);
  std::printf("  %s (%d×%d)\n", path.c_str(), img.width, img.height);
}

// The view a viewer saved, drawn alone: the pixels the viewer showed outside its panel.
int render_saved_view(const RenderOptions& o) {
  if (!o.field.empty() || !o.with.empty())
    throw Error("--view draws the saved view; leave out --field and --with (the view names its field)");
  viewer::ViewState v = viewer::read_view(o.view);
  if (o.width) v.width = o.width;
  if (o.height) v.height = o.height;
  viewer::RunDirSource src(o.dir);
  std::uint64_t version = 0;
  const auto fs = src.fields(&version);
  if (!fs->find(v.field_name()))
    throw Error(o.view + " shows field " + v.field_name() + ", which " + o.dir + "/fields lacks");
  render::Canvas canvas;
  std::printf("vibrobed render: OpenGL %s on %s\n", canvas.gl().version().c_str(),
              canvas.gl().renderer().c_str());
  write_image(o.out.empty() ? o.dir + "/figures/view.png" : o.out, viewer::render_view(canvas, *fs, v));
  return 0;
}

}  // namespace

void check_png_name(const std::string& path, const std::string& flag) {
  const std::string ext = std::filesystem::path(path).extension().string();
  std::string lower;
  for (const char c : ext) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (lower != ".png")
    throw Error(flag + " " + path + ": vibrobed writes images as PNG only (" +
                (ext.empty() ? std::string("this name has no extension") : "'" + ext + "' is not PNG") +
                "): name the file NAME.png");
}

namespace {

// Into DIR/figures: the folder's lock, held while drawing; elsewhere: only not while a run writes the fields.
// An --out never replaces what a run reads (its fields, checkpoint, summary), nor the --view drawn.
std::optional<io::RunLock> lock_for(const RenderOptions& o) {
  if (!std::filesystem::is_directory(o.dir))
    throw Error("run folder " + o.dir + " does not exist: give the --out folder of a finished run");
  std::optional<io::RunLock> lock;
  if (o.out.empty()) {
    lock.emplace(o.dir);
  } else {
    io::check_output_file(o.out, "--out", o.view.empty() ? std::vector<std::string>{} : std::vector{o.view});
    io::RunLock::check_free(o.dir);
    // Before anything is read or drawn: the name says what the bytes will be.
    check_png_name(o.out, "--out");
  }
  return lock;
}

// Two-intruder maps take the bin asked for, else the one `vibrobed run` draws for the same figure
// (pipeline::figure_field: of the bins with that map, the nearest 3.5 D).
std::string resolved(const render::FieldSet& run, const RenderOptions& o, const std::string& field) {
  scene::FigureSpec f;
  f.field = field;
  f.bin = o.bin;
  return pipeline::figure_field(run, f);
}

// --field's figure, checked before the GL context opens: a name that is no figure vibrobed draws, or a map
// the run lacks, is refused.
std::string asked_figure(const render::FieldSet& run, const RenderOptions& o) {
  const std::string n = resolved(run, o, o.field);
  const fields::Need need = fields::need(n);
  if (need.intruders < 0)
    throw Error("--field " + o.field + " is not a field vibrobed draws: choose " +
                fields::figure_fields_text());
  if (need.map) run.require(n, "--field " + o.field);
  return n;
}

// Without --field: every standard figure the folder has the fields of (a note for each two-intruder map it
// lacks), refused when it has none.
std::vector<std::string> standard_figures(const render::FieldSet& run, const RenderOptions& o) {
  const bool pair = run.find("force_md") || run.find("force_eos");
  std::vector<std::string> names;
  for (const char* field : {"dn1", "dk1", "dn2", "dk2"}) {
    const bool two = fields::parse_map(field).intruders == 2;
    if (two && !pair) continue;
    std::string n;
    try {
      n = resolved(run, o, field);
    } catch (const Error&) {
    }
    if (!n.empty() && run.find(n))
      names.push_back(n);
    else if (two)
      std::printf("  (no %s: the run has no %s maps%s)\n", field, field,
                  o.bin >= 0
                      ? (" for separation bin " + std::to_string(o.bin) + "; choose one with --bin").c_str()
                      : " in any separation bin");
  }
  if (pair) names.push_back("force");
  if (run.find("cluster_sizes")) names.push_back("clusters");
  if (names.empty()) {
    std::string have;
    for (const auto& n : run.names()) have += (have.empty() ? "" : ", ") + n;
    throw Error(o.dir +
                "/fields has none of the standard figures' fields (dn1, dk1, dn2_b<K>, dk2_b<K>, "
                "force_md, cluster_sizes); choose one with --field from: " +
                have);
  }
  return names;
}

scene::FigureSpec figure_spec(const RenderOptions& o, const std::string& name) {
  scene::FigureSpec f;
  f.field = name;
  f.slices = o.slices;
  f.bin = o.bin;
  f.width = o.width;
  f.height = o.height;
  f.width_mm = o.width_mm;
  f.height_mm = o.height_mm;
  f.dpi = o.dpi;
  f.colormap = o.colormap;
  f.limit = o.limit;
  f.smooth = o.smooth;
  f.arrows = o.arrows;
  f.layers = o.layers;
  f.margin = o.margin;
  return f;
}

}  // namespace

int render_command(const RenderOptions& o) {
  const std::optional<io::RunLock> lock = lock_for(o);
  if (!o.view.empty()) return render_saved_view(o);
  render::FieldSet run = render::FieldSet::load(o.dir);
  std::optional<render::FieldSet> other;
  if (!o.with.empty()) other = render::FieldSet::load(o.with);
  if (o.labels.size() > (other ? 2u : 1u))
    throw Error("--labels names DIR" + std::string(other ? " and --with" : "") + ": give at most " +
                (other ? "two" : "one"));
  if (!o.labels.empty()) run.set_label(o.labels[0]);
  if (o.labels.size() > 1) other->set_label(o.labels[1]);
  if (o.arrows != "auto" && o.arrows != "on" && o.arrows != "off")
    throw Error("--arrows must be auto, on or off (got '" + o.arrows + "')");
  const std::vector<std::string> names =
      o.field.empty() ? standard_figures(run, o) : std::vector<std::string>{asked_figure(run, o)};
  if (!o.out.empty() && names.size() > 1) throw Error("--out names one file: give --field as well");

  render::Canvas canvas;
  std::printf("vibrobed render: OpenGL %s on %s\n", canvas.gl().version().c_str(),
              canvas.gl().renderer().c_str());
  for (const auto& name : names) {
    const io::Image img = pipeline::draw_figure(canvas, run, figure_spec(o, name), other ? &*other : nullptr);
    const std::string path = o.out.empty() ? o.dir + "/figures/" + name + ".png" : o.out;
    write_image(path, img);
  }
  return 0;
}

}  // namespace vb::app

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

std::string bin_suffix(const std::string& field, int bin) {
  const fields::MapName k = fields::parse_map(field);
  return k.known && k.intruders == 2 && k.bin < 0 ? field + "_b" + std::to_string(bin) : field;
}

}  // namespace

namespace {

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
  const io::Image img = viewer::render_view(canvas, *fs, v);
  std::string path = o.out;
  if (path.empty()) {
    io::make_dirs(o.dir + "/figures");
    path = o.dir + "/figures/view.png";
  } else if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty()) {
    io::make_dirs(parent.string());
  }
  io::write_png(path, img);
  std::printf("  %s (%d×%d)\n", path.c_str(), img.width, img.height);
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

int render_command(const RenderOptions& o) {
  if (!std::filesystem::is_directory(o.dir))
    throw Error("run folder " + o.dir + " does not exist: give the --out folder of a finished run");
  // Into DIR/figures: the folder's lock, held while drawing; elsewhere: only not while a run writes the
  // fields. An --out never replaces what a run reads (its fields, checkpoint, summary), nor the --view drawn.
  std::optional<io::RunLock> lock;
  if (o.out.empty()) {
    lock.emplace(o.dir);
  } else {
    io::check_output_file(o.out, "--out", o.view.empty() ? std::vector<std::string>{} : std::vector{o.view});
    io::RunLock::check_free(o.dir);
    // Before anything is read or drawn: the name says what the bytes will be.
    check_png_name(o.out, "--out");
  }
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

  // The bin the two-intruder figures show: asked for, else the one holding 3.5 D from the force table.
  int bin = o.bin;
  if (bin < 0) {
    const Field* table = run.find("force_md");
    if (!table) table = run.find("force_eos");
    bin = table ? render::default_bin(run, *table) : 3;
  }
  std::vector<std::string> names;
  if (!o.field.empty()) {
    const bool plot =
        o.field == "force" || o.field == "clusters" || o.field == "halo_profile" || o.field == "separation";
    names.push_back(plot ? o.field : bin_suffix(o.field, bin));
  } else {
    for (std::string n : {"dn1", "dk1", "dn2", "dk2"}) {
      n = bin_suffix(n, bin);
      if (run.find(n))
        names.push_back(n);
      else if (n.find("_b") != std::string::npos && run.find("force_md"))
        std::printf("  (no %s: the run has no maps for separation bin %d; choose one with --bin)\n",
                    n.c_str(), bin);
    }
    if (run.find("force_md") || run.find("force_eos")) names.push_back("force");
    if (run.find("cluster_sizes")) names.push_back("clusters");
    if (names.empty()) {
      std::string have;
      for (const auto& n : run.names()) have += (have.empty() ? "" : ", ") + n;
      throw Error(o.dir + "/fields has none of the standard figures' fields (dn1, dk1, dn2_b" +
                  std::to_string(bin) + ", dk2_b" + std::to_string(bin) +
                  ", force_md, cluster_sizes); choose one with --field from: " + have);
    }
  }
  if (!o.out.empty() && names.size() > 1) throw Error("--out names one file: give --field as well");

  render::Canvas canvas;
  std::printf("vibrobed render: OpenGL %s on %s\n", canvas.gl().version().c_str(),
              canvas.gl().renderer().c_str());
  for (const auto& name : names) {
    scene::FigureSpec f;
    f.field = name;
    f.slices = o.slices;
    f.bin = o.bin;
    f.width = o.width;
    f.height = o.height;
    f.colormap = o.colormap;
    f.limit = o.limit;
    f.smooth = o.smooth;
    f.arrows = o.arrows;
    f.layers = o.layers;
    f.margin = o.margin;
    const io::Image img = pipeline::draw_figure(canvas, run, f, other ? &*other : nullptr);
    std::string path = o.out;
    if (path.empty()) {
      io::make_dirs(o.dir + "/figures");
      path = o.dir + "/figures/" + name + ".png";
    } else if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty()) {
      io::make_dirs(parent.string());
    }
    io::write_png(path, img);
    std::printf("  %s (%d×%d)\n", path.c_str(), img.width, img.height);
  }
  return 0;
}

}  // namespace vb::app

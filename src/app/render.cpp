// `vibrobed render DIR`: the paper's figures from the Fields a run saved, without simulating.
#include <cstdio>
#include <filesystem>

#include "app/render_commands.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "render/figure.hpp"
#include "viewer/source.hpp"
#include "viewer/view_frame.hpp"

namespace vb::app {
namespace {

std::string bin_suffix(const std::string& field, int bin) {
  const render::FieldKind k = render::parse_field_name(field);
  return k.known && k.intruders == 2 && k.bin < 0 ? field + "_b" + std::to_string(bin) : field;
}

}  // namespace

namespace {

// The view a viewer saved, drawn alone: the pixels the viewer showed outside its panel.
int render_view_command(const RenderOptions& o) {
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
  std::printf("vibrobed render: OpenGL %s on %s\n", canvas.gl().version().c_str(), canvas.gl().renderer().c_str());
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

int render_command(const RenderOptions& o) {
  if (!std::filesystem::is_directory(o.dir))
    throw Error("run folder " + o.dir + " does not exist: give the --out folder of a finished run");
  if (!o.view.empty()) return render_view_command(o);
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
    names.push_back(o.field == "force" ? o.field : bin_suffix(o.field, bin));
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
    if (names.empty()) {
      std::string have;
      for (const auto& n : run.names()) have += (have.empty() ? "" : ", ") + n;
      throw Error(o.dir + "/fields has none of the standard figures' fields (dn1, dk1, dn2_b" +
                  std::to_string(bin) + ", dk2_b" + std::to_string(bin) +
                  ", force_md); choose one with --field from: " + have);
    }
  }
  if (!o.out.empty() && names.size() > 1) throw Error("--out names one file: give --field as well");

  render::Canvas canvas;
  std::printf("vibrobed render: OpenGL %s on %s\n", canvas.gl().version().c_str(),
              canvas.gl().renderer().c_str());
  for (const auto& name : names) {
    io::Image img;
    if (name == "force") {
      render::ForceFigureOptions fo;
      fo.bin = o.bin;
      if (o.width) fo.width = o.width;
      if (o.height) fo.height = o.height;
      img = render::render_force_figure(canvas, run, other ? &*other : nullptr, fo);
    } else {
      render::MapFigureOptions mo;
      mo.field = name;
      mo.slices = o.slices;
      if (o.width) mo.width = o.width;
      if (!o.colormap.empty()) mo.colormap = render::colormap_by_name(o.colormap);
      mo.limit = o.limit;
      mo.smooth = o.smooth;
      mo.arrows = o.arrows == "on"    ? render::Toggle::on
                  : o.arrows == "off" ? render::Toggle::off
                                      : render::Toggle::automatic;
      mo.layers = o.layers;
      mo.margin_d = o.margin;
      img = render::render_map_figure(canvas, run, mo);
    }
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

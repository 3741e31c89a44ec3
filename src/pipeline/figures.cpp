#include "pipeline/figures.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "render/figure.hpp"

namespace vb::pipeline {

std::string figure_field(const render::FieldSet& run, const scene::FigureSpec& f) {
  const fields::MapName m = fields::parse_map(f.field);
  if (f.field == "force" || f.field == "halo_profile" || f.field == "separation" || m.intruders != 2 ||
      m.bin >= 0)
    return f.field;
  if (f.bin >= 0) return fields::map_name(fields::map_quantity(m), 2, f.bin);
  std::vector<int> have;
  for (const auto& n : run.names()) {
    const fields::MapName x = fields::parse_map(n);
    if (x.known && x.bin >= 0 && x.delta == m.delta && x.quantity == m.quantity && x.intruders == 2)
      have.push_back(x.bin);
  }
  const int bin = fields::nearest_default_bin(have);
  if (bin < 0)
    throw Error("figure field = '" + f.field +
                "': the run has no separation bin with maps (every phase slice "
                "needs samples): run longer (--seconds) or raise stats.max_separation");
  return fields::map_name(fields::map_quantity(m), 2, bin);
}

namespace {

// The size and layout scale of a plot figure (force, clusters, the panels): a print width without a height
// gets 2/3 of it (the screen default's 900 × 600).
template <class Options>
void size_plot(Options& o, const scene::FigurePixels& px) {
  if (px.width) o.width = px.width;
  if (px.height)
    o.height = px.height;
  else if (px.dpi > 0 && px.width)
    o.height = static_cast<int>(std::lround(px.width * 2.0 / 3.0));
  o.print.dpi = px.dpi;
}

}  // namespace

io::Image draw_figure(render::Canvas& c, render::FieldSet& run, const scene::FigureSpec& f,
                      render::FieldSet* other) {
  if (!f.labels.empty()) run.set_label(f.labels[0]);
  if (other && f.labels.size() > 1) other->set_label(f.labels[1]);
  const scene::FigurePixels px = scene::figure_pixels(f);
  if (f.field == "force") {
    render::ForceFigureOptions fo;
    fo.bin = f.bin;
    size_plot(fo, px);
    return render::render_force_figure(c, run, other, fo);
  }
  if (f.field == "clusters") {
    render::ClusterFigureOptions co;
    size_plot(co, px);
    return render::render_cluster_figure(c, run, other, co);
  }
  if (f.field == "halo_profile" || f.field == "separation") {
    render::PanelFigureOptions po;
    size_plot(po, px);
    return f.field == "halo_profile" ? render::render_halo_profile_figure(c, run, po)
                                     : render::render_separation_figure(c, run, po);
  }
  render::MapFigureOptions mo;
  mo.field = figure_field(run, f);
  mo.slices = f.slices;
  if (px.width) mo.width = px.width;
  mo.print.dpi = px.dpi;
  if (!f.colormap.empty()) mo.colormap = render::colormap_by_name(f.colormap);
  mo.limit = f.limit;
  mo.smooth = f.smooth;
  mo.arrows = f.arrows == "on"    ? render::Toggle::on
              : f.arrows == "off" ? render::Toggle::off
                                  : render::Toggle::automatic;
  mo.layers = f.layers;
  mo.margin_d = f.margin;
  return render::render_map_figure(c, run, mo);
}

}  // namespace vb::pipeline

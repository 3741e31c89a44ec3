// `vibrobed render-sweep`: the held-pair force curve (issue 24) from saved fields, without simulating.
#include <cstdio>
#include <filesystem>

#include "app/render_commands.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/png.hpp"
#include "render/figure.hpp"

namespace vb::app {

int render_sweep_command(const SweepOptions& o) {
  check_png_name(o.out, "--out");
  render::check_sweep_figure({o.width, o.height});
  if (o.labels.size() > 2)
    throw Error("--labels names at most two series, got " + std::to_string(o.labels.size()));
  if (!o.free_with.empty() && o.held_with.empty())
    throw Error("--free-with belongs to a second series: give its held runs with --held-with too");
  // Every folder is read before anything is drawn: a missing field is one error naming its folder.
  std::vector<render::FieldSet> frees;
  frees.reserve(2);
  std::vector<render::SweepSeries> series;
  auto add = [&](const std::vector<std::string>& held, const std::string& free) {
    render::SweepSeries s;
    for (const std::string& d : held) s.held.push_back(render::FieldSet::load(d));
    if (!free.empty()) {
      frees.push_back(render::FieldSet::load(free));
      s.free = &frees.back();
    }
    if (o.labels.size() > series.size()) s.label = o.labels[series.size()];
    series.push_back(std::move(s));
  };
  add(o.held, o.free);
  if (!o.held_with.empty()) add(o.held_with, o.free_with);
  render::Canvas canvas;
  const io::Image img = render::render_sweep_figure(canvas, series, {o.width, o.height});
  if (const auto parent = std::filesystem::path(o.out).parent_path(); !parent.empty())
    io::make_dirs(parent.string());
  io::write_png(o.out, img);
  std::printf("  %s (%d×%d)\n", o.out.c_str(), img.width, img.height);
  return 0;
}

}  // namespace vb::app

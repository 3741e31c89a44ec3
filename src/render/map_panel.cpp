#include "render/map_panel.hpp"

#include <cmath>
#include <vector>

#include "core/field_names.hpp"
#include "render/figure.hpp"
#include "render/markers.hpp"

namespace vb::render {
namespace {
const Rgba kIntruder = Rgba::hex(0x141414);
}  // namespace

PanelDrawn draw_map_panel(Canvas& c, const View& v, const FieldSet& fs, const Field& map, int slice,
                          const PanelStyle& s) {
  PanelDrawn out;
  if (s.draw_field) {
    Grid grid = map_grid(map, slice);
    if (s.mask_occupied) {
      const std::vector<char> mask = occupied_pixels(fs, map, slice);
      for (std::size_t i = 0; i < mask.size(); ++i)
        if (mask[i]) {
          grid.values[i] = NAN;
          out.masked = true;
        }
    }
    c.draw_field(v, grid, s.field);
  }
  const fields::MapName kind = fields::parse_map(map.name);
  if (!s.draw_intruders || kind.intruders == 0) return out;
  const Field* iz = intruder_heights(fs, map);
  if (!iz) {
    out.intruders = false;
    return out;
  }
  const double z = series(*iz)[slice];
  if (!std::isfinite(z)) return out;
  const double d = fs.attr("intruder_diameter_m", 6e-3, &map);
  const double sep = right_intruder_x(fs, map);
  // The right one at its own mean height where the run recorded it (intruder_z2_b<K>), else at the left's.
  double z2 = NAN;
  if (kind.intruders == 2)
    if (const Field* iz2 = right_intruder_heights(fs, map)) {
      const std::vector<double> v2 = series(*iz2);
      if (slice >= 0 && slice < static_cast<int>(v2.size())) z2 = v2[slice];
    }
  std::vector<Disk> disks = {{0.f, static_cast<float>(z), static_cast<float>(0.5 * d), kIntruder}};
  if (std::isfinite(z2))
    disks.push_back({static_cast<float>(sep), static_cast<float>(z2), static_cast<float>(0.5 * d),
                     kIntruder.with_alpha(0.45f)});
  DiskStyle ds;
  ds.edge_px = 1;
  ds.edge = Rgba::hex(0xffffff, 0.9f);
  c.draw_disks(v, disks, ds);
  if (std::isfinite(z2)) {
    Overlay& o = c.overlay();
    if (s.clip_outline) o.push_clip(v.px);
    intruder_outline(o, v, sep, z2, 0.5 * d, kIntruder, 1.2f, true);
    if (s.clip_outline) o.pop_clip();
  }
  return out;
}

}  // namespace vb::render

// The maps of the analysis: every quantity's map in a frame, its Δ against the reference profile, the EOS
// pressure, and the reference's maps and profiles (the quantity table's rows, core/quantities.hpp).
#include <algorithm>
#include <cmath>

#include "core/field_names.hpp"
#include "core/occupancy.hpp"
#include "core/quantities.hpp"
#include "stats/analysis_fields.hpp"
#include "stats/eos.hpp"

namespace vb::stats::detail {

Field map_field(const std::string& name, const std::string& label, const std::string& units, const Config& c,
                bool relative, const MapSource& src, std::size_t comp, double scale) {
  Field f{name, label, units, {slice_axis(c), z_axis(c), x_axis(c, relative)}, {}, {}, 0, 0, {}};
  f.value.resize(f.size());
  f.error.resize(f.size());
  std::vector<double> neff;
  double samples = 0;
  const std::size_t p = plane(c);
  for (int k = 0; k < c.slices; ++k) {
    const std::size_t g = src.group(k);
    samples += src.b->weight(g);
    for (std::size_t e = 0; e < p; ++e) {
      const Estimate m = src.b->estimate(g, e, comp);
      f.value[k * p + e] = m.mean * scale;
      f.error[k * p + e] = m.error * scale;
      if (m.error > 0) neff.push_back(m.n_effective);
    }
  }
  f.samples = samples / c.slices;
  f.n_effective = median(neff);
  common_attrs(f, c);
  return f;
}

// The x-averaged reference profile [slice, z] of component comp.
Field profile_field(const std::string& name, const std::string& label, const std::string& units,
                    const Config& c, const BlockSums& b, std::size_t comp, double scale) {
  Field f{name, label, units, {slice_axis(c), z_axis(c)}, {}, {}, 0, 0, {}};
  f.value.resize(f.size());
  f.error.resize(f.size());
  std::vector<double> neff;
  double samples = 0;
  for (int k = 0; k < c.slices; ++k) {
    samples += b.weight(k);
    for (int r = 0; r < c.nz; ++r) {
      const Estimate m = b.estimate(k, r, comp);
      f.value[k * c.nz + r] = m.mean * scale;
      f.error[k * c.nz + r] = m.error * scale;
      if (m.error > 0) neff.push_back(m.n_effective);
    }
  }
  f.samples = samples / c.slices;
  f.n_effective = median(neff);
  common_attrs(f, c);
  f.attrs["x_averaged"] = 1;
  return f;
}

// EOS pressure per pixel with its error from the errors of n and K and their covariance (same samples).
Field pressure_field(const std::string& name, const std::string& label, const Config& c, bool relative,
                     const MapSource& src) {
  Field f{name, label, "N/m", {slice_axis(c), z_axis(c), x_axis(c, relative)}, {}, {}, 0, 0, {}};
  f.value.resize(f.size());
  f.error.resize(f.size());
  const std::size_t p = plane(c);
  const double nc = c.n_c_per_pixel(), area = c.pixel * c.pixel;
  double clipped = 0, samples = 0;
  std::vector<double> neff;
  for (int k = 0; k < c.slices; ++k) {
    const std::size_t g = src.group(k);
    samples += src.b->weight(g);
    for (std::size_t e = 0; e < p; ++e) {
      const Estimate n = src.b->estimate(g, e, 0), kk = src.b->estimate(g, e, 1);
      const Pressure pr = eos_pressure(n.mean, kk.mean, nc, c.eos_clip, area);
      const double cov = src.b->covariance(g, e);
      const double var = pr.dp_dn * pr.dp_dn * n.error * n.error + pr.dp_dk * pr.dp_dk * kk.error * kk.error +
                         2.0 * pr.dp_dn * pr.dp_dk * cov;
      f.value[k * p + e] = pr.p;
      f.error[k * p + e] = std::isfinite(var) ? std::sqrt(std::max(0.0, var)) : kNaN;
      clipped += pr.clipped;
      if (kk.error > 0) neff.push_back(kk.n_effective);
    }
  }
  f.samples = samples / c.slices;
  f.n_effective = median(neff);
  common_attrs(f, c);
  f.attrs["n_c_per_pixel"] = nc;
  f.attrs["eos_clip"] = c.eos_clip;
  f.attrs["clipped_pixels"] = clipped;
  return f;
}

// run map − reference profile broadcast along x.
Field delta_field(const std::string& name, const std::string& label, const Field& map, const Field& profile,
                  const Config& c) {
  Field f = map;
  f.name = name;
  f.label = label;
  const std::size_t p = plane(c);
  for (int k = 0; k < c.slices; ++k)
    for (int r = 0; r < c.nz; ++r)
      for (int a = 0; a < c.nx; ++a) {
        const std::size_t i = k * p + static_cast<std::size_t>(r) * c.nx + a, j = k * c.nz + r;
        f.value[i] = map.value[i] - profile.value[j];
        f.error[i] = std::hypot(map.error[i], profile.error[j]);
      }
  f.attrs["reference_samples"] = profile.samples;
  f.attrs["reference_x_averaged"] = 1;
  return f;
}

std::vector<Field> frame_maps(Analysis& a, const Config& c, const MapSource& src, int frame,
                              const std::string& suffix, const Profiles* profiles, std::string_view whose) {
  const bool relative = frame > 0;
  const std::string sub(quantities::frame_subscript(frame));
  // "P" → "P₁ (EOS)": the frame's subscript after the symbol, then the row's note.
  auto label = [&](std::string_view symbol, std::string_view note = {}) {
    return std::string(symbol).append(sub).append(note);
  };
  std::vector<Field> maps, deltas;
  for (const quantities::Quantity& q : quantities::all()) {
    // A frictionless bed's maps have no rotation rows, and never had: no field and no note.
    if (!quantities::accumulated(
            q, static_cast<int>(src.b->components()) == quantities::accumulated_components(true)))
      continue;
    const std::string name = fields::map_name(std::string(q.stem), frame) + suffix;
    if (q.component < 0) {
      maps.push_back(pressure_field(name, label(q.label, q.label_note), c, relative, src));
      continue;
    }
    if (static_cast<std::size_t>(q.component) >= src.b->components()) {
      const std::string note =
          std::string(q.label) + " maps are absent: " + std::string(whose) +
          " were written by an earlier vibrobed, before it accumulated them (statistics layout 6)";
      if (std::find(a.notes.begin(), a.notes.end(), note) == a.notes.end()) a.notes.push_back(note);
      continue;
    }
    Field m = map_field(name, label(q.label, q.label_note), std::string(q.units), c, relative, src,
                        static_cast<std::size_t>(q.component), q.scale);
    if (frame > 0 && profiles && !q.delta_label.empty() &&
        static_cast<std::size_t>(q.component) < profiles->size())
      deltas.push_back(delta_field("d" + name, label(q.delta_label), m, (*profiles)[q.component], c));
    maps.push_back(std::move(m));
  }
  for (Field& m : maps) deltas.push_back(std::move(m));
  return deltas;
}

// Reference fields (n0, k0, p0, …, profiles) from a lab-frame observer.
void reference_fields(Analysis& a, const Config& c, const LabFrame& lab, Profiles& profiles,
                      bool of_reference) {
  const MapSource src{&lab.map(), 0, 1};
  for (Field& f : frame_maps(a, c, src, 0, "", nullptr,
                             of_reference ? "the reference's statistics" : "these statistics"))
    a.fields.push_back(std::move(f));
  profiles.clear();
  for (const quantities::Quantity& q : quantities::all()) {
    if (q.component < 0 || static_cast<std::size_t>(q.component) >= lab.profile().components()) continue;
    if (profiles.size() <= static_cast<std::size_t>(q.component)) profiles.resize(q.component + 1);
    profiles[q.component] =
        profile_field(fields::profile_name(std::string(q.stem)), std::string(q.label) + "₀(z), x-averaged",
                      std::string(q.units), c, lab.profile(), static_cast<std::size_t>(q.component), q.scale);
  }
  for (const Field& f : profiles) a.fields.push_back(f);
  const double hs = static_cast<double>(c.hosts) * lab.map().weight(0) * c.slices;
  if (hs > 0) add_scalar(a, "overflow_fraction_reference", "", lab.overflow() / hs, 0, 0, hs);
}

void occupancy_fields(Analysis& a, const Config& c) {
  std::vector<Field> masks;
  for (const Field& n : a.fields) {
    const fields::MapName kind = fields::parse_map(n.name);
    if (!kind.known || kind.delta || kind.intruders == 0 || fields::map_quantity(kind) != "n" ||
        n.axes.size() != 3)
      continue;
    fields::OccupancyInput in = fields::occupancy_input(
        kind.intruders, kind.bin, n, [&](const std::string& name) { return a.find(name); });
    in.host_diameter = c.host_diameter;
    in.intruder_diameter = c.intruder_diameter;
    const auto attr = [&](const char* key, double fallback) {
      const auto it = n.attrs.find(key);
      return it == n.attrs.end() ? fallback : it->second;
    };
    in.bin_lo = attr("bin_lo_m", 0);
    in.bin_hi = attr("bin_hi_m", 0);
    in.right_x = 0.5 * (in.bin_lo + in.bin_hi);
    Field m{fields::occupancy_name(kind.intruders, kind.bin),
            "pixels the intruder" + std::string(kind.intruders == 2 ? "s occupy" : " occupies") +
                " (1: within reach and more than 10 % below n̄₀)",
            "",
            n.axes,
            {},
            {},
            n.samples,
            0,
            n.attrs};
    m.value.assign(m.size(), 0.0);
    const std::size_t plane = n.axes[1].size() * n.axes[2].size();
    for (int k = 0; k < static_cast<int>(n.axes[0].size()); ++k) {
      const std::vector<char> mask = fields::occupied_pixels(in, k);
      for (std::size_t i = 0; i < plane; ++i) m.value[k * plane + i] = mask[i] ? 1.0 : 0.0;
    }
    masks.push_back(std::move(m));
  }
  for (Field& m : masks) a.fields.push_back(std::move(m));
}

}  // namespace vb::stats::detail

#include "stats/measures.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "stats/eos.hpp"

namespace vb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kShockDraws = 200;  // bootstrap draws of the shock height

// A [bin, slice] table shaped like `like`, NaN everywhere.
Field table_like(const Field& like, const std::string& name, const std::string& label,
                 const std::string& units) {
  Field f = like;
  f.name = name;
  f.label = label;
  f.units = units;
  f.value.assign(f.size(), kNaN);
  f.error.assign(f.size(), kNaN);
  return f;
}

Field bin_series_like(const Field& table, const std::string& name, const std::string& label,
                      const std::string& units) {
  Field f{name, label, units, {table.axes[0]}, {}, {}, table.samples, table.n_effective, table.attrs};
  f.value.assign(f.size(), kNaN);
  f.error.assign(f.size(), kNaN);
  return f;
}

// Rows whose centres lie within D/2 of height z (the rows an intruder at z occupies).
std::vector<int> rows_near(const Config& c, double z) {
  std::vector<int> r;
  if (!std::isfinite(z)) return r;
  for (int i = 0; i < c.nz; ++i)
    if (std::fabs(c.z_centre(i) - z) < 0.5 * c.intruder_diameter) r.push_back(i);
  return r;
}

int wrap(int a, int n) {
  return ((a % n) + n) % n;
}

struct MeanErr {
  double mean = kNaN, error = kNaN;
  int count = 0;
};

// Mean over the pixels (rows × columns) of slice k of a map, errors in quadrature.
MeanErr pixel_mean(const Config& c, const Field& map, int k, const std::vector<int>& rows,
                   const std::vector<int>& cols) {
  MeanErr m;
  double s = 0, v = 0;
  for (int r : rows)
    for (int a : cols) {
      const std::size_t i = map.offset({std::size_t(k), std::size_t(r), std::size_t(wrap(a, c.nx))});
      s += map.value[i];
      v += map.error.empty() ? 0.0 : map.error[i] * map.error[i];
      ++m.count;
    }
  if (m.count) {
    m.mean = s / m.count;
    m.error = std::sqrt(v) / m.count;
  }
  return m;
}

// The trapezoid ½ (F(k−1) + F(k)) of each bin's row of a [bin, slice] table (cyclic in k).
Field window_average(const Field& t, const std::string& name, const std::string& label) {
  Field w = table_like(t, name, label, t.units);
  const std::size_t bins = t.axes[0].size(), n = t.axes[1].size();
  for (std::size_t b = 0; b < bins; ++b)
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = b * n + k, j = b * n + (k + n - 1) % n;
      w.value[i] = 0.5 * (t.value[i] + t.value[j]);
      w.error[i] = 0.5 * std::hypot(t.error[i], t.error[j]);
    }
  w.attrs["window_phase_offset_slices"] = -0.5;
  return w;
}

// ΔK₂ between and outside the pair in slice k of bin K, into entry i of the tables: the columns entirely
// within (D + d)/2 of neither intruder, the right one anywhere in its bin [K D, (K + 1) D).
void dk2_gap(const Analysis& a, const Config& c, int K, const std::string& b, int k,
             const std::vector<int>& rr, std::size_t i, Field& between, Field& outside, Field& contrast) {
  const Field* dk2 = a.find("dk2" + b);
  const Field* k2 = a.find("k2" + b);
  const double contact = 0.5 * (c.intruder_diameter + c.host_diameter);
  const double gap_lo = contact, gap_hi = K * c.intruder_diameter - contact;
  if (!dk2 || !k2 || !(gap_hi > gap_lo)) return;
  const std::vector<int> in = columns_within(c, gap_lo, gap_hi);
  const double w = gap_hi - gap_lo, right = (K + 1) * c.intruder_diameter + contact;
  std::vector<int> out = columns_within(c, -contact - w, -contact);
  for (int col : columns_within(c, right, right + w)) out.push_back(col);
  if (in.empty() || out.empty()) return;
  const MeanErr bi = pixel_mean(c, *dk2, k, rr, in), bo = pixel_mean(c, *dk2, k, rr, out);
  const MeanErr ki = pixel_mean(c, *k2, k, rr, in), ko = pixel_mean(c, *k2, k, rr, out);
  between.value[i] = bi.mean;
  between.error[i] = bi.error;
  outside.value[i] = bo.mean;
  outside.error[i] = bo.error;
  contrast.value[i] = ki.mean - ko.mean;
  contrast.error[i] = std::hypot(ki.error, ko.error);
}

// The force pixels of slice k with n̄ above the EOS clip: in the paper's row r1 (fired f1 of t1) and in the
// rows rr of the intruder's height ± D/2 (fr of tr).
void count_clipped(const Config& c, const Field& n2, int k, int r1, const std::vector<int>& rr,
                   double nc_clip, double& f1, double& t1, double& fr, double& tr) {
  for (int side : {-1, +1}) {
    const int col = wrap(c.half() + side * c.eos_offset(), c.nx);
    if (r1 >= 0 && r1 < c.nz) {
      t1 += 1;
      f1 += n2.value[n2.offset({std::size_t(k), std::size_t(r1), std::size_t(col)})] > nc_clip;
    }
    for (int r : rr) {
      tr += 1;
      fr += n2.value[n2.offset({std::size_t(k), std::size_t(r), std::size_t(col)})] > nc_clip;
    }
  }
}

void pair_measures(Analysis& a, const Config& c) {
  const Field* eos = a.find("force_eos");
  if (!eos) return;
  const int bins = static_cast<int>(eos->axes[0].size());
  Field rows = table_like(*eos, "force_eos_rows",
                          "EOS force, P averaged over the rows of the intruder's height ± D/2", eos->units);
  Field rows_mean =
      bin_series_like(*eos, "force_eos_rows_mean", "cycle-averaged EOS force (rows ± D/2)", eos->units);
  Field clip = bin_series_like(*eos, "eos_clip_fired", "force-pixel values with n̄ above the EOS clip", "");
  Field clip_rows =
      bin_series_like(*eos, "eos_clip_fired_rows", "force-pixel values (rows ± D/2) above the EOS clip", "");
  clip.error.clear();
  clip_rows.error.clear();
  Field between = table_like(*eos, "dk2_between", "ΔK₂ between the intruders (rows of their height ± D/2)",
                             "µJ per pixel");
  Field outside = table_like(*eos, "dk2_outside", "ΔK₂ outside the intruders, equal widths", "µJ per pixel");
  Field contrast = table_like(*eos, "dk2_contrast", "ΔK₂ between − outside the intruders", "µJ per pixel");
  const double nc_clip = c.eos_clip * c.n_c_per_pixel();
  const double scale = c.intruder_diameter / c.intruder_weight();
  const int off = c.eos_offset();
  const double contact = 0.5 * (c.intruder_diameter + c.host_diameter);
  double fired = 0, total = 0, fired_rows = 0, total_rows = 0;
  for (int K = 0; K < bins; ++K) {
    const std::string b = "_b" + std::to_string(c.bin_label(K));
    const Field* p2 = a.find("p2" + b);
    const Field* n2 = a.find("n2" + b);
    const Field* zl = a.find("intruder_z" + b);
    if (!p2 || !n2 || !zl) continue;
    double f1 = 0, t1 = 0, fr = 0, tr = 0, sum = 0, var = 0;
    bool complete = true;
    for (int k = 0; k < c.slices; ++k) {
      const std::vector<int> rr = rows_near(c, zl->value[k]);
      const int r1 = grid_row(zl->value[k], c);  // the paper's row (force_eos)
      count_clipped(c, *n2, k, r1, rr, nc_clip, f1, t1, fr, tr);
      const MeanErr pl = pixel_mean(c, *p2, k, rr, {c.half() - off}),
                    pr = pixel_mean(c, *p2, k, rr, {c.half() + off});
      const std::size_t i = rows.offset({std::size_t(K), std::size_t(k)});
      if (pl.count && pr.count) {
        rows.value[i] = (pl.mean - pr.mean) * scale;
        rows.error[i] = std::hypot(pl.error, pr.error) * scale;
        sum += rows.value[i];
        var += rows.error[i] * rows.error[i];
      } else {
        complete = false;
      }
      dk2_gap(a, c, K, b, k, rr, i, between, outside, contrast);
    }
    clip.value[K] = f1;
    clip_rows.value[K] = fr;
    fired += f1;
    total += t1;
    fired_rows += fr;
    total_rows += tr;
    if (complete) {
      rows_mean.value[K] = sum / c.slices;
      rows_mean.error[K] = std::sqrt(var) / c.slices;
    }
  }
  Field eos_window =
      window_average(*eos, "force_eos_window", "EOS force averaged over the MD window (k−1, k]");
  Field rows_window =
      window_average(rows, "force_eos_rows_window", "EOS force (rows ± D/2) averaged over (k−1, k]");
  for (Field* f : {&rows, &rows_mean, &rows_window})
    f->attrs["eos_rows_half_height_m"] = 0.5 * c.intruder_diameter;
  clip.attrs["force_pixel_values_per_bin"] = 2.0 * c.slices;
  clip.attrs["eos_clip"] = c.eos_clip;
  clip_rows.attrs["eos_clip"] = c.eos_clip;
  for (Field* f : {&between, &outside, &contrast}) f->attrs["contact_distance_m"] = contact;
  for (Field* f :
       {&eos_window, &rows, &rows_window, &rows_mean, &clip, &clip_rows, &between, &outside, &contrast})
    a.fields.push_back(std::move(*f));
  a.scalars.push_back({"eos_clip_fired", "force-pixel values", fired, 0, 0, total});
  a.scalars.push_back({"eos_clip_fired_rows", "force-pixel values", fired_rows, 0, 0, total_rows});
}

// Mean over columns of row g of a [slice, x] field (g = 0 of an [x] field).
MeanErr band_mean(const Config& c, const Field& f, std::size_t g, const std::vector<int>& cols) {
  MeanErr m;
  double s = 0, v = 0;
  const std::size_t nx = f.axes.back().size();
  for (int a : cols) {
    const std::size_t i = g * nx + static_cast<std::size_t>(wrap(a, c.nx));
    s += f.value[i];
    v += f.error.empty() ? 0.0 : f.error[i] * f.error[i];
    ++m.count;
  }
  if (m.count) {
    m.mean = s / m.count;
    m.error = std::sqrt(v) / m.count;
  }
  return m;
}

// Both sides: the columns of [lo, hi] and of [−hi, −lo].
std::vector<int> both_sides(const Config& c, double lo, double hi) {
  std::vector<int> cols = columns_within(c, lo, hi);
  for (int a : columns_within(c, -hi, -lo)) cols.push_back(a);
  return cols;
}

void single_measures(Analysis& a, const Config& c) {
  const Field* rel = a.find("dband1_rel");
  const Field* rel_mean = a.find("dband1_rel_mean");
  if (!rel || !rel_mean || rel->axes.size() != 2 || rel->axes[0].size() != static_cast<std::size_t>(c.slices))
    return;
  const double D = c.intruder_diameter, contact = 0.5 * (D + c.host_diameter);
  const std::vector<int> next = both_sides(c, contact, contact + D);
  const std::vector<int> far = both_sides(c, 3 * D, 6 * D);
  const Axis& slices = rel->axes[0];
  Field dep{"halo_band_depletion",
            "Δn₁/n̄₀ next to the intruder, in the rows it occupies",
            "",
            {slices},
            {},
            {},
            rel->samples,
            rel->n_effective,
            rel->attrs};
  Field exc = dep;
  exc.name = "halo_band_excess";
  exc.label = "Δn₁/n̄₀ at 3–6 D, in the rows the intruder occupies";
  dep.value.assign(c.slices, kNaN);
  dep.error.assign(c.slices, kNaN);
  exc.value = dep.value;
  exc.error = dep.error;
  for (int k = 0; k < c.slices; ++k) {
    const MeanErr d = band_mean(c, *rel, k, next), e = band_mean(c, *rel, k, far);
    dep.value[k] = d.mean;
    dep.error[k] = d.error;
    exc.value[k] = e.mean;
    exc.error[k] = e.error;
  }
  const MeanErr d_all = band_mean(c, *rel_mean, 0, next), e_all = band_mean(c, *rel_mean, 0, far);
  dep.attrs["inner_m"] = contact;
  dep.attrs["outer_m"] = contact + D;
  exc.attrs["inner_m"] = 3 * D;
  exc.attrs["outer_m"] = 6 * D;
  // index.json writes NaN as null, which is no number to read back: only finite attributes.
  auto set = [](Field& f, const char* key, double v) {
    if (std::isfinite(v)) f.attrs[key] = v;
  };
  set(dep, "mean", d_all.mean);
  set(dep, "mean_error", d_all.error);
  set(exc, "mean", e_all.mean);
  set(exc, "mean_error", e_all.error);
  a.scalars.push_back({"halo_band_depletion", "", d_all.mean, d_all.error, rel->n_effective, rel->samples});
  a.scalars.push_back({"halo_band_excess", "", e_all.mean, e_all.error, rel->n_effective, rel->samples});

  // The range: the symmetrised cycle-averaged profile v(j) at column offsets j ≥ the first column entirely
  // beyond the contact distance; the first sign change from negative to non-negative, interpolated linearly.
  const std::size_t g = 0, nx = rel_mean->axes[0].size();
  const int j0 = static_cast<int>(std::ceil((contact + 0.5 * c.pixel) / c.pixel - 1e-9));
  double range = kNaN, range_err = kNaN;
  double prev_x = kNaN, prev_v = kNaN, prev_e = kNaN;
  for (int j = j0; j < c.nx / 2; ++j) {
    const std::size_t r = g * nx + wrap(c.half() + j, c.nx), l = g * nx + wrap(c.half() - j, c.nx);
    const double v = 0.5 * (rel_mean->value[r] + rel_mean->value[l]);
    const double e = rel_mean->error.empty() ? 0.0 : 0.5 * std::hypot(rel_mean->error[r], rel_mean->error[l]);
    const double x = j * c.pixel;
    if (j == j0 && !(v < 0)) break;  // no depletion next to the intruder: no range
    if (std::isfinite(prev_v) && prev_v < 0 && v >= 0) {
      const double t = -prev_v / (v - prev_v);
      range = prev_x + t * (x - prev_x);
      // x0 = x_a + Δx · (−v_a)/(v_b − v_a): ∂x0/∂v_a = −Δx v_b/(v_b − v_a)², ∂x0/∂v_b = Δx v_a/(v_b − v_a)².
      const double dx = x - prev_x, den = (v - prev_v) * (v - prev_v);
      range_err = std::hypot(dx * v / den * prev_e, dx * prev_v / den * e);
      break;
    }
    prev_x = x;
    prev_v = v;
    prev_e = e;
  }
  a.scalars.push_back({"halo_band_range", "m", range, range_err, rel->n_effective, rel->samples});
  set(dep, "range_m", range);
  set(dep, "range_error_m", range_err);
  a.fields.push_back(std::move(dep));
  a.fields.push_back(std::move(exc));
}

// The shock front per slice (eos.hpp, shock_front: the rule) from the reference profiles n0_z, k0_z: its
// height where −dK̄₀/dz has a peak inside the bed, the peak's prominence and significance, and the free
// surface the rule uses. Figures draw an arrow only where shock_significance ≥ its significance_threshold
// attribute.
void shock_measures(Analysis& a, const Config& c) {
  const Field* n0z = a.find("n0_z");
  const Field* k0z = a.find("k0_z");
  if (!n0z || !k0z) return;
  const Axis& slices = k0z->axes[0];
  auto series = [&](const std::string& name, const std::string& label, const std::string& units) {
    Field f{name,
            label,
            units,
            {slices},
            std::vector<double>(c.slices, kNaN),
            std::vector<double>(c.slices, kNaN),
            k0z->samples,
            k0z->n_effective,
            k0z->attrs};
    f.attrs.erase("x_averaged");
    f.attrs["smoothing_binomial_rows"] = 3;
    f.attrs["significance_threshold"] = kShockSignificance;
    return f;
  };
  Field z = series("shock_z", "shock front height (peak of −dK̄₀/dz inside the bed)", "m");
  Field prom = series("shock_prominence", "prominence of the −dK̄₀/dz peak", "µJ per pixel per m");
  Field sig = series("shock_significance", "shock peak prominence / its standard error", "");
  Field surf = series("bed_surface_z", "free surface (one layer of hosts above it)", "m");
  sig.error.clear();
  surf.error.clear();
  for (int k = 0; k < c.slices; ++k) {
    std::vector<double> prof(c.nz), err(c.nz), dens(c.nz);
    for (int r = 0; r < c.nz; ++r) {
      prof[r] = k0z->value[k * c.nz + r];
      err[r] = k0z->error[k * c.nz + r];
      dens[r] = n0z->value[k * c.nz + r];
    }
    const ShockFront s =
        shock_front(prof, err, dens, c.pixel / c.host_diameter, c.z_lo, c.pixel, kShockDraws, 0x5eedULL + k);
    z.value[k] = s.z;
    z.error[k] = s.z_error;
    prom.value[k] = s.prominence;
    prom.error[k] = s.prominence_error;
    sig.value[k] = s.significance;
    surf.value[k] = s.surface;
  }
  z.attrs["bootstrap_draws"] = kShockDraws;
  for (Field* f : {&z, &prom, &sig, &surf}) a.fields.push_back(std::move(*f));
}

}  // namespace

std::vector<int> columns_within(const Config& c, double lo, double hi) {
  std::vector<int> cols;
  for (int a = 0; a < c.nx; ++a) {
    const double x = c.rel_x_centre(a);
    if (x - 0.5 * c.pixel >= lo - 1e-12 && x + 0.5 * c.pixel <= hi + 1e-12) cols.push_back(a);
  }
  return cols;
}

void add_paper_measures(Analysis& a, const Config& c) {
  shock_measures(a, c);
  if (c.obs.pair) pair_measures(a, c);
  if (c.obs.single) single_measures(a, c);
}

}  // namespace vb::stats

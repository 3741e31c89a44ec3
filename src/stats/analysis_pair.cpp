// The two-intruder part of the analysis (split from analysis.cpp): per separation bin the maps, the MD and
// EOS forces on the left intruder, the gap between the intruders against outside, and the separation
// statistics.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "stats/analysis_fields.hpp"
#include "stats/eos.hpp"
#include "stats/measures.hpp"

namespace vb::stats::detail {
namespace {

// The EOS force on the left intruder at slice k of bin K: (P_left − P_right) · D / W_I, P in the pixels just
// left and right of it (Config::eos_offset) in the row of its mean height at that slice. P_left pushes it
// towards the other intruder: positive = attraction. The two pixels' errors add in quadrature (their
// covariance is not kept; a positive one would make the true error smaller).
void eos_force(const Config& c, const Field& p, const Field& zleft, int k, double& f, double& e) {
  f = e = kNaN;
  const double z = zleft.value[k];
  if (!std::isfinite(z)) return;
  const int r = grid_row(z, c);
  if (r < 0 || r >= c.nz) return;
  const int off = c.eos_offset();
  const int al = ((c.half() - off) % c.nx + c.nx) % c.nx, ar = (c.half() + off) % c.nx;
  const std::size_t base = k * plane(c) + static_cast<std::size_t>(r) * c.nx;
  const double scale = c.intruder_diameter / c.intruder_weight();
  f = (p.value[base + al] - p.value[base + ar]) * scale;
  e = std::hypot(p.error[base + al], p.error[base + ar]) * scale;
}

}  // namespace

void pair_fields(Analysis& a, const Config& c, const PairFrame& pf, const Field* n0z, const Field* k0z) {
  const int bins = c.bins;
  Field fmd{"force_md",
            "MD force on the left intruder towards the other",
            "intruder weights",
            {bin_axis(bins), slice_axis(c)},
            {},
            {},
            0,
            0,
            {}};
  fmd.value.assign(fmd.size(), kNaN);
  fmd.error.assign(fmd.size(), kNaN);
  Field feos = fmd;
  feos.name = "force_eos";
  feos.label = "EOS force (P_left − P_right) D on the left intruder";
  Field fmd_mean =
      series_field("force_md_mean", "cycle-averaged MD force", "intruder weights", bin_axis(bins));
  Field feos_mean =
      series_field("force_eos_mean", "cycle-averaged EOS force", "intruder weights", bin_axis(bins));
  std::vector<double> neff_md;
  for (int K = 0; K < bins; ++K) {
    for (int k = 0; k < c.slices; ++k) {
      const Estimate m = pf.force().estimate(pf.group(k, K), 0);
      fmd.value[fmd.offset({std::size_t(K), std::size_t(k)})] = m.mean;
      fmd.error[fmd.offset({std::size_t(K), std::size_t(k)})] = m.error;
      if (m.error > 0) neff_md.push_back(m.n_effective);
    }
    // The time average over every window spent in bin K (all slices pooled), with its own block error.
    const Estimate mm = pf.force().estimate(static_cast<std::size_t>(c.slices) * bins + K, 0);
    fmd_mean.value[K] = mm.mean;
    fmd_mean.error[K] = mm.error;
    double min_w = INFINITY;
    for (int k = 0; k < c.slices; ++k) min_w = std::min(min_w, pf.maps().weight(pf.group(k, K)));
    if (min_w < 1) {
      a.notes.push_back("bin " + std::to_string(K) +
                        " has a phase slice without samples: no maps or EOS force");
      continue;
    }
    const MapSource src{&pf.maps(), static_cast<std::size_t>(K), static_cast<std::size_t>(bins)};
    const std::string b = "_b" + std::to_string(K);
    Field n2 = map_field("n2" + b, "n̄₂", "hosts per pixel", c, true, src, 0, 1.0);
    Field k2 = map_field("k2" + b, "K̄₂", "µJ per pixel", c, true, src, 1, kMicro);
    Field p2 = pressure_field("p2" + b, "P₂ (EOS)", c, true, src);
    Field zl = slice_series("intruder_z" + b, "left intruder height", "m", c, pf.height(), K, bins);
    double sum = 0, var = 0;
    for (int k = 0; k < c.slices; ++k) {
      double f, e;
      eos_force(c, p2, zl, k, f, e);
      feos.value[feos.offset({std::size_t(K), std::size_t(k)})] = f;
      feos.error[feos.offset({std::size_t(K), std::size_t(k)})] = e;
      sum += f;
      var += e * e;
    }
    // Mean over the slices; the slices' errors add in quadrature.
    feos_mean.value[K] = sum / c.slices;
    feos_mean.error[K] = std::sqrt(var) / c.slices;
    std::vector<Field> out;
    if (n0z) {
      out.push_back(delta_field("dn2" + b, "Δn₂", n2, *n0z, c));
      out.push_back(delta_field("dk2" + b, "ΔK₂", k2, *k0z, c));
    }
    for (Field* f : {&n2, &k2, &p2, &zl}) out.push_back(std::move(*f));
    // The right intruder's height, from the same samples (absent in statistics from before layout 3).
    if (pf.has_right_height())
      out.push_back(
          slice_series("intruder_z2" + b, "right intruder height", "m", c, pf.right_height(), K, bins));
    for (Field& f : out) {
      f.attrs["bin"] = K;
      f.attrs["bin_lo_m"] = K * c.intruder_diameter;
      f.attrs["bin_hi_m"] = (K + 1) * c.intruder_diameter;
      a.fields.push_back(std::move(f));
    }
  }
  if (!n0z) a.notes.push_back("Δn₂, ΔK₂ need a reference run (stats.reference or --reference)");
  const double total = pf.occupancy().total_weight();
  for (Field* f : {&fmd, &feos, &fmd_mean, &feos_mean}) {
    common_attrs(*f, c);
    f->attrs["intruder_weight_N"] = c.intruder_weight();
    f->attrs["bin_width_m"] = c.intruder_diameter;
    f->samples = total / c.slices;
  }
  feos.attrs["eos_offset_m"] = c.eos_offset() * c.pixel;
  feos_mean.attrs["eos_offset_m"] = feos.attrs["eos_offset_m"];
  fmd.n_effective = median(neff_md);
  fmd.attrs["window_s"] = c.window();
  // The window of slice k ends at ωt = 2πk/20: its mean phase lies half a slice earlier.
  fmd.attrs["window_phase_offset_slices"] = -0.5;
  for (Field* f : {&fmd, &feos, &fmd_mean, &feos_mean}) a.fields.push_back(std::move(*f));

  // The gap between the intruders and equal regions outside them (PairFrame::gap), per bin and slice.
  static constexpr const char* kGap[3][2] = {
      {"gap_between", "n̄ between the intruders (band of their mean height)"},
      {"gap_outside", "n̄ just outside the intruders, same widths and band"},
      {"gap_contrast", "n̄ between − n̄ outside the intruders"}};
  for (int q = 0; q < 3; ++q) {
    Field f{kGap[q][0], kGap[q][1], "hosts per pixel", {bin_axis(bins), slice_axis(c)}, {}, {}, 0, 0, {}};
    f.value.assign(f.size(), kNaN);
    f.error.assign(f.size(), kNaN);
    Field fm = series_field(std::string(kGap[q][0]) + "_mean", std::string(kGap[q][1]) + ", cycle-averaged",
                            "hosts per pixel", bin_axis(bins));
    for (int K = 0; K < bins; ++K) {
      for (int k = 0; k < c.slices; ++k) {
        const Estimate m = pf.gap().estimate(pf.group(k, K), q);
        if (m.samples == 0) continue;
        f.value[f.offset({std::size_t(K), std::size_t(k)})] = m.mean;
        f.error[f.offset({std::size_t(K), std::size_t(k)})] = m.error;
      }
      const Estimate mm = pf.gap().estimate(static_cast<std::size_t>(c.slices) * bins + K, q);
      if (mm.samples == 0) continue;
      fm.value[K] = mm.mean;
      fm.error[K] = mm.error;
    }
    for (Field* g : {&f, &fm}) {
      common_attrs(*g, c);
      g->attrs["bin_width_m"] = c.intruder_diameter;
      g->samples = total / c.slices;
      a.fields.push_back(std::move(*g));
    }
  }

  Field occ =
      series_field("separation_time", "fraction of time in separation bin", "", bin_axis(c.total_bins));
  for (int K = 0; K < c.total_bins; ++K) {
    const Estimate m = pf.occupancy().estimate(0, K);
    occ.value[K] = m.mean;
    occ.error[K] = m.error;
  }
  occ.samples = total;
  common_attrs(occ, c);
  occ.attrs["bin_width_m"] = c.intruder_diameter;
  a.fields.push_back(std::move(occ));
  Axis sep{"separation",
           "m",
           {},
           "horizontal distance between the intruders' centres, pixel-wide bins (minimum image)"};
  for (int i = 0; i < c.fine_bins; ++i) sep.coords.push_back((i + 0.5) * c.pixel);
  Field hist = series_field("separation_hist", "separation histogram (fraction per pixel-wide bin)", "", sep);
  for (int i = 0; i < c.fine_bins; ++i) {
    const Estimate m = pf.fine().estimate(0, i);
    hist.value[i] = m.mean;
    hist.error[i] = m.error;
  }
  hist.samples = total;
  common_attrs(hist, c);
  a.fields.push_back(std::move(hist));
}

}  // namespace vb::stats::detail

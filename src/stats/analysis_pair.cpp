// The two-intruder part of the analysis (split from analysis.cpp): per separation bin the maps, the MD and
// EOS forces on the left intruder, the gap between the intruders against outside, and the separation
// statistics.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/quantities.hpp"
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

// The ratio estimator of entry e pooled over groups g0 … g0 + count − 1, with the cluster-sampling error of
// BlockSums over the kept blocks (NaN without them): the pooled quantity's own spread over blocks.
Estimate pooled(const BlockSums& s, std::size_t g0, std::size_t count, std::size_t e) {
  Estimate r;
  double v = 0, w = 0;
  for (std::size_t g = g0; g < g0 + count; ++g) {
    v += s.sum(g, e);
    w += s.weight(g);
  }
  r.samples = w;
  r.mean = w > 0 ? v / w : kNaN;
  r.error = kNaN;
  const std::int64_t blocks = s.blocks();
  if (!s.keeps_blocks() || s.open() || blocks < 2 || !(w > 0)) return r;
  double ss = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    double vb = 0, wb = 0;
    for (std::size_t g = g0; g < g0 + count; ++g) {
      vb += s.block_sum(b, g, e);
      wb += s.block_weight(b, g);
    }
    ss += (vb - r.mean * wb) * (vb - r.mean * wb);
  }
  r.error = std::sqrt(static_cast<double>(blocks) / (blocks - 1) * ss) / w;
  return r;
}

// Each intruder's cycle-averaged force towards the other, and left − right with its own block error: the
// mirror symmetry that lets force_md be their mean (issue 24). The scalar force_asymmetry pools every
// visited separation (time-weighted); a note reports a difference beyond 3σ.
void force_sides(Analysis& a, const Config& c, const PairFrame& pf) {
  if (!pf.has_sides()) {
    a.notes.push_back(
        "the MD force is the left intruder's alone: these statistics were written before layout 5 (both "
        "intruders' forces), or merged with such");
    return;
  }
  static constexpr const char* kSide[3][2] = {
      {"force_md_left_mean", "cycle-averaged MD force on the left intruder towards the other"},
      {"force_md_right_mean", "cycle-averaged MD force on the right intruder towards the other"},
      {"force_md_asymmetry_mean", "left − right cycle-averaged MD force (0 by mirror symmetry)"}};
  const std::size_t g0 = static_cast<std::size_t>(c.slices) * c.bins;
  for (int q = 0; q < 3; ++q) {
    Field f = series_field(kSide[q][0], kSide[q][1], "intruder weights", bin_axis(c.bins, c.first_bin));
    for (int K = 0; K < c.bins; ++K) {
      const Estimate m = pf.sides().estimate(g0 + K, q);
      if (m.samples == 0) continue;
      f.value[K] = m.mean;
      f.error[K] = m.error;
    }
    common_attrs(f, c);
    f.attrs["bin_width_m"] = c.intruder_diameter;
    f.samples = pf.occupancy().total_weight() / c.slices;
    a.fields.push_back(std::move(f));
  }
  const Estimate d = pooled(pf.sides(), g0, static_cast<std::size_t>(c.bins), 2);
  const Estimate l = pooled(pf.sides(), g0, static_cast<std::size_t>(c.bins), 0);
  add_scalar(a, "force_asymmetry", "intruder weights", d.mean, d.error, 0, d.samples);
  add_scalar(a, "force_left", "intruder weights", l.mean, l.error, 0, l.samples);
  if (std::isfinite(d.error) && d.error > 0 && std::fabs(d.mean) > 3 * d.error)
    a.notes.push_back("the left and right intruders' mean forces differ by " + std::to_string(d.mean) +
                      " ± " + std::to_string(d.error) + " W_I (beyond 3σ): the mirror symmetry fails");
}

}  // namespace

namespace {

// The force between the pair against separation bin and phase slice: the MD force from the impulse the
// intruders receive, the EOS force from the pressure maps, and both cycle-averaged.
struct ForceFields {
  Field md, eos, md_mean, eos_mean;
  std::vector<double> neff_md;  // the MD force's effective samples per (bin, slice) with an error
};

ForceFields empty_force_fields(const Config& c, const PairFrame& pf) {
  const int bins = c.bins;
  ForceFields f;
  f.md = Field{"force_md",
               pf.has_sides() ? "MD force towards the other intruder (mean of both)"
                              : "MD force on the left intruder towards the other",
               "intruder weights",
               {bin_axis(bins, c.first_bin), slice_axis(c)},
               {},
               {},
               0,
               0,
               {}};
  f.md.value.assign(f.md.size(), kNaN);
  f.md.error.assign(f.md.size(), kNaN);
  f.eos = f.md;
  f.eos.name = "force_eos";
  f.eos.label = "EOS force (P_left − P_right) D on the left intruder";
  f.md_mean = series_field("force_md_mean", "cycle-averaged MD force", "intruder weights",
                           bin_axis(bins, c.first_bin));
  f.eos_mean = series_field("force_eos_mean", "cycle-averaged EOS force", "intruder weights",
                            bin_axis(bins, c.first_bin));
  return f;
}

void md_force_of_bin(ForceFields& f, const Config& c, const PairFrame& pf, int K) {
  for (int k = 0; k < c.slices; ++k) {
    const Estimate m = pf.force().estimate(pf.group(k, K), 0);
    f.md.value[f.md.offset({std::size_t(K), std::size_t(k)})] = m.mean;
    f.md.error[f.md.offset({std::size_t(K), std::size_t(k)})] = m.error;
    if (m.error > 0) f.neff_md.push_back(m.n_effective);
  }
  // The time average over every window spent in bin K (all slices pooled), with its own block error.
  const Estimate mm = pf.force().estimate(static_cast<std::size_t>(c.slices) * c.bins + K, 0);
  f.md_mean.value[K] = mm.mean;
  f.md_mean.error[K] = mm.error;
}

// Bin K's maps, intruder heights and EOS force, when every phase slice has samples in it (else a note).
void bin_maps(Analysis& a, ForceFields& f, const Config& c, const PairFrame& pf, int K,
              const Profiles* profiles) {
  const int bins = c.bins;
  double min_w = INFINITY;
  for (int k = 0; k < c.slices; ++k) min_w = std::min(min_w, pf.maps().weight(pf.group(k, K)));
  if (min_w < 1) {
    a.notes.push_back("bin " + std::to_string(c.bin_label(K)) +
                      " has a phase slice without samples: no maps or EOS force");
    return;
  }
  const MapSource src{&pf.maps(), static_cast<std::size_t>(K), static_cast<std::size_t>(bins)};
  const std::string b = "_b" + std::to_string(c.bin_label(K));
  std::vector<Field> out = frame_maps(a, c, src, 2, b, profiles);
  const Field& p2 = *std::find_if(out.begin(), out.end(), [&](const Field& g) { return g.name == "p2" + b; });
  Field zl = slice_series("intruder_z" + b, "left intruder height", "m", c, pf.height(), K, bins);
  double sum = 0, var = 0;
  for (int k = 0; k < c.slices; ++k) {
    double fk, e;
    eos_force(c, p2, zl, k, fk, e);
    f.eos.value[f.eos.offset({std::size_t(K), std::size_t(k)})] = fk;
    f.eos.error[f.eos.offset({std::size_t(K), std::size_t(k)})] = e;
    sum += fk;
    var += e * e;
  }
  // Mean over the slices; the slices' errors add in quadrature.
  f.eos_mean.value[K] = sum / c.slices;
  f.eos_mean.error[K] = std::sqrt(var) / c.slices;
  out.push_back(std::move(zl));
  // The right intruder's height, from the same samples (absent in statistics from before layout 3).
  if (pf.has_right_height())
    out.push_back(
        slice_series("intruder_z2" + b, "right intruder height", "m", c, pf.right_height(), K, bins));
  for (Field& g : out) {
    g.attrs["bin"] = c.bin_label(K);
    g.attrs["bin_lo_m"] = c.bin_label(K) * c.intruder_diameter;
    g.attrs["bin_hi_m"] = (c.bin_label(K) + 1) * c.intruder_diameter;
    if (c.held_separation > 0) g.attrs["held_separation_m"] = c.held_separation;
    a.fields.push_back(std::move(g));
  }
}

void add_force_fields(Analysis& a, ForceFields& f, const Config& c, double total) {
  for (Field* g : {&f.md, &f.eos, &f.md_mean, &f.eos_mean}) {
    common_attrs(*g, c);
    g->attrs["intruder_weight_N"] = c.intruder_weight();
    g->attrs["bin_width_m"] = c.intruder_diameter;
    g->samples = total / c.slices;
  }
  f.eos.attrs["eos_offset_m"] = c.eos_offset() * c.pixel;
  f.eos_mean.attrs["eos_offset_m"] = f.eos.attrs["eos_offset_m"];
  f.md.n_effective = median(f.neff_md);
  f.md.attrs["window_s"] = c.window();
  // The window of slice k ends at ωt = 2πk/20: its mean phase lies half a slice earlier.
  f.md.attrs["window_phase_offset_slices"] = -0.5;
  for (Field* g : {&f.md, &f.eos, &f.md_mean, &f.eos_mean}) a.fields.push_back(std::move(*g));
}

// The three entries of a gap accumulator (between, outside, between − outside) as [bin, slice] fields and
// cycle-averaged [bin] series, each value × `scale` in `units`, every error the block error of that entry
// itself (between and outside come from the same samples, so the contrast's error carries their covariance).
void gap_entry_fields(Analysis& a, const Config& c, const BlockSums& gap, const char* const names[3][2],
                      const std::string& units, double scale, double total) {
  const int bins = c.bins;
  for (int q = 0; q < 3; ++q) {
    Field f{names[q][0], names[q][1], units, {bin_axis(bins, c.first_bin), slice_axis(c)}, {}, {}, 0, 0, {}};
    f.value.assign(f.size(), kNaN);
    f.error.assign(f.size(), kNaN);
    Field fm = series_field(std::string(names[q][0]) + "_mean", std::string(names[q][1]) + ", cycle-averaged",
                            units, bin_axis(bins, c.first_bin));
    for (int K = 0; K < bins; ++K) {
      for (int k = 0; k < c.slices; ++k) {
        const Estimate m = gap.estimate(static_cast<std::size_t>(k) * bins + K, q);
        if (m.samples == 0) continue;
        f.value[f.offset({std::size_t(K), std::size_t(k)})] = m.mean * scale;
        f.error[f.offset({std::size_t(K), std::size_t(k)})] = m.error * scale;
      }
      const Estimate mm = gap.estimate(static_cast<std::size_t>(c.slices) * bins + K, q);
      if (mm.samples == 0) continue;
      fm.value[K] = mm.mean * scale;
      fm.error[K] = mm.error * scale;
    }
    for (Field* g : {&f, &fm}) {
      common_attrs(*g, c);
      g->attrs["bin_width_m"] = c.intruder_diameter;
      g->samples = total / c.slices;
      a.fields.push_back(std::move(*g));
    }
  }
}

// ΔK₂ between and outside the pair against the reference (Fig 4(c)'s "positive between"): the K gap less
// the reference's K̄₀ over the rows each sample's band covered, E = Σ_r w_r K̄₀(k, r) / W (PairFrame::
// gap_rows; the cycle average sums the slices' rows). Both regions share the band, so both take the same E.
// The run's part of the error is the block spread of V_b − E_b − Δ W_b, V_b the K gap's block sum: a block
// where the pair sat higher has another E_b, as for the single intruder's band (RowBlocks, analysis.cpp).
// The reference's rows add in quadrature (an independent run; rows taken as independent, the replicas then
// carry their covariance). Without closed kept blocks the run's part is the K gap's own error.
class GapReference {
 public:
  GapReference(const Config& c, const PairFrame& pf, const Field& k0z, double scale)
      : c_(c), pf_(pf), k0z_(k0z), scale_(scale) {
    const BlockSums& g = pf.gap_k();
    blocks_ = g.keeps_blocks() && !g.open() && g.blocks() >= 2 &&
                      pf.gap_rows().kept_blocks() == static_cast<std::size_t>(g.blocks())
                  ? g.blocks()
                  : 0;
  }
  // Entry q (0 between, 1 outside) of mapped bin K at slice k (k = slices: the cycle average), µJ per pixel.
  Estimate delta(int K, int k, int q) const {
    const std::size_t g = static_cast<std::size_t>(k) * c_.bins + K;
    const BlockSums& s = pf_.gap_k();
    Estimate r{kNaN, kNaN, 0, s.weight(g)};
    const double W = r.samples;
    if (!(W > 0)) return r;
    double var_ref = 0;
    const double E = expectation(K, k, -1, &var_ref);
    r.mean = s.sum(g, q) * scale_ / W - E / W;
    double run = s.estimate(g, q).error * scale_;
    if (blocks_ >= 2) {
      double ss = 0;
      for (std::int64_t b = 0; b < blocks_; ++b) {
        const double d = s.block_sum(b, g, q) * scale_ - expectation(K, k, b) - r.mean * s.block_weight(b, g);
        ss += d * d;
      }
      run = std::sqrt(static_cast<double>(blocks_) / (blocks_ - 1) * ss) / W;
    }
    r.error = std::hypot(run, std::sqrt(var_ref) / W);
    return r;
  }

 private:
  // Σ_r w_r K̄₀(k, r) over the samples of (bin K, slice k), or of every slice when k = slices: block b's
  // rows (b ≥ 0) or all of them (b < 0, adding the reference's variance Σ (w_r σ₀)² to *var).
  double expectation(int K, int k, std::int64_t b, double* var = nullptr) const {
    const int k0 = k == c_.slices ? 0 : k, k1 = k == c_.slices ? c_.slices : k + 1;
    double e = 0;
    for (int kk = k0; kk < k1; ++kk) {
      const std::size_t base = (static_cast<std::size_t>(kk) * c_.bins + K) * c_.nz;
      for (int rr = 0; rr < c_.nz; ++rr) {
        const double w = b < 0 ? pf_.gap_rows().total()[base + rr]
                               : pf_.gap_rows().block(static_cast<std::size_t>(b), base + rr);
        if (w == 0) continue;  // a row the band never covered (where K̄₀ may be NaN)
        const std::size_t i = static_cast<std::size_t>(kk) * c_.nz + rr;
        e += w * k0z_.value[i];
        if (var) *var += std::pow(w * k0z_.error[i], 2);
      }
    }
    return e;
  }

  const Config& c_;
  const PairFrame& pf_;
  const Field& k0z_;
  double scale_;
  std::int64_t blocks_ = 0;
};

void gap_reference_fields(Analysis& a, const Config& c, const PairFrame& pf, const Field& k0z, double scale,
                          const std::string& units, double total) {
  static constexpr const char* kDelta[2][2] = {
      {"gap_dk_between", "ΔK₂ between the intruders against the reference (band of their mean height)"},
      {"gap_dk_outside", "ΔK₂ just outside the intruders against the reference, same widths and band"}};
  const GapReference ref(c, pf, k0z, scale);
  const int bins = c.bins;
  for (int q = 0; q < 2; ++q) {
    Field f{
        kDelta[q][0], kDelta[q][1], units, {bin_axis(bins, c.first_bin), slice_axis(c)}, {}, {}, 0, 0, {}};
    f.value.assign(f.size(), kNaN);
    f.error.assign(f.size(), kNaN);
    Field fm =
        series_field(std::string(kDelta[q][0]) + "_mean", std::string(kDelta[q][1]) + ", cycle-averaged",
                     units, bin_axis(bins, c.first_bin));
    for (int K = 0; K < bins; ++K) {
      for (int k = 0; k < c.slices; ++k) {
        const Estimate m = ref.delta(K, k, q);
        f.value[f.offset({std::size_t(K), std::size_t(k)})] = m.mean;
        f.error[f.offset({std::size_t(K), std::size_t(k)})] = m.error;
      }
      const Estimate mm = ref.delta(K, c.slices, q);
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
}

// The gap between the intruders and equal regions outside them (PairFrame::gap), per bin and slice: the
// hosts' density and, where the statistics have it (layout 7), their ½ m v_x² (Fig 4's ΔK₂ between and
// outside, the quantity table's K in its units).
void gap_fields(Analysis& a, const Config& c, const PairFrame& pf, const Profiles* profiles, double total) {
  static constexpr const char* kGap[3][2] = {
      {"gap_between", "n̄ between the intruders (band of their mean height)"},
      {"gap_outside", "n̄ just outside the intruders, same widths and band"},
      {"gap_contrast", "n̄ between − n̄ outside the intruders"}};
  gap_entry_fields(a, c, pf.gap(), kGap, "hosts per pixel", 1.0, total);
  if (!pf.has_gap_k()) {
    a.notes.push_back(
        "no K gap (gap_k_*): these statistics were written before layout 7, resumed from such, or "
        "merged with such; Fig 4's ΔK₂ contrast then comes from the maps' pixels (dk2_contrast, "
        "propagated errors)");
    return;
  }
  static constexpr const char* kGapK[3][2] = {
      {"gap_k_between", "K̄ (½ m v_x²) between the intruders (band of their mean height)"},
      {"gap_k_outside", "K̄ (½ m v_x²) just outside the intruders, same widths and band"},
      {"gap_k_contrast", "K̄ between − K̄ outside the intruders"}};
  const quantities::Quantity& k = *quantities::find("k");
  gap_entry_fields(a, c, pf.gap_k(), kGapK, std::string(k.units), k.scale, total);
  const std::size_t kc = static_cast<std::size_t>(k.component);
  if (profiles && profiles->size() > kc && !(*profiles)[kc].value.empty())
    gap_reference_fields(a, c, pf, (*profiles)[kc], k.scale, std::string(k.units), total);
}

// The fraction of time in each separation bin and the pixel-wide separation histogram.
void separation_fields(Analysis& a, const Config& c, const PairFrame& pf, double total) {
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

}  // namespace

void pair_fields(Analysis& a, const Config& c, const PairFrame& pf, const Profiles* profiles) {
  ForceFields force = empty_force_fields(c, pf);
  for (int K = 0; K < c.bins; ++K) {
    md_force_of_bin(force, c, pf, K);
    bin_maps(a, force, c, pf, K, profiles);
  }
  if (!profiles) a.notes.push_back("Δn₂, ΔK₂ need a reference run (stats.reference or --reference)");
  const double total = pf.occupancy().total_weight();
  add_force_fields(a, force, c, total);
  force_sides(a, c, pf);
  gap_fields(a, c, pf, profiles, total);
  separation_fields(a, c, pf, total);
}

}  // namespace vb::stats::detail

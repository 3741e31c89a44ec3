#include "stats/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/quantities.hpp"
#include "stats/analysis_fields.hpp"
#include "stats/eos.hpp"
#include "stats/measures.hpp"

namespace vb::stats {
namespace detail {

std::size_t plane(const Config& c) {
  return static_cast<std::size_t>(c.nz) * c.nx;
}

// Each axis says what it is measured from (written to index.json as "origin").
Axis slice_axis(const Config& c) {
  Axis a{"slice",
         "",
         {},
         "phase slice k of " + std::to_string(c.slices) + " per drive cycle, sampled at ωt = 2πk/" +
             std::to_string(c.slices) +
             " from the drive's start (floor at z = −A cos ωt: k = 0 at its lowest)"};
  for (int k = 0; k < c.slices; ++k) a.coords.push_back(k);
  return a;
}
Axis z_axis(const Config& c) {
  Axis a{"z",
         "m",
         {},
         "lab height of the pixel centre, z = 0 the floor's mean position; rows start at the floor's lowest "
         "position z = −A"};
  for (int r = 0; r < c.nz; ++r) a.coords.push_back(c.z_centre(r));
  return a;
}
Axis x_axis(const Config& c, bool relative) {
  Axis a{"x",
         "m",
         {},
         !relative ? "pixel centre from the left edge x = 0 of the periodic bed"
         : c.obs.pair
             ? "horizontal distance from the left intruder's centre (the one with the other within W/2 "
               "to its right), periodic"
             : "horizontal distance from the intruder's centre, periodic"};
  for (int i = 0; i < c.nx; ++i) a.coords.push_back(relative ? c.rel_x_centre(i) : c.lab_x_centre(i));
  return a;
}
Axis bin_axis(int bins, int first) {
  Axis a{"bin", "", {}, "separation bin K: intruder centres K·D … (K+1)·D apart horizontally"};
  for (int k = 0; k < bins; ++k) a.coords.push_back(first + k);
  return a;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void common_attrs(Field& f, const Config& c) {
  f.attrs["intruder_diameter_m"] = c.intruder_diameter;
  f.attrs["host_diameter_m"] = c.host_diameter;
  f.attrs["pixel_m"] = c.pixel;
  f.attrs["slices"] = c.slices;
  f.attrs["period_s"] = c.period;
  if (c.held_separation > 0) f.attrs["held_separation_m"] = c.held_separation;
}

Field series_field(const std::string& name, const std::string& label, const std::string& units, Axis axis) {
  Field f{name, label, units, {std::move(axis)}, {}, {}, 0, 0, {}};
  f.value.assign(f.size(), kNaN);
  f.error.assign(f.size(), kNaN);
  return f;
}

// Per-slice means of a one-entry BlockSums, groups g0 + k · stride.
Field slice_series(const std::string& name, const std::string& label, const std::string& units,
                   const Config& c, const BlockSums& b, std::size_t g0, std::size_t stride) {
  Field f = series_field(name, label, units, slice_axis(c));
  std::vector<double> neff;
  double samples = 0;
  for (int k = 0; k < c.slices; ++k) {
    const Estimate m = b.estimate(g0 + k * stride, 0);
    f.value[k] = m.mean;
    f.error[k] = m.error;
    samples += m.samples;
    if (m.error > 0) neff.push_back(m.n_effective);
  }
  f.samples = samples / c.slices;
  f.n_effective = median(neff);
  common_attrs(f, c);
  return f;
}

void add_scalar(Analysis& a, std::string name, std::string unit, double v, double e, double neff, double n) {
  a.scalars.push_back({std::move(name), std::move(unit), v, e, neff, n});
}

namespace {

// The errors of the band (and the ring) against the reference over the same rows, from each block's own
// sums. Their rows follow the intruder's height: a block in which it sat lower puts them into rows of another
// density (the layering near the floor), raising V_b and the reference's expectation E_b = Σ_r w_rb n̄₀(r)
// together. So σ of V/W − E/W and of V/E − 1 is the spread of V_b − E_b and V_b − R E_b over blocks (the
// ratio estimator with E_b as the weight); σ(V/W) and σ(E/W) apart add that common variation, the same in
// every column, in quadrature (issue 23: ~4× the replicas' spread for the band, ~8× for the ring). Without
// kept blocks (before layout 4) the errors stay propagated from σ(V/W) alone.
class RowBlocks {
 public:
  // `sums`: groups slices + 1 (the last: every slice); `rows`: per block and [slice · nz + row] the rows'
  // weights.
  RowBlocks(const Config& c, const BlockSums& sums, const BlockTotals& rows, const Field& n0z)
      : sums_(&sums) {
    blocks_ = sums.blocks();
    if (!sums.keeps_blocks() || rows.kept_blocks() != static_cast<std::size_t>(blocks_)) {
      blocks_ = 0;
      return;
    }
    groups_ = static_cast<std::size_t>(c.slices) + 1;
    e_.assign(static_cast<std::size_t>(blocks_) * groups_, 0.0);
    for (std::size_t b = 0; b < static_cast<std::size_t>(blocks_); ++b)
      for (int k = 0; k < c.slices; ++k)
        for (int r = 0; r < c.nz; ++r) {
          const std::size_t i = static_cast<std::size_t>(k) * c.nz + r;
          const double w = rows.block(b, i);
          if (w == 0) continue;  // a row outside the band (where n̄₀ may be NaN)
          const double e = w * n0z.value[i];
          e_[b * groups_ + k] += e;
          e_[b * groups_ + c.slices] += e;
        }
  }
  bool ok() const { return blocks_ >= 2; }
  // The block errors of Δ = (V − E)/W and of V/E − 1 in entry i of group g (the run's part only).
  std::pair<double, double> errors(std::size_t g, std::size_t i) const {
    double V = 0, E = 0, W = 0;
    for (std::int64_t b = 0; b < blocks_; ++b) {
      V += sums_->block_sum(b, g, i);
      E += e(b, g);
      W += sums_->block_weight(b, g);
    }
    const double d = (V - E) / W, r = V / E;
    double sd = 0, sr = 0;
    for (std::int64_t b = 0; b < blocks_; ++b) {
      const double v = sums_->block_sum(b, g, i), eb = e(b, g);
      sd += std::pow(v - eb - d * sums_->block_weight(b, g), 2);
      sr += std::pow(v - r * eb, 2);
    }
    const double f = static_cast<double>(blocks_) / static_cast<double>(blocks_ - 1);
    return {std::sqrt(f * sd) / W, std::sqrt(f * sr) / E};
  }

 private:
  double e(std::int64_t b, std::size_t g) const { return e_[static_cast<std::size_t>(b) * groups_ + g]; }
  const BlockSums* sums_;
  std::int64_t blocks_ = 0;
  std::size_t groups_ = 0;
  std::vector<double> e_;  // E_b per block and group [b][group]
};

}  // namespace

// Halo depth around a single intruder: hosts in the ring D/2 + d … 1.5 D of pixels around its instantaneous
// centre, against what the reference density would put into the same pixels: h = N̄ / E − 1, with
// E = Σ_r (ring pixels in row r per sample) · n̄₀(r). σ² = σ²_run + (N̄ σ_E / E²)², σ_run from the blocks'
// ring counts against their own rows' reference (RowBlocks), σ_E adding the reference rows' errors in
// quadrature (rows taken as independent; the x-averaged reference is the minor term).
void halo(Analysis& a, const Config& c, const SingleFrame& s, const Field& n0z) {
  Field f = series_field("halo_depth", "halo depth Δn₁ / n̄₀ in the ring", "", slice_axis(c));
  double e_all = 0, var_e_all = 0;
  const double w_all = s.ring().weight(c.slices);
  const RowBlocks blocks(c, s.ring(), s.ring_row_blocks(), n0z);
  for (int k = 0; k < c.slices; ++k) {
    const Estimate nr = s.ring().estimate(k, 0);
    double e = 0, ve = 0, e_tot = 0;
    for (int r = 0; r < c.nz; ++r) {
      const double rows = s.ring_rows()[static_cast<std::size_t>(k) * c.nz + r];
      const double n0 = n0z.value[k * c.nz + r], s0 = n0z.error[k * c.nz + r];
      if (rows == 0) continue;
      e += rows / nr.samples * n0;
      ve += std::pow(rows / nr.samples * s0, 2);
      e_tot += rows * n0;
      var_e_all += std::pow(rows / w_all * s0, 2);
    }
    e_all += e_tot / w_all;
    // The ring's own part: from each block's ring count against the same rows' reference (RowBlocks).
    const double re = blocks.ok() ? blocks.errors(static_cast<std::size_t>(k), 0).second : nr.error / e;
    f.value[k] = nr.mean / e - 1.0;
    f.error[k] = std::hypot(re, nr.mean * std::sqrt(ve) / (e * e));
  }
  const Estimate all = s.ring().estimate(c.slices, 0);
  const double h = all.mean / e_all - 1.0;
  const double re_all =
      blocks.ok() ? blocks.errors(static_cast<std::size_t>(c.slices), 0).second : all.error / e_all;
  const double he = std::hypot(re_all, all.mean * std::sqrt(var_e_all) / (e_all * e_all));
  f.samples = w_all / c.slices;
  f.n_effective = all.n_effective / c.slices;
  common_attrs(f, c);
  f.attrs["ring_inner_m"] = s.ring_inner();
  f.attrs["ring_outer_m"] = s.ring_outer();
  f.attrs["mean"] = h;
  f.attrs["mean_error"] = he;
  f.attrs["mean_error_run"] = re_all;  // the ring's own part of mean_error (the rest is the reference's)
  a.fields.push_back(std::move(f));
  add_scalar(a, "halo_depth", "", h, he, all.n_effective, all.samples);
  add_scalar(a, "halo_ring_hosts", "hosts per sample", all.mean, all.error, all.n_effective, all.samples);
}

// The band next to a single intruder (SingleFrame::band): n̄ per relative column in the rows within D/2 of its
// height, per slice and cycle-averaged, and against the reference over exactly the same rows,
// E = Σ_r w_r n̄₀(r) / Σ_r w_r with w_r the band weight of row r (rows of the reference taken as independent).
void band_fields(Analysis& a, const Config& c, const SingleFrame& s, const Field* n0z) {
  Axis x = x_axis(c, true);
  const int groups = c.slices + 1;  // the last: every slice
  Field band{"band1",
             "n̄₁ in the rows within D/2 of the intruder's height",
             "hosts per pixel",
             {slice_axis(c), x},
             {},
             {},
             0,
             0,
             {}};
  band.value.assign(band.size(), kNaN);
  band.error.assign(band.size(), kNaN);
  Field band_mean =
      series_field("band1_mean", "n̄₁ in the intruder's rows, cycle-averaged", "hosts per pixel", x);
  Field dband = band, dband_mean = band_mean, rel = band, rel_mean = band_mean;
  dband.name = "dband1";
  dband.label = "Δn₁ in the rows within D/2 of the intruder's height";
  dband_mean.name = "dband1_mean";
  dband_mean.label = "Δn₁ in the intruder's rows, cycle-averaged";
  rel.name = "dband1_rel";
  rel.label = "Δn₁ / n̄₀ in the rows within D/2 of the intruder's height";
  rel.units = rel_mean.units = "";
  rel_mean.name = "dband1_rel_mean";
  rel_mean.label = "Δn₁ / n̄₀ in the intruder's rows, cycle-averaged";
  std::vector<double> neff;
  double e_all = 0, ve_all = 0;
  const double w_all = s.band().weight(c.slices);
  std::optional<RowBlocks> blocks;
  if (n0z) blocks.emplace(c, s.band(), s.band_row_blocks(), *n0z);
  for (int g = 0; g < groups; ++g) {
    const bool all = g == c.slices;
    double e = 0, ve = 0;
    if (!all && n0z) {
      const double wk = s.band().weight(g);
      for (int r = 0; r < c.nz && wk > 0; ++r) {
        const double w = s.band_rows()[static_cast<std::size_t>(g) * c.nz + r];
        if (w == 0) continue;
        e += w / wk * n0z->value[g * c.nz + r];
        ve += std::pow(w / wk * n0z->error[g * c.nz + r], 2);
        e_all += w / w_all * n0z->value[g * c.nz + r];
        ve_all += std::pow(w / w_all * n0z->error[g * c.nz + r], 2);
      }
    }
    if (all) {
      e = e_all;
      ve = ve_all;
    }
    for (int i = 0; i < c.nx; ++i) {
      const Estimate m = s.band().estimate(g, i);
      if (m.samples == 0) continue;
      const std::size_t o = all ? static_cast<std::size_t>(i) : static_cast<std::size_t>(g) * c.nx + i;
      Field& fb = all ? band_mean : band;
      fb.value[o] = m.mean;
      fb.error[o] = m.error;
      if (!all && m.error > 0) neff.push_back(m.n_effective);
      if (!n0z || !(e > 0)) continue;
      Field& fd = all ? dband_mean : dband;
      Field& fr = all ? rel_mean : rel;
      const auto [de, re] = blocks && blocks->ok()
                                ? blocks->errors(static_cast<std::size_t>(g), static_cast<std::size_t>(i))
                                : std::pair{m.error, m.error / e};
      fd.value[o] = m.mean - e;
      fd.error[o] = std::hypot(de, std::sqrt(ve));
      fr.value[o] = m.mean / e - 1.0;
      fr.error[o] = std::hypot(re, m.mean * std::sqrt(ve) / (e * e));
    }
  }
  std::vector<Field*> out{&band, &band_mean};
  if (n0z) out.insert(out.end(), {&dband, &dband_mean, &rel, &rel_mean});
  for (Field* f : out) {
    f->samples = w_all / c.slices;
    f->n_effective = median(neff);
    common_attrs(*f, c);
    f->attrs["band_half_height_m"] = 0.5 * c.intruder_diameter;
    a.fields.push_back(std::move(*f));
  }
}

void single_fields(Analysis& a, const Config& c, const SingleFrame& s, const Profiles* profiles) {
  for (Field& f : frame_maps(a, c, MapSource{&s.map(), 0, 1}, 1, "", profiles))
    a.fields.push_back(std::move(f));
  const Field* n0z = profiles && !profiles->empty() ? &profiles->front() : nullptr;
  a.fields.push_back(slice_series("intruder_z", "intruder height", "m", c, s.height(), 0, 1));
  band_fields(a, c, s, n0z);
  if (n0z)
    halo(a, c, s, *n0z);
  else
    a.notes.push_back("halo depth and Δn₁, ΔK₁ need a reference run (stats.reference or --reference)");
}

void cluster_fields(Analysis& a, const Config& c, const Clusters& cl) {
  const Estimate nn = cl.scalars().estimate(0, 0), big = cl.scalars().estimate(0, 1);
  add_scalar(a, "cluster_nn_distance", "m", nn.mean, nn.error, nn.n_effective, nn.samples);
  add_scalar(a, "cluster_largest_fraction", "", big.mean, big.error, big.n_effective, big.samples);
  // Against non-interacting intruders at the same heights (Clusters::null), each difference with its own
  // error.
  static constexpr std::pair<Clusters::Null, const char*> kNull[] = {
      {Clusters::kClustered, "cluster_clustered_fraction"},
      {Clusters::kClusteredNull, "cluster_clustered_fraction_null"},
      {Clusters::kClusteredExcess, "cluster_clustered_fraction_excess"},
      {Clusters::kLargestNull, "cluster_largest_fraction_null"},
      {Clusters::kLargestExcess, "cluster_largest_fraction_excess"},
      {Clusters::kNnNull, "cluster_nn_distance_null"},
      {Clusters::kNnExcess, "cluster_nn_distance_excess"}};
  for (const auto& [e, name] : kNull) {
    const Estimate m = cl.null().estimate(0, e);
    const bool metres = e == Clusters::kNnNull || e == Clusters::kNnExcess;
    add_scalar(a, name, metres ? "m" : "", m.mean, m.error, m.n_effective, m.samples);
  }
  Field sizes = series_field("cluster_sizes", "fraction of intruders in clusters of each size", "",
                             bin_axis(static_cast<int>(cl.sizes().entries())));
  for (std::size_t s = 0; s < cl.sizes().entries(); ++s) {
    sizes.axes[0].coords[s] = static_cast<double>(s + 1);
    const Estimate m = cl.sizes().estimate(0, s);
    sizes.value[s] = m.mean;
    sizes.error[s] = m.error;
  }
  sizes.axes[0].name = "size";
  sizes.axes[0].origin = "cluster size s (intruders)";
  sizes.samples = nn.samples;
  common_attrs(sizes, c);
  sizes.attrs["link_distance_m"] = c.intruder_diameter + c.host_diameter;
  a.fields.push_back(std::move(sizes));
  const std::size_t nb = cl.series().size();
  Field series =
      series_field("cluster_nn_series", "mean nearest-neighbour distance per block", "m",
                   Axis{"time",
                        "s",
                        {},
                        "end of each block of stats.block_cycles cycles, from the start of the measurement"});
  for (std::size_t b = 0; b < nb; ++b) series.axes[0].coords.push_back((b + 1.0) * c.block_cycles * c.period);
  series.value.resize(nb);
  series.error.clear();  // one value per block: its spread is the scatter of the series itself
  for (std::size_t b = 0; b < nb; ++b) series.value[b] = cl.series()[b] / std::max(1.0, cl.series_runs()[b]);
  series.samples = static_cast<double>(c.block_cycles) * c.slices;
  common_attrs(series, c);
  a.fields.push_back(std::move(series));
  a.fields.push_back(slice_series("intruder_z", "mean intruder height", "m", c, cl.height(), 0, 1));
}

// The intruders' mobility (issue 23, the deep bed; Mobility in observers.hpp): the mean squared horizontal
// displacement per lag, and the diffusion coefficient MSD / 2τ at the longest lag seen in two blocks or more.
void mobility_fields(Analysis& a, const Config& c, const Mobility& mob) {
  Axis lags{"lag", "s", {}, "time between slice 0 of two measured cycles (1, 2, 4, … cycles)"};
  for (int g = 0; g < Mobility::kLags; ++g)
    lags.coords.push_back(static_cast<double>(Mobility::lag(g)) * c.period);
  Field msd = series_field("intruder_msd_x", "intruders' horizontal mean squared displacement", "m²", lags);
  std::vector<Estimate> m(Mobility::kLags);
  int last = -1;
  for (int g = 0; g < Mobility::kLags; ++g) {
    m[g] = mob.msd().estimate(g, 0);
    if (m[g].samples <= 0) continue;
    msd.value[g] = m[g].mean;
    msd.error[g] = m[g].error;
    if (mob.msd().blocks_with_samples(g) >= 2) last = g;
  }
  msd.samples = m[0].samples;
  msd.n_effective = m[0].n_effective;
  common_attrs(msd, c);
  msd.attrs["intruders"] = c.intruders;
  a.fields.push_back(std::move(msd));
  if (last < 0) return;
  const double tau = static_cast<double>(Mobility::lag(last)) * c.period;
  add_scalar(a, "intruder_diffusion_x", "m²/s", m[last].mean / (2 * tau), m[last].error / (2 * tau),
             m[last].n_effective, m[last].samples);
  add_scalar(a, "intruder_diffusion_lag", "s", tau, 0, 0, m[last].samples);
}

// Error of even − odd at slice k. Even and odd cycles share every block: from the difference's own series of
// block means where the blocks are kept (a slow drift both share cancels), else both errors in quadrature
// (too large by that drift).
double even_odd_error(const BlockSums& com, int k, int slices, double quadrature) {
  const std::vector<double> be = com.block_means(k, 1, 1, 0), bo = com.block_means(slices + k, 1, 1, 0);
  std::vector<double> db;
  for (std::size_t b = 0; b < be.size() && b < bo.size(); ++b)
    if (std::isfinite(be[b]) && std::isfinite(bo[b])) db.push_back(be[b] - bo[b]);
  if (db.size() < 2) return quadrature;
  const double n = static_cast<double>(db.size());
  double mean = 0, ss = 0;
  for (double v : db) mean += v / n;
  for (double v : db) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / (n * (n - 1)));
}

// The period-1 check (issue 23, Γ = 6; PeriodCheck in observers.hpp): the centre of mass height per parity
// and slice, even − odd per slice, and its RMS over the slices beside the RMS noise alone would give.
void period_fields(Analysis& a, const Config& c, const PeriodCheck& per) {
  const BlockSums& com = per.com();
  Field par{"com_z_parity",
            "centre of mass height in even and odd cycles",
            "m",
            {Axis{"parity", "", {0, 1}, "measured cycle number modulo 2"}, slice_axis(c)},
            {},
            {},
            0,
            0,
            {}};
  par.value.assign(par.size(), kNaN);
  par.error.assign(par.size(), kNaN);
  Field diff =
      series_field("com_z_even_minus_odd", "centre of mass height, even − odd cycles", "m", slice_axis(c));
  double sum2 = 0, var2 = 0, noise2 = 0;
  int formed = 0;
  for (int k = 0; k < c.slices; ++k) {
    const Estimate e = com.estimate(k, 0), o = com.estimate(c.slices + k, 0);
    par.value[k] = e.mean;
    par.error[k] = e.error;
    par.value[c.slices + k] = o.mean;
    par.error[c.slices + k] = o.error;
    const double d = e.mean - o.mean, err = even_odd_error(com, k, c.slices, std::hypot(e.error, o.error));
    diff.value[k] = d;
    diff.error[k] = err;
    if (!std::isfinite(d)) continue;
    sum2 += d * d;
    var2 += d * d * err * err;
    noise2 += err * err;
    ++formed;
  }
  par.samples = diff.samples = com.total_weight() / (2.0 * c.slices);
  common_attrs(par, c);
  common_attrs(diff, c);
  a.fields.push_back(std::move(par));
  a.fields.push_back(std::move(diff));
  if (formed == 0) return;
  // Its error is linear in the slices' errors (taken as independent; the jackknife replicas carry their
  // correlation). Noise alone gives an RMS near the noise floor, not 0.
  const double rms = std::sqrt(sum2 / formed);
  add_scalar(a, "com_z_period2_rms", "m", rms, rms > 0 ? std::sqrt(var2) / (formed * rms) : kNaN, 0,
             com.total_weight());
  add_scalar(a, "com_z_period2_noise", "m", std::sqrt(noise2 / formed), 0, 0, com.total_weight());
}

// The fields of the mobility and the period check, where the statistics have them (layout 4).
void motion_fields(Analysis& a, const Config& c, const StatsSet& run) {
  if (run.mobility()) mobility_fields(a, c, *run.mobility());
  if (run.period()) period_fields(a, c, *run.period());
}

}  // namespace detail

using namespace detail;

const Field* Analysis::find(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const Scalar* Analysis::scalar(const std::string& name) const {
  for (const auto& s : scalars)
    if (s.name == name) return &s;
  return nullptr;
}

Analysis analyse(const StatsSet& run_in, const StatsSet* reference_in) {
  StatsSet run = run_in;  // sealed copies: the open block counts as a block for every observer alike
  run.close_block();
  const Config& c = run.config();
  Analysis a;
  std::optional<StatsSet> ref;
  if (reference_in) {
    if (!reference_in->lab())
      throw Error(
          "the reference run has no lab-frame statistics: it must be a run of the same bed without "
          "intruders, with stats.enabled = true");
    if (const std::string d = c.reference_difference(reference_in->config()); !d.empty())
      throw Error("the reference run does not fit this run's bed or grid (" + d + ")");
    ref = *reference_in;
    ref->close_block();
  }
  add_scalar(a, "samples", "", static_cast<double>(run.samples()), 0, 0, static_cast<double>(run.samples()));
  add_scalar(a, "cycles", "", static_cast<double>(run.samples()) / c.slices, 0, 0,
             static_cast<double>(run.samples()));
  add_scalar(a, "blocks", "", static_cast<double>(run.blocks()), 0, 0, static_cast<double>(run.blocks()));
  add_scalar(a, "runs", "", run.runs(), 0, 0, run.runs());
  if (run.blocks() < 2)
    a.notes.push_back(
        "fewer than two blocks of stats.block_cycles cycles: the standard errors are undefined (NaN)");

  Profiles profiles;
  bool have_ref = false;
  if (ref) {
    reference_fields(a, c, *ref->lab(), profiles, true);
    have_ref = true;
  } else if (run.lab()) {
    reference_fields(a, c, *run.lab(), profiles);
    have_ref = true;
  }
  if (run.single()) single_fields(a, c, *run.single(), have_ref ? &profiles : nullptr);
  if (run.pair()) pair_fields(a, c, *run.pair(), have_ref ? &profiles : nullptr);
  if (run.clusters()) cluster_fields(a, c, *run.clusters());
  motion_fields(a, c, run);
  occupancy_fields(a, c);
  const double host_samples = static_cast<double>(c.hosts) * static_cast<double>(run.samples());
  double over = 0;
  if (run.single()) over = run.single()->overflow();
  if (run.pair()) over = std::max(over, run.pair()->overflow());
  if (run.lab()) over = std::max(over, run.lab()->overflow());
  if (host_samples > 0) {
    add_scalar(a, "overflow_fraction", "", over / host_samples, 0, 0, host_samples);
    if (over / host_samples > 0.01)
      a.notes.push_back("more than 1 % of the hosts were above the grid: raise stats.height");
  }
  add_paper_measures(a, c);
  return a;
}

}  // namespace vb::stats

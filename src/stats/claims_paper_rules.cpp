// The functions that apply the paper's rules (claims_paper_rules.hpp); the claims' sentences and rules
// are in claims_paper.cpp.
#include "stats/claims_paper_rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include "stats/claims.hpp"
#include "stats/claims_measures.hpp"

namespace vb::stats::rules {

constexpr int kBin = 3;               // separation 3–4 D
constexpr double kFarFieldD = 6.0;    // the far field begins 6 D from the intruder
constexpr double kPaperHalo = -0.05;  // "of around 5 %"
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const ClaimOptions& opts(const ClaimInput& in) {
  static const ClaimOptions defaults;
  return in.options ? *in.options : defaults;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// Value and error of entry i of a field (NaN when missing).
Number entry(const Field* f, std::size_t i, const std::string& name) {
  if (!f || i >= f->value.size()) return {name, kNaN, kNaN, ""};
  return {name, f->value[i], f->error.empty() ? kNaN : f->error[i], f->units};
}
Number scalar(const ClaimRun& r, const std::string& key, const std::string& name) {
  const Scalar* s = r.scalar(key);
  return s ? Number{name, s->value, s->error, s->unit} : Number{name, kNaN, kNaN, ""};
}
Number table(const ClaimRun& r, const std::string& field, int bin, int slice, const std::string& name) {
  const Field* f = r.find(field);
  if (!f || f->axes.size() != 2 || bin >= static_cast<int>(f->axes[0].size())) return {name, kNaN, kNaN, ""};
  return entry(f, f->offset({std::size_t(bin), std::size_t(slice)}), name);
}
Number named(Number n, const std::string& name, const std::string& unit = "") {
  n.name = name;
  if (!unit.empty()) n.unit = unit;
  return n;
}
Number difference(const Number& a, const Number& b, double wb, const std::string& name) {
  return {name, a.value - wb * b.value, std::hypot(a.error, wb * b.error), a.unit};
}
Number scaled(Number n, double by, const std::string& unit) {
  n.value /= by;
  n.error /= by;
  n.unit = unit;
  return n;
}

// "Early" and "late": the MD windows (k−1, k] whose mean phase k − ½ lies in [2, 6) and [6, 10) slices.
Number early(const Field& md, int bin = kBin) {
  return named(window_mean(row_of(md, bin), 3, 6), "", md.units);
}
Number late(const Field& md, int bin = kBin) {
  return named(window_mean(row_of(md, bin), 7, 10), "", md.units);
}

// ---- Fig 1: the band through the intruder's rows against the run's far field.
struct Band {
  std::vector<std::size_t> next, excess, far;
  double contact = kNaN, D = kNaN;  // m
};
Band band_of(const ClaimRun& run, const Field& rel) {
  Band b;
  b.D = run.attr("intruder_diameter_m");
  b.contact = 0.5 * (b.D + run.attr("host_diameter_m"));
  b.next = columns_at(rel, b.contact, b.contact + b.D);
  b.excess = columns_at(rel, 3 * b.D, kFarFieldD * b.D);
  b.far = far_columns(rel, kFarFieldD * b.D);
  return b;
}
// The cycle-averaged contrast next to the intruder against the far field (NaN without the fields).
Number halo_contrast(const ClaimRun& run) {
  const Field* mean = run.find("dband1_rel_mean");
  if (!mean) return {"", kNaN, kNaN, ""};
  const Band b = band_of(run, *mean);
  return contrast(row_of(*mean, 0), b.next, b.far);
}
Number far_offset(const ClaimRun& run) {
  const Field& mean = *run.find("dband1_rel_mean");
  return named(mean_of(row_of(mean, 0), band_of(run, mean).far), "the far field's Δn₁/n̄₀ (≥ 6 D)");
}

void fig1_depletion(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Field& rel = *run.find("dband1_rel");
  const Band b = band_of(run, rel);
  r.numbers.push_back(
      named(halo_contrast(run), "Δn₁/n̄₀ next to the intruder − the far field's, cycle-averaged"));
  std::vector<Condition> slices;
  double below = 0;
  for (std::size_t k = 0; k < rel.axes[0].size(); ++k) {
    const Number c = contrast(row_of(rel, k), b.next, b.far);
    slices.push_back(
        with_effect(cond_less("slice " + std::to_string(k), c.value, c.error, 0, opts(in), 3.0), kPaperHalo));
    below += slices.back().verdict == Verdict::reproduced;
  }
  r.conditions.push_back(
      cond_all("below the far field at every phase slice (one above it by 3σ contradicts)", slices));
  r.numbers.push_back(
      {"phase slices below the far field by 2σ", below, kNaN, "of " + std::to_string(slices.size())});
  r.numbers.push_back(far_offset(run));
  const Field& mean = *run.find("dband1_rel_mean");
  r.numbers.push_back(named(mean_of(row_of(mean, 0), b.next), "Δn₁/n̄₀ next to the intruder (against n̄₀)"));
}

void fig1_depletion_size(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Field& mean = *run.find("dband1_rel_mean");
  const Band b = band_of(run, mean);
  const Number c =
      named(halo_contrast(run), "Δn₁/n̄₀ next to the intruder − the far field's, cycle-averaged (band mean)");
  r.numbers.push_back(c);
  r.numbers.push_back({"the paper's reading", kPaperHalo, 0, ""});
  const double factor = kPaperHalo / c.value;
  r.numbers.push_back(
      {"the paper's 5 % over the measured", factor, std::fabs(factor * c.error / c.value), "×"});
  r.numbers.push_back(named(deepest_contrast(mean, b.contact, kFarFieldD * b.D),
                            "the deepest column (both sides averaged) − the far field"));
  r.numbers.push_back(named(mean_of(row_of(mean, 0), b.next), "Δn₁/n̄₀ next to the intruder (against n̄₀)"));
  if (c.value < 0 && factor > 1)
    r.note = "the depletion is smaller than the paper's 5 %, by a factor " + num(factor);
  else if (c.value < 0)
    r.note = "the depletion is larger than the paper's 5 %, by a factor " + num(1 / factor);
  r.conditions.push_back(with_effect(cond_between("within a factor of two of −5 %", c.value, c.error,
                                                  2 * kPaperHalo, 0.5 * kPaperHalo, opts(in)),
                                     kPaperHalo));
}

void fig1_range(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Field& mean = *run.find("dband1_rel_mean");
  const Band b = band_of(run, mean);
  const Number range = named(scaled(depletion_range(mean, b.contact, kFarFieldD * b.D), b.D, "D"),
                             "horizontal range of the depletion against the far field");
  r.numbers.push_back(range);
  const Number old = scalar(run, "halo_band_range", "the same against n̄₀");
  if (std::isfinite(old.value)) r.numbers.push_back(scaled(old, b.D, "D"));
  // A range is of a depletion: the one next to the intruder must be there first.
  const Number c = halo_contrast(run);
  r.numbers.push_back(named(c, "Δn₁/n̄₀ next to the intruder − the far field's, cycle-averaged"));
  r.conditions.push_back(
      prerequisite(cond_less("a depletion next to the intruder", c.value, c.error, 0, opts(in))));
  if (!std::isfinite(range.value))
    r.note = "no range: nothing below the far field next to the intruder, or no crossing within W/2";
  r.conditions.push_back(with_effect(
      cond_between("within a factor of two of 3 D", range.value, range.error, 1.5, 6.0, opts(in)), 3.0));
}

void fig1_excess(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Field& mean = *run.find("dband1_rel_mean");
  const Band b = band_of(run, mean);
  const Series s = row_of(mean, 0);
  const Number e = named(contrast(s, b.excess, b.far), "Δn₁/n̄₀ at 3–6 D − the far field's, cycle-averaged");
  r.numbers.push_back(e);
  r.numbers.push_back(named(mean_of(s, b.excess), "Δn₁/n̄₀ at 3–6 D (against n̄₀)"));
  r.numbers.push_back(far_offset(run));
  r.conditions.push_back(cond_greater("above the far field", e.value, e.error, 0, opts(in)));
}

void e07_no_halo(const ClaimInput& in, ClaimResult& r) {
  const Number c7 = named(halo_contrast(*in.runs[0]), "Δn₁/n̄₀ next to the intruder − far field, 0.7");
  const Number c9 = named(halo_contrast(*in.runs[1]), "the same in the all-0.9 system");
  const Number q = difference(c7, c9, 0.5, "0.7's contrast − half the 0.9 system's");
  r.numbers.push_back(c7);
  r.numbers.push_back(c9);
  r.numbers.push_back(q);
  const Field& m7 = *in.runs[0]->find("dband1_rel_mean");
  r.numbers.push_back(named(mean_of(row_of(m7, 0), band_of(*in.runs[0], m7).next),
                            "Δn₁/n̄₀ next to the intruder at 0.7 (against n̄₀)"));
  // "No longer a significant reduction" needs the reduction the 0.9 system has.
  r.conditions.push_back(
      prerequisite(cond_less("the all-0.9 system has a halo", c9.value, c9.error, 0, opts(in))));
  // The paper's statement: no reduction at 0.7, so q = −½ c₉.
  r.conditions.push_back(with_effect(
      cond_greater("above half the all-0.9 system's halo", q.value, q.error, 0, opts(in)), -0.5 * c9.value));
}

// The shock front on the no-intruder reference: the height of the maximum of −dK̄₀/dz per slice and its
// prominence (stats/eos.hpp).
void shock_front(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Field* z = run.find("shock_z");
  const Field* prom = run.find("shock_prominence");
  const double threshold = run.attr("significance_threshold");
  ClaimOptions strict = opts(in);
  strict.z_hold = std::isfinite(threshold) ? threshold : 3.0;
  for (int k : {0, 4, 8}) {
    const Number p = entry(prom, k, "");
    const Number h = entry(z, k, "front height at k = " + std::to_string(k));
    r.numbers.push_back(named(h, h.name));
    if (!std::isfinite(h.value)) {
      // No peak of −dK̄₀/dz inside the bed at all: the front the paper marks is not there.
      r.conditions.push_back({"front at k = " + std::to_string(k) + ": no peak inside the bed", 0, 0,
                              -INFINITY, Verdict::contradicted, kNaN});
      continue;
    }
    r.conditions.push_back(
        cond_greater("significant front at k = " + std::to_string(k), p.value, p.error, 0, strict));
  }
}

void shock_rising(const ClaimInput& in, ClaimResult& r) {
  const Field* z = in.runs[0]->find("shock_z");
  const Number z0 = entry(z, 0, ""), z4 = entry(z, 4, ""), z8 = entry(z, 8, "");
  const Number up1 = difference(z4, z0, 1, "front's rise from k = 0 to 4");
  const Number up2 = difference(z8, z4, 1, "front's rise from k = 4 to 8");
  r.numbers.push_back(up1);
  r.numbers.push_back(up2);
  r.conditions.push_back(cond_greater("rising from k = 0 to 4", up1.value, up1.error, 0, opts(in)));
  r.conditions.push_back(cond_greater("rising from k = 4 to 8", up2.value, up2.error, 0, opts(in)));
}

void shock_dissipated(const ClaimInput& in, ClaimResult& r) {
  const Field* prom = in.runs[0]->find("shock_prominence");
  const Number p8 = entry(prom, 8, ""), p12 = entry(prom, 12, "prominence at k = 12");
  const Number d = difference(p12, p8, 0.5, "");
  r.numbers.push_back(named(p12, "prominence at k = 12"));
  r.numbers.push_back(named(p8, "prominence at k = 8"));
  r.conditions.push_back(
      cond_less("dissipated by k = 12: prominence below half that at k = 8", d.value, d.error, 0, opts(in)));
}

void fig3_merge(const ClaimInput& in, ClaimResult& r) {
  const Number c =
      entry(in.runs[0]->find("gap_contrast_mean"), kBin, "n̄ between − outside, 3–4 D, cycle-averaged");
  r.numbers.push_back(c);
  r.conditions.push_back(cond_less("negative (more depleted between)", c.value, c.error, 0, opts(in)));
}

// Fig 4 at 3–4 D, in the rows of the left intruder's mean height ± D/2: ΔK₂ between the intruders and
// between − outside (equal widths) at panel (b) k = 4 and (c) k = 8.
Number dk2(const ClaimInput& in, const char* field, int k, const char* what) {
  return table(*in.runs[0], field, kBin, k, std::string("ΔK₂ ") + what + " at k = " + std::to_string(k));
}

void fig4b_more_negative(const ClaimInput& in, ClaimResult& r) {
  const Number c4 = dk2(in, "dk2_contrast", 4, "between − outside");
  r.numbers.push_back(c4);
  r.numbers.push_back(dk2(in, "dk2_between", 4, "between"));
  r.conditions.push_back(
      cond_less("more negative between than outside at k = 4", c4.value, c4.error, 0, opts(in)));
}

void fig4c_positive(const ClaimInput& in, ClaimResult& r) {
  const Number b8 = dk2(in, "dk2_between", 8, "between");
  r.numbers.push_back(b8);
  r.conditions.push_back(cond_greater("positive between at k = 8", b8.value, b8.error, 0, opts(in)));
}

void fig4c_more_positive(const ClaimInput& in, ClaimResult& r) {
  const Number c8 = dk2(in, "dk2_contrast", 8, "between − outside");
  r.numbers.push_back(c8);
  r.numbers.push_back(dk2(in, "dk2_outside", 8, "outside"));
  r.conditions.push_back(
      cond_greater("more positive between than outside at k = 8", c8.value, c8.error, 0, opts(in)));
}

void fig5_early_attraction(const ClaimInput& in, ClaimResult& r) {
  const Number e = named(early(*in.runs[0]->find("force_md")), "MD force, windows at phase 2–6 slices");
  r.numbers.push_back(e);
  r.conditions.push_back(cond_greater("attraction early", e.value, e.error, 0, opts(in)));
}

void fig5_late_repulsion(const ClaimInput& in, ClaimResult& r) {
  const Number l = named(late(*in.runs[0]->find("force_md")), "MD force, windows at phase 6–10 slices");
  r.numbers.push_back(l);
  r.conditions.push_back(cond_less("repulsion later", l.value, l.error, 0, opts(in)));
}

// ---- Fig 5: EOS against MD, at each reasonable pixel choice.
struct PixelChoice {
  const char* name;      // for the numbers
  const char* window;    // the EOS force averaged over the MD windows
  const char* snapshot;  // the EOS force at the slices, which neighbouring windows share
};
constexpr PixelChoice kPixels[] = {
    {"the paper's pixel (the column beside the intruder at its height)", "force_eos_window", "force_eos"},
    {"the column beside the intruder over its rows ± D/2", "force_eos_rows_window", "force_eos_rows"}};

// A one-bin [bin, slice] table of `s` (errors `e`), for eos_md_agreement.
Field one_bin(const Series& s, const Series& e) {
  Field f{"", "", "", {Axis{"bin", "", {0}, ""}, Axis{"slice", "", {}, ""}}, s.value, e.error, 0, 0, {}};
  for (std::size_t k = 0; k < s.size(); ++k) f.axes[1].coords.push_back(static_cast<double>(k));
  return f;
}
// ½(s(k−1) + s(k)): the window (k−1, k] from the snapshots.
Series windows_of(const Series& s) {
  Series w = s;
  const std::size_t n = s.size();
  for (std::size_t k = 0; k < n; ++k) w.value[k] = 0.5 * (s.value[k] + s.value[(k + n - 1) % n]);
  return w;
}

// The slope (shape = false) or correlation (true) of EOS against MD at each pixel choice, and how the second
// choice compares with the first (r₂ − r₁, a₂ / a₁); errors redrawn from the MD windows and the EOS
// snapshots (neighbouring windows share a snapshot; both choices share the MD force).
struct AtPixels {
  std::vector<Number> at;
  Number compare;
};
AtPixels agreement_at_pixels(const ClaimRun& run, bool shape) {
  const Series md = row_of(*run.find("force_md"), kBin);
  std::vector<Series> win, inputs{md};
  for (const PixelChoice& p : kPixels) {
    win.push_back(row_of(*run.find(p.window), kBin));
    inputs.push_back(row_of(*run.find(p.snapshot), kBin));
  }
  // Statistic of choice i from redrawn MD windows and EOS snapshots (the windows' own errors as weights).
  auto stat = [&](const std::vector<Series>& in, std::size_t i) {
    const Agreement g = eos_md_agreement(one_bin(in[0], md), one_bin(windows_of(in[i + 1]), win[i]), 0);
    return shape ? g.correlation.value : g.slope.value;
  };
  auto compare = [&](const std::vector<Series>& in) {
    return shape ? stat(in, 1) - stat(in, 0) : stat(in, 1) / stat(in, 0);
  };
  AtPixels out;
  for (std::size_t i = 0; i < win.size(); ++i) {
    const Agreement g = eos_md_agreement(one_bin(md, md), one_bin(win[i], win[i]), 0);
    const Number v = shape ? g.correlation : g.slope;
    auto stat_i = [&](const std::vector<Series>& in) { return stat(in, i); };
    out.at.push_back(
        {std::string(shape ? "correlation over phase" : "slope of EOS against MD") + " at " + kPixels[i].name,
         v.value, std::isfinite(v.value) ? redrawn_error(inputs, stat_i) : kNaN, ""});
  }
  const double c = shape ? out.at[1].value - out.at[0].value : out.at[1].value / out.at[0].value;
  out.compare = {shape ? "correlation, rows − the paper's pixel" : "slope, rows / the paper's pixel", c,
                 std::isfinite(c) ? redrawn_error(inputs, compare) : kNaN, ""};
  return out;
}

void fig5_agreement(const ClaimInput& in, ClaimResult& r, bool shape) {
  const AtPixels p = agreement_at_pixels(*in.runs[0], shape);
  const std::vector<Number>& at = p.at;
  for (const Number& n : at) r.numbers.push_back(n);
  double lo = INFINITY, hi = -INFINITY;
  for (const Number& n : at) {
    lo = std::min(lo, n.value);
    hi = std::max(hi, n.value);
  }
  r.numbers.push_back({"spread over the pixel choices (max − min)", hi - lo, kNaN, ""});
  r.numbers.push_back(p.compare);
  // The pixel must not decide the verdict: the choices agree within the claim's own tolerance.
  const Number& d = p.compare;
  if (shape) {
    r.conditions.push_back(
        prerequisite(cond_between("the pixel choices' correlations within ± 0.5 of each other", d.value,
                                  d.error, -0.5, 0.5, opts(in))));
    r.conditions.push_back(with_effect(
        cond_greater("correlation at the paper's pixel above 0.5", at[0].value, at[0].error, 0.5, opts(in)),
        0.9));
  } else {
    r.conditions.push_back(
        prerequisite(cond_between("the pixel choices' slopes within a factor of two of each other", d.value,
                                  d.error, 0.5, 2.0, opts(in))));
    r.conditions.push_back(with_effect(cond_between("slope at the paper's pixel within a factor of two of 1",
                                                    at[0].value, at[0].error, 0.5, 2.0, opts(in)),
                                       1.0));
    if (!std::isfinite(at[0].value))
      r.note = "the MD force is consistent with zero over the cycle (Σ (M² − σ_M²) ≤ 0): no slope yet";
  }
}

// ---- The pair force's curve against separation (Fig 5 inset).
Number curve(const ClaimRun& run, const std::string& name) {
  return named(curve_mean(*run.find("force_md_mean"), run.find("separation_time")), name);
}
// The bins of the curve attractive and repulsive by 2σ, and how the pair sits against a uniform one.
void curve_evidence(const ClaimRun& run, const std::string& system, ClaimResult& r) {
  const Field& f = *run.find("force_md_mean");
  double up = 0, down = 0;
  const std::vector<std::size_t> bins = visited_bins(f);
  for (std::size_t b : bins) {
    up += f.value[b] > 2 * f.error[b];
    down += f.value[b] < -2 * f.error[b];
  }
  const std::string of = "of " + std::to_string(bins.size()) + " visited bins";
  r.numbers.push_back({"bins attractive by 2σ" + system, up, kNaN, of});
  r.numbers.push_back({"bins repulsive by 2σ" + system, down, kNaN, of});
  r.numbers.push_back(named(entry(&f, kBin, ""), "cycle-averaged MD force at 3–4 D" + system));
  if (const Field* occ = run.find("separation_time"))
    r.numbers.push_back(named(bunching(*occ, run.attr("width_m"), run.attr("intruder_diameter_m")),
                              "time at 1–5 D against a uniform pair" + system));
}

void net_force(const ClaimInput& in, ClaimResult& r, bool attractive) {
  const Number c = curve(*in.runs[0], "cycle-averaged MD force over the visited separations (time-weighted)");
  r.numbers.push_back(c);
  curve_evidence(*in.runs[0], "", r);
  if (attractive)
    r.conditions.push_back(cond_greater("attractive", c.value, c.error, 0, opts(in)));
  else
    r.conditions.push_back(cond_less("repulsive", c.value, c.error, 0, opts(in)));
}

// ---- The 0.7 system against the 0.9 one, at every bin with data in both.
// Bins b ≥ 1 whose windows k0 … k1 all have an error in both tables (by the errors alone, so that a block
// replica of the fields judges the same bins).
std::vector<std::size_t> bins_with_windows(const Field& a, const Field& b, int k0, int k1) {
  std::vector<std::size_t> out;
  for (std::size_t bin = 1; bin < std::min(a.axes[0].size(), b.axes[0].size()); ++bin) {
    bool ok = true;
    for (const Field* f : {&a, &b}) {
      const Series s = row_of(*f, bin);
      for (int k = k0; k <= k1 && ok; ++k) {
        const std::size_t i = static_cast<std::size_t>(k % static_cast<int>(s.size()));
        ok = std::isfinite(s.error[i]) && s.error[i] > 0;
      }
    }
    if (ok) out.push_back(bin);
  }
  return out;
}

std::string bin_name(std::size_t b) {
  return std::to_string(b) + "–" + std::to_string(b + 1) + " D";
}

// The interaction's range: "over a range of about five intruder diameters" (the paper's abstract), bins 1–4.
// Beyond it the paper expects no force, so no shift either; those bins are reported, not judged.
constexpr std::size_t kRangeBins = 4;

// A clause at every bin ≥ 1 with data in both systems: the number q(0.7) − q(0.9) below zero at each bin
// within the interaction's range (each by 2σ; one above zero by 3σ, the bar for several looks,
// contradicts).
void shift_at_bins(const ClaimInput& in, ClaimResult& r, const std::vector<std::size_t>& bins,
                   const std::function<Number(const ClaimRun&, std::size_t)>& q, const std::string& what) {
  // The paper's separation first: the headline.
  std::vector<std::size_t> order = bins;
  std::stable_partition(order.begin(), order.end(), [](std::size_t b) { return b == kBin; });
  std::vector<Condition> parts;
  for (std::size_t b : order) {
    const Number d =
        difference(q(*in.runs[0], b), q(*in.runs[1], b), 1, what + ", 0.7 − 0.9, " + bin_name(b));
    r.numbers.push_back(d);
    if (b <= kRangeBins) parts.push_back(cond_less(bin_name(b), d.value, d.error, 0, opts(in), 3.0));
  }
  if (parts.empty()) r.note = "no bin within 1–5 D has data in both systems";
  r.conditions.push_back(
      cond_all("lower at 0.7 at every bin within 1–5 D with data (one higher by 3σ contradicts)", parts));
}

void e07_early_weaker(const ClaimInput& in, ClaimResult& r) {
  const Field& m7 = *in.runs[0]->find("force_md");
  const Field& m9 = *in.runs[1]->find("force_md");
  shift_at_bins(
      in, r, bins_with_windows(m7, m9, 3, 6),
      [](const ClaimRun& run, std::size_t b) { return early(*run.find("force_md"), static_cast<int>(b)); },
      "early MD force");
}

// The repulsive part of a waveform: its most repulsive run of four windows (the width of "later", ± 2 slices)
// wherever in the cycle it lies, and that run's mean phase (slices).
struct Repulsion {
  double value = kNaN, phase = kNaN;
};
Repulsion repulsion_of(const Series& s) {
  Repulsion best;
  const int n = static_cast<int>(s.size());
  for (int k = 0; k < n; ++k) {
    const double v = window_mean(s, k, k + 3).value;
    if (std::isfinite(v) && !(v >= best.value))
      best = {v, std::fmod(k + 1.0, n)};  // windows k … k+3: k+1 mid
  }
  return best;
}
Number repulsion(const ClaimRun& run, std::size_t bin) {
  const Field& md = *run.find("force_md");
  const Series s = row_of(md, bin);
  const double v = repulsion_of(s).value;
  auto f = [](const std::vector<Series>& in) { return repulsion_of(in[0]).value; };
  return {"", v, std::isfinite(v) ? redrawn_error({s}, f) : kNaN, md.units};
}

// At 3–4 D: the windows repulsive by 2σ, and where the repulsion sits.
void repulsion_shape(const ClaimRun& run, const std::string& system, ClaimResult& r) {
  const Series s = row_of(*run.find("force_md"), kBin);
  double count = 0;
  for (std::size_t k = 0; k < s.size(); ++k) count += s.value[k] < -2 * s.error[k];
  r.numbers.push_back(
      {"windows repulsive by 2σ at 3–4 D, " + system, count, kNaN, "of " + std::to_string(s.size())});
  r.numbers.push_back(
      {"mean phase of the strongest repulsion at 3–4 D, " + system, repulsion_of(s).phase, kNaN, "slices"});
}

void e07_repulsion_stronger(const ClaimInput& in, ClaimResult& r) {
  const Field& m7 = *in.runs[0]->find("force_md");
  const Field& m9 = *in.runs[1]->find("force_md");
  shift_at_bins(in, r, bins_with_windows(m7, m9, 0, static_cast<int>(m7.axes[1].size()) - 1), repulsion,
                "strongest repulsion (four windows)");
  repulsion_shape(*in.runs[0], "0.7", r);
  repulsion_shape(*in.runs[1], "0.9", r);
  const Number l = difference(late(m7), late(m9), 1, "late MD force (k = 7 … 10), 0.7 − 0.9, 3–4 D");
  r.numbers.push_back(l);
}

void e07_net_shift(const ClaimInput& in, ClaimResult& r) {
  const std::vector<std::size_t> v7 = visited_bins(*in.runs[0]->find("force_md_mean")),
                                 v9 = visited_bins(*in.runs[1]->find("force_md_mean"));
  std::vector<std::size_t> both;
  for (std::size_t b : v7)
    if (std::find(v9.begin(), v9.end(), b) != v9.end()) both.push_back(b);
  shift_at_bins(
      in, r, both, [](const ClaimRun& run, std::size_t b) { return entry(run.find("force_md_mean"), b, ""); },
      "cycle-averaged MD force");
}

void clustering_09(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Number c =
      scalar(run, "cluster_clustered_fraction_excess", "fraction in clusters of ≥ 2, actual − null");
  const Number l = scalar(run, "cluster_largest_fraction_excess", "largest cluster / N, actual − null");
  r.numbers.push_back(c);
  r.numbers.push_back(l);
  r.conditions.push_back(
      cond_greater("more intruders in clusters than the null", c.value, c.error, 0, opts(in)));
  r.conditions.push_back(cond_greater("larger clusters than the null", l.value, l.error, 0, opts(in)));
}

void clustering_07(const ClaimInput& in, ClaimResult& r) {
  const Number c7 = scalar(*in.runs[0], "cluster_clustered_fraction_excess", "excess in clusters at 0.7");
  const Number c9 = scalar(*in.runs[1], "cluster_clustered_fraction_excess", "excess in clusters at 0.9");
  const Number d = difference(c7, c9, 0.5, "excess at 0.7 − half the excess at 0.9");
  r.numbers.push_back(c7);
  r.numbers.push_back(c9);
  r.numbers.push_back(d);
  r.conditions.push_back(
      prerequisite(cond_greater("the all-0.9 system clusters", c9.value, c9.error, 0, opts(in))));
  // "No clustering": no excess at 0.7, so d = −½ c₉.
  r.conditions.push_back(
      with_effect(cond_less("below half the 0.9 system's", d.value, d.error, 0, opts(in)), -0.5 * c9.value));
}

// ---- Γ = 6 against Γ = 3.6: the force at 3–4 D is a pulse; waveforms are compared by a matched filter.
Harmonic harmonic(const ClaimRun& run) {
  const Field& md = *run.find("force_md");
  auto it = md.attrs.find("window_phase_offset_slices");
  return first_harmonic(md, kBin, it == md.attrs.end() ? -0.5 : it->second);
}
Matched matched(const ClaimInput& in) {
  return matched_filter(row_of(*in.runs[0]->find("force_md"), kBin),
                        row_of(*in.runs[1]->find("force_md"), kBin));
}

// The period-1 check (issue 23): the Γ = 6 claims fold the force onto one cycle, which holds only if the bed
// repeats every cycle. Equivalence, not the absence of evidence: the even − odd centre-of-mass height within
// ± 5 % of the centre of mass's excursion through the cycle at every slice (fails at 3σ beyond it in one
// slice: 20 slices), a prerequisite. Statistics before this version lack the field: a note says so.
constexpr double kPeriodTolerance = 0.05;

void period_one(const ClaimRun& run, const std::string& which, const ClaimInput& in, ClaimResult& r) {
  const Field* d = run.find("com_z_even_minus_odd");
  const Field* p = run.find("com_z_parity");
  if (!d || !p || d->error.empty() || p->value.size() != 2 * d->value.size()) {
    const std::string note = "period-1 not checked (runs before this version)";
    if (r.note.find(note) == std::string::npos) r.note += (r.note.empty() ? "" : "; ") + note;
    return;
  }
  const std::size_t n = d->value.size();
  double lo = kInf, hi = -kInf;
  for (std::size_t k = 0; k < n; ++k) {
    const double z = 0.5 * (p->value[k] + p->value[n + k]);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  const double tol = kPeriodTolerance * (hi - lo);
  std::vector<Condition> parts;
  for (std::size_t k = 0; k < n; ++k) {
    Condition c = cond_between("slice " + std::to_string(k), d->value[k], d->error[k], -tol, tol, opts(in));
    c.z_fail = 3.0;
    judge(c);
    parts.push_back(with_effect(c, 0.0));
  }
  r.numbers.push_back(
      named(scalar(run, "com_z_period2_rms", ""), "even − odd centre-of-mass RMS over slices" + which, "m"));
  r.numbers.push_back(named(scalar(run, "com_z_period2_noise", ""),
                            "its noise floor (RMS of the slices' errors)" + which, "m"));
  r.numbers.push_back({"centre of mass excursion through the cycle" + which, hi - lo, kNaN, "m"});
  r.conditions.push_back(prerequisite(cond_all(
      "period-1" + which + ": even − odd centre-of-mass height within ± 5 % of its excursion at every slice",
      parts)));
}

void gamma6_weaker(const ClaimInput& in, ClaimResult& r) {
  const Matched m = matched(in);
  r.numbers.push_back(named(m.strength, "Γ = 6 waveform projected on the Γ = 3.6 one (at the best lag)"));
  r.numbers.push_back(named(m.lag, "lag of the best match", "slices"));
  const Harmonic h6 = harmonic(*in.runs[0]), h3 = harmonic(*in.runs[1]);
  r.numbers.push_back(named(h6.amplitude, "first-harmonic amplitude at Γ = 6"));
  r.numbers.push_back(named(h3.amplitude, "first-harmonic amplitude at Γ = 3.6"));
  r.conditions.push_back(
      cond_less("weaker at Γ = 6 (projection below 1)", m.strength.value, m.strength.error, 1, opts(in)));
  period_one(*in.runs[0], " at Γ = 6", in, r);
}

void gamma6_later(const ClaimInput& in, ClaimResult& r) {
  const Matched m = matched(in);
  const Number lag = named(m.lag, "lag of Γ = 6 behind Γ = 3.6 (cross-correlation)", "slices");
  r.numbers.push_back(lag);
  const Harmonic h6 = harmonic(*in.runs[0]), h3 = harmonic(*in.runs[1]);
  const double to_slices = 20 / (2 * std::numbers::pi);
  r.numbers.push_back({"first harmonic's phase lag, Γ 6 − 3.6",
                       std::remainder(h6.phase.value - h3.phase.value, 2 * std::numbers::pi) * to_slices,
                       std::hypot(h6.phase.error, h3.phase.error) * to_slices, "slices"});
  r.conditions.push_back(cond_greater("later at Γ = 6", lag.value, lag.error, 0, opts(in)));
  period_one(*in.runs[0], " at Γ = 6", in, r);
}

// The attraction's window mean: Γ = 3.6's early windows, and the same windows moved by the matched lag at
// Γ = 6 (a delayed pulse is compared with itself, not with the windows it has left).
double attraction_shift(const std::vector<Series>& in) {
  const int shift = matched_filter(in[0], in[1], false).shift;
  return window_mean(in[0], 3 + shift, 6 + shift).value - window_mean(in[1], 3, 6).value;
}

void gamma6_attraction(const ClaimInput& in, ClaimResult& r) {
  const Series f6 = row_of(*in.runs[0]->find("force_md"), kBin),
               f3 = row_of(*in.runs[1]->find("force_md"), kBin);
  const int shift = matched_filter(f6, f3, false).shift;
  const std::string& unit = in.runs[1]->find("force_md")->units;
  const Number a6 = named(window_mean(f6, 3 + shift, 6 + shift), "", unit),
               a3 = named(window_mean(f3, 3, 6), "", unit);
  const double d = attraction_shift({f6, f3});
  const Number diff{"attraction's window mean, Γ 6 − 3.6", d,
                    std::isfinite(d) ? redrawn_error({f6, f3}, attraction_shift) : kNaN, a3.unit};
  r.numbers.push_back(diff);
  r.numbers.push_back(named(a6, "at Γ = 6, windows k = 3 … 6 moved by the lag"));
  r.numbers.push_back(named(a3, "at Γ = 3.6, windows k = 3 … 6"));
  r.numbers.push_back(
      {"the integer lag the Γ = 6 windows move by", static_cast<double>(shift), kNaN, "windows"});
  r.conditions.push_back(cond_less("weaker at Γ = 6", diff.value, diff.error, 0, opts(in)));
  period_one(*in.runs[0], " at Γ = 6", in, r);
}

void gamma6_e07(const ClaimInput& in, ClaimResult& r) {
  const Number c9 = curve(*in.runs[0], "force over the visited separations at Γ = 6, 0.9");
  const Number c7 = curve(*in.runs[1], "force over the visited separations at Γ = 6, 0.7");
  r.numbers.push_back(c7);
  r.numbers.push_back(c9);
  curve_evidence(*in.runs[1], " (0.7)", r);
  r.conditions.push_back(cond_greater("attractive at 0.9", c9.value, c9.error, 0, opts(in)));
  r.conditions.push_back(cond_less("repulsive at 0.7", c7.value, c7.error, 0, opts(in)));
  period_one(*in.runs[0], " at Γ = 6, 0.9", in, r);
  period_one(*in.runs[1], " at Γ = 6, 0.7", in, r);
}

// "Prevents the intruders from moving freely": the deep bed's horizontal diffusion coefficient below half the
// ten-layer bed's (the paper gives no size; half is the smallest change called "prevents"), where both runs
// recorded it (Mobility, issue 23).
void deep_mobility(const ClaimInput& in, ClaimResult& r) {
  const Number dd = scalar(*in.runs[0], "intruder_diffusion_x", "intruders' horizontal diffusion, deep bed");
  const Number d10 = scalar(*in.runs[1], "intruder_diffusion_x", "the same, ten layers");
  if (!std::isfinite(dd.value) || !std::isfinite(d10.value)) {
    r.note =
        "the intruders' mobility (the paper's \"prevents the intruders from moving freely\") is not "
        "recorded (runs before this version)";
    return;
  }
  r.numbers.push_back(dd);
  r.numbers.push_back(d10);
  r.numbers.push_back(
      {"deep / ten layers", dd.value / d10.value,
       std::fabs(dd.value / d10.value) * std::hypot(dd.error / dd.value, d10.error / d10.value), ""});
  const Number q = difference(dd, d10, 0.5, "");
  r.conditions.push_back(with_effect(
      cond_less("the intruders move less freely than in the ten-layer bed (diffusion below half of it)",
                q.value, q.error, 0, opts(in)),
      -0.5 * d10.value));
}

void deep(const ClaimInput& in, ClaimResult& r) {
  const Number fd =
      entry(in.runs[0]->find("force_md_mean"), kBin, "cycle-averaged MD force, deep bed, 3–4 D");
  const Number f10 = entry(in.runs[1]->find("force_md_mean"), kBin, "the same, ten layers");
  r.numbers.push_back(fd);
  r.numbers.push_back(f10);
  deep_mobility(in, r);
  // The scale of an interaction: the ten-layer bed's attraction must itself be established.
  r.conditions.push_back(
      prerequisite(cond_greater("the ten-layer bed attracts", f10.value, f10.error, 0, opts(in))));
  const Number hi = difference(fd, f10, 0.5, ""), lo{"", fd.value + 0.5 * f10.value, hi.error, ""};
  r.conditions.push_back(with_effect(
      cond_less("below half the ten-layer force", hi.value, hi.error, 0, opts(in)), -0.5 * f10.value));
  r.conditions.push_back(
      with_effect(cond_greater("above minus half of it", lo.value, lo.error, 0, opts(in)), 0.5 * f10.value));
}

}  // namespace vb::stats::rules

// The paper's claims (../shared/seeds/000_fdbf8c5bfb2d6ec4.txt), each with its sentence, its rule and the
// function that applies the rule. The rules read the paper's words: "about / around X" is a factor of two
// either way of X; "no (significant) X" is X below half of what the paper reports for it, or, where the paper
// gives no number, below half of what the all-0.9 system shows; "early" and "later" in the cycle are the
// phases of Fig 4's panels (b) k = 4 and (c) k = 8, ± 2 slices; the two-intruder numbers are those of the
// paper's separation, 3–4 D (bin 3).
#include <cmath>
#include <limits>
#include <numbers>

#include "stats/claims.hpp"

namespace vb::stats {
namespace {

constexpr int kBin = 3;  // separation 3–4 D
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const ClaimOptions& opts(const ClaimInput& in) {
  static const ClaimOptions defaults;
  return in.options ? *in.options : defaults;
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
Number named(Number n, const std::string& name) {
  n.name = name;
  return n;
}
Number difference(const Number& a, const Number& b, double wb, const std::string& name) {
  return {name, a.value - wb * b.value, std::hypot(a.error, wb * b.error), a.unit};
}

// "Early" and "late": the MD windows (k−1, k] whose mean phase k − ½ lies in [2, 6) and [6, 10) slices.
Number early(const Field& md) {
  return slice_mean(md, kBin, 3, 6);
}
Number late(const Field& md) {
  return slice_mean(md, kBin, 7, 10);
}

void fig1_depletion(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Number all = scalar(run, "halo_band_depletion", "Δn₁/n̄₀ next to the intruder, cycle-averaged");
  r.numbers.push_back(all);
  r.conditions.push_back(cond_between("cycle average within a factor of two of −5 %", all.value, all.error,
                                      -0.10, -0.025, opts(in)));
  const Field* f = run.find("halo_band_depletion");
  std::vector<Condition> slices;
  for (std::size_t k = 0; f && k < f->value.size(); ++k)
    slices.push_back(cond_less("slice " + std::to_string(k), f->value[k], f->error[k], 0, opts(in), 3.0));
  Condition every = cond_all("negative at every phase slice (one positive by 3σ contradicts)", slices);
  double negative = 0;
  for (const auto& c : slices) negative += c.verdict == Verdict::reproduced;
  every.value = negative;
  r.conditions.push_back(every);
  r.numbers.push_back({"phase slices negative by 2σ", negative, kNaN, "of " + std::to_string(slices.size())});
}

void fig1_range(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const double D = run.attr("intruder_diameter_m");
  Number range = scalar(run, "halo_band_range", "horizontal range of the depletion");
  range = {range.name, range.value / D, range.error / D, "D"};
  r.numbers.push_back(range);
  // A range is of a depletion: the one next to the intruder must be there first.
  const Number dep = scalar(run, "halo_band_depletion", "Δn₁/n̄₀ next to the intruder, cycle-averaged");
  r.numbers.push_back(dep);
  r.conditions.push_back(
      prerequisite(cond_less("a depletion next to the intruder", dep.value, dep.error, 0, opts(in))));
  if (!std::isfinite(range.value))
    r.note = "no range: no depletion next to the intruder, or no zero crossing within W/2";
  r.conditions.push_back(
      cond_between("within a factor of two of 3 D", range.value, range.error, 1.5, 6.0, opts(in)));
}

void fig1_excess(const ClaimInput& in, ClaimResult& r) {
  const Number e = scalar(*in.runs[0], "halo_band_excess", "Δn₁/n̄₀ at 3–6 D, cycle-averaged");
  r.numbers.push_back(e);
  r.conditions.push_back(cond_greater("positive", e.value, e.error, 0, opts(in)));
}

void shock(const ClaimInput& in, ClaimResult& r) {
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
  const Number z0 = entry(z, 0, ""), z4 = entry(z, 4, ""), z8 = entry(z, 8, "");
  const Number up1 = difference(z4, z0, 1, ""), up2 = difference(z8, z4, 1, "");
  r.conditions.push_back(cond_greater("rising from k = 0 to 4", up1.value, up1.error, 0, opts(in)));
  r.conditions.push_back(cond_greater("rising from k = 4 to 8", up2.value, up2.error, 0, opts(in)));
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

void fig4_dk2(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Number b4 = table(run, "dk2_between", kBin, 4, "ΔK₂ between at k = 4");
  const Number b8 = table(run, "dk2_between", kBin, 8, "ΔK₂ between at k = 8");
  const Number c4 = table(run, "dk2_contrast", kBin, 4, "ΔK₂ between − outside at k = 4");
  const Number c8 = table(run, "dk2_contrast", kBin, 8, "ΔK₂ between − outside at k = 8");
  for (const Number* n : {&b4, &b8, &c4, &c8}) r.numbers.push_back(*n);
  r.conditions.push_back(cond_less("negative between at k = 4", b4.value, b4.error, 0, opts(in)));
  r.conditions.push_back(cond_greater("positive between at k = 8", b8.value, b8.error, 0, opts(in)));
  r.conditions.push_back(
      cond_less("more negative between than outside at k = 4", c4.value, c4.error, 0, opts(in)));
  r.conditions.push_back(
      cond_greater("more positive between than outside at k = 8", c8.value, c8.error, 0, opts(in)));
}

void fig5_sign(const ClaimInput& in, ClaimResult& r) {
  const Field& md = *in.runs[0]->find("force_md");
  const Number e = named(early(md), "MD force, windows at phase 2–6 slices");
  const Number l = named(late(md), "MD force, windows at phase 6–10 slices");
  r.numbers.push_back(e);
  r.numbers.push_back(l);
  r.conditions.push_back(cond_greater("attraction early", e.value, e.error, 0, opts(in)));
  r.conditions.push_back(cond_less("repulsion later", l.value, l.error, 0, opts(in)));
}

void fig5_agree(const ClaimInput& in, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const Agreement g = eos_md_agreement(*run.find("force_md"), *run.find("force_eos_window"), kBin);
  r.numbers.push_back(named(g.slope, "slope of EOS against MD (same windows)"));
  r.numbers.push_back(named(g.correlation, "correlation over phase"));
  r.numbers.push_back(named(g.chi2_per_slice, "χ² per slice of EOS − MD"));
  if (!std::isfinite(g.slope.value))
    r.note = "the MD force is consistent with zero over the cycle (Σ (M² − σ_M²) ≤ 0): no slope yet";
  r.conditions.push_back(
      cond_between("slope within a factor of two of 1", g.slope.value, g.slope.error, 0.5, 2.0, opts(in)));
}

void net_force(const ClaimInput& in, ClaimResult& r, bool attractive) {
  const Number f = entry(in.runs[0]->find("force_md_mean"), kBin, "cycle-averaged MD force, 3–4 D");
  r.numbers.push_back(f);
  if (attractive)
    r.conditions.push_back(cond_greater("attractive", f.value, f.error, 0, opts(in)));
  else
    r.conditions.push_back(cond_less("repulsive", f.value, f.error, 0, opts(in)));
}

void e07_no_halo(const ClaimInput& in, ClaimResult& r) {
  const Number d =
      scalar(*in.runs[0], "halo_band_depletion", "Δn₁/n̄₀ next to the intruder at 0.7, cycle-averaged");
  r.numbers.push_back(d);
  r.conditions.push_back(
      cond_greater("above −2.5 % (half the paper's halo)", d.value, d.error, -0.025, opts(in)));
}

void e07_force_shift(const ClaimInput& in, ClaimResult& r) {
  const Field& m7 = *in.runs[0]->find("force_md");
  const Field& m9 = *in.runs[1]->find("force_md");
  const Number de = difference(early(m7), early(m9), 1, "early MD force, 0.7 − 0.9");
  const Number dl = difference(late(m7), late(m9), 1, "late MD force, 0.7 − 0.9");
  r.numbers.push_back(de);
  r.numbers.push_back(dl);
  r.conditions.push_back(cond_less("weaker attraction early", de.value, de.error, 0, opts(in)));
  r.conditions.push_back(cond_less("stronger repulsion later", dl.value, dl.error, 0, opts(in)));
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
  r.conditions.push_back(cond_less("below half the 0.9 system's", d.value, d.error, 0, opts(in)));
}

Harmonic harmonic(const ClaimRun& run) {
  const Field& md = *run.find("force_md");
  auto it = md.attrs.find("window_phase_offset_slices");
  return first_harmonic(md, kBin, it == md.attrs.end() ? -0.5 : it->second);
}

void gamma6_weaker(const ClaimInput& in, ClaimResult& r) {
  const Harmonic h6 = harmonic(*in.runs[0]), h3 = harmonic(*in.runs[1]);
  const Number d = difference(h6.amplitude, h3.amplitude, 1, "first-harmonic amplitude, Γ 6 − 3.6");
  r.numbers.push_back(d);
  r.numbers.push_back(named(h6.amplitude, "amplitude at Γ = 6"));
  r.numbers.push_back(named(h3.amplitude, "amplitude at Γ = 3.6"));
  r.conditions.push_back(cond_less("weaker at Γ = 6", d.value, d.error, 0, opts(in)));
}

void gamma6_later(const ClaimInput& in, ClaimResult& r) {
  const Harmonic h6 = harmonic(*in.runs[0]), h3 = harmonic(*in.runs[1]);
  const double slices = in.runs[0]->attr("slices");
  const double n = std::isfinite(slices) ? slices : 20;
  double d = h6.phase.value - h3.phase.value;  // radians, wrapped to (−π, π]
  d = std::remainder(d, 2 * std::numbers::pi);
  const double to_slices = n / (2 * std::numbers::pi);
  const Number lag{"phase lag of the first harmonic, Γ 6 − 3.6", d * to_slices,
                   std::hypot(h6.phase.error, h3.phase.error) * to_slices, "slices"};
  r.numbers.push_back(lag);
  r.conditions.push_back(cond_greater("later at Γ = 6", lag.value, lag.error, 0, opts(in)));
}

void gamma6_attraction(const ClaimInput& in, ClaimResult& r) {
  const Harmonic h6 = harmonic(*in.runs[0]), h3 = harmonic(*in.runs[1]);
  const Number d = difference(h6.peak, h3.peak, 1, "strongest attraction of the first harmonic, Γ 6 − 3.6");
  r.numbers.push_back(d);
  r.conditions.push_back(cond_less("weaker at Γ = 6", d.value, d.error, 0, opts(in)));
}

void gamma6_e07(const ClaimInput& in, ClaimResult& r) {
  const Number f9 = entry(in.runs[0]->find("force_md_mean"), kBin, "cycle-averaged MD force at Γ = 6, 0.9");
  const Number f7 = entry(in.runs[1]->find("force_md_mean"), kBin, "cycle-averaged MD force at Γ = 6, 0.7");
  r.numbers.push_back(f7);
  r.numbers.push_back(f9);
  r.conditions.push_back(cond_greater("attractive at 0.9", f9.value, f9.error, 0, opts(in)));
  r.conditions.push_back(cond_less("repulsive at 0.7", f7.value, f7.error, 0, opts(in)));
}

void deep(const ClaimInput& in, ClaimResult& r) {
  const Number fd =
      entry(in.runs[0]->find("force_md_mean"), kBin, "cycle-averaged MD force, deep bed, 3–4 D");
  const Number f10 = entry(in.runs[1]->find("force_md_mean"), kBin, "the same, ten layers");
  r.numbers.push_back(fd);
  r.numbers.push_back(f10);
  // The scale of an interaction: the ten-layer bed's attraction must itself be established.
  r.conditions.push_back(
      prerequisite(cond_greater("the ten-layer bed attracts", f10.value, f10.error, 0, opts(in))));
  const Number hi = difference(fd, f10, 0.5, ""), lo{"", fd.value + 0.5 * f10.value, hi.error, ""};
  r.conditions.push_back(cond_less("below half the ten-layer force", hi.value, hi.error, 0, opts(in)));
  r.conditions.push_back(cond_greater("above minus half of it", lo.value, lo.error, 0, opts(in)));
}

System sys(int intruders, double e, double gamma = 3.6, bool is_deep = false) {
  System s;
  s.intruders = intruders;
  s.e = e;
  s.gamma = gamma;
  s.deep = is_deep;
  return s;
}
System bed() {
  System s;
  s.bed_only = true;
  return s;
}

}  // namespace

const std::vector<Claim>& paper_claims() {
  using V = std::vector<std::string>;
  static const V md{"force_md"}, mean{"force_md_mean"};
  static const std::vector<Claim> claims = {
      {"fig1_depletion",
       "Fig 1",
       "around the intruder (shown as a dark blob) there is a slight decrease in the density (of around 5%) "
       "which "
       "is shown as a light halo which persists throughout the cycle",
       "Δn₁/n̄₀ next to the intruder (halo_band_depletion: the rows it occupies, the columns from the contact "
       "distance (D + d)/2 to one D further, both sides): cycle-averaged within a factor of two of −5 % (−10 "
       "% … "
       "−2.5 %), and negative at every phase slice (each by 2σ; one slice positive by 3σ, the bar for twenty "
       "looks, contradicts)",
       {sys(1, 0.9)},
       {"paper-one"},
       {{"halo_band_depletion"}},
       fig1_depletion},
      {"fig1_range",
       "Fig 1",
       "The horizontal range of the decrease is about three intruder diameters.",
       "halo_band_range, where the cycle-averaged Δn₁/n̄₀ in the intruder's rows (both sides averaged) first "
       "crosses zero going out from the contact distance, within a factor of two of 3 D (1.5 … 6 D); a "
       "prerequisite: "
       "the depletion next to the intruder is there (halo_band_depletion < 0 by 2σ), else the range is not "
       "judged",
       {sys(1, 0.9)},
       {"paper-one"},
       {{"halo_band_range", "halo_band_depletion"}},
       fig1_range},
      {"fig1_excess",
       "Fig 1",
       "leading to a decrease in density close to the intruder and a slight excess in density further away, "
       "as "
       "shown in Fig. 1",
       "halo_band_excess, the cycle-averaged Δn₁/n̄₀ in the intruder's rows over 3 D < |x| ≤ 6 D (beyond the "
       "paper's range of about three diameters, up to twice it), positive",
       {sys(1, 0.9)},
       {"paper-one"},
       {{"halo_band_excess"}},
       fig1_excess},
      {"shock_front",
       "Figs 2, 4",
       "The arrows in the first three panels indicate the vertical height of the shock wave, defined by the "
       "position of the maximum of −dK̄₀/dz. By a phase of k=12 the shock wave has largely dissipated. (And: "
       "the "
       "wave propagates upwards.)",
       "on the no-intruder reference of the paper's bed (any run with it): a significant front (a peak of "
       "−dK̄₀/dz inside the bed with prominence ≥ 3σ, stats/eos.hpp) at k = 0, 4 and 8, none of them missing; "
       "its "
       "height rising from k = 0 to 4 and from 4 to 8 (2σ each); at k = 12 a prominence below half that at k "
       "= 8 "
       "(no peak counts as zero)",
       {bed()},
       {"paper-one"},
       {{"shock_z", "shock_prominence", "shock_significance"}},
       shock},
      {"fig3_merge",
       "Fig 3",
       "The low density regions around each intruder merge and create a larger low density area.",
       "gap_contrast_mean at 3–4 D: hosts per pixel area between the intruders minus just outside them (same "
       "widths, the band of their mean height ± D/2, instantaneous positions), cycle-averaged, negative",
       {sys(2, 0.9)},
       {"paper-two"},
       {{"gap_contrast_mean"}},
       fig3_merge},
      {"fig4_dk2",
       "Fig 4",
       "In Fig. 4(b) … The value of ΔK₂ is more negative between the intruders than outside. In Fig. 4(c) "
       "the "
       "value of ΔK₂ is positive between the intruders and more positive than it is outside.",
       "at 3–4 D, in the rows of the left intruder's mean height ± D/2: ΔK₂ between the intruders "
       "(dk2_between) "
       "negative at k = 4 and positive at k = 8, and between − outside (dk2_contrast, equal widths) negative "
       "at "
       "k = 4 and positive at k = 8",
       {sys(2, 0.9)},
       {"paper-two"},
       {{"dk2_between", "dk2_contrast"}},
       fig4_dk2},
      {"fig5_sign",
       "Fig 5",
       "there is both attraction and repulsion during the cycle … a gradient in kinetic energy which leads "
       "to "
       "attraction early in the cycle and repulsion later on",
       "the MD force at 3–4 D averaged over the windows (k−1, k] whose mean phase lies around Fig 4(b)'s k = "
       "4 "
       "(2 … 6 slices: k = 3 … 6) positive, and around Fig 4(c)'s k = 8 (6 … 10: k = 7 … 10) negative",
       {sys(2, 0.9)},
       {"paper-two"},
       {md},
       fig5_sign},
      {"fig5_agree",
       "Fig 5",
       "The agreement is remarkably good, given the approximate nature of the pressure calculation.",
       "the EOS force averaged over the MD windows (force_eos_window, the paper's pixel beside the intruder) "
       "against the MD force at 3–4 D over the 20 windows: the slope of EOS = a · MD (errors in both) within "
       "a "
       "factor of two of 1 (0.5 … 2); the correlation over phase and χ² per slice of EOS − MD are reported "
       "beside "
       "it",
       {sys(2, 0.9)},
       {"paper-two"},
       {{"force_md", "force_eos_window"}},
       fig5_agree},
      {"inset_attractive",
       "Fig 5 inset",
       "the average force over a cycle for a system with host-intruder restitution 0.9 (solid line) [the "
       "interaction is attractive]",
       "the cycle-averaged MD force at 3–4 D (force_md_mean), all e = 0.9, positive",
       {sys(2, 0.9)},
       {"paper-two"},
       {mean},
       [](const ClaimInput& in, ClaimResult& r) { net_force(in, r, true); }},
      {"inset_repulsive",
       "Fig 5 inset",
       "leading to a net repulsive force when averaged over a cycle, shown in the inset to Fig. 5",
       "the cycle-averaged MD force at 3–4 D in the 0.7 system (host–intruder and intruder–intruder e = "
       "0.7), "
       "negative",
       {sys(2, 0.7)},
       {"paper-two-e07"},
       {mean},
       [](const ClaimInput& in, ClaimResult& r) { net_force(in, r, false); }},
      {"e07_no_halo",
       "text (e = 0.7)",
       "The simulations show that there is no longer a significant density reduction around a single "
       "intruder.",
       "halo_band_depletion (cycle-averaged) in the 0.7 system above −2.5 %, half the paper's 5 % halo, by "
       "2σ; "
       "below it by 2σ contradicts",
       {sys(1, 0.7)},
       {"paper-one-e07"},
       {{"halo_band_depletion"}},
       e07_no_halo},
      {"e07_force_shift",
       "text (e = 0.7)",
       "there is a reduction in the attractive force early in the cycle and an increase in the repulsive "
       "part",
       "the MD force at 3–4 D over the early windows (k = 3 … 6) lower at 0.7 than at 0.9, and over the late "
       "windows (k = 7 … 10) lower (more repulsive) at 0.7 than at 0.9",
       {sys(2, 0.7), sys(2, 0.9)},
       {"paper-two-e07", "paper-two"},
       {md, md},
       e07_force_shift},
      {"clustering_09",
       "text (many intruders)",
       "whereas the system strongly clusters if the coefficients of restitution are all 0.9",
       "against the null (the same intruders, each x redrawn uniformly, heights kept: non-interacting): the "
       "fraction of intruders in clusters of ≥ 2 and the largest cluster's fraction both above the null (the "
       "paper does not quantify \"strongly\")",
       {sys(3, 0.9)},
       {"clustering"},
       {{"cluster_clustered_fraction_excess", "cluster_largest_fraction_excess"}},
       clustering_09},
      {"clustering_07",
       "text (many intruders)",
       "If simulations are run with multiple intruders, we observe no clustering if the intruder-host "
       "restitution "
       "is 0.7",
       "the excess over the null of the fraction in clusters of ≥ 2 in the 0.7 system below half that of the "
       "all-0.9 system (errors of both); a prerequisite: the all-0.9 system clusters (excess > 0 by 2σ), "
       "else there "
       "is no scale and the claim is not judged",
       {sys(3, 0.7), sys(3, 0.9)},
       {"clustering-e07", "clustering"},
       {{"cluster_clustered_fraction_excess"}, {"cluster_clustered_fraction_excess"}},
       clustering_07},
      {"gamma6_weaker",
       "text (Γ = 6)",
       "increasing Γ from 3.6 to 6 reduces the overall strength of the interaction",
       "the amplitude A of the first harmonic of the MD force at 3–4 D over the cycle (F ≈ c + A cos(φ − θ)) "
       "smaller at Γ = 6 than at Γ = 3.6",
       {sys(2, 0.9, 6), sys(2, 0.9)},
       {"gamma6", "paper-two"},
       {md, md},
       gamma6_weaker},
      {"gamma6_later",
       "text (Γ = 6)",
       "the timing of the attractive and repulsive parts are slightly delayed",
       "the phase θ of the first harmonic's maximum later at Γ = 6 than at Γ = 3.6 (the difference wrapped "
       "to "
       "half a cycle, in slices)",
       {sys(2, 0.9, 6), sys(2, 0.9)},
       {"gamma6", "paper-two"},
       {md, md},
       gamma6_later},
      {"gamma6_attraction",
       "text (Γ = 6)",
       "the attractive part is slightly weakened",
       "the strongest attraction of the first harmonic, c + A, smaller at Γ = 6 than at Γ = 3.6",
       {sys(2, 0.9, 6), sys(2, 0.9)},
       {"gamma6", "paper-two"},
       {md, md},
       gamma6_attraction},
      {"gamma6_e07",
       "text (Γ = 6)",
       "Nevertheless, as at lower values of Γ, reducing the coefficient of restitution to 0.7 still turns "
       "the "
       "attraction into a repulsion.",
       "at Γ = 6, the cycle-averaged MD force at 3–4 D positive with all e = 0.9 and negative in the 0.7 "
       "system",
       {sys(2, 0.9, 6), sys(2, 0.7, 6)},
       {"gamma6", "gamma6-e07"},
       {mean, mean},
       gamma6_e07},
      {"deep_no_interaction",
       "text (deep bed)",
       "If the bed is sufficiently deep, the granular Leidenfrost effect occurs, which prevents the "
       "intruders from "
       "moving freely around the bed. … In both cases the intruders do not interact.",
       "the cycle-averaged MD force at 3–4 D in a bed of at least 20 layers within ± half the ten-layer "
       "bed's "
       "(all e = 0.9, Γ = 3.6); a prerequisite: the ten-layer force is attractive (by 2σ), else there is no "
       "scale "
       "and the claim is not judged",
       {sys(2, 0.9, 3.6, true), sys(2, 0.9)},
       {"leidenfrost", "paper-two"},
       {mean, mean},
       deep},
  };
  return claims;
}

}  // namespace vb::stats

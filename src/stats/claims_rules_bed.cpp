// The rules of the claims about the bed (claims_paper_rules.hpp): Fig 1's halo, the e = 0.7 halo, the shock
// front of Figs 2 and 4, the merged halos of Fig 3 and ΔK₂ of Fig 4.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include "stats/claims_paper_rules.hpp"
#include "stats/claims_rules_common.hpp"

namespace vb::stats::rules {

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
// between − outside (equal widths) at panel (b) k = 4 and (c) k = 8, from the maps' pixels (their errors
// propagated in quadrature: the two-intruder maps keep no blocks).
Number dk2(const ClaimInput& in, const char* field, int k, const char* what) {
  return table(*in.runs[0], field, kBin, k, std::string("ΔK₂ ") + what + " at k = " + std::to_string(k));
}

// The K contrast between − outside at slice k. Where the run has the gap accumulator's K (statistics layout
// 7) it is gap_k_contrast: per sample the hosts' ½ m v_x² per pixel area between the intruders minus just
// outside them (same widths), in the band of the pair's instantaneous mean height ± D/2, so its error is
// its own spread over blocks and the reference cancels (same rows both sides); the maps' dk2_contrast is
// reported beside. Without it, dk2_contrast, with a note. Pushes the numbers; returns the one judged.
Number k_contrast(const ClaimInput& in, int k, ClaimResult& r) {
  const ClaimRun& run = *in.runs[0];
  const std::string at = " at k = " + std::to_string(k);
  if (!run.find("gap_k_contrast")) {
    r.note += std::string(r.note.empty() ? "" : "; ") +
              "no K gap in these statistics (written before layout 7, or resumed or merged from such): the "
              "contrast from the maps' pixels (dk2_contrast), errors propagated in quadrature";
    r.numbers.push_back(dk2(in, "dk2_contrast", k, "between − outside (maps' pixels, propagated)"));
    return r.numbers.back();
  }
  const Number gap = table(run, "gap_k_contrast", kBin, k,
                           "ΔK₂ between − outside" + at + " (gap accumulator, the pair's band, per sample)");
  r.numbers.push_back(gap);
  r.numbers.push_back(dk2(in, "dk2_contrast", k, "between − outside (maps' pixels, propagated)"));
  return gap;
}

// ΔK₂ between (q = "between") or outside the pair at slice k against the reference, reported beside a
// contrast: from the gap accumulator (gap_dk_*, block errors) where the run has it, then the maps'.
void k_region(const ClaimInput& in, int k, const char* q, ClaimResult& r) {
  const std::string gap = std::string("gap_dk_") + q, what = q;
  if (in.runs[0]->find(gap))
    r.numbers.push_back(table(*in.runs[0], gap, kBin, k,
                              "ΔK₂ " + what + " at k = " + std::to_string(k) + " (gap accumulator)"));
  r.numbers.push_back(dk2(in, ("dk2_" + what).c_str(), k, (what + " (maps' pixels, propagated)").c_str()));
}

void fig4b_more_negative(const ClaimInput& in, ClaimResult& r) {
  const Number c4 = k_contrast(in, 4, r);
  k_region(in, 4, "between", r);
  r.conditions.push_back(
      cond_less("more negative between than outside at k = 4", c4.value, c4.error, 0, opts(in)));
}

// ΔK₂ between at k = 8 against the reference: gap_dk_between (the K gap less the reference's K̄₀ over the
// rows each sample's band covered, block errors) where the run has it, the maps' dk2_between beside; else
// dk2_between with a note.
void fig4c_positive(const ClaimInput& in, ClaimResult& r) {
  const bool gap = in.runs[0]->find("gap_dk_between") != nullptr;
  if (!gap)
    r.note =
        "no K gap against the reference in these statistics (before layout 7, or no reference): ΔK₂ "
        "between from the maps' pixels (dk2_between), errors propagated in quadrature";
  k_region(in, 8, "between", r);
  const Number b8 = r.numbers.front();
  r.conditions.push_back(cond_greater("positive between at k = 8", b8.value, b8.error, 0, opts(in)));
}

void fig4c_more_positive(const ClaimInput& in, ClaimResult& r) {
  const Number c8 = k_contrast(in, 8, r);
  k_region(in, 8, "outside", r);
  r.conditions.push_back(
      cond_greater("more positive between than outside at k = 8", c8.value, c8.error, 0, opts(in)));
}

}  // namespace vb::stats::rules

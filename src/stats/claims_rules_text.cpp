// The rules of the text's other claims (claims_paper_rules.hpp): clustering of many intruders, Γ = 6 against
// Γ = 3.6 and the deep bed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include "stats/claims_paper_rules.hpp"
#include "stats/claims_rules_common.hpp"

namespace vb::stats::rules {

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

// The rules of the claims about the pair force (claims_paper_rules.hpp): Fig 5 through the cycle, EOS against
// MD, the inset's curve against separation, and the e = 0.7 system against the 0.9 one.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include "stats/claims_paper_rules.hpp"
#include "stats/claims_rules_common.hpp"

namespace vb::stats::rules {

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

}  // namespace vb::stats::rules

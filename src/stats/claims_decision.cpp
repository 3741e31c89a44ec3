// The power calculation that prices an undecided claim: which run bottlenecks it and the simulated seconds
// that would decide it (errors themselves: claims_errors.cpp); and the note on how an error grows with the
// block length.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "stats/claims_errors.hpp"

namespace vb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

namespace {

// The time that decides one undecided comparison at 84 % power.
struct Plan {
  bool known = false, fails = false;
  std::string why, run;
  double factor = kNaN, cost = kNaN;
  std::vector<ErrorOrigin::Share> runs;
};

// The factor on a run's length that brings its variance v to v_target with σ ∝ T^p (at least 1).
double length_factor(double v, double v_target, double p) {
  return std::max(1.0, std::pow(v_target / v, 1.0 / (2 * p)));
}

// The plan if the true value were `e`.
Plan plan_at(const Condition& c, double e, const std::vector<const ClaimRun*>& used) {
  Plan p;
  p.fails = c.comparison == Comparison::greater ? e < c.lo
            : c.comparison == Comparison::less  ? e > c.hi
                                                : !(e > c.lo && e < c.hi);
  const double req = sigma_required(c, e);
  std::vector<ErrorOrigin::Share> shares = c.origin.shares;
  if (shares.empty())
    for (const ClaimRun* r : used) shares.push_back({r->dir, kNaN, r->seconds()});
  if (shares.empty() || std::isnan(req)) {
    p.why = "no run to project";
    return p;
  }
  p.known = true;
  if (!(req > 0)) {
    p.factor = p.cost = kInf;
    p.why = "never (the effect lies on the threshold)";
    return p;
  }
  const double expo = c.error_exponent, target = req * req, total = c.error * c.error;
  auto cost_of = [](double seconds, double f) { return (std::isfinite(seconds) ? seconds : 1.0) * (f - 1); };
  auto bottleneck = std::max_element(shares.begin(), shares.end(),
                                     [](const auto& a, const auto& b) { return a.variance < b.variance; });
  const double others = total - bottleneck->variance;
  if (std::isfinite(bottleneck->variance) && bottleneck->variance > 0 && target > others) {
    p.factor = length_factor(bottleneck->variance, target - others, expo);
    p.run = bottleneck->run;
    p.runs.push_back({p.run, bottleneck->variance, bottleneck->seconds * p.factor});
    p.cost = cost_of(bottleneck->seconds, p.factor);
    return p;
  }
  // The bottleneck alone cannot (or the variance is not split): every run made longer by one factor.
  p.factor = length_factor(total, target, expo);
  p.run = "every run";
  p.cost = 0;
  for (const auto& s : shares) {
    p.runs.push_back({s.run, s.variance, s.seconds * p.factor});
    p.cost += cost_of(s.seconds, p.factor);
  }
  return p;
}

Plan plan_condition(const Condition& c, const std::vector<const ClaimRun*>& used) {
  Plan p;
  const double e = assumed_effect(c);
  if (std::isnan(e)) {
    p.why = "effect unknown (the paper states none, and the value is within 1σ of the threshold)";
    return p;
  }
  if (!(c.error > 0)) {
    p.why = "no error to project";
    return p;
  }
  p = plan_at(c, e, used);
  if (!p.known || p.factor > 1 || !std::isfinite(c.effect)) return p;
  // The runs would already show the paper's effect with 84 % power, and do not decide it: the value falls
  // short of the effect. The measured value, once 1σ from the threshold, prices it instead.
  if (std::fabs(c.z) >= 1 && c.value != c.effect) {
    Plan m = plan_at(c, c.value, used);
    m.why = "the paper's effect would already show; priced from the measured value";
    return m;
  }
  p.why = "the runs would already show the paper's effect with 84 % power: the value falls short of it";
  return p;
}

void undecided_leaves(const Condition& c, std::vector<const Condition*>& out) {
  if (c.comparison == Comparison::all) {
    for (const auto& p : c.parts) undecided_leaves(p, out);
    return;
  }
  if (c.comparison != Comparison::none && c.verdict == Verdict::undecided) out.push_back(&c);
}

void apply(const Plan& p, ClaimResult& r) {
  r.decide_factor = p.factor;
  r.decide_run = p.run;
  r.decide_runs = p.runs;
  r.decide_seconds = kNaN;
  for (const auto& s : p.runs)
    r.decide_seconds = std::isnan(r.decide_seconds) ? s.seconds : std::max(r.decide_seconds, s.seconds);
  if (!p.why.empty()) r.decide_note = p.why;
}

}  // namespace

void plan_decision(const std::vector<const ClaimRun*>& runs, ClaimResult& r) {
  if (r.verdict != Verdict::undecided && r.verdict != Verdict::first_look) return;
  r.lean_z = kNaN;
  for (const auto& c : r.conditions)
    if (!std::isnan(c.z)) r.lean_z = std::isnan(r.lean_z) ? c.z : std::min(r.lean_z, c.z);
  if (std::isinf(r.decide_factor)) return;  // not judged at these values
  r.decide_factor = r.decide_seconds = kNaN;
  std::vector<const Condition*> leaves;
  for (const auto& c : r.conditions) undecided_leaves(c, leaves);
  std::optional<Plan> quickest_fail, slowest_hold;
  std::string unknown;
  for (const Condition* c : leaves) {
    const Plan p = plan_condition(*c, runs);
    if (!p.known) {
      unknown = p.why;
    } else if (p.fails) {
      if (!quickest_fail || p.cost < quickest_fail->cost) quickest_fail = p;
    } else if (!slowest_hold || p.cost > slowest_hold->cost) {
      slowest_hold = p;
    }
  }
  // One failing condition decides a claim (the quickest); holding needs every one (the slowest).
  if (quickest_fail)
    apply(*quickest_fail, r);
  else if (!unknown.empty())
    r.decide_note = unknown;
  else if (slowest_hold)
    apply(*slowest_hold, r);
  if (r.verdict != Verdict::first_look || r.blocks <= 0) return;
  // A first look also needs kFirstLookBlocks blocks of its fewest-block run.
  for (const ClaimRun* run : runs) {
    if (run->own_blocks() != r.blocks) continue;
    const double f = static_cast<double>(kFirstLookBlocks) / r.blocks;
    if (r.decide_run == run->dir || leaves.empty()) {
      r.decide_factor = std::isnan(r.decide_factor) ? f : std::max(r.decide_factor, f);
      r.decide_run = run->dir;
      r.decide_seconds = run->seconds() * r.decide_factor;
      r.decide_runs = {{run->dir, kNaN, r.decide_seconds}};
    } else {
      char b[160];
      std::snprintf(b, sizeof b, "%s%s needs %d blocks (%.0f s)", r.decide_note.empty() ? "" : "; ",
                    run->dir.c_str(), kFirstLookBlocks, run->seconds() * f);
      r.decide_note += b;
    }
    break;
  }
}

// Blocking analysis (claims_errors.hpp): Tukey's pseudo-values p_j = B q − (B − 1) q_(j) are the
// block values of the statistic (exactly, for a linear one), so their pairwise means are those of blocks
// twice as long. σ at 1×, 2×, 4× the block length: a σ that still rises beyond its own noise, √(1/(2(n − 1)))
// of itself for n blocks, says the blocks are shorter than the statistic's correlation time.
std::string blocking_note(const std::string& source, double full, const std::vector<double>& q) {
  const std::size_t B = q.size();
  if (B < 8 || !std::isfinite(full)) return {};
  std::vector<double> p;
  for (double x : q) {
    if (!std::isfinite(x)) return {};
    p.push_back(static_cast<double>(B) * full - (B - 1.0) * x);
  }
  std::string out = "blocking (" + source + "): σ at 1×, 2×, 4× the block length =";
  const std::vector<double> pv = p;
  std::vector<double> sig;
  while (p.size() >= 4 && sig.size() < 3) {
    double m = 0, ss = 0;
    for (double x : p) m += x / p.size();
    for (double x : p) ss += (x - m) * (x - m);
    sig.push_back(std::sqrt(ss / (p.size() - 1.0) / p.size()));
    char b[32];
    std::snprintf(b, sizeof b, " %.2g", sig.back());
    out += b;
    std::vector<double> half;
    for (std::size_t i = 0; i + 1 < p.size(); i += 2) half.push_back(0.5 * (p[i] + p[i + 1]));
    p.swap(half);
  }
  // Whether consecutive blocks are independent: the lag-1 correlation of the pseudo-values against 2/√B (its
  // spread for independent blocks is 1/√B; more powerful than the levels' rise with few blocks).
  double m = 0, num = 0, den = 0;
  for (double x : pv) m += x / B;
  for (std::size_t j = 0; j < B; ++j) {
    den += (pv[j] - m) * (pv[j] - m);
    if (j + 1 < B) num += (pv[j] - m) * (pv[j + 1] - m);
  }
  char r[160];
  std::snprintf(r, sizeof r, "; lag-1 correlation of the blocks %.2f", den > 0 ? num / den : 0.0);
  out += r;
  if (den > 0 && num / den > 2 / std::sqrt(static_cast<double>(B)))
    out += ", above 2/√B: the blocks are shorter than its correlation time and the error is too small";
  return out;
}

}  // namespace vb::stats

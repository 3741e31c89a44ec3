// Errors from the runs' own blocks (the jackknife replicas each Field and Scalar carries) and the power
// calculation that prices an undecided claim; Student's t is in student_t.cpp.
#include "stats/claims_errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>

namespace vb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::vector<int> ClaimRun::jack_groups() const {
  std::vector<int> best;
  for (const auto& f : fields)
    if (f.jack_groups.size() > best.size()) best = f.jack_groups;
  for (const auto& [name, s] : scalars)
    if (s.jack_groups.size() > best.size()) best = s.jack_groups;
  return best;
}

int ClaimRun::own_blocks() const {
  // The run's own blocks (its first group): a reference's blocks enter through ν, weighted by its share.
  const std::vector<int> g = jack_groups();
  if (!g.empty() && g[0] > 0) return g[0];
  const Scalar* b = scalar("blocks");
  return b && std::isfinite(b->value) && b->value >= 0 ? static_cast<int>(b->value) : -1;
}

namespace {

// Every error-carrying value of a claim in a fixed order, its numbers then its conditions depth first (a
// cond_all's parts after it): f(value, error, origin, replaced), replaced = an error the jackknife replaces
// (not a cond_all's summary value, nor a condition written by hand without a comparison).
template <class F>
void visit_condition(Condition& c, F& f) {
  f(c.value, c.error, c.origin, c.comparison != Comparison::none && c.comparison != Comparison::all);
  for (auto& p : c.parts) visit_condition(p, f);
}
template <class F>
void visit(ClaimResult& r, F f) {
  for (auto& n : r.numbers) f(n.value, n.error, n.origin, true);
  for (auto& c : r.conditions) visit_condition(c, f);
}

// What a replica's evaluation must share with the full one for its values to be matched by position.
void shape_of(const Condition& c, std::string& s) {
  s += static_cast<char>('0' + static_cast<int>(c.comparison));
  if (c.parts.empty()) return;
  s += '(';
  for (const auto& p : c.parts) shape_of(p, s);
  s += ')';
}
std::string shape(const ClaimResult& r) {
  std::string s = std::to_string(r.numbers.size()) + ":";
  for (const auto& c : r.conditions) shape_of(c, s);
  return s;
}

std::vector<double> values_of(ClaimResult& r) {
  std::vector<double> v;
  visit(r, [&](double q, double&, ErrorOrigin&, bool) { v.push_back(q); });
  return v;
}

std::size_t replicas_of(const std::vector<int>& groups) {
  std::size_t n = 0;
  for (int g : groups) n += static_cast<std::size_t>(std::max(g, 0));
  return n;
}

// A copy of a run without its replicas (one field's replicas copied at a time, not the whole run's).
ClaimRun without_replicas(const ClaimRun& full) {
  ClaimRun c;
  c.dir = full.dir;
  c.physics = full.physics;
  c.jack_sources = full.jack_sources;
  c.jack_source_seconds = full.jack_source_seconds;
  c.fields.reserve(full.fields.size());
  for (const auto& f : full.fields) {
    c.fields.push_back(f);
    c.fields.back().jack = {};
  }
  for (const auto& [name, s] : full.scalars) {
    Scalar& copy = c.scalars[name] = s;
    copy.jack = {};
  }
  return c;
}

// A run whose fields and scalars hold the values of one jackknife replica (set), or none (blank). A value
// with no replica for the block left out is NaN: a field without replicas, or whose groups do not match the
// run's; a field with fewer groups than the run (a prefix of them) does not depend on the later independent
// runs and keeps its full values. Only values that change are written (the large maps, which keep no
// blocks, are blanked once).
class ReplicaView {
 public:
  explicit ReplicaView(const ClaimRun& full)
      : full_(&full), groups_(full.jack_groups()), view_(without_replicas(full)) {
    field_state_.assign(view_.fields.size(), kFull);
    scalar_state_.assign(view_.scalars.size(), kFull);
  }
  const ClaimRun* set(std::size_t group, int j) {
    for (std::size_t i = 0; i < view_.fields.size(); ++i) {
      const Field& f = full_->fields[i];
      write(view_.fields[i].value, f.value, f.jack,
            row(f.jack_groups, f.jack.size(), f.value.size(), group, j), field_state_[i]);
    }
    std::size_t i = 0;
    for (auto& [name, s] : view_.scalars) {
      const Scalar& full = full_->scalars.at(name);
      std::vector<double> one{s.value};
      write(one, {full.value}, full.jack, row(full.jack_groups, full.jack.size(), 1, group, j),
            scalar_state_[i++]);
      s.value = one[0];
    }
    return &view_;
  }
  const ClaimRun* blank() { return set(groups_.size() + 1, -1); }

 private:
  static constexpr long kFull = -2, kNone = -1;
  // Where replica j of `group` starts in an item's jack (kNone: no replica; kFull: keeps its values).
  long row(const std::vector<int>& groups, std::size_t jack_size, std::size_t n, std::size_t group,
           int j) const {
    if (j < 0 || groups.empty() || jack_size != replicas_of(groups) * n) return kNone;
    for (std::size_t k = 0; k < groups.size(); ++k)
      if (k >= groups_.size() || groups[k] != groups_[k]) return kNone;
    if (group >= groups.size()) return kFull;
    long start = j;
    for (std::size_t k = 0; k < group; ++k) start += groups[k];
    return start * static_cast<long>(n);
  }
  static void write(std::vector<double>& out, const std::vector<double>& full,
                    const std::vector<double>& jack, long where, long& state) {
    if (where == state) return;
    state = where;
    if (where == kNone)
      std::fill(out.begin(), out.end(), kNaN);
    else if (where == kFull)
      std::copy(full.begin(), full.end(), out.begin());
    else
      std::copy(jack.begin() + where, jack.begin() + where + static_cast<long>(out.size()), out.begin());
  }
  const ClaimRun* full_;
  std::vector<int> groups_;
  ClaimRun view_;
  std::vector<long> field_state_, scalar_state_;
};

// An independent run behind the claim's runs: its name, blocks, simulated seconds, and where it sits in the
// runs that use it (run index, group).
struct Source {
  std::string name;
  int blocks = 0;
  double seconds = kNaN;
  std::vector<std::pair<std::size_t, std::size_t>> members;
};

std::vector<Source> sources_of(const std::vector<const ClaimRun*>& runs, std::vector<std::size_t>& without) {
  std::vector<Source> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ClaimRun& run = *runs[i];
    const std::vector<int> g = run.jack_groups();
    if (g.empty()) without.push_back(i);
    for (std::size_t k = 0; k < g.size(); ++k) {
      std::string name = k < run.jack_sources.size() ? run.jack_sources[k]
                         : k == 0                    ? run.dir
                                                     : run.dir + "'s reference";
      const double seconds = k < run.jack_source_seconds.size() ? run.jack_source_seconds[k]
                             : k == 0                           ? run.seconds()
                                                                : kNaN;
      auto it = std::find_if(out.begin(), out.end(), [&](const Source& s) { return s.name == name; });
      if (it != out.end() && it->blocks != g[k]) {
        name += " (as " + run.dir + " has it)";  // the same name, other blocks: not the same run
        it = out.end();
      }
      if (it == out.end()) it = out.insert(out.end(), Source{name, g[k], seconds, {}});
      it->members.emplace_back(i, k);
    }
  }
  return out;
}

// The rule on these runs: every value in visit order, or nothing when it throws or its shape differs.
std::optional<std::vector<double>> replica_values(const Claim& claim,
                                                  const std::vector<const ClaimRun*>& runs,
                                                  const ClaimOptions& o, const std::string& want) {
  ClaimResult r;
  try {
    claim.evaluate(ClaimInput{runs, &o}, r);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (shape(r) != want) return std::nullopt;
  return values_of(r);
}

bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

// The jackknife over every source: per value, each source's variance (B − 1)/B Σ_j (q_j − q̄)², and why a
// value cannot have it ("" where it can).
struct Spread {
  std::vector<std::vector<double>> variance;  // [value][source]
  std::vector<std::string> why;
  std::string blocking{};  // the headline's error against block length (blocking_note)
};

Spread spread(const Claim& claim, const std::vector<const ClaimRun*>& runs, const ClaimOptions& o,
              const std::vector<Source>& sources, const std::vector<std::size_t>& without,
              const std::string& want, const std::vector<double>& full) {
  const std::size_t n = full.size();
  Spread s{std::vector<std::vector<double>>(n, std::vector<double>(sources.size(), 0)),
           std::vector<std::string>(n, sources.empty() ? "no blocks exported" : "")};
  if (sources.empty()) return s;
  std::vector<std::unique_ptr<ReplicaView>> views(runs.size());
  auto view = [&](std::size_t i) -> ReplicaView& {
    if (!views[i]) views[i] = std::make_unique<ReplicaView>(*runs[i]);
    return *views[i];
  };
  const std::string changed = "a replica changes the claim's structure";
  std::vector<std::vector<double>> headline;  // the headline value's replicas, per source
  // A run without replicas: the values that change when its values are blanked depend on it.
  for (std::size_t i : without) {
    std::vector<const ClaimRun*> rs = runs;
    rs[i] = view(i).blank();
    const auto q = replica_values(claim, rs, o, want);
    if (!q) return {s.variance, std::vector<std::string>(n, changed)};
    for (std::size_t k = 0; k < n; ++k)
      if (!same((*q)[k], full[k])) s.why[k] = "no blocks exported for " + runs[i]->dir;
  }
  for (std::size_t si = 0; si < sources.size(); ++si) {
    const Source& src = sources[si];
    std::vector<std::vector<double>> q(n);
    for (int j = 0; j < src.blocks; ++j) {
      std::vector<const ClaimRun*> rs = runs;
      for (const auto& [i, g] : src.members) rs[i] = view(i).set(g, j);
      const auto v = replica_values(claim, rs, o, want);
      if (!v) return {s.variance, std::vector<std::string>(n, changed)};
      for (std::size_t k = 0; k < n; ++k) q[k].push_back((*v)[k]);
    }
    const double B = src.blocks;
    if (n > 0) headline.push_back(q[0]);
    for (std::size_t k = 0; k < n && B > 1; ++k) {
      double mean = 0, ss = 0;
      for (double x : q[k]) mean += x / B;
      for (double x : q[k]) ss += (x - mean) * (x - mean);
      s.variance[k][si] = (B - 1) / B * ss;
      if (!s.why[k].empty() || !std::isfinite(full[k])) continue;
      const bool none = std::all_of(q[k].begin(), q[k].end(), [](double x) { return std::isnan(x); });
      if (std::isnan(ss))
        s.why[k] = none ? "no blocks exported for what it reads of " + src.name
                        : "a replica of " + src.name + " gives no value";
      // The replicas scatter about the full value by ≈ σ/√B (their mean is it, up to an O(σ²) bias): a mean
      // far from it is a value the replicas cannot form (a rule falling back on a missing input).
      else if (std::fabs(mean - full[k]) > 3 * std::sqrt(s.variance[k][si]) + 1e-12 * std::fabs(full[k]))
        s.why[k] = "the replicas of " + src.name + " do not scatter about the value";
    }
  }
  // The headline's blocking note from the source that gives it most of its variance.
  std::size_t top = 0;
  for (std::size_t si = 1; si < headline.size(); ++si)
    if (s.variance[0][si] > s.variance[0][top]) top = si;
  // (A variance at rounding level is none: the value does not depend on that source.)
  if (!headline.empty() && s.variance[0][top] > 1e-20 * full[0] * full[0])
    s.blocking = blocking_note(sources[top].name, full[0], headline[top]);
  return s;
}

std::vector<double> errors_of(ClaimResult& r) {
  std::vector<double> e;
  visit(r, [&](double, double& err, ErrorOrigin&, bool) { e.push_back(err); });
  return e;
}

// The propagated variance each run contributes to every value, [value][run]: σ² less σ² with that run's
// errors set to 0 (exact where the rule adds errors in quadrature), NaN where the rule gives no error then.
std::vector<std::vector<double>> propagated_split(const Claim& claim,
                                                  const std::vector<const ClaimRun*>& runs,
                                                  const ClaimOptions& o, const std::string& want,
                                                  const std::vector<double>& errors) {
  std::vector<std::vector<double>> out(errors.size(), std::vector<double>(runs.size(), kNaN));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (std::find(runs.begin(), runs.begin() + static_cast<long>(i), runs[i]) !=
        runs.begin() + static_cast<long>(i))
      continue;  // the same run twice: split once
    ClaimRun exact = without_replicas(*runs[i]);
    for (auto& f : exact.fields) std::fill(f.error.begin(), f.error.end(), 0.0);
    for (auto& [name, sc] : exact.scalars) sc.error = 0;
    std::vector<const ClaimRun*> rs = runs;
    for (auto& p : rs)
      if (p == runs[i]) p = &exact;
    ClaimResult res;
    try {
      claim.evaluate(ClaimInput{rs, &o}, res);
    } catch (const std::exception&) {
      continue;
    }
    if (shape(res) != want) continue;
    const std::vector<double> e = errors_of(res);
    for (std::size_t k = 0; k < e.size(); ++k)
      if (std::isfinite(e[k]) && std::isfinite(errors[k]))
        out[k][i] = std::max(0.0, errors[k] * errors[k] - e[k] * e[k]);
  }
  return out;
}

// The propagated error's shares and ν: one run's σ² is its own; several runs' split by propagated_split,
// with ν by Welch–Satterthwaite over their blocks (without a split: no shares, ν from the fewest blocks).
void propagated_origin(double err, std::size_t k, const std::vector<const ClaimRun*>& runs,
                       const std::vector<std::vector<double>>& split, double fallback_dof,
                       ErrorOrigin& origin) {
  origin.dof = fallback_dof;
  if (!std::isfinite(err)) return;
  if (runs.size() == 1) {
    origin.shares.push_back({runs[0]->dir, err * err, runs[0]->seconds()});
    return;
  }
  if (split.empty()) return;
  std::vector<ErrorOrigin::Share> shares;
  double var = 0, var2 = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (std::find(runs.begin(), runs.begin() + static_cast<long>(i), runs[i]) !=
        runs.begin() + static_cast<long>(i))
      continue;
    const double v = split[k][i];
    const int blocks = runs[i]->own_blocks();
    if (std::isnan(v)) return;
    if (v > 0 && blocks <= 1) var2 = kNaN;  // a run of unknown (or one) block: ν from the fewest
    shares.push_back({runs[i]->dir, v, runs[i]->seconds()});
    var += v;
    if (v > 0 && blocks > 1) var2 += v * v / (blocks - 1);
  }
  origin.shares = shares;
  if (var2 > 0) origin.dof = var * var / var2;
}

}  // namespace

double sigma_required(const Condition& c, double e) {
  if (!std::isfinite(e)) return kNaN;
  auto one = [&](double d) { return d >= 0 ? d / (c.z_hold + 1) : -d / (c.z_fail + 1); };
  switch (c.comparison) {
    case Comparison::greater:
      return one(e - c.lo);
    case Comparison::less:
      return one(c.hi - e);
    case Comparison::between:
      if (e > c.lo && e < c.hi) return std::min(e - c.lo, c.hi - e) / (c.z_hold + 1);
      return std::min(std::fabs(e - c.lo), std::fabs(e - c.hi)) / (c.z_fail + 1);
    default:
      return kNaN;
  }
}

double assumed_effect(const Condition& c) {
  if (std::isfinite(c.effect)) return c.effect;
  return std::fabs(c.z) >= 1 ? c.value : kNaN;
}

void jackknife_errors(const Claim& claim, const std::vector<const ClaimRun*>& runs, const ClaimOptions& o,
                      ClaimResult& r) {
  const std::string want = shape(r);
  const std::vector<double> full = values_of(r);
  std::vector<std::size_t> without;
  const std::vector<Source> sources = sources_of(runs, without);
  const Spread sp = spread(claim, runs, o, sources, without, want, full);
  // Without replicas: ν from the fewest blocks of the runs (NaN-safe: unknown blocks keep the normal).
  int fewest = -1;
  for (const ClaimRun* run : runs)
    if (const int b = run->own_blocks(); b >= 0) fewest = fewest < 0 ? b : std::min(fewest, b);
  const double fallback_dof = fewest < 0 ? kInf : fewest - 1.0;
  std::size_t replicas = 0;
  for (const auto& s : sources) replicas += static_cast<std::size_t>(s.blocks);
  // Several runs with a propagated value: split its variance between them.
  std::vector<std::vector<double>> split;
  if (runs.size() > 1 && std::any_of(sp.why.begin(), sp.why.end(), [](const auto& w) { return !w.empty(); }))
    split = propagated_split(claim, runs, o, want, errors_of(r));
  std::map<std::string, int> counts;
  double dof_lo = kInf, dof_hi = 0;
  std::size_t k = 0;
  visit(r, [&](double q, double& err, ErrorOrigin& origin, bool replaced) {
    const std::size_t i = k++;
    if (!replaced || !std::isfinite(q)) return;
    double var = 0, var2 = 0;
    for (std::size_t si = 0; si < sources.size(); ++si) {
      const double v = sp.variance[i][si];
      var += v;
      if (sources[si].blocks > 1) var2 += v * v / (sources[si].blocks - 1);
    }
    std::string why = sp.why[i];
    // A spread at rounding level is none: a constant the rule reports (the paper's reading) keeps error 0.
    const bool none = !(var > 1e-24 * q * q);
    if (why.empty() && none && err == 0) return;
    if (why.empty() && none) why = "no spread over blocks";
    origin.shares.clear();
    if (why.empty()) {
      err = std::sqrt(var);
      origin.dof = var2 > 0 ? var * var / var2 : kInf;
      for (std::size_t si = 0; si < sources.size(); ++si)
        origin.shares.push_back({sources[si].name, sp.variance[i][si], sources[si].seconds});
      origin.source = "blocks (jackknife, " + std::to_string(replicas) + ")";
    } else {
      propagated_origin(err, i, runs, split, fallback_dof, origin);
      origin.source = "propagated (" + why + ")";
    }
    ++counts[origin.source];
    if (std::isfinite(origin.dof)) {
      dof_lo = std::min(dof_lo, origin.dof);
      dof_hi = std::max(dof_hi, origin.dof);
    }
  });
  for (auto& c : r.conditions) judge(c);
  if (!sp.blocking.empty() && sp.why[0].empty()) r.note += (r.note.empty() ? "" : "; ") + sp.blocking;
  for (const auto& [source, count] : counts)
    r.error_note += (r.error_note.empty() ? "errors: " : "; ") + std::to_string(count) + " " + source;
  if (dof_hi > 0) {
    char b[64];
    std::snprintf(b, sizeof b, dof_lo < dof_hi ? "; t with ν = %.3g … %.3g" : "; t with ν = %.3g", dof_lo,
                  dof_hi);
    r.error_note += b;
  }
}

}  // namespace vb::stats

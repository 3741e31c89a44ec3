// The claims framework: runs, systems, conditions and verdicts (the claims themselves: claims_paper.cpp).
#include "stats/claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "stats/claims_errors.hpp"

namespace vb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool near(double a, double b, double rel = 1e-6) {
  return std::fabs(a - b) <= rel * std::max(std::fabs(b), 1e-12);
}

// The factor on every run's length that brings σ to σ_req with σ ∝ T^p (at least 1).
double every_run_factor(double sigma, double sigma_req, double p) {
  if (!(sigma_req >= 0) || !(sigma > 0)) return kNaN;
  if (sigma_req == 0) return kInf;
  return std::max(1.0, std::pow(sigma_req / sigma, 1.0 / p));
}

// One side of a comparison: t towards holding, its normal-equivalent z, and the verdict at the bars. No
// error: NaN (fewer than two blocks) leaves it undecided; 0 is an exact value (a count, a peak that is not
// there), decided by its side.
struct Side {
  double t = kNaN, z = kNaN;
  Verdict verdict = Verdict::undecided;
};
Side one_side(double towards, double sigma, const Condition& c) {
  Side s;
  if (std::isnan(towards)) return s;
  if (sigma == 0) {
    s.t = s.z = towards > 0 ? kInf : (towards < 0 ? -kInf : 0);
    if (towards != 0) s.verdict = towards > 0 ? Verdict::reproduced : Verdict::contradicted;
    return s;
  }
  if (!(sigma > 0) || !std::isfinite(sigma)) return s;
  s.t = towards / sigma;
  s.z = t_to_z(s.t, c.origin.dof);
  if (s.z >= c.z_hold)
    s.verdict = Verdict::reproduced;
  else if (s.z <= -c.z_fail)
    s.verdict = Verdict::contradicted;
  return s;
}

void judge_all(Condition& c) {
  for (auto& p : c.parts) {
    if (std::isnan(p.effect)) p.effect = c.effect;  // "every slice": the parts share the statement's effect
    judge(p);
  }
  c.z = kInf;
  c.verdict = c.parts.empty() ? Verdict::undecided : Verdict::reproduced;
  c.decide_factor = kNaN;
  bool any_undecided = false;
  double factor = 0;
  for (const auto& p : c.parts) {
    c.z = std::min(c.z, p.z);
    if (p.verdict == Verdict::contradicted) c.verdict = Verdict::contradicted;
    if (p.verdict == Verdict::undecided) {
      any_undecided = true;
      factor = std::isnan(p.decide_factor) || std::isnan(factor) ? kNaN : std::max(factor, p.decide_factor);
    }
  }
  if (c.verdict != Verdict::contradicted && any_undecided) {
    c.verdict = Verdict::undecided;
    c.decide_factor = factor;
  }
}

void judge_between(Condition& c) {
  const Side a = one_side(c.value - c.lo, c.error, c), b = one_side(c.hi - c.value, c.error, c);
  const bool a_nearer = !(a.z > b.z);  // the nearer edge gives z (NaN: a)
  c.t = a_nearer ? a.t : b.t;
  c.z = a_nearer ? a.z : b.z;
  if (a.verdict == Verdict::contradicted || b.verdict == Verdict::contradicted)
    c.verdict = Verdict::contradicted;
  else if (a.verdict == Verdict::reproduced && b.verdict == Verdict::reproduced)
    c.verdict = Verdict::reproduced;
  else
    c.verdict = Verdict::undecided;
}

}  // namespace

void judge(Condition& c) {
  switch (c.comparison) {
    case Comparison::none:
      return;
    case Comparison::all:
      judge_all(c);
      return;
    case Comparison::between:
      judge_between(c);
      break;
    case Comparison::greater:
    case Comparison::less: {
      const Side s =
          one_side(c.comparison == Comparison::greater ? c.value - c.lo : c.hi - c.value, c.error, c);
      c.t = s.t;
      c.z = s.z;
      c.verdict = s.verdict;
      break;
    }
  }
  c.decide_factor = kNaN;
  if (c.verdict == Verdict::undecided && std::isfinite(c.value))
    c.decide_factor = every_run_factor(c.error, sigma_required(c, assumed_effect(c)), c.error_exponent);
}

const Field* ClaimRun::find(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const Scalar* ClaimRun::scalar(const std::string& name) const {
  auto it = scalars.find(name);
  return it == scalars.end() ? nullptr : &it->second;
}

double ClaimRun::attr(const std::string& key) const {
  if (auto it = physics.find(key); it != physics.end()) return it->second;
  for (const auto& f : fields)
    if (auto it = f.attrs.find(key); it != f.attrs.end()) return it->second;
  return kNaN;
}

double ClaimRun::seconds() const {
  const Scalar* c = scalar("cycles");
  return c ? c->value * attr("period_s") : kNaN;
}

RunPhysics run_physics(const ClaimRun& r) {
  RunPhysics p;
  p.known = std::isfinite(r.attr("restitution_host_host"));
  p.intruders = static_cast<int>(r.attr("intruders"));
  p.e_hh = r.attr("restitution_host_host");
  p.e_hi = r.attr("restitution_host_intruder");
  p.e_ii = r.attr("restitution_intruder_intruder");
  p.e_hf = r.attr("restitution_host_floor");
  p.e_if = r.attr("restitution_intruder_floor");
  p.gamma = r.attr("gamma");
  p.frequency = r.attr("frequency_hz");
  p.layers = r.attr("layers");
  p.hosts = r.attr("hosts");
  p.width = r.attr("width_m");
  p.host_diameter = r.attr("host_diameter_m");
  p.intruder_diameter = r.attr("intruder_diameter_m");
  p.drive = r.attr("drive");
  p.gravity = r.attr("gravity_m_s2");
  p.stiffness = r.attr("stiffness_n_m");
  p.host_mass = r.attr("host_mass_kg");
  p.intruder_mass = r.attr("intruder_mass_kg");
  const double held = r.attr("held_separation_m");
  p.held = std::isfinite(held) ? held : 0;
  const double mu = r.attr("friction");  // absent: a frictionless run (or one from before friction existed)
  p.friction = std::isfinite(mu) ? mu : 0;
  if (!p.known) p.intruders = -1;
  return p;
}

void pad_held_bins(ClaimRun& r) {
  for (Field& f : r.fields) {
    if (f.axes.empty() || f.axes[0].name != "bin" || f.axes[0].coords.empty() ||
        !f.attrs.count("held_separation_m"))
      continue;
    const auto first = static_cast<std::size_t>(std::llround(f.axes[0].coords[0]));
    if (first == 0) continue;
    const std::size_t old_size = f.size(), stride = old_size / f.axes[0].size(), pad = first * stride;
    std::vector<double> c(first);
    for (std::size_t k = 0; k < first; ++k) c[k] = static_cast<double>(k);
    f.axes[0].coords.insert(f.axes[0].coords.begin(), c.begin(), c.end());
    f.value.insert(f.value.begin(), pad, kNaN);
    if (!f.error.empty()) f.error.insert(f.error.begin(), pad, kNaN);
    if (!f.jack.empty()) {
      const std::size_t reps = f.jack.size() / old_size;
      std::vector<double> jack;
      jack.reserve(reps * f.size());
      for (std::size_t j = 0; j < reps; ++j) {
        jack.insert(jack.end(), pad, kNaN);
        jack.insert(jack.end(), f.jack.begin() + j * old_size, f.jack.begin() + (j + 1) * old_size);
      }
      f.jack = std::move(jack);
    }
  }
}

std::string System::describe() const {
  std::string s = bed_only         ? "the bed (any intruders)"
                  : intruders == 0 ? "no intruder"
                  : intruders == 1 ? "one intruder"
                  : intruders == 2 ? "two intruders"
                                   : "many intruders";
  if (!bed_only) s += e < 0.8 ? ", e_HI = e_II = 0.7 (host–host 0.9)" : ", all e = 0.9";
  if (held) s += ", held 3.5 D apart";
  char b[64];
  std::snprintf(b, sizeof b, ", Γ = %g, %s", gamma, deep ? "deep bed (≥ 20 layers)" : "ten layers");
  return s + b;
}

std::vector<std::string> system_differences(const RunPhysics& p, const System& s) {
  if (!p.known) return {"no physics attributes (vibrobed analyze DIR writes them)"};
  std::vector<std::string> d;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  // `what` = the run's value (the system's): compared only where the run records it, so older fields that
  // lack an attribute are judged by the rest.
  auto differs = [&](const char* what, double run, double want, const char* unit = "") {
    if (std::isnan(run) && !std::isnan(want)) return;
    if (!near(run, want))
      d.push_back(std::string(what) + " = " + num(run) + unit + " (the system's " + num(want) + unit + ")");
  };
  differs("host diameter", p.host_diameter, 0.002, " m");
  differs("intruder diameter", p.intruder_diameter, 0.006, " m");
  differs("f", p.frequency, 30, " Hz");
  differs("host–host e", p.e_hh, 0.9);
  differs("host–floor e", p.e_hf, 0.9);
  if (p.drive == 0)
    d.push_back("the floor is not driven (drive.enabled = false)");
  else if (std::isnan(p.gamma) || !near(p.gamma, s.gamma))
    d.push_back("Γ = " + num(p.gamma) + " (the system's " + num(s.gamma) + ")");
  differs("gravity", p.gravity, 9.81, " m/s²");
  // Every system of the paper is frictionless: a run with friction answers other questions (issue 25).
  if (p.friction > 0)
    d.push_back("friction μ = " + num(p.friction) +
                " (the paper's disks are frictionless: contact.friction = 0)");
  differs("contact.stiffness", p.stiffness, 1e6, " N/m");
  differs("host mass", p.host_mass, 0.003, " kg");
  if (s.deep ? !(p.layers >= 20) : !(std::fabs(p.layers - 10) <= 0.5))
    d.push_back(num(p.layers) + " layers (the system's " + (s.deep ? "≥ 20" : "10") + ")");
  // The paper's bed is 200 mm wide; a narrower one puts a pair next to its periodic image (a 40 mm bed
  // holds 3–4 D separations on both sides), so only many intruders may run wider, never narrower.
  if (!std::isnan(p.width) && (s.intruders >= 3 ? !(p.width >= 0.2 * (1 - 1e-6)) : !near(p.width, 0.2)))
    d.push_back("bed width " + num(p.width) + " m (the system's " + (s.intruders >= 3 ? "≥ 0.2" : "0.2") +
                " m)");
  if (s.bed_only) return d;
  if (s.intruders >= 3 ? p.intruders < 3 : p.intruders != s.intruders)
    d.push_back(std::to_string(p.intruders) + " intruder(s) (the system's " +
                (s.intruders >= 3 ? std::string("≥ 3") : std::to_string(s.intruders)) + ")");
  if (p.intruders > 0) differs("intruder mass", p.intruder_mass, 0.027, " kg");
  differs("host–intruder e", p.e_hi, s.e);
  differs("intruder–intruder e", p.e_ii, s.e);
  // A held pair measures at one separation: never the free pair's system, and a held system only at 3.5 D.
  if (s.held && !near(p.held, 0.021))
    d.push_back(p.held > 0 ? "held " + num(p.held) + " m apart (the system's 0.021 m = 3.5 D)"
                           : std::string("a free pair (the system's is held 3.5 D apart)"));
  if (!s.held && p.held > 0)
    d.push_back("a held pair (intruders.held_separation = " + num(p.held) + " m; the system's is free)");
  return d;
}

bool in_system(const RunPhysics& p, const System& s, std::string* why) {
  const std::vector<std::string> d = system_differences(p, s);
  if (why) {
    why->clear();
    for (const auto& x : d) *why += (why->empty() ? "" : "; ") + x;
  }
  return d.empty();
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::reproduced:
      return "reproduced";
    case Verdict::contradicted:
      return "contradicted";
    case Verdict::undecided:
      return "undecided at this statistics";
    case Verdict::not_run:
      return "not run";
    case Verdict::first_look:
      return "first look";
  }
  return "?";
}

std::string verdict_text(const ClaimResult& r) {
  if (r.verdict != Verdict::first_look) return verdict_name(r.verdict);
  return "first look (" + std::to_string(r.blocks) + " blocks)";
}

std::string heading_text(const ClaimResult& r) {
  if ((r.verdict != Verdict::undecided && r.verdict != Verdict::first_look) || std::isnan(r.lean_z))
    return "";
  char b[96];
  std::snprintf(b, sizeof b, "towards %s (z = %+.2g)", r.lean_z > 0 ? "reproduced" : "contradicted",
                r.lean_z);
  return b;
}

namespace {
Condition comparison(const std::string& text, double q, double sigma, Comparison kind, double lo, double hi,
                     const ClaimOptions& o, double z_fail) {
  Condition c{text, q, sigma, 0, Verdict::undecided, kNaN};
  c.comparison = kind;
  c.lo = lo;
  c.hi = hi;
  c.z_hold = o.z_hold;
  c.z_fail = z_fail > 0 ? z_fail : o.z_fail;
  c.error_exponent = o.error_exponent;
  judge(c);
  return c;
}
}  // namespace

Condition cond_greater(const std::string& text, double q, double sigma, double threshold,
                       const ClaimOptions& o, double z_fail) {
  return comparison(text, q, sigma, Comparison::greater, threshold, threshold, o, z_fail);
}

Condition cond_less(const std::string& text, double q, double sigma, double threshold, const ClaimOptions& o,
                    double z_fail) {
  return comparison(text, q, sigma, Comparison::less, threshold, threshold, o, z_fail);
}

Condition cond_between(const std::string& text, double q, double sigma, double lo, double hi,
                       const ClaimOptions& o) {
  return comparison(text, q, sigma, Comparison::between, lo, hi, o, 0);
}

Condition prerequisite(Condition c) {
  c.prerequisite = true;
  c.text = "prerequisite: " + c.text;
  return c;
}

Condition cond_all(const std::string& text, const std::vector<Condition>& parts) {
  Condition c{text, kNaN, kNaN, kInf, Verdict::reproduced, kNaN};
  c.comparison = Comparison::all;
  c.parts = parts;
  judge(c);
  return c;
}

namespace {

// The claim's verdict from its conditions (judged with their final errors): every one holds, one fails, or
// neither; a failing prerequisite leaves it unjudged.
void combine(ClaimResult& r) {
  for (const auto& c : r.conditions)
    if (c.prerequisite && c.verdict == Verdict::contradicted) {
      r.verdict = Verdict::undecided;
      r.significance = std::fabs(c.z);
      r.decide_factor = r.decide_seconds = kInf;
      r.decide_note = "never at these values (a prerequisite fails)";
      r.note += (r.note.empty() ? "" : "; ") + ("not judged at these values: " + c.text + " fails");
      return;
    }
  const Condition all = cond_all("", r.conditions);
  r.verdict = all.verdict;
  if (r.verdict == Verdict::reproduced) {
    r.significance = all.z;
  } else if (r.verdict == Verdict::contradicted) {
    r.significance = 0;
    for (const auto& c : r.conditions)
      if (c.verdict == Verdict::contradicted) r.significance = std::max(r.significance, std::fabs(c.z));
  } else {
    r.significance = kInf;
    for (const auto& c : r.conditions)
      if (c.verdict == Verdict::undecided) r.significance = std::min(r.significance, std::fabs(c.z));
  }
}

}  // namespace

ClaimResult evaluate_claim(const Claim& claim, const std::vector<const ClaimRun*>& runs,
                           const ClaimOptions& o) {
  ClaimResult r{claim.id, claim.figure,     claim.paper, claim.rule, claim.presets, {}, {},
                {},       Verdict::not_run, 0,           kNaN,       kNaN,          ""};
  for (const ClaimRun* run : runs) {
    r.runs.push_back(run->dir);
    if (const int b = run->own_blocks(); b >= 0) r.blocks = r.blocks < 0 ? b : std::min(r.blocks, b);
  }
  claim.evaluate(ClaimInput{runs, &o}, r);
  jackknife_errors(claim, runs, o, r);
  for (const ClaimRun* run : runs)
    for (const auto& n : run->block_notes) r.note += (r.note.empty() ? "" : "; ") + run->dir + ": " + n;
  if (r.conditions.empty()) {
    r.verdict = Verdict::undecided;
    return r;
  }
  combine(r);
  if (r.blocks >= 0 && r.blocks < kFirstLookBlocks) {
    r.verdict = Verdict::first_look;
    r.significance = kNaN;
  }
  plan_decision(runs, r);
  if (r.verdict == Verdict::first_look) r.significance = std::fabs(r.lean_z);
  return r;
}

std::vector<ClaimResult> evaluate_claims(const std::vector<ClaimRun>& runs, const ClaimOptions& o) {
  std::vector<RunPhysics> physics;
  for (const auto& r : runs) physics.push_back(run_physics(r));
  std::vector<ClaimResult> out;
  for (const Claim& claim : paper_claims()) {
    std::vector<const ClaimRun*> chosen;
    std::string missing;
    for (std::size_t s = 0; s < claim.systems.size(); ++s) {
      const ClaimRun* best = nullptr;
      std::string lacking;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        if (!in_system(physics[i], claim.systems[s])) continue;
        bool has_all = true;
        for (const auto& name : claim.needs[s])
          if (has_all && !runs[i].has(name)) {
            has_all = false;
            lacking = " (" + runs[i].dir + " has no " + name +
                      ": Δ fields need the reference, vibrobed analyze " + runs[i].dir +
                      " --reference REFDIR)";
          }
        if (has_all && (!best || runs[i].seconds() > best->seconds())) best = &runs[i];
      }
      if (!best) {
        missing += (missing.empty() ? "" : "; ") + claim.systems[s].describe() + ": run assets/scenes/" +
                   claim.presets[s] + ".toml" + lacking;
        continue;
      }
      chosen.push_back(best);
    }
    if (!missing.empty()) {
      ClaimResult r{
          claim.id, claim.figure, claim.paper, claim.rule,        claim.presets, {}, {}, {}, Verdict::not_run,
          0,        kNaN,         kNaN,        "needs " + missing};
      out.push_back(std::move(r));
      continue;
    }
    out.push_back(evaluate_claim(claim, chosen, o));
  }
  return out;
}

std::string claims_method_markdown(const ClaimOptions& o) {
  char b[8192];
  std::snprintf(
      b, sizeof b,
      "### How a claim is judged\n\nEach claim is a small pure function of a run's Fields and scalars "
      "(`src/stats/claims_paper.cpp`) with a rule written from the paper's sentence, never from a run's "
      "output. The runs are classified by the physics attributes the statistics write on every field "
      "(intruder count; the five restitutions; Γ; f; depth = hosts · d / W): the paper's bed is d = 2 mm, "
      "D = 6 mm, f = 30 Hz, host–host and host–floor e = 0.9, ten layers (or a deep bed of at least 20); "
      "its systems are *all e = 0.9* and *the 0.7 system* (host–intruder and intruder–intruder 0.7), at Γ "
      "= 3.6 or 6. For each system a claim needs, the longest run of that system holding the fields it "
      "reads is used, so any mix of folders works.\n\nA claim is a set of conditions \"q ± σ beyond a "
      "threshold\": a condition holds when q is beyond it by %gσ on the claimed side, fails when it is "
      "beyond it by %gσ on the other side (3σ where one condition looks at every phase slice), and is "
      "undecided in between. The claim is *reproduced* when every condition holds, *contradicted* when one "
      "fails, *undecided at this statistics* otherwise, and *not run* when a system it needs has no run "
      "(the table names the preset). A comparison whose scale is not there (a prerequisite fails: e.g. the "
      "all-0.9 system does not cluster) is not judged: undecided, never decided at these values. The "
      "significance is |z| of the weakest condition (reproduced) or of the failing one (contradicted). The "
      "paper's words become numbers one way throughout: \"about / around X\" is a factor of two either way "
      "of X; \"no (significant) X\" is X below half of what the paper reports for it, or, where it gives "
      "no number, below half of what the all-0.9 system shows; \"early\" and \"later\" in the cycle are "
      "the phases of Fig 4's panels (b) k = 4 and (c) k = 8, ± 2 slices; two-intruder numbers are those of "
      "the paper's separation 3–4 D.\n\n**Errors from the quantity's own blocks.** Every run is cut into "
      "blocks of `stats.block_cycles` cycles, and the analysis exports jackknife replicas: each field and "
      "scalar computed again with one block of one independent run (the run, or its reference) left out. "
      "The claim's rule is evaluated on the full runs and again on every replica (runs that share a "
      "reference leave its blocks out together), and every number and condition value q gets σ² = Σ_g (B_g "
      "− 1)/B_g Σ_j (q_gj − q̄_g)² over the independent runs g with B_g blocks, so the covariance between "
      "pixels, slices, bins and runs is carried and a nonlinear number (a range, a slope, a harmonic's "
      "phase) gets the error of that number itself. Where a replica cannot give a value (a field without "
      "replicas, a bin seen in one block only, a rule whose conditions change shape) or the replicas do "
      "not move it, or their mean lies far from the value (a rule that turned a missing input into a "
      "number), the rule's propagated error stays; the table says which (`blocks (jackknife, N)` or "
      "`propagated (why)`).\n\n**Degrees of freedom.** With v_g the variance run g contributes, ν = (Σ "
      "v_g)² / Σ [v_g² / (B_g − 1)] (Welch–Satterthwaite); a propagated error has ν = blocks − 1 of its "
      "run, "
      "or, from several runs, the same sum over them with each run's share found by evaluating the rule "
      "again with that run's errors left out. A condition is judged on t = (q − threshold)/σ through "
      "Student's t: z is the normal deviate with the same one-sided tail probability, z = Φ⁻¹(F_t(t; ν)), "
      "so the bars above keep their meaning (with 2 degrees of freedom t = 4.5 is needed for z = "
      "2).\n\n**First look.** When the fewest independent blocks (or replicas) among the runs a claim uses "
      "is below %d (a run's own blocks; its reference's enter through ν), its error is itself too "
      "uncertain for a verdict: the claim is a *first look (N blocks)*, never reproduced or contradicted, "
      "and says which way it leans. Every undecided claim and "
      "first look says which way it is heading: towards reproduced or contradicted, with the z of its "
      "weakest condition.\n\n**Time to decide.** A power calculation: for each undecided condition the σ "
      "at which the effect the paper states (or, where it states none, the measured value once |z| ≥ 1; "
      "else \"effect unknown\") would be seen beyond the bar it needs with 84 %% probability, σ_req = "
      "|effect − threshold| / (z_bar + 1). The variance each run contributes (its share above) scales as "
      "T^%g; the run contributing most is the bottleneck, and the table gives the simulated seconds it "
      "needs (or, where it alone cannot reach σ_req, the factor on every run). A claim heading for a "
      "failure is decided by its quickest failing condition, one heading to hold by its slowest; a first "
      "look also needs %d blocks of its fewest-block run.\n",
      o.z_hold, o.z_fail, kFirstLookBlocks, 2 * o.error_exponent, kFirstLookBlocks);
  return b;
}

}  // namespace vb::stats

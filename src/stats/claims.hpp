#pragma once
// The paper's claims as small pure functions of analysed Fields and Scalars (`vibrobed claims`,
// docs/RESULTS.md).
//
// Each claim quotes the paper, states its rule (written from the paper's sentence, never from a run's
// output), names the system it needs (intruder count, restitutions, Γ, depth: read from the physics
// attributes the statistics write on every field) and the preset that makes such a run, and reduces the runs
// to conditions of the form "quantity q ± σ compared with a threshold". A condition holds when q is beyond
// the threshold by at least z_hold σ on the claimed side, fails when it is beyond it by z_fail σ on the other
// side, and is undecided in between. A claim is reproduced when every condition holds, contradicted when one
// fails, undecided otherwise, a first look when a run it uses has fewer than kFirstLookBlocks independent
// blocks, and not run when a run it needs is missing.
//
// Errors (evaluate_claim): the rule runs once on the full runs and once per jackknife replica of every
// independent run behind them (a block left out, Field::jack); the spread of each number and condition value
// over the replicas is its error, ν its Welch–Satterthwaite degrees of freedom, and the conditions are judged
// again with it through Student's t (z below is the normal-equivalent z of the same one-sided tail). Where
// the replicas cannot give a value, the rule's propagated error stays, with ν = blocks − 1.
//
// The simulated time that would decide an undecided condition is a power calculation: the σ at which the
// effect the paper states (Condition::effect; else the measured value when |z| ≥ 1) would be seen at the z
// the condition needs with 84 % probability, reached by lengthening the run that contributes most variance
// (σ² ∝ T^2p per run, p = −½ unless the caller's error curve says otherwise).
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/field.hpp"
#include "stats/analysis.hpp"

namespace vb::stats {

// One analysed run: its fields (with their attributes) and scalars, from DIR/fields and DIR/summary.json.
// (A member added here is also copied by without_replicas in claims_errors.cpp.)
struct ClaimRun {
  std::string dir;
  std::vector<Field> fields;
  std::map<std::string, Scalar> scalars;
  // What the analysis found wrong with the run's blocks (summary.json's notes on blocks shorter than a slow
  // quantity's correlation time, stats::block_correlations): repeated on every claim that uses the run.
  std::vector<std::string> block_notes{};
  const Field* find(const std::string& name) const;
  const Scalar* scalar(const std::string& name) const;
  bool has(const std::string& name) const { return find(name) || scalar(name); }
  // The run's physics as its resolved scene states it (summary.json's producer.scene_toml, read by the
  // caller): preferred over the fields' attributes, which older versions wrote with the raw drive.gamma key.
  std::map<std::string, double> physics;
  // A physics value from `physics`, else an attribute from any field (NaN when none has it).
  double attr(const std::string& key) const;
  // Measured simulated seconds: the scalar `cycles` times the period_s attribute (NaN when unknown).
  double seconds() const;
  // The independent runs behind the jackknife groups of its fields and scalars, in jack_groups order (the
  // run, then its reference), with their simulated seconds (NaN unknown): runs that share a reference leave
  // its blocks out together. Empty: the run's folder, then "DIR's reference".
  std::vector<std::string> jack_sources{};
  std::vector<double> jack_source_seconds{};
  // The longest jack_groups of its fields and scalars (empty: no replicas), and the run's own independent
  // blocks (its first group; without replicas the scalar `blocks`; −1 unknown): a first look counts these,
  // a reference's blocks enter through ν.
  std::vector<int> jack_groups() const;
  int own_blocks() const;
};

// The physics a claim's system is defined by, from the attributes (known = false when they are missing).
struct RunPhysics {
  bool known = false;
  int intruders = 0;
  double e_hh = 0, e_hi = 0, e_ii = 0, e_hf = 0, e_if = 0;            // the five restitutions
  double gamma = 0, frequency = 0, layers = 0, hosts = 0, width = 0;  // Γ, Hz, -, -, m
  double host_diameter = 0, intruder_diameter = 0;                    // m
  // NaN where older fields do not record them (then not compared).
  double drive = kUnrecorded, gravity = kUnrecorded, stiffness = kUnrecorded;  // 1/0, m/s², N/m
  double host_mass = kUnrecorded, intruder_mass = kUnrecorded;                 // kg
  double held = 0;      // m, a held pair's separation (intruders.held_separation); 0: free
  double friction = 0;  // the largest μ of the pair types (contact.friction); 0: frictionless, the paper's
  static constexpr double kUnrecorded = std::numeric_limits<double>::quiet_NaN();
};
RunPhysics run_physics(const ClaimRun& r);
// A held pair's fields carry one separation bin (coordinate K, held_separation_m): padded here with NaN to
// bins 0 … K, so that every rule reads bin K at index K as in a free pair's fields. Other runs are left as
// they are.
void pad_held_bins(ClaimRun& r);

// The systems the paper reports. The paper's bed: d = 2 mm, D = 6 mm, f = 30 Hz, host–host and host–floor
// e = 0.9; restitution "0.9" (every pair 0.9) or "0.7" (host–intruder and intruder–intruder 0.7); Γ = 3.6 or
// 6; ten layers (hosts · d / W within 5 %), or deep (at least twice as many). The intruder–floor restitution
// is not part of the definition (the paper does not give it).
struct System {
  int intruders = 0;  // 0, 1, 2, or 3 for "many" (any count ≥ 3)
  double e = 0.9;     // 0.9 or 0.7
  double gamma = 3.6;
  bool deep = false;
  // Only the bed (host–host and host–floor restitution, Γ, f, depth): any intruder count and intruder e.
  bool bed_only = false;
  // A held pair at the paper's 3–4 D (3.5 D, intruders.held_separation = 21 mm): the second measurement of a
  // claim about the force at 3–4 D (issue 24), never the free pair's system.
  bool held = false;
  std::string describe() const;
};
// Every way `p` differs from `s`, one phrase each naming the quantity, the run's value and the system's
// ("Γ = 6.16 (the system's 3.6)"); empty when the run belongs to the system.
std::vector<std::string> system_differences(const RunPhysics& p, const System& s);
// Whether `r` belongs to `s`, and, when it does not, why (every difference, for the report).
bool in_system(const RunPhysics& p, const System& s, std::string* why = nullptr);

// first_look: a run the claim uses has fewer than kFirstLookBlocks independent blocks (or replicas), too few
// for its error to be trusted: never reproduced or contradicted, it says which way it leans.
enum class Verdict { reproduced, contradicted, undecided, not_run, first_look };
const char* verdict_name(Verdict v);
constexpr int kFirstLookBlocks = 10;

struct ClaimOptions {
  double z_hold = 2.0;           // σ beyond the threshold on the claimed side to hold
  double z_fail = 2.0;           // σ beyond it on the other side to fail
  double error_exponent = -0.5;  // σ ∝ T^p
};

// How a condition compares q with its thresholds (kept so it can be judged again when σ or ν change).
enum class Comparison { none, greater, less, between, all };

// Where an error came from: "blocks (jackknife, N)" (N replicas), or "propagated (why)"; empty before
// evaluate_claim.
struct ErrorOrigin {
  std::string source;
  double dof = std::numeric_limits<double>::infinity();  // degrees of freedom of σ (inf: normal)
  // The variance each independent run contributes (jackknife split; the propagated σ² of a single run), for
  // the power calculation: run (folder), variance, its simulated seconds (NaN unknown).
  struct Share {
    std::string run;
    double variance = 0, seconds = 0;
  };
  std::vector<Share> shares{};
};

struct Condition {
  std::string text;  // e.g. "Δn₁/n̄₀ next to the intruder in (−10 %, −2.5 %)"
  double value = 0, error = 0;
  double z = 0;  // signed, normal-equivalent of t = (q − threshold)/σ with `origin.dof`: > 0 towards holding
  Verdict verdict = Verdict::undecided;
  // Undecided: the factor on every run's length that decides it at 84 % power against the effect (inf:
  // never; NaN: the effect or σ unknown).
  double decide_factor = 0;
  // A prerequisite sets the scale a comparison needs (the all-0.9 system clusters, the depletion a range is
  // of): when it fails the claim cannot be judged at these values (undecided, never decided), not
  // contradicted.
  bool prerequisite = false;
  // The value the paper's statement implies for q (e.g. −0.05 for "around 5 %"), for the power calculation
  // that prices an undecided condition; NaN when the paper gives none.
  double effect = std::numeric_limits<double>::quiet_NaN();
  // What cond_* compared, so judge() can repeat it: the kind, the threshold (lo; hi for less and between),
  // the bars, the error exponent of the time projection, and the parts of a cond_all.
  Comparison comparison = Comparison::none;
  double lo = 0, hi = 0;
  double z_hold = 2, z_fail = 2, error_exponent = -0.5;
  std::vector<Condition> parts{};
  double t = std::numeric_limits<double>::quiet_NaN();  // (q − threshold)/σ towards holding
  ErrorOrigin origin{};
};
// Judges `c` again from its value, error and origin.dof (and a cond_all from its parts, judged again
// first); a Comparison::none condition is left as it is.
void judge(Condition& c);
// The condition with the effect the paper implies set (see Condition::effect).
inline Condition with_effect(Condition c, double effect) {
  c.effect = effect;
  return c;
}
// Marks a condition as a prerequisite.
Condition prerequisite(Condition c);

// Conditions on q ± σ; z_hold/z_fail from the options unless given (a condition over many slices fails at a
// stricter z). `text` describes the claim's side.
Condition cond_greater(const std::string& text, double q, double sigma, double threshold,
                       const ClaimOptions& o, double z_fail = 0);
Condition cond_less(const std::string& text, double q, double sigma, double threshold, const ClaimOptions& o,
                    double z_fail = 0);
Condition cond_between(const std::string& text, double q, double sigma, double lo, double hi,
                       const ClaimOptions& o);
// All of the conditions, as one (every slice negative, …): holds when all hold, fails when one fails.
Condition cond_all(const std::string& text, const std::vector<Condition>& parts);

struct Number {
  std::string name;
  double value = 0, error = 0;
  std::string unit;
  ErrorOrigin origin{};
};

struct ClaimResult {
  std::string id, figure, paper, rule;
  std::vector<std::string> presets;  // the presets that make the runs it needs
  std::vector<std::string> runs;     // the folders it used
  std::vector<Number> numbers;       // the measured numbers, the first is the headline
  std::vector<Condition> conditions;
  Verdict verdict = Verdict::not_run;
  double significance = 0;   // |z| of the weakest condition (reproduced), of the failing one (contradicted)
  double decide_factor = 0;  // undecided: decide_run's length × this decides it (inf: never at these values)
  double decide_seconds = 0;  // undecided: the simulated seconds decide_run needs in all (NaN: unknown)
  std::string note;           // what is missing, or how the runs were chosen
  // The fewest independent blocks behind the runs used (−1 unknown); a first look below kFirstLookBlocks.
  int blocks = -1;
  // Undecided and first look: the weakest condition's z (its sign: towards reproduced or contradicted).
  double lean_z = std::numeric_limits<double>::quiet_NaN();
  // The power calculation: the run whose length decides it ("every run" when it alone cannot), the seconds
  // each run named needs, and why there is no time ("effect unknown", …).
  std::string decide_run{};
  std::vector<ErrorOrigin::Share> decide_runs{};
  std::string decide_note{};
  std::string error_note{};  // where the errors came from: "7 from blocks (jackknife, 40); …"
};
// "first look (5 blocks)" for a first look, else verdict_name.
std::string verdict_text(const ClaimResult& r);
// "towards reproduced (z = 1.2)" for an undecided claim or a first look, else "".
std::string heading_text(const ClaimResult& r);

// What a claim evaluates: the runs of each system it asked for, in order (none missing).
struct ClaimInput {
  std::vector<const ClaimRun*> runs;
  const ClaimOptions* options = nullptr;
};

struct Claim {
  std::string id, figure, paper, rule;
  std::vector<System> systems;                  // the runs it needs, one of each
  std::vector<std::string> presets;             // one per system
  std::vector<std::vector<std::string>> needs;  // per system: the fields or scalars it reads
  // Fills numbers and conditions (and may add a note); verdicts are combined by evaluate_claims.
  std::function<void(const ClaimInput&, ClaimResult&)> evaluate;
};

// The paper's claims, in the paper's order (claims_paper.cpp), then the second measurements: each claim about
// the force at 3–4 D again on held pairs at 3.5 D (id + "_held"), reported beside, never in place of it.
const std::vector<Claim>& paper_claims();
// How a claim is judged, as markdown (for docs/RESULTS.md, written by `vibrobed claims --markdown`).
std::string claims_method_markdown(const ClaimOptions& o = {});

// Every claim against these runs: for each system the claim needs, the run of that system with the longest
// measured time (ties: the first given) that holds the fields the claim reads. A system without such a run
// makes the claim not run, naming the preset (and the run of that system that lacks a field, if any).
std::vector<ClaimResult> evaluate_claims(const std::vector<ClaimRun>& runs, const ClaimOptions& o = {});
// One claim against given runs (one per system), for tests.
ClaimResult evaluate_claim(const Claim& c, const std::vector<const ClaimRun*>& runs,
                           const ClaimOptions& o = {});

// Student's t distribution (for significance with the blocks' degrees of freedom): its CDF, from the
// regularized incomplete beta function; the standard normal's quantile; and the normal-equivalent z of t
// with ν degrees of freedom (the same one-sided tail probability; ν = inf gives t).
double regularized_beta(double a, double b, double x);
double student_t_cdf(double t, double nu);
double normal_quantile(double p);
double t_to_z(double t, double nu);

// Measures shared by the claims (pure; exposed for tests).
// The mean of slices [k0, k1] of row `bin` of a [bin, slice] table, errors in quadrature (slices
// independent).
Number slice_mean(const Field& table, int bin, int k0, int k1);
// The first harmonic of a phase series at phases 2π(k + offset)/n: F ≈ c + A cos(φ − θ). Returns c, A, θ
// (rad, the phase of the maximum) and c + A with errors propagated from the slices' (independent) errors.
struct Harmonic {
  Number mean, amplitude, phase, peak;
};
Harmonic first_harmonic(const Field& table, int bin, double offset_slices);
// EOS against MD over the cycle (same windows): the slope a of EOS = a · MD (errors in both: iterated weights
// 1/(σ_E² + a² σ_M²), MD's noise taken out of the denominator; NaN when MD is consistent with zero),
// Pearson's r over the slices (its error (1 − r²)/√(n − 3)), and χ² per slice of their difference with both
// errors.
struct Agreement {
  Number slope, correlation, chi2_per_slice;
};
Agreement eos_md_agreement(const Field& md, const Field& eos, int bin);

}  // namespace vb::stats

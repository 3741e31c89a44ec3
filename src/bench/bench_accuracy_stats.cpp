// `vibrobed bench accuracy`, third axis: the standard error of the halo depth and of the cycle-averaged MD
// force at 3–4 D against simulated time (bench_accuracy_stats.hpp).
#include "bench/bench_accuracy_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "dem/world.hpp"
#include "io/png.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/trajectory.hpp"
#include "render/canvas.hpp"
#include "render/plot.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"
#include "stats/analysis.hpp"

namespace vb::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kForceBin = 3;  // separation bin [3 D, 4 D)
// Target errors whose cost the bench states (docs/ACCURACY.md): the ~−3 % halo to ±0.005 (a 6σ detection),
// the force at 3–4 D (a few 0.01 W_I in the paper's Fig 5 inset) to ±0.01 W_I.
constexpr double kHaloTarget = 0.005, kForceTarget = 0.01;

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

// One bed measured as the runner measures it: settle undriven, settle_cycles driven, then every phase slice
// of every measured cycle observed. Several accumulators see the same samples, with blocks of 1, 2, 4, … ×
// stats.block_cycles, so that the block length can be checked against the correlation time (block_plateau).
class MeasuredBed {
 public:
  MeasuredBed(const scene::SceneDef& s, int levels)
      : r_(pipeline::resolve(s)),
        w_(r_.params, r_.initial_particles()),
        particles_(s.host_count() + s.intruder_count()),
        schedule_(w_, timeline(r_)),
        ledger_(book_) {
    for (int l = 0; l < levels; ++l) {
      scene::SceneDef t = s;
      t.stats_block_cycles = s.stats_block_cycles << l;
      sets_.push_back(std::make_unique<pipeline::StatsSink>(pipeline::stats_config(t, r_.params)));
      schedule_.add(*sets_.back());
    }
    // The runner's measuring effects: the ledger always, the impulse log for the pair observer.
    schedule_.add(ledger_);
  }

  // To the first measured state.
  void settle() { schedule_.run(r_.measure_start()); }

  // Until `cycles` measured cycles are done.
  void advance_to(std::int64_t cycles) {
    const double t0 = thread_cpu_seconds();
    const std::int64_t s0 = w_.step_count();
    schedule_.run(r_.measure_start() + cycles * r_.steps_per_cycle());
    cpu_ += thread_cpu_seconds() - t0;
    particle_steps_ += static_cast<double>(w_.step_count() - s0) * particles_;
  }

  const stats::StatsSet& set(int level) const { return sets_[level]->set(); }
  double cpu() const { return cpu_; }
  double particle_steps() const { return particle_steps_; }
  double period() const { return r_.params.period(); }

 private:
  // The scene's bring-up, then measuring for as long as advance_to asks.
  static pipeline::Timeline timeline(const pipeline::Resolved& r) {
    pipeline::Timeline t = r.timeline();
    t.measure_end = t.end = std::int64_t{1} << 60;
    return t;
  }

  pipeline::Resolved r_;
  dem::World w_;
  int particles_;
  pipeline::Schedule schedule_;
  pipeline::RunBook book_;
  pipeline::BalanceSink ledger_;
  std::vector<std::unique_ptr<pipeline::StatsSink>> sets_;
  double cpu_ = 0, particle_steps_ = 0;
};

// The row of one point from the estimate and error at every level.
StatsCurveRow make_row(const char* quantity, std::int64_t cycles, double period, double value,
                       const std::vector<double>& errors, const std::vector<std::int64_t>& block_cycles,
                       double min_blocks) {
  StatsCurveRow r;
  r.quantity = quantity;
  r.cycles = cycles;
  r.sim_seconds = static_cast<double>(cycles) * period;
  r.value = value;
  std::vector<BlockLevel> lv;
  for (std::size_t l = 0; l < errors.size(); ++l) {
    const double b = std::ceil(static_cast<double>(cycles) / static_cast<double>(block_cycles[l]) - 1e-9);
    lv.push_back({errors[l], b});
    r.errors.push_back(b >= min_blocks ? errors[l] : kNaN);
  }
  const PlateauChoice c = block_plateau(lv, min_blocks);
  r.standard_error = c.error;
  r.plateau = c.plateau;
  r.level = c.level;
  r.error_from_run = kNaN;
  if (c.level >= 0) {
    r.block_cycles = block_cycles[c.level];
    r.blocks = lv[c.level].blocks;
  }
  return r;
}

scene::SceneDef bed_scene(std::vector<std::string> first, const std::vector<std::string>& user,
                          int intruders) {
  for (const auto& s : user) first.push_back(s);
  first.push_back("intruders.count=" + std::to_string(intruders));
  scene::SceneDef s = scene::default_scene(first);
  if (!s.particles.empty())
    throw Error("bench accuracy measures generated beds; an explicit [[particle]] list cannot be used here");
  return s;
}

std::string format(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// σ₁ with its error, and the free exponent when there are points enough.
std::string fit_line(const char* name, const char* unit, const ErrorFit& f) {
  std::ostringstream o;
  o << name << ": σ₁ = " << format("%.4g", f.sigma1) << " ± " << format("%.2g", f.sigma1 * f.sigma1_rel_error)
    << " " << unit << (*unit ? " " : "") << "√s (σ(T) = σ₁/√T, " << f.points << " points)";
  if (std::isfinite(f.exponent))
    o << "; free fit σ ∝ T^p: p = " << format("%.3f", f.exponent) << " ± " << format("%.3f", f.exponent_error)
      << "; χ²/dof of the 1/√T law " << format("%.2f", f.chi2_per_dof);
  else
    o << "; too few points for the exponent";
  return o.str();
}

std::string cell(const char* fmt, double v) {
  return std::isfinite(v) ? format(fmt, v) : "–";
}

nlohmann::json fit_json(const ErrorFit& f, const char* unit, double max_seconds) {
  return {{"sigma1", num(f.sigma1)},
          {"max_sim_seconds", max_seconds},
          {"sigma1_rel_error", num(f.sigma1_rel_error)},
          {"sigma1_error", num(f.sigma1 * f.sigma1_rel_error)},
          {"exponent", num(f.exponent)},
          {"exponent_error", num(f.exponent_error)},
          {"chi2_per_dof", num(f.chi2_per_dof)},
          {"points", f.points},
          {"unit", std::string(unit) + " * s^0.5"}};
}

double longest(const StatsCurve& c, const char* q) {
  double t = 0;
  for (const auto& r : c.rows)
    if (r.quantity == q) t = std::max(t, r.sim_seconds);
  return t;
}

// The σ₁ the plan uses: the 1/√T fit, unless the longest run's σ·√T lies above it by more than the fit's own
// error — then the error still falls more slowly than 1/√T at the longest T (blocks or run not yet long
// against the correlation time), and a longer run is better predicted by that longest point than by a fit
// that the shorter points pull down.
struct PlanSigma {
  double sigma1 = kNaN;
  std::string rule;
};
PlanSigma plan_sigma1(const StatsCurve& c, const char* q, const ErrorFit& f) {
  const StatsCurveRow* last = nullptr;
  for (const auto& r : c.rows)
    if (r.quantity == q && std::isfinite(r.standard_error) && (!last || r.sim_seconds > last->sim_seconds))
      last = &r;
  const double tail = last ? last->standard_error * std::sqrt(last->sim_seconds) : kNaN;
  if (std::isfinite(tail) && !(tail <= f.sigma1 * (1 + f.sigma1_rel_error)))
    return {tail, "sigma*sqrt(T) of the longest run (T = " + format("%.0f", last->sim_seconds) +
                      " s), above the 1/sqrt(T) fit beyond its error: there the error still falls more "
                      "slowly than 1/sqrt(T)"};
  return {f.sigma1, "the 1/sqrt(T) fit"};
}

}  // namespace

namespace {

// Doubling T down from the longest while the shortest still holds min_blocks blocks (at most 10 points).
std::vector<std::int64_t> curve_cycles(const StatsCurveOptions& o, const dem::WorldParams& pp,
                                       const StatsCurve& c) {
  const std::int64_t max_cycles = std::llround(o.seconds / pp.period());
  const std::int64_t min_cycles = o.min_blocks * c.block_cycles[0];
  if (max_cycles < min_cycles)
    throw Error("--stats-seconds " + format("%g", o.seconds) + " gives " + std::to_string(max_cycles) +
                " cycles, fewer than " + std::to_string(o.min_blocks) +
                " blocks of stats.block_cycles = " + std::to_string(c.block_cycles[0]) +
                ": raise --stats-seconds or lower stats.block_cycles (--set)");
  std::vector<std::int64_t> cycles;
  for (int k = 0; k < 10; ++k) {
    const std::int64_t n = std::llround(static_cast<double>(max_cycles) / std::ldexp(1.0, k));
    if (n < min_cycles) break;
    cycles.insert(cycles.begin(), n);
  }
  return cycles;
}

nlohmann::json bed_json(const scene::SceneDef& probe, const dem::WorldParams& pp,
                        const StatsCurveOptions& o) {
  return {{"hosts", probe.host_count()},
          {"width_m", probe.width},
          {"intruder_diameter_m", probe.intruder_diameter},
          {"gamma", probe.gamma},
          {"frequency_hz", probe.frequency},
          {"restitution", probe.restitution_of(scene::PairType::HostHost)},
          {"restitution_host_intruder", probe.restitution_of(scene::PairType::HostIntruder)},
          {"integrator", probe.integrator},
          {"tc_over_dt", probe.tc_over_dt},
          {"dt_s", pp.dt},
          {"seed", probe.seed},
          {"settle_seconds", probe.settle_seconds},
          {"settle_cycles", probe.settle_cycles},
          {"overrides", o.sets}};
}

void progress(const StatsCurveOptions& o, const StatsCurveRow& r) {
  if (!o.progress) return;
  std::fprintf(stderr,
               "  %s T = %.1f s: %.4f ± %.4f (%s blocks of %lld cycles; by level:", r.quantity.c_str(),
               r.sim_seconds, r.value, r.standard_error, r.plateau ? "plateau at" : "no plateau,",
               static_cast<long long>(r.block_cycles));
  for (double e : r.errors) std::fprintf(stderr, " %.4f", e);
  std::fprintf(stderr, ")\n");
}

// The halo depth of one intruder against the no-intruder reference at each T, every block level.
void halo_rows(const StatsCurveOptions& o, const std::vector<std::string>& first,
               const std::vector<std::int64_t>& cycles, StatsCurve& c) {
  MeasuredBed ref(bed_scene(first, o.sets, 0), o.levels), one(bed_scene(first, o.sets, 1), o.levels);
  ref.settle();
  one.settle();
  for (std::int64_t n : cycles) {
    ref.advance_to(n);
    one.advance_to(n);
    std::vector<double> errors, run_part;
    double value = kNaN, samples = 0, neff = 0;
    for (int l = 0; l < o.levels; ++l) {
      const stats::Analysis a = stats::analyse(one.set(l), &ref.set(l));
      const stats::Scalar* h = a.scalar("halo_depth");
      const stats::Scalar* ring = a.scalar("halo_ring_hosts");
      if (!h || !ring)
        throw Error("bench accuracy: the analysis gave no halo depth (" + std::to_string(n) + " cycles)");
      errors.push_back(h->error);
      // σ_N / E of the halo's error (stats/analysis.cpp), E = N̄ / (1 + h).
      run_part.push_back(ring->error / ring->value * (1 + h->value));
      if (l == 0) value = h->value, samples = h->samples, neff = h->n_effective;
    }
    StatsCurveRow r = make_row(kHaloQuantity, n, one.period(), value, errors, c.block_cycles, o.min_blocks);
    if (r.level >= 0) r.error_from_run = run_part[r.level];
    r.samples = samples;
    r.n_effective = neff;
    r.bin_share = kNaN;
    progress(o, r);
    c.rows.push_back(r);
  }
  c.halo_cost = {cycles.back() * one.period(), ref.cpu() + one.cpu(),
                 1e9 * (ref.cpu() + one.cpu()) / (ref.particle_steps() + one.particle_steps())};
}

// The cycle-averaged MD force at 3–4 D of two free intruders at each T, every block level.
void force_rows(const StatsCurveOptions& o, const std::vector<std::string>& first,
                const scene::SceneDef& probe, const std::vector<std::int64_t>& cycles, StatsCurve& c) {
  const double D = probe.intruder_diameter, W = probe.width;
  // Two intruders 3.5 D apart at mid-width (the fig5 preset's start), maps only for the bins up to 4 D (the
  // force needs none of them, the memory stays small).
  std::ostringstream pos;
  pos.precision(10);
  pos << "intruders.positions=[[" << 0.5 * W - 1.75 * D << "," << 2 * D << "],[" << 0.5 * W + 1.75 * D << ","
      << 2 * D << "]]";
  std::vector<std::string> two = first;
  two.push_back(pos.str());
  two.push_back("stats.max_separation=" + format("%.10g", (kForceBin + 1) * D));
  MeasuredBed bed(bed_scene(two, o.sets, 2), o.levels);
  const stats::Config& cf = bed.set(0).config();
  if (cf.bins <= kForceBin)
    throw Error("the force at 3–4 D needs separations up to 4 intruder diameters: bed.width = " +
                format("%g", W) + " m is narrower than 8 D = " + format("%g", 8 * D) + " m");
  bed.settle();
  const std::size_t g = static_cast<std::size_t>(cf.slices) * cf.bins + kForceBin;
  for (std::int64_t n : cycles) {
    bed.advance_to(n);
    std::vector<double> errors;
    double value = kNaN, share = kNaN;
    for (int l = 0; l < o.levels; ++l) {
      const stats::Analysis a = stats::analyse(bed.set(l), nullptr);
      const Field* f = a.find("force_md_mean");
      const Field* occ = a.find("separation_time");
      if (!f || !occ) throw Error("bench accuracy: the analysis gave no force_md_mean");
      errors.push_back(f->error[kForceBin]);
      if (l == 0) value = f->value[kForceBin], share = occ->value[kForceBin];
    }
    StatsCurveRow r = make_row(kForceQuantity, n, bed.period(), value, errors, c.block_cycles, o.min_blocks);
    const stats::Estimate e = bed.set(0).pair()->force().estimate(g, 0);
    r.samples = e.samples;
    r.n_effective = e.n_effective;
    r.bin_share = share;
    progress(o, r);
    c.rows.push_back(r);
    c.force_bin_share = share;
  }
  c.force_cost = {cycles.back() * bed.period(), bed.cpu(), 1e9 * bed.cpu() / bed.particle_steps()};
}

// Each quantity's 1/√T fit, on the points whose blocks reached a plateau (else on all: a lower bound).
void fit_curves(StatsCurve& c) {
  for (const char* q : {kHaloQuantity, kForceQuantity}) {
    std::vector<ErrorPoint> all, confirmed;
    for (const auto& r : c.rows) {
      if (r.quantity != q) continue;
      all.push_back({r.sim_seconds, r.standard_error, r.blocks});
      if (r.plateau) confirmed.push_back(all.back());
    }
    const bool lower = confirmed.empty();
    const ErrorFit f = fit_error_curve(lower ? all : confirmed);
    if (std::string(q) == kHaloQuantity)
      c.halo = f, c.halo_lower_bound = lower && !all.empty();
    else
      c.force = f, c.force_lower_bound = lower && !all.empty();
  }
}

}  // namespace

StatsCurve measure_statistics_curve(const StatsCurveOptions& o) {
  if (!(o.seconds > 0) || !std::isfinite(o.seconds))
    throw Error("--stats-seconds must be a positive number of simulated seconds, e.g. 200");
  if (!o.halo && !o.force) throw Error("bench accuracy: no statistics quantity selected");
  if (o.levels < 1 || o.levels > 8) throw Error("bench accuracy: block levels must be 1 … 8");
  std::vector<std::string> first = {"stats.enabled=true"};
  if (o.block_cycles > 0) first.push_back("stats.block_cycles=" + std::to_string(o.block_cycles));
  const scene::SceneDef probe = bed_scene(first, o.sets, 1);
  const dem::WorldParams pp = scene::make_world_params(probe);
  StatsCurve c;
  for (int l = 0; l < o.levels; ++l) c.block_cycles.push_back(probe.stats_block_cycles << l);
  const std::vector<std::int64_t> cycles = curve_cycles(o, pp, c);
  c.bed = bed_json(probe, pp, o);
  if (o.halo) halo_rows(o, first, cycles, c);
  if (o.force) force_rows(o, first, probe, cycles, c);
  c.max_seconds = static_cast<double>(cycles.back()) * pp.period();
  fit_curves(c);
  return c;
}

nlohmann::json statistics_json(const StatsCurve& c) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : c.rows) {
    nlohmann::json errs = nlohmann::json::array();
    for (double e : r.errors) errs.push_back(num(e));
    rows.push_back({{"quantity", r.quantity},
                    {"sim_seconds", r.sim_seconds},
                    {"cycles", r.cycles},
                    {"value", num(r.value)},
                    {"standard_error", num(r.standard_error)},
                    {"block_cycles", r.block_cycles},
                    {"blocks", r.blocks},
                    {"plateau", r.plateau},
                    {"standard_error_by_block_level", errs},
                    {"samples", r.samples},
                    {"n_effective", num(r.n_effective)},
                    {"bin_share", num(r.bin_share)},
                    {"error_from_run", num(r.error_from_run)}});
  }
  nlohmann::json j = {{"bed", c.bed},
                      {"block_cycles", c.block_cycles.empty() ? 0 : c.block_cycles[0]},
                      {"block_cycles_by_level", c.block_cycles},
                      {"max_sim_seconds", c.max_seconds},
                      {"rows", rows}};
  j["fits"] = nlohmann::json::object();
  j["targets"] = nlohmann::json::array();
  auto cost = [](const StatsCurveCost& k) {
    return nlohmann::json{{"sim_seconds", k.sim_seconds},
                          {"cpu_seconds", k.cpu_seconds},
                          {"cpu_seconds_per_sim_second", k.cpu_per_sim_second()},
                          {"ns_per_particle_step", k.ns_per_particle_step}};
  };
  auto target = [&](const char* q, double eps, const ErrorFit& f, const StatsCurveCost& k) {
    const PlanSigma ps = plan_sigma1(c, q, f);
    j["fits"][q]["sigma1_plan"] = num(ps.sigma1);
    j["fits"][q]["sigma1_plan_rule"] = ps.rule;
    const double t = std::pow(ps.sigma1 / eps, 2);
    j["targets"].push_back({{"quantity", q},
                            {"standard_error", eps},
                            {"sim_seconds", num(t)},
                            {"cpu_hours", num(t * k.cpu_per_sim_second() / 3600)}});
  };
  if (c.halo.points > 0) {
    j["fits"][kHaloQuantity] = fit_json(c.halo, "fraction of the density", longest(c, kHaloQuantity));
    j["fits"][kHaloQuantity]["lower_bound"] = c.halo_lower_bound;
    j["cost"][kHaloQuantity] = cost(c.halo_cost);
    j["cost"][kHaloQuantity]["includes"] = "the no-intruder reference run of the same length";
    target(kHaloQuantity, kHaloTarget, c.halo, c.halo_cost);
  }
  if (c.force.points > 0) {
    j["fits"][kForceQuantity] = fit_json(c.force, "W_I", longest(c, kForceQuantity));
    j["fits"][kForceQuantity]["lower_bound"] = c.force_lower_bound;
    // Per √(second spent in the bin): what carries over to a run whose intruders spend another share there.
    j["fits"][kForceQuantity]["bin_share"] = num(c.force_bin_share);
    j["fits"][kForceQuantity]["sigma1_in_bin"] = num(c.force.sigma1 * std::sqrt(c.force_bin_share));
    j["cost"][kForceQuantity] = cost(c.force_cost);
    target(kForceQuantity, kForceTarget, c.force, c.force_cost);
  }
  return j;
}

StatsCurve statistics_from_json(const nlohmann::json& j) {
  auto d = [](const nlohmann::json& o, const char* k) {
    return o.is_object() && o.contains(k) && o[k].is_number() ? o[k].get<double>() : kNaN;
  };
  if (!j.is_object() || !j.contains("rows") || !j["rows"].is_array() || !j.contains("fits"))
    throw Error("not a bench accuracy statistics object (rows and fits)");
  StatsCurve c;
  c.bed = j.value("bed", nlohmann::json::object());
  c.block_cycles = j.value("block_cycles_by_level", std::vector<std::int64_t>{});
  for (const auto& r : j["rows"]) {
    StatsCurveRow x;
    x.quantity = r.value("quantity", std::string());
    x.sim_seconds = d(r, "sim_seconds");
    x.cycles = r.value("cycles", std::int64_t{0});
    x.value = d(r, "value");
    x.standard_error = d(r, "standard_error");
    x.block_cycles = r.value("block_cycles", std::int64_t{0});
    x.blocks = d(r, "blocks");
    x.plateau = r.value("plateau", false);
    for (const auto& e : r.value("standard_error_by_block_level", nlohmann::json::array()))
      x.errors.push_back(e.is_number() ? e.get<double>() : kNaN);
    x.samples = d(r, "samples");
    x.n_effective = d(r, "n_effective");
    x.bin_share = d(r, "bin_share");
    x.error_from_run = d(r, "error_from_run");
    c.rows.push_back(x);
  }
  // The fits are derived from the rows: refitted here, so that a file written by an older bench reads the
  // same as a fresh measurement.
  auto fit = [&](const char* q, ErrorFit& f, bool& lower, StatsCurveCost& k) {
    if (!j["fits"].contains(q)) return;
    std::vector<ErrorPoint> all, confirmed;
    for (const auto& r : c.rows) {
      if (r.quantity != q) continue;
      all.push_back({r.sim_seconds, r.standard_error, r.blocks});
      if (r.plateau) confirmed.push_back(all.back());
      c.max_seconds = std::max(c.max_seconds, r.sim_seconds);
    }
    lower = confirmed.empty() && !all.empty();
    f = fit_error_curve(confirmed.empty() ? all : confirmed);
    if (j.contains("cost") && j["cost"].contains(q)) {
      const auto& m = j["cost"][q];
      k = {d(m, "sim_seconds"), d(m, "cpu_seconds"), d(m, "ns_per_particle_step")};
    }
  };
  fit(kHaloQuantity, c.halo, c.halo_lower_bound, c.halo_cost);
  fit(kForceQuantity, c.force, c.force_lower_bound, c.force_cost);
  if (j["fits"].contains(kForceQuantity)) c.force_bin_share = d(j["fits"][kForceQuantity], "bin_share");
  return c;
}

std::string statistics_markdown(const StatsCurve& c) {
  const double f_hz = c.bed.value("frequency_hz", 30.0);
  std::ostringstream md;
  md << "| quantity | T (s) | value | standard error | of which the run alone | σ·√T (√s) | block (s) | "
        "blocks | "
        "error by block length (";
  for (std::size_t l = 0; l < c.block_cycles.size(); ++l)
    md << (l ? ", " : "") << format("%.2g", c.block_cycles[l] / f_hz) << " s";
  md << ") | samples | time at 3–4 D |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : c.rows) {
    std::string levels;
    for (double e : r.errors) levels += (levels.empty() ? "" : ", ") + cell("%.4f", e);
    // ≥: no longer block confirmed the error, and it was still rising with the block length.
    const std::string lb = r.plateau || c.block_cycles.size() < 2 ? "" : "≥ ";
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %.1f | %s | %s%s | %s | %s | %s | %.0f | %s | %.0f | %s |\n",
                  r.quantity == kHaloQuantity ? "halo depth" : "MD force at 3–4 D (W_I)", r.sim_seconds,
                  cell("%+.4f", r.value).c_str(), lb.c_str(), cell("%.4f", r.standard_error).c_str(),
                  cell("%.4f", r.error_from_run).c_str(),
                  cell("%.4f", r.standard_error * std::sqrt(r.sim_seconds)).c_str(),
                  cell("%.3g", r.block_cycles / f_hz).c_str(), r.blocks, levels.c_str(), r.samples,
                  cell("%.3f", r.bin_share).c_str());
    md << line;
  }
  md << "\nFits to the points whose block length reached a plateau (log–log, weights 2(B − 1) for B blocks; "
        "one "
        "run per quantity, so the points are nested and the errors formal):\n";
  auto caveat = [](bool lower) {
    return lower ? " — no point reached a plateau: a lower bound, fitted to all points" : "";
  };
  if (c.halo.points > 0)
    md << "- " << fit_line("halo depth", "", c.halo) << caveat(c.halo_lower_bound) << "\n";
  if (c.force.points > 0)
    md << "- " << fit_line("MD force at 3–4 D", "W_I", c.force) << caveat(c.force_lower_bound)
       << "; the intruders (started 3.5 D apart) spent " << format("%.3f", c.force_bin_share)
       << " of the time at 3–4 D, σ₁ per √(s in the bin) = "
       << format("%.4g", c.force.sigma1 * std::sqrt(c.force_bin_share)) << " W_I √s\n";
  const PlanSigma ph = plan_sigma1(c, kHaloQuantity, c.halo), pf = plan_sigma1(c, kForceQuantity, c.force);
  md << "\nThe plan uses σ₁ = ";
  if (c.halo.points > 0) md << format("%.4g", ph.sigma1) << " √s for the halo depth (" << ph.rule << ")";
  if (c.halo.points > 0 && c.force.points > 0) md << " and ";
  if (c.force.points > 0) md << format("%.4g", pf.sigma1) << " W_I √s for the force (" << pf.rule << ")";
  md << ".\n\nWhat a target error costs with those (CPU time of one core, measured in these runs):\n";
  if (c.halo.points > 0) {
    const double t = std::pow(ph.sigma1 / kHaloTarget, 2);
    md << "- halo depth ±" << kHaloTarget << ": " << format("%.0f", t) << " simulated s, "
       << format("%.2f", t * c.halo_cost.cpu_per_sim_second() / 3600) << " h (with its reference run; "
       << format("%.1f", c.halo_cost.cpu_per_sim_second()) << " s per simulated s for both, "
       << format("%.1f", c.halo_cost.ns_per_particle_step) << " ns per particle-step)\n";
  }
  if (c.force.points > 0) {
    const double t = std::pow(pf.sigma1 / kForceTarget, 2);
    md << "- MD force at 3–4 D ±" << kForceTarget << " W_I: " << format("%.0f", t) << " simulated s, "
       << format("%.2f", t * c.force_cost.cpu_per_sim_second() / 3600) << " h ("
       << format("%.1f", c.force_cost.cpu_per_sim_second()) << " s per simulated s, "
       << format("%.1f", c.force_cost.ns_per_particle_step) << " ns per particle-step)\n";
  }
  md << "\nBed: " << c.bed.value("hosts", 0) << " hosts, " << c.bed.value("width_m", 0.0)
     << " m, Γ = " << c.bed.value("gamma", 0.0) << ", e = " << c.bed.value("restitution", 0.0) << ", "
     << c.bed.value("integrator", std::string()) << " at t_c/dt = " << c.bed.value("tc_over_dt", 0.0)
     << ". The standard error is the block-average error at the block length where doubling it no longer "
        "raises "
        "the error beyond twice its noise (the rule of core/block_error.hpp), from accumulators with blocks "
        "of ";
  for (std::size_t l = 0; l < c.block_cycles.size(); ++l) md << (l ? ", " : "") << c.block_cycles[l];
  md << " cycles fed the same samples.\n";
  return md.str();
}

void plot_statistics_curve(const std::string& path, const StatsCurve& c) {
  render::Canvas cv;
  const int w = 900, h = 600;
  cv.begin(w, h, render::Rgba::hex(0xffffff));
  std::vector<render::Curve> curves;
  double t_lo = 1e9, t_hi = 0;
  for (const auto& r : c.rows) t_lo = std::min(t_lo, r.sim_seconds), t_hi = std::max(t_hi, r.sim_seconds);
  auto add = [&](const char* q, const ErrorFit& f, unsigned colour, unsigned pale, const std::string& name) {
    if (f.points == 0) return;
    // Points whose block length reached a plateau, with the ±1σ band of the error estimate itself; the others
    // (lower bounds: the error still rose with the block length) apart, in a paler colour.
    render::Curve m, lb;
    m.colour = render::Rgba::hex(colour);
    lb.colour = render::Rgba::hex(pale);
    m.markers = lb.markers = true;
    m.label = name + ": measured";
    lb.label = name + ": lower bound (no plateau)";
    for (const auto& r : c.rows) {
      if (r.quantity != q || !(r.standard_error > 0)) continue;
      render::Curve& to = r.plateau || c.block_cycles.size() < 2 ? m : lb;
      to.x.push_back(std::log10(r.sim_seconds));
      to.y.push_back(std::log10(r.standard_error));
      to.err.push_back(1.0 / std::sqrt(2.0 * std::max(1.0, r.blocks - 1)) / std::log(10.0));  // of log10 σ
    }
    render::Curve fit;
    fit.colour = m.colour;
    fit.dashed = true;
    char label[160];
    // The overlay's font has no √: powers of ½ instead.
    std::snprintf(label, sizeof label, "fit σ₁ T^-½, σ₁ = %.3g s^½ (free exponent %.2f ± %.2f)", f.sigma1,
                  f.exponent, f.exponent_error);
    fit.label = label;
    for (double lt : {std::log10(t_lo) - 0.1, std::log10(t_hi) + 0.1}) {
      fit.x.push_back(lt);
      fit.y.push_back(std::log10(f.sigma1) - 0.5 * lt);
    }
    if (!m.x.empty()) curves.push_back(m);
    if (!lb.x.empty()) curves.push_back(lb);
    curves.push_back(fit);
    const PlanSigma ps = plan_sigma1(c, q, f);
    if (ps.sigma1 > 1.02 * f.sigma1) {
      render::Curve plan = fit;
      plan.colour = render::Rgba::hex(pale);
      std::snprintf(label, sizeof label, "plan: σ₁ = %.3g s^½ (longest run)", ps.sigma1);
      plan.label = label;
      for (std::size_t i = 0; i < plan.x.size(); ++i) plan.y[i] = std::log10(ps.sigma1) - 0.5 * plan.x[i];
      curves.push_back(plan);
    }
  };
  add(kHaloQuantity, c.halo, 0x1f77b4, 0x9ecae1, "halo depth (fraction)");
  add(kForceQuantity, c.force, 0xd62728, 0xfc9e9e, "MD force at 3–4 D (W_I)");
  render::AxesSpec ax;
  ax.px = {90, 50, w - 130.0f, h - 130.0f};
  ax.x0 = std::log10(t_lo) - 0.15;
  ax.x1 = std::log10(t_hi) + 0.15;
  const auto [y0, y1] = render::curves_y_range(curves, 0.1, false);
  ax.y0 = y0;
  ax.y1 = y1 + 0.25 * (y1 - y0);  // room for the legend above the points
  ax.xlabel = "log10 simulated time T [s] (paper bed, " + c.bed.value("integrator", std::string()) +
              ", t_c/dt = " + format("%g", c.bed.value("tc_over_dt", 0.0)) + ")";
  ax.ylabel = "log10 standard error";
  ax.title = "vibrobed bench accuracy: statistical error against simulated time";
  ax.zero_line = false;
  render::draw_axes(cv.overlay(), ax, curves);
  io::write_png(path, cv.finish());
}

}  // namespace vb::bench

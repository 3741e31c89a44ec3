// `vibrobed bench accuracy`, third axis: the standard error of the halo depth and of the cycle-averaged MD
// force at 3–4 D against simulated time, measured (bench_accuracy_stats.hpp; its reports in
// bench_accuracy_stats_report.cpp).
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
#include "pipeline/resolved.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/trajectory.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"
#include "stats/analysis.hpp"

namespace vb::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kForceBin = 3;  // separation bin [3 D, 4 D)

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

}  // namespace

namespace {

// Doubling T down from the longest while the shortest still holds min_blocks blocks (at most 10 points).
std::vector<std::int64_t> curve_cycles(const StatsCurveOptions& o, const dem::WorldParams& pp,
                                       const StatsCurve& c) {
  const std::int64_t max_cycles = std::llround(o.seconds / pp.period());
  const std::int64_t min_cycles = o.min_blocks * c.block_cycles[0];
  if (max_cycles < min_cycles)
    throw Error("--stats-seconds " + printf_number("%g", o.seconds) + " gives " + std::to_string(max_cycles) +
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
      const Field* series = a.find("halo_depth");
      if (!h || !series || !series->attrs.count("mean_error_run"))
        throw Error("bench accuracy: the analysis gave no halo depth (" + std::to_string(n) + " cycles)");
      errors.push_back(h->error);
      // The ring's own part of the halo's error: its blocks' counts against their own rows' reference
      // (stats/analysis.cpp, RowBlocks); the rest is the reference's.
      run_part.push_back(series->attrs.at("mean_error_run"));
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
  two.push_back("stats.max_separation=" + printf_number("%.10g", (kForceBin + 1) * D));
  MeasuredBed bed(bed_scene(two, o.sets, 2), o.levels);
  const stats::Config& cf = bed.set(0).config();
  if (cf.bins <= kForceBin)
    throw Error("the force at 3–4 D needs separations up to 4 intruder diameters: bed.width = " +
                printf_number("%g", W) + " m is narrower than 8 D = " + printf_number("%g", 8 * D) + " m");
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

}  // namespace vb::bench

// `vibrobed bench throughput`: the paper's bed in its vibrated steady state (or settled and undriven with
// --static) on one thread, and beside it, in the same run, a minimal fused kernel on a fixed pair list as the
// baseline the ratio is quoted against (PERFORMANCE.md).
#include "bench/bench.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "dem/kernels.hpp"
#include "dem/world.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/trajectory.hpp"
#include "scene/load.hpp"

namespace vb::bench {
namespace {

// Time on this thread's CPU clock: the machines are shared, and CPU time is not inflated by waiting for a
// core.
struct Clock {
  using time_point = double;
  static double now() { return thread_cpu_seconds(); }
};

double seconds_since(double t0) {
  return Clock::now() - t0;
}

// The floor of what a step can cost: one fused sweep (kick, drift, gravity, floor) and a force loop over a
// pair list fixed at the start, no rebuilds, no guards, no periodic wrap. Same arithmetic per contact as
// World.
double baseline_ns(const dem::World& w, std::int64_t steps) {
  const auto& p = w.particles();
  const auto& prm = w.params();
  std::vector<double> x = p.x, z = p.z, vx = p.vx, vz = p.vz, ax = p.ax, az = p.az;
  const std::vector<double>& rad = p.radius;
  const std::vector<double>& im = p.inv_mass;
  std::vector<Index> pi, pj;
  for (const auto* l : {&w.neighbors().small_pairs(), &w.neighbors().large_pairs()}) {
    pi.insert(pi.end(), l->i.begin(), l->i.end());
    pj.insert(pj.end(), l->j.begin(), l->j.end());
  }
  const double k = prm.pair[0].stiffness, g = prm.pair[0].damping, kf = prm.floor[0].stiffness,
               gf = prm.floor[0].damping, dt = prm.dt, h = 0.5 * dt, grav = prm.gravity, wdt = prm.width;
  const auto n = static_cast<std::size_t>(p.size());
  const auto t0 = Clock::now();
  for (std::int64_t s = 0; s < steps; ++s) {
    const double zb = w.floor_z();
    for (std::size_t i = 0; i < n; ++i) {
      vx[i] += h * ax[i];
      vz[i] += h * az[i];
      x[i] += dt * vx[i];
      z[i] += dt * vz[i];
      const double ov = rad[i] - (z[i] - zb);
      ax[i] = 0;
      az[i] = -grav + (ov > 0 ? (kf * ov - gf * vz[i]) * im[i] : 0.0);
    }
    for (std::size_t q = 0; q < pi.size(); ++q) {
      const Index i = pi[q], j = pj[q];
      double dx = x[i] - x[j];
      dx = dx > 0.5 * wdt ? dx - wdt : (dx < -0.5 * wdt ? dx + wdt : dx);
      const double dz = z[i] - z[j];
      const double r2 = dx * dx + dz * dz, rs = rad[i] + rad[j];
      if (r2 >= rs * rs) continue;
      const double r = std::sqrt(r2), nx = dx / r, nz = dz / r;
      const double f = k * (rs - r) - g * ((vx[i] - vx[j]) * nx + (vz[i] - vz[j]) * nz);
      ax[i] += f * nx * im[i];
      az[i] += f * nz * im[i];
      ax[j] -= f * nx * im[j];
      az[j] -= f * nz * im[j];
    }
    for (std::size_t i = 0; i < n; ++i) {
      vx[i] += h * ax[i];
      vz[i] += h * az[i];
    }
  }
  const double el = seconds_since(t0);
  volatile double sink = x[0] + z[n - 1];
  (void)sink;
  return el / (static_cast<double>(steps) * n) * 1e9;
}

std::int64_t contacts(const dem::World& w) {
  const auto& p = w.particles();
  std::int64_t c = 0;
  for (const auto* l : {&w.neighbors().small_pairs(), &w.neighbors().large_pairs()})
    for (std::size_t q = 0; q < l->size(); ++q) {
      const Index i = l->i[q], j = l->j[q];
      double dx = std::fabs(p.x[i] - p.x[j]);
      dx = std::min(dx, w.params().width - dx);
      const double dz = p.z[i] - p.z[j], rs = p.radius[i] + p.radius[j];
      c += dx * dx + dz * dz < rs * rs;
    }
  for (Index i = 0; i < p.size(); ++i) c += p.z[i] - p.radius[i] < w.floor_z();
  return c;
}

// Steps as `vibrobed run` takes them: batches of at most Schedule::kMaxBatch (World::steps fuses the second
// half kick of each step but the last into the next sweep).
void run_batches(dem::World& w, std::int64_t steps) {
  for (std::int64_t done = 0; done < steps;) {
    const std::int64_t k = std::min<std::int64_t>(pipeline::Schedule::kMaxBatch, steps - done);
    w.steps(k);
    done += k;
  }
}

// Steps rounded up to whole drive cycles when the bed is driven (it is at a cycle's start after the warm-up).
std::int64_t whole_cycles(const dem::World& w, std::int64_t steps) {
  if (!w.driving()) return steps;
  const std::int64_t spc = w.params().steps_per_cycle();
  return std::max<std::int64_t>(1, (steps + spc - 1) / spc) * spc;
}

// Bare stepping against stepping with every observer of the Fig 1–5 scenes attached (lab frame,
// single-intruder frame on slot 0, two-intruder frame with its MD force, so the ledger and the intruder
// impulse log are on), on the same World, in alternating stretches so that drifts of the machine's speed hit
// both alike.
struct ObserverCost {
  double bare_ns = 0, observed_ns = 0;  // per particle-step
  std::int64_t samples = 0;
};

ObserverCost observer_cost(dem::World& w, const scene::SceneDef& s, std::int64_t steps) {
  stats::Config c = pipeline::stats_config(s, w.params());
  c.obs = {.lab = true, .single = true, .pair = true, .clusters = false};
  c.derive(s.stats_height, s.stats_max_separation);
  // The observed stretches go through the schedule (the statistics' own sink and triggers, measuring from now
  // on); the bare ones step the same World directly.
  pipeline::StatsSink set(c);
  pipeline::Timeline t;
  t.measure_start = w.drive_step();
  t.measure_end = t.end = std::int64_t{1} << 60;
  pipeline::RunBook book;
  pipeline::BalanceSink ledger(book);
  pipeline::Schedule observed(w, t);
  observed.add(set);
  observed.add(ledger);
  const int rounds = 6;
  const std::int64_t chunk =
      whole_cycles(w, std::max<std::int64_t>(w.params().steps_per_cycle(), steps / rounds));
  const auto n = static_cast<double>(w.particles().size());
  double bare = 0, obs = 0;
  for (int r = 0; r < rounds; ++r) {
    w.set_effects({});
    auto t0 = Clock::now();
    run_batches(w, chunk);
    bare += seconds_since(t0);
    observed.resumed();
    t0 = Clock::now();
    observed.run(w.drive_step() + chunk);
    obs += seconds_since(t0);
  }
  const double ps = static_cast<double>(chunk) * rounds * n;
  return {bare / ps * 1e9, obs / ps * 1e9, set.set().samples()};
}

// Each kernel path (dem/kernels.hpp), the near lists off, one step per call (no fused kick) and the tiles
// off, on the same World in alternating stretches. Driven, a stretch is 1/V of a cycle for V variants and the
// variants' order turns by one each round, so that over V rounds each variant covers every phase once.
struct PathCost {
  std::string name;
  double ns = 0;  // per particle-step
};

std::vector<PathCost> path_costs(dem::World& w, std::int64_t steps) {
  namespace k = dem::kernels;
  std::vector<PathCost> out;
  struct Variant {
    k::Isa isa;
    bool near = true, fused = true, tiles = true;
    double margin = 0;  // near margin / skin; 0: the World's default
  };
  std::vector<Variant> variants;
  for (k::Isa isa : {k::Isa::Baseline, k::Isa::Avx2, k::Isa::Avx512})
    if (k::isa_supported(isa)) variants.push_back({isa});
  variants.push_back({k::best_isa(), false, true});
  variants.push_back({k::best_isa(), true, false});
  variants.push_back({k::best_isa(), true, true, false});
  const dem::WorldTuning tuned = w.tuning();
  const double margin = tuned.near_margin;
  for (const double f : {0.5, 2.0}) variants.push_back({k::best_isa(), true, true, true, f * margin});
  for (const Variant& v : variants)
    out.push_back({std::string(k::isa_name(v.isa)) + (v.near ? "" : ", near lists off") +
                       (v.fused ? "" : ", one step per call") + (v.tiles ? "" : ", tiles off") +
                       (v.margin > 0 ? ", near margin skin/" + format_shortest(1.0 / v.margin) : ""),
                   0});
  const k::Isa before = k::current_isa();
  const auto nv = static_cast<std::int64_t>(variants.size());
  int rounds = 6;
  std::int64_t chunk = std::max<std::int64_t>(2000, steps / rounds);
  if (w.driving()) {
    const std::int64_t spc = w.params().steps_per_cycle();
    chunk = std::max<std::int64_t>(1, spc / nv);
    rounds = static_cast<int>(nv * std::max<std::int64_t>(1, steps / spc));
  }
  const auto n = static_cast<double>(w.particles().size());
  for (int r = 0; r < rounds; ++r)
    for (std::int64_t u = 0; u < nv; ++u) {
      const auto v = static_cast<std::size_t>((u + r) % nv);
      k::use_isa(variants[v].isa);
      w.set_tuning({.near_lists = variants[v].near,
                    .tiles = variants[v].tiles,
                    .near_margin = variants[v].margin > 0 ? variants[v].margin : margin});
      const auto t0 = Clock::now();
      if (variants[v].fused)
        run_batches(w, chunk);
      else
        for (std::int64_t i = 0; i < chunk; ++i) w.step();
      out[v].ns += seconds_since(t0) / (static_cast<double>(chunk) * rounds * n) * 1e9;
    }
  k::use_isa(before);
  w.set_tuning(tuned);
  return out;
}

// Peak resident memory of this process (bytes).
double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

// The bed in the state being measured, reached through the schedule: settled undriven; then, for the vibrated
// bed, driven to a steady state. The timings are bare step loops.
dem::World prepared_world(const pipeline::Resolved& r, const ThroughputOptions& o) {
  dem::World w(r.params, r.initial_particles());
  const double settle_s = o.settle_seconds >= 0 ? o.settle_seconds : (o.static_bed ? 1.5 : 0.5);
  pipeline::Timeline t;
  t.settle_steps = std::llround(settle_s / r.params.dt);
  t.drive = !o.static_bed;
  t.measure_start = t.measure_end = t.end = o.warmup_cycles * r.params.steps_per_cycle();
  pipeline::Schedule(w, t).run();
  return w;
}

// Two beds stepped in alternating rounds (chunk_a, chunk_b steps) so that the machine's drifts hit both
// alike: ns per particle-step of each over all rounds and of each one's fastest round (the estimate least
// touched by other work on a shared machine), and the spread of the rounds' ratios a/b.
struct Alternating {
  double a_ns = 0, b_ns = 0;
  double best_a_ns = INFINITY, best_b_ns = INFINITY;
  double ratio_lo = INFINITY, ratio_hi = 0;  // of single rounds
};

Alternating alternate(dem::World& a, std::int64_t chunk_a, dem::World& b, std::int64_t chunk_b, int rounds) {
  const double ps_a = static_cast<double>(chunk_a) * static_cast<double>(a.particles().size());
  const double ps_b = static_cast<double>(chunk_b) * static_cast<double>(b.particles().size());
  Alternating r;
  for (int k = 0; k < rounds; ++k) {
    auto t0 = Clock::now();
    run_batches(a, chunk_a);
    const double ns_a = seconds_since(t0) / ps_a * 1e9;
    t0 = Clock::now();
    run_batches(b, chunk_b);
    const double ns_b = seconds_since(t0) / ps_b * 1e9;
    r.a_ns += ns_a / rounds;
    r.b_ns += ns_b / rounds;
    r.best_a_ns = std::min(r.best_a_ns, ns_a);
    r.best_b_ns = std::min(r.best_b_ns, ns_b);
    r.ratio_lo = std::min(r.ratio_lo, ns_a / ns_b);
    r.ratio_hi = std::max(r.ratio_hi, ns_a / ns_b);
  }
  return r;
}

// This bed against the paper's (the default scene), alternating. A vibrated bed's cost follows the phase
// (contacts come with the impact), so each round of the wide bed is whole cycles, and the paper's bed,
// stepped as many particle-steps, covers a hundred times as many.
struct AgainstPaper {
  Alternating t;
  Index paper_particles = 0;
};

AgainstPaper against_paper(dem::World& w, const ThroughputOptions& o, std::int64_t steps) {
  const pipeline::Resolved r = pipeline::resolve(scene::default_scene({}));
  dem::World paper = prepared_world(r, o);
  const double n = static_cast<double>(w.particles().size()),
               np = static_cast<double>(paper.particles().size());
  const int rounds = 8;
  const std::int64_t chunk = whole_cycles(w, std::max<std::int64_t>(500, steps / rounds));
  const auto paper_chunk = static_cast<std::int64_t>(static_cast<double>(chunk) * n / np);
  return {alternate(w, chunk, paper, paper_chunk, rounds), paper.particles().size()};
}

// What friction costs per particle-step, two ways. `own`: this frictionless bed against the frictional one
// (contact.friction = o.friction: the disks rotate, contacts keep springs), each in its own steady state,
// alternating rounds of whole cycles (a: frictionless) — the frictional bed is denser, with more contacts.
// `same_state`: each round a frictionless copy of the frictional bed's state (at a cycle's start: the floor
// at −A and at rest in both) steps one cycle beside the frictional bed's next cycle, so the two paths meet
// the same bed and the ratio is the code's alone.
struct FrictionCost {
  Alternating own, same_state;
  double near_a = 0, near_b = 0;  // near pairs per particle at the end (the beds' density): this, frictional
};

dem::World frictionless_copy(const dem::World& f, const dem::WorldParams& frictionless) {
  const dem::Particles& p = f.particles();
  std::vector<dem::ParticleInit> init(static_cast<std::size_t>(p.size()));
  for (Index i = 0; i < p.size(); ++i) init[i] = {p.x[i], p.z[i], p.vx[i], p.vz[i], p.species[i]};
  dem::World g(frictionless, init);
  g.start_drive();
  return g;
}

FrictionCost friction_cost(dem::World& w, const ThroughputOptions& o, std::int64_t steps) {
  std::vector<std::string> sets = o.sets;
  sets.push_back("contact.friction=" + format_shortest(o.friction));
  const pipeline::Resolved r = pipeline::resolve(scene::default_scene(sets));
  dem::World f = prepared_world(r, o);
  if (f.params().dt != w.params().dt || f.particles().size() != w.particles().size())
    throw Error(
        "bench throughput --friction: the frictional bed's dt or size differs from this one (a "
        "contact.tangential_* ratio changed the step?): the costs per particle-step would not compare");
  const int rounds = 8;
  const std::int64_t chunk = whole_cycles(w, std::max<std::int64_t>(500, steps / rounds));
  FrictionCost fc;
  fc.own = alternate(w, chunk, f, chunk, rounds);
  const std::int64_t spc = whole_cycles(f, 1);
  for (int k = 0; k < rounds; ++k) {
    dem::World g = frictionless_copy(f, w.params());
    const Alternating one = alternate(g, spc, f, spc, 1);
    Alternating& s = fc.same_state;
    s.a_ns += one.a_ns / rounds;
    s.b_ns += one.b_ns / rounds;
    s.best_a_ns = std::min(s.best_a_ns, one.best_a_ns);
    s.best_b_ns = std::min(s.best_b_ns, one.best_b_ns);
    s.ratio_lo = std::min(s.ratio_lo, one.ratio_lo);
    s.ratio_hi = std::max(s.ratio_hi, one.ratio_hi);
  }
  fc.near_a = static_cast<double>(w.counters().near_pairs) / static_cast<double>(w.particles().size());
  fc.near_b = static_cast<double>(f.counters().near_pairs) / static_cast<double>(f.particles().size());
  return fc;
}

nlohmann::json friction_json(const ThroughputOptions& o, const FrictionCost& fc) {
  return {{"friction", o.friction},
          {"frictionless_ns_per_particle_step", fc.own.a_ns},
          {"frictional_ns_per_particle_step", fc.own.b_ns},
          {"ratio", fc.own.b_ns / fc.own.a_ns},
          {"ratio_of_best_rounds", fc.own.best_b_ns / fc.own.best_a_ns},
          {"near_pairs_per_particle_frictionless", fc.near_a},
          {"near_pairs_per_particle_frictional", fc.near_b},
          {"same_state_frictionless_ns_per_particle_step", fc.same_state.a_ns},
          {"same_state_frictional_ns_per_particle_step", fc.same_state.b_ns},
          {"same_state_ratio", fc.same_state.b_ns / fc.same_state.a_ns},
          {"same_state_ratio_of_best_rounds", fc.same_state.best_b_ns / fc.same_state.best_a_ns}};
}

// The optional comparisons' lines of the text report, each beside the bed's own figures.
void print_comparisons(const ThroughputOptions& o, const ObserverCost& oc, const AgainstPaper& ap,
                       const FrictionCost& fc, const std::vector<PathCost>& pc) {
  if (o.observers)
    std::printf(
        "  with every Fig 1–5 observer (%lld samples): %.2f ns vs %.2f ns bare, alternating → overhead "
        "%+.1f %%\n",
        static_cast<long long>(oc.samples), oc.observed_ns, oc.bare_ns,
        100.0 * (oc.observed_ns / oc.bare_ns - 1.0));
  if (o.against_paper)
    std::printf(
        "  against the paper's bed (%d particles), alternating: %.2f ns vs %.2f ns → %.2f×; fastest rounds "
        "%.2f vs %.2f ns → %.2f×; single rounds %.2f–%.2f×\n",
        static_cast<int>(ap.paper_particles), ap.t.a_ns, ap.t.b_ns, ap.t.a_ns / ap.t.b_ns, ap.t.best_a_ns,
        ap.t.best_b_ns, ap.t.best_a_ns / ap.t.best_b_ns, ap.t.ratio_lo, ap.t.ratio_hi);
  if (o.friction > 0) {
    const Alternating& b = fc.own;
    const Alternating& s = fc.same_state;
    std::printf(
        "  with friction μ = %g (rotation, tangential springs), alternating: %.2f ns vs %.2f ns "
        "frictionless → %.2f×; fastest rounds %.2f vs %.2f ns → %.2f× (%.2f vs %.2f near pairs per "
        "particle)\n",
        o.friction, b.b_ns, b.a_ns, b.b_ns / b.a_ns, b.best_b_ns, b.best_a_ns, b.best_b_ns / b.best_a_ns,
        fc.near_b, fc.near_a);
    std::printf(
        "    on the frictional bed's own state (a frictionless copy each cycle): %.2f ns vs %.2f ns → "
        "%.2f×; fastest rounds %.2f vs %.2f ns → %.2f×\n",
        s.b_ns, s.a_ns, s.b_ns / s.a_ns, s.best_b_ns, s.best_a_ns, s.best_b_ns / s.best_a_ns);
  }
  if (o.paths) {
    std::printf("  paths, alternating on the same bed:");
    for (const auto& c : pc) std::printf("  %s %.2f ns", c.name.c_str(), c.ns);
    std::printf("\n");
  }
}

}  // namespace

namespace {

void use_isa_named(const std::string& isa) {
  namespace k = dem::kernels;
  const k::Isa isas[] = {k::Isa::Baseline, k::Isa::Avx2, k::Isa::Avx512};
  const auto it =
      std::find_if(std::begin(isas), std::end(isas), [&](k::Isa i) { return isa == k::isa_name(i); });
  if (it == std::end(isas))
    throw Error("--isa " + isa + " is not a kernel path: use baseline, avx2 or avx512");
  if (!k::isa_supported(*it))
    throw Error("--isa " + isa + ": this CPU cannot run it (it runs up to " + k::isa_name(k::best_isa()) +
                ")");
  k::use_isa(*it);
}

// The steps to time: o.steps, or about o.seconds of wall time from a short stretch; whole cycles, since the
// vibrated bed's cost follows the phase (w is left at a cycle's start).
std::int64_t measured_steps(dem::World& w, const ThroughputOptions& o) {
  std::int64_t steps = o.steps;
  if (steps <= 0) {
    const auto t0 = Clock::now();
    run_batches(w, 2000);
    steps = std::max<std::int64_t>(2000, static_cast<std::int64_t>(o.seconds / (seconds_since(t0) / 2000)));
    run_batches(w, whole_cycles(w, 2000) - 2000);  // back at a cycle's start
  }
  return whole_cycles(w, steps);
}

// The bed's own figures over `steps` of bare stepping: its cost, its pairs and lists, tiling, memory, and the
// minimal kernel's baseline.
nlohmann::json bed_figures(dem::World& w, const scene::SceneDef& s, const ThroughputOptions& o,
                           std::int64_t steps) {
  namespace k = dem::kernels;
  const dem::WorldParams& prm = w.params();
  const auto n = static_cast<double>(w.particles().size());
  const std::int64_t builds0 = w.neighbors().builds();
  const dem::WorldCounters c0 = w.counters();
  const auto t0 = Clock::now();
  run_batches(w, steps);
  const double el = seconds_since(t0);
  const dem::WorldCounters c = w.counters();
  const auto st = static_cast<double>(steps);
  // Tiled, each tile's segment of the near list is remade on its own bound: steps per remake, on average.
  const double segment_every =
      static_cast<double>(c.segment_steps - c0.segment_steps) /
      static_cast<double>(std::max<std::int64_t>(1, c.segment_refreshes - c0.segment_refreshes));
  const double ns = el / (st * n) * 1e9;
  const double base = baseline_ns(w, std::min<std::int64_t>(steps, 20000));
  const double pairs =
      static_cast<double>(w.neighbors().small_pairs().size() + w.neighbors().large_pairs().size()) / n;
  return {{"benchmark", o.static_bed ? "throughput_static" : "throughput_vibrated"},
          {"ns_per_particle_step", ns},
          {"sim_seconds_per_wall_second", st * prm.dt / el},
          {"particles", w.particles().size()},
          {"steps", steps},
          {"dt", prm.dt},
          {"tc_over_dt", prm.pair[0].contact_time / prm.dt},
          {"contacts_per_particle", static_cast<double>(contacts(w)) / n},
          {"list_pairs_per_particle", pairs},
          {"steps_per_rebuild",
           st / static_cast<double>(std::max<std::int64_t>(1, w.neighbors().builds() - builds0))},
          {"skin_host_diameters", s.skin_value()},
          {"near_pairs_per_particle", static_cast<double>(w.counters().near_pairs) / n},
          {"tiled_step_fraction", static_cast<double>(c.tiled_steps - c0.tiled_steps) / st},
          {"tiled_redone_fraction", static_cast<double>(c.tiled_redone - c0.tiled_redone) / st},
          {"steps_per_near_segment_refresh", segment_every},
          {"steps_per_near_refresh",
           st / static_cast<double>(std::max<std::int64_t>(1, c.near_refreshes - c0.near_refreshes))},
          {"kernel_path", k::isa_name(k::current_isa())},
          {"world_bytes_per_particle", static_cast<double>(w.bytes()) / n},
          {"peak_rss_bytes_per_particle", peak_rss_bytes() / n},
          {"baseline_ns_per_particle_step", base},
          {"ratio_to_baseline", ns / base}};
}

// The text report of bed_figures.
void print_bed(const nlohmann::json& j, const ThroughputOptions& o) {
  auto d = [&](const char* key) { return j[key].get<double>(); };
  std::printf("bench throughput (%s bed, %g particles, dt = %.4g s = t_c/%.1f, one thread, CPU time)\n",
              o.static_bed ? "static" : "vibrated", d("particles"), d("dt"), d("tc_over_dt"));
  std::printf("  %.2f ns per particle-step, %.3f simulated s per wall s (%lld steps)\n",
              d("ns_per_particle_step"), d("sim_seconds_per_wall_second"),
              static_cast<long long>(j["steps"].get<std::int64_t>()));
  std::printf(
      "  %.3f contacts, %.2f list pairs and %.2f near pairs per particle; skin %g d, "
      "one rebuild every %.0f steps, one near refresh every %.1f\n",
      d("contacts_per_particle"), d("list_pairs_per_particle"), d("near_pairs_per_particle"),
      d("skin_host_diameters"), d("steps_per_rebuild"), d("steps_per_near_refresh"));
  if (d("tiled_step_fraction") > 0)
    std::printf(
        "  %.1f %% of steps tiled, %.2f %% redone staged (a rebuild found by the sweep); each tile's "
        "segment "
        "of the near list remade every %.1f steps\n",
        100.0 * d("tiled_step_fraction"), 100.0 * d("tiled_redone_fraction"),
        d("steps_per_near_segment_refresh"));
  std::printf(
      "  kernel path %s; memory %.0f bytes per particle in the World, process peak RSS / particles %.0f "
      "bytes\n",
      j["kernel_path"].get<std::string>().c_str(), d("world_bytes_per_particle"),
      d("peak_rss_bytes_per_particle"));
  std::printf("  baseline (minimal fused kernel, fixed pair list): %.2f ns → ratio %.2f\n",
              d("baseline_ns_per_particle_step"), d("ratio_to_baseline"));
}

nlohmann::json observers_json(const ObserverCost& oc) {
  return {{"bare_ns_per_particle_step", oc.bare_ns},
          {"observed_ns_per_particle_step", oc.observed_ns},
          {"overhead", oc.observed_ns / oc.bare_ns - 1.0},
          {"samples", oc.samples},
          {"observers",
           "lab, single-intruder, two-intruder maps + MD force, tracks; ledger and "
           "intruder impulse on"}};
}

nlohmann::json against_paper_json(const AgainstPaper& ap) {
  const Alternating& t = ap.t;
  return {{"ns_per_particle_step", t.a_ns},
          {"paper_ns_per_particle_step", t.b_ns},
          {"paper_particles", ap.paper_particles},
          {"ratio", t.a_ns / t.b_ns},
          {"best_round_ns_per_particle_step", t.best_a_ns},
          {"best_round_paper_ns_per_particle_step", t.best_b_ns},
          {"ratio_of_best_rounds", t.best_a_ns / t.best_b_ns},
          {"round_ratio_min", t.ratio_lo},
          {"round_ratio_max", t.ratio_hi}};
}

}  // namespace

int bench_throughput(const ThroughputOptions& o) {
  if (!o.isa.empty()) use_isa_named(o.isa);
  scene::SceneDef s = scene::default_scene(o.sets);
  const pipeline::Resolved r = pipeline::resolve(s);
  dem::World w = prepared_world(r, o);
  const std::int64_t steps = measured_steps(w, o);
  nlohmann::json j = bed_figures(w, s, o, steps);
  ObserverCost oc;
  if (o.observers) {
    oc = observer_cost(w, s, steps);
    j["observers"] = observers_json(oc);
  }
  AgainstPaper ap;
  if (o.against_paper) {
    ap = against_paper(w, o, steps);
    j["against_paper"] = against_paper_json(ap);
  }
  FrictionCost fc;
  if (o.friction > 0) {
    fc = friction_cost(w, o, steps);
    j["friction"] = friction_json(o, fc);
  }
  std::vector<PathCost> pc;
  if (o.paths) {
    pc = path_costs(w, steps);
    for (const auto& c : pc) j["paths"][c.name] = c.ns;
  }
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    print_bed(j, o);
    print_comparisons(o, oc, ap, fc, pc);
  }
  return 0;
}

}  // namespace vb::bench

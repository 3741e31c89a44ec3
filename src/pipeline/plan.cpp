// The plan: outputs → checks → jobs (trajectories and what rides on them, the reference, the analysis, the
// figures, the exports) → cost.
#include "pipeline/plan.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/format.hpp"
#include "core/hash.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/plan_outputs.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/statistics_curve.hpp"
#include "pipeline/stats_io.hpp"
#include "render/figure.hpp"
#include "render/movie_frame.hpp"
#include "scene/keys.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

namespace vb::pipeline {
namespace {

// PHYSICS.md §6: the ~5 % halo reaches a signal-to-noise of about 6 at 200 simulated seconds; the error falls
// as 1/√T (block averages over cycles longer than the correlation time). The fallback when no measured curve
// (assets/accuracy/statistics.json, from `vibrobed bench accuracy`) is found.
constexpr double kHaloDepth = 0.05, kHaloSnrAt200 = 6, kHaloSeconds = 200;
std::string hex16(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

// σ(T) = σ₁/√T for the halo depth and, when measured, the force at 3–4 D, with where they come from.
struct ErrorModel {
  double halo_sigma1 = kHaloDepth / kHaloSnrAt200 * std::sqrt(kHaloSeconds);  // √s
  std::optional<double> force_sigma1;                                         // W_I √s
  std::string source;
  std::vector<std::string> notes;
};

ErrorModel error_model(const scene::SceneDef& s, const PlanOptions& o) {
  ErrorModel m;
  const std::optional<std::string> path =
      o.statistics_data ? (o.statistics_data->empty() ? std::nullopt : o.statistics_data)
                        : find_statistics_data();
  const std::string constants = "PHYSICS.md §6 constants (a ~5 % halo at signal-to-noise 6 after 200 s)";
  if (!path) {
    m.source = constants +
               "; no measured curve found (assets/accuracy/statistics.json, written by `vibrobed bench "
               "accuracy --only stats --write-plan-data FILE`)";
    return m;
  }
  const StatisticsData d = read_statistics_data(*path);
  if (d.halo_sigma1)
    m.halo_sigma1 = *d.halo_sigma1;
  else
    m.notes.push_back(*path + " has no halo-depth curve: the halo estimate uses the " + constants);
  m.force_sigma1 = d.force_sigma1;
  std::ostringstream src;
  src << "measured curve " << *path << " (" << d.hosts << " hosts, " << d.width << " m, " << d.integrator
      << " at t_c/dt = " << d.tc_over_dt;
  if (d.halo_max_seconds > 0 || d.force_max_seconds > 0) {
    if (d.halo_sigma1 && d.halo_max_seconds > 0)
      src << "; halo up to " << std::llround(d.halo_max_seconds) << " s";
    if (d.force_sigma1 && d.force_max_seconds > 0)
      src << "; force up to " << std::llround(d.force_max_seconds) << " s";
  } else {
    src << ", up to " << std::llround(d.max_seconds) << " s";
  }
  src << (d.measured.empty() ? "" : "; " + d.measured) << ")";
  m.source = src.str();
  std::string diff;
  auto differ = [&](const char* key, double scene_v, double data_v) {
    if (data_v != 0 && std::fabs(scene_v - data_v) > 1e-9 * std::fabs(data_v)) {
      std::ostringstream t;
      t << (diff.empty() ? "" : ", ") << key << " " << scene_v << " vs " << data_v;
      diff += t.str();
    }
  };
  differ("bed.hosts", s.host_count(), d.hosts);
  differ("bed.width", s.width, d.width);
  differ("intruders.diameter", s.intruder_diameter, d.intruder_diameter);
  differ("drive.gamma", s.gamma, d.gamma);
  differ("drive.frequency", s.frequency, d.frequency);
  differ("contact.restitution (host–host)", s.restitution_of(scene::PairType::HostHost), d.restitution);
  differ("contact.restitution (host–intruder)", s.restitution_of(scene::PairType::HostIntruder),
         d.restitution_host_intruder);
  differ("run.tc_over_dt", s.tc_over_dt, d.tc_over_dt);
  if (!d.integrator.empty() && s.integrator != d.integrator)
    diff += (diff.empty() ? "" : ", ") + std::string("run.integrator");
  if (!diff.empty())
    m.notes.push_back("the curve was measured on another bed (" + diff +
                      "): the estimate only carries its 1/√T scaling over to this scene");
  if (s.intruder_count() == 2 && m.force_sigma1) {
    const std::string share = format_decimals(d.force_bin_share, 2);
    m.notes.push_back("the force curve's intruders (started 3.5 D apart) spent " + share +
                      " of the time at 3–4 D; a run whose intruders spend a share f there has errors × √(" +
                      share + " / f)");
  }
  return m;
}

// A run folder's trajectory is done when its summary has the cycles (and, where needed, the statistics).
struct FolderState {
  std::int64_t cycles = 0, steps = 0;
  bool complete = false, stats = false, checkpoint = false;
  std::string physics_hash;  // hex, "" when unknown
};
FolderState folder_state(const std::string& dir) {
  FolderState f;
  const nlohmann::json j = read_json(dir + "/summary.json");
  if (j.is_object()) {
    f.cycles = j.value("measured_cycles", std::int64_t{0});
    f.steps = j.value("steps", std::int64_t{0});
    f.complete = j.value("complete", false);
    f.stats = j.contains("stats");
    f.physics_hash = j.value("physics_hash", std::string());
  }
  f.checkpoint = io::file_exists(dir + "/checkpoint/state.ckpt");
  return f;
}

}  // namespace

nlohmann::json read_json(const std::string& path) {
  if (!io::file_exists(path)) return nlohmann::json();
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

std::int64_t sample_stride(double rate, double frequency, std::int64_t steps_per_cycle,
                           const std::string& what) {
  const double per_cycle = rate / frequency;
  const auto pc = static_cast<std::int64_t>(std::llround(per_cycle));
  if (pc < 1 || std::fabs(per_cycle - static_cast<double>(pc)) > 1e-9 || steps_per_cycle % pc != 0)
    throw Error(what + " = " + format_number(rate, 6) + " samples/s is " + format_number(per_cycle, 6) +
                " per cycle, which must be a whole number dividing the " + std::to_string(steps_per_cycle) +
                " steps per cycle (e.g. " + format_number(20 * frequency, 6) +
                " per second, one per phase slice, or " + format_number(frequency, 6) + ", one per cycle)");
  return steps_per_cycle / pc;
}

scene::SceneDef fit_blocks_to_length(const scene::SceneDef& s, std::string* note) {
  scene::SceneDef r = s;
  if (s.stats_block_cycles * 2 > s.cycles && s.cycles >= 2) {
    r.stats_block_cycles = std::max<std::int64_t>(1, s.cycles / 10);
    if (!r.stats_block_cycles_asked) r.stats_block_cycles_asked = s.stats_block_cycles;
    if (note)
      *note = "stats.block_cycles " + std::to_string(s.stats_block_cycles) + " → " +
              std::to_string(r.stats_block_cycles) + ": the run (" + std::to_string(s.cycles) +
              " cycles) is shorter than two blocks (for this run only: its scene.toml keeps " +
              std::to_string(r.stats_block_cycles_asked) + "; extending it keeps its blocks)\n";
  }
  return r;
}

std::int64_t measured_cycles_in(const std::string& dir) {
  return folder_state(dir).cycles;
}

scene::SceneDef reference_scene(const scene::SceneDef& s) {
  scene::SceneDef r = s;
  r.name = "reference";
  r.intruders = 0;
  r.intruder_positions.clear();
  r.stats_enabled = true;
  r.stats_reference.clear();
  r.outputs = {};
  return r;
}

ReferencePlan reference_plan(const scene::SceneDef& s, const std::string& root) {
  const scene::SceneDef r = reference_scene(s);
  const stats::Config rc = stats_config(r, scene::make_world_params(r));
  // Exactly what determines the reference's fields: the host bed's physics, the seed and the grid (not the
  // intruders, so the scenes of Figs 1, 2 and 5 share one).
  std::ostringstream key;
  key << bed_physics(scene::physics_toml(r)) << "seed=" << r.seed << " pixel=" << rc.pixel << " nz=" << rc.nz
      << " block=" << rc.block_cycles;
  const std::string text = key.str();
  ReferencePlan rp;
  rp.hash = hex16(hash_bytes(text.data(), text.size()));
  rp.dir = root + "/.cache/reference/" + rp.hash;
  rp.cycles = s.cycles;
  rp.cached_cycles = measured_cycles_in(rp.dir);
  return rp;
}

namespace {

void check_target_error(const PlanOptions& o) {
  if (o.target_error && (!(*o.target_error > 0) || !std::isfinite(*o.target_error)))
    throw Error(
        "--target-error must be a positive standard error, e.g. 0.005 (halo depth) or 0.01 (force, W_I)");
}

// The scene the primary trajectory runs, and p.stats: statistics on exactly when some output needs fields (a
// scene without output sections runs as written: statistics when [stats] says so).
scene::SceneDef run_scene(const scene::SceneDef& s, const PlanOptions& o, Plan& p) {
  const auto& out = s.outputs;
  const bool field_export =
      std::any_of(out.exports.begin(), out.exports.end(), [](const auto& e) { return !e.snapshots(); });
  const bool folder_underlay = !o.underlay_fields.empty();
  const bool need_stats =
      !out.figures.empty() || field_export ||
      (!folder_underlay &&
       std::any_of(out.movies.begin(), out.movies.end(), [](const auto& m) { return !m.underlay.empty(); }));
  p.stats = out.empty() ? s.stats_enabled : need_stats;
  scene::SceneDef run = s;
  run.stats_enabled = p.stats;
  if (!out.empty()) run.stats_reference.clear();  // the plan's reference serves the analysis
  return run;
}

// Each [[figure]], [[movie]] and [[export]] made into its job, then the refusals that look at all of them.
OutputNeeds plan_outputs(const OutputContext& x, Plan& p) {
  OutputNeeds needs;
  plan_figures(x, p, needs);
  plan_movies(x, p, needs);
  plan_exports(x, p, needs);
  refuse_output_collisions(p);
  refuse_short_disk(p, x.dir, x.scene.host_count() + x.scene.intruder_count());
  return needs;
}

// What the statistics observe and switch on, and the settings no output needs (said in p.unused, not
// refused).
void plan_measurement(const OutputContext& x, const OutputNeeds& needs, Plan& p) {
  const scene::SceneDef& s = x.scene;
  const int k = x.intruders;
  if (!s.outputs.empty() && !p.stats && s.stats_enabled)
    p.unused.push_back("stats.enabled = true: no output needs statistics (they are not accumulated)");
  if (!needs.reference && !s.stats_reference.empty())
    p.unused.push_back("stats.reference = '" + s.stats_reference + "': no output needs a Δ field");
  if (!p.stats) return;
  p.observers.push_back(k == 0 ? "lab" : k == 1 ? "single" : k == 2 ? "pair" : "clusters");
  p.effects.push_back("ledger");
  if (k == 2) p.effects.push_back("intruder_impulse");
  if (k == 2 && !needs.impulse)
    p.unused.push_back(
        "intruder_impulse: the pair observer logs it for force_md, but no output draws a force");
  if (needs.reference) p.observers.push_back("lab (reference run)");
  p.memory_bytes = x.stats->peak_bytes();
  p.analysis = !s.outputs.empty();
}

// A run folder is only continued with the physics that made its run.
void refuse_other_physics(const std::string& dir, const FolderState& fs, const Resolved& r) {
  if (fs.physics_hash.empty() || fs.physics_hash == hex64(r.physics_hash)) return;
  std::string d;
  if (io::file_exists(dir + "/scene.toml"))
    d = scene::physics_difference(scene::physics_toml(scene::load_scene_file(dir + "/scene.toml")),
                                  r.physics_toml);
  throw Error(dir + " holds a run of other physics" + (d.empty() ? "" : " (" + d + ")") +
              ": choose another --out for this scene");
}

// The primary trajectory: the statistics' window, run on to the last output riding on it (a final-statistics
// movie rides on a pass). Without statistics it measures (ledger, summary.json) exactly the outputs' window:
// `run` gets those cycles. Skipped when its folder holds it finished, resumed from its checkpoint.
TrajectoryJob primary_trajectory(const OutputContext& x, const Plan& p, scene::SceneDef& run) {
  std::int64_t rides_to = 0;
  for (const auto& m : p.movies)
    if (m.underlay != UnderlaySource::final_stats) rides_to = std::max(rides_to, m.to);
  for (const auto& e : p.snapshots) rides_to = std::max(rides_to, e.to);
  if (!p.stats && !x.scene.outputs.empty()) {
    std::int64_t to = rides_to;
    for (const auto& m : p.movies) to = std::max(to, m.to);
    const std::int64_t spc = x.steps_per_cycle;
    run.cycles = std::max<std::int64_t>(0, (to - x.measure_start + spc - 1) / spc);
  }
  TrajectoryJob primary;
  primary.kind = TrajectoryJob::Kind::primary;
  primary.dir = x.dir;
  primary.scene = resolve(run);
  primary.end = std::max(primary.scene.timeline().measure_end, rides_to);
  const FolderState fs = folder_state(x.dir);
  refuse_other_physics(x.dir, fs, primary.scene);
  primary.skip = fs.complete && fs.cycles >= run.cycles && (!p.stats || fs.stats);
  primary.resume = !primary.skip && fs.checkpoint;
  if (fs.complete && fs.cycles >= run.cycles && p.stats && !fs.stats)
    throw Error(x.dir +
                " holds a finished run without statistics, and this scene's outputs need them: choose "
                "another --out");
  return primary;
}

// The movies and snapshot exports still missing ride on the primary trajectory when it runs now, else on a
// pass, as every final-statistics movie does; returns the pass (its scene made by plan_pass).
TrajectoryJob assign_riders(const Plan& p, TrajectoryJob& primary, bool need_ref) {
  TrajectoryJob pass;
  pass.kind = TrajectoryJob::Kind::pass;
  for (std::size_t i = 0; i < p.movies.size(); ++i) {
    const MovieJob& m = p.movies[i];
    if (m.complete()) continue;
    if (m.underlay == UnderlaySource::final_stats) {
      pass.movies.push_back(static_cast<int>(i));
      pass.needs_analysis = true;
    } else if (!primary.skip) {
      primary.movies.push_back(static_cast<int>(i));
      if (m.underlay == UnderlaySource::running_stats) primary.needs_reference |= need_ref;
    } else {
      pass.movies.push_back(static_cast<int>(i));
      if (m.underlay == UnderlaySource::running_stats) pass.needs_reference |= need_ref;
    }
  }
  for (std::size_t i = 0; i < p.snapshots.size(); ++i) {
    if (p.snapshots[i].done) continue;
    (primary.skip ? pass.snapshots : primary.snapshots).push_back(static_cast<int>(i));
  }
  return pass;
}

// What the primary trajectory is for, as the plan shows it.
std::string primary_what(const Plan& p, const TrajectoryJob& primary, bool outputs) {
  std::vector<std::string> rider_kinds;
  if (!primary.movies.empty()) rider_kinds.push_back("movie");
  if (!primary.snapshots.empty()) rider_kinds.push_back("snapshots");
  const std::string what = p.stats ? "statistics" : !outputs ? "run" : format_list(rider_kinds);
  return what == "none" ? "run" : what;
}

// The no-intruder run the Δ outputs are measured against (p.reference: its cache entry).
TrajectoryJob reference_trajectory(const scene::SceneDef& run, const std::string& root, Plan& p) {
  ReferencePlan rp = reference_plan(run, root);
  TrajectoryJob r;
  r.kind = TrajectoryJob::Kind::reference;
  r.what = "reference";
  r.dir = rp.dir;
  scene::SceneDef rs = reference_scene(run);
  rs.cycles = rp.cycles;
  r.scene = resolve(rs);
  r.end = r.scene.timeline().measure_end;
  r.skip = rp.cached();
  r.resume = !r.skip && io::file_exists(rp.dir + "/checkpoint/state.ckpt");
  p.reference = rp;
  return r;
}

// The pass's scene and length: the run re-simulated to the last of its outputs, measuring only for a running
// underlay.
void plan_pass(const Plan& p, const scene::SceneDef& run, TrajectoryJob& pass) {
  bool running = false;
  for (int i : pass.movies) running |= p.movies[i].underlay == UnderlaySource::running_stats;
  std::int64_t to = 0;
  for (int i : pass.movies) to = std::max(to, p.movies[i].to);
  for (int i : pass.snapshots) to = std::max(to, p.snapshots[i].to);
  scene::SceneDef ps = run;
  // A running underlay is reproduced only by the same accumulation: the pass then measures as the run did.
  ps.stats_enabled = running;
  if (!running) ps.cycles = 0;
  pass.scene = resolve(ps);
  pass.end = std::max(to, pass.scene.timeline().measure_end);
  pass.what = std::string(pass.needs_analysis ? "movie pass (final statistics)" : "re-simulation") + ": " +
              (pass.movies.empty() ? "" : "movie") +
              (!pass.movies.empty() && !pass.snapshots.empty() ? ", " : "") +
              (pass.snapshots.empty() ? "" : "snapshots") +
              (pass.needs_analysis ? "" : " (the run in " + p.dir + " is done; what rides on it is missing)");
}

// Cost: steps left of each trajectory, priced at the throughput and the machine's load.
void price_plan(Plan& p, const PlanOptions& o) {
  p.throughput = o.throughput.value_or(Throughput{});
  p.load = o.load;
  p.cores = o.cores > 0 ? o.cores : machine_cores();
  const bool ref_runs = p.reference && !p.trajectories[1].skip;
  p.parallel = ref_runs && !p.trajectories[0].skip;
  for (TrajectoryJob& t : p.trajectories) {
    t.particles = t.scene.scene.host_count() + t.scene.scene.intruder_count();
    const std::int64_t total = t.scene.timeline(t.end).settle_steps + t.end;
    if (t.resume) t.steps_done = folder_state(t.dir).steps;
    t.steps = t.skip ? 0 : std::max<std::int64_t>(0, total - t.steps_done);
    t.particle_steps = static_cast<double>(t.steps) * t.particles;
    p.steps += t.steps;
  }
  price_trajectories(p, ref_runs);
}

// Simulated seconds for a standard error `target` of a quantity whose error is sigma1/√T.
double seconds_for_target(double sigma1, double target) {
  const double t = std::pow(sigma1 / target, 2);
  // In floating point before anything converts it: a target past run.seconds' range is not a run.
  if (!(t <= scene::kMaxRunSeconds))
    throw Error(
        "--target-error " + format_number(target, 4) + " would take " +
        (std::isfinite(t) ? format_number(t, 3) + " s of simulated time, more" : "more simulated time") +
        " than run.seconds allows (" + format_number(scene::kMaxRunSeconds, 3) + " s, where the error is " +
        format_number(sigma1 / std::sqrt(scene::kMaxRunSeconds), 3) + "): ask for a larger error");
  return t;
}

// The expected standard errors of what the run measures, where they come from, and the simulated time
// --target-error asks for.
void plan_errors(Plan& p, const scene::SceneDef& s, const PlanOptions& o) {
  const int k = s.intruder_count();
  p.measured_seconds = p.stats ? static_cast<double>(s.cycles) / s.frequency : 0;
  if (o.target_error && !p.stats)
    throw Error(
        "--target-error needs statistics: this scene measures nothing (add a [[figure]] or "
        "[stats] enabled = true)");
  if (!p.stats || !(k > 0 || o.target_error)) return;
  const ErrorModel m = error_model(s, o);
  p.error_source = m.source;
  p.error_notes = m.notes;
  if (s.has_friction()) {
    const Throughput t = o.throughput.value_or(Throughput{});
    p.error_notes.push_back("friction (contact.friction): the steps are priced at " +
                            format_number(t.friction_factor, 3) +
                            "× the frictionless rate (μ = " + format_number(Throughput::kFrictionMu, 2) +
                            " on the default bed, " + t.friction_source +
                            "), and the errors from the frictionless bed's curves: a first guess until a "
                            "frictional curve is measured");
  }
  // A held pair measures at its separation all the time: the free pair's curve (time shared among the bins)
  // does not price its force.
  const bool held = s.held_separation.has_value();
  if (held)
    p.error_notes.push_back(
        "a held pair (intruders.held_separation): the force's error is not priced from the free pair's "
        "curve (its share of time at a separation does not carry over: the second campaign's held pairs "
        "at 3.5 D had 2.4 times the error that share predicts; docs/RESULTS.md, the held pairs)");
  if (k > 0 && p.measured_seconds > 0) {
    p.halo_depth_error = m.halo_sigma1 / std::sqrt(p.measured_seconds);
    if (k == 2 && m.force_sigma1 && !held) p.force_error = *m.force_sigma1 / std::sqrt(p.measured_seconds);
  }
  // With two intruders the force is what the run is for; without its curve the halo's stands in (the time
  // then divides by the separation bin's share).
  const bool force = k == 2 && m.force_sigma1 && !held;
  p.target_quantity = force ? kForceQuantity : kHaloQuantity;
  if (o.target_error)
    p.seconds_for_target = seconds_for_target(force ? *m.force_sigma1 : m.halo_sigma1, *o.target_error);
}

}  // namespace

Plan make_plan(const scene::SceneDef& s, const std::string& dir, const PlanOptions& o) {
  check_target_error(o);
  Plan p;
  p.scene = s.name;
  p.dir = dir;
  const dem::WorldParams prm = scene::make_world_params(s);
  const std::int64_t spc = prm.steps_per_cycle();
  scene::SceneDef run = run_scene(s, o, p);
  std::optional<stats::Config> cfg;
  if (p.stats) cfg = stats_config(run, prm);
  const OutputContext x{
      s, dir, o, s.intruder_count(), cfg ? &*cfg : nullptr, prm, spc, s.settle_cycles * spc};
  const OutputNeeds needs = plan_outputs(x, p);
  plan_measurement(x, needs, p);

  TrajectoryJob primary = primary_trajectory(x, p, run);
  TrajectoryJob pass = assign_riders(p, primary, needs.reference);
  primary.what = primary_what(p, primary, !s.outputs.empty());
  p.trajectories.push_back(primary);
  if (needs.reference) p.trajectories.push_back(reference_trajectory(run, o.root, p));
  if (!pass.movies.empty() || !pass.snapshots.empty()) {
    plan_pass(p, run, pass);
    p.trajectories.push_back(pass);
  }

  price_plan(p, o);
  plan_errors(p, s, o);
  return p;
}

}  // namespace vb::pipeline

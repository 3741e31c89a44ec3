// The plan: outputs → fields → observers, reference runs, effects, renders and cost.
#include "app/plan.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/analyze.hpp"
#include "app/runner.hpp"
#include "app/statistics_curve.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

namespace vb::app {
namespace {

// PHYSICS.md §6: the ~5 % halo reaches a signal-to-noise of about 6 at 200 simulated seconds; the error falls
// as 1/√T (block averages over cycles longer than the correlation time). The fallback when no measured curve
// (assets/accuracy/statistics.json, from `vibrobed bench accuracy`) is found.
constexpr double kHaloDepth = 0.05, kHaloSnrAt200 = 6, kHaloSeconds = 200;
// A movie frame as PNG: disks on a flat background compress to about 0.25 bytes per pixel (the demo's
// 960×540 frames: 119 MB for 900).
constexpr double kPngBytesPerPixel = 0.25;

std::string hex16(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

// The no-intruder bed a Δ output is measured against: the scene without intruders, statistics on.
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

std::int64_t run_steps(const scene::SceneDef& s, const dem::WorldParams& p, std::int64_t cycles) {
  return std::llround(s.settle_seconds / p.dt) + (s.settle_cycles + cycles) * p.steps_per_cycle();
}

// ns per particle-step of this machine on the paper's driven bed, cached in ROOT/.cache/throughput.json per
// host name so that only the first plan measures.
std::pair<double, std::string> throughput(const std::string& root, bool measure) {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::string path = root + "/.cache/throughput.json";
  if (io::file_exists(path)) {
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.value("host", "") == host && j.contains("ns_per_particle_step"))
      return {j["ns_per_particle_step"].get<double>(), "measured " + j.value("date", std::string("earlier"))};
  }
  if (!measure) return {8.0, "assumed (PERFORMANCE.md: 7–10 ns; nothing measured yet)"};
  const scene::SceneDef s = scene::default_scene();
  const dem::WorldParams p = scene::make_world_params(s);
  dem::World w(p, scene::initial_particles(s, p));
  // Past the fall of the generated bed (rebuild after rebuild) into the driven state the runs spend their
  // time in.
  const std::int64_t settle = std::llround(0.3 / p.dt);
  while (w.step_count() < settle) w.step();
  w.start_drive();
  while (w.drive_step() < 10 * p.steps_per_cycle()) w.step();
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::int64_t n = 0;
  while (std::chrono::duration<double>(Clock::now() - t0).count() < 1.5) {
    for (int i = 0; i < 1000; ++i) w.step();
    n += 1000;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double ns = 1e9 * wall / (static_cast<double>(n) * (s.hosts + s.intruders));
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  io::make_dirs(root + "/.cache");
  io::write_file_atomic(path, nlohmann::json{{"host", host},
                                             {"ns_per_particle_step", ns},
                                             {"date", date},
                                             {"steps", n},
                                             {"bed", "default scene, driven"}}
                                      .dump(2) +
                                  "\n");
  return {ns, "measured now"};
}

std::string human_bytes(double b) {
  char t[32];
  if (b >= 1e9)
    std::snprintf(t, sizeof t, "%.1f GB", b / 1e9);
  else if (b >= 1e6)
    std::snprintf(t, sizeof t, "%.1f MB", b / 1e6);
  else
    std::snprintf(t, sizeof t, "%.0f kB", b / 1e3);
  return t;
}

std::string human_seconds(double s) {
  char t[32];
  if (s >= 86400)
    std::snprintf(t, sizeof t, "%.1f d", s / 86400);
  else if (s >= 3600)
    std::snprintf(t, sizeof t, "%.1f h", s / 3600);
  else if (s >= 60)
    std::snprintf(t, sizeof t, "%.1f min", s / 60);
  else
    std::snprintf(t, sizeof t, "%.0f s", s);
  return t;
}

// σ(T) = σ₁/√T for the halo depth and, when measured, the force at 3–4 D, with where they come from.
struct ErrorModel {
  double halo_sigma1 = kHaloDepth / kHaloSnrAt200 * std::sqrt(kHaloSeconds);  // √s
  std::optional<double> force_sigma1;                                        // W_I √s
  std::string source;
  std::vector<std::string> notes;
};

ErrorModel error_model(const scene::SceneDef& s, const PlanOptions& o) {
  ErrorModel m;
  const std::optional<std::string> path =
      o.statistics_data ? (o.statistics_data->empty() ? std::nullopt : o.statistics_data) : find_statistics_data();
  const std::string constants = "PHYSICS.md §6 constants (a ~5 % halo at signal-to-noise 6 after 200 s)";
  if (!path) {
    m.source = constants + "; no measured curve found (assets/accuracy/statistics.json, written by `vibrobed bench "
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
    if (d.halo_sigma1 && d.halo_max_seconds > 0) src << "; halo up to " << std::llround(d.halo_max_seconds) << " s";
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
  if (!d.integrator.empty() && s.integrator != d.integrator) diff += (diff.empty() ? "" : ", ") + std::string("run.integrator");
  if (!diff.empty())
    m.notes.push_back("the curve was measured on another bed (" + diff +
                      "): the estimate only carries its 1/√T scaling over to this scene");
  if (s.intruder_count() == 2 && m.force_sigma1) {
    char t[200];
    std::snprintf(t, sizeof t,
                  "the force curve's intruders (started 3.5 D apart) spent %.2f of the time at 3–4 D; a run whose "
                  "intruders spend a share f there has errors × √(%.2f / f)",
                  d.force_bin_share, d.force_bin_share);
    m.notes.push_back(t);
  }
  return m;
}

}  // namespace

scene::SceneDef fit_blocks_to_length(const scene::SceneDef& s, std::string* note) {
  scene::SceneDef r = s;
  if (s.stats_block_cycles * 2 > s.cycles && s.cycles >= 2) {
    r.stats_block_cycles = std::max<std::int64_t>(1, s.cycles / 10);
    if (note)
      *note = "stats.block_cycles " + std::to_string(s.stats_block_cycles) + " → " +
              std::to_string(r.stats_block_cycles) + ": the run (" + std::to_string(s.cycles) +
              " cycles) is shorter than two blocks\n";
  }
  return r;
}

FieldNeed field_need(const std::string& field) {
  if (field == "force" || field.rfind("force_md", 0) == 0) return {2, false, true};
  if (field.rfind("force_eos", 0) == 0) return {2, false, false};
  std::string f = field;
  const bool delta = !f.empty() && f[0] == 'd';
  if (delta) f = f.substr(1);
  if (f.size() < 2 || (f[0] != 'n' && f[0] != 'k' && f[0] != 'p') ||
      !std::isdigit(static_cast<unsigned char>(f[1])))
    return {};
  const int k = f[1] - '0';
  if (k > 2) return {};
  // n0, k0, p0 are the reference itself when the scene has intruders.
  return {k, delta || k == 0, false};
}

std::int64_t measured_cycles_in(const std::string& dir) {
  const std::string path = dir + "/summary.json";
  if (!io::file_exists(path)) return 0;
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("measured_cycles") ? j["measured_cycles"].get<std::int64_t>() : 0;
}

Plan make_plan(const scene::SceneDef& s, const std::string& dir, const PlanOptions& o) {
  if (o.target_error && (!(*o.target_error > 0) || !std::isfinite(*o.target_error)))
    throw Error("--target-error must be a positive standard error, e.g. 0.005 (halo depth) or 0.01 (force, W_I)");
  Plan p;
  p.scene = s.name;
  p.dir = dir;
  const int k = s.intruder_count();
  const char* observer = k == 0 ? "lab" : k == 1 ? "single" : k == 2 ? "pair" : "clusters";
  bool need_ref = false, need_impulse = false;
  for (std::size_t i = 0; i < s.outputs.figures.size(); ++i) {
    const auto& f = s.outputs.figures[i];
    const FieldNeed n = field_need(f.field);
    const std::string where = "figure[" + std::to_string(i) + "].field = '" + f.field + "'";
    if (n.intruders < 0)
      throw Error(where +
                  " is not a field: choose dn1, dk1, dn2, dk2, n0, k0, p0, n1, k1, p1, n2, k2 or force");
    if (n.intruders != 0 && n.intruders != k)
      throw Error(where + " is measured around " + std::to_string(n.intruders) + " intruder" +
                  (n.intruders == 1 ? "" : "s") + ", but the scene has " + std::to_string(k) +
                  ": set intruders.count = " + std::to_string(n.intruders) + " or choose a field of " +
                  std::to_string(k) + " intruders");
    need_ref |= n.reference && k > 0;
    need_impulse |= n.impulse;
    const bool binned = n.intruders == 2 && f.field != "force" && f.field.find("_b") == std::string::npos;
    p.renders.push_back(
        dir + "/figures/" +
        (f.file.empty()
             ? f.field +
                   (binned ? "_b" + (f.bin >= 0 ? std::to_string(f.bin) : std::string("<3–4 D>")) : "") +
                   ".png"
             : f.file));
  }
  const bool field_export = std::any_of(s.outputs.exports.begin(), s.outputs.exports.end(),
                                        [](const auto& e) { return !e.snapshots(); });
  const bool need_stats = !s.outputs.figures.empty() || field_export ||
                          std::any_of(s.outputs.movies.begin(), s.outputs.movies.end(),
                                      [](const auto& m) { return !m.underlay.empty(); });
  for (const auto& m : s.outputs.movies) {
    if (!m.underlay.empty()) {
      const FieldNeed n = field_need(m.underlay);
      need_ref |= n.reference && k > 0;
    }
  }
  // Field exports carry the Δ fields, which one or two intruders have (many intruders have cluster
  // statistics only: no reference run).
  if (field_export && (k == 1 || k == 2)) need_ref = true;
  // A scene without output sections runs as written (statistics when [stats] says so).
  p.stats = s.outputs.empty() ? s.stats_enabled : need_stats;
  const bool simulate = s.outputs.empty() || need_stats;
  if (!s.outputs.empty() && !need_stats && s.stats_enabled)
    p.unused.push_back("stats.enabled = true: no output needs statistics (they are not accumulated)");
  if (!need_ref && !s.stats_reference.empty())
    p.unused.push_back("stats.reference = '" + s.stats_reference + "': no output needs a Δ field");

  const dem::WorldParams prm = scene::make_world_params(s);
  if (p.stats) {
    p.observers.push_back(observer);
    p.effects.push_back("ledger");
    if (k == 2) p.effects.push_back("intruder_impulse");
    if (k == 2 && !need_impulse)
      p.unused.push_back(
          "intruder_impulse: the pair observer logs it for force_md, but no output draws a force");
    if (need_ref) p.observers.push_back("lab (reference run)");
    stats::Config c = stats_config(s, prm);
    p.memory_bytes = c.peak_bytes();
  }
  const auto [ns, src] = throughput(o.root, o.measure);
  p.ns_per_particle_step = ns;
  p.throughput_source = src;
  auto cost = [&](const std::string& what, const scene::SceneDef& sc, std::int64_t cycles, bool skipped) {
    const dem::WorldParams wp = scene::make_world_params(sc);
    RunCost r{what, sc.host_count() + sc.intruder_count(), run_steps(sc, wp, cycles), 0, 0, skipped};
    r.particle_steps = static_cast<double>(r.steps) * r.particles;
    r.wall_s = r.particle_steps * ns * 1e-9;
    return r;
  };
  double parallel = 0;
  if (simulate) {
    const bool done = !s.outputs.empty() && measured_cycles_in(dir) >= s.cycles;
    p.runs.push_back(cost(p.stats ? "statistics" : "run", s, s.cycles, done));
    if (!done) parallel = p.runs.back().wall_s;
    p.measured_seconds = static_cast<double>(s.cycles) / s.frequency;
    if (p.stats && (k > 0 || o.target_error)) {
      const ErrorModel m = error_model(s, o);
      p.error_source = m.source;
      p.error_notes = m.notes;
      if (k > 0 && p.measured_seconds > 0) {
        p.halo_depth_error = m.halo_sigma1 / std::sqrt(p.measured_seconds);
        if (k == 2 && m.force_sigma1) p.force_error = *m.force_sigma1 / std::sqrt(p.measured_seconds);
      }
      // With two intruders the force is what the run is for; without its curve the halo's stands in (the
      // time then divides by the separation bin's share).
      const bool force = k == 2 && m.force_sigma1;
      p.target_quantity = force ? kForceQuantity : kHaloQuantity;
      if (o.target_error) {
        p.seconds_for_target = std::pow((force ? *m.force_sigma1 : m.halo_sigma1) / *o.target_error, 2);
      }
    }
  }
  if (need_ref) {
    const scene::SceneDef r = reference_scene(s);
    const stats::Config rc = stats_config(r, scene::make_world_params(r));
    // Exactly what determines the reference's fields: the host bed's physics, the seed and the grid (not the
    // intruders, so the scenes of Figs 1, 2 and 5 share one).
    std::ostringstream key;
    key << bed_physics(scene::physics_toml(r)) << "seed=" << r.seed << " pixel=" << rc.pixel
        << " nz=" << rc.nz << " block=" << rc.block_cycles;
    const std::string text = key.str();
    ReferencePlan rp;
    rp.hash = hex16(hash_bytes(text.data(), text.size()));
    rp.dir = o.root + "/.cache/reference/" + rp.hash;
    rp.cycles = s.cycles;
    rp.cached_cycles = measured_cycles_in(rp.dir);
    p.runs.push_back(cost("reference", r, s.cycles, rp.cached()));
    if (!rp.cached()) parallel = std::max(parallel, p.runs.back().wall_s);
    p.reference = rp;
  }
  p.wall_s = parallel;
  for (const auto& m : s.outputs.movies) {
    int w = 0, h = 0;
    char x = 0;
    std::sscanf(m.size.c_str(), "%d%c%d", &w, &x, &h);
    const auto frames = static_cast<std::int64_t>(std::llround(m.seconds * m.rate));
    p.frames += frames;
    p.frame_disk_bytes += static_cast<double>(frames) * w * h * kPngBytesPerPixel;
    scene::SceneDef ms = s;
    RunCost r = cost("movie", ms, std::llround(m.seconds * s.frequency), false);
    p.runs.push_back(r);
    p.wall_s += r.wall_s;
    p.renders.push_back(dir + "/frames/frame_%05d.png (" + std::to_string(frames) + ")" +
                        (m.mp4 ? ", " + dir + "/movie.mp4" : ""));
  }
  for (const auto& e : s.outputs.exports) {
    p.renders.push_back(dir + "/export/" + e.format + "/");
    if (!e.snapshots()) continue;
    RunCost r = cost("snapshots", s, std::llround(e.seconds * s.frequency), false);
    p.runs.push_back(r);
    p.wall_s += r.wall_s;
  }
  return p;
}

nlohmann::json plan_json(const Plan& p) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : p.runs)
    runs.push_back({{"what", r.what},
                    {"particles", r.particles},
                    {"steps", r.steps},
                    {"particle_steps", r.particle_steps},
                    {"wall_s_estimate", r.wall_s},
                    {"skipped", r.skipped}});
  nlohmann::json j = {{"scene", p.scene},
                      {"dir", p.dir},
                      {"stats", p.stats},
                      {"observers", p.observers},
                      {"effects", p.effects},
                      {"unused", p.unused},
                      {"renders", p.renders},
                      {"runs", runs},
                      {"ns_per_particle_step", p.ns_per_particle_step},
                      {"throughput", p.throughput_source},
                      {"wall_s_estimate", p.wall_s},
                      {"memory_bytes", p.memory_bytes},
                      {"frames", p.frames},
                      {"frame_disk_bytes", p.frame_disk_bytes},
                      {"measured_seconds", p.measured_seconds},
                      {"halo_depth_error", p.halo_depth_error},
                      {"error_source", p.error_source},
                      {"error_notes", p.error_notes}};
  j["force_error"] = p.force_error ? nlohmann::json(*p.force_error) : nlohmann::json();
  if (!p.target_quantity.empty()) j["target_quantity"] = p.target_quantity;
  j["reference"] = nullptr;
  if (p.reference)
    j["reference"] = {{"dir", p.reference->dir},
                      {"hash", p.reference->hash},
                      {"cycles", p.reference->cycles},
                      {"cached_cycles", p.reference->cached_cycles},
                      {"cached", p.reference->cached()}};
  if (p.seconds_for_target) j["seconds_for_target_error"] = *p.seconds_for_target;
  return j;
}

std::string plan_text(const Plan& p) {
  std::ostringstream o;
  auto list = [](const std::vector<std::string>& v) {
    std::string t;
    for (const auto& x : v) t += (t.empty() ? "" : ", ") + x;
    return t.empty() ? std::string("none") : t;
  };
  o << "plan for " << p.scene << " → " << p.dir << "\n";
  o << "  statistics: " << (p.stats ? "yes" : "no") << "; observers: " << list(p.observers)
    << "; effects: " << list(p.effects) << "\n";
  if (p.reference)
    o << "  reference: " << p.reference->dir << " (" << p.reference->cycles << " cycles; "
      << (p.reference->cached()        ? "cached"
          : p.reference->cached_cycles ? "partly cached, extended"
                                       : "to run")
      << ")\n";
  else
    o << "  reference: none\n";
  for (const auto& r : p.runs) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-10s %7d particles, %11lld steps, %.3g particle-steps, ~%s%s\n",
                  r.what.c_str(), r.particles, static_cast<long long>(r.steps), r.particle_steps,
                  human_seconds(r.wall_s).c_str(), r.skipped ? " (already done: skipped)" : "");
    o << line;
  }
  o << "  wall time ~" << human_seconds(p.wall_s) << " (reference and statistics in parallel) at "
    << p.ns_per_particle_step << " ns per particle-step (" << p.throughput_source << ")\n";
  if (p.stats) o << "  statistics memory ~" << human_bytes(p.memory_bytes) << " at most\n";
  if (p.frames) o << "  frames: " << p.frames << ", ~" << human_bytes(p.frame_disk_bytes) << " on disk\n";
  char line[320];
  if (p.force_error) {
    std::snprintf(line, sizeof line, "  force at 3–4 D standard error ~%.4f W_I for %.0f s\n", *p.force_error,
                  p.measured_seconds);
    o << line;
  } else if (p.halo_depth_error > 0) {
    std::snprintf(line, sizeof line, "  halo depth standard error ~%.4f of the density for %.0f s%s\n",
                  p.halo_depth_error, p.measured_seconds,
                  p.observers.empty() || p.observers[0] != "pair" ? ""
                                                                  : " (a two-intruder bin: divide the time by its share)");
    o << line;
  }
  if (!p.error_source.empty()) o << "  error estimates from the " << p.error_source << "\n";
  for (const auto& n : p.error_notes) o << "  note: " << n << "\n";
  if (p.seconds_for_target)
    o << "  for the target error (" << (p.target_quantity == kForceQuantity ? "force at 3–4 D, W_I" : "halo depth")
      << "): ~" << std::llround(*p.seconds_for_target) << " simulated s\n";
  for (const auto& r : p.renders) o << "  writes " << r << "\n";
  for (const auto& u : p.unused) o << "  unused: " << u << "\n";
  return o.str();
}

int plan_command(const std::optional<std::string>& scene_path, const std::vector<std::string>& sets,
                 bool json, std::optional<double> target_error, const std::string& out_dir) {
  std::string note;
  const scene::SceneDef s = fit_blocks_to_length(resolve_scene(scene_path, sets), &note);
  if (!json) std::printf("%s", note.c_str());
  const std::string dir = out_dir.empty() ? "out/" + s.name : out_dir;
  PlanOptions po;
  po.root = std::filesystem::path(dir).parent_path().string();
  if (po.root.empty()) po.root = ".";
  po.target_error = target_error;
  const Plan p = make_plan(s, dir, po);
  std::printf("%s", json ? (plan_json(p).dump(2) + "\n").c_str() : plan_text(p).c_str());
  return 0;
}

}  // namespace vb::app

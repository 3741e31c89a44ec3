// The plan as the user reads it: plan_json (DIR/plan.json, `vibrobed plan --json`) and plan_text (what
// `vibrobed plan` and the start of `vibrobed run` print). The plan itself is made in plan.cpp.
#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <string>

#include "core/format.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/statistics_curve.hpp"
#include "render/frame_sink.hpp"

namespace vb::pipeline {
namespace {
// Up to about this many particles a bed costs what the paper's does per particle-step (10⁴ disks: 1.02×;
// 3·10⁴: 1.14×, docs/PERFORMANCE.md).
constexpr int kCacheBedParticles = 20000;

std::string human_steps(double n) {
  char t[32];
  if (n >= 1e9)
    std::snprintf(t, sizeof t, "%.2f G", n / 1e9);
  else if (n >= 1e6)
    std::snprintf(t, sizeof t, "%.2f M", n / 1e6);
  else
    std::snprintf(t, sizeof t, "%.0f", n);
  return t;
}

}  // namespace

nlohmann::json plan_json(const Plan& p) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& t : p.trajectories) {
    nlohmann::json rides = nlohmann::json::array();
    for (int i : t.movies) rides.push_back("movie " + std::to_string(p.movies[i].index));
    for (int i : t.snapshots) rides.push_back("export " + std::to_string(p.snapshots[i].index));
    runs.push_back({{"what", t.what},
                    {"kind", t.kind == TrajectoryJob::Kind::primary     ? "primary"
                             : t.kind == TrajectoryJob::Kind::reference ? "reference"
                                                                        : "pass"},
                    {"dir", t.dir},
                    {"particles", t.particles},
                    {"steps", t.steps},
                    {"steps_done", t.steps_done},
                    {"end_drive_step", t.end},
                    {"statistics", t.scene.stats.has_value()},
                    {"rides", rides},
                    {"after_analysis", t.needs_analysis},
                    {"particle_steps", t.particle_steps},
                    {"wall_s_estimate", t.wall_s},
                    {"frames_wall_s_estimate", t.frames_wall_s},
                    {"movie_encode_wall_s_estimate", t.movie_wall_s},
                    {"skipped", t.skip}});
  }
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& f : p.figures) figures.push_back({{"field", f.spec.field}, {"file", f.path}});
  nlohmann::json j = {{"scene", p.scene},
                      {"dir", p.dir},
                      {"stats", p.stats},
                      {"observers", p.observers},
                      {"effects", p.effects},
                      {"unused", p.unused},
                      {"prerequisites", p.prerequisites},
                      {"renders", p.renders},
                      {"runs", runs},
                      {"steps", p.steps},
                      {"analysis", p.analysis},
                      {"figures", figures},
                      {"ns_per_particle_step", p.throughput.ns_per_particle_step},
                      {"ns_per_particle_step_settling", p.throughput.settle_ns},
                      {"ns_per_particle_step_drive_start", p.throughput.start_ns},
                      {"ns_per_particle_step_measuring", p.throughput.effects_ns},
                      {"ns_per_particle_sample", p.throughput.sample_ns},
                      {"frame_ms", p.throughput.frame_ms},
                      {"frame_pixels", Throughput::kFramePixels},
                      {"movie_encode_ms",
                       {{"start", p.throughput.movie_start_ms},
                        {"per_frame", p.throughput.movie_frame_ms},
                        {"ffmpeg", p.throughput.ffmpeg}}},
                      {"throughput", p.throughput.source},
                      {"load", p.load},
                      {"cores", p.cores},
                      {"slowdown", p.slowdown},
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

namespace {

// One movie riding on a trajectory: its frames, layout and underlay, then what ffmpeg makes of them.
void movie_lines(std::ostringstream& o, const MovieJob& m) {
  o << "               + movie " << m.index << ": " << m.frames - m.frames_on_disk << " frames to render"
    << (m.frames_on_disk ? " (" + std::to_string(m.frames_on_disk) + " already there)" : "")
    << (m.frames_wall_s > 0 ? " (~" + human_seconds(m.frames_wall_s) + ")" : "")
    << (m.spec.layout == "map"            ? ", the map alone"
        : m.spec.layout == "side_by_side" ? ", map | particles side by side"
                                          : "")
    << (m.spec.underlay.empty() ? ""
        : m.underlay == UnderlaySource::running_stats
            ? ", " + m.spec.underlay + " underlay as the statistics accumulate"
        : m.underlay == UnderlaySource::folder
            ? ", " + m.spec.underlay + " underlay from " + m.fields_dir
            : ", " + m.spec.underlay + " underlay of the finished statistics")
    << "\n";
  // The estimate is 0 with nothing left to render too (frames all on disk): ask for ffmpeg itself then.
  const bool ffmpeg = m.encode_wall_s > 0 || !render::find_on_path("ffmpeg").empty();
  if (m.spec.mp4 && ffmpeg)
    o << "               then ffmpeg makes movie.mp4 (crf " << m.spec.crf
      << (m.encode_wall_s > 0 ? ", ~" + human_seconds(m.encode_wall_s) : std::string()) << ")"
      << (m.spec.keep_frames ? "" : " and the frames are deleted (keep_frames = false)") << "\n";
  else if (m.spec.mp4 && !m.spec.keep_frames)
    o << "               ffmpeg is not installed: no movie.mp4, so the frames are kept (keep_frames = "
         "false)\n";
}

// The trajectories to simulate, each with the movies and snapshots riding on it.
void trajectory_lines(std::ostringstream& o, const Plan& p) {
  int running = 0;
  for (const auto& t : p.trajectories) running += !t.skip;
  o << "  trajectories: " << running << " to simulate, " << human_steps(static_cast<double>(p.steps))
    << " steps in all\n";
  for (const auto& t : p.trajectories) {
    char line[320];
    std::snprintf(line, sizeof line, "  %-12s %7d particles, %11lld steps, %.3g particle-steps, ~%s%s\n",
                  t.kind == TrajectoryJob::Kind::pass ? "pass" : t.what.c_str(), t.particles,
                  static_cast<long long>(t.steps), t.particle_steps, human_seconds(t.wall_s).c_str(),
                  t.skip     ? " (already done: skipped)"
                  : t.resume ? (" (resumed after " + std::to_string(t.steps_done) + " steps)").c_str()
                             : "");
    o << line;
    if (t.kind == TrajectoryJob::Kind::pass) o << "               " << t.what << "\n";
    for (int i : t.movies) movie_lines(o, p.movies[i]);
    for (int i : t.snapshots)
      o << "               + export " << p.snapshots[i].index << ": " << p.snapshots[i].count << " "
        << p.snapshots[i].spec.format << " snapshots\n";
  }
}

// The rates the wall time is priced at, where they come from, and the machine's load.
std::string speed_text(const Plan& p) {
  std::ostringstream speed;
  speed << p.throughput.ns_per_particle_step << " ns per particle-step driven";
  auto range = [](const std::vector<double>& v) {
    char b[64];
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    std::snprintf(b, sizeof b, "%.3g–%.3g", *lo, *hi);
    return std::string(b);
  };
  if (!p.throughput.settle_ns.empty()) speed << ", " << range(p.throughput.settle_ns) << " settling undriven";
  if (!p.throughput.start_ns.empty())
    speed << ", " << range(p.throughput.start_ns) << " in the first " << p.throughput.start_ns.size()
          << " driven cycles";
  if (p.throughput.effects_ns > 0)
    speed << ", " << std::setprecision(3) << p.throughput.effects_ns << " measuring (ledger, impulse)";
  speed << " (" << p.throughput.source << ")";
  if (p.slowdown > 1) {
    char b[160];
    std::snprintf(b, sizeof b, "; other work busy on %.1f of %d cores: ×%.1f", p.load, p.cores, p.slowdown);
    speed << b;
  }
  return speed.str();
}

// The expected errors, where they come from, and the time a target error takes.
void error_lines(std::ostringstream& o, const Plan& p) {
  char line[320];
  if (p.force_error) {
    std::snprintf(line, sizeof line, "  force at 3–4 D standard error ~%.4f W_I for %.0f s\n", *p.force_error,
                  p.measured_seconds);
    o << line;
  } else if (p.halo_depth_error > 0) {
    std::snprintf(line, sizeof line, "  halo depth standard error ~%.4f of the density for %.0f s%s\n",
                  p.halo_depth_error, p.measured_seconds,
                  p.observers.empty() || p.observers[0] != "pair"
                      ? ""
                      : " (a two-intruder bin: divide the time by its share)");
    o << line;
  }
  if (!p.error_source.empty()) o << "  error estimates from the " << p.error_source << "\n";
  for (const auto& n : p.error_notes) o << "  note: " << n << "\n";
  if (p.seconds_for_target)
    o << "  for the target error ("
      << (p.target_quantity == kForceQuantity ? "force at 3–4 D, W_I" : "halo depth") << "): ~"
      << format_number(*p.seconds_for_target, 4) << " simulated s\n";
}

}  // namespace

std::string plan_text(const Plan& p) {
  std::ostringstream o;
  auto list = [](const std::vector<std::string>& v) { return format_list(v, 100); };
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
  trajectory_lines(o, p);
  if (p.analysis)
    o << "  then: one analysis" << (p.reference ? " against the reference" : "") << ", in memory\n";
  o << "  wall time ~" << human_seconds(p.wall_s)
    << (p.parallel ? " (reference and statistics in parallel, two threads)" : "") << " at " << speed_text(p)
    << "\n";
  int largest = 0;
  for (const TrajectoryJob& t : p.trajectories)
    if (!t.skip) largest = std::max(largest, t.particles);
  if (largest > kCacheBedParticles)
    o << "  note: a bed of " << largest << " particles outgrows the CPU's cache: it costs more per "
      << "particle-step than the paper's bed these rates were measured on (docs/PERFORMANCE.md, wide beds), "
      << "so this estimate is low\n";
  if (p.stats) o << "  statistics memory ~" << human_bytes(p.memory_bytes) << " at most\n";
  if (p.frames) o << "  frames: " << p.frames << ", ~" << human_bytes(p.frame_disk_bytes) << " on disk\n";
  if (p.frames && !p.throughput.frames_note.empty()) o << "  note: " << p.throughput.frames_note << "\n";
  error_lines(o, p);
  for (const auto& r : p.renders) o << "  writes " << r << "\n";
  for (const auto& u : p.unused) o << "  unused: " << u << "\n";
  for (const auto& u : p.prerequisites) o << "  needs first: " << u << "\n";
  return o.str();
}

}  // namespace vb::pipeline

// The machine the plan prices its cost on: the cached per-particle-step throughput of each regime a run goes
// through and what rides on a run (the measurement's effects, the observers' samples, movie frames and their
// encode), its calibration (the default bed's settling, first driven cycles and fluidised drive on this
// thread's CPU clock; frames and ffmpeg on the wall clock), the cost of a trajectory from them, and the load
// the runs will share the cores with.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "core/clock.hpp"
#include "core/format.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/output_sinks.hpp"
#include "pipeline/particle_view.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/schedule.hpp"
#include "render/frame_sink.hpp"
#include "render/underlay.hpp"
#include "scene/load.hpp"
#include "stats/analysis.hpp"
#include "stats/stats_set.hpp"

namespace vb::pipeline {

namespace {
// The calibration's timeline: the default scene's settling and this many driven cycles timed one by one.
constexpr std::int64_t kStartCycles = 10;

// The frames' calibration: this many frames of kFramePixels through the frame sink, then each set encoded by
// ffmpeg, so that its start and its cost per frame come apart.
constexpr int kFrameSets[2] = {8, 24};
constexpr int kFrameWidth = 960, kFrameHeight = 540;
static_assert(kFrameWidth * kFrameHeight == Throughput::kFramePixels);

bool numbers(const nlohmann::json& a) {
  if (!a.is_array() || a.empty()) return false;
  for (const auto& v : a)
    if (!v.is_number()) return false;
  return true;
}

bool ffmpeg_installed() {
  return !render::find_on_path("ffmpeg").empty();
}

// Each observer's cost of one sample (the World's export and the observer's pass), on the default bed with
// the intruders that call for it: none (lab), one (single), two (pair), three (clusters). The beds are as
// generated, not settled: an observer's work per sample is a pass over the particles wherever they are.
void measure_samples(Throughput& out) {
  const std::pair<const char*, int> kinds[] = {{"lab", 0}, {"single", 1}, {"pair", 2}, {"clusters", 3}};
  for (const auto& [name, count] : kinds) {
    const Resolved r =
        resolve(scene::default_scene({"intruders.count=" + std::to_string(count), "stats.enabled=true"}));
    dem::World w(r.params, r.initial_particles());
    stats::StatsSet set(*r.stats);
    w.set_effects({.ledger = false, .intruder_impulse = set.needs_impulse()});
    const int slices = r.stats->slices;
    std::int64_t k = 0;
    const double c0 = thread_cpu_seconds();
    do {
      dem::Sample smp = w.sample();
      smp.slice = static_cast<int>(k % slices);
      set.observe(smp, k / slices);
      ++k;
    } while (thread_cpu_seconds() - c0 < 0.1);
    out.sample_ns[name] = 1e9 * (thread_cpu_seconds() - c0) / (static_cast<double>(k) * w.particles().size());
  }
}

// The map under the priced frames: the lab-frame n̄ of the frames' own samples (one per phase slice), through
// the statistics and the analysis every run uses, styled as a movie styles its underlay.
struct FramesUnderlay {
  render::FieldSet fields;
  render::Underlay under;
};
FramesUnderlay frames_underlay(const std::vector<dem::Sample>& samples) {
  const Resolved r = resolve(scene::default_scene({"stats.enabled=true"}));
  stats::Config c = *r.stats;
  c.obs = {.lab = true};
  stats::StatsSet set(c);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    dem::Sample smp = samples[i];
    smp.slice = static_cast<int>(i % c.slices);
    set.observe(smp, static_cast<std::int64_t>(i / c.slices));
  }
  set.close_block();
  FramesUnderlay u{render::FieldSet(stats::analyse(set, nullptr).fields, "the calibration's frames"), {}};
  u.under.field = &u.fields.require("n0", "the frames' underlay");
  render::style_underlay(u.under, fields::parse_map("n0"));
  u.under.style.limits =
      render::underlay_limits(u.fields, "n0", render::MovieStyle{}, u.under.style.colormap, std::nullopt)
          .value_or(render::Limits{0, 1});
  u.under.label = u.under.field->label + " [" + u.under.field->units + "]";
  return u;
}

// Movie frames of the default scene's bed w at kFramePixels as its movies look (a movie's framing, a map
// under the disks: the n̄ of the frames themselves, as a run's statistics are not at hand), one per phase
// slice as in a slow-motion movie (an encoder makes little of a still picture), rendered on this thread and
// written by the frame sink's encoders (wall clock, past a first frame that compiles the shaders), then
// ffmpeg's encode of each set. Without a GL context the frames stay unpriced and frames_note says why.
void measure_frames(Throughput& out, dem::World& w, const scene::SceneDef& sc, const std::string& root) {
  out.ffmpeg = ffmpeg_installed();
  const std::string base = root + "/.cache/frames-calibration-" + std::to_string(getpid());
  try {
    render::Canvas canvas;
    std::vector<dem::Sample> samples(kFrameSets[1]);
    std::vector<render::ParticleView> views;
    for (dem::Sample& smp : samples) {
      w.steps(w.params().steps_per_slice);
      smp = w.sample();
      views.push_back(to_particle_view(smp, sc.frequency));
    }
    const FramesUnderlay fu = frames_underlay(samples);
    const render::Underlay& under = fu.under;
    const MovieScene ms = MovieScene::of(sc);
    double render_s = 0, encode_s[2] = {0, 0};
    int timed = 0;
    for (int set = 0; set < 2; ++set) {
      MovieJob job;
      job.dir = base + "/" + std::to_string(set);
      job.width = kFrameWidth;
      job.height = kFrameHeight;
      render::FrameSinkOptions so = movie_sink_options(job, ms, true);
      so.make_movie = out.ffmpeg;
      render::FrameSink sink(canvas, so);
      sink.push(views[0], &under);
      sink.drain();
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 1; i < kFrameSets[set]; ++i) sink.push(views[i], &under);
      sink.drain();
      render_s += wall_seconds_since(t0);
      timed += kFrameSets[set] - 1;
      const auto t1 = std::chrono::steady_clock::now();
      sink.finish();
      encode_s[set] = wall_seconds_since(t1);
    }
    out.frame_ms = 1e3 * render_s / timed;
    if (out.ffmpeg) {
      const double per = (encode_s[1] - encode_s[0]) / (kFrameSets[1] - kFrameSets[0]);
      out.movie_frame_ms = 1e3 * std::max(0.0, per);
      out.movie_start_ms = 1e3 * std::max(0.0, encode_s[0] - kFrameSets[0] * std::max(0.0, per));
    }
  } catch (const std::exception& e) {
    out.frame_ms = 0;
    out.frames_note = std::string("movie frames not priced: ") + e.what() + " (then remove " + root +
                      "/.cache/throughput.json to measure them)";
  }
  std::error_code ec;
  std::filesystem::remove_all(base, ec);
}

// Now, as the cache's dates are written: "2026-12-25 10:40 UTC".
std::string utc_now() {
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return date;
}

// The bed fluidised as `bench throughput` has it: its undriven settling, then kWarmCycles driven.
constexpr std::int64_t kWarmCycles = 30;
dem::World fluidised(const Resolved& r) {
  dem::World w(r.params, r.initial_particles());
  Timeline t;
  t.settle_steps = std::max<std::int64_t>(1, r.timeline().settle_steps);
  t.measure_start = t.measure_end = t.end = kWarmCycles * r.params.steps_per_cycle();
  Schedule(w, t).run();
  return w;
}

// CPU seconds of this thread for `steps` more steps of w, in batches as a run takes them.
double timed_steps(dem::World& w, std::int64_t steps) {
  const double c = thread_cpu_seconds();
  for (std::int64_t done = 0; done < steps;) {
    const std::int64_t k = std::min<std::int64_t>(Schedule::kMaxBatch, steps - done);
    w.steps(k);
    done += k;
  }
  return thread_cpu_seconds() - c;
}

// The default bed at contact.friction = kFrictionMu against itself frictionless, each fluidised, in
// alternating rounds of two whole cycles (a vibrated bed's cost follows the phase) so that the machine's
// drifts hit both alike: the ratio of their costs per particle-step (≈ 9 s of CPU).
double measure_friction_factor() {
  const Resolved a = resolve(scene::default_scene());
  const Resolved b =
      resolve(scene::default_scene({"contact.friction=" + format_shortest(Throughput::kFrictionMu)}));
  dem::World wa = fluidised(a), wb = fluidised(b);
  const std::int64_t round = 2 * a.params.steps_per_cycle();
  double ca = 0, cb = 0;
  for (int k = 0; k < 6; ++k) {
    ca += timed_steps(wa, round);
    cb += timed_steps(wb, round);
  }
  return (cb / static_cast<double>(wb.particles().size())) /
         (ca / static_cast<double>(wa.particles().size()));
}

}  // namespace

std::optional<Throughput> read_throughput(const std::string& root) {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const nlohmann::json j = read_json(root + "/.cache/throughput.json");
  // A cache without the settling regimes (written by an older vibrobed) is measured again.
  if (!j.is_object() || j.value("host", "") != host || !j.contains("ns_per_particle_step") ||
      !j["ns_per_particle_step"].is_number() || !j.contains("settle_ns") || !numbers(j["settle_ns"]) ||
      !j.contains("start_ns") || !numbers(j["start_ns"]) ||
      j.value("settle_piece_s", 0.0) != Throughput::kSettlePiece)
    return std::nullopt;
  // Nor is one without what rides on a run, one whose frames were of another size, or one made before ffmpeg
  // was installed or removed.
  auto number = [&](const char* key) { return j.contains(key) && j[key].is_number(); };
  if (!number("effects_ns") || !number("frame_ms") || !number("movie_start_ms") ||
      !number("movie_frame_ms") || !j.contains("sample_ns") || !j["sample_ns"].is_object() ||
      j.value("frame_pixels", 0.0) != Throughput::kFramePixels || !j.contains("ffmpeg") ||
      !j["ffmpeg"].is_boolean() || j["ffmpeg"].get<bool>() != ffmpeg_installed())
    return std::nullopt;
  Throughput t;
  for (const auto& [name, v] : j["sample_ns"].items()) {
    if (!v.is_number()) return std::nullopt;
    t.sample_ns[name] = v.get<double>();
  }
  t.ns_per_particle_step = j["ns_per_particle_step"].get<double>();
  t.settle_ns = j["settle_ns"].get<std::vector<double>>();
  t.start_ns = j["start_ns"].get<std::vector<double>>();
  t.effects_ns = j["effects_ns"].get<double>();
  t.frame_ms = j["frame_ms"].get<double>();
  t.movie_start_ms = j["movie_start_ms"].get<double>();
  t.movie_frame_ms = j["movie_frame_ms"].get<double>();
  t.ffmpeg = j["ffmpeg"].get<bool>();
  t.frames_note = j.value("frames_note", std::string());
  t.source = "measured " + j.value("date", std::string("earlier"));
  if (number("friction_factor") && j.value("friction_mu", 0.0) == Throughput::kFrictionMu) {
    t.friction_factor = j["friction_factor"].get<double>();
    t.friction_measured = true;
    t.friction_source = "measured " + j.value("friction_date", std::string("earlier"));
  }
  return t;
}

Throughput calibrate_throughput(const std::string& root) {
  const Resolved r = resolve(scene::default_scene());
  dem::World w(r.params, r.initial_particles());
  const auto cpu = thread_cpu_seconds;
  const double n = static_cast<double>(w.particles().size());
  auto ns = [&](double seconds, std::int64_t steps) {
    return 1e9 * seconds / (static_cast<double>(std::max<std::int64_t>(1, steps)) * n);
  };
  // The generated bed's undriven settling as the scene's runs have it (its fall, then its rest), then its
  // first driven cycles, each piece timed on its own, then the fluidised bed the runs spend most of their
  // time in; all on this thread's CPU clock (the machine's load is priced separately).
  const std::int64_t spc = r.params.steps_per_cycle();
  const std::int64_t piece = std::max<std::int64_t>(1, std::llround(Throughput::kSettlePiece / r.params.dt));
  Timeline t;
  t.settle_steps = std::max<std::int64_t>(1, r.timeline().settle_steps);
  t.measure_start = t.measure_end = kStartCycles * spc;
  t.end = std::int64_t{1} << 60;
  Throughput out;
  for (std::int64_t done = 0; done < t.settle_steps;) {
    const std::int64_t k = std::min(piece, t.settle_steps - done);
    const double c = cpu();
    w.steps(k);
    out.settle_ns.push_back(ns(cpu() - c, k));
    done += k;
  }
  Schedule sch(w, t);
  for (std::int64_t cycle = 1; cycle <= kStartCycles; ++cycle) {
    const double c = cpu();
    sch.run(cycle * spc);
    out.start_ns.push_back(ns(cpu() - c, spc));
  }
  const double t0 = cpu();
  const std::int64_t s0 = w.step_count();
  while (cpu() - t0 < 1.5) sch.run(w.drive_step() + 1000);
  const std::int64_t steps = w.step_count() - s0;
  out.ns_per_particle_step = ns(cpu() - t0, steps);
  // The same bed with the effects a measurement switches on (Schedule::begin_measurement).
  w.set_effects({.ledger = true, .intruder_impulse = true});
  const double t1 = cpu();
  const std::int64_t s1 = w.step_count();
  while (cpu() - t1 < 0.5) sch.run(w.drive_step() + 1000);
  out.effects_ns = ns(cpu() - t1, w.step_count() - s1);
  measure_samples(out);
  io::make_dirs(root + "/.cache");
  measure_frames(out, w, r.scene, root);
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::string date = utc_now();
  const nlohmann::json j{{"host", host},
                         {"ns_per_particle_step", out.ns_per_particle_step},
                         {"settle_ns", out.settle_ns},
                         {"settle_piece_s", Throughput::kSettlePiece},
                         {"start_ns", out.start_ns},
                         {"effects_ns", out.effects_ns},
                         {"sample_ns", out.sample_ns},
                         {"frame_ms", out.frame_ms},
                         {"frame_pixels", Throughput::kFramePixels},
                         {"movie_start_ms", out.movie_start_ms},
                         {"movie_frame_ms", out.movie_frame_ms},
                         {"ffmpeg", out.ffmpeg},
                         {"frames_note", out.frames_note},
                         {"date", date},
                         {"steps", steps},
                         {"clock", "thread CPU time"},
                         {"bed", "default scene"}};
  io::write_file_atomic(root + "/.cache/throughput.json", j.dump(2) + "\n");
  out.source = "measured now (" + date + ")";
  return out;
}

void calibrate_friction(Throughput& t, const std::string& root) {
  t.friction_factor = measure_friction_factor();
  t.friction_measured = true;
  const std::string date = utc_now();
  t.friction_source = "measured now (" + date + ")";
  // Added to this host's cache, if there is one (a plan without one calibrates the rest first).
  nlohmann::json j = read_json(root + "/.cache/throughput.json");
  if (!j.is_object()) return;
  j["friction_factor"] = t.friction_factor;
  j["friction_mu"] = Throughput::kFrictionMu;
  j["friction_date"] = date;
  io::write_file_atomic(root + "/.cache/throughput.json", j.dump(2) + "\n");
}

double steps_cost_ns(const Throughput& t, std::int64_t settle_steps, double dt, std::int64_t spc,
                     std::int64_t done, std::int64_t count) {
  double cost = 0;
  // The steps of [done, done + count) that fall in [begin, end), at ns per particle-step.
  auto add = [&](std::int64_t begin, std::int64_t end, double ns) {
    const std::int64_t b = std::max(done, begin), e = std::min(done + count, end);
    if (e > b) cost += static_cast<double>(e - b) * ns;
  };
  const std::int64_t piece = std::max<std::int64_t>(1, std::llround(Throughput::kSettlePiece / dt));
  if (t.settle_ns.empty()) add(0, settle_steps, t.ns_per_particle_step);
  for (std::size_t k = 0; k < t.settle_ns.size(); ++k) {
    const std::int64_t b = static_cast<std::int64_t>(k) * piece;
    add(b, k + 1 == t.settle_ns.size() ? settle_steps : std::min(settle_steps, b + piece), t.settle_ns[k]);
  }
  std::int64_t at = settle_steps;
  for (std::size_t c = 0; c < t.start_ns.size(); ++c) {
    add(at, at + spc, t.start_ns[c]);
    at += spc;
  }
  add(at, std::numeric_limits<std::int64_t>::max(), t.ns_per_particle_step);
  return cost;
}

double window_cost_ns(const Throughput& t, std::int64_t begin, std::int64_t end, std::int64_t done,
                      std::int64_t count, bool effects, std::int64_t steps_per_slice,
                      const std::vector<std::string>& observers) {
  const std::int64_t b = std::max(begin, done), e = std::min(end, done + count);
  if (e <= b) return 0;
  const double steps = static_cast<double>(e - b);
  double cost = 0;
  if (effects && t.effects_ns > 0) cost += steps * std::max(0.0, t.effects_ns - t.ns_per_particle_step);
  if (steps_per_slice > 0)
    for (const std::string& o : observers)
      if (const auto it = t.sample_ns.find(o); it != t.sample_ns.end())
        cost += steps / static_cast<double>(steps_per_slice) * it->second;
  return cost;
}

double trajectory_cost_ns(const Throughput& t, const Resolved& r, std::int64_t end, std::int64_t done,
                          std::int64_t count, bool ledger) {
  const Timeline tl = r.timeline(end);
  const std::int64_t settle = tl.settle_steps;
  double cost = steps_cost_ns(t, settle, r.params.dt, r.params.steps_per_cycle(), done, count);
  if (r.params.friction()) cost *= t.friction_factor;
  std::vector<std::string> observers;
  if (r.stats) {
    const stats::Observers& ob = r.stats->obs;
    for (const auto& [on, name] :
         {std::pair{ob.lab, "lab"}, {ob.single, "single"}, {ob.pair, "pair"}, {ob.clusters, "clusters"}})
      if (on) observers.push_back(name);
  }
  return cost + window_cost_ns(t, settle + tl.measure_start, settle + tl.measure_end, done, count, ledger,
                               r.params.steps_per_slice, observers);
}

double ensemble_wall_s(const std::vector<double>& cpu_s, const std::vector<std::uint64_t>& host, int cores,
                       double load) {
  if (host.empty()) return 0;
  // Replica k runs on rank k mod ranks (run_ensemble's deal).
  std::map<std::uint64_t, std::pair<double, int>> machines;  // host → (largest replica CPU s, replicas)
  for (std::size_t k = 0; k < cpu_s.size(); ++k) {
    auto& [longest, count] = machines[host[k % host.size()]];
    longest = std::max(longest, cpu_s[k]);
    ++count;
  }
  double wall = 0;
  for (const auto& [h, m] : machines) {
    const double others = h == host[0] ? load : 0.0;
    wall = std::max(wall, m.first * std::max(1.0, (others + m.second) / std::max(1, cores)));
  }
  return wall;
}

void price_trajectories(Plan& p, bool reference_runs) {
  auto slowdown = [&](int threads) { return std::max(1.0, (p.load + threads) / p.cores); };
  p.slowdown = slowdown(p.parallel ? 2 : 1);
  double primary_wall = 0, ref_wall = 0, pass_wall = 0;
  for (TrajectoryJob& t : p.trajectories) {
    const std::int64_t total = t.scene.timeline(t.end).settle_steps + t.end;
    const double cost = trajectory_cost_ns(p.throughput, t.scene, t.end, total - t.steps, t.steps,
                                           !t.dir.empty() || t.scene.stats.has_value());
    const double slow = slowdown(p.parallel && t.kind != TrajectoryJob::Kind::pass ? 2 : 1);
    for (int i : t.movies) {
      MovieJob& m = p.movies[i];
      const MovieCost mc =
          movie_cost_s(p.throughput, m.frames - m.frames_on_disk, m.frames, m.width, m.height, m.spec.mp4);
      m.frames_wall_s = mc.frames_s * slow;
      m.encode_wall_s = mc.encode_s;
      t.frames_wall_s += m.frames_wall_s;
      t.movie_wall_s += m.encode_wall_s;
    }
    t.wall_s = cost * t.particles * 1e-9 * slow + t.frames_wall_s + t.movie_wall_s;
    (t.kind == TrajectoryJob::Kind::primary     ? primary_wall
     : t.kind == TrajectoryJob::Kind::reference ? ref_wall
                                                : pass_wall) += t.wall_s;
  }
  // A running Δ underlay waits for the reference at its first frame.
  const TrajectoryJob& pt = p.trajectories[0];
  double first = primary_wall;
  if (pt.needs_reference && reference_runs && pt.end > 0) {
    std::int64_t from = pt.end;
    for (int i : pt.movies) from = std::min(from, p.movies[i].from);
    first = primary_wall + std::max(0.0, ref_wall - primary_wall * static_cast<double>(from) / pt.end);
  }
  p.wall_s = std::max(first, ref_wall) + pass_wall;
}

MovieCost movie_cost_s(const Throughput& t, std::int64_t render, std::int64_t frames, int width, int height,
                       bool mp4) {
  MovieCost c;
  if (render <= 0) return c;
  const double scale = static_cast<double>(width) * height / Throughput::kFramePixels;
  c.frames_s = static_cast<double>(render) * t.frame_ms * scale * 1e-3;
  if (mp4 && t.ffmpeg)
    c.encode_s = (t.movie_start_ms + static_cast<double>(frames) * t.movie_frame_ms * scale) * 1e-3;
  return c;
}

double busy_cores(const std::string& before, const std::string& after, int cores) {
  // The "cpu" line: user nice system idle iowait irq softirq steal (guest time is counted in user already).
  auto read = [](const std::string& text, double& busy, double& total) {
    std::istringstream in(text);
    std::string name;
    double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    in >> name;
    for (double& x : v) in >> x;
    if (name != "cpu" || !in) return false;
    busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
    total = busy + v[3] + v[4];
    return true;
  };
  double b0 = 0, t0 = 0, b1 = 0, t1 = 0;
  if (!read(before, b0, t0) || !read(after, b1, t1) || !(t1 > t0)) return 0;
  return std::clamp(cores * (b1 - b0) / (t1 - t0), 0.0, static_cast<double>(cores));
}

int machine_cores() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::pair<double, int> machine_load() {
  const int cores = machine_cores();
  auto cpu_line = [] {
    std::string line;
    if (std::ifstream in("/proc/stat"); in) std::getline(in, line);
    return line;
  };
  const std::string before = cpu_line();
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  return {busy_cores(before, cpu_line(), cores), cores};
}

}  // namespace vb::pipeline

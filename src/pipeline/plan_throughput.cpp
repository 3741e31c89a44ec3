// The machine the plan prices its cost on: the cached per-particle-step throughput of each regime a run goes
// through, its calibration (the default bed's settling, first driven cycles and fluidised drive, on this
// thread's CPU clock), the cost of a trajectory's steps from them, and the load the runs will share the cores
// with.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <thread>

#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/schedule.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {

namespace {
// The calibration's timeline: the default scene's settling and this many driven cycles timed one by one.
constexpr std::int64_t kStartCycles = 10;

bool numbers(const nlohmann::json& a) {
  if (!a.is_array() || a.empty()) return false;
  for (const auto& v : a)
    if (!v.is_number()) return false;
  return true;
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
  Throughput t;
  t.ns_per_particle_step = j["ns_per_particle_step"].get<double>();
  t.settle_ns = j["settle_ns"].get<std::vector<double>>();
  t.start_ns = j["start_ns"].get<std::vector<double>>();
  t.source = "measured " + j.value("date", std::string("earlier"));
  return t;
}

Throughput calibrate_throughput(const std::string& root) {
  const Resolved r = resolve(scene::default_scene());
  dem::World w(r.params, r.initial_particles());
  auto cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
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
  char host[256] = {0}, date[32];
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  io::make_dirs(root + "/.cache");
  const nlohmann::json j{{"host", host},
                         {"ns_per_particle_step", out.ns_per_particle_step},
                         {"settle_ns", out.settle_ns},
                         {"settle_piece_s", Throughput::kSettlePiece},
                         {"start_ns", out.start_ns},
                         {"date", date},
                         {"steps", steps},
                         {"clock", "thread CPU time"},
                         {"bed", "default scene"}};
  io::write_file_atomic(root + "/.cache/throughput.json", j.dump(2) + "\n");
  out.source = std::string("measured now (") + date + ")";
  return out;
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

std::pair<double, int> machine_load() {
  double load = 0;
  if (std::ifstream in("/proc/loadavg"); in) in >> load;
  return {load, static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))};
}

}  // namespace vb::pipeline

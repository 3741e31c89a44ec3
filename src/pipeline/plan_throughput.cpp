// The machine the plan prices its cost on: the cached per-particle-step throughput, its calibration (a short
// driven run of the default bed on this thread's CPU clock) and the load the runs will share the cores with.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <thread>

#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/schedule.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {

std::optional<Throughput> read_throughput(const std::string& root) {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const nlohmann::json j = read_json(root + "/.cache/throughput.json");
  if (j.is_object() && j.value("host", "") == host && j.contains("ns_per_particle_step"))
    return Throughput{j["ns_per_particle_step"].get<double>(),
                      "measured " + j.value("date", std::string("earlier"))};
  return std::nullopt;
}

Throughput calibrate_throughput(const std::string& root) {
  const Resolved r = resolve(scene::default_scene());
  dem::World w(r.params, r.initial_particles());
  // Past the fall of the generated bed (rebuild after rebuild) into the driven state the runs spend their
  // time in, then steps on this thread's CPU clock (the machine's load is priced separately).
  const std::int64_t spc = r.params.steps_per_cycle();
  Timeline t;
  t.settle_steps = std::llround(0.3 / r.params.dt);
  t.measure_start = t.measure_end = 10 * spc;
  t.end = std::int64_t{1} << 60;
  Schedule sch(w, t);
  sch.run(t.measure_start);
  auto cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double t0 = cpu();
  const std::int64_t s0 = w.step_count();
  while (cpu() - t0 < 1.5) sch.run(w.drive_step() + 1000);
  const std::int64_t n = w.step_count() - s0;
  const double ns = 1e9 * (cpu() - t0) / (static_cast<double>(n) * static_cast<double>(w.particles().size()));
  char host[256] = {0}, date[32];
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  io::make_dirs(root + "/.cache");
  io::write_file_atomic(root + "/.cache/throughput.json", nlohmann::json{{"host", host},
                                                                         {"ns_per_particle_step", ns},
                                                                         {"date", date},
                                                                         {"steps", n},
                                                                         {"clock", "thread CPU time"},
                                                                         {"bed", "default scene, driven"}}
                                                                  .dump(2) +
                                                              "\n");
  return {ns, std::string("measured now (") + date + ")"};
}

std::pair<double, int> machine_load() {
  double load = 0;
  if (std::ifstream in("/proc/loadavg"); in) in >> load;
  return {load, static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))};
}

}  // namespace vb::pipeline

// `vibrobed bench accuracy`: what a smaller time step or another integrator buys, and what it costs.
// For each integrator and t_c/dt: (1) binary collisions of every pair type at e = 0.9 and 0.7 over random
// contact phases — restitution and contact-time errors against the closed form, largest overlap; (2) a
// vibrated bed — momentum- and energy-balance residuals and observables (centre-of-mass height, intruder
// height) against the finest setting, each with its statistical error; (3) the cost: ns per particle-step and
// wall s per simulated s. The statistics axis (standard errors against simulated time) is
// bench_accuracy_stats.cpp; `--only` runs one part.
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/bench.hpp"
#include "bench/bench_accuracy_stats.hpp"
#include "core/block_error.hpp"
#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "io/png.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/schedule.hpp"
#include "render/canvas.hpp"
#include "render/plot.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"
#include "stats/claims.hpp"

namespace vb::bench {
namespace {

dem::World world_of(const std::string& text) {
  const pipeline::Resolved r = pipeline::resolve(scene::load_scene_text(text, "<bench accuracy>"));
  return dem::World(r.params, r.initial_particles());
}

std::string header(const std::string& integrator, double n) {
  std::ostringstream t;
  t.precision(17);
  t << "[run]\nintegrator = \"" << integrator << "\"\ntc_over_dt = " << n << "\nmax_overlap = 0.5\n";
  return t.str();
}

struct CollisionStats {
  double mean_e_error[2] = {0, 0};  // relative |mean e_meas / e − 1|, worst pair type; [0] e = 0.9, [1] 0.7
  double worst_e_error = 0;         // relative, any single collision
  double mean_tc_error = 0;         // relative, of the mean contact time
  double max_overlap = 0;           // of the smaller diameter
};

// Head-on collisions at 0.3 m/s along random directions, the start offset by a fraction of one step's travel
// so that contact begins at every phase of the step grid.
CollisionStats collisions(const std::string& integrator, double n, int per_case, Rng& rng) {
  CollisionStats out;
  int cases = 0;
  const double v = 0.3;
  for (int type = 0; type < 5; ++type) {
    for (double e : {0.9, 0.7}) {
      const bool floor = type >= 3;
      const int sa = (type == 2 || type == 4) ? 1 : 0, sb = (type == 1 || type == 2) ? 1 : 0;
      const double ra = sa ? 0.003 : 0.001, rb = sb ? 0.003 : 0.001;
      double e_sum = 0, tc_sum = 0, tc_exact = 0;
      for (int k = 0; k < per_case; ++k) {
        const double th = rng.uniform(0, 2 * M_PI);
        auto text = [&](double gap) {
          std::ostringstream t;
          t.precision(17);
          t << header(integrator, n)
            << "[drive]\nenabled = false\ngravity = 0\n[contact]\nrestitution = " << e << "\n";
          const char* sp[2] = {"host", "intruder"};
          if (floor) {
            t << "[[particle]]\nspecies = \"" << sp[sa] << "\"\nx = 0.1\nz = " << ra + gap << "\nvz = " << -v
              << "\n";
          } else {
            const double d = ra + rb + gap, nx = std::cos(th), nz = std::sin(th);
            t << "[[particle]]\nspecies = \"" << sp[sa] << "\"\nx = " << 0.1 + 0.5 * d * nx
              << "\nz = " << 0.05 + 0.5 * d * nz << "\nvx = " << -0.5 * v * nx << "\nvz = " << -0.5 * v * nz
              << "\n";
            t << "[[particle]]\nspecies = \"" << sp[sb] << "\"\nx = " << 0.1 - 0.5 * d * nx
              << "\nz = " << 0.05 - 0.5 * d * nz << "\nvx = " << 0.5 * v * nx << "\nvz = " << 0.5 * v * nz
              << "\n";
          }
          return t.str();
        };
        const double dt = scene::make_world_params(scene::load_scene_text(text(2e-4), "<probe>")).dt;
        // Stratified contact phases (k + ½)/K of a step: the mean over K then converges like a quadrature.
        dem::World w = world_of(text(2e-4 + (k + 0.5) / per_case * v * dt));
        const auto& p = w.particles();
        auto normal = [&](double& gap, double& vn) {
          if (floor) {
            gap = p.z[0] - p.radius[0];
            vn = p.vz[0];
            return;
          }
          const double dx = p.x[0] - p.x[1], dz = p.z[0] - p.z[1], r = std::hypot(dx, dz);
          gap = r - p.radius[0] - p.radius[1];
          vn = ((p.vx[0] - p.vx[1]) * dx + (p.vz[0] - p.vz[1]) * dz) / r;
        };
        double gap, vn;
        normal(gap, vn);
        const double v_in = vn;
        int steps_in = 0;
        bool touched = false;
        // Undriven, at most 10⁶ steps; the probe stops the run when the contact is over.
        pipeline::Timeline tl;
        tl.settle_steps = 1000000;
        tl.drive = false;
        pipeline::Schedule sch(w, tl);
        pipeline::FunctionSink probe(pipeline::Trigger::always(), [&](const pipeline::Schedule& sc) {
          normal(gap, vn);
          if (gap < 0) {
            ++steps_in;
            touched = true;
          } else if (touched) {
            sc.request_stop();
          }
        });
        sch.add(probe);
        sch.run();
        const double e_meas = -vn / v_in;
        e_sum += e_meas;
        tc_sum += steps_in * w.params().dt;
        out.worst_e_error = std::max(out.worst_e_error, std::fabs(e_meas / e - 1));
        out.max_overlap = std::max(out.max_overlap, w.counters().worst_overlap.ratio);
        const dem::PairCoeffs& c = floor ? w.params().floor[sa] : w.params().pair_of(sa, sb);
        tc_exact = c.contact_time;
      }
      double& m = out.mean_e_error[e < 0.8 ? 1 : 0];
      m = std::max(m, std::fabs(e_sum / per_case / e - 1));
      out.mean_tc_error = std::max(out.mean_tc_error, std::fabs(tc_sum / per_case / tc_exact - 1));
      ++cases;
    }
  }
  return out;
}

// One replica of the bed: its per-cycle means averaged over the measured cycles, and what it cost.
struct BedReplica {
  double force_ratio = 0, com_height = 0, intruder_height = 0;  // floor force / weight; m; m
  double energy_residual = 0;
  double cpu_seconds = 0, particle_steps = 0, sim_seconds = 0;
};

// A 10-layer bed 40 mm wide (200 hosts, one intruder) at Γ = 3.6, e = 0.9, started from seed `seed`.
BedReplica bed_replica(const std::string& integrator, double n, double seconds, std::uint64_t seed) {
  dem::World w = world_of(header(integrator, n) + "seed = " + std::to_string(seed) +
                          "\n[bed]\nhosts = 200\nwidth = 0.04\n[intruders]\ncount = 1\n");
  const std::int64_t spc = w.params().steps_per_cycle();
  const auto cycles = static_cast<std::int64_t>(std::llround(seconds / w.params().period()));
  pipeline::Timeline tl;
  tl.settle_steps = std::llround(0.3 / w.params().dt);
  tl.measure_start = 20 * spc;
  tl.measure_end = tl.end = tl.measure_start + cycles * spc;
  // Every measured slice adds to the means of the heights (20 slices per cycle, `cycles` cycles).
  double zc = 0, zi = 0;
  const auto& p = w.particles();
  const Index big = w.neighbors().large().at(0);
  const double per_sample = 1.0 / (20.0 * static_cast<double>(cycles));
  auto sample = [&](const pipeline::Schedule&) {
    double m = 0;
    for (Index i = 0; i < p.size(); ++i) m += p.mass[i] * p.z[i];
    zc += m / w.total_mass() * per_sample;
    zi += p.z[big] * per_sample;
  };
  pipeline::FunctionSink slices(pipeline::Trigger::measured_slices(), sample,
                                {.ledger = true, .intruder_impulse = false});
  pipeline::Schedule sch(w, tl);
  sch.add(slices);
  sch.run(tl.measure_start);  // the bring-up; measurement has begun (the ledger on and reset)
  const double e0 = w.energy(), t0 = thread_cpu_seconds();
  sch.run();
  BedReplica b;
  b.cpu_seconds = thread_cpu_seconds() - t0;
  b.sim_seconds = static_cast<double>(cycles) * w.params().period();
  b.particle_steps = static_cast<double>(cycles * spc) * static_cast<double>(p.size());
  const auto& l = w.ledger();
  b.force_ratio = l.floor_impulse_z / b.sim_seconds / (w.total_mass() * w.params().gravity);
  b.com_height = zc;
  b.intruder_height = zi;
  b.energy_residual = (l.floor_work - l.dissipated - (w.energy() - e0)) / l.floor_work;
  return b;
}

struct BedStats {
  // Means over the replicas, each error the replicas' spread / √R (R − 1 degrees of freedom): independent
  // starts make the error right however slowly a quantity wanders within a run (the intruder's height does
  // over tens of seconds, longer than any block a short run holds).
  MeanError force_ratio, com_height, intruder_height;
  double energy_residual = 0;  // the mean over the replicas
  double ns_per_particle_step = 0, wall_per_sim_second = 0;
  int replicas = 0;
};

MeanError replica_mean(const std::vector<double>& x) {
  MeanError r;
  r.n = x.size();
  for (double v : x) r.mean += v / static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - r.mean) * (v - r.mean);
  if (x.size() > 1)
    r.error = std::sqrt(ss / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()));
  r.n_effective = static_cast<double>(x.size());
  return r;
}

// `replicas` independent replicas (seeds 1 … R) of `seconds` measured each.
BedStats bed(const std::string& integrator, double n, double seconds, int replicas) {
  std::vector<double> force, com, intr;
  BedStats b;
  double cpu = 0, steps = 0, sim = 0;
  for (int k = 1; k <= replicas; ++k) {
    const BedReplica r = bed_replica(integrator, n, seconds, static_cast<std::uint64_t>(k));
    force.push_back(r.force_ratio);
    com.push_back(r.com_height);
    intr.push_back(r.intruder_height);
    b.energy_residual += r.energy_residual / replicas;
    cpu += r.cpu_seconds;
    steps += r.particle_steps;
    sim += r.sim_seconds;
  }
  b.force_ratio = replica_mean(force);
  b.com_height = replica_mean(com);
  b.intruder_height = replica_mean(intr);
  b.ns_per_particle_step = cpu / steps * 1e9;
  b.wall_per_sim_second = cpu / sim;
  b.replicas = replicas;
  return b;
}

// Two-sided p of a − b from two replica means (Welch's degrees of freedom), or of a alone (b = nullptr).
double welch_p(const MeanError& a, const MeanError* b) {
  const double ea = a.error, eb = b ? b->error : 0.0, e = std::hypot(ea, eb);
  if (!(e > 0)) return 1;
  const double d = a.mean - (b ? b->mean : 0.0);
  const double na = static_cast<double>(a.n) - 1, nb = b ? static_cast<double>(b->n) - 1 : 1;
  const double nu = std::pow(e, 4) / (std::pow(ea, 4) / na + (b ? std::pow(eb, 4) / nb : 0.0));
  return 2 * (1 - stats::student_t_cdf(std::fabs(d) / e, nu));
}

// Error against cost, one curve per integrator, the default marked: log10 of the mean restitution error at
// e = 0.7 (the larger of the two) against log10 of wall seconds per simulated second of the bed.
void plot_error_vs_cost(const std::string& path, const std::vector<std::string>& integrators,
                        const std::vector<double>& cost, const std::vector<double>& error,
                        const std::vector<double>& tc_over_dt, std::size_t per_integrator) {
  render::Canvas c;
  const int w = 900, h = 600;
  c.begin(w, h, render::Rgba::hex(0xffffff));
  std::vector<render::Curve> curves;
  const unsigned colours[] = {0x1f77b4, 0xd62728, 0x2ca02c};
  for (std::size_t k = 0; k < integrators.size(); ++k) {
    render::Curve cv;
    cv.colour = render::Rgba::hex(colours[k % 3]);
    cv.markers = true;
    cv.dashed = k > 0;
    cv.label = integrators[k];
    for (std::size_t i = 0; i < per_integrator; ++i) {
      cv.x.push_back(std::log10(cost[k * per_integrator + i]));
      cv.y.push_back(std::log10(std::max(error[k * per_integrator + i], 1e-9)));
    }
    curves.push_back(cv);
  }
  for (std::size_t i = 0; i < per_integrator; ++i) {
    if (tc_over_dt[i] != 50) continue;
    render::Curve d;
    d.colour = render::Rgba::hex(0x000000);
    d.markers = true;
    d.width = 6;
    d.label = "default: velocity_verlet, t_c/dt = 50";
    d.x = {std::log10(cost[i])};
    d.y = {std::log10(std::max(error[i], 1e-9))};
    curves.push_back(d);
  }
  render::AxesSpec ax;
  ax.px = {90, 50, w - 130.0f, h - 130.0f};
  double x0 = 1e9, x1 = -1e9;
  for (const auto& cv : curves)
    for (double v : cv.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
  ax.x0 = x0 - 0.1;
  ax.x1 = x1 + 0.1;
  const auto [y0, y1] = render::curves_y_range(curves, 0.08, false);
  ax.y0 = y0;
  ax.y1 = y1;
  ax.xlabel = "log10 cost [wall s per simulated s, 200-disk bed, one core]";
  ax.ylabel = "log10 mean |Δe/e| at e = 0.7";
  ax.title = "vibrobed bench accuracy: restitution error against cost";
  ax.zero_line = false;
  render::draw_axes(c.overlay(), ax, curves);
  io::write_png(path, c.finish());
}

struct SweepResult {
  nlohmann::json rows;
  double recommended = 0;  // t_c/dt, 0: none met the criteria
  std::string markdown;
};

struct SweepRow {
  std::string integrator;
  double n;
  CollisionStats c;
  BedStats b;
};

// The bed per setting: R independent replicas of `seconds` measured each (R × seconds in all, as the one 20 s
// run before, whose intruder-height error came from blocks shorter than the intruder's wandering).
struct BedPlan {
  int replicas;
  double seconds;
  double measured() const { return replicas * seconds; }
};

// value ± error; a difference whose two-sided p (Student t, the replicas' degrees of freedom) is above 5 % is
// marked as within the noise.
std::string pm(double v, double e, double p, double scale, const char* fmt) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, v * scale, e * scale);
  return std::string(buf) + (p > 0.05 ? " (noise)" : "");
}

// One row of the table (JSON and markdown) against the finest setting `fine`.
void sweep_row(const SweepRow& r, const SweepRow& fine, const BedPlan& bp, nlohmann::json& out,
               std::ostringstream& md) {
  const double paper_seconds = 2000;  // "a few thousand seconds" per condition
  const double paper_factor = std::sqrt(bp.measured() / paper_seconds);
  const double dcom = r.b.com_height.mean - fine.b.com_height.mean;
  const double dcom_err = std::hypot(r.b.com_height.error, fine.b.com_height.error);
  const double dint = r.b.intruder_height.mean - fine.b.intruder_height.mean;
  const double dint_err = std::hypot(r.b.intruder_height.error, fine.b.intruder_height.error);
  MeanError residual = r.b.force_ratio;
  residual.mean -= 1;
  const bool self = &r == &fine;
  const double force_p = welch_p(residual, nullptr),
               com_p = self ? 1 : welch_p(r.b.com_height, &fine.b.com_height),
               int_p = self ? 1 : welch_p(r.b.intruder_height, &fine.b.intruder_height);
  out.push_back({{"integrator", r.integrator},
                 {"tc_over_dt", r.n},
                 {"restitution_mean_error_e09", r.c.mean_e_error[0]},
                 {"restitution_mean_error_e07", r.c.mean_e_error[1]},
                 {"restitution_worst_error", r.c.worst_e_error},
                 {"contact_time_error", r.c.mean_tc_error},
                 {"max_overlap_over_d", r.c.max_overlap},
                 {"momentum_residual", residual.mean},
                 {"momentum_residual_error", residual.error},
                 {"energy_residual", r.b.energy_residual},
                 {"com_height_m", r.b.com_height.mean},
                 {"com_height_error_m", r.b.com_height.error},
                 {"com_height_vs_finest_m", dcom},
                 {"com_height_vs_finest_error_m", dcom_err},
                 {"com_height_vs_finest_p", com_p},
                 {"com_height_paper_length_error_m", r.b.com_height.error * paper_factor},
                 {"intruder_height_m", r.b.intruder_height.mean},
                 {"intruder_height_error_m", r.b.intruder_height.error},
                 {"intruder_height_vs_finest_m", dint},
                 {"intruder_height_vs_finest_error_m", dint_err},
                 {"intruder_height_vs_finest_p", int_p},
                 {"ns_per_particle_step", r.b.ns_per_particle_step},
                 {"wall_seconds_per_sim_second", r.b.wall_per_sim_second},
                 {"bed_seconds", bp.measured()},
                 {"bed_replicas", bp.replicas},
                 {"bed_seconds_per_replica", bp.seconds}});
  char line[512];
  std::snprintf(line, sizeof line,
                "| %s | %g | %.2e | %.2e | %.2e | %.2e | %.4f | %s | %.2e | %s | %s | %.2f | %.3f |\n",
                r.integrator.c_str(), r.n, r.c.mean_e_error[0], r.c.mean_e_error[1], r.c.worst_e_error,
                r.c.mean_tc_error, r.c.max_overlap,
                pm(residual.mean, residual.error, force_p, 1, "%.1e ± %.1e").c_str(), r.b.energy_residual,
                pm(dcom, dcom_err, com_p, 1e6, "%.1f ± %.1f").c_str(),
                pm(dint, dint_err, int_p, 1e6, "%.0f ± %.0f").c_str(), r.b.ns_per_particle_step,
                r.b.wall_per_sim_second);
  md << line;
}

// Recommendation: the cheapest velocity-Verlet setting whose systematic errors are below what a paper-length
// run could resolve or what the inputs are known to: restitution (mean over contact phases, worst pair type)
// below 0.1 % at e = 0.9 and 0.5 % at e = 0.7 — an order below the ±1 % to which e of real grains is known —,
// energy bookkeeping closing to 0.5 %, and the bed's centre-of-mass height not distinguishable from the
// finest setting's (p > 5 %). The intruder height is reported, not used: its replicas' spread makes its error
// right, but it is a slow observable of a short start, not a bias of the integrator.
const SweepRow* recommend(const std::vector<SweepRow>& rows, const SweepRow& fine) {
  for (const auto& r : rows) {
    if (r.integrator != "velocity_verlet") continue;
    const bool com_ok = &r == &fine || welch_p(r.b.com_height, &fine.b.com_height) > 0.05;
    if (r.c.mean_e_error[0] < 1e-3 && r.c.mean_e_error[1] < 5e-3 && std::fabs(r.b.energy_residual) < 5e-3 &&
        com_ok)
      return &r;
  }
  return nullptr;
}

SweepResult sweep(const AccuracyOptions& o) {
  const std::vector<double> ns = {10, 20, 35, 50, 100, 200};
  const std::vector<std::string> integrators = {"velocity_verlet", "gear5"};
  const BedPlan bp = o.quick ? BedPlan{4, 1.0} : BedPlan{10, 2.0};
  const int per_case = o.quick ? 16 : 48;
  std::vector<SweepRow> rows;
  for (const auto& in : integrators) {
    for (double n : ns) {
      Rng rng(1000 + static_cast<std::uint64_t>(n));
      SweepRow r{in, n, collisions(in, n, per_case, rng), bed(in, n, bp.seconds, bp.replicas)};
      std::fprintf(stderr, "  %s t_c/dt = %g: mean |Δe/e| %.2e, bed %.2f ns per particle-step\n", in.c_str(),
                   n, r.c.mean_e_error[0], r.b.ns_per_particle_step);
      rows.push_back(r);
    }
  }
  // The finest velocity-Verlet setting is the reference for the bed observables.
  const SweepRow& fine = rows[ns.size() - 1];
  nlohmann::json out = nlohmann::json::array();
  std::ostringstream md;
  md << "| integrator | t_c/dt | mean \\|Δe/e\\| e=0.9 | mean \\|Δe/e\\| e=0.7 | worst \\|Δe/e\\| | "
        "\\|Δt_c/t_c\\| | max overlap/d | floor force/weight − 1 | "
        "energy residual | Δ centre-of-mass height vs finest (µm) | Δ intruder height vs finest (µm) | "
        "ns/particle-step | "
        "wall s per sim s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) sweep_row(r, fine, bp, out, md);
  const SweepRow* pick = recommend(rows, fine);
  md << "\nRecommended: "
     << (pick ? "velocity_verlet, t_c/dt = " + std::to_string(static_cast<int>(pick->n))
              : "none met the criteria")
     << " (cheapest setting with mean restitution error < 0.1 % at e = 0.9 and < 0.5 % at e = 0.7 for every "
        "pair type, energy balance closing to 0.5 %, and centre-of-mass height not distinguishable (p > 5 %) "
        "from velocity Verlet at t_c/dt = 200). Bed: 200 hosts, 40 mm, one intruder, "
     << bp.replicas << " independent replicas × " << bp.seconds
     << " simulated s per setting, every error the replicas' spread / √" << bp.replicas
     << " (ν = " << bp.replicas - 1
     << "; (noise): two-sided p > 5 %, Welch); paper-length (2000 s) errors are √(" << bp.measured()
     << "/2000) × these for the fast observables.\n";
  if (!o.plot.empty()) {
    std::vector<double> cost, err;
    for (const auto& r : rows) {
      cost.push_back(r.b.wall_per_sim_second);
      err.push_back(r.c.mean_e_error[1]);
    }
    plot_error_vs_cost(o.plot, integrators, cost, err, ns, ns.size());
  }
  return {out, pick ? pick->n : 0.0, md.str()};
}

// The plan's data file: the quantities measured now replace theirs; with one quantity measured (--only halo
// or force) the other's fit and rows are kept from FILE when it holds them for the same bed and blocks.
nlohmann::json merge_plan_data(const std::string& path, const nlohmann::json& now) {
  if (now["fits"].size() > 1 || !io::file_exists(path)) return now;
  const auto bytes = io::read_file(path);
  const nlohmann::json old = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (old.is_discarded() || !old.is_object() || !old.contains("fits") || !old["fits"].is_object()) return now;
  auto bed = [](const nlohmann::json& j) {
    nlohmann::json b = j.value("bed", nlohmann::json::object());
    b.erase("overrides");
    return b;
  };
  if (bed(old) != bed(now) ||
      old.value("block_cycles_by_level", nlohmann::json()) != now["block_cycles_by_level"])
    throw Error(path +
                " holds a curve measured on another bed or with other blocks: measure both quantities "
                "(--only stats) or write to another file");
  nlohmann::json d = now;
  for (const char* q : {kHaloQuantity, kForceQuantity}) {
    if (d["fits"].contains(q) || !old["fits"].contains(q)) continue;
    d["fits"][q] = old["fits"][q];
    if (old.contains("cost") && old["cost"].contains(q)) d["cost"][q] = old["cost"][q];
    for (const auto& r : old.value("rows", nlohmann::json::array()))
      if (r.value("quantity", "") == q) d["rows"].push_back(r);
    for (const auto& t : old.value("targets", nlohmann::json::array()))
      if (t.value("quantity", "") == q) d["targets"].push_back(t);
    d["measured_" + std::string(q)] =
        old.value("measured_" + std::string(q), old.value("measured", std::string()));
  }
  return d;
}

void write_plan_data(const std::string& path, nlohmann::json d) {
  d["what"] =
      "standard error against simulated time, sigma(T) = sigma1 / sqrt(T): the curve vibrobed plan uses "
      "(written by vibrobed bench accuracy --write-plan-data)";
  const std::string parent = std::filesystem::path(path).parent_path().string();
  if (!parent.empty()) io::make_dirs(parent);
  io::write_file_atomic(path, d.dump(2) + "\n");
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw Error("cannot write " + path);
}

// Every option is checked before minutes of simulation start.
void check_options(const AccuracyOptions& o) {
  if (!o.only.empty() && o.only != "sweep" && o.only != "stats" && o.only != "halo" && o.only != "force")
    throw Error("--only '" + o.only +
                "': choose sweep (integrators × time steps), stats (error against "
                "simulated time), or one of its quantities, halo or force");
  const bool do_sweep = o.only.empty() || o.only == "sweep", do_stats = o.only != "sweep";
  if (!do_stats)
    for (const auto& [flag, v] : {std::pair{"--stats-markdown", o.stats_markdown},
                                  {"--stats-plot", o.stats_plot},
                                  {"--write-plan-data", o.plan_data}})
      if (!v.empty()) throw Error(std::string(flag) + " needs the statistics part: drop --only sweep");
  if (!do_stats && !o.sets.empty()) throw Error("--set applies to the statistics part: drop --only sweep");
  if (!do_sweep && (!o.markdown.empty() || !o.plot.empty()))
    throw Error("--markdown and --plot are the sweep's table and plot: with --only " + o.only +
                " use --stats-markdown and --stats-plot");
  if (o.stats_seconds < 0 || !std::isfinite(o.stats_seconds))
    throw Error("--stats-seconds must be a positive number of simulated seconds, e.g. 200");
  if (!o.from_data.empty()) {
    if (!o.only.empty() || !o.markdown.empty() || !o.plot.empty() || !o.sets.empty() || o.quick ||
        o.stats_seconds > 0)
      throw Error(
          "--from-data simulates nothing: give it with --stats-markdown, --stats-plot and "
          "--write-plan-data only");
    if (!io::file_exists(o.from_data)) throw Error("--from-data " + o.from_data + " does not exist");
  }
}

// --from-data: the statistics table, plot and plan data redrawn from a data file's rows.
int redraw_from_data(const AccuracyOptions& o) {
  const auto bytes = io::read_file(o.from_data);
  const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  StatsCurve c;
  try {
    c = statistics_from_json(j.is_object() && j.contains("statistics") ? j["statistics"] : j);
  } catch (const Error& e) {
    throw Error("--from-data " + o.from_data + ": " + e.what());
  }
  const std::string smd = statistics_markdown(c);
  if (!o.stats_markdown.empty()) write_text(o.stats_markdown, smd);
  if (!o.stats_plot.empty()) plot_statistics_curve(o.stats_plot, c);
  if (!o.plan_data.empty()) {
    // The same rows, refitted and written in this bench's format; the dates of the measurements kept.
    nlohmann::json d = statistics_json(c);
    for (const auto& [k, v] : j.items())
      if (k.rfind("measured", 0) == 0) d[k] = v;
    write_plan_data(o.plan_data, d);
  }
  std::printf("%s", o.json ? (statistics_json(c).dump(2) + "\n").c_str() : smd.c_str());
  return 0;
}

// The statistics part: error against simulated time, its table, plot and plan data; returns its markdown.
std::string statistics_part(const AccuracyOptions& o, nlohmann::json& out) {
  StatsCurveOptions so;
  so.sets = o.sets;
  // --quick: 20 s per quantity, shortest blocks 15 cycles (0.5 s), so that 5, 10 and 20 s have 8 blocks or
  // more (~3.5 minutes for the three beds); otherwise 6400 cycles (213 s, ~40 minutes), shortest blocks the
  // scene's 50 cycles. Blocks up to 16× longer check the block length against the correlation time.
  so.seconds = o.stats_seconds > 0 ? o.stats_seconds : o.quick ? 20.0 : 6400.0 / 30.0;
  so.block_cycles = o.quick ? 15 : 0;
  so.progress = true;  // on stderr, beside the JSON or markdown on stdout
  so.halo = o.only != "force";
  so.force = o.only != "halo";
  StatsCurve c = measure_statistics_curve(so);
  const nlohmann::json sj = statistics_json(c);
  if (!o.plan_data.empty()) {
    char date[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
    nlohmann::json d = merge_plan_data(o.plan_data, sj);
    d["measured"] = date;
    for (const auto& [q, fit] : sj["fits"].items()) d["measured_" + q] = date;
    write_plan_data(o.plan_data, d);
    // The table and the plot show what the plan will use (a quantity kept from the file included).
    if (d["fits"].size() > sj["fits"].size()) c = statistics_from_json(d);
  }
  const std::string smd = statistics_markdown(c);
  if (!o.stats_markdown.empty()) write_text(o.stats_markdown, smd);
  if (!o.stats_plot.empty()) plot_statistics_curve(o.stats_plot, c);
  out["statistics"] = sj;
  return smd;
}

}  // namespace

int bench_accuracy(const AccuracyOptions& o) {
  check_options(o);
  if (!o.from_data.empty()) return redraw_from_data(o);
  nlohmann::json out = nlohmann::json::object();
  std::string md;
  if (o.only.empty() || o.only == "sweep") {
    SweepResult s = sweep(o);
    if (!o.markdown.empty()) write_text(o.markdown, s.markdown);
    out["rows"] = s.rows;
    out["recommended_tc_over_dt"] = s.recommended;
    md += s.markdown;
  }
  if (o.only != "sweep") md += (md.empty() ? "" : "\n") + statistics_part(o, out);
  if (o.json)
    std::printf("%s\n", out.dump(2).c_str());
  else
    std::printf("%s", md.c_str());
  return 0;
}

}  // namespace vb::bench

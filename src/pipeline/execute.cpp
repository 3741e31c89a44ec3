#include "pipeline/execute.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <thread>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/npy.hpp"
#include "io/png.hpp"
#include "io/run_lock.hpp"
#include "io/vti.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/output_sinks.hpp"
#include "pipeline/trajectory.hpp"
#include "render/canvas.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {
namespace {

using WallClock = std::chrono::steady_clock;

// DIR/summary.json with a new "stats" object (the run itself was done before).
void update_summary_stats(const std::string& dir, const nlohmann::json& stats) {
  const std::string path = dir + "/summary.json";
  nlohmann::json j = nlohmann::json::object();
  if (io::file_exists(path)) {
    const auto bytes = io::read_file(path);
    j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
    if (!j.is_object()) throw Error(path + " is not valid JSON; remove it and run again");
  }
  j["stats"] = stats;
  io::write_file_atomic(path, j.dump(2) + "\n");
}

// The fields of a [[export]] format = "npy": exactly those named (all when none are), values and errors, with
// an index of what was copied.
void export_fields(const FieldExportJob& e, const std::string& dir, bool quiet) {
  if (e.spec.format == "vti") {
    // The maps of DIR/fields as VTK images: those named, else every map.
    std::size_t files = 0, maps = 0;
    for (const Field& f : io::read_fields(dir)) {
      const bool named = std::find(e.spec.fields.begin(), e.spec.fields.end(), f.name) != e.spec.fields.end();
      if (!(e.spec.fields.empty() ? io::is_vti_map(f) : named)) continue;
      files += io::write_vti_map(e.dir, f).size();
      ++maps;
    }
    if (!quiet)
      std::printf("  %s (%zu maps, %zu files: .vti per slice, .pvd per map)\n", e.dir.c_str(), maps, files);
    return;
  }
  const std::vector<std::string> files = io::copy_fields(dir, e.dir, e.spec.fields);
  if (!quiet) std::printf("  %s (%zu files: values, errors, index.json)\n", e.dir.c_str(), files.size());
}

}  // namespace

PlanOptions plan_options_for(const std::string& dir) {
  PlanOptions po;
  po.root = std::filesystem::path(dir).parent_path().string();
  if (po.root.empty()) po.root = ".";
  po.throughput = read_throughput(po.root);
  const auto [load, cores] = machine_load();
  po.load = load;
  po.cores = cores;
  return po;
}

Plan plan_for(const scene::SceneDef& s, const std::string& dir, PlanOptions po) {
  Plan p = make_plan(s, dir, po);
  if (po.throughput) return p;
  po.throughput = calibrate_throughput(po.root);
  return make_plan(s, dir, po);
}

int execute(const Plan& p, const ExecuteOptions& o) {
  const auto t_all = WallClock::now();
  // The run folder is this process's while the plan runs (the primary trajectory writes under this lock).
  const io::RunLock lock(p.dir);
  nlohmann::json pj = plan_json(p);
  io::write_file_atomic(p.dir + "/plan.json", pj.dump(2) + "\n");
  nlohmann::json measured = nlohmann::json::object();
  auto write_measured = [&] {
    measured["wall_s"] = wall_seconds_since(t_all);
    pj["measured"] = measured;
    io::write_file_atomic(p.dir + "/plan.json", pj.dump(2) + "\n");
  };

  const TrajectoryJob& primary = p.trajectories[0];
  const TrajectoryJob* refjob = p.reference ? &p.trajectories[1] : nullptr;
  const scene::SceneDef& sc = primary.scene.scene;

  // One GL context for every frame and figure, made on this thread when the first needs it.
  std::optional<render::Canvas> canvas;
  auto gl = [&]() -> render::Canvas& {
    if (!canvas) {
      canvas.emplace();
      if (!o.quiet)
        std::printf("vibrobed: OpenGL %s on %s\n", canvas->gl().version().c_str(),
                    canvas->gl().renderer().c_str());
    }
    return *canvas;
  };

  // The reference: loaded when cached, else simulated beside the primary; whoever needs it waits for it.
  std::optional<SavedStats> ref;
  bool ref_ok = false;
  std::promise<void> ref_ready;
  std::shared_future<void> ref_future = ref_ready.get_future().share();
  auto reference = [&]() -> const SavedStats* {
    ref_future.wait();
    return ref_ok ? &*ref : nullptr;
  };

  // Every trajectory is made (its folder checked) before any simulation starts.
  std::unique_ptr<Trajectory> ref_t, prim_t;
  std::optional<WrittenAnalysis> analysis;
  // The reference is shared by every scene of the same bed (its cache entry): say so when another run is
  // computing it, and name the entry to delete when it cannot be read.
  auto bad_cache = [&](const Error& e) {
    return Error("the cached reference " + refjob->dir + " cannot be used (" + e.what() + "): delete " +
                 refjob->dir + " and run again, which recomputes it");
  };
  if (refjob)
    if (const auto h = io::RunLock::holder(refjob->dir))
      throw Error("the reference this scene needs (" + refjob->dir +
                  ", shared by scenes of the same bed) is " + "being computed by another run (" + *h +
                  "): run this again when that run is done, and the " + "reference is read from the cache");
  if (refjob && !refjob->skip) {
    TrajectoryOptions to;
    to.dir = refjob->dir;
    to.resume = refjob->resume;
    to.stop = o.stop;
    to.analyse = [dir = refjob->dir, physics = refjob->scene.physics_toml](const stats::StatsSet& set,
                                                                           Outcome) {
      return write_analysis(dir, set, nullptr, physics).json;
    };
    try {
      ref_t = std::make_unique<Trajectory>(refjob->scene, to);
    } catch (const Error& e) {
      if (!refjob->resume) throw;
      throw bad_cache(e);  // its checkpoint
    }
  } else if (refjob) {
    try {
      ref.emplace(load_reference(refjob->dir, primary.scene.physics_toml, *primary.scene.stats));
    } catch (const Error& e) {
      throw bad_cache(e);
    }
    ref_ok = true;
    ref_ready.set_value();
  } else {
    ref_ready.set_value();
  }
  if (!primary.skip) {
    TrajectoryOptions to;
    to.dir = p.dir;
    to.resume = primary.resume;
    to.end = primary.end;
    to.progress = to.report = !o.quiet;
    to.stop = o.stop;
    to.locked = true;
    if (p.analysis)
      to.analyse = [&](const stats::StatsSet& set, Outcome out) {
        // Interrupted: the statistics so far, without waiting for the reference.
        analysis = write_analysis(p.dir, set, out == Outcome::complete ? reference() : nullptr,
                                  primary.scene.physics_toml);
        return analysis->json;
      };
    prim_t = std::make_unique<Trajectory>(primary.scene, to);
  }

  // What rides on a trajectory.
  const MovieScene ms = MovieScene::of(sc);
  std::vector<std::unique_ptr<UnderlayFeed>> feeds;
  std::vector<std::unique_ptr<render::FieldSet>> folders;
  std::vector<std::unique_ptr<Sink>> riders;
  std::optional<render::FieldSet> fields;
  auto attach = [&](Trajectory& t, const TrajectoryJob& job) {
    for (int i : job.movies) {
      const MovieJob& m = p.movies[i];
      UnderlayFeed* feed = nullptr;
      if (m.underlay == UnderlaySource::final_stats) {
        feeds.push_back(std::make_unique<FixedFeed>(
            *fields, "statistics of " + std::to_string(sc.cycles) + " cycles (" + p.dir + ")"));
      } else if (m.underlay == UnderlaySource::folder) {
        folders.push_back(std::make_unique<render::FieldSet>(render::FieldSet::load(m.fields_dir)));
        feeds.push_back(std::make_unique<FixedFeed>(*folders.back(), "statistics of " + m.fields_dir));
      } else if (m.underlay == UnderlaySource::running_stats) {
        feeds.push_back(std::make_unique<RunningFeed>(*t.stats_sink(), reference, m.spec.underlay_cycles));
      }
      if (m.underlay != UnderlaySource::none) feed = feeds.back().get();
      auto sink = std::make_unique<MovieSink>(gl(), m, ms, feed, o.quiet);
      t.add(*sink);
      riders.push_back(std::move(sink));
    }
    for (int i : job.snapshots) {
      auto sink = std::make_unique<SnapshotSink>(p.snapshots[i], t.scene().params.dt, o.quiet);
      t.add(*sink);
      riders.push_back(std::move(sink));
    }
  };
  if (prim_t) attach(*prim_t, primary);

  // The reference beside the primary.
  const auto t_sim = WallClock::now();
  Outcome ref_out = Outcome::complete, prim_out = Outcome::complete;
  std::exception_ptr ref_err, prim_err;
  std::thread ref_thread;
  if (ref_t)
    ref_thread = std::thread([&] {
      try {
        ref_out = ref_t->run();
        if (ref_out == Outcome::complete) {
          ref.emplace(ref_t->saved());
          check_reference(*ref, primary.scene.physics_toml, *primary.scene.stats);
          ref_ok = true;
        }
      } catch (...) {
        ref_err = std::current_exception();
      }
      ref_ready.set_value();
    });
  try {
    if (prim_t) prim_out = prim_t->run();
  } catch (...) {
    prim_err = std::current_exception();
    if (ref_t) ref_t->schedule().request_stop();
  }
  if (ref_thread.joinable()) ref_thread.join();
  if (prim_err) std::rethrow_exception(prim_err);
  if (ref_err) {
    try {
      std::rethrow_exception(ref_err);
    } catch (const Error& e) {
      throw Error("reference run (" + refjob->dir + "): " + e.what());
    }
  }
  if (prim_out == Outcome::interrupted || ref_out == Outcome::interrupted) {
    write_measured();
    return 130;
  }
  if (prim_t || ref_t) measured["simulation_wall_s"] = wall_seconds_since(t_sim);

  // The analysis, once: done at the end of the primary's window, or now when only the reference ran, or read
  // back when nothing ran.
  if (p.analysis) {
    if (analysis) {
      fields.emplace(std::move(analysis->analysis.fields), p.dir);
    } else if (ref_t) {
      SavedStats run = load_stats(p.dir);
      WrittenAnalysis a = write_analysis(p.dir, run.set, ref_ok ? &*ref : nullptr, run.physics_toml);
      update_summary_stats(p.dir, a.json);
      if (!o.quiet) print_stats_report(a.json);
      fields.emplace(std::move(a.analysis.fields), p.dir);
    } else {
      fields.emplace(render::FieldSet::load(p.dir));
    }
  }

  const auto t_fig = WallClock::now();
  for (const FigureJob& f : p.figures) {
    std::optional<render::FieldSet> other;
    scene::FigureSpec spec = f.spec;
    if (!spec.with.empty() && !io::file_exists(spec.with + "/fields/index.json")) {
      // Planned as a prerequisite (plan.prerequisites): drawn with this run alone, said once more here.
      std::fprintf(stderr, "vibrobed: note: %s has no fields yet: %s drawn without its curve\n",
                   spec.with.c_str(), f.path.c_str());
      spec.with.clear();
      if (spec.labels.size() > 1) spec.labels.resize(1);
    }
    if (!spec.with.empty()) other.emplace(render::FieldSet::load(spec.with));
    const io::Image img = draw_figure(gl(), *fields, spec, other ? &*other : nullptr);
    const std::string path =
        f.named_by_bin ? p.dir + "/figures/" + figure_field(*fields, f.spec) + ".png" : f.path;
    io::make_dirs(std::filesystem::path(path).parent_path().string());
    io::write_png(path, img);
    if (!o.quiet) std::printf("  %s (%d×%d)\n", path.c_str(), img.width, img.height);
  }
  if (!p.figures.empty()) measured["figures_wall_s"] = wall_seconds_since(t_fig);
  for (const FieldExportJob& e : p.field_exports) export_fields(e, p.dir, o.quiet);

  // The passes: outputs that need the finished statistics, or that are missing from a finished run.
  const auto t_pass = WallClock::now();
  for (std::size_t i = 1; i < p.trajectories.size(); ++i) {
    const TrajectoryJob& job = p.trajectories[i];
    if (job.kind != TrajectoryJob::Kind::pass || job.skip) continue;
    TrajectoryOptions to;
    to.end = job.end;
    to.progress = !o.quiet;
    to.stop = o.stop;
    Trajectory t(job.scene, to);
    attach(t, job);
    if (!o.quiet) std::printf("vibrobed: %s\n", job.what.c_str());
    if (t.run() == Outcome::interrupted) {
      write_measured();
      return 130;
    }
  }
  if (p.trajectories.size() > 1 && p.trajectories.back().kind == TrajectoryJob::Kind::pass)
    measured["pass_wall_s"] = wall_seconds_since(t_pass);
  write_measured();
  if (!o.quiet)
    std::printf("vibrobed: %s done in %.0f s (estimated %.0f s); plan and measured cost in %s/plan.json\n",
                p.scene.c_str(), measured["wall_s"].get<double>(), p.wall_s, p.dir.c_str());
  return 0;
}

int execute_outputs(const RunOptions& opt, const scene::SceneDef& scene_in, const std::string& dir) {
  std::string note;
  const scene::SceneDef s = fit_blocks_to_length(scene_in, &note);
  if (!opt.quiet) std::printf("%s", note.c_str());
  const Plan plan = plan_for(s, dir, plan_options_for(dir));
  if (!opt.quiet) std::printf("%s", plan_text(plan).c_str());
  ExecuteOptions eo;
  eo.quiet = opt.quiet;
  eo.stop = interrupt_flag();
  return execute(plan, eo);
}

}  // namespace vb::pipeline

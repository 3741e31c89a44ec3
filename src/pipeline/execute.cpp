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

// One plan's execution, step by step (execute runs them in order): the reference, the primary trajectory
// with its riders, the simulation of both, the analysis, the figures and exports, the passes. Members are in
// the order the work makes them (the run lock first, released last).
class Execution {
 public:
  // The run folder is this process's while the plan runs (the primary trajectory writes under this lock).
  Execution(const Plan& p, const ExecuteOptions& o)
      : p_(p),
        o_(o),
        t_all_(WallClock::now()),
        lock_(p.dir),
        pj_(plan_json(p)),
        primary_job_(p.trajectories[0]),
        ref_job_(p.reference ? &p.trajectories[1] : nullptr),
        ref_future_(ref_ready_.get_future().share()) {
    io::write_file_atomic(p_.dir + "/plan.json", pj_.dump(2) + "\n");
  }

  // The reference: loaded when cached, else made to simulate beside the primary. Every trajectory is made
  // (its folder checked) before any simulation starts.
  void make_reference() {
    if (!ref_job_) {
      ref_ready_.set_value();
      return;
    }
    if (const auto h = io::RunLock::holder(ref_job_->dir))
      throw Error("the reference this scene needs (" + ref_job_->dir +
                  ", shared by scenes of the same bed) is " + "being computed by another run (" + *h +
                  "): run this again when that run is done, and the " + "reference is read from the cache");
    if (ref_job_->skip) {
      try {
        ref_.emplace(
            load_reference(ref_job_->dir, primary_job_.scene.physics_toml, *primary_job_.scene.stats));
      } catch (const Error& e) {
        throw bad_cache(e);
      }
      ref_ok_ = true;
      ref_ready_.set_value();
      return;
    }
    TrajectoryOptions to;
    to.dir = ref_job_->dir;
    to.resume = ref_job_->resume;
    to.stop = o_.stop;
    to.analyse = [dir = ref_job_->dir, physics = ref_job_->scene.physics_toml](const stats::StatsSet& set,
                                                                               Outcome) {
      return write_analysis(dir, set, nullptr, physics).json;
    };
    try {
      ref_t_ = std::make_unique<Trajectory>(ref_job_->scene, to);
    } catch (const Error& e) {
      if (!ref_job_->resume) throw;
      throw bad_cache(e);  // its checkpoint
    }
  }

  // The primary trajectory, analysed at the end of its window (the plan's analysis; interrupted: the
  // statistics so far, without waiting for the reference), with what rides on it.
  void make_primary() {
    if (primary_job_.skip) return;
    TrajectoryOptions to;
    to.dir = p_.dir;
    to.resume = primary_job_.resume;
    to.end = primary_job_.end;
    to.progress = to.report = !o_.quiet;
    to.stop = o_.stop;
    to.locked = true;
    if (p_.analysis)
      to.analyse = [this](const stats::StatsSet& set, Outcome out) {
        analysis_ = write_analysis(p_.dir, set, out == Outcome::complete ? reference() : nullptr,
                                   primary_job_.scene.physics_toml);
        return analysis_->json;
      };
    prim_t_ = std::make_unique<Trajectory>(primary_job_.scene, to);
    attach(*prim_t_, primary_job_);
  }

  // The reference beside the primary (two threads). Interrupted: checkpoints written.
  Outcome simulate() {
    const auto t_sim = WallClock::now();
    Outcome ref_out = Outcome::complete, prim_out = Outcome::complete;
    std::exception_ptr ref_err, prim_err;
    std::thread ref_thread;
    if (ref_t_) ref_thread = std::thread([&] { ref_out = run_reference(ref_err); });
    try {
      if (prim_t_) prim_out = prim_t_->run();
    } catch (...) {
      prim_err = std::current_exception();
      if (ref_t_) ref_t_->schedule().request_stop();
    }
    if (ref_thread.joinable()) ref_thread.join();
    if (prim_err) std::rethrow_exception(prim_err);
    if (ref_err) {
      try {
        std::rethrow_exception(ref_err);
      } catch (const Error& e) {
        throw Error("reference run (" + ref_job_->dir + "): " + e.what());
      }
    }
    if (prim_out == Outcome::interrupted || ref_out == Outcome::interrupted) return Outcome::interrupted;
    if (prim_t_ || ref_t_) measured_["simulation_wall_s"] = wall_seconds_since(t_sim);
    return Outcome::complete;
  }

  // The analysis, once: done at the end of the primary's window, or now when only the reference ran, or read
  // back when nothing ran.
  void analysis() {
    if (!p_.analysis) return;
    if (analysis_) {
      fields_.emplace(std::move(analysis_->analysis.fields), p_.dir);
    } else if (ref_t_) {
      SavedStats run = load_stats(p_.dir);
      WrittenAnalysis a = write_analysis(p_.dir, run.set, ref_ok_ ? &*ref_ : nullptr, run.physics_toml);
      update_summary_stats(p_.dir, a.json);
      if (!o_.quiet) print_stats_report(a.json);
      fields_.emplace(std::move(a.analysis.fields), p_.dir);
    } else {
      fields_.emplace(render::FieldSet::load(p_.dir));
    }
  }

  void figures() {
    const auto t_fig = WallClock::now();
    for (const FigureJob& f : p_.figures) figure(f);
    if (!p_.figures.empty()) measured_["figures_wall_s"] = wall_seconds_since(t_fig);
  }

  void exports() {
    for (const FieldExportJob& e : p_.field_exports) export_fields(e, p_.dir, o_.quiet);
  }

  // The passes: outputs that need the finished statistics, or that are missing from a finished run.
  Outcome passes() {
    const auto t_pass = WallClock::now();
    for (std::size_t i = 1; i < p_.trajectories.size(); ++i) {
      const TrajectoryJob& job = p_.trajectories[i];
      if (job.kind != TrajectoryJob::Kind::pass || job.skip) continue;
      TrajectoryOptions to;
      to.end = job.end;
      to.progress = !o_.quiet;
      to.stop = o_.stop;
      Trajectory t(job.scene, to);
      attach(t, job);
      if (!o_.quiet) std::printf("vibrobed: %s\n", job.what.c_str());
      if (t.run() == Outcome::interrupted) return Outcome::interrupted;
    }
    if (p_.trajectories.size() > 1 && p_.trajectories.back().kind == TrajectoryJob::Kind::pass)
      measured_["pass_wall_s"] = wall_seconds_since(t_pass);
    return Outcome::complete;
  }

  // Exit status 130: what was measured so far goes into plan.json.
  int interrupted() {
    write_measured();
    return 130;
  }

  int done() {
    write_measured();
    if (!o_.quiet)
      std::printf("vibrobed: %s done in %.0f s (estimated %.0f s); plan and measured cost in %s/plan.json\n",
                  p_.scene.c_str(), measured_["wall_s"].get<double>(), p_.wall_s, p_.dir.c_str());
    return 0;
  }

 private:
  void write_measured() {
    measured_["wall_s"] = wall_seconds_since(t_all_);
    pj_["measured"] = measured_;
    io::write_file_atomic(p_.dir + "/plan.json", pj_.dump(2) + "\n");
  }

  // One GL context for every frame and figure, made on this thread when the first needs it.
  render::Canvas& gl() {
    if (!canvas_) {
      canvas_.emplace();
      if (!o_.quiet)
        std::printf("vibrobed: OpenGL %s on %s\n", canvas_->gl().version().c_str(),
                    canvas_->gl().renderer().c_str());
    }
    return *canvas_;
  }

  // Whoever needs the reference waits for it (null: there is none, or it failed).
  const SavedStats* reference() {
    ref_future_.wait();
    return ref_ok_ ? &*ref_ : nullptr;
  }

  // On the reference's thread: its run, its statistics checked against the primary's, and the news to
  // whoever waits for it.
  Outcome run_reference(std::exception_ptr& err) {
    Outcome out = Outcome::complete;
    try {
      out = ref_t_->run();
      if (out == Outcome::complete) {
        ref_.emplace(ref_t_->saved());
        check_reference(*ref_, primary_job_.scene.physics_toml, *primary_job_.scene.stats);
        ref_ok_ = true;
      }
    } catch (...) {
      err = std::current_exception();
    }
    ref_ready_.set_value();
    return out;
  }

  // The reference is shared by every scene of the same bed (its cache entry): the entry to delete is named
  // when it cannot be read.
  Error bad_cache(const Error& e) const {
    return Error("the cached reference " + ref_job_->dir + " cannot be used (" + e.what() + "): delete " +
                 ref_job_->dir + " and run again, which recomputes it");
  }

  // What rides on a trajectory: its movies (with their underlay's feed) and snapshot exports.
  void attach(Trajectory& t, const TrajectoryJob& job) {
    for (int i : job.movies) {
      const MovieJob& m = p_.movies[i];
      // The feed before the GL context: a fields folder that cannot be read stops first.
      UnderlayFeed* feed = underlay_feed(t, m);
      auto sink = std::make_unique<MovieSink>(gl(), m, movie_scene_, feed, o_.quiet);
      t.add(*sink);
      riders_.push_back(std::move(sink));
    }
    for (int i : job.snapshots) {
      auto sink = std::make_unique<SnapshotSink>(p_.snapshots[i], t.scene().params.dt, o_.quiet);
      t.add(*sink);
      riders_.push_back(std::move(sink));
    }
  }

  UnderlayFeed* underlay_feed(Trajectory& t, const MovieJob& m) {
    const scene::SceneDef& sc = primary_job_.scene.scene;
    if (m.underlay == UnderlaySource::final_stats) {
      feeds_.push_back(std::make_unique<FixedFeed>(
          *fields_, "statistics of " + std::to_string(sc.cycles) + " cycles (" + p_.dir + ")"));
    } else if (m.underlay == UnderlaySource::folder) {
      folders_.push_back(std::make_unique<render::FieldSet>(render::FieldSet::load(m.fields_dir)));
      feeds_.push_back(std::make_unique<FixedFeed>(*folders_.back(), "statistics of " + m.fields_dir));
    } else if (m.underlay == UnderlaySource::running_stats) {
      feeds_.push_back(std::make_unique<RunningFeed>(
          *t.stats_sink(), [this] { return reference(); }, m.spec.underlay_cycles));
    }
    return m.underlay == UnderlaySource::none ? nullptr : feeds_.back().get();
  }

  void figure(const FigureJob& f) {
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
    const io::Image img = draw_figure(gl(), *fields_, spec, other ? &*other : nullptr);
    const std::string path =
        f.named_by_bin ? p_.dir + "/figures/" + figure_field(*fields_, f.spec) + ".png" : f.path;
    io::make_dirs(std::filesystem::path(path).parent_path().string());
    io::write_png(path, img);
    if (!o_.quiet) std::printf("  %s (%d×%d)\n", path.c_str(), img.width, img.height);
  }

  const Plan& p_;
  const ExecuteOptions& o_;
  const WallClock::time_point t_all_;
  const io::RunLock lock_;
  nlohmann::json pj_;
  nlohmann::json measured_ = nlohmann::json::object();
  const TrajectoryJob& primary_job_;
  const TrajectoryJob* ref_job_;
  std::optional<render::Canvas> canvas_;
  std::optional<SavedStats> ref_;
  bool ref_ok_ = false;
  std::promise<void> ref_ready_;
  std::shared_future<void> ref_future_;
  std::unique_ptr<Trajectory> ref_t_, prim_t_;
  std::optional<WrittenAnalysis> analysis_;
  const MovieScene movie_scene_ = MovieScene::of(primary_job_.scene.scene);
  std::vector<std::unique_ptr<UnderlayFeed>> feeds_;
  std::vector<std::unique_ptr<render::FieldSet>> folders_;
  std::vector<std::unique_ptr<Sink>> riders_;
  std::optional<render::FieldSet> fields_;
};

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
  const bool friction = s.has_friction();
  if (po.throughput && (!friction || po.throughput->friction_measured)) return p;
  if (!po.throughput) po.throughput = calibrate_throughput(po.root);
  if (friction && !po.throughput->friction_measured) calibrate_friction(*po.throughput, po.root);
  return make_plan(s, dir, po);
}

int execute(const Plan& p, const ExecuteOptions& o) {
  Execution x(p, o);
  x.make_reference();
  x.make_primary();
  if (x.simulate() == Outcome::interrupted) return x.interrupted();
  x.analysis();
  x.figures();
  x.exports();
  if (x.passes() == Outcome::interrupted) return x.interrupted();
  return x.done();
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

// `vibrobed run SCENE` for a scene with [[figure]], [[movie]] or [[export]] sections.
#include "app/outputs.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <thread>

#include "app/merge.hpp"
#include "app/plan.hpp"
#include "app/render_commands.hpp"
#include "app/snapshots.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/npy.hpp"
#include "scene/load.hpp"

namespace vb::app {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One simulation into `dir` up to s.cycles measured cycles: skipped when done, resumed when interrupted.
int simulate(const RunOptions& base, const scene::SceneDef& s, const std::string& dir, bool quiet) {
  if (measured_cycles_in(dir) >= s.cycles) return 0;
  RunOptions o = base;
  o.quiet = quiet;
  o.resume = io::file_exists(dir + "/checkpoint/state.ckpt");
  return run_resolved(o, s, dir);
}

RenderOptions render_options(const scene::FigureSpec& f, const std::string& dir) {
  RenderOptions r;
  r.dir = dir;
  r.field = f.field;
  r.slices = f.slices;
  r.bin = f.bin;
  if (!f.file.empty()) r.out = dir + "/figures/" + f.file;
  r.width = f.width;
  r.height = f.height;
  r.colormap = f.colormap;
  r.limit = f.limit;
  r.smooth = f.smooth;
  r.arrows = f.arrows;
  r.layers = f.layers;
  r.margin = f.margin;
  r.with = f.with;
  r.labels = f.labels;
  return r;
}

void export_fields(const scene::ExportSpec& e, const std::string& dir) {
  const std::string from = dir + "/fields", to = dir + "/export/" + e.format;
  if (!std::filesystem::is_directory(from))
    throw Error("[[export]]: " + from + " does not exist (no fields were written)");
  const std::vector<std::string> files = io::copy_fields(dir, to, e.fields);
  std::printf("  %s (%zu files: values, errors, index.json)\n", to.c_str(), files.size());
}

// The separation bin of a two-intruder map figure: of the bins whose maps the run wrote (a bin needs samples at
// every phase slice), the one nearest 3–4 D (bin 3).
int map_bin(const std::string& field, const std::string& dir) {
  const std::string prefix = field + "_b";
  int best = -1;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/fields")) {
    const std::string name = e.path().stem().string();
    if (e.path().extension() != ".npy" || name.rfind(prefix, 0) != 0) continue;
    const std::string num = name.substr(prefix.size());
    if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos) continue;
    const int b = std::stoi(num);
    if (best < 0 || std::abs(b - 3) < std::abs(best - 3) || (std::abs(b - 3) == std::abs(best - 3) && b < best))
      best = b;
  }
  if (best < 0)
    throw Error("[[figure]] field = '" + field + "': the run has no separation bin with maps (every phase slice " +
                "needs samples): run longer (--seconds) or raise stats.max_separation");
  return best;
}

}  // namespace

int run_outputs(const RunOptions& opt, const scene::SceneDef& scene_in, const std::string& dir) {
  PlanOptions po;
  po.root = std::filesystem::path(dir).parent_path().string();
  if (po.root.empty()) po.root = ".";
  std::string note;
  const scene::SceneDef fitted = fit_blocks_to_length(scene_in, &note);
  if (!opt.quiet) std::printf("%s", note.c_str());
  const Plan plan = make_plan(fitted, dir, po);
  if (!opt.quiet) std::printf("%s", plan_text(plan).c_str());
  io::make_dirs(dir);
  nlohmann::json pj = plan_json(plan);
  io::write_file_atomic(dir + "/plan.json", pj.dump(2) + "\n");
  nlohmann::json measured = nlohmann::json::object();
  const auto t_all = Clock::now();

  scene::SceneDef s = fitted;
  s.stats_enabled = plan.stats;
  s.stats_reference.clear();  // the analysis below adds the reference, which may be running beside this run
  if (plan.stats) {
    const auto t0 = Clock::now();
    int rc_ref = 0, rc_run = 0;
    std::exception_ptr err_ref;
    std::thread ref_thread;
    if (plan.reference && !plan.reference->cached()) {
      scene::SceneDef r = s;
      r.name = "reference";
      r.intruders = 0;
      r.intruder_positions.clear();
      r.outputs = {};
      ref_thread = std::thread([&, r] {
        try {
          rc_ref = simulate(opt, r, plan.reference->dir, true);
        } catch (...) {
          err_ref = std::current_exception();
        }
      });
    }
    std::exception_ptr err_run;
    try {
      rc_run = simulate(opt, s, dir, opt.quiet);
    } catch (...) {
      err_run = std::current_exception();
    }
    if (ref_thread.joinable()) ref_thread.join();
    if (err_run) std::rethrow_exception(err_run);
    if (err_ref) {
      try {
        std::rethrow_exception(err_ref);
      } catch (const Error& e) {
        throw Error("reference run (" + plan.reference->dir + "): " + e.what());
      }
    }
    if (rc_run || rc_ref) return rc_run ? rc_run : rc_ref;
    measured["simulation_wall_s"] = since(t0);
    if (plan.reference) {
      const int rc = analyze_command(dir, plan.reference->dir);
      if (rc) return rc;
    }
  } else if (!io::file_exists(dir + "/scene.toml")) {
    io::write_file_atomic(dir + "/scene.toml", scene::to_toml(s));
  } else if (const std::string d = scene::physics_difference(
                 scene::physics_toml(scene::load_scene_file(dir + "/scene.toml")), scene::physics_toml(s));
             !d.empty()) {
    // The movie simulates DIR/scene.toml: it must be this scene, and another scene's folder is not
    // overwritten.
    throw Error(dir + "/scene.toml is a different scene (" + d + "); choose another --out");
  }

  const auto t_fig = Clock::now();
  for (const auto& f : s.outputs.figures) {
    RenderOptions ro = render_options(f, dir);
    if (ro.bin < 0 && field_need(f.field).intruders == 2 && f.field != "force") ro.bin = map_bin(f.field, dir);
    const int rc = render_command(ro);
    if (rc) return rc;
  }
  if (!s.outputs.figures.empty()) measured["figures_wall_s"] = since(t_fig);
  for (const auto& e : s.outputs.exports)
    if (e.snapshots())
      export_snapshots(s, e, dir);
    else
      export_fields(e, dir);

  const auto t_movie = Clock::now();
  for (std::size_t i = 0; i < s.outputs.movies.size(); ++i) {
    const scene::MovieSpec& m = s.outputs.movies[i];
    MovieOptions mo;
    mo.scene_path = dir + "/scene.toml";
    // The first movie's frames go to DIR/frames, the others' to DIR/movie<i>/frames.
    mo.out_dir = i == 0 ? dir : dir + "/movie" + std::to_string(i);
    if (!m.underlay.empty()) mo.fields = dir;
    mo.seconds = m.seconds;
    mo.rate = m.rate;
    mo.rate_name = "[[movie]] rate";
    mo.fps = m.fps;
    mo.size = m.size;
    mo.speed = m.speed;
    mo.bar = m.bar;
    mo.underlay = m.underlay;
    mo.mp4 = m.mp4;
    mo.quiet = opt.quiet;
    const int rc = movie_command(mo);
    if (rc) return rc;
  }
  if (!s.outputs.movies.empty()) measured["movie_wall_s"] = since(t_movie);
  measured["wall_s"] = since(t_all);
  pj["measured"] = measured;
  io::write_file_atomic(dir + "/plan.json", pj.dump(2) + "\n");
  if (!opt.quiet)
    std::printf("vibrobed: %s done in %.0f s (estimated %.0f s); plan and measured cost in %s/plan.json\n",
                s.name.c_str(), measured["wall_s"].get<double>(), plan.wall_s, dir.c_str());
  return 0;
}

}  // namespace vb::app

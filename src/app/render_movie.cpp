// `vibrobed movie SCENE`: the scene's movies through the plan, as `vibrobed run` makes them.
#include <cstdio>

#include "app/render_commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/frame_size.hpp"
#include "io/run_folder.hpp"
#include "pipeline/execute.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/trajectory.hpp"
#include "render/movie_frame.hpp"
#include "scene/physics.hpp"

namespace vb::app {

int movie_command(const MovieOptions& o) {
  scene::SceneDef s = pipeline::load_scene(o.scene_path, o.sets);
  if (!o.flags.empty() || s.outputs.movies.empty()) {
    scene::MovieSpec m;
    // Each flag through its [[movie]] key's reader: the same ranges and messages as the scene file's.
    for (const auto& f : o.flags) scene::apply_movie_flag(m, f.flag, f.key, f.value);
    const auto size = parse_frame_size(m.size);
    try {
      render::check_movie_size(size->first, size->second);
    } catch (const Error& e) {
      throw Error("--size " + m.size + ": " + e.what());
    }
    pipeline::sample_stride(m.rate, s.frequency, scene::make_world_params(s).steps_per_cycle(), "--rate");
    s.outputs.movies = {m};
  }
  s.outputs.figures.clear();
  s.outputs.exports.clear();
  const std::string dir = o.out_dir.empty() ? "out/" + s.name : o.out_dir;
  io::check_out_folder(dir, o.out_dir.empty() ? "the run folder" : "--out");
  pipeline::PlanOptions po = pipeline::plan_options_for(dir);
  po.underlay_fields = o.fields;
  const pipeline::Plan plan = pipeline::plan_for(s, dir, po);
  if (!o.quiet) std::printf("%s", pipeline::plan_text(plan).c_str());
  pipeline::ExecuteOptions eo;
  eo.quiet = o.quiet;
  eo.stop = pipeline::interrupt_flag();
  return pipeline::execute(plan, eo);
}

}  // namespace vb::app

// `vibrobed movie SCENE`: the scene's movies through the plan, as `vibrobed run` makes them.
#include <cstdio>

#include "app/render_commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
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
  if (o.flags || s.outputs.movies.empty()) {
    // The flags' own names in their errors.
    const scene::MovieSpec& m = o.movie;
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(m.size.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X'))
      throw Error("--size must look like 1280x720 (got '" + m.size + "')");
    render::check_movie_size(w, h);
    // The bound of [[movie]] seconds: simulated time recorded (a larger value would overflow the step count).
    if (!(m.seconds > 0 && m.seconds <= 1e5))
      throw Error("--seconds " + format_number(m.seconds, 6) + " is out of range: allowed > 0 … 100000 (s)");
    if (!(m.fps > 0)) throw Error("--fps must be positive");
    if (m.underlay_statistics != "final" && m.underlay_statistics != "running")
      throw Error("--underlay-statistics must be final or running (got '" + m.underlay_statistics + "')");
    if (m.layers < 0 || m.layers > 1000) throw Error("--layers must be 0 … 1000 host diameters");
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

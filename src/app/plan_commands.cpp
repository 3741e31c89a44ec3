// `vibrobed check`, `vibrobed keys` and `vibrobed plan`: what a scene is and what it will take, before any
// simulation.
#include <cstdio>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/run_folder.hpp"
#include "pipeline/execute.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/run.hpp"
#include "scene/load.hpp"
#include "scene/outputs.hpp"
#include "scene/physics.hpp"

namespace vb::app {

int keys_command(bool markdown) {
  if (markdown) {
    std::printf("%s", scene::keys_markdown().c_str());
    return 0;
  }
  for (const auto& k : scene::key_docs())
    std::printf("%-36s %-6s default %-12s range %-18s %s\n", k.key.c_str(), k.unit.c_str(), k.def.c_str(),
                k.range.c_str(), k.doc.c_str());
  for (const auto& k : scene::output_key_docs()) {
    const auto dot = k.key.find('.');
    const std::string name = "[[" + k.key.substr(0, dot) + "]]." + k.key.substr(dot + 1);
    std::printf("%-36s %-6s default %-12s range %-18s %s\n", name.c_str(), k.unit.c_str(), k.def.c_str(),
                k.range.c_str(), k.doc.c_str());
  }
  return 0;
}

namespace {
// What friction adds to check: per pair type μ, the tangential spring and dashpot, and the tangential
// contact time π/ω_t (effective mass m_eff/3, dem/contact.hpp) against dt, which resolves it as it does t_c.
void print_tangential(const scene::SceneDef& s, const scene::CheckReport& r) {
  std::printf("friction: k_t = %.4g k, γ_t = %.4g γ; the disks rotate (I = ½ m r²)\n",
              s.tangential_stiffness_ratio, s.tangential_damping_ratio);
  std::printf("%-18s %8s %10s %10s %10s %8s\n", "pair", "mu", "k_t N/m", "g_t kg/s", "t_t/us", "t_t/dt");
  for (std::size_t t = 0; t < r.pairs.size(); ++t) {
    const auto& p = r.pairs[t];
    if (!p.present) continue;
    std::printf("%-18s %8.3g %10.4g %10.4g %10.4g %8.2f\n", p.name.c_str(), p.friction,
                s.tangential_stiffness_ratio * s.stiffness, s.tangential_damping_ratio * p.damping,
                p.tangential_time * 1e6, p.tangential_over_dt);
  }
}
}  // namespace

int check_command(const scene::SceneDef& s, bool strict) {
  scene::CheckReport r = scene::check_scene(s);
  // The initial bed too: the generator's placement and explicit particles are refused by the run before
  // any step, so check says so rather than "ok".
  if (r.ok()) try {
      scene::initial_particles(s, scene::make_world_params(s));
    } catch (const Error& e) {
      r.errors.push_back(e.what());
    }
  std::printf("scene %s: %d hosts, %d intruders, k = %.4g N/m\n", s.name.c_str(), s.host_count(),
              s.intruder_count(), s.stiffness);
  std::printf("%-18s %8s %10s %10s %8s %10s %8s %12s\n", "pair", "m_eff/g", "gamma kg/s", "crit kg/s", "e",
              "t_c/us", "t_c/dt", "impact ov/d");
  for (const auto& p : r.pairs) {
    if (!p.present) {
      std::printf("%-18s %8.4g %10.4g %10.4g %8.4f %10.4g %8s %12s   (absent)\n", p.name.c_str(),
                  p.m_eff * 1e3, p.damping, p.critical, p.restitution, p.contact_time * 1e6, "-", "-");
      continue;
    }
    std::printf("%-18s %8.4g %10.4g %10.4g %8.4f %10.4g %8.2f %12.3g\n", p.name.c_str(), p.m_eff * 1e3,
                p.damping, p.critical, p.restitution, p.contact_time * 1e6, p.tc_over_dt, p.impact_overlap);
  }
  if (s.has_friction()) print_tangential(s, r);
  std::printf("dt = %.6g s = T/%lld (20 slices × %lld steps); impact overlaps at %.3g m/s relative speed\n",
              r.dt, static_cast<long long>(20 * r.steps_per_slice), static_cast<long long>(r.steps_per_slice),
              r.impact_speed);
  std::printf("expected static overlap at the bottom of the bed: %.3g d (m g × layers / k)\n",
              r.static_overlap);
  for (const auto& w : r.warnings) std::printf("warning: %s\n", w.c_str());
  for (const auto& e : r.errors) std::printf("refused: %s\n", e.c_str());
  if (!r.ok()) {
    std::printf("the scene cannot be stable\n");
    return 1;
  }
  // A warning (the overlap guard nearly reached, t_c/dt below 20) is a run that may stop or be inaccurate:
  // --strict refuses it, for scripts that must not start one.
  if (strict && !r.warnings.empty()) {
    std::printf("not ok under --strict: %zu warning%s\n", r.warnings.size(),
                r.warnings.size() > 1 ? "s" : "");
    return 1;
  }
  std::printf("ok: the settings are stable\n");
  return 0;
}

int plan_command(const std::optional<std::string>& scene_path, const std::vector<std::string>& sets,
                 bool json, std::optional<double> target_error, const std::string& out_dir, int replicas,
                 int ranks) {
  std::string note;
  const scene::SceneDef s = pipeline::fit_blocks_to_length(pipeline::load_scene(scene_path, sets), &note);
  if (replicas < 1 || replicas > pipeline::kMaxReplicas)
    throw Error("--replicas " + std::to_string(replicas) + " is out of range: allowed 1 … " +
                std::to_string(pipeline::kMaxReplicas));
  if (ranks < 1 || ranks > replicas)
    throw Error("--ranks " + std::to_string(ranks) + " is out of range: allowed 1 … --replicas (" +
                std::to_string(replicas) + "), one replica per rank at least");
  if (replicas > 1) pipeline::check_ensemble_scene(s);
  if (!json) std::printf("%s", note.c_str());
  const std::string dir = out_dir.empty() ? "out/" + s.name : out_dir;
  io::check_out_folder(dir,
                       out_dir.empty() ? "the run folder" : "--out");  // as `vibrobed run` would refuse it
  pipeline::PlanOptions po = pipeline::plan_options_for(dir);
  po.target_error = target_error;
  const pipeline::Plan p = pipeline::plan_for(s, dir, po);
  nlohmann::json j = pipeline::plan_json(p);
  std::string text = pipeline::plan_text(p);
  if (replicas > 1) {
    // Ranks on machines like this one, one each (this machine first).
    std::vector<std::uint64_t> hosts(static_cast<std::size_t>(ranks));
    for (int k = 0; k < ranks; ++k) hosts[k] = static_cast<std::uint64_t>(k);
    const pipeline::EnsembleEstimate e =
        pipeline::ensemble_estimate({pipeline::resolve(s), dir, replicas}, hosts, true);
    text += "  run --replicas " + std::to_string(replicas) + ": " + e.text + "\n";
    j["ensemble"] = {{"replicas", replicas},
                     {"ranks", ranks},
                     {"cpu_s_estimate", e.cpu_s},
                     {"wall_s_estimate", e.wall_s},
                     {"text", e.text}};
  }
  std::printf("%s", json ? (j.dump(2) + "\n").c_str() : text.c_str());
  return 0;
}

}  // namespace vb::app

// The registrations of the commands that are not the renderer's (render_cli.cpp): each declares its flags and
// leaves in the table what runs when it is given. The options live in a shared object the run captures, so
// CLI11's bindings stay valid until dispatch.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/claims_cli.hpp"
#include "app/command_table.hpp"
#include "app/commands.hpp"
#include "bench/bench.hpp"
#include "bench/bench_calibration.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/run.hpp"
#include "scene/load.hpp"
#include "serve/serve.hpp"

namespace vb::app {
namespace {
std::optional<std::string> given(const std::string& v) {
  return v.empty() ? std::nullopt : std::optional<std::string>(v);
}
}  // namespace

std::optional<int> CommandTable::dispatch() const {
  for (const Entry& e : entries_)
    if (*e.command) return e.run();
  return std::nullopt;
}

void add_run_command(CLI::App& app, CommandTable& table) {
  struct Options {
    pipeline::RunOptions ro;
    std::string scene, cycles, seconds;
  };
  auto o = std::make_shared<Options>();
  auto* run =
      app.add_subcommand("run", "simulate a scene (default: the built-in paper bed with two intruders)");
  run->add_option("scene", o->scene, "scene file (TOML)");
  run->add_option("--out,-o", o->ro.out_dir, "output folder (default out/<scene name>)");
  run->add_option("--cycles", o->cycles, "total driven cycles measured after settling");
  run->add_option("--seconds", o->seconds, "measured simulated seconds (instead of --cycles)");
  run->add_flag("--resume", o->ro.resume, "continue the run in --out from its checkpoint");
  run->add_option("--set", o->ro.sets, "override a scene key, e.g. --set contact.restitution=0.7")
      ->take_all();
  run->add_flag("--quiet,-q", o->ro.quiet, "no progress or report");
  run->add_option(
      "--replicas", o->ro.replicas,
      "run N seeded replicas (on threads; under mpirun spread over the ranks) and merge their statistics");
  run->add_option("--replica", o->ro.replica,
                  "run member K (0 … N−1) of a replica set of --of N (array jobs)");
  run->add_option("--of", o->ro.replica_of, "the size N of the replica set --replica K belongs to");
  table.add(run, [o, run] {
    if (!o->scene.empty()) o->ro.scene_path = o->scene;
    if (run->count("--cycles")) o->ro.cycles = o->cycles;
    if (run->count("--seconds")) o->ro.seconds = o->seconds;
    return pipeline::run(o->ro);
  });
}

void add_plan_command(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string scene, out;
    std::vector<std::string> sets;
    bool json = false;
    double target = 0;
    int replicas = 1, ranks = 1;
  };
  auto o = std::make_shared<Options>();
  auto* plan =
      app.add_subcommand("plan", "what a scene's outputs take: runs, reference (cached?), renders, cost");
  plan->add_option("scene", o->scene, "scene file (TOML); default: the built-in scene");
  plan->add_option("--set", o->sets, "override a scene key")->take_all();
  plan->add_option("--out,-o", o->out, "output folder the run would use (default out/<scene name>)");
  plan->add_flag("--json", o->json, "print JSON");
  auto* target = plan->add_option("--target-error", o->target,
                                  "standard error wanted (halo depth as a fraction; with two "
                                  "intruders the 3–4 D force in W_I): run length needed");
  plan->add_option("--replicas", o->replicas, "also price `run --replicas N` of this scene");
  plan->add_option("--ranks", o->ranks,
                   "with --replicas: spread over N MPI ranks, each on a machine like this");
  table.add(plan, [o, target] {
    return plan_command(given(o->scene), o->sets, o->json,
                        target->count() ? std::optional<double>(o->target) : std::nullopt, o->out,
                        o->replicas, o->ranks);
  });
}

void add_stats_commands(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string merge_out, merge_ref, analyze_dir, analyze_ref, claims_markdown;
    std::vector<std::string> merge_dirs, claims_dirs;
    bool claims_json = false;
  };
  auto o = std::make_shared<Options>();
  auto* merge =
      app.add_subcommand("merge", "merge the statistics of runs of the same physics (different seeds)");
  merge->add_option("out", o->merge_out, "output folder for the merged statistics")->required();
  merge->add_option("dirs", o->merge_dirs, "run folders to merge")->required();
  merge->add_option("--reference", o->merge_ref, "no-intruder run folder supplying n̄₀, K̄₀");
  table.add(merge, [o] { return merge_command(o->merge_out, o->merge_dirs, given(o->merge_ref)); });

  auto* analyze = app.add_subcommand("analyze", "recompute fields and numbers from a run's saved statistics");
  analyze->add_option("dir", o->analyze_dir, "run (or merged) folder")->required();
  analyze->add_option("--reference", o->analyze_ref,
                      "no-intruder run folder (default: the scene's stats.reference)");
  table.add(analyze, [o] { return analyze_command(o->analyze_dir, given(o->analyze_ref)); });

  auto* claims = app.add_subcommand("claims", "which of the paper's claims these run folders reproduce");
  claims->add_option("runs", o->claims_dirs,
                     "run folders (any mix of presets), or a folder holding them (e.g. out)");
  claims->add_flag("--json", o->claims_json, "print JSON");
  claims->add_option("--markdown", o->claims_markdown,
                     "also write the table and the rules as markdown to this file");
  table.add(claims, [o] { return claims_command(o->claims_dirs, o->claims_json, o->claims_markdown); });
}

void add_check_commands(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string scene;
    std::vector<std::string> sets;
    bool strict = false, markdown = false;
  };
  auto o = std::make_shared<Options>();
  auto* check = app.add_subcommand(
      "check", "print contact times, damping and dt per pair type; refuse unstable settings");
  check->add_option("scene", o->scene, "scene file (TOML); default: the built-in scene");
  check->add_option("--set", o->sets, "override a scene key")->take_all();
  check->add_flag("--strict", o->strict, "exit 1 also when there are warnings (not only refusals)");
  table.add(check, [o] { return check_command(pipeline::load_scene(given(o->scene), o->sets), o->strict); });

  auto* keys = app.add_subcommand("keys", "list every scene key with its unit, default and range");
  keys->add_flag("--markdown", o->markdown, "as the markdown reference (docs/scenes.md)");
  table.add(keys, [o] { return keys_command(o->markdown); });
}

void add_bench_commands(CLI::App& bench, CommandTable& table) {
  auto bo = std::make_shared<bench::ThroughputOptions>();
  auto* tp = bench.add_subcommand("throughput", "ns per particle-step of the paper's bed on one thread");
  tp->add_flag("--json", bo->json, "print JSON");
  tp->add_flag("--static", bo->static_bed, "the settled, undriven bed");
  tp->add_option("--steps", bo->steps, "steps to time (default: about --seconds of wall time)");
  tp->add_option("--seconds", bo->seconds, "wall seconds to measure");
  tp->add_flag("--observers", bo->observers, "also step with every Fig 1–5 observer attached and compare");
  tp->add_option("--settle-seconds", bo->settle_seconds, "undriven settling before timing (s)");
  tp->add_option("--warmup-cycles", bo->warmup_cycles, "driven cycles before timing");
  tp->add_option("--set", bo->sets, "override a key of the default scene, e.g. run.skin=0.2")->take_all();
  tp->add_option("--isa", bo->isa, "kernel path: baseline, avx2 or avx512 (default: the best this CPU runs)");
  tp->add_flag("--paths", bo->paths,
               "also time every kernel path, the near lists off and the tiles off, alternating");
  tp->add_option("--friction", bo->friction,
                 "also time the bed with contact.friction = MU, alternating, and the cost ratio")
      ->check(CLI::Range(0.0, 10.0));
  tp->add_flag("--against-paper", bo->against_paper,
               "also time the paper's bed (the default scene, same settling and warm-up) in alternating "
               "stretches, and print the cost per particle-step relative to it");
  table.add(tp, [bo] { return bench::bench_throughput(*bo); });

  auto ao = std::make_shared<bench::AccuracyOptions>();
  auto* acc = bench.add_subcommand("accuracy", "error against cost over time step and integrator");
  acc->add_flag("--json", ao->json, "print JSON rows");
  acc->add_flag("--quick", ao->quick, "shortened sweep");
  acc->add_option("--markdown", ao->markdown, "also write the markdown table to this file");
  acc->add_option("--plot", ao->plot, "also draw error against cost into this PNG");
  acc->add_option("--only", ao->only,
                  "run one part: sweep (integrators × time steps) or stats (error vs simulated time)");
  acc->add_option("--stats-seconds", ao->stats_seconds, "longest simulated time per statistics quantity (s)");
  acc->add_option("--stats-markdown", ao->stats_markdown,
                  "write the statistics table, fits and costs to this file");
  acc->add_option("--stats-plot", ao->stats_plot, "draw standard error against simulated time into this PNG");
  acc->add_option("--write-plan-data", ao->plan_data,
                  "write the measured curve for vibrobed plan (assets/accuracy/statistics.json)");
  acc->add_option("--from-data", ao->from_data,
                  "no simulation: --stats-markdown and --stats-plot from this data file");
  acc->add_option("--set", ao->sets, "override a key of the statistics part's bed, e.g. bed.hosts=200")
      ->take_all();
  table.add(acc, [ao] { return bench::bench_accuracy(*ao); });

  auto co = std::make_shared<bench::CalibrationOptions>();
  auto* cal = bench.add_subcommand("calibration", "replicas' spread against each replica's quoted errors");
  cal->add_option("--out", co->out, "folder for the reference and the replica sets (reused when complete)");
  cal->add_option("--replicas", co->replicas, "independent replicas per bed");
  cal->add_option("--seconds", co->seconds, "measured simulated seconds per replica");
  cal->add_option("--reference-seconds", co->reference_seconds, "seconds of the one shared reference");
  cal->add_option("--block-cycles", co->block_cycles, "stats.block_cycles of every run");
  cal->add_option("--markdown", co->markdown, "also write the tables to this file");
  cal->add_option("--only", co->only, "one bed: one (one intruder) or two (the pair)");
  cal->add_option("--held", co->held_separation,
                  "m: the pair held this far apart (intruders.held_separation), e.g. 0.021 for 3.5 D");
  cal->add_option("--set", co->sets, "override a scene key of every run, e.g. bed.hosts=200")->take_all();
  table.add(cal, [co] { return bench::bench_calibration(*co); });
}

void add_serve_command(CLI::App& app, CommandTable& table) {
  struct Options {
    serve::ServeOptions so;
    std::string seconds;
  };
  auto o = std::make_shared<Options>();
  auto* serve =
      app.add_subcommand("serve", "explore a run (DIR) or a live simulation (SCENE) in a web browser");
  serve->add_option("target", o->so.target,
                    "run folder with fields/, or a scene file (default: the built-in scene, live)");
  serve->add_option("--port", o->so.port, "TCP port (0: any free one)");
  serve->add_option("--host", o->so.host, "address to listen on (default 127.0.0.1: this machine only)");
  serve->add_flag("--allow-remote", o->so.allow_remote, "allow a --host other machines can reach");
  serve->add_option("--size", o->so.size, "frame size, e.g. 1280x800");
  serve->add_option("--view", o->so.view, "start from a saved view.toml");
  serve->add_option("--save-to", o->so.save_to,
                    "write saved views and exports here, not into the run folder (a read-only campaign)");
  serve->add_option("--set", o->so.sets, "live: override a scene key")->take_all();
  serve->add_option("--out,-o", o->so.out, "live: run folder (default out/<scene name>)");
  serve->add_flag("--resume", o->so.resume, "live: continue the run in --out");
  serve->add_option("--seconds", o->seconds, "live: measured simulated seconds");
  serve->add_flag("--paused", o->so.paused, "live: start with the simulation paused");
  serve->add_option("--stats-interval", o->so.stats_seconds,
                    "live: wall seconds between analyses (at least)");
  table.add(serve, [o, serve] {
    if (serve->count("--seconds")) o->so.seconds = o->seconds;
    return serve::serve_command(o->so);
  });
}

}  // namespace vb::app

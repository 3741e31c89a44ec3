// The vibrobed command: subcommands wire scene, core and outputs together.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/claims_cli.hpp"
#include "app/commands.hpp"
#include "app/render_commands.hpp"
#include "bench/bench.hpp"
#include "bench/bench_calibration.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "keys/keys.hpp"
#include "mpi/comm.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/run.hpp"
#include "scene/load.hpp"
#include "serve/serve.hpp"

namespace {
// An MPI job's rank ends the whole job on an error (every rank, with the message), so that no rank waits for
// one that is gone and no partial result is taken for a whole one.
int fail(const std::string& msg, int code) {
  vb::mpi::Comm& comm = vb::mpi::Comm::world();
  if (comm.parallel()) comm.abort(code, msg);
  std::fprintf(stderr, "vibrobed: %s\n", msg.c_str());
  return code;
}

// Exit status of a usage error (CLI11's own codes — 104, 106, 109, … — are folded into it) and of a
// vb::Error: the command was given wrongly. 4 stays an internal failure, 1 a negative answer (check,
// compare), 130 a stop.
constexpr int kUsageError = 2;

std::string names_of(const std::vector<CLI::App*>& subs) {
  std::string s;
  for (const CLI::App* a : subs) s += (s.empty() ? "" : ", ") + a->get_name();
  return s;
}

// The command a command line is for ("vibrobed bench render"): its subcommand words, walked before parsing.
// A word where a command has subcommands but none of that name is the unknown command (else "").
struct CommandPath {
  CLI::App* app;
  std::string path = "vibrobed";
  std::string unknown;
};
CommandPath command_path(CLI::App& root, int argc, char** argv) {
  CommandPath c{&root, "vibrobed", ""};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto subs = c.app->get_subcommands([](CLI::App*) { return true; });
    if (a.empty() || a[0] == '-' || subs.empty()) break;
    CLI::App* next = nullptr;
    for (CLI::App* s : subs)
      if (s->get_name() == a) next = s;
    if (!next) {
      c.unknown = a;
      break;
    }
    c.app = next;
    c.path += " " + a;
  }
  return c;
}

// One line for a command line CLI11 refused, naming the flag (CLI11's message does) and where help is.
std::string usage_message(const CommandPath& c, const CLI::ParseError& e) {
  const auto subs = c.app->get_subcommands([](CLI::App*) { return true; });
  std::string what = e.what();
  if (dynamic_cast<const CLI::RequiredError*>(&e) && !subs.empty() &&
      what.find("ubcommand") != std::string::npos)
    what = "a command is required (commands: " + names_of(subs) + ")";
  if (!what.empty() && what[0] >= 'A' && what[0] <= 'Z' &&
      (what.size() < 2 || what[1] < 'A' || what[1] > 'Z'))
    what[0] = static_cast<char>(what[0] - 'A' + 'a');
  std::string hint;
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    // CLI11 lists the unexpected words last first ("… not expected: c b" for "a b c"): in order, and the
    // option nearest the first one that looks like an option.
    const auto colon = what.find(": ");
    std::vector<std::string> words;
    for (std::size_t at = colon == std::string::npos ? what.size() : colon + 2; at < what.size();) {
      const std::size_t end = std::min(what.find(' ', at), what.size());
      words.insert(words.begin(), what.substr(at, end - at));
      at = end + 1;
    }
    std::string list;
    for (const std::string& w : words) list += (list.empty() ? "" : " ") + w;
    what = std::string(words.size() > 1 ? "unexpected arguments " : "unexpected argument ") + list;
    std::vector<std::string> flags;
    for (const CLI::Option* o : c.app->get_options())
      for (const std::string& n : o->get_lnames()) flags.push_back("--" + n);
    for (const std::string& w : words)
      if (w.rfind("--", 0) == 0) {
        const std::string flag = w.substr(0, w.find('='));
        if (const std::string near = vb::keys::nearest(flag, flags); !near.empty() && near != flag)
          hint = "did you mean " + near + "? ";
        break;
      }
  }
  const std::string where = c.path.substr(std::string("vibrobed").size());
  return (where.empty() ? "" : where.substr(1) + ": ") + what + "; " + hint + "see '" + c.path + " --help'";
}
}  // namespace

int main(int argc, char** argv) {
  // Line-buffered even into a file or pipe, so that a log of progress (stderr) and reports (stdout) reads in
  // order.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  CLI::App app{
      "vibrobed: vibrated granular beds with intruders (2D DEM), phase-resolved statistics and figures"};
  app.set_version_flag("--version",
                       std::string("vibrobed ") + vb::kVersion + " (commit " + vb::kCommit + ")");
  app.require_subcommand(1);

  vb::pipeline::RunOptions ro;
  std::string scene_path;
  auto* run =
      app.add_subcommand("run", "simulate a scene (default: the built-in paper bed with two intruders)");
  run->add_option("scene", scene_path, "scene file (TOML)");
  run->add_option("--out,-o", ro.out_dir, "output folder (default out/<scene name>)");
  std::string run_cycles, run_seconds;
  run->add_option("--cycles", run_cycles, "total driven cycles measured after settling");
  run->add_option("--seconds", run_seconds, "measured simulated seconds (instead of --cycles)");
  run->add_flag("--resume", ro.resume, "continue the run in --out from its checkpoint");
  run->add_option("--set", ro.sets, "override a scene key, e.g. --set contact.restitution=0.7")->take_all();
  run->add_flag("--quiet,-q", ro.quiet, "no progress or report");
  run->add_option(
      "--replicas", ro.replicas,
      "run N seeded replicas (on threads; under mpirun spread over the ranks) and merge their statistics");
  run->add_option("--replica", ro.replica, "run member K (0 … N−1) of a replica set of --of N (array jobs)");
  run->add_option("--of", ro.replica_of, "the size N of the replica set --replica K belongs to");

  std::string plan_scene, plan_out;
  std::vector<std::string> plan_sets;
  bool plan_json = false;
  double plan_target = 0;
  auto* plan =
      app.add_subcommand("plan", "what a scene's outputs take: runs, reference (cached?), renders, cost");
  plan->add_option("scene", plan_scene, "scene file (TOML); default: the built-in scene");
  plan->add_option("--set", plan_sets, "override a scene key")->take_all();
  plan->add_option("--out,-o", plan_out, "output folder the run would use (default out/<scene name>)");
  plan->add_flag("--json", plan_json, "print JSON");
  auto* plan_target_opt = plan->add_option("--target-error", plan_target,
                                           "standard error wanted (halo depth as a fraction; with two "
                                           "intruders the 3–4 D force in W_I): run length needed");
  int plan_replicas = 1, plan_ranks = 1;
  plan->add_option("--replicas", plan_replicas, "also price `run --replicas N` of this scene");
  plan->add_option("--ranks", plan_ranks,
                   "with --replicas: spread over N MPI ranks, each on a machine like this");

  std::string merge_out;
  std::vector<std::string> merge_dirs;
  std::string merge_ref, analyze_dir, analyze_ref;
  auto* merge =
      app.add_subcommand("merge", "merge the statistics of runs of the same physics (different seeds)");
  merge->add_option("out", merge_out, "output folder for the merged statistics")->required();
  merge->add_option("dirs", merge_dirs, "run folders to merge")->required();
  merge->add_option("--reference", merge_ref, "no-intruder run folder supplying n̄₀, K̄₀");
  auto* analyze = app.add_subcommand("analyze", "recompute fields and numbers from a run's saved statistics");
  analyze->add_option("dir", analyze_dir, "run (or merged) folder")->required();
  analyze->add_option("--reference", analyze_ref,
                      "no-intruder run folder (default: the scene's stats.reference)");

  std::vector<std::string> claims_dirs;
  std::string claims_markdown;
  bool claims_json = false;
  auto* claims = app.add_subcommand("claims", "which of the paper's claims these run folders reproduce");
  claims->add_option("runs", claims_dirs,
                     "run folders (any mix of presets), or a folder holding them (e.g. out)");
  claims->add_flag("--json", claims_json, "print JSON");
  claims->add_option("--markdown", claims_markdown,
                     "also write the table and the rules as markdown to this file");

  std::string check_path;
  std::vector<std::string> check_sets;
  auto* check = app.add_subcommand(
      "check", "print contact times, damping and dt per pair type; refuse unstable settings");
  check->add_option("scene", check_path, "scene file (TOML); default: the built-in scene");
  check->add_option("--set", check_sets, "override a scene key")->take_all();
  bool check_strict = false;
  check->add_flag("--strict", check_strict, "exit 1 also when there are warnings (not only refusals)");

  bool keys_markdown = false;
  auto* keys = app.add_subcommand("keys", "list every scene key with its unit, default and range");
  keys->add_flag("--markdown", keys_markdown, "as the markdown reference (docs/scenes.md)");

  vb::bench::ThroughputOptions bo;
  auto* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  auto* tp = bench->add_subcommand("throughput", "ns per particle-step of the paper's bed on one thread");
  tp->add_flag("--json", bo.json, "print JSON");
  tp->add_flag("--static", bo.static_bed, "the settled, undriven bed");
  tp->add_option("--steps", bo.steps, "steps to time (default: about --seconds of wall time)");
  tp->add_option("--seconds", bo.seconds, "wall seconds to measure");
  tp->add_flag("--observers", bo.observers, "also step with every Fig 1–5 observer attached and compare");
  tp->add_option("--settle-seconds", bo.settle_seconds, "undriven settling before timing (s)");
  tp->add_option("--warmup-cycles", bo.warmup_cycles, "driven cycles before timing");
  tp->add_option("--set", bo.sets, "override a key of the default scene, e.g. run.skin=0.2")->take_all();
  tp->add_option("--isa", bo.isa, "kernel path: baseline, avx2 or avx512 (default: the best this CPU runs)");
  tp->add_flag("--paths", bo.paths,
               "also time every kernel path, the near lists off and the tiles off, alternating");
  tp->add_flag("--against-paper", bo.against_paper,
               "also time the paper's bed (the default scene, same settling and warm-up) in alternating "
               "stretches, and print the cost per particle-step relative to it");
  vb::bench::AccuracyOptions ao;
  auto* acc = bench->add_subcommand("accuracy", "error against cost over time step and integrator");
  acc->add_flag("--json", ao.json, "print JSON rows");
  acc->add_flag("--quick", ao.quick, "shortened sweep");
  acc->add_option("--markdown", ao.markdown, "also write the markdown table to this file");
  acc->add_option("--plot", ao.plot, "also draw error against cost into this PNG");
  acc->add_option("--only", ao.only,
                  "run one part: sweep (integrators × time steps) or stats (error vs simulated time)");
  acc->add_option("--stats-seconds", ao.stats_seconds, "longest simulated time per statistics quantity (s)");
  acc->add_option("--stats-markdown", ao.stats_markdown,
                  "write the statistics table, fits and costs to this file");
  acc->add_option("--stats-plot", ao.stats_plot, "draw standard error against simulated time into this PNG");
  acc->add_option("--write-plan-data", ao.plan_data,
                  "write the measured curve for vibrobed plan (assets/accuracy/statistics.json)");
  acc->add_option("--from-data", ao.from_data,
                  "no simulation: --stats-markdown and --stats-plot from this data file");
  acc->add_option("--set", ao.sets, "override a key of the statistics part's bed, e.g. bed.hosts=200")
      ->take_all();
  vb::bench::CalibrationOptions co;
  auto* cal = bench->add_subcommand("calibration", "replicas' spread against each replica's quoted errors");
  cal->add_option("--out", co.out, "folder for the reference and the replica sets (reused when complete)");
  cal->add_option("--replicas", co.replicas, "independent replicas per bed");
  cal->add_option("--seconds", co.seconds, "measured simulated seconds per replica");
  cal->add_option("--reference-seconds", co.reference_seconds, "seconds of the one shared reference");
  cal->add_option("--block-cycles", co.block_cycles, "stats.block_cycles of every run");
  cal->add_option("--markdown", co.markdown, "also write the tables to this file");
  cal->add_option("--set", co.sets, "override a scene key of every run, e.g. bed.hosts=200")->take_all();
  vb::app::RenderCli render_cli(app, *bench);

  vb::serve::ServeOptions so;
  std::string serve_seconds;
  auto* serve =
      app.add_subcommand("serve", "explore a run (DIR) or a live simulation (SCENE) in a web browser");
  serve->add_option("target", so.target,
                    "run folder with fields/, or a scene file (default: the built-in scene, live)");
  serve->add_option("--port", so.port, "TCP port (0: any free one)");
  serve->add_option("--host", so.host, "address to listen on (default 127.0.0.1: this machine only)");
  serve->add_flag("--allow-remote", so.allow_remote, "allow a --host other machines can reach");
  serve->add_option("--size", so.size, "frame size, e.g. 1280x800");
  serve->add_option("--view", so.view, "start from a saved view.toml");
  serve->add_option("--set", so.sets, "live: override a scene key")->take_all();
  serve->add_option("--out,-o", so.out, "live: run folder (default out/<scene name>)");
  serve->add_flag("--resume", so.resume, "live: continue the run in --out");
  serve->add_option("--seconds", serve_seconds, "live: measured simulated seconds");
  serve->add_flag("--paused", so.paused, "live: start with the simulation paused");
  serve->add_option("--stats-interval", so.stats_seconds, "live: wall seconds between analyses (at least)");

  const CommandPath cmd = command_path(app, argc, argv);
  if (!cmd.unknown.empty()) {
    const auto subs = cmd.app->get_subcommands([](CLI::App*) { return true; });
    std::vector<std::string> names;
    for (const CLI::App* a : subs) names.push_back(a->get_name());
    const std::string near = vb::keys::nearest(cmd.unknown, names);
    return fail("error: unknown command '" + cmd.unknown + "'" +
                    (cmd.path == "vibrobed" ? "" : " of " + cmd.path) +
                    (near.empty() ? "" : "; did you mean " + near + "?") + " (commands: " + names_of(subs) +
                    "); see '" + cmd.path + " --help'",
                kUsageError);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
    return fail("error: " + usage_message(cmd, e), kUsageError);
  }
  try {
    if (vb::mpi::launched_by_mpi()) {
      if (!vb::mpi::mpi_compiled()) {
        const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
        if (n && std::atoi(n) > 1)
          throw vb::Error(
              "this vibrobed was built without MPI (OpenMPI was not found at configure time), so its " +
              std::string(n) +
              " ranks would all run the whole job: rebuild after apt-get install "
              "libopenmpi-dev, or run without mpirun");
      }
      vb::mpi::Comm::world();  // join the job before any work
    }
    const int rc = [&]() -> int {
      if (*run) {
        if (!scene_path.empty()) ro.scene_path = scene_path;
        if (run->count("--cycles")) ro.cycles = run_cycles;
        if (run->count("--seconds")) ro.seconds = run_seconds;
        return vb::pipeline::run(ro);
      }
      if (*plan)
        return vb::app::plan_command(
            plan_scene.empty() ? std::nullopt : std::optional<std::string>(plan_scene), plan_sets, plan_json,
            plan_target_opt->count() ? std::optional<double>(plan_target) : std::nullopt, plan_out,
            plan_replicas, plan_ranks);
      if (*check) {
        auto s = vb::pipeline::load_scene(
            check_path.empty() ? std::nullopt : std::optional<std::string>(check_path), check_sets);
        return vb::app::check_command(s, check_strict);
      }
      if (*keys) {
        if (keys_markdown) {
          std::printf("%s", vb::scene::keys_markdown().c_str());
          return 0;
        }
        for (const auto& k : vb::scene::key_docs())
          std::printf("%-36s %-6s default %-12s range %-18s %s\n", k.key.c_str(), k.unit.c_str(),
                      k.def.c_str(), k.range.c_str(), k.doc.c_str());
        for (const auto& k : vb::scene::output_key_docs()) {
          const auto dot = k.key.find('.');
          const std::string name = "[[" + k.key.substr(0, dot) + "]]." + k.key.substr(dot + 1);
          std::printf("%-36s %-6s default %-12s range %-18s %s\n", name.c_str(), k.unit.c_str(),
                      k.def.c_str(), k.range.c_str(), k.doc.c_str());
        }
        return 0;
      }
      if (*tp) return vb::bench::bench_throughput(bo);
      if (*acc) return vb::bench::bench_accuracy(ao);
      if (*cal) return vb::bench::bench_calibration(co);
      if (auto rc = render_cli.dispatch()) return *rc;
      if (*serve) {
        if (serve->count("--seconds")) so.seconds = serve_seconds;
        return vb::serve::serve_command(so);
      }
      auto opt_str = [](const std::string& v) {
        return v.empty() ? std::nullopt : std::optional<std::string>(v);
      };
      if (*merge) return vb::app::merge_command(merge_out, merge_dirs, opt_str(merge_ref));
      if (*analyze) return vb::app::analyze_command(analyze_dir, opt_str(analyze_ref));
      if (*claims) return vb::app::claims_command(claims_dirs, claims_json, claims_markdown);
      return 0;
    }();
    vb::mpi::Comm::finalize();
    return rc;
  } catch (const vb::Error& e) {
    return fail(std::string("error: ") + e.what(), kUsageError);
  } catch (const vb::InternalError& e) {
    return fail(std::string("internal error (a bug in vibrobed, not in the input: please report it with the "
                            "command and scene): ") +
                    e.what(),
                4);
  } catch (const std::exception& e) {
    return fail(std::string("unexpected error: ") + e.what(), 4);
  }
}

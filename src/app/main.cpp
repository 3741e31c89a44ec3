// The vibrobed command: the commands registered (app/command_table.hpp), the command line parsed, the one
// given run, and every error turned into one message and an exit status.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/command_table.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "keys/keys.hpp"
#include "mpi/comm.hpp"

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
// An unknown command word, refused with the nearest command and the list.
int unknown_command(const CommandPath& cmd) {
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

// Every rank of an mpirun job joins it before any work; a build without MPI refuses to run as many ranks,
// each of which would do the whole job.
void join_mpi_job() {
  if (!vb::mpi::launched_by_mpi()) return;
  if (!vb::mpi::mpi_compiled()) {
    const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
    if (n && std::atoi(n) > 1)
      throw vb::Error(
          "this vibrobed was built without MPI (OpenMPI was not found at configure time), so its " +
          std::string(n) +
          " ranks would all run the whole job: rebuild after apt-get install "
          "libopenmpi-dev, or run without mpirun");
  }
  vb::mpi::Comm::world();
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
  vb::app::CommandTable table;
  vb::app::add_run_command(app, table);
  vb::app::add_plan_command(app, table);
  vb::app::add_stats_commands(app, table);
  vb::app::add_check_commands(app, table);
  auto* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  vb::app::add_bench_commands(*bench, table);
  vb::app::add_render_commands(app, *bench, table);
  vb::app::add_export_command(app, table);
  vb::app::add_serve_command(app, table);

  const CommandPath cmd = command_path(app, argc, argv);
  if (!cmd.unknown.empty()) return unknown_command(cmd);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
    return fail("error: " + usage_message(cmd, e), kUsageError);
  }
  try {
    join_mpi_job();
    const int rc = table.dispatch().value_or(0);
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

#pragma once
// One registration per command, as Box2D registers its shape pairs and HOOMD its integrators: each command's
// `add_*` function declares its subcommand and flags on CLI11 and leaves here what runs when that subcommand
// is the one given. main.cpp only builds the table, parses and dispatches.
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace vb::app {

class CommandTable {
 public:
  using Run = std::function<int()>;
  // `run` is called after parsing when `command` was given; the options it reads live in its captures.
  void add(CLI::App* command, Run run) { entries_.push_back({command, std::move(run)}); }
  // The exit status of the command given, or nullopt when none of the registered ones was.
  std::optional<int> dispatch() const;

 private:
  struct Entry {
    CLI::App* command;
    Run run;
  };
  std::vector<Entry> entries_;
};

// The registrations, in the order `vibrobed --help` lists them.
void add_run_command(CLI::App& app, CommandTable& table);       // run
void add_plan_command(CLI::App& app, CommandTable& table);      // plan
void add_stats_commands(CLI::App& app, CommandTable& table);    // merge, analyze, claims
void add_check_commands(CLI::App& app, CommandTable& table);    // check, keys
void add_bench_commands(CLI::App& bench, CommandTable& table);  // bench throughput, accuracy, calibration
void add_render_commands(CLI::App& app, CLI::App& bench, CommandTable& table);  // render, …, bench render
void add_serve_command(CLI::App& app, CommandTable& table);                     // serve
void add_export_command(CLI::App& app, CommandTable& table);                    // export

}  // namespace vb::app

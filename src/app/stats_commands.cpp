// `vibrobed merge OUT DIR...` and `vibrobed analyze DIR [--reference REFDIR]`: statistics from saved
// accumulators, no simulation (pipeline/stats_io.hpp does the work).
#include <cstdio>
#include <filesystem>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/run_folder.hpp"
#include "io/run_lock.hpp"
#include "pipeline/stats_io.hpp"

namespace vb::app {

int merge_command(const std::string& out, const std::vector<std::string>& dirs,
                  const std::optional<std::string>& reference) {
  // OUT is written like a run's folder: nothing yet or a vibrobed folder, and locked while merging (a run
  // still going there is named).
  io::check_out_folder(out, "merge's OUT folder");
  const bool made = !std::filesystem::exists(out);
  nlohmann::json j;
  try {
    const io::RunLock lock(out);
    j = pipeline::merge_runs(out, dirs, reference);
  } catch (...) {
    // A refused merge leaves no folder behind: only the lock it made, in the folder it made.
    std::error_code ec;
    if (made && std::filesystem::remove(out + "/run.lock", ec)) std::filesystem::remove(out, ec);
    throw;
  }
  std::printf("vibrobed merge: %zu folders → %s (%d runs)\n", dirs.size(), out.c_str(), j["runs"].get<int>());
  if (j.contains("floor_force_balance"))
    std::printf("  floor force / weight = %.4f ± %.4f over %zu cycles\n",
                j["floor_force_balance"]["ratio"].get<double>(),
                j["floor_force_balance"]["ratio_error"].get<double>(),
                j["floor_force_balance"]["cycles"].get<std::size_t>());
  pipeline::print_stats_report(j["stats"]);
  return 0;
}

int analyze_command(const std::string& dir, const std::optional<std::string>& reference) {
  std::string ref;
  if (!std::filesystem::is_directory(dir))
    throw Error("run folder " + dir + " does not exist: give the --out folder of a run");
  // The analysis rewrites DIR/fields and DIR/summary.json: not while a run writes them.
  const io::RunLock lock(dir);
  const nlohmann::json summary = pipeline::analyze_run(dir, reference, &ref);
  std::printf("vibrobed analyze: %s%s\n", dir.c_str(),
              ref.empty() ? "" : (" (reference " + ref + ")").c_str());
  pipeline::print_stats_report(summary["stats"]);
  return 0;
}

}  // namespace vb::app

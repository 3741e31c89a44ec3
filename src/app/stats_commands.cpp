// `vibrobed merge OUT DIR...` and `vibrobed analyze DIR [--reference REFDIR]`: statistics from saved
// accumulators, no simulation (pipeline/stats_io.hpp does the work).
#include <cstdio>

#include "app/commands.hpp"
#include "pipeline/stats_io.hpp"

namespace vb::app {

int merge_command(const std::string& out, const std::vector<std::string>& dirs,
                  const std::optional<std::string>& reference) {
  const nlohmann::json j = pipeline::merge_runs(out, dirs, reference);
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
  const nlohmann::json summary = pipeline::analyze_run(dir, reference, &ref);
  std::printf("vibrobed analyze: %s%s\n", dir.c_str(),
              ref.empty() ? "" : (" (reference " + ref + ")").c_str());
  pipeline::print_stats_report(summary["stats"]);
  return 0;
}

}  // namespace vb::app

#pragma once
// The statistics subcommands: `vibrobed merge OUT DIR...` and `vibrobed analyze DIR [--reference REFDIR]`.
#include <optional>
#include <string>
#include <vector>

namespace vb::app {

// Merges the statistics of runs of the same physics (seeds may differ) into OUT, refusing runs whose physics or
// statistics grid differ (naming the difference). Returns the exit status.
int merge_command(const std::string& out, const std::vector<std::string>& dirs,
                  const std::optional<std::string>& reference);

// Recomputes DIR/fields and the "stats" part of DIR/summary.json from the saved accumulators, no simulation.
// The reference defaults to the scene's stats.reference.
int analyze_command(const std::string& dir, const std::optional<std::string>& reference);

}  // namespace vb::app

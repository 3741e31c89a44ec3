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

// Members of a replica set (tagged by --replicas, MPI ranks or --replica K --of N) in replica order, refusing a
// set with a member missing or given twice, or members of different sets; untagged runs stay in the given order.
struct SavedStats;
void order_replica_set(std::vector<SavedStats>& runs);

// Recomputes DIR/fields and the "stats" part of DIR/summary.json from the saved accumulators, no simulation.
// The reference defaults to the scene's stats.reference.
int analyze_command(const std::string& dir, const std::optional<std::string>& reference);

}  // namespace vb::app

#pragma once
// The entry points of the `vibrobed` subcommands that are not the renderer's (app/render_commands.hpp), the
// benches' (bench/bench.hpp) or the viewer's (serve/serve.hpp). They are called from main.cpp only: the
// pipeline calls the stages themselves, never a command.
#include <optional>
#include <string>
#include <vector>

#include "scene/scene_def.hpp"

namespace vb::app {

// 0 stable, 1 refused; strict: 1 also when there are warnings.
int check_command(const scene::SceneDef& s, bool strict = false);

// `vibrobed keys [--markdown]`: every scene and output key with its unit, default, range and meaning.
int keys_command(bool markdown);

// `vibrobed plan SCENE [--json] [--target-error E] [--replicas N [--ranks M]]`.
int plan_command(const std::optional<std::string>& scene_path, const std::vector<std::string>& sets,
                 bool json, std::optional<double> target_error, const std::string& out_dir, int replicas,
                 int ranks);

// Merges the statistics of runs of the same physics (seeds may differ) into OUT, refusing runs whose physics
// or statistics grid differ (naming the difference). Returns the exit status.
int merge_command(const std::string& out, const std::vector<std::string>& dirs,
                  const std::optional<std::string>& reference);

// Recomputes DIR/fields and the "stats" part of DIR/summary.json from the saved accumulators, no simulation.
// The reference defaults to the scene's stats.reference.
int analyze_command(const std::string& dir, const std::optional<std::string>& reference);

}  // namespace vb::app

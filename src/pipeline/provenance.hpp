#pragma once
// Data that describes itself: what produced a run's outputs (program, version, commit, the scene's physics
// hash and its resolved text) and what the numbers in them mean (the error, samples, n_effective, the axes),
// for summary.json ("producer") and fields/index.json ("about"). One place, so that every writer says the
// same.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/field.hpp"
#include "scene/scene_def.hpp"
#include "stats/config.hpp"

namespace vb::pipeline {

// {"program", "version", "commit", "physics_hash", "scene_toml"} of a resolved scene.
nlohmann::json producer(const scene::SceneDef& s);
// The same from DIR/scene.toml (the resolved scene every run writes); version and commit alone without it.
nlohmann::json producer_of_dir(const std::string& dir);
// What a field's error, samples, n_effective and axes mean on this statistics grid.
nlohmann::json conventions(const stats::Config& c);
// index.json's "about" for the fields of the run in DIR: producer_of_dir and conventions, and with a
// `fields_hash` the analysis they are (that hash and its measured `cycles`), which summary.json's "stats"
// names too: readers refuse fields and a summary of different analyses (io::read_fields).
std::string fields_about(const std::string& dir, const stats::Config& c, const std::string& fields_hash = "",
                         double cycles = 0);
// A hash of the fields' names, shapes, values, errors and attributes (hex): the same analysis, the same hash.
std::string fields_hash(const std::vector<Field>& fields);
// `path` as written into an output of the run folder `dir`: relative to it (no absolute paths in outputs).
std::string relative_to_run(const std::string& path, const std::string& dir);

}  // namespace vb::pipeline

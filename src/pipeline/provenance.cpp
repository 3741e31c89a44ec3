#include "pipeline/provenance.hpp"

#include <cmath>
#include <filesystem>

#include "core/hash.hpp"
#include "core/version.hpp"
#include "io/atomic_file.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {

nlohmann::json producer(const scene::SceneDef& s) {
  return {{"program", "vibrobed"},
          {"version", kVersion},
          {"commit", kCommit},
          {"physics_hash", hex64(scene::physics_hash(s))},
          {"scene_toml", scene::to_toml(s)}};
}

nlohmann::json producer_of_dir(const std::string& dir) {
  const std::string path = dir + "/scene.toml";
  if (io::file_exists(path)) {
    try {
      nlohmann::json j = producer(scene::load_scene_file(path));
      j["scene_file"] = "scene.toml";
      return j;
    } catch (const Error&) {
      // A scene.toml that no longer loads (edited by hand): say so rather than guess.
    }
  }
  return {{"program", "vibrobed"},
          {"version", kVersion},
          {"commit", kCommit},
          {"physics_hash", nullptr},
          {"scene_toml", nullptr}};
}

nlohmann::json conventions(const stats::Config& c) {
  return {
      {"error",
       "one-sigma standard error of the mean, from block averages: the samples are cut into blocks of "
       "block_cycles consecutive drive cycles and the ratio estimator's variance is taken over blocks "
       "(cluster "
       "sampling); NaN where a value's samples fell into fewer than two blocks"},
      {"block_cycles", c.block_cycles},
      {"block_seconds", static_cast<double>(c.block_cycles) * c.period},
      {"samples",
       "phase-slice samples averaged into a value (where it varies across a field, e.g. over separation "
       "bins: "
       "their mean)"},
      {"n_effective",
       "independent samples the error corresponds to: the variance of single samples over the squared error "
       "(fewer than samples when successive samples are correlated)"},
      {"slices_per_cycle", c.slices},
      {"period_s", c.period},
      {"pixel_m", c.pixel},
      {"z_lo_m", c.z_lo},
      {"axes",
       {{"slice", "phase slice k: ωt = 2πk/" + std::to_string(c.slices) +
                      " from the drive's start; the floor is at z = −A cos ωt (k = 0: its lowest position)"},
        {"z",
         "m, lab height of a pixel centre; z = 0 is the floor's mean position, rows start at z = −A "
         "(z_lo_m)"},
        {"x",
         "m, lab maps (n0, k0): from the left edge of the periodic bed; one intruder (…1): from the "
         "intruder's centre; two (…2_bK): from the left intruder's centre (the other within W/2 to its "
         "right); periodic"},
        {"bin", "separation bin K: the intruders' centres K·D … (K+1)·D apart (D the intruder diameter)"}}}};
}

std::string fields_about(const std::string& dir, const stats::Config& c, const std::string& fields_hash,
                         double cycles) {
  nlohmann::json j{{"producer", producer_of_dir(dir)}, {"conventions", conventions(c)}};
  if (!fields_hash.empty()) {
    j["fields_hash"] = fields_hash;
    j["cycles"] = std::isfinite(cycles) ? nlohmann::json(cycles) : nlohmann::json();
  }
  return j.dump();
}

std::string fields_hash(const std::vector<Field>& fields) {
  Hasher h;
  for (const Field& f : fields) {
    h.text(f.name);
    for (std::size_t n : f.shape()) h.value(n);
    h.bytes(f.value.data(), f.value.size() * sizeof(double));
    h.value(f.error.size());
    h.bytes(f.error.data(), f.error.size() * sizeof(double));
    for (const auto& [k, v] : f.attrs) {
      h.text(k);
      h.value(v);
    }
  }
  return hex64(h.digest());
}

std::string relative_to_run(const std::string& path, const std::string& dir) {
  std::error_code ec;
  const auto rel = std::filesystem::relative(path, dir, ec);
  return ec || rel.empty() ? std::filesystem::path(path).lexically_normal().string() : rel.string();
}

}  // namespace vb::pipeline

// Statistics on disk: saved accumulators, references, the analysis written out, merging.
#include "pipeline/stats_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "core/block_error.hpp"
#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/format.hpp"
#include "core/hash.hpp"
#include "core/occupancy.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/npy.hpp"
#include "pipeline/provenance.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {
namespace {

// Keeps the lines of a physics TOML text for which keep(section, key) holds.
template <class Keep>
std::string filter_physics(const std::string& toml, Keep keep) {
  std::istringstream in(toml);
  std::ostringstream out;
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '[') {
      section = line;
      out << line << "\n";
      continue;
    }
    const std::string key = line.substr(0, line.find(" = "));
    if (keep(section, key)) out << line << "\n";
  }
  return out.str();
}

nlohmann::json numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json());
  return a;
}

nlohmann::json series_json(const Field& f) {
  nlohmann::json j = {
      {"label", f.label}, {"units", f.units}, {"samples", f.samples}, {"n_effective", f.n_effective}};
  j["axes"] = nlohmann::json::array();
  for (const auto& a : f.axes)
    j["axes"].push_back({{"name", a.name}, {"unit", a.unit}, {"coords", a.coords}});
  auto shaped = [&](const std::vector<double>& v) {
    if (f.axes.size() == 1 || v.empty()) return numbers(v);
    nlohmann::json rows = nlohmann::json::array();
    const std::size_t inner = f.axes[1].size();
    for (std::size_t i = 0; i < f.axes[0].size(); ++i)
      rows.push_back(numbers(std::vector<double>(v.begin() + i * inner, v.begin() + (i + 1) * inner)));
    return rows;
  };
  j["value"] = shaped(f.value);
  j["error"] = shaped(f.error);
  for (const auto& [k, v] : f.attrs) j["attrs"][k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  return j;
}

// DIR/summary.json (null when missing or not JSON).
nlohmann::json read_summary(const std::string& dir) {
  const std::string path = dir + "/summary.json";
  if (!io::file_exists(path)) return nlohmann::json();
  try {
    const auto bytes = io::read_file(path, std::uint64_t{1} << 30, "run summary");
    return nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  } catch (const Error&) {
    return nlohmann::json();
  }
}

double scalar_value(const stats::Analysis& a, const std::string& name) {
  for (const auto& s : a.scalars)
    if (s.name == name) return s.value;
  return NAN;
}

}  // namespace

SavedStats load_stats(const std::string& dir) {
  const std::string path = dir + "/checkpoint/state.ckpt";
  if (!io::file_exists(path))
    throw Error(dir + " holds no run (" + path +
                " does not exist): give the folder of a run made with "
                "stats.enabled = true");
  const io::Checkpoint c = io::read_checkpoint(path);
  const auto* sec = c.find("stats");
  if (!sec)
    throw Error(dir +
                " has no statistics: it was run with stats.enabled = false; run it again with "
                "--set stats.enabled=true (or enable [stats] in its scene)");
  ByteReader r(sec->data(), sec->size(), "checkpoint " + path + " (stats)");
  SavedStats s{dir, c.physics_toml, c.physics_hash, stats::StatsSet::load(r), {c.physics_hash}, std::nullopt};
  if (const auto* m = c.find("merged")) {
    ByteReader rm(m->data(), m->size(), "checkpoint " + path + " (merged)");
    s.run_hashes = rm.get_vec<std::uint64_t>();
  }
  if (const auto* t = c.find("replica")) {
    ByteReader rt(t->data(), t->size(), "checkpoint " + path + " (replica)");
    s.replica = ReplicaTag::from(rt);
  }
  return s;
}

std::string merge_physics(const std::string& t) {
  return filter_physics(
      t, [](const std::string& sec, const std::string& key) { return !(sec == "[run]" && key == "seed"); });
}

std::string bed_physics(const std::string& t) {
  std::string out = filter_physics(t, [](const std::string& sec, const std::string& key) {
    if (sec == "[intruders]") return false;
    if (sec == "[run]" && key == "seed") return false;
    return !(sec == "[contact]" && key.find("intruder") != std::string::npos);
  });
  return out;
}

void check_reference(const SavedStats& ref, const std::string& physics_toml, const stats::Config& run) {
  const stats::Config& rc = ref.set.config();
  const std::string& ref_dir = ref.dir;
  if (rc.intruders != 0 || !ref.set.lab())
    throw Error("the reference " + ref_dir + " has " + std::to_string(rc.intruders) +
                " intruder(s): a reference is a run of the same bed with intruders.count = 0");
  if (const std::string d =
          scene::physics_difference(bed_physics(physics_toml), bed_physics(ref.physics_toml));
      !d.empty())
    throw Error("the reference " + ref_dir + " is not the same bed as this run (" + d +
                "); run the reference with this scene's bed, contact and drive and intruders.count = 0");
  if (const std::string d = run.reference_difference(rc); !d.empty())
    throw Error("the reference " + ref_dir + " was measured on another grid (" + d +
                "); use the same [stats] pixel and height");
}

SavedStats load_reference(const std::string& ref_dir, const std::string& physics_toml,
                          const stats::Config& run) {
  SavedStats ref = load_stats(ref_dir);
  check_reference(ref, physics_toml, run);
  return ref;
}

scene::SceneDef physics_scene(const std::string& physics_toml) {
  // The physics text writes Γ beside the amplitude in effect (with a drive); a scene takes one of them, and
  // the amplitude is the one that ran (drive.amplitude overrides Γ).
  const bool has_amplitude = physics_toml.find("\namplitude = ") != std::string::npos;
  const std::string drive_one_way =
      filter_physics(physics_toml, [&](const std::string& sec, const std::string& key) {
        return !(sec == "[drive]" && key == (has_amplitude ? "gamma" : "amplitude"));
      });
  return scene::load_scene_text(drive_one_way, "the run's physics");
}

std::map<std::string, double> physics_attributes(const scene::SceneDef& s) {
  std::map<std::string, double> m;
  for (int p = 0; p < 5; ++p)
    m[std::string("restitution_") + scene::kPairNames[p]] = s.restitution_of(static_cast<scene::PairType>(p));
  // The drive as it ran: Γ = A ω²/g from the amplitude in effect (drive.amplitude, or the one drive.gamma
  // gives), to 12 significant digits so that a scene written with Γ = 3.6 reads 3.6 again; no drive, Γ = 0;
  // without gravity Γ is undefined and left out.
  const double omega = 2.0 * std::numbers::pi * s.frequency;
  const double amplitude = s.amplitude_value();
  m["drive"] = s.drive ? 1 : 0;
  m["amplitude_m"] = amplitude;
  if (s.gravity > 0) m["gamma"] = std::stod(format_number(amplitude * omega * omega / s.gravity, 12));
  m["gravity_m_s2"] = s.gravity;
  m["stiffness_n_m"] = s.stiffness;
  m["host_mass_kg"] = s.host_mass;
  if (s.intruder_count() > 0) m["intruder_mass_kg"] = s.intruder_mass_value();
  m["frequency_hz"] = s.frequency;
  m["hosts"] = s.host_count();
  m["width_m"] = s.width;
  m["layers"] = s.host_count() * s.host_diameter / s.width;
  m["intruders"] = s.intruder_count();
  // The largest μ of the pair types, only when there is friction: frictionless runs' fields are as before.
  if (s.has_friction()) {
    double mu = 0;
    for (int p = 0; p < 5; ++p) mu = std::max(mu, s.friction_of(static_cast<scene::PairType>(p)));
    m["friction"] = mu;
  }
  return m;
}

WrittenAnalysis write_analysis(const std::string& dir, const stats::StatsSet& set,
                               const SavedStats* reference, const std::string& physics_toml,
                               const std::vector<std::string>& keep, const std::string& keep_hint,
                               bool replicas) {
  WrittenAnalysis out{stats::analyse(set, reference ? &reference->set : nullptr), {}};
  stats::Analysis& a = out.analysis;
  if (replicas)
    stats::add_replicas(a, set, reference ? &reference->set : nullptr);
  else
    a.notes.push_back("a partial merge: no jackknife replicas (the complete merge has them)");
  stats::block_correlations(a, set);
  std::string dropped;
  for (const auto& name : keep)
    if (std::none_of(a.fields.begin(), a.fields.end(), [&](const Field& f) { return f.name == name; }))
      dropped += (dropped.empty() ? "" : ", ") + name;
  if (!dropped.empty())
    throw Error("the analysis of " + dir + " would drop fields that " + dir + "/fields holds now (" +
                dropped + "); nothing was written" + keep_hint);
  const auto physics = physics_attributes(physics_scene(physics_toml));
  for (auto& f : a.fields) f.attrs.insert(physics.begin(), physics.end());
  // Fields and summary.json name the same analysis, so that a reader can tell a pair a stopped writer left.
  const std::string analysis_id = fields_hash(a.fields);
  io::write_fields(dir, a.fields, fields_about(dir, set.config(), analysis_id, scalar_value(a, "cycles")));
  nlohmann::json& j = out.json;
  j["fields_hash"] = analysis_id;
  // Paths relative to the run folder: outputs hold no absolute paths and survive moving the folder.
  j["reference"] = reference ? nlohmann::json(relative_to_run(reference->dir, dir)) : nlohmann::json();
  j["fields_dir"] = "fields";
  j["conventions"] = conventions(set.config());
  for (const auto& s : a.scalars)
    j["scalars"][s.name] = {{"value", std::isfinite(s.value) ? nlohmann::json(s.value) : nlohmann::json()},
                            {"error", std::isfinite(s.error) ? nlohmann::json(s.error) : nlohmann::json()},
                            {"n_effective", s.n_effective},
                            {"samples", s.samples},
                            {"unit", s.unit}};
  for (const auto& s : a.scalars)
    if (!s.jack.empty()) {
      nlohmann::json v = nlohmann::json::array();
      for (double x : s.jack) v.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json());
      j["scalars"][s.name]["jackknife"] = v;
      j["scalars"][s.name]["jackknife_groups"] = s.jack_groups;
    }
  j["maps"] = nlohmann::json::array();
  for (const auto& f : a.fields) {
    if (f.axes.size() >= 3 || fields::is_profile(f.name))
      j["maps"].push_back(f.name);
    else
      j["series"][f.name] = series_json(f);
  }
  j["notes"] = a.notes;
  j["block_cycles"] = set.config().block_cycles;
  j["physics"] = physics;
  return out;
}

std::vector<std::string> analysis_field_names(const stats::Config& c, bool reference) {
  const stats::StatsSet run(c);
  std::optional<stats::StatsSet> ref;
  if (reference && c.intruders > 0) {
    stats::Config rc = c;
    rc.intruders = 0;
    rc.obs = {.lab = true, .single = false, .pair = false, .clusters = false};
    ref.emplace(rc);
  }
  std::vector<std::string> names;
  for (const Field& f : stats::analyse(run, ref ? &*ref : nullptr).fields) names.push_back(f.name);
  if (c.obs.pair)
    for (int b = 0; b < c.bins; ++b) {
      for (const quantities::Quantity& q : quantities::all()) {
        if (!quantities::accumulated(q, c.rotates)) continue;
        names.push_back(fields::map_name(std::string(q.stem), 2, b));
        if (reference && !q.delta_label.empty())
          names.push_back(fields::map_name(std::string("d").append(q.stem), 2, b));
      }
      names.push_back("intruder_z_b" + std::to_string(b));
      names.push_back("intruder_z2_b" + std::to_string(b));
      names.push_back(fields::occupancy_name(2, b));
    }
  return names;
}

nlohmann::json balance_json(const stats::Balance& b) {
  nlohmann::json j;
  if (!b.cycle_floor_force.empty() && b.weight > 0) {
    const MeanError f = block_mean_error(b.cycle_floor_force);
    j["floor_force_balance"] = {{"mean_floor_force_N", f.mean},
                                {"error_N", f.error},
                                {"weight_N", b.weight},
                                {"ratio", f.mean / b.weight},
                                {"ratio_error", f.error / b.weight},
                                {"cycles", f.n},
                                {"n_effective", f.n_effective}};
  }
  if (b.injected != 0)
    j["energy_balance"] = {
        {"injected_J", b.injected},
        {"dissipated_J", b.dissipated},
        {"energy_change_J", b.energy_change},
        {"residual_over_injected", (b.injected - b.dissipated - b.energy_change) / b.injected},
        {"seconds", b.seconds}};
  return j;
}

void merge_into(SavedStats& into, const SavedStats& more, const std::string& what) {
  if (const std::string d =
          scene::physics_difference(merge_physics(into.physics_toml), merge_physics(more.physics_toml));
      !d.empty())
    throw Error("cannot merge " + what + " with " + into.dir + ": their physics differ (" + d +
                "); only runs of the same physics (seeds may differ) merge");
  for (std::uint64_t h : more.run_hashes)
    if (std::find(into.run_hashes.begin(), into.run_hashes.end(), h) != into.run_hashes.end())
      throw Error("cannot merge " + what +
                  ": it holds a run with the same physics and seed as one already "
                  "merged (the same trajectory would count twice); give runs with different run.seed");
  try {
    into.set.merge(more.set);
  } catch (const Error& e) {
    throw Error("cannot merge " + what + " with " + into.dir + ": " + e.what());
  }
  into.run_hashes.insert(into.run_hashes.end(), more.run_hashes.begin(), more.run_hashes.end());
}

nlohmann::json write_merged(const std::string& out, const SavedStats& merged,
                            const std::vector<std::string>& inputs, const std::string& scene_toml,
                            const SavedStats* reference, bool complete,
                            const std::vector<std::string>& incomplete) {
  io::make_dirs(out + "/checkpoint");
  io::Checkpoint c;
  c.physics_hash = merged.physics_hash;
  c.physics_toml = merged.physics_toml;
  ByteWriter w;
  merged.set.save(w);
  c.sections.emplace_back("stats", std::move(w.data()));
  // No "world" section: merged statistics cannot be resumed, only merged further or analysed.
  ByteWriter m;
  m.put_vec(merged.run_hashes);
  m.put<std::uint32_t>(static_cast<std::uint32_t>(inputs.size()));
  for (const auto& d : inputs) m.put_str(d);
  c.sections.emplace_back("merged", std::move(m.data()));
  io::write_checkpoint(out + "/checkpoint/state.ckpt", c);
  if (!scene_toml.empty()) io::write_file_atomic(out + "/scene.toml", scene_toml);
  nlohmann::json j;
  j["producer"] = producer_of_dir(out);
  j["merged_from"] = nlohmann::json::array();
  for (const auto& d : inputs) j["merged_from"].push_back(relative_to_run(d, out));
  j["runs"] = merged.set.runs();
  j["physics_hash"] = hex64(merged.physics_hash);
  j["complete"] = complete && incomplete.empty();
  if (!incomplete.empty()) {
    j["incomplete_members"] = nlohmann::json::array();
    for (const auto& d : incomplete) j["incomplete_members"].push_back(relative_to_run(d, out));
  }
  j.update(balance_json(merged.set.balance));
  // A partial merge (a set still running) is a look, rewritten every interval: the N·B replicas wait for the
  // complete one.
  j["stats"] =
      write_analysis(out, merged.set, reference, merged.physics_toml, {}, "", complete && incomplete.empty())
          .json;
  io::write_file_atomic(out + "/summary.json", j.dump(2) + "\n");
  return j;
}

void order_replica_set(std::vector<SavedStats>& runs) {
  std::size_t tagged = 0;
  for (const auto& r : runs) tagged += r.replica.has_value();
  if (tagged == 0) return;  // plain runs merge in the order given
  if (tagged != runs.size()) {
    for (const auto& r : runs)
      if (!r.replica)
        throw Error(
            "cannot merge " + r.dir +
            " into a replica set: it is not a member of one (the others were run "
            "with --replicas or --replica K --of N); merge the set first, then merge the result with it");
  }
  const ReplicaTag& first = *runs[0].replica;
  std::vector<const SavedStats*> by_index(static_cast<std::size_t>(first.of), nullptr);
  for (const auto& r : runs) {
    const ReplicaTag& t = *r.replica;
    if (t.of != first.of || t.base_seed != first.base_seed)
      throw Error("cannot merge " + r.dir + " with " + runs[0].dir +
                  ": they belong to different replica sets (" + "replica " + std::to_string(t.index) +
                  " of " + std::to_string(t.of) + " from run.seed " + std::to_string(t.base_seed) +
                  " vs replica " + std::to_string(first.index) + " of " + std::to_string(first.of) +
                  " from run.seed " + std::to_string(first.base_seed) + ")");
    if (by_index[t.index])
      throw Error("replica " + std::to_string(t.index) + " of " + std::to_string(t.of) +
                  " is given twice: " + by_index[t.index]->dir + " and " + r.dir);
    by_index[t.index] = &r;
  }
  std::string missing;
  for (int k = 0; k < first.of; ++k)
    if (!by_index[k]) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty())
    throw Error("the replica set of " + std::to_string(first.of) + " is incomplete: member(s) " + missing +
                " missing (run them with --replica K --of " + std::to_string(first.of) + ", then merge all " +
                std::to_string(first.of) + ")");
  // Replica order: the same sums as --replicas and an MPI job make.
  std::sort(runs.begin(), runs.end(),
            [](const SavedStats& a, const SavedStats& b) { return a.replica->index < b.replica->index; });
}

SavedStats merge_in_order(std::vector<SavedStats> runs) {
  if (runs.empty()) throw Error("nothing to merge");
  SavedStats merged = std::move(runs[0]);
  for (std::size_t i = 1; i < runs.size(); ++i) merge_into(merged, runs[i], runs[i].dir);
  return merged;
}

nlohmann::json merge_runs(const std::string& out, const std::vector<std::string>& dirs,
                          const std::optional<std::string>& reference) {
  if (dirs.size() < 2) throw Error("merge needs at least two run folders: vibrobed merge OUT DIR1 DIR2 ...");
  const std::string ock = out + "/checkpoint/state.ckpt";
  if (io::file_exists(ock) && io::read_checkpoint(ock).find("world"))
    throw Error(out + " holds a simulation run (" + ock + "); write the merged statistics to another folder");
  for (const auto& d : dirs)
    if (d == out) throw Error("merge: the output folder " + out + " is also an input; choose another OUT");
  std::vector<SavedStats> runs;
  for (const auto& d : dirs) runs.push_back(load_stats(d));
  order_replica_set(runs);
  std::vector<std::string> inputs;  // in merge order
  for (const auto& r : runs) inputs.push_back(r.dir);
  SavedStats merged = merge_in_order(std::move(runs));
  std::string scene_toml;
  std::optional<std::string> ref_dir = reference;
  if (io::file_exists(merged.dir + "/scene.toml")) {
    const auto bytes = io::read_file(merged.dir + "/scene.toml");
    scene_toml.assign(bytes.begin(), bytes.end());
    if (!ref_dir) {
      const scene::SceneDef sc = scene::load_scene_file(merged.dir + "/scene.toml");
      if (!sc.stats_reference.empty()) ref_dir = sc.stats_reference;
    }
  }
  std::optional<SavedStats> ref;
  if (ref_dir) ref = load_reference(*ref_dir, merged.physics_toml, merged.set.config());
  // A member that is not a finished run (interrupted, a periodic checkpoint, a partial merge) makes the merge
  // partial: merged all the same (a set still running is worth a look), but said so, naming the members.
  std::vector<std::string> incomplete;
  for (const auto& d : inputs) {
    const nlohmann::json s = read_summary(d);
    if (!(s.is_object() && s.value("complete", false) == true)) {
      incomplete.push_back(d);
      std::fprintf(
          stderr,
          "vibrobed merge: note: %s is not a finished run (%s): the merged statistics in %s are "
          "marked incomplete; finish it (vibrobed run --resume --out %s) and merge again\n",
          d.c_str(),
          s.is_object() ? "its summary.json says \"complete\": false" : "it has no readable summary.json",
          out.c_str(), d.c_str());
    }
  }
  return write_merged(out, merged, inputs, scene_toml, ref ? &*ref : nullptr, true, incomplete);
}

std::optional<std::string> recorded_reference(const std::string& dir, const nlohmann::json& summary,
                                              const std::string& hint) {
  // As summary.json records it (relative to the run folder; a plan's cached reference,
  // ROOT/.cache/reference/<hash>, is named nowhere else).
  const nlohmann::json recorded =
      summary.is_object() && summary.contains("stats") && summary["stats"].is_object()
          ? summary["stats"].value("reference", nlohmann::json())
          : nlohmann::json();
  if (!recorded.is_string() || recorded.get<std::string>().empty()) return std::nullopt;
  const std::string rel = recorded.get<std::string>();
  const std::filesystem::path p = std::filesystem::path(rel).is_absolute() ? std::filesystem::path(rel)
                                                                           : std::filesystem::path(dir) / rel;
  const std::string path = p.lexically_normal().string();
  if (!io::file_exists(path + "/checkpoint/state.ckpt"))
    throw Error(dir + " was analysed against the reference " + path + " (summary.json: \"reference\": \"" +
                rel + "\"), which is gone (no " + path + "/checkpoint/state.ckpt); analysed without it, " +
                dir + " would lose the fields that need it" + hint + ", or remake it by running " + dir +
                "'s scene again");
  return path;
}

nlohmann::json analyze_run(const std::string& dir, const std::optional<std::string>& reference,
                           std::string* used_reference) {
  SavedStats run = load_stats(dir);
  nlohmann::json summary;
  const std::string spath = dir + "/summary.json";
  if (io::file_exists(spath)) {
    const auto bytes = io::read_file(spath);
    try {
      summary = nlohmann::json::parse(bytes.begin(), bytes.end());
    } catch (const nlohmann::json::exception& e) {
      throw Error(spath + " is not valid JSON (" + e.what() + "); remove it and analyze again");
    }
  }
  std::optional<std::string> ref_dir = reference;
  const std::string hint =
      ": pass the reference with --reference REFDIR (a run of the same bed and grid with intruders.count = "
      "0)";
  if (!ref_dir) ref_dir = recorded_reference(dir, summary, hint);
  if (!ref_dir && io::file_exists(dir + "/scene.toml")) {
    const scene::SceneDef s = scene::load_scene_file(dir + "/scene.toml");
    if (!s.stats_reference.empty()) ref_dir = s.stats_reference;
  }
  std::optional<SavedStats> ref;
  if (ref_dir) ref = load_reference(*ref_dir, run.physics_toml, run.set.config());
  // Never fewer fields than DIR/fields has: a field that needed a reference now missing is refused, not
  // dropped (and the old arrays left unindexed).
  const std::vector<std::string> keep = io::indexed_field_names(dir);
  summary["stats"] =
      write_analysis(dir, run.set, ref ? &*ref : nullptr, run.physics_toml, keep,
                     ref ? "; remove " + dir + "/fields to write the fields anew"
                         : "; they need the reference run, and none was given or recorded" + hint)
          .json;
  io::write_file_atomic(spath, summary.dump(2) + "\n");
  if (used_reference) *used_reference = ref ? ref->dir : "";
  return summary;
}

void print_stats_report(const nlohmann::json& st) {
  auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  const auto& sc = st["scalars"];
  std::printf("  statistics: %.0f samples (%.0f cycles) in %.0f blocks from %.0f run(s); fields in fields/\n",
              num(sc["samples"]["value"]), num(sc["cycles"]["value"]), num(sc["blocks"]["value"]),
              num(sc["runs"]["value"]));
  if (sc.contains("halo_depth"))
    std::printf("  halo depth (ring D/2+d … 1.5 D): %.4f ± %.4f (n_eff %.0f)\n",
                num(sc["halo_depth"]["value"]), num(sc["halo_depth"]["error"]),
                num(sc["halo_depth"]["n_effective"]));
  if (sc.contains("halo_band_depletion"))
    std::printf(
        "  halo next to the intruder (its rows, (D+d)/2 … (D+d)/2 + D): %.4f ± %.4f; range %.3g ± %.2g mm; "
        "excess at 3–6 D %.4f ± %.4f\n",
        num(sc["halo_band_depletion"]["value"]), num(sc["halo_band_depletion"]["error"]),
        1e3 * num(sc["halo_band_range"]["value"]), 1e3 * num(sc["halo_band_range"]["error"]),
        num(sc["halo_band_excess"]["value"]), num(sc["halo_band_excess"]["error"]));
  if (sc.contains("eos_clip_fired"))
    std::printf("  EOS clip (n̄ > eos_clip · n_c) at the force pixels: %s\n",
                num(sc["eos_clip_fired"]["value"]) == 0
                    ? "never"
                    : (std::to_string(static_cast<long>(num(sc["eos_clip_fired"]["value"]))) + " of " +
                       std::to_string(static_cast<long>(num(sc["eos_clip_fired"]["samples"]))) + " values")
                          .c_str());
  const auto& se = st.contains("series") ? st["series"] : nlohmann::json::object();
  if (se.contains("force_md_mean") && se["force_md_mean"]["value"].size() > 3 &&
      !se["force_md_mean"]["value"][3].is_number()) {
    std::printf("  no samples with the intruders 3–4 D apart (time in that bin %.3f)\n",
                num(se["separation_time"]["value"][3]));
  } else if (se.contains("force_md_mean") && se["force_md_mean"]["value"].size() > 3) {
    std::printf("  cycle-averaged force at 3–4 D (W_I, attraction > 0): MD %.4f ± %.4f",
                num(se["force_md_mean"]["value"][3]), num(se["force_md_mean"]["error"][3]));
    std::printf(", EOS %.4f ± %.4f; time in bin %.3f\n", num(se["force_eos_mean"]["value"][3]),
                num(se["force_eos_mean"]["error"][3]), num(se["separation_time"]["value"][3]));
  }
  if (sc.contains("cluster_nn_distance"))
    std::printf(
        "  mean nearest-neighbour distance %.4g ± %.2g m, largest cluster %.3f ± %.3f of the intruders\n",
        num(sc["cluster_nn_distance"]["value"]), num(sc["cluster_nn_distance"]["error"]),
        num(sc["cluster_largest_fraction"]["value"]), num(sc["cluster_largest_fraction"]["error"]));
  for (const auto& n : st["notes"]) std::printf("  note: %s\n", n.get<std::string>().c_str());
}

}  // namespace vb::pipeline

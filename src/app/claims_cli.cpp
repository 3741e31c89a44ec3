// `vibrobed claims`: load run folders, evaluate the paper's claims (stats/claims.hpp), print the table.
#include "app/claims_cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "io/atomic_file.hpp"
#include "io/npy.hpp"
#include "io/run_folder.hpp"
#include "pipeline/stats_io.hpp"
#include "scene/load.hpp"
#include "stats/claims.hpp"

namespace vb::app {
namespace {

namespace fs = std::filesystem;

bool is_run(const fs::path& d) {
  if (fs::exists(d / "fields" / "index.json")) return true;
  // A run whose writer was stopped between the two renames of a fields swap (io::write_fields): a run, which
  // io::read_fields refuses with the repair.
  std::error_code ec;
  for (auto it = fs::directory_iterator(d, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
    if (it->path().filename().string().rfind("fields.old.tmp.", 0) == 0) return true;
  return false;
}

// A run folder to read, and whether the user named it (else it was found inside a folder named).
struct RunFolder {
  std::string dir;
  bool named = true;
};

// The run folders named: a run itself, or the runs directly inside a folder (hidden ones left out).
std::vector<RunFolder> run_folders(const std::vector<std::string>& args) {
  std::vector<RunFolder> out;
  for (const auto& a : args) {
    const fs::path p(a);
    if (is_run(p)) {
      out.push_back({a, true});
      continue;
    }
    if (!fs::is_directory(p))
      throw Error("claims: " + a +
                  " is not a folder: give run folders (the --out of vibrobed run) or a folder "
                  "holding them, e.g. out");
    std::vector<std::string> inside;
    for (const auto& e : fs::directory_iterator(p))
      if (e.is_directory() && e.path().filename().string().front() != '.' && is_run(e.path()))
        inside.push_back(e.path().string());
    if (inside.empty())
      throw Error(
          "claims: " + a + " holds no analysed run (no " + a +
          "/fields/index.json, nor in a subfolder): "
          "run a preset first (vibrobed run assets/scenes/paper-one.toml) or analyze it (vibrobed analyze)");
    std::sort(inside.begin(), inside.end());
    for (const auto& d : inside) out.push_back({d, false});
  }
  return out;
}

double num(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : NAN;
}

// A scalar of summary.json's stats.scalars, with its jackknife replicas ("jackknife": values, null for NaN;
// "jackknife_groups": replicas per independent run) where the analysis exported them.
stats::Scalar read_scalar(const std::string& name, const nlohmann::json& s, const std::string& spath) {
  stats::Scalar out{
      name, s.value("unit", ""), num(s["value"]), num(s["error"]), num(s["n_effective"]), num(s["samples"])};
  if (!s.contains("jackknife")) return out;
  const auto& jack = s["jackknife"];
  const auto& groups = s.contains("jackknife_groups") ? s["jackknife_groups"] : nlohmann::json();
  if (!jack.is_array() || !groups.is_array())
    throw Error(spath + ": stats.scalars." + name +
                ".jackknife must be an array of values with an array jackknife_groups beside it: vibrobed "
                "analyze rewrites it");
  for (const auto& v : jack) out.jack.push_back(num(v));
  std::size_t total = 0;
  for (const auto& g : groups) {
    if (!g.is_number_integer() || g.get<int>() < 0)
      throw Error(spath + ": stats.scalars." + name + ".jackknife_groups holds " + g.dump() +
                  ": replicas per run are counts (e.g. [10, 30]); vibrobed analyze rewrites it");
    out.jack_groups.push_back(g.get<int>());
    total += g.get<std::size_t>();
  }
  if (total != out.jack.size())
    throw Error(spath + ": stats.scalars." + name + " has " + std::to_string(out.jack.size()) +
                " jackknife values but its jackknife_groups count " + std::to_string(total) +
                ": vibrobed analyze rewrites it");
  return out;
}

// The simulated seconds of a run folder from its summary.json (cycles × period), NaN when unreadable.
double folder_seconds(const fs::path& dir) {
  try {
    const auto bytes = io::read_file((dir / "summary.json").string());
    const auto j = nlohmann::json::parse(bytes.begin(), bytes.end());
    const auto& st = j.at("stats");
    return num(st.at("scalars").at("cycles").at("value")) * num(st.at("conventions").at("period_s"));
  } catch (const std::exception&) {
    return NAN;
  }
}

// The independent runs behind the jackknife groups: the run itself, then its reference (stats.reference,
// relative to the run, as a normal path from here), so that runs sharing a reference leave its blocks out
// together.
void name_jack_sources(stats::ClaimRun& r, const nlohmann::json& st) {
  r.jack_sources = {r.dir};
  r.jack_source_seconds = {NAN};  // the run's own: ClaimRun::seconds() once the fields are read
  if (!st.contains("reference") || !st["reference"].is_string()) return;
  const fs::path ref = (fs::path(r.dir) / st["reference"].get<std::string>()).lexically_normal();
  r.jack_sources.push_back(ref.string());
  r.jack_source_seconds.push_back(folder_seconds(ref));
}

stats::ClaimRun load_run(const std::string& dir) {
  stats::ClaimRun r;
  r.dir = dir;
  r.fields = io::read_fields(dir);
  const std::string spath = dir + "/summary.json";
  if (io::file_exists(spath)) {
    const auto bytes = io::read_file(spath);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(bytes.begin(), bytes.end());
    } catch (const nlohmann::json::exception& e) {
      throw Error(spath + " is not valid JSON (" + e.what() + "): vibrobed analyze " + dir + " rewrites it");
    }
    // The physics that ran, from the resolved scene: fields written before the effective Γ was recorded
    // carry the raw drive.gamma key, and none carry gravity, stiffness or masses.
    if (j.contains("producer") && j["producer"].value("scene_toml", nlohmann::json()).is_string()) {
      try {
        r.physics = pipeline::physics_attributes(
            scene::load_scene_text(j["producer"]["scene_toml"].get<std::string>(), spath + " (producer)"));
      } catch (const Error& e) {
        std::fprintf(stderr,
                     "vibrobed: note: %s: its scene does not load here (%s); classified by its fields\n",
                     dir.c_str(), e.what());
      }
    }
    if (j.contains("stats") && j["stats"].contains("scalars"))
      for (const auto& [name, s] : j["stats"]["scalars"].items())
        r.scalars[name] = read_scalar(name, s, spath);
    if (j.contains("stats") && j["stats"].value("notes", nlohmann::json()).is_array())
      for (const auto& n : j["stats"]["notes"])
        if (n.is_string() && n.get<std::string>().find("correlation time") != std::string::npos)
          r.block_notes.push_back(n.get<std::string>());
    if (j.contains("stats")) name_jack_sources(r, j["stats"]);
  }
  if (!r.jack_source_seconds.empty()) r.jack_source_seconds[0] = r.seconds();
  stats::pad_held_bins(r);
  return r;
}

std::string pm(double v, double e, const std::string& unit) {
  char b[96];
  if (!std::isfinite(v)) return "—";
  if (std::isfinite(e) && e > 0)
    std::snprintf(b, sizeof b, "%.3g ± %.2g", v, e);
  else
    std::snprintf(b, sizeof b, "%.3g", v);
  return std::string(b) + (unit.empty() ? "" : " " + unit);
}

std::string decide_time_text(const stats::ClaimResult& r);

// An undecided claim (or a first look) bounds its effect where it cannot decide it (issue 24 §4): the weakest
// undecided condition's q lies within q ± 2σ (95 % for a normal error), stated with the condition.
std::string bound_text(const stats::ClaimResult& r) {
  if (r.verdict != stats::Verdict::undecided && r.verdict != stats::Verdict::first_look) return "";
  const stats::Condition* best = nullptr;
  auto consider = [&](const stats::Condition& c) {
    if (c.verdict != stats::Verdict::undecided || c.prerequisite || !std::isfinite(c.value) ||
        !(c.error > 0) || !std::isfinite(c.error))
      return;
    if (!best || std::fabs(c.z) < std::fabs(best->z)) best = &c;
  };
  for (const auto& c : r.conditions) {
    if (c.comparison == stats::Comparison::all)
      for (const auto& p : c.parts) consider(p);
    else
      consider(c);
  }
  if (!best) return "";
  char b[96];
  std::snprintf(b, sizeof b, "bound (2σ): q in [%.3g, %.3g] for ", best->value - 2 * best->error,
                best->value + 2 * best->error);
  return b + best->text;
}

std::string decide_text(const stats::ClaimResult& r) {
  if (r.verdict != stats::Verdict::undecided && r.verdict != stats::Verdict::first_look) return "";
  const std::string bound = bound_text(r);
  std::string d = decide_time_text(r);
  return bound.empty() ? d : d + "; " + bound;
}

std::string decide_time_text(const stats::ClaimResult& r) {
  if (std::isinf(r.decide_factor)) return r.decide_note.empty() ? "never at these values" : r.decide_note;
  if (std::isnan(r.decide_seconds) && std::isnan(r.decide_factor))
    return r.decide_note.empty() ? "not estimable yet (a value or its error is missing)" : r.decide_note;
  char b[160];
  if (r.decide_run == "every run")
    std::snprintf(b, sizeof b, "every run × %.2g (the longest to ≈ %.0f s simulated)", r.decide_factor,
                  r.decide_seconds);
  else
    std::snprintf(b, sizeof b, "%s to ≈ %.0f s simulated (× %.2g)", r.decide_run.c_str(), r.decide_seconds,
                  r.decide_factor);
  std::string out = b;
  if (!r.decide_note.empty()) out += "; " + r.decide_note;
  return out;
}

std::string headline(const stats::ClaimResult& r) {
  if (r.numbers.empty()) return "—";
  const auto& n = r.numbers.front();
  return n.name + " = " + pm(n.value, n.error, n.unit);
}

std::string significance_text(const stats::ClaimResult& r) {
  if (r.verdict == stats::Verdict::not_run || !std::isfinite(r.significance)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.1fσ", r.significance);
  return b;
}

// A condition's z, with the t and ν it came from where ν is finite: " (t = 2.1, ν = 2: 1.3σ)".
std::string z_text(const stats::Condition& c) {
  if (!std::isfinite(c.z)) return "";
  char b[96];
  if (std::isfinite(c.origin.dof) && std::isfinite(c.t))
    std::snprintf(b, sizeof b, " (t = %.3g, ν = %.3g: %.3gσ)", c.t, c.origin.dof, c.z);
  else
    std::snprintf(b, sizeof b, " (%.3gσ)", c.z);
  return b;
}

// The verdict with the way an undecided claim or a first look is heading.
std::string verdict_line(const stats::ClaimResult& r) {
  const std::string h = stats::heading_text(r);
  return stats::verdict_text(r) + (h.empty() ? "" : ", " + h);
}

nlohmann::json origin_json(const stats::ErrorOrigin& o) {
  return {{"error_source", o.source},
          {"dof", std::isfinite(o.dof) ? nlohmann::json(o.dof) : nlohmann::json("inf")}};
}

nlohmann::json condition_json(const stats::Condition& c) {
  auto jn = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j = {{"text", c.text},
                      {"value", jn(c.value)},
                      {"error", jn(c.error)},
                      {"z", jn(c.z)},
                      {"t", jn(c.t)},
                      {"effect", jn(c.effect)},
                      {"verdict", stats::verdict_name(c.verdict)}};
  j.update(origin_json(c.origin));
  if (!c.parts.empty()) {
    j["parts"] = nlohmann::json::array();
    for (const auto& p : c.parts) j["parts"].push_back(condition_json(p));
  }
  return j;
}

nlohmann::json to_json(const stats::ClaimResult& r) {
  auto jn = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j = {
      {"id", r.id},
      {"figure", r.figure},
      {"paper", r.paper},
      {"rule", r.rule},
      {"presets", r.presets},
      {"runs", r.runs},
      {"verdict", stats::verdict_name(r.verdict)},
      {"verdict_text", stats::verdict_text(r)},
      {"blocks", r.blocks < 0 ? nlohmann::json() : nlohmann::json(r.blocks)},
      {"heading", stats::heading_text(r)},
      {"lean_z", jn(r.lean_z)},
      {"significance", jn(r.significance)},
      {"decide_factor", std::isinf(r.decide_factor) ? nlohmann::json("never") : jn(r.decide_factor)},
      {"decide_seconds", jn(r.decide_seconds)},
      {"bound", bound_text(r)},
      {"decide_run", r.decide_run},
      {"decide_note", r.decide_note},
      {"error_note", r.error_note},
      {"note", r.note}};
  j["decide_runs"] = nlohmann::json::array();
  for (const auto& s : r.decide_runs)
    j["decide_runs"].push_back({{"run", s.run}, {"seconds", jn(s.seconds)}});
  j["numbers"] = nlohmann::json::array();
  for (const auto& n : r.numbers) {
    nlohmann::json jn_ = {{"name", n.name}, {"value", jn(n.value)}, {"error", jn(n.error)}, {"unit", n.unit}};
    jn_.update(origin_json(n.origin));
    j["numbers"].push_back(jn_);
  }
  j["conditions"] = nlohmann::json::array();
  for (const auto& c : r.conditions) j["conditions"].push_back(condition_json(c));
  return j;
}

// A markdown table cell: a '|' in the text would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string markdown(const std::vector<stats::ClaimResult>& results,
                     const std::vector<stats::ClaimRun>& runs) {
  std::ostringstream o;
  o << "## The paper's claims against the runs\n\nWritten by `vibrobed claims";
  for (const auto& r : runs) o << " " << r.dir;
  o << " --markdown FILE`. Runs: ";
  if (runs.empty()) o << "none (every claim is *not run*; the presets named make the runs).";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    char b[64];
    std::snprintf(b, sizeof b, " (%.0f s simulated)", runs[i].seconds());
    o << (i ? ", " : "") << "`" << runs[i].dir << "`" << b;
  }
  o << "\n\n| claim | paper | verdict | measured | significance | decided | runs |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    std::string used;
    for (const auto& d : r.runs) used += (used.empty() ? "" : ", ") + ("`" + d + "`");
    if (r.verdict == stats::Verdict::not_run) used = r.note;
    o << "| `" << r.id << "` | " << cell(r.figure) << " | " << cell(verdict_line(r)) << " | "
      << cell(headline(r)) << " | " << significance_text(r) << " | " << cell(decide_text(r)) << " | "
      << cell(used) << " |\n";
  }
  o << "\n" << stats::claims_method_markdown() << "\n### The claims and their rules\n\n";
  for (const auto& r : results) {
    std::string presets;
    for (const auto& p : r.presets) presets += (presets.empty() ? "" : ", ") + ("`" + p + "`");
    o << "- **`" << r.id << "`** (" << r.figure << "; " << presets << "). Paper: “" << r.paper
      << "” Rule: " << r.rule << ".\n";
  }
  return o.str();
}

}  // namespace

// Why a run belongs to none of the systems the claims use: the differences from the nearest one (fewest
// differences); empty when it belongs to one.
std::string outside_every_system(const stats::RunPhysics& p) {
  std::vector<std::string> best;
  bool first = true;
  for (const auto& c : stats::paper_claims())
    for (const auto& sys : c.systems) {
      const auto d = stats::system_differences(p, sys);
      if (d.empty()) return "";
      if (first || d.size() < best.size()) best = d;
      first = false;
    }
  std::string out;
  for (const auto& x : best) out += (out.empty() ? "" : "; ") + x;
  return out;
}

namespace {

// The runs found: a run found inside a folder that cannot be read now (an extension rewriting it, a damaged
// pair) is skipped with a note, so one busy folder does not hide the others; a run named itself is read or
// refused.
std::vector<stats::ClaimRun> read_runs(const std::vector<std::string>& dirs,
                                       std::vector<std::string>& skipped) {
  std::vector<stats::ClaimRun> runs;
  for (const RunFolder& f : run_folders(dirs)) {
    if (f.named) {
      runs.push_back(load_run(f.dir));
      continue;
    }
    try {
      runs.push_back(load_run(f.dir));
    } catch (const Error& e) {
      std::fprintf(stderr, "vibrobed: note: claims skips %s: %s\n", f.dir.c_str(), e.what());
      skipped.push_back(f.dir);
    }
  }
  if (runs.empty())
    throw Error("claims: no run could be read (skipped: " + format_list(skipped) +
                "); name one run folder to see why");
  return runs;
}

void print_json(const std::vector<stats::ClaimRun>& runs, const std::vector<std::string>& skipped,
                const std::vector<stats::ClaimResult>& results) {
  nlohmann::json j;
  j["runs"] = nlohmann::json::array();
  for (const auto& r : runs) {
    const stats::RunPhysics p = stats::run_physics(r);
    j["runs"].push_back(
        {{"dir", r.dir},
         {"seconds", std::isfinite(r.seconds()) ? nlohmann::json(r.seconds()) : nlohmann::json()},
         {"intruders", p.intruders},
         {"physics_known", p.known},
         {"outside_systems", outside_every_system(p)}});
  }
  j["skipped"] = skipped;
  j["claims"] = nlohmann::json::array();
  for (const auto& r : results) j["claims"].push_back(to_json(r));
  std::printf("%s\n", j.dump(2).c_str());
}

void print_runs(const std::vector<stats::ClaimRun>& runs) {
  std::printf("vibrobed claims: %zu run folder(s)\n", runs.size());
  for (const auto& r : runs) {
    const stats::RunPhysics p = stats::run_physics(r);
    if (p.known) {
      std::printf("  %s: %.0f s, %d intruder(s), e_HH %.2g e_HI %.2g e_II %.2g, Γ %g, %.3g layers%s\n",
                  r.dir.c_str(), r.seconds(), p.intruders, p.e_hh, p.e_hi, p.e_ii, p.gamma, p.layers,
                  p.friction > 0 ? (", μ " + format_number(p.friction, 3)).c_str() : "");
      if (const std::string d = p.intruders > 0 ? outside_every_system(p) : ""; !d.empty())
        std::printf("    in none of the paper's systems: %s\n", d.c_str());
    } else
      std::printf(
          "  %s: no physics attributes (written by vibrobed analyze since claims exist): not classified\n",
          r.dir.c_str());
  }
}

void print_claim(const stats::ClaimResult& r) {
  std::printf("\n%-20s %-22s %s", r.id.c_str(), r.figure.c_str(), stats::verdict_text(r).c_str());
  // Decided: how strongly; undecided or a first look: which way it leans, with that z.
  if (const std::string h = stats::heading_text(r); !h.empty())
    std::printf(", %s", h.c_str());
  else if (r.verdict != stats::Verdict::not_run)
    std::printf(" (%s)", significance_text(r).c_str());
  std::printf("\n  paper: \"%s\"\n", r.paper.c_str());
  for (const auto& n : r.numbers)
    std::printf("  %s = %s%s\n", n.name.c_str(), pm(n.value, n.error, n.unit).c_str(),
                n.origin.source.empty() ? "" : ("  [" + n.origin.source + "]").c_str());
  for (const auto& c : r.conditions)
    std::printf("    [%s] %s%s\n", stats::verdict_name(c.verdict), c.text.c_str(), z_text(c).c_str());
  if (const std::string d = decide_text(r); !d.empty()) std::printf("  decided: %s\n", d.c_str());
  if (!r.runs.empty()) {
    std::string used;
    for (const auto& d : r.runs) used += (used.empty() ? "" : ", ") + d;
    std::printf("  runs: %s\n", used.c_str());
  }
  if (!r.note.empty()) std::printf("  %s\n", r.note.c_str());
  if (!r.error_note.empty()) std::printf("  %s\n", r.error_note.c_str());
}

}  // namespace

int claims_command(const std::vector<std::string>& dirs, bool json, const std::string& md_path) {
  // The table never replaces what it reads: a run's summary.json, fields or checkpoint.
  if (!md_path.empty()) io::check_output_file(md_path, "--markdown");
  std::vector<std::string> skipped;
  const std::vector<stats::ClaimRun> runs = read_runs(dirs, skipped);
  const std::vector<stats::ClaimResult> results = stats::evaluate_claims(runs);
  if (!md_path.empty()) {
    if (const auto parent = fs::path(md_path).parent_path(); !parent.empty()) io::make_dirs(parent.string());
    io::write_file_atomic(md_path, markdown(results, runs));
  }
  if (json) {
    print_json(runs, skipped, results);
    return 0;
  }
  print_runs(runs);
  for (const auto& r : results) print_claim(r);
  if (!md_path.empty()) std::printf("\nwrote %s\n", md_path.c_str());
  return 0;
}

}  // namespace vb::app

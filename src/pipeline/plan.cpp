// The plan: outputs → checks → jobs (trajectories and what rides on them, the reference, the analysis, the
// figures, the exports) → cost.
#include "pipeline/plan.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/format.hpp"
#include "core/frame_size.hpp"
#include "core/hash.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/schedule.hpp"
#include "pipeline/statistics_curve.hpp"
#include "pipeline/stats_io.hpp"
#include "render/figure.hpp"
#include "render/movie_frame.hpp"
#include "scene/keys.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

namespace vb::pipeline {
namespace {

// PHYSICS.md §6: the ~5 % halo reaches a signal-to-noise of about 6 at 200 simulated seconds; the error falls
// as 1/√T (block averages over cycles longer than the correlation time). The fallback when no measured curve
// (assets/accuracy/statistics.json, from `vibrobed bench accuracy`) is found.
constexpr double kHaloDepth = 0.05, kHaloSnrAt200 = 6, kHaloSeconds = 200;
// A movie frame as PNG: disks on a flat background compress to about 0.25 bytes per pixel (the demo's
// 960×540 frames: 119 MB for 900).
constexpr double kPngBytesPerPixel = 0.25;

std::string hex16(std::uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

// σ(T) = σ₁/√T for the halo depth and, when measured, the force at 3–4 D, with where they come from.
struct ErrorModel {
  double halo_sigma1 = kHaloDepth / kHaloSnrAt200 * std::sqrt(kHaloSeconds);  // √s
  std::optional<double> force_sigma1;                                         // W_I √s
  std::string source;
  std::vector<std::string> notes;
};

ErrorModel error_model(const scene::SceneDef& s, const PlanOptions& o) {
  ErrorModel m;
  const std::optional<std::string> path =
      o.statistics_data ? (o.statistics_data->empty() ? std::nullopt : o.statistics_data)
                        : find_statistics_data();
  const std::string constants = "PHYSICS.md §6 constants (a ~5 % halo at signal-to-noise 6 after 200 s)";
  if (!path) {
    m.source = constants +
               "; no measured curve found (assets/accuracy/statistics.json, written by `vibrobed bench "
               "accuracy --only stats --write-plan-data FILE`)";
    return m;
  }
  const StatisticsData d = read_statistics_data(*path);
  if (d.halo_sigma1)
    m.halo_sigma1 = *d.halo_sigma1;
  else
    m.notes.push_back(*path + " has no halo-depth curve: the halo estimate uses the " + constants);
  m.force_sigma1 = d.force_sigma1;
  std::ostringstream src;
  src << "measured curve " << *path << " (" << d.hosts << " hosts, " << d.width << " m, " << d.integrator
      << " at t_c/dt = " << d.tc_over_dt;
  if (d.halo_max_seconds > 0 || d.force_max_seconds > 0) {
    if (d.halo_sigma1 && d.halo_max_seconds > 0)
      src << "; halo up to " << std::llround(d.halo_max_seconds) << " s";
    if (d.force_sigma1 && d.force_max_seconds > 0)
      src << "; force up to " << std::llround(d.force_max_seconds) << " s";
  } else {
    src << ", up to " << std::llround(d.max_seconds) << " s";
  }
  src << (d.measured.empty() ? "" : "; " + d.measured) << ")";
  m.source = src.str();
  std::string diff;
  auto differ = [&](const char* key, double scene_v, double data_v) {
    if (data_v != 0 && std::fabs(scene_v - data_v) > 1e-9 * std::fabs(data_v)) {
      std::ostringstream t;
      t << (diff.empty() ? "" : ", ") << key << " " << scene_v << " vs " << data_v;
      diff += t.str();
    }
  };
  differ("bed.hosts", s.host_count(), d.hosts);
  differ("bed.width", s.width, d.width);
  differ("intruders.diameter", s.intruder_diameter, d.intruder_diameter);
  differ("drive.gamma", s.gamma, d.gamma);
  differ("drive.frequency", s.frequency, d.frequency);
  differ("contact.restitution (host–host)", s.restitution_of(scene::PairType::HostHost), d.restitution);
  differ("contact.restitution (host–intruder)", s.restitution_of(scene::PairType::HostIntruder),
         d.restitution_host_intruder);
  differ("run.tc_over_dt", s.tc_over_dt, d.tc_over_dt);
  if (!d.integrator.empty() && s.integrator != d.integrator)
    diff += (diff.empty() ? "" : ", ") + std::string("run.integrator");
  if (!diff.empty())
    m.notes.push_back("the curve was measured on another bed (" + diff +
                      "): the estimate only carries its 1/√T scaling over to this scene");
  if (s.intruder_count() == 2 && m.force_sigma1) {
    const std::string share = format_decimals(d.force_bin_share, 2);
    m.notes.push_back("the force curve's intruders (started 3.5 D apart) spent " + share +
                      " of the time at 3–4 D; a run whose intruders spend a share f there has errors × √(" +
                      share + " / f)");
  }
  return m;
}

// A run folder's trajectory is done when its summary has the cycles (and, where needed, the statistics).
struct FolderState {
  std::int64_t cycles = 0, steps = 0;
  bool complete = false, stats = false, checkpoint = false;
  std::string physics_hash;  // hex, "" when unknown
};
FolderState folder_state(const std::string& dir) {
  FolderState f;
  const nlohmann::json j = read_json(dir + "/summary.json");
  if (j.is_object()) {
    f.cycles = j.value("measured_cycles", std::int64_t{0});
    f.steps = j.value("steps", std::int64_t{0});
    f.complete = j.value("complete", false);
    f.stats = j.contains("stats");
    f.physics_hash = j.value("physics_hash", std::string());
  }
  f.checkpoint = io::file_exists(dir + "/checkpoint/state.ckpt");
  return f;
}

// Frames 0 … frames−1 already in DIR/frames: one listing of the folder (a long movie's plan must not stat
// every frame it could have).
std::int64_t frames_on_disk(const std::string& dir, std::int64_t frames) {
  std::error_code ec;
  std::filesystem::directory_iterator it(dir + "/frames", ec), end;
  std::int64_t n = 0;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    long long i = -1;
    char tail[8] = "";
    if (f.size() == 15 && std::sscanf(f.c_str(), "frame_%5lld.%3s", &i, tail) == 2 &&
        std::string(tail) == "png" && i >= 0 && i < frames)
      ++n;
  }
  return n;
}

// The space the plan's new files take against what the folder's file system has free: refused before any
// work (a run on a full disk fails after its first frames). Frames at kPngBytesPerPixel, snapshots at their
// bytes per particle.
void refuse_short_disk(const Plan& p, const std::string& dir, int particles) {
  double need = 0;
  for (const MovieJob& m : p.movies)
    if (!m.complete())
      need += static_cast<double>(m.frames - m.frames_on_disk) * m.width * m.height * kPngBytesPerPixel;
  for (const SnapshotJob& j : p.snapshots)
    if (!j.done) need += static_cast<double>(j.count) * particles * (j.spec.format == "vtk" ? 64 : 160);
  std::filesystem::path at = std::filesystem::absolute(dir);
  std::error_code ec;
  while (!at.empty() && !std::filesystem::exists(at, ec) && at != at.parent_path()) at = at.parent_path();
  const auto sp = std::filesystem::space(at, ec);
  if (ec || need <= static_cast<double>(sp.available)) return;
  throw Error(
      "the outputs need about " + human_bytes(need) + " (movie frames and snapshots) but " + at.string() +
      " has " + human_bytes(static_cast<double>(sp.available)) +
      " free: shorten movie.seconds or export.seconds, lower their rate or movie.size, or free space");
}

// A force figure's `with` run that has no fields yet: the run goes ahead, and its inset gains that curve once
// the other run exists. Says which scene makes it where a preset of that name is at hand.
std::string with_prerequisite(const std::string& with, std::size_t i, const std::string& dir) {
  const std::string name = std::filesystem::path(with).filename().string();
  const std::string preset = "assets/scenes/" + name + ".toml";
  const std::string make =
      io::file_exists(preset) ? "vibrobed plan " + preset + " prices it, vibrobed run " + preset + " makes it"
                              : "run the scene whose folder it is";
  return "figure[" + std::to_string(i) + "].with = '" + with + "' has no fields yet (" + make +
         "): until then the inset shows this run alone; afterwards vibrobed render " + dir +
         " --field force --with " + with + " redraws it";
}

// The checks of one [[figure]] against what the run will produce. Returns what it needs.
fields::Need check_figure(const scene::FigureSpec& f, std::size_t i, int k, const stats::Config* c,
                          const dem::WorldParams& p) {
  const std::string at = "figure[" + std::to_string(i) + "]";
  const fields::Need n = fields::need(f.field);
  const std::string where = at + ".field = '" + f.field + "'";
  if (n.intruders < 0)
    throw Error(
        where +
        " is not a field: choose dn1, dk1, dn2, dk2, n0, k0, p0, n1, k1, p1, n2, k2, force, halo_profile or "
        "separation");
  if (n.intruders != 0 && n.intruders != k)
    throw Error(where + " is measured around " + std::to_string(n.intruders) + " intruder" +
                (n.intruders == 1 ? "" : "s") + ", but the scene has " + std::to_string(k) +
                ": set intruders.count = " + std::to_string(n.intruders) + " or choose a field of " +
                std::to_string(k) + " intruders");
  const fields::MapName m = fields::parse_map(f.field);
  const int bin = m.bin >= 0 ? m.bin : f.bin;
  if (bin >= 0) {
    if (n.intruders != 2)
      throw Error(at + ".bin = " + std::to_string(bin) + ": only two-intruder fields have separation bins");
    if (c && bin >= c->bins)
      throw Error(at + ".bin = " + std::to_string(bin) + " is outside the mapped separation bins 0 … " +
                  std::to_string(c->bins - 1) +
                  " (stats.max_separation): raise stats.max_separation or choose a "
                  "lower bin");
  }
  for (int s : f.slices)
    if (s < 0 || s >= p.slices_per_cycle)
      throw Error(at + ".slices: slice " + std::to_string(s) + " is outside 0 … " +
                  std::to_string(p.slices_per_cycle - 1) + " (the phase slices of a cycle)");
  if (n.map) {
    render::MapFigureOptions mo;
    mo.slices = f.slices;
    if (f.width) mo.width = f.width;
    try {
      render::check_map_figure(mo);
    } catch (const Error& e) {
      throw Error(at + ": " + e.what());
    }
  }
  if (f.field == "halo_profile" || f.field == "separation") {
    render::PanelFigureOptions po;
    if (f.width) po.width = f.width;
    if (f.height) po.height = f.height;
    try {
      render::check_panel_figure(po);
    } catch (const Error& e) {
      throw Error(at + ": " + e.what());
    }
  }
  if (!f.with.empty()) {
    if (f.field != "force")
      throw Error(at + ".with = '" + f.with +
                  "' is a second run for the force inset: use it with field = 'force'");
  }
  if (f.labels.size() > (f.with.empty() ? 1u : 2u))
    throw Error(at + ".labels names this run" + std::string(f.with.empty() ? "" : " and `with`") +
                ": give at most " + (f.with.empty() ? "one" : "two"));
  return n;
}

}  // namespace

nlohmann::json read_json(const std::string& path) {
  if (!io::file_exists(path)) return nlohmann::json();
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

std::int64_t sample_stride(double rate, double frequency, std::int64_t steps_per_cycle,
                           const std::string& what) {
  const double per_cycle = rate / frequency;
  const auto pc = static_cast<std::int64_t>(std::llround(per_cycle));
  if (pc < 1 || std::fabs(per_cycle - static_cast<double>(pc)) > 1e-9 || steps_per_cycle % pc != 0)
    throw Error(what + " = " + format_number(rate, 6) + " samples/s is " + format_number(per_cycle, 6) +
                " per cycle, which must be a whole number dividing the " + std::to_string(steps_per_cycle) +
                " steps per cycle (e.g. " + format_number(20 * frequency, 6) +
                " per second, one per phase slice, or " + format_number(frequency, 6) + ", one per cycle)");
  return steps_per_cycle / pc;
}

scene::SceneDef fit_blocks_to_length(const scene::SceneDef& s, std::string* note) {
  scene::SceneDef r = s;
  if (s.stats_block_cycles * 2 > s.cycles && s.cycles >= 2) {
    r.stats_block_cycles = std::max<std::int64_t>(1, s.cycles / 10);
    if (!r.stats_block_cycles_asked) r.stats_block_cycles_asked = s.stats_block_cycles;
    if (note)
      *note = "stats.block_cycles " + std::to_string(s.stats_block_cycles) + " → " +
              std::to_string(r.stats_block_cycles) + ": the run (" + std::to_string(s.cycles) +
              " cycles) is shorter than two blocks (for this run only: its scene.toml keeps " +
              std::to_string(r.stats_block_cycles_asked) + "; extending it keeps its blocks)\n";
  }
  return r;
}

std::int64_t measured_cycles_in(const std::string& dir) {
  return folder_state(dir).cycles;
}

scene::SceneDef reference_scene(const scene::SceneDef& s) {
  scene::SceneDef r = s;
  r.name = "reference";
  r.intruders = 0;
  r.intruder_positions.clear();
  r.stats_enabled = true;
  r.stats_reference.clear();
  r.outputs = {};
  return r;
}

ReferencePlan reference_plan(const scene::SceneDef& s, const std::string& root) {
  const scene::SceneDef r = reference_scene(s);
  const stats::Config rc = stats_config(r, scene::make_world_params(r));
  // Exactly what determines the reference's fields: the host bed's physics, the seed and the grid (not the
  // intruders, so the scenes of Figs 1, 2 and 5 share one).
  std::ostringstream key;
  key << bed_physics(scene::physics_toml(r)) << "seed=" << r.seed << " pixel=" << rc.pixel << " nz=" << rc.nz
      << " block=" << rc.block_cycles;
  const std::string text = key.str();
  ReferencePlan rp;
  rp.hash = hex16(hash_bytes(text.data(), text.size()));
  rp.dir = root + "/.cache/reference/" + rp.hash;
  rp.cycles = s.cycles;
  rp.cached_cycles = measured_cycles_in(rp.dir);
  return rp;
}

namespace {

// Two outputs that would write the same file or folder: the second would silently replace the first's work.
// Refused before any work, naming both sections and the fix.
void refuse_output_collisions(const Plan& p) {
  std::map<std::string, int> figures;
  for (const FigureJob& f : p.figures)
    if (const auto [it, fresh] = figures.emplace(f.path, f.index); !fresh)
      throw Error("figure[" + std::to_string(it->second) + "] and figure[" + std::to_string(f.index) +
                  "] would both write " + f.path + ": give one of them its own file = \"NAME.png\"" +
                  (f.named_by_bin ? " or bin = N" : ""));
  std::map<std::string, int> exports;
  auto claim = [&](const std::string& dir, int index) {
    if (const auto [it, fresh] = exports.emplace(dir, index); !fresh)
      throw Error("export[" + std::to_string(it->second) + "] and export[" + std::to_string(index) +
                  "] would both write " + dir +
                  "/: one [[export]] per format (list every field of an npy export "
                  "in one fields = [...], one snapshot window per format)");
  };
  for (const FieldExportJob& e : p.field_exports) claim(e.dir, e.index);
  for (const SnapshotJob& e : p.snapshots) claim(e.dir, e.index);
}

}  // namespace

Plan make_plan(const scene::SceneDef& s, const std::string& dir, const PlanOptions& o) {
  if (o.target_error && (!(*o.target_error > 0) || !std::isfinite(*o.target_error)))
    throw Error(
        "--target-error must be a positive standard error, e.g. 0.005 (halo depth) or 0.01 (force, W_I)");
  Plan p;
  p.scene = s.name;
  p.dir = dir;
  const int k = s.intruder_count();
  const char* observer = k == 0 ? "lab" : k == 1 ? "single" : k == 2 ? "pair" : "clusters";
  const dem::WorldParams prm = scene::make_world_params(s);
  const std::int64_t spc = prm.steps_per_cycle();
  const std::int64_t ms = s.settle_cycles * spc;

  // What the outputs need.
  const auto& out = s.outputs;
  bool need_ref = false, need_impulse = false;
  const bool field_export =
      std::any_of(out.exports.begin(), out.exports.end(), [](const auto& e) { return !e.snapshots(); });
  const bool folder_underlay = !o.underlay_fields.empty();
  const bool need_stats =
      !out.figures.empty() || field_export ||
      (!folder_underlay &&
       std::any_of(out.movies.begin(), out.movies.end(), [](const auto& m) { return !m.underlay.empty(); }));
  // A scene without output sections runs as written (statistics when [stats] says so).
  p.stats = out.empty() ? s.stats_enabled : need_stats;
  scene::SceneDef run = s;
  run.stats_enabled = p.stats;
  if (!out.empty()) run.stats_reference.clear();  // the plan's reference serves the analysis
  std::optional<stats::Config> cfg;
  if (p.stats) cfg = stats_config(run, prm);
  const stats::Config* c = cfg ? &*cfg : nullptr;

  for (std::size_t i = 0; i < out.figures.size(); ++i) {
    const scene::FigureSpec& f = out.figures[i];
    const fields::Need n = check_figure(f, i, k, c, prm);
    if (!f.with.empty() && !io::file_exists(f.with + "/fields/index.json"))
      p.prerequisites.push_back(with_prerequisite(f.with, i, dir));
    need_ref |= (n.reference || f.arrows == "on") && k > 0;
    need_impulse |= n.impulse;
    const fields::MapName m = fields::parse_map(f.field);
    const bool binned = f.field != "force" && m.intruders == 2 && m.bin < 0;
    const bool by_bin = binned && f.bin < 0 && f.file.empty();
    const std::string name =
        !f.file.empty()
            ? f.file
            : f.field + (binned ? "_b" + (f.bin >= 0 ? std::to_string(f.bin) : std::string("<3–4 D>")) : "") +
                  ".png";
    p.figures.push_back({static_cast<int>(i), f, dir + "/figures/" + name, by_bin});
    p.renders.push_back(p.figures.back().path);
  }
  for (std::size_t i = 0; i < out.movies.size(); ++i) {
    const scene::MovieSpec& m = out.movies[i];
    const std::string at = "movie[" + std::to_string(i) + "]";
    MovieJob j;
    j.index = static_cast<int>(i);
    j.spec = m;
    const auto size = parse_frame_size(m.size);
    if (!size) throw Error(at + ".size = '" + m.size + "' must look like 1280x720");
    std::tie(j.width, j.height) = *size;
    try {
      render::check_movie_size(j.width, j.height);
    } catch (const Error& e) {
      throw Error(at + ".size: " + e.what());
    }
    // Checked at load too; again here for flags set after it (`vibrobed movie`).
    if (const std::string why = scene::movie_layout_problem(m, i); !why.empty()) throw Error(why);
    j.stride = sample_stride(m.rate, s.frequency, spc, at + ".rate");
    j.from = ms + std::llround(m.start * s.frequency) * spc;
    j.frames = std::llround(m.seconds * s.frequency) * spc / j.stride;
    if (j.frames < 1)
      throw Error(at + ".seconds = " + std::to_string(m.seconds) + " records no frame: raise it");
    j.to = j.from + (j.frames - 1) * j.stride;
    // The first movie's frames go to DIR/frames, the others' to DIR/movie<i>/frames.
    j.dir = i == 0 ? dir : dir + "/movie" + std::to_string(i);
    j.frames_on_disk = frames_on_disk(j.dir, j.frames);
    // movie.mp4 only ever appears whole (renamed from movie.mp4.part after a successful encode), and frames
    // are deleted only after it: with keep_frames = false it stands for the frames.
    j.encoded = m.mp4 && !m.keep_frames && io::file_exists(j.dir + "/movie.mp4");
    if (!m.keep_frames && !m.mp4)
      p.unused.push_back(at +
                         ".keep_frames = false: no movie.mp4 is made (mp4 = false), so the frames are kept");
    if (!m.underlay.empty()) {
      const fields::Need n = fields::need(m.underlay);
      if (!n.map)
        throw Error(at + ".underlay = '" + m.underlay + "' is not a map: choose one of n0, k0, p0, " +
                    (k == 1   ? "n1, k1, p1, dn1, dk1"
                     : k == 2 ? "n2, k2, p2, dn2, dk2 (or with _b<K>)"
                              : "…"));
      if (n.intruders != 0 && n.intruders != k)
        throw Error(at + ".underlay = '" + m.underlay + "' is measured around " +
                    std::to_string(n.intruders) + " intruder(s), but the scene has " + std::to_string(k) +
                    ": choose a map of " + std::to_string(k) + " intruders (or n0, k0)");
      const fields::MapName mn = fields::parse_map(m.underlay);
      if (mn.bin >= 0 && c && mn.bin >= c->bins)
        throw Error(at + ".underlay = '" + m.underlay + "': bin " + std::to_string(mn.bin) +
                    " is outside the mapped separation bins 0 … " + std::to_string(c->bins - 1) +
                    " (stats.max_separation)");
      if (folder_underlay) {
        const nlohmann::json index = read_json(o.underlay_fields + "/fields/index.json");
        if (!index.is_array())
          throw Error("--fields " + o.underlay_fields + ": " + o.underlay_fields +
                      "/fields/index.json does not exist: give the folder of a finished run with statistics");
        // The map, or (a two-intruder map without a bin) some bin of it.
        std::vector<std::string> have;
        bool found = false;
        for (const auto& e : index) {
          const std::string name = e.value("name", std::string());
          have.push_back(name);
          const fields::MapName x = fields::parse_map(name);
          found |= name == m.underlay || (mn.intruders == 2 && mn.bin < 0 && x.known && x.intruders == 2 &&
                                          x.delta == mn.delta && x.quantity == mn.quantity);
        }
        if (!found)
          throw Error(at + ".underlay = '" + m.underlay + "' is not among the maps of " + o.underlay_fields +
                      "/fields: " + format_list(have, 40));
        j.underlay = UnderlaySource::folder;
        j.fields_dir = o.underlay_fields;
      } else {
        need_ref |= n.reference && k > 0;
        j.underlay =
            m.underlay_statistics == "running" ? UnderlaySource::running_stats : UnderlaySource::final_stats;
      }
      if (j.underlay == UnderlaySource::running_stats && j.to > ms + s.cycles * spc)
        throw Error(at +
                    ": a running underlay shows the statistics as they accumulate, so the movie must lie "
                    "inside the measured window (it ends at " +
                    std::to_string(m.start + m.seconds) + " s, the run measures " +
                    std::to_string(static_cast<double>(s.cycles) / s.frequency) +
                    " s): shorten it, move movie.start, or use underlay_statistics = 'final'");
    }
    p.frames += j.frames;
    if (!j.encoded)  // its frames were deleted after movie.mp4 was made
      p.frame_disk_bytes += static_cast<double>(j.frames) * j.width * j.height * kPngBytesPerPixel;
    p.renders.push_back(j.dir + "/frames/frame_00000.png … frame_" +
                        [&] {
                          char b[24];  // any 64-bit number
                          std::snprintf(b, sizeof b, "%05lld", static_cast<long long>(j.frames - 1));
                          return std::string(b);
                        }() +
                        ".png" +
                        (m.mp4 ? ", " + j.dir + "/movie.mp4 (crf " + std::to_string(m.crf) + ")" : "") +
                        (m.mp4 && !m.keep_frames ? "; the frames are deleted once movie.mp4 is made" : ""));
    p.movies.push_back(j);
  }
  for (std::size_t i = 0; i < out.exports.size(); ++i) {
    const scene::ExportSpec& e = out.exports[i];
    const std::string at = "export[" + std::to_string(i) + "]";
    if (!e.snapshots()) {
      // Field exports carry the Δ fields, which one or two intruders have (many intruders have cluster
      // statistics only: no reference run).
      if (k == 1 || k == 2) need_ref = true;
      const std::vector<std::string> names = analysis_field_names(*c, k == 0 || need_ref);
      for (const auto& f : e.fields)
        if (std::find(names.begin(), names.end(), f) == names.end())
          throw Error(at + ".fields: '" + f + "' is not a field this run writes; it writes " +
                      format_list(names, 40));
      if (e.format == "vti") {
        // VTK images are of maps [slice, z, x]: those named, else every map the run writes.
        std::vector<std::string> maps;
        for (const auto& f : names)
          if (fields::need(f).map) maps.push_back(f);
        for (const auto& f : e.fields)
          if (!fields::need(f).map)
            throw Error(at + ".fields: '" + f +
                        "' is not a map [slice, z, x], so it has no VTK image; maps: " +
                        format_list(maps, 40) + " (export it with format = \"npy\")");
        const std::vector<std::string>& shown = e.fields.empty() ? maps : e.fields;
        p.field_exports.push_back({static_cast<int>(i), e, dir + "/export/vti"});
        p.renders.push_back(dir + "/export/vti/ (<map>_NNN.vti per phase slice and <map>.pvd, of " +
                            format_list(shown, 40) + ")");
        continue;
      }
      p.field_exports.push_back({static_cast<int>(i), e, dir + "/export/npy"});
      p.renders.push_back(dir + "/export/npy/");
      continue;
    }
    SnapshotJob j;
    j.index = static_cast<int>(i);
    j.spec = e;
    j.stride = sample_stride(e.rate, s.frequency, spc, at + ".rate");
    j.from = ms + std::llround(e.start * s.frequency) * spc;
    j.to = j.from + std::llround(e.seconds * s.frequency) * spc;
    j.count = (j.to - j.from) / j.stride + 1;
    j.dir = dir + "/export/" + e.format;
    j.done = io::file_exists(j.dir + (e.format == "vtk" ? "/particles.pvd" : "/dump.lammpstrj"));
    p.renders.push_back(j.dir + "/" +
                        (e.format == "vtk"
                             ? "particles_NNNNN.vtp (" + std::to_string(j.count) + "), particles.pvd"
                             : "dump.lammpstrj (" + std::to_string(j.count) + " frames)"));
    p.snapshots.push_back(j);
  }
  refuse_output_collisions(p);
  refuse_short_disk(p, dir, s.host_count() + s.intruder_count());
  if (!out.empty() && !need_stats && s.stats_enabled)
    p.unused.push_back("stats.enabled = true: no output needs statistics (they are not accumulated)");
  if (!need_ref && !s.stats_reference.empty())
    p.unused.push_back("stats.reference = '" + s.stats_reference + "': no output needs a Δ field");

  if (p.stats) {
    p.observers.push_back(observer);
    p.effects.push_back("ledger");
    if (k == 2) p.effects.push_back("intruder_impulse");
    if (k == 2 && !need_impulse)
      p.unused.push_back(
          "intruder_impulse: the pair observer logs it for force_md, but no output draws a force");
    if (need_ref) p.observers.push_back("lab (reference run)");
    p.memory_bytes = c->peak_bytes();
    p.analysis = !out.empty();
  }

  // The primary trajectory: the statistics' window, run on to the last output riding on it. Without
  // statistics it measures (ledger, summary.json) exactly the outputs' window.
  std::int64_t rides_to = 0;
  for (const auto& m : p.movies)
    if (m.underlay != UnderlaySource::final_stats) rides_to = std::max(rides_to, m.to);
  for (const auto& e : p.snapshots) rides_to = std::max(rides_to, e.to);
  if (!p.stats && !out.empty()) {
    std::int64_t to = rides_to;
    for (const auto& m : p.movies) to = std::max(to, m.to);
    run.cycles = std::max<std::int64_t>(0, (to - ms + spc - 1) / spc);
  }
  TrajectoryJob primary;
  primary.kind = TrajectoryJob::Kind::primary;
  primary.dir = dir;
  primary.scene = resolve(run);
  primary.end = std::max(primary.scene.timeline().measure_end, rides_to);
  const FolderState fs = folder_state(dir);
  if (!fs.physics_hash.empty() && fs.physics_hash != hex64(primary.scene.physics_hash)) {
    std::string d;
    if (io::file_exists(dir + "/scene.toml"))
      d = scene::physics_difference(scene::physics_toml(scene::load_scene_file(dir + "/scene.toml")),
                                    primary.scene.physics_toml);
    throw Error(dir + " holds a run of other physics" + (d.empty() ? "" : " (" + d + ")") +
                ": choose another --out for this scene");
  }
  primary.skip = fs.complete && fs.cycles >= run.cycles && (!p.stats || fs.stats);
  primary.resume = !primary.skip && fs.checkpoint;
  if (fs.complete && fs.cycles >= run.cycles && p.stats && !fs.stats)
    throw Error(dir +
                " holds a finished run without statistics, and this scene's outputs need them: choose "
                "another --out");
  std::vector<std::string> rider_kinds;
  TrajectoryJob pass;  // outputs that cannot ride on a trajectory that runs now
  pass.kind = TrajectoryJob::Kind::pass;
  for (std::size_t i = 0; i < p.movies.size(); ++i) {
    const MovieJob& m = p.movies[i];
    if (m.complete()) continue;
    if (m.underlay == UnderlaySource::final_stats) {
      pass.movies.push_back(static_cast<int>(i));
      pass.needs_analysis = true;
    } else if (!primary.skip) {
      primary.movies.push_back(static_cast<int>(i));
      if (m.underlay == UnderlaySource::running_stats) primary.needs_reference |= need_ref;
    } else {
      pass.movies.push_back(static_cast<int>(i));
      if (m.underlay == UnderlaySource::running_stats) pass.needs_reference |= need_ref;
    }
  }
  for (std::size_t i = 0; i < p.snapshots.size(); ++i) {
    if (p.snapshots[i].done) continue;
    (primary.skip ? pass.snapshots : primary.snapshots).push_back(static_cast<int>(i));
  }
  if (!primary.movies.empty()) rider_kinds.push_back("movie");
  if (!primary.snapshots.empty()) rider_kinds.push_back("snapshots");
  primary.what = p.stats ? "statistics" : out.empty() ? "run" : format_list(rider_kinds);
  if (primary.what == "none") primary.what = "run";
  p.trajectories.push_back(primary);

  if (need_ref) {
    ReferencePlan rp = reference_plan(run, o.root);
    TrajectoryJob r;
    r.kind = TrajectoryJob::Kind::reference;
    r.what = "reference";
    r.dir = rp.dir;
    scene::SceneDef rs = reference_scene(run);
    rs.cycles = rp.cycles;
    r.scene = resolve(rs);
    r.end = r.scene.timeline().measure_end;
    r.skip = rp.cached();
    r.resume = !r.skip && io::file_exists(rp.dir + "/checkpoint/state.ckpt");
    p.reference = rp;
    p.trajectories.push_back(r);
  }
  if (!pass.movies.empty() || !pass.snapshots.empty()) {
    bool running = false;
    for (int i : pass.movies) running |= p.movies[i].underlay == UnderlaySource::running_stats;
    std::int64_t to = 0;
    for (int i : pass.movies) to = std::max(to, p.movies[i].to);
    for (int i : pass.snapshots) to = std::max(to, p.snapshots[i].to);
    scene::SceneDef ps = run;
    // A running underlay is reproduced only by the same accumulation: the pass then measures as the run did.
    ps.stats_enabled = running;
    if (!running) ps.cycles = 0;
    pass.scene = resolve(ps);
    pass.end = std::max(to, pass.scene.timeline().measure_end);
    pass.what = std::string(pass.needs_analysis ? "movie pass (final statistics)" : "re-simulation") + ": " +
                (pass.movies.empty() ? "" : "movie") +
                (!pass.movies.empty() && !pass.snapshots.empty() ? ", " : "") +
                (pass.snapshots.empty() ? "" : "snapshots") +
                (pass.needs_analysis ? "" : " (the run in " + dir + " is done; what rides on it is missing)");
    p.trajectories.push_back(pass);
  }

  // Cost: steps left of each trajectory, priced at the throughput and the machine's load.
  p.throughput = o.throughput.value_or(Throughput{});
  p.load = o.load;
  p.cores = o.cores > 0 ? o.cores : machine_cores();
  const bool ref_runs = p.reference && !p.trajectories[1].skip;
  p.parallel = ref_runs && !p.trajectories[0].skip;
  for (TrajectoryJob& t : p.trajectories) {
    t.particles = t.scene.scene.host_count() + t.scene.scene.intruder_count();
    const std::int64_t total = t.scene.timeline(t.end).settle_steps + t.end;
    if (t.resume) t.steps_done = folder_state(t.dir).steps;
    t.steps = t.skip ? 0 : std::max<std::int64_t>(0, total - t.steps_done);
    t.particle_steps = static_cast<double>(t.steps) * t.particles;
    p.steps += t.steps;
  }
  price_trajectories(p, ref_runs);

  p.measured_seconds = p.stats ? static_cast<double>(s.cycles) / s.frequency : 0;
  if (o.target_error && !p.stats)
    throw Error(
        "--target-error needs statistics: this scene measures nothing (add a [[figure]] or "
        "[stats] enabled = true)");
  if (p.stats && (k > 0 || o.target_error)) {
    const ErrorModel m = error_model(s, o);
    p.error_source = m.source;
    p.error_notes = m.notes;
    if (k > 0 && p.measured_seconds > 0) {
      p.halo_depth_error = m.halo_sigma1 / std::sqrt(p.measured_seconds);
      if (k == 2 && m.force_sigma1) p.force_error = *m.force_sigma1 / std::sqrt(p.measured_seconds);
    }
    // With two intruders the force is what the run is for; without its curve the halo's stands in (the time
    // then divides by the separation bin's share).
    const bool force = k == 2 && m.force_sigma1;
    p.target_quantity = force ? kForceQuantity : kHaloQuantity;
    if (o.target_error) {
      const double sigma1 = force ? *m.force_sigma1 : m.halo_sigma1;
      const double t = std::pow(sigma1 / *o.target_error, 2);
      // In floating point before anything converts it: a target past run.seconds' range is not a run.
      if (!(t <= scene::kMaxRunSeconds))
        throw Error(
            "--target-error " + format_number(*o.target_error, 4) + " would take " +
            (std::isfinite(t) ? format_number(t, 3) + " s of simulated time, more" : "more simulated time") +
            " than run.seconds allows (" + format_number(scene::kMaxRunSeconds, 3) +
            " s, where the error is " + format_number(sigma1 / std::sqrt(scene::kMaxRunSeconds), 3) +
            "): ask for a larger error");
      p.seconds_for_target = t;
    }
  }
  return p;
}

}  // namespace vb::pipeline

// The plan's output sections: the checks of each [[figure]], [[movie]] and [[export]] and the jobs they make
// (pipeline/plan_outputs.hpp), split from plan.cpp, which makes the trajectories and prices them.
#include "pipeline/plan_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/format.hpp"
#include "core/frame_size.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/snapshot_phases.hpp"
#include "pipeline/stats_io.hpp"
#include "render/figure.hpp"
#include "render/movie_frame.hpp"
#include "scene/outputs.hpp"

namespace vb::pipeline {
namespace {

// A movie frame as PNG: disks on a flat background compress to about 0.25 bytes per pixel (the demo's
// 960×540 frames: 119 MB for 900).
constexpr double kPngBytesPerPixel = 0.25;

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

// A map of the rotation rows (K̄r, ΔKr) asked of a bed whose disks do not rotate: it would never be written,
// so the run is refused before it starts rather than failing at its figures.
void refuse_unrotated(const std::string& where, const std::string& name, bool rotates) {
  const fields::MapName m = fields::parse_map(name);
  if (!m.known || rotates || !fields::quantity(m).rotation) return;
  throw Error(where + " is a map of rotation (" + std::string(fields::quantity(m).label) +
              "), and the disks rotate only with friction: set contact.friction > 0 (e.g. 0.3) or choose "
              "another map");
}

// The checks of one [[figure]] against what the run will produce. Returns what it needs.
fields::Need check_figure(const scene::FigureSpec& f, std::size_t i, int k, const stats::Config* c,
                          const dem::WorldParams& p) {
  const std::string at = "figure[" + std::to_string(i) + "]";
  const fields::Need n = fields::need(f.field);
  const std::string where = at + ".field = '" + f.field + "'";
  if (n.intruders < 0) throw Error(where + " is not a field: choose " + fields::figure_fields_text());
  refuse_unrotated(where, f.field, p.friction());
  if (n.at_least && k < n.intruders)
    throw Error(where + " is drawn for " + std::to_string(n.intruders) +
                " intruders or more, but the scene has " + std::to_string(k) + ": set intruders.count ≥ " +
                std::to_string(n.intruders));
  if (!n.at_least && n.intruders != 0 && n.intruders != k)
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
  const scene::FigurePixels px = scene::figure_pixels(f, at + ".width", at + ".height");
  if (n.map) {
    render::MapFigureOptions mo;
    mo.slices = f.slices;
    if (px.width) mo.width = px.width;
    mo.print.dpi = px.dpi;  // a print figure's panels: its font in points
    try {
      render::check_map_figure(mo);
    } catch (const Error& e) {
      throw Error(at + ": " + e.what());
    }
  }
  if (f.field == "halo_profile" || f.field == "separation") {
    render::PanelFigureOptions po;
    if (px.width) po.width = px.width;
    if (px.height) po.height = px.height;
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

void plan_figures(const OutputContext& x, Plan& p, OutputNeeds& needs) {
  const scene::SceneDef& s = x.scene;
  const std::string& dir = x.dir;
  const int k = x.intruders;
  const scene::Outputs& out = s.outputs;
  for (std::size_t i = 0; i < out.figures.size(); ++i) {
    const scene::FigureSpec& f = out.figures[i];
    const fields::Need n = check_figure(f, i, k, x.stats, x.params);
    if (!f.with.empty() && !io::file_exists(f.with + "/fields/index.json"))
      p.prerequisites.push_back(with_prerequisite(f.with, i, dir));
    needs.reference |= (n.reference || f.arrows == "on") && k > 0;
    needs.impulse |= n.impulse;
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
}

// A movie's underlay: a map of this scene, from the run's statistics (final or running) or a finished run's
// folder (`vibrobed movie --fields`).
void plan_underlay(const OutputContext& x, std::size_t i, MovieJob& j, OutputNeeds& needs) {
  const scene::SceneDef& s = x.scene;
  const scene::MovieSpec& m = j.spec;
  const PlanOptions& o = x.options;
  const stats::Config* c = x.stats;
  const int k = x.intruders;
  const std::int64_t spc = x.steps_per_cycle, ms = x.measure_start;
  const bool folder_underlay = !o.underlay_fields.empty();
  const std::string at = "movie[" + std::to_string(i) + "]";
  const fields::Need n = fields::need(m.underlay);
  if (!n.map)
    throw Error(at + ".underlay = '" + m.underlay + "' is not a map: choose one of " + fields::maps_text(k));
  refuse_unrotated(at + ".underlay = '" + m.underlay + "'", m.underlay, x.params.friction());
  if (n.intruders != 0 && n.intruders != k)
    throw Error(at + ".underlay = '" + m.underlay + "' is measured around " + std::to_string(n.intruders) +
                " intruder(s), but the scene has " + std::to_string(k) + ": choose a map of " +
                std::to_string(k) + " intruders (or n0, k0)");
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
    needs.reference |= n.reference && k > 0;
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

void plan_movies(const OutputContext& x, Plan& p, OutputNeeds& needs) {
  const scene::SceneDef& s = x.scene;
  const std::string& dir = x.dir;
  const std::int64_t spc = x.steps_per_cycle, ms = x.measure_start;
  const scene::Outputs& out = s.outputs;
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
    if (!m.underlay.empty()) plan_underlay(x, i, j, needs);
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
}

void plan_exports(const OutputContext& x, Plan& p, OutputNeeds& needs) {
  const scene::SceneDef& s = x.scene;
  const std::string& dir = x.dir;
  const int k = x.intruders;
  const std::int64_t spc = x.steps_per_cycle, ms = x.measure_start;
  const scene::Outputs& out = s.outputs;
  for (std::size_t i = 0; i < out.exports.size(); ++i) {
    const scene::ExportSpec& e = out.exports[i];
    const std::string at = "export[" + std::to_string(i) + "]";
    if (!e.snapshots()) {
      // Field exports carry the Δ fields, which one or two intruders have (many intruders have cluster
      // statistics only: no reference run).
      if (k == 1 || k == 2) needs.reference = true;
      const std::vector<std::string> names = analysis_field_names(*x.stats, k == 0 || needs.reference);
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
    j.stride = e.phases.empty() ? sample_stride(e.rate, s.frequency, spc, at + ".rate") : spc;
    j.from = ms + std::llround(e.start * s.frequency) * spc;
    j.to = j.from + std::llround(e.seconds * s.frequency) * spc;
    j.count = (j.to - j.from) / j.stride + 1;
    if (!e.phases.empty()) plan_phase_snapshots(j, spc, at);
    j.dir = dir + "/export/" + e.format;
    j.done = io::file_exists(j.dir + (e.format == "vtk" ? "/particles.pvd" : "/dump.lammpstrj"));
    p.renders.push_back(j.dir + "/" +
                        (e.format == "vtk"
                             ? "particles_NNNNN.vtp (" + std::to_string(j.count) + "), particles.pvd"
                             : "dump.lammpstrj (" + std::to_string(j.count) + " frames)"));
    p.snapshots.push_back(j);
  }
}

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

}  // namespace vb::pipeline

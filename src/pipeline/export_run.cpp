#include "pipeline/export_run.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/npy.hpp"
#include "io/run_folder.hpp"
#include "io/run_lock.hpp"
#include "io/snapshots.hpp"
#include "io/vti.hpp"
#include "pipeline/resolved.hpp"
#include "scene/load.hpp"

namespace vb::pipeline {
namespace {

namespace fs = std::filesystem;

bool particles(const ExportRunOptions& o) {
  return o.format == "vtk" || o.format == "lammps";
}

std::string checkpoint_of(const std::string& dir) {
  return dir + "/checkpoint/state.ckpt";
}

// The fields a npy or vti export names must be in DIR/fields (read from its index: no array yet).
void check_field_names(const ExportRunOptions& o) {
  const std::vector<std::string> have = io::indexed_field_names(o.dir);
  if (have.empty())
    throw Error(o.dir + " has no fields (" + o.dir +
                "/fields/index.json): export the fields of an analysed run, or write them with vibrobed "
                "analyze " +
                o.dir);
  for (const std::string& f : o.fields)
    if (std::find(have.begin(), have.end(), f) == have.end())
      throw Error("--fields: " + o.dir + " has no field '" + f + "'; it has " + format_list(have));
}

void check_particle_sources(const ExportRunOptions& o) {
  if (!o.fields.empty())
    throw Error("--fields chooses fields of the npy and vti formats; --format " + o.format +
                " writes the particles: leave --fields out");
  if (o.encoding != "binary" && o.encoding != "ascii")
    throw Error("--encoding " + o.encoding + " is not binary or ascii");
  if (!io::file_exists(checkpoint_of(o.dir)))
    throw Error(o.dir + " has no checkpoint (" + checkpoint_of(o.dir) + "): --format " + o.format +
                " exports the particles of a run's last checkpoint; runs made by vibrobed run keep one");
  if (!io::file_exists(o.dir + "/scene.toml"))
    throw Error(o.dir + " has no scene.toml, which the particles' checkpoint needs to be read");
}

// The world at the run's last checkpoint: the run's scene, its state loaded over the initial bed.
dem::World checkpoint_world(const ExportRunOptions& o) {
  const Resolved r = resolve(scene::load_run_scene(o.dir + "/scene.toml"));
  const io::Checkpoint c = io::read_checkpoint(checkpoint_of(o.dir));
  if (c.physics_hash != r.physics_hash)
    throw Error(checkpoint_of(o.dir) + " was made by other physics than " + o.dir + "/scene.toml (" +
                scene::physics_difference(c.physics_toml, r.physics_toml) + "): the folder is inconsistent");
  const auto* ws = c.find("world");
  if (!ws)
    throw Error(checkpoint_of(o.dir) + " holds no particles (merged statistics): export a run's own folder");
  dem::World w(r.params, r.initial_particles());
  ByteReader rw(ws->data(), ws->size(), "checkpoint " + checkpoint_of(o.dir) + " (world)");
  w.load_state(rw);
  return w;
}

std::vector<std::string> export_particles(const ExportRunOptions& o, const std::string& out) {
  const dem::World w = checkpoint_world(o);
  const dem::Sample s = w.sample();
  // The force of the checkpoint's step, m·a, put in the order sample() exports (as the snapshot sink does).
  const dem::Particles& p = w.particles();
  std::vector<double> fx(p.x.size()), fz(p.x.size());
  for (std::size_t k = 0; k < p.x.size(); ++k) {
    const auto i = static_cast<std::size_t>(w.id(static_cast<Index>(k)));
    fx[i] = p.mass[k] * p.ax[k];
    fz[i] = p.mass[k] * p.az[k];
  }
  const io::ParticleSnapshot snap{.step = s.drive_step,
                                  .time = s.time,
                                  .width = s.width,
                                  .floor_z = s.floor_z,
                                  .floor_vz = s.floor_vz,
                                  .x = s.x,
                                  .z = s.z,
                                  .vx = s.vx,
                                  .vz = s.vz,
                                  .radius = s.radius,
                                  .species = s.species,
                                  .fx = fx,
                                  .fz = fz,
                                  .omega = s.omega,
                                  .theta = s.theta};
  std::ostringstream text;
  if (o.format == "lammps") {
    io::write_lammps_frame(text, snap);
    io::write_file_atomic(out + "/dump.lammpstrj", text.str());
    return {out + "/dump.lammpstrj"};
  }
  char name[48];
  std::snprintf(name, sizeof name, "particles_%05d.vtp", 0);
  io::write_vtp(text, snap, o.encoding == "binary");
  io::write_file_atomic(out + "/" + name, text.str());
  io::write_file_atomic(out + "/particles.pvd", io::pvd_text({{s.time, name}}));
  return {out + "/" + name, out + "/particles.pvd"};
}

std::vector<std::string> export_maps(const ExportRunOptions& o, const std::string& out) {
  std::vector<Field> maps;
  for (Field& f : io::read_fields(o.dir)) {
    const bool named = std::find(o.fields.begin(), o.fields.end(), f.name) != o.fields.end();
    if (named && !io::is_vti_map(f))
      throw Error("--fields: '" + f.name + "' is not a map [slice, z, x]; --format vti writes maps only");
    if (o.fields.empty() ? io::is_vti_map(f) : named) maps.push_back(std::move(f));
  }
  if (maps.empty()) throw Error(o.dir + " has no maps [slice, z, x] to write as VTK images");
  io::make_dirs(out);  // only now: a refused --fields leaves nothing behind
  std::vector<std::string> files;
  for (const Field& f : maps)
    for (std::string& w : io::write_vti_map(out, f)) files.push_back(std::move(w));
  return files;
}

}  // namespace

std::string export_folder(const ExportRunOptions& o) {
  return o.out.empty() ? o.dir + "/export/" + o.format : o.out;
}

void check_export(const ExportRunOptions& o) {
  if (!fs::is_directory(o.dir) || !io::is_run_folder(o.dir))
    throw Error(o.dir + " is not a run folder: give the --out folder of a finished vibrobed run");
  io::RunLock::check_free(o.dir);
  if (o.format != "npy" && o.format != "vti" && !particles(o))
    throw Error("--format " + o.format + " is not one of npy, vti (fields), vtk, lammps (particles)");
  if (particles(o))
    check_particle_sources(o);
  else
    check_field_names(o);
  const std::string out = export_folder(o);
  io::check_printable(out, "-o");
  std::error_code ec;
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw Error(out + " already exists and is not empty: vibrobed export never overwrites; remove it or " +
                "choose another folder with -o");
}

std::vector<std::string> export_run(const ExportRunOptions& o) {
  check_export(o);
  const std::string out = export_folder(o);
  // Writing into the run folder: held against a run starting there meanwhile.
  std::optional<io::RunLock> lock;
  if (o.out.empty()) lock.emplace(o.dir);
  if (o.format != "vti") io::make_dirs(out);
  const std::vector<std::string> files = particles(o)        ? export_particles(o, out)
                                         : o.format == "vti" ? export_maps(o, out)
                                                             : io::copy_fields(o.dir, out, o.fields);
  if (!o.quiet)
    std::printf("vibrobed export: %s (%zu files, %s)\n", out.c_str(), files.size(), o.format.c_str());
  return files;
}

}  // namespace vb::pipeline

#include "pipeline/output_sinks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "io/atomic_file.hpp"
#include "io/snapshots.hpp"
#include "pipeline/particle_view.hpp"
#include "pipeline/snapshot_phases.hpp"
#include "pipeline/trajectory.hpp"
#include "render/figure.hpp"
#include "render/underlay.hpp"
#include "stats/analysis.hpp"
#include "stats/config.hpp"

namespace vb::pipeline {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The intruders of a sample, by slot: the frame of a one-intruder map is slot 0, that of a pair map the left
// one of slots 0 and 1.
struct Intruders {
  int count = 0;
  double origin = kNaN;  // x of the intruder the maps are relative to
  double centre = kNaN;  // where the camera looks: the intruder, or the middle of the pair
  double separation = kNaN;
};

Intruders intruders_of(const dem::Sample& s) {
  Intruders r;
  r.count = static_cast<int>(s.large.size());
  if (r.count == 1) r.origin = r.centre = s.x[s.large[0]];
  if (r.count == 2) {
    const double xa = s.x[s.large[0]], xb = s.x[s.large[1]];
    const stats::PairGeometry g = stats::pair_geometry(xa, xb, s.width);
    r.origin = g.left == 0 ? xa : xb;
    r.separation = g.separation;
    r.centre = r.origin + 0.5 * g.separation;
  }
  return r;
}

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", v);
  return b;
}

}  // namespace

const render::FieldSet* RunningFeed::fields(const Schedule& s) {
  const std::int64_t cycles = s.measured_cycles();
  if (cycles < 1) return current_ ? &*current_ : nullptr;
  if (!current_ || cycles >= at_ + every_) {
    const SavedStats* ref = reference_();
    stats::Analysis a = stats::analyse(stats_.set(), ref ? &ref->set : nullptr);
    current_.emplace(std::move(a.fields), "statistics so far");
    at_ = cycles;
  }
  return &*current_;
}

std::string RunningFeed::note() const {
  return at_ < 0 ? std::string()
                 : "statistics of " + number_text(static_cast<double>(at_)) + " cycles, accumulating";
}

render::FrameSinkOptions movie_sink_options(const MovieJob& job, const MovieScene& scene, bool underlay) {
  render::FrameSinkOptions so;
  so.dir = job.dir;
  so.fps = job.spec.fps;
  so.make_movie = job.spec.mp4;
  so.crf = job.spec.crf;
  so.keep_frames = job.spec.keep_frames;
  so.style.width = job.width;
  so.style.height = job.height;
  so.style.title = scene.name;
  so.style.dial = !job.spec.bar;
  so.style.colour_by_scalar = job.spec.speed;
  so.style.z_lo = -scene.amplitude - 2e-3;
  if (job.spec.layers > 0) so.style.z_hi = -scene.amplitude + job.spec.layers * scene.host_diameter;
  so.style.layout = job.spec.layout == "map"            ? render::MovieLayout::map
                    : job.spec.layout == "side_by_side" ? render::MovieLayout::side_by_side
                                                        : render::MovieLayout::particles;
  // With a map under them, hosts are outlines over a light fill so that the map reads through the bed (not
  // beside it: side by side, the disks have a panel of their own).
  if (underlay && so.style.layout == render::MovieLayout::particles) so.style.host_alpha = 0.15f;
  const double view_h = std::isfinite(so.style.z_hi) ? so.style.z_hi - so.style.z_lo : 0;
  so.style.scale_bar_m =
      render::scale_bar_length(view_h > 0 ? job.height * 0.92 / view_h : job.width / scene.width, job.width);
  return so;
}

MovieSink::MovieSink(render::Canvas& canvas, const MovieJob& job, const MovieScene& scene, UnderlayFeed* feed,
                     bool quiet)
    : job_(job),
      scene_(scene),
      feed_(feed),
      quiet_(quiet),
      sink_(canvas, movie_sink_options(job, scene, feed != nullptr)) {
  if (!job_.spec.underlay.empty()) render::style_underlay(under_, fields::parse_map(job_.spec.underlay));
}

const Field* MovieSink::choose_map(const render::FieldSet& fs, const dem::Sample& smp, double& origin,
                                   double& camera) const {
  const Intruders in = intruders_of(smp);
  camera = in.centre;
  origin = in.origin;
  const fields::MapName m = fields::parse_map(job_.spec.underlay);
  if (m.intruders != 2 || m.bin >= 0) return fs.find(job_.spec.underlay);
  // The bin of the frame's separation, or the nearest bin with a map.
  const std::string q = fields::map_quantity(m);
  const int want = std::isfinite(in.separation)
                       ? static_cast<int>(std::floor(in.separation / scene_.intruder_diameter))
                       : fields::kDefaultBin;
  int best = -1;
  for (int b : render::map_bins(fs, q))
    if (best < 0 || std::abs(b - want) < std::abs(best - want)) best = b;
  return best < 0 ? nullptr : fs.find(fields::map_name(q, 2, best));
}

void MovieSink::fix_limits(const render::FieldSet& fs) {
  if (const auto lim = render::underlay_limits(fs, job_.spec.underlay, sink_.style(), under_.style.colormap,
                                               job_.spec.limit)) {
    under_.style.limits = *lim;
    limits_fixed_ = true;
  }
}

void MovieSink::fire(const Schedule& s) {
  const std::int64_t i = (s.clock().drive_step - job_.from) / job_.stride;
  if (sink_.exists(i)) {
    sink_.skip(i);
    ++skipped_;
    return;
  }
  const dem::Sample smp = s.world().sample();
  const render::ParticleView pv =
      to_particle_view(smp, scene_.frequency, job_.spec.speed ? &speed_ : nullptr);
  const Intruders in = intruders_of(smp);
  double camera = in.centre;
  const render::Underlay* u = nullptr;
  if (feed_) {
    if (const render::FieldSet* fs = feed_->fields(s)) {
      double origin = kNaN;
      if (const Field* map = choose_map(*fs, smp, origin, camera)) {
        if (!limits_fixed_) fix_limits(*fs);
        const int ns = static_cast<int>(map->axes[0].size());
        const int k = smp.slice >= 0 ? smp.slice % ns : static_cast<int>(std::lround(pv.phase * ns)) % ns;
        under_.field = map;
        under_.mask_from = fs;
        under_.slice = k;
        under_.x_origin = origin;
        under_.label = (map->label.empty() ? map->name : map->label) +
                       (map->units.empty() ? "" : " [" + map->units + "]");
        // The shock front where it is significant (the figures' rule); none where it is not.
        double shock_z, shock_err;
        under_.shock_z = render::shock_shown(*fs, k, &shock_z, &shock_err) ? shock_z : kNaN;
        render::mark_saturation(under_, k);
        under_.note = feed_->note();
        u = &under_;
      }
    }
  }
  sink_.push(pv, u, camera, i);
  ++rendered_;
}

void MovieSink::finish(const Schedule&, Outcome o) {
  if (o == Outcome::interrupted) {
    sink_.drain();
    return;
  }
  const std::string movie = sink_.finish();
  if (!quiet_)
    std::printf("  %s/frames: %lld frames (%lld rendered, %lld already there)%s%s\n", job_.dir.c_str(),
                static_cast<long long>(job_.frames), static_cast<long long>(rendered_),
                static_cast<long long>(job_.frames - rendered_), movie.empty() ? "" : "; ", movie.c_str());
}

SnapshotSink::SnapshotSink(const SnapshotJob& job, double dt, bool quiet)
    : job_(job), dt_(dt), quiet_(quiet) {
  io::make_dirs(job_.dir);
  if (job_.spec.format == "lammps") io::make_dirs(job_.dir + "/.frames");
}

std::string SnapshotSink::part(std::int64_t i) const {
  char name[48];
  if (job_.spec.format == "vtk")
    std::snprintf(name, sizeof name, "/particles_%05lld.vtp", static_cast<long long>(i));
  else
    std::snprintf(name, sizeof name, "/.frames/frame_%05lld.txt", static_cast<long long>(i));
  return job_.dir + name;
}

void SnapshotSink::fire(const Schedule& s) {
  const std::int64_t i = snapshot_index(job_, s.clock().steps_per_cycle, s.clock().drive_step);
  if (i < 0) return;  // a step of the trigger between two of the phases
  const std::string path = part(i);
  if (io::file_exists(path)) return;
  const dem::Sample smp = s.world().sample();
  io::ParticleSnapshot snap{.step = smp.drive_step,
                            .time = smp.time,
                            .width = smp.width,
                            .floor_z = smp.floor_z,
                            .floor_vz = smp.floor_vz,
                            .x = smp.x,
                            .z = smp.z,
                            .vx = smp.vx,
                            .vz = smp.vz,
                            .radius = smp.radius,
                            .species = smp.species,
                            .fx = {},
                            .fz = {},
                            .omega = smp.omega,
                            .theta = smp.theta};
  std::vector<double> fx, fz;
  if (job_.spec.format == "lammps") {
    // The force of this step, m·a, from the World's arrays in storage order, put in the order sample()
    // exports.
    const dem::World& w = s.world();
    const dem::Particles& p = w.particles();
    fx.resize(p.x.size());
    fz.resize(p.x.size());
    for (std::size_t k = 0; k < p.x.size(); ++k) {
      const auto i = static_cast<std::size_t>(w.id(static_cast<Index>(k)));
      fx[i] = p.mass[k] * p.ax[k];
      fz[i] = p.mass[k] * p.az[k];
    }
    snap.fx = fx;
    snap.fz = fz;
  }
  std::ostringstream text;
  if (job_.spec.format == "vtk")
    io::write_vtp(text, snap, job_.spec.encoding == "binary");
  else
    io::write_lammps_frame(text, snap);
  io::write_file_atomic(path, text.str());
}

void SnapshotSink::finish(const Schedule& s, Outcome o) {
  if (o == Outcome::interrupted) return;
  if (job_.spec.format == "vtk") {
    std::vector<std::pair<double, std::string>> entries;
    for (std::int64_t i = 0; i < job_.count; ++i)
      entries.emplace_back(static_cast<double>(snapshot_step(job_, s.clock().steps_per_cycle, i)) * dt_,
                           std::filesystem::path(part(i)).filename().string());
    io::write_file_atomic(job_.dir + "/particles.pvd", io::pvd_text(entries));
  } else {
    std::string dump;
    for (std::int64_t i = 0; i < job_.count; ++i) {
      const auto bytes = io::read_file(part(i));
      dump.append(bytes.begin(), bytes.end());
    }
    io::write_file_atomic(job_.dir + "/dump.lammpstrj", dump);
    std::filesystem::remove_all(job_.dir + "/.frames");
  }
  if (!quiet_) std::printf("  %s: %lld snapshots\n", job_.dir.c_str(), static_cast<long long>(job_.count));
}

}  // namespace vb::pipeline

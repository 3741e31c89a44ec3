#pragma once
// The plan of a scene with output sections (docs/ARCHITECTURE.md, "Outputs and the plan"): from the outputs
// alone, the typed jobs — the trajectories to simulate and what rides on each (statistics, movie frames,
// snapshots), the reference run, the analysis, the figures and field exports — checked against what the run
// will produce before anything is simulated, and priced (steps, particle-steps, wall time from a measured
// throughput and the machine's load, memory, disk). `vibrobed plan` prints it; `vibrobed run` executes it in
// memory (pipeline/execute.hpp).
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/resolved.hpp"
#include "scene/scene_def.hpp"

namespace vb::pipeline {

// A no-intruder run of the same bed serving the Δ outputs, cached under ROOT/.cache/reference/<hash>/ by a
// hash of exactly the physics and grid that determine it (not the intruders, not the outputs).
struct ReferencePlan {
  std::string dir;
  std::string hash;                // 16 hex digits
  std::int64_t cycles = 0;         // measured cycles needed
  std::int64_t cached_cycles = 0;  // measured cycles already in dir (0: none)
  bool cached() const { return cached_cycles >= cycles; }
};

// Where a movie's underlay map comes from.
enum class UnderlaySource {
  none,
  final_stats,    // this run's finished statistics: a second pass after the analysis
  running_stats,  // this run's statistics as they accumulate, updated every underlay_cycles (one pass)
  folder,         // the fields of another run folder (`vibrobed movie --fields DIR`)
};

// One [[movie]]: frames every `stride` drive steps over [from, to].
struct MovieJob {
  int index = 0;
  scene::MovieSpec spec;
  std::string dir;  // frames go to DIR/frames, the movie to DIR/movie.mp4
  std::int64_t from = 0, to = 0, stride = 1;
  std::int64_t frames = 0, frames_on_disk = 0;
  int width = 0, height = 0;
  UnderlaySource underlay = UnderlaySource::none;
  std::string fields_dir;                       // UnderlaySource::folder
  double frames_wall_s = 0, encode_wall_s = 0;  // estimates: its frames still to make, then movie.mp4
  // movie.mp4 is there and keep_frames = false: its frames were deleted after it was made.
  bool encoded = false;
  bool complete() const { return frames_on_disk >= frames || encoded; }
};

// One particle-snapshot [[export]] (vtk, lammps): a snapshot every `stride` drive steps over [from, to].
struct SnapshotJob {
  int index = 0;
  scene::ExportSpec spec;
  std::string dir;  // DIR/export/<format>
  std::int64_t from = 0, to = 0, stride = 1;
  std::int64_t count = 0;
  bool done = false;  // its index file (particles.pvd, dump.lammpstrj) is there
};

struct FigureJob {
  int index = 0;
  scene::FigureSpec spec;
  // DIR/figures/<file>. A two-intruder map with neither bin nor file is named after the bin it draws, known
  // once the run has fields (figure_path): the plan shows DIR/figures/<field>_b<3–4 D>.png.
  std::string path;
  bool named_by_bin = false;
};

struct FieldExportJob {
  int index = 0;
  scene::ExportSpec spec;
  std::string dir;  // DIR/export/npy
};

// One simulated trajectory and what rides on it.
struct TrajectoryJob {
  enum class Kind { primary, reference, pass };
  Kind kind = Kind::primary;
  std::string what;      // "statistics", "reference", "movie", "movie pass (final statistics)", …
  std::string dir;       // its run folder; "" for a pass
  Resolved scene;        // the physics it simulates, statistics on or off
  std::int64_t end = 0;  // last drive step (past the measured window when an output reaches further)
  std::vector<int> movies, snapshots;  // indices into Plan::movies, Plan::snapshots
  bool needs_analysis = false;         // runs after the analysis (a final-statistics underlay)
  bool needs_reference = false;        // its sinks wait for the reference (a running Δ underlay)
  bool skip = false;                   // already done (cached, finished), or nothing of it is missing
  bool resume = false;                 // go on from its folder's checkpoint
  std::int64_t steps = 0;              // to simulate now (0 when skipped)
  std::int64_t steps_done = 0;         // already simulated (a resumed run)
  int particles = 0;
  double particle_steps = 0;
  double wall_s = 0;         // estimate, all of the below
  double frames_wall_s = 0;  // of which its movies' frames (rendered and written)
  double movie_wall_s = 0;   // and ffmpeg's encode of their movie.mp4 at the end
};

// A throughput and where it came from: ns per particle-step on one core (CPU time) in each regime a run goes
// through. A generated bed falls and then rests undriven (a resting bed has every disk in contact: several
// times the cost of a driven one), and the drive takes a few cycles to fluidise it. Empty: priced as driven.
struct Throughput {
  double ns_per_particle_step = 8;  // driven, once the bed is fluidised
  std::string source = "assumed (PERFORMANCE.md: 7–10 ns; nothing measured yet)";
  std::vector<double> settle_ns;  // undriven settling, per kSettlePiece from the bed's generation (the last
                                  // one also for what comes after)
  std::vector<double> start_ns;   // the first driven cycles, one by one
  static constexpr double kSettlePiece = 0.1;  // s
  // The measured window of a run with a ledger: the fluidised bed with the effects a measurement switches on
  // (the ledger and the intruders' impulse), ns per particle-step; 0: priced as driven.
  double effects_ns = 0;
  // Each observer's cost of one phase-slice sample, ns per particle (lab, single, pair, clusters); a missing
  // one is not priced.
  std::map<std::string, double> sample_ns;
  // A movie frame of kFramePixels rendered and written as PNG (wall ms, the encoders beside the render), and
  // ffmpeg's encode of movie.mp4: a start plus a cost per frame (wall ms). 0 frame_ms: frames not measured
  // (frames_note says why); no ffmpeg: the movie is not made, so it costs nothing.
  double frame_ms = 0;
  double movie_start_ms = 0, movie_frame_ms = 0;
  bool ffmpeg = false;
  std::string frames_note;
  static constexpr double kFramePixels = 960.0 * 540.0;
  // A frictional scene's steps (contact.friction > 0) at this times the frictionless rate: the default bed at
  // contact.friction = kFrictionMu against itself without, each fluidised, measured on this machine the first
  // time a frictional scene is planned (calibrate_friction). A ratio of two rates on one machine, so it
  // carries over better than either; until measured, kFrictionFactor, what `bench throughput --friction 0.3`
  // measured on the paper's bed (docs/PERFORMANCE.md, friction: 1.5× for the code path on the same state, the
  // rest the denser bed friction makes).
  double friction_factor = kFrictionFactor;
  std::string friction_source = "bench throughput --friction 0.3 on one machine (docs/PERFORMANCE.md)";
  bool friction_measured = false;
  static constexpr double kFrictionFactor = 1.95;
  static constexpr double kFrictionMu = 0.3;
};

// The cost (ns per particle) of the steps [done, done + count) of a trajectory whose undriven settling is
// settle_steps long, priced regime by regime; dt in s, spc steps per cycle.
double steps_cost_ns(const Throughput& t, std::int64_t settle_steps, double dt, std::int64_t spc,
                     std::int64_t done, std::int64_t count);
// What a measured window [begin, end) adds (ns per particle) to those of the steps [done, done + count) that
// fall in it: the measurement's effects (effects_ns in place of the driven rate), and one sample every
// steps_per_slice steps for each of the observers.
double window_cost_ns(const Throughput& t, std::int64_t begin, std::int64_t end, std::int64_t done,
                      std::int64_t count, bool effects, std::int64_t steps_per_slice,
                      const std::vector<std::string>& observers);
// The CPU cost (ns per particle) of the steps [done, done + count) of the scene r run to drive step end: its
// regimes (steps_cost_ns) and, where the run keeps a ledger (`ledger`: a run folder, or statistics), its
// measured window's effects and the observers' samples (window_cost_ns).
double trajectory_cost_ns(const Throughput& t, const Resolved& r, std::int64_t end, std::int64_t done,
                          std::int64_t count, bool ledger);
// Replicas of one scene spread over the ranks of a job (`host` per rank: which machine it is on), the
// replicas of a rank all at once: the wall time (s) of the slowest machine, each priced at its replicas'
// CPU time × max(1, (load + its replicas) / cores), its cores and load being this machine's (the load of the
// others is not known here, so counted 0). cpu_s: the CPU seconds each replica has left, by replica.
double ensemble_wall_s(const std::vector<double>& cpu_s, const std::vector<std::uint64_t>& host, int cores,
                       double load);
// A movie's cost (wall s): `render` frames of width × height still to render and write, then, when it makes
// movie.mp4 and ffmpeg is installed, the encode of all its `frames`. Nothing when none is left to render.
struct MovieCost {
  double frames_s = 0, encode_s = 0;
};
MovieCost movie_cost_s(const Throughput& t, std::int64_t render, std::int64_t frames, int width, int height,
                       bool mp4);

struct Plan {
  std::string scene;
  std::string dir;                     // the run folder
  bool stats = false;                  // accumulators on (some output needs fields)
  std::vector<std::string> observers;  // lab, single, pair, clusters
  std::vector<std::string> effects;    // what the world computes beyond the step: ledger, intruder_impulse
  std::vector<std::string> unused;     // effects or settings that no output needs, with why
  std::vector<std::string>
      prerequisites;  // runs an output reads that are not there yet, and how to make them
  std::optional<ReferencePlan> reference;
  std::vector<TrajectoryJob> trajectories;
  std::vector<MovieJob> movies;
  std::vector<SnapshotJob> snapshots;
  std::vector<FigureJob> figures;
  std::vector<FieldExportJob> field_exports;
  bool analysis = false;             // analyse once, after the statistics (against the reference)
  std::vector<std::string> renders;  // files the outputs write
  std::int64_t steps = 0;            // steps to simulate, every trajectory together
  Throughput throughput;
  double load = 0;  // the machine's load when planned (other processes), cores
  int cores = 1;
  double slowdown = 1;      // wall / CPU time per thread expected from the load
  double wall_s = 0;        // the estimate: reference ∥ primary (two threads), then the passes
  bool parallel = false;    // the reference runs beside the primary
  double memory_bytes = 0;  // B, the statistics at their peak (stats::Config::peak_bytes)
  std::int64_t frames = 0;
  double frame_disk_bytes = 0;
  double measured_seconds = 0;  // simulated seconds of statistics
  double halo_depth_error = 0;  // expected standard error of the single-intruder halo depth (fraction)
  // Two intruders, with a measured curve: expected standard error of the cycle-averaged MD force at 3–4 D
  // (W_I).
  std::optional<double> force_error;
  // Where the error estimates come from: the measured curve (its path, bed and length) or the PHYSICS.md §6
  // constants, and how the scene differs from the bed the curve was measured on.
  std::string error_source;
  std::vector<std::string> error_notes;
  std::string target_quantity;               // what --target-error means: "halo_depth" or "force_md_3_4D"
  std::optional<double> seconds_for_target;  // simulated seconds for --target-error
};

// Prices the trajectories of p, their steps counted (wall_s of each, its movies', the plan's slowdown and
// wall time: the reference, when it runs, beside the primary trajectory, then the passes).
void price_trajectories(Plan& p, bool reference_runs);

struct PlanOptions {
  std::string root = "out";  // folder holding .cache/
  // The throughput the cost is priced at: the cached measurement (read_throughput), or the assumed default.
  std::optional<Throughput> throughput;
  // Load of the machine from other processes (the cores they keep busy now, machine_load) and its cores: the
  // wall time of each thread is its CPU time × max(1, (load + threads) / cores).
  double load = 0;
  int cores = 0;  // 0: this machine's
  // Standard error wanted: of the halo depth (fraction of the density), or with two intruders of the force at
  // 3–4 D (W_I) when the measured curve has it.
  std::optional<double> target_error;
  // The measured statistics curve (pipeline/statistics_curve.hpp): nullopt looks for
  // assets/accuracy/statistics.json (find_statistics_data); "" uses none, i.e. the PHYSICS.md §6 constants.
  std::optional<std::string> statistics_data;
  // Movie underlays from this run folder's saved fields (`vibrobed movie --fields DIR`) instead of this run's
  // statistics.
  std::string underlay_fields;
};

// A run shortened below two blocks of stats.block_cycles would have no standard errors: its blocks are cut to
// a tenth of the run (and said so in `note`); otherwise the scene as it is.
scene::SceneDef fit_blocks_to_length(const scene::SceneDef& s, std::string* note);

// Throws vb::Error naming the output key, the value and the fix when an output cannot be made from this scene
// — before anything is simulated.
Plan make_plan(const scene::SceneDef& s, const std::string& dir, const PlanOptions& o);
nlohmann::json plan_json(const Plan& p);
std::string plan_text(const Plan& p);

// The no-intruder bed a Δ output is measured against: the scene without intruders, statistics on.
scene::SceneDef reference_scene(const scene::SceneDef& s);
// Where a scene's reference is cached under ROOT (and how many measured cycles are there).
ReferencePlan reference_plan(const scene::SceneDef& s, const std::string& root);

// ns per particle-step of this host cached in ROOT/.cache/throughput.json (nullopt: none for this host).
// A JSON file's content, or null when it is missing or does not parse.
nlohmann::json read_json(const std::string& path);
std::optional<Throughput> read_throughput(const std::string& root);
// Measures it on the default scene's bed on this thread's CPU clock (≈ 8 s: its undriven settling and first
// driven cycles, each regime timed, then 1.5 s of the fluidised bed and 0.5 s of it with the measurement's
// effects; each observer's samples; movie frames and ffmpeg on the wall clock) and caches it.
Throughput calibrate_throughput(const std::string& root);
// Measures t.friction_factor on this machine (≈ 9 s of CPU, the first time a frictional scene is planned)
// and adds it to ROOT/.cache/throughput.json.
void calibrate_friction(Throughput& t, const std::string& root);
// The cores other processes keep busy now and the cores of this machine: /proc/stat's busy time (user, nice,
// system, irq, softirq, and steal, the time other guests of a virtual machine take) over a quarter of a
// second. Not the 1-minute load average, which lingers for a minute after a run ends: a run planned just
// after another was priced ×2.0 by it and ran at ×1.0.
std::pair<double, int> machine_load();
int machine_cores();  // without measuring the load
// The busy cores between two readings of /proc/stat's first line (0 when they do not parse).
double busy_cores(const std::string& before, const std::string& after, int cores);

// Sample times of movies and snapshot exports fall on steps: the samples per cycle must be a whole number
// dividing the steps per cycle. Returns the stride in steps, or throws naming `what` (the key or flag).
std::int64_t sample_stride(double rate, double frequency, std::int64_t steps_per_cycle,
                           const std::string& what);

// Measured cycles of a finished or interrupted run folder (0 when it holds none).
std::int64_t measured_cycles_in(const std::string& dir);

}  // namespace vb::pipeline

#pragma once
// The DEM core: owns the particle state and steps it with velocity Verlet. It knows nothing of files,
// statistics or rendering; it exports Samples.
//
// One step is a list of named stages:
//   1. kick_drift        half kick, drift, periodic wrap, gravity, displacement and speed checks (one
//                        vectorised sweep)
//   2. maybe_rebuild     Verlet list rebuild when a particle moved more than skin/2; finite-state guard
//   3. floor_forces      the floor at the new time, for the few particles listed as able to reach it
//   4. pair_forces       near list (refreshed when its bound runs out), the pairs touching now (branch-free
//                        pass), their forces: small–small list, then the pairs with a large particle
//   5. kick              second half kick (within steps(n), done by the next step's sweep)
//   6. clock             integer step count, slice bookkeeping, overlap guard
// In a bed larger than the cache, stages 1, 3 and 4 run a tile of particles at a time instead of one after
// the other over the whole bed (dem/tiles.cpp): the same operations in the same order, so the same bits.
// The damping force uses the half-step velocity, as is usual for velocity Verlet in DEM codes. With
// run.integrator = gear5, stages 1 and 5 are Gear's predictor and corrector instead (dem/gear.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "core/bytes.hpp"
#include "dem/kernels.hpp"
#include "dem/neighbor.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"
#include "dem/sample.hpp"

namespace vb::dem {

// Optional work the step computes only when asked; a disabled effect costs nothing in the step loop.
struct Effects {
  bool ledger = false;            // floor impulse, work done by the floor, energy dissipated
  bool intruder_impulse = false;  // horizontal impulse from host contacts on each large particle
};

// Cumulative conservation ledger (Effects::ledger), integrated over every step since it was reset.
struct Ledger {
  double floor_impulse_z = 0;  // N·s, Σ dt F_floor,z on the grains
  double floor_work = 0;       // J, Σ dt F_floor,z v_floor: energy injected by the moving floor
  double dissipated = 0;       // J, Σ dt γ v_n² over all contacts (pairs and floor)
  double time = 0;             // s covered
};

// A guard violation: the run cannot go on. The message names the step, the particle and the values.
class GuardError : public Error {
 public:
  using Error::Error;
};

struct WorstOverlap {
  double ratio = 0;      // overlap / smaller diameter
  Index i = -1, j = -1;  // j = −1: the floor
  std::int64_t step = 0;
};

class World {
 public:
  World(const WorldParams& params, const std::vector<ParticleInit>& particles);

  void set_effects(const Effects& e) { effects_ = e; }
  const Effects& effects() const { return effects_; }

  void step();
  // n steps: the same state as n calls of step(), bit for bit, with one pass over the particles less per step
  // (the second half kick fused into the next sweep). The state is complete when it returns.
  void steps(std::int64_t n);
  // Start the drive clock now: the floor, at rest at −A while settling, begins z_b = −A cos(ωt) from t = 0,
  // where position and velocity are continuous.
  void start_drive();
  bool driving() const { return drive_origin_ >= 0; }

  Sample sample() const;
  bool on_slice() const { return slice_ >= 0; }
  int slice() const { return slice_; }

  const WorldParams& params() const { return params_; }
  // The particle arrays in storage order, which pair lists and large() refer to. A bed of at least
  // kSortedFrom particles is kept sorted by cell (re-sorted at every fourth rebuild, the large particles
  // staying in their slots), so that a pair's two particles lie close in memory; id(slot) is then the
  // particle's index in the order it was given, the order sample() exports.
  const Particles& particles() const { return p_; }
  static constexpr Index kSortedFrom = 8192;
  static constexpr std::int64_t kSortEvery = 4;  // rebuilds
  Index id(Index slot) const { return id_.empty() || slot < 0 ? slot : id_[slot]; }
  const NeighborList& neighbors() const { return nl_; }
  // Near lists off: every step tests the whole Verlet list (same trajectory, bit for bit; tests and bench).
  void set_near_lists(bool on) {
    near_on_ = on;
    near_left_ = 0;
  }
  // The near lists' margin as a fraction of the skin (bench throughput compares them): every list is made
  // afresh at the next step. It decides only which Verlet pairs are tested, never a bit of the trajectory.
  void set_near_margin(double fraction_of_skin);
  double near_margin_fraction() const { return near_fraction_; }
  // Tiles off: every step runs its stages one after the other over the whole bed (same bits; tests, bench).
  void set_tiles(bool on) { tiles_on_ = on; }
  // Steps done a tile at a time, and of those the ones whose forces were redone staged (a rebuild found by
  // the sweep).
  std::int64_t tiled_steps() const { return tiled_steps_; }
  std::int64_t tiled_redone() const { return tiled_redone_; }
  // Times the near lists were refreshed from the Verlet list (diagnostics for bench throughput).
  std::int64_t near_refreshes() const { return near_refreshes_; }
  // Tiled steps: the near list's segments used, those of them made afresh, and of those the ones remade
  // before their bound ran out because a particle outgrew its speed (bench throughput, tests).
  std::int64_t near_segment_steps() const { return segment_steps_; }
  std::int64_t near_segment_refreshes() const { return segment_refreshes_; }
  std::int64_t near_segment_outgrown() const { return segment_outgrown_; }
  std::size_t near_pairs() const { return near_[0].size + near_[1].size; }
  // Bytes the World holds (array capacities: particles, neighbour and near lists, cells, scratch).
  std::size_t bytes() const;
  std::int64_t step_count() const { return step_; }
  std::int64_t drive_step() const { return driving() ? step_ - drive_origin_ : -1; }
  double floor_z() const { return floor_z_; }
  double floor_vz() const { return floor_vz_; }
  const Ledger& ledger() const { return ledger_; }
  void reset_ledger() { ledger_ = {}; }
  const WorstOverlap& worst_overlap() const { return worst_; }

  // Mechanical energy (J): kinetic + gravitational + elastic (pairs and floor).
  double energy() const;
  // Total momentum (kg m/s) and mass (kg).
  Vec2 momentum() const;
  double total_mass() const;

  // Hash of the exact particle state (positions, velocities, accelerations, clock).
  std::uint64_t state_hash() const;

  // Exact state for checkpoints: after load_state the World continues bit for bit.
  void save_state(ByteWriter& w) const;
  void load_state(ByteReader& r);

 private:
  // The pairs of one Verlet list that can touch before the near list's bound runs out, and of those the ones
  // touching at this step (positions in the near list). Derived data: not part of the checkpoint.
  struct NearList {
    std::vector<Index> i, j;
    std::vector<std::uint32_t> q;      // position in the Verlet list (pair type, impulse slot)
    std::vector<std::uint32_t> touch;  // positions in this list
    std::size_t size = 0, touching = 0;
    void reserve(std::size_t n);  // room for n pairs in i, j, q and touch
  };

  bool kick_drift(bool pending_kick);
  kernels::SweepIn sweep_in(Index begin, Index end, bool pending_kick, bool check);
  kernels::HostContactsIn host_contacts_in() const;
  bool moved_possible() const;
  bool moved_past_skin() const;
  bool settle_drift(bool checked, const kernels::SweepOut& out);
  void maybe_rebuild(bool need);
  template <bool kLedger>
  void floor_forces();
  // The floor forces of the particles cand[0 … count) onto a, in that order; what they add to the overlap
  // guard and the ledger into s (committed by commit_floor).
  struct FloorSums {
    double impulse = 0, work = 0, diss = 0;
    double worst = 0;
    Index wi = -1, wj = -1;
  };
  template <bool kLedger>
  void floor_range(const Index* cand, std::size_t count, double zb, double vb, FloorSums& s);
  template <bool kLedger>
  void commit_floor(const FloorSums& s);
  // Stages 1, 3 and 4 a tile at a time (dem/tiles.cpp); false when this step cannot be tiled.
  bool tiled_usable() const;
  template <bool kLedger>
  void tiled_step(bool pending_kick);
  template <bool kLedger>
  bool tiled_pass(const bool* pending_kick);
  void index_list_tiles();
  void large_pair_forces(double& worst, Index& wi, Index& wj, double& diss);
  double max_speed2(Index begin, Index end) const;
  // A near list's bound from the fastest particle now (v2, its squared half-step speed): the speed (m/s) no
  // particle may exceed while it is used, and for how many steps.
  struct NearBound {
    double speed = 0;
    std::int64_t steps = 0;
  };
  NearBound near_bound(double v2) const;
  void set_near_bound(double v2);
  double near_margin() const;
  void pair_forces();
  template <bool kLedger, bool kImpulse>
  void pair_forces();
  void find_pairs();
  kernels::PairsIn pairs_in(int l, const Index* i, const Index* j, std::size_t n) const;
  void touch_near(int l);
  void refresh_near(int l);
  template <bool kLedger, bool kImpulse>
  void pair_loop(const PairList& l, const NearList& near, double& worst, Index& wi, Index& wj, double& diss);
  template <bool kLedger>
  void host_pair_loop(double& worst, Index& wi, Index& wj, double& diss);
  void kick();
  void compute_forces();
  // Held pair (dem/hold.cpp): checks and equal x velocities at construction; the shared x acceleration after
  // every force stage.
  void init_hold();
  void hold_forces();
  // Gear's predictor–corrector (dem/gear.cpp).
  void gear_start();
  bool gear_predict();
  void gear_correct();
  void clock();
  void floor_at(std::int64_t step, double& z, double& vz) const;
  void check_finite() const;
  [[noreturn]] void overlap_guard_failed() const;
  void prime();
  void sort_by_cell();

  WorldParams params_;
  Effects effects_;
  Particles p_;
  std::vector<Index> id_;  // per slot: the particle's given index; empty while the bed is not sorted
  CellGrid sort_cells_;
  std::vector<Index> sort_src_;
  std::vector<double> sort_tmp_;
  // sample() of a sorted bed: the arrays in the given order, as of export_step_.
  mutable Particles export_;
  mutable std::int64_t export_step_ = -1;
  NeighborList nl_;
  std::int64_t step_ = 0;
  std::int64_t drive_origin_ = -1;
  int slice_ = -1;
  double floor_z_ = 0, floor_vz_ = 0;
  double half_dt_ = 0;
  Ledger ledger_;
  std::vector<double> impulse_x_;
  bool reset_impulse_ = false;
  // Gear5 only: scaled derivatives r_k = dt^k/k! d^k x/dt^k for k = 2..5, x then z (8 arrays).
  std::vector<double> gear_[8];
  NearList near_[2];  // small–small, then pairs with a large particle
  // Tiled steps (dem/tiles.cpp): per tile of particles, how many of the small–small Verlet list's pairs (a
  // prefix) refer only to particles of that tile and those before it.
  std::vector<std::size_t> list_ready_;
  // Tiled steps: the small–small near list in segments, one per tile (the Verlet pairs between the prefixes
  // of tiles c − 1 and c, stored at their Verlet positions), each with its own speed bound from the particles
  // its pairs refer to, so that one fast particle refreshes the pairs around it, not the whole bed's.
  struct NearSegments {
    std::vector<std::uint32_t> low;  // lowest tile a pair of the segment refers to
    std::vector<std::size_t> count;  // near pairs of the segment
    std::vector<std::int64_t> left;  // steps it stays valid while its tiles keep under the bound (0: refresh)
    std::vector<double> bound2;      // m²/s², squared speed bound
    bool on = false;                 // near_[0] is held in segments: the staged step makes it afresh
  };
  NearSegments seg_;
  std::vector<double> tile_speed2_;    // m²/s², this step's largest half-step v² per tile
  std::vector<double> contact_dv_[4];  // host contacts of this step: Δv x, Δv z, overlap ratio, dissipation
  double drift_bound_ = INFINITY;      // m, bound on any particle's displacement since the last build
  double near_speed_ = 0;  // m/s, speed bound of the near lists (the fastest particle at the refresh, +25 %)
  std::int64_t near_left_ = 0;  // steps the near lists stay valid while no particle exceeds near_speed_
  std::int64_t near_refreshes_ = 0;
  bool near_on_ = true;
  // The near margin is skin/8, but no more than d/80 (d the hosts' diameter). Measured with `bench
  // throughput --paths`: the paper's bed (skin 0.1 d) is fastest at skin/8 (2.14 ns against 2.28 at skin/16
  // and 2.22 at skin/4), the 10⁵ bed (skin 0.2 d) at skin/16 (3.04 ns against 3.20 at skin/8 and 3.46 at
  // skin/4): both d/80. A wider margin puts more pairs in the touching pass at every step; a narrower one
  // remakes the near lists from the Verlet list more often, and that list grows with the skin.
  static constexpr double kNearFraction = 1.0 / 8, kNearMarginMax = 1.0 / 80;
  double near_fraction_ = kNearFraction;  // near margin / skin
  bool tiles_on_ = true;
  std::int64_t tiled_steps_ = 0, tiled_redone_ = 0;
  std::int64_t segment_steps_ = 0, segment_refreshes_ = 0, segment_outgrown_ = 0;
  bool uniform_small_ = false;
  double rad_small_ = 0;  // m
  double step_worst_ = 0;
  Index worst_i_ = -1, worst_j_ = -1;
  WorstOverlap worst_;
};

}  // namespace vb::dem

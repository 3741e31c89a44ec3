#pragma once
// The DEM core: owns the particle state and steps it with velocity Verlet. It knows nothing of files,
// statistics or rendering; it exports Samples.
//
// One step is a list of named stages:
//   1. kick_drift        half kick, drift, periodic wrap, gravity, displacement and speed checks (one
//                        vectorised sweep)
//   2. maybe_rebuild     Verlet list rebuild when a particle moved more than skin/2; finite-state guard
//   3. floor_forces      the floor at the new time, for the few particles listed as able to reach it
//   4. pair_forces       near list (dem/near_list.hpp, refreshed when its bound runs out), the pairs
//                        touching now (branch-free pass), their forces: small–small list, then the pairs
//                        with a large particle
//   5. kick              second half kick (within steps(n), done by the next step's sweep)
//   6. clock             integer step count, slice bookkeeping, overlap guard
// In a bed larger than the cache, stages 1, 3 and 4 run a tile of particles at a time instead of one after
// the other over the whole bed (dem/tiles.cpp): the same operations in the same order, so the same bits.
// The damping force uses the half-step velocity, as is usual for velocity Verlet in DEM codes. With
// run.integrator = gear5, stages 1 and 5 are Gear's predictor and corrector instead (dem/gear.cpp).
// With friction (some μ > 0, dem/friction.cpp) the disks also rotate: stages 1 and 5 kick and turn the
// angular velocities too, and stages 3 and 4 are the frictional floor and pair loops, which add the
// tangential law of dem/contact.hpp with each contact's spring (dem/contact_history.hpp); the tiled step is
// not used. Without friction none of that is stored or run.
#include <cstdint>
#include <vector>

#include "core/bytes.hpp"
#include "dem/cell_order.hpp"
#include "dem/contact_history.hpp"
#include "dem/kernels.hpp"
#include "dem/near_list.hpp"
#include "dem/neighbor.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"
#include "dem/sample.hpp"
#include "dem/world_types.hpp"

namespace vb::dem {

class World {
 public:
  World(const WorldParams& params, const std::vector<ParticleInit>& particles);

  void set_effects(const Effects& e) { effects_ = e; }
  const Effects& effects() const { return effects_; }
  // Near lists, tiles, near margin: each choice changes the cost of a step only. Throws on a margin outside
  // (0, 1].
  void set_tuning(const WorldTuning& t);
  const WorldTuning& tuning() const { return tuning_; }
  const WorldCounters& counters() const { return counters_; }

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
  // The particle arrays in storage order, which pair lists and large() refer to: a bed of kSortedFrom
  // particles or more is kept sorted by cell (dem/cell_order.hpp), and id(slot) is then the particle's index
  // in the order it was given, the order sample() exports.
  const Particles& particles() const { return p_; }
  Index id(Index slot) const { return order_.id(slot); }
  const NeighborList& neighbors() const { return nl_; }
  // Bytes the World holds (array capacities: particles, neighbour and near lists, cells, scratch).
  std::size_t bytes() const;
  std::int64_t step_count() const { return step_; }
  std::int64_t drive_step() const { return driving() ? step_ - drive_origin_ : -1; }
  double floor_z() const { return floor_z_; }
  double floor_vz() const { return floor_vz_; }
  const Ledger& ledger() const { return ledger_; }
  void reset_ledger() { ledger_ = {}; }

  // Mechanical energy (J): kinetic (with rotation) + gravitational + elastic (pairs and floor, normal and
  // tangential springs).
  double energy() const;
  // Angular momentum about the origin (kg m²/s, counter-clockwise in (x, z)): Σ m (x v_z − z v_x) + I ω, the
  // positions as stored in [0, W) (meaningful for contacts away from the seam).
  double angular_momentum() const;
  // Total momentum (kg m/s) and mass (kg).
  Vec2 momentum() const;
  double total_mass() const;

  // Hash of the exact particle state (positions, velocities, accelerations, clock).
  std::uint64_t state_hash() const;

  // Exact state for checkpoints: after load_state the World continues bit for bit.
  void save_state(ByteWriter& w) const;
  void load_state(ByteReader& r);

 private:
  // Stage 1 staged, and its parts the tiled step shares.
  bool kick_drift(bool pending_kick);
  kernels::SweepIn sweep_in(Index begin, Index end, bool pending_kick, bool check);
  bool moved_possible() const;
  bool moved_past_skin() const;
  bool settle_drift(bool checked, const kernels::SweepOut& out);
  // Stage 2.
  void maybe_rebuild(bool need);
  void index_tiles();
  // Stage 3. The floor forces of the particles cand[0 … count) onto a, in that order; what they add to the
  // overlap guard and the ledger into s (committed by commit_floor).
  struct FloorSums {
    double impulse = 0, work = 0, diss = 0;
    double worst = 0;
    Index wi = -1, wj = -1;
    // Particle i overlaps the floor by `ratio` of its diameter: the step's worst so far?
    void note(double ratio, Index i) {
      if (ratio > worst) {
        worst = ratio;
        wi = i;
        wj = -1;
      }
    }
  };
  template <bool kLedger>
  void floor_forces();
  template <bool kLedger>
  void floor_range(const Index* cand, std::size_t count, double zb, double vb, FloorSums& s);
  template <bool kLedger>
  void commit_floor(const FloorSums& s);
  void floor_at(std::int64_t step, double& z, double& vz) const;
  // Stage 4 (dem/pairs.cpp): the touching pairs from the near lists, then their forces.
  void pair_forces();
  template <bool kLedger, bool kImpulse>
  void pair_forces();
  void find_pairs();
  kernels::PairsIn pairs_in(int l, const Index* i, const Index* j, std::size_t n) const;
  kernels::PairsIn verlet_in(int l) const;
  void refresh_near(int l);
  double near_margin() const { return tuning_.near_margin * params_.skin; }
  void set_near_bound(double v2);
  double max_speed2(Index begin, Index end) const;
  template <bool kLedger, bool kImpulse>
  void pair_loop(const PairList& l, const NearList& near, kernels::Worst& worst, double& diss);
  template <bool kLedger>
  void host_pair_loop(kernels::Worst& worst, double& diss);
  kernels::HostContactsIn host_contacts_in() const;
  void large_pair_forces(kernels::Worst& worst, double& diss);
  // Friction (dem/friction.cpp): the rotation's part of stages 1 and 5, and stages 3 and 4 with the
  // tangential law.
  void init_rotation(const std::vector<ParticleInit>& init);
  void rotation_drift(bool pending_kick);
  void rotation_kick();
  void prime_friction();
  void friction_forces(std::int64_t at_step);
  template <bool kLedger>
  void friction_floor(const Index* cand, std::size_t count, FloorSums& s);
  template <bool kLedger, bool kImpulse>
  void friction_pairs(int l, kernels::Worst& worst, double& diss);
  template <bool kLedger>
  void friction_pair_lists(kernels::Worst& worst, double& diss);
  template <bool kLedger>
  void friction_host_pairs(kernels::Worst& worst, double& diss);
  double rotation_energy() const;
  void save_rotation(ByteWriter& w) const;
  void load_rotation(ByteReader& r);
  // Stages 1, 3 and 4 a tile at a time (dem/tiles.cpp); false when this step cannot be tiled.
  bool tiled_usable() const;
  struct TiledPass;
  template <bool kLedger>
  void tiled_step(bool pending_kick);
  template <bool kLedger>
  bool tiled_pass(const bool* pending_kick);
  template <bool kLedger>
  void tile_particles(TiledPass& s, std::size_t tile, const bool* pending_kick);
  template <bool kLedger>
  void tile_pairs(TiledPass& s, std::size_t tile);
  template <bool kLedger>
  void commit_tiled(TiledPass& s);
  // Stage 5, and the forces of a step whose positions are final.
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
  // Stage 6, and the guards.
  void clock();
  void check_finite() const;
  [[noreturn]] void overlap_guard_failed() const;
  // The first lists and forces; the storage order re-sorted (dem/cell_order.hpp); parts of load_state.
  void prime();
  void sort_by_cell();
  void load_order(ByteReader& r, std::uint32_t version);
  void load_lists(ByteReader& r);

  WorldParams params_;
  Effects effects_;
  WorldTuning tuning_;
  WorldCounters counters_;
  Particles p_;
  CellOrder order_;
  NeighborList nl_;
  ContactHistory history_;  // friction only
  NearLists near_;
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
  std::vector<double> contact_dv_[4];  // host contacts of this step: Δv x, Δv z, overlap ratio, dissipation
  std::vector<double> contact_dw_;     // with friction: their Δω,
  std::vector<double> contact_xi_[2];  // and their springs before and after this step
  double drift_bound_ = INFINITY;      // m, bound on any particle's displacement since the last build
  // The small–small list needs no per-pair coefficients when every small particle is a host (species 0).
  bool uniform_small_ = false;
  double rad_small_ = 0;                  // m
  kernels::Worst step_worst_{0, -1, -1};  // this step's largest overlap ratio so far, and its pair
};

}  // namespace vb::dem

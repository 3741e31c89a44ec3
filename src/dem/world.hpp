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
// The damping force uses the half-step velocity, as is usual for velocity Verlet in DEM codes. With
// run.integrator = gear5, stages 1 and 5 are Gear's predictor and corrector instead (dem/gear.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "core/bytes.hpp"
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
  const Particles& particles() const { return p_; }
  const NeighborList& neighbors() const { return nl_; }
  // Near lists off: every step tests the whole Verlet list (same trajectory, bit for bit; tests and bench).
  void set_near_lists(bool on) {
    near_on_ = on;
    near_left_ = 0;
  }
  // Times the near lists were refreshed from the Verlet list (diagnostics for bench throughput).
  std::int64_t near_refreshes() const { return near_refreshes_; }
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
  };

  bool kick_drift(bool pending_kick);
  void maybe_rebuild(bool need);
  template <bool kLedger>
  void floor_forces();
  void pair_forces();
  template <bool kLedger, bool kImpulse>
  void pair_forces();
  void find_pairs();
  template <bool kLedger, bool kImpulse>
  void pair_loop(const PairList& l, const NearList& near, double& worst, Index& wi, Index& wj, double& diss);
  template <bool kLedger>
  void host_pair_loop(double& worst, Index& wi, Index& wj, double& diss);
  void kick();
  void compute_forces();
  // Gear's predictor–corrector (dem/gear.cpp).
  void gear_start();
  bool gear_predict();
  void gear_correct();
  void clock();
  void floor_at(std::int64_t step, double& z, double& vz) const;
  void check_finite() const;
  [[noreturn]] void overlap_guard_failed() const;
  void prime();

  WorldParams params_;
  Effects effects_;
  Particles p_;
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
  NearList near_[2];                   // small–small, then pairs with a large particle
  std::vector<double> contact_dv_[4];  // host contacts of this step: Δv x, Δv z, overlap ratio, dissipation
  double near_speed_ = 0;  // m/s, speed bound of the near lists (the fastest particle at the refresh, +25 %)
  std::int64_t near_left_ = 0;  // steps the near lists stay valid while no particle exceeds near_speed_
  std::int64_t near_refreshes_ = 0;
  bool near_on_ = true;
  bool uniform_small_ = false;
  double rad_small_ = 0;  // m
  double step_worst_ = 0;
  Index worst_i_ = -1, worst_j_ = -1;
  WorstOverlap worst_;
};

}  // namespace vb::dem

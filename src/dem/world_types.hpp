#pragma once
// The plain types of the World's interface: what it is asked to compute, what it reports, how it is tuned.
#include <cstddef>
#include <cstdint>

#include "core/error.hpp"
#include "core/types.hpp"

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

// What a World counts while it steps: the worst overlap of its whole run (saved with the state), and how its
// lists were used by this World object since it was made (diagnostics of `bench throughput` and the tests,
// read as differences over a stretch of steps).
struct WorldCounters {
  WorstOverlap worst_overlap;          // the largest overlap ratio of any step so far
  std::int64_t near_refreshes = 0;     // times the near lists were made afresh from the Verlet list
  std::int64_t tiled_steps = 0;        // steps done a tile at a time (dem/tiles.cpp)
  std::int64_t tiled_redone = 0;       // of those, the ones whose forces were redone staged (a rebuild due)
  std::int64_t segment_steps = 0;      // tiled steps: the near list's segments used,
  std::int64_t segment_refreshes = 0;  // of them those made afresh,
  std::int64_t segment_outgrown = 0;   // and of those the ones remade because a particle outgrew the bound
  std::size_t near_pairs = 0;          // pairs in the near lists now
};

// How a World steps where the choice changes its cost, never a bit of its trajectory (tests and `bench
// throughput --paths` compare them). Setting it makes every near list afresh at the next step.
struct WorldTuning {
  bool near_lists = true;  // off: every step tests the whole Verlet list
  bool tiles = true;       // off: every step runs its stages one after the other over the whole bed
  // The near lists' margin as a fraction of the skin, in (0, 1]; a World starts with default_near_fraction
  // (dem/near_list.hpp).
  double near_margin = 0;
};

}  // namespace vb::dem

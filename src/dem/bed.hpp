#pragma once
// Initial conditions: a generated bed (seeded, deterministic) and overlap checks for explicit particle lists.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/rng.hpp"
#include "core/types.hpp"
#include "dem/params.hpp"

namespace vb::dem {

struct BedSpec {
  int hosts = 0;
  int intruders = 0;
  std::vector<Vec2> intruder_positions;  // m; may be shorter than `intruders` (the rest are placed)
  double held_separation = 0;            // m, > 0: two intruders placed this far apart about the middle
  double gap = 0.1;                      // lattice spacing (1 + gap) · d
  double speed = 0.05;                   // m/s, scale of the random initial velocities
};

// Places intruders (given positions, else spread along x at mid-bed height), then hosts on a jittered square
// lattice of spacing (1 + gap) d from the floor up, skipping sites that would overlap an intruder. No two
// particles overlap. Species 0 = host, 1 = intruder.
std::vector<ParticleInit> generate_bed(const WorldParams& p, const BedSpec& spec, Rng& rng);

// Height (m) of a bed of `hosts` hosts at rest, ≈ layers · d: used to place intruders at mid-bed.
double rest_height(const WorldParams& p, int hosts);

struct OverlapReport {
  Index i = -1, j = -1;  // j = −1: the floor
  double overlap = 0;    // m
  double ratio = 0;      // overlap / smaller diameter
};

// The largest overlap among the given particles (periodic x) and with the floor at height floor_z. Linear in
// the particle count (cells; all pairs only in a box narrower than three host diameters); pairs_tested, when
// given, receives the number of pair distances evaluated.
std::optional<OverlapReport> worst_overlap(const WorldParams& p, const std::vector<ParticleInit>& ps,
                                           double floor_z, std::int64_t* pairs_tested = nullptr);

}  // namespace vb::dem

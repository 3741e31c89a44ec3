#pragma once
// Deterministic synthetic inputs for the golden-image tests and the render benchmark: a loosely packed bed of
// 1000 hosts and two intruders, and Fields with the names, axes, units and attributes the statistics write
// (maps [slice, z, x], series [slice], force tables [bin, slice]). Shapes imitate the paper's features (a
// density halo, a shock band rising through the bed, force changing sign with phase); values are made up.
#include <cstdint>
#include <vector>

#include "core/field.hpp"
#include "render/field_set.hpp"
#include "render/movie_frame.hpp"
#include "render/particle_view.hpp"

namespace vb::synthetic {

struct SyntheticBed {
  std::vector<double> x, z, radius, speed;  // m, m/s
  std::vector<std::uint8_t> species;
  double width = 0.2;  // m
  render::ParticleView view(double time, double phase) const;
};

SyntheticBed synthetic_bed(int hosts = 1000, int intruders = 2, std::uint64_t seed = 1);

// restitution: the host–intruder and intruder–intruder e recorded in the physics attributes (host–host 0.9);
// 0.7 flips the cycle-averaged force's sign.
std::vector<Field> synthetic_fields(double restitution = 0.9);

// The companion panels' fields, with the physics attributes of synthetic_fields() and the intruder count:
// one intruder — dband1_rel_mean [x] (the band's Δn₁/n̄₀, cycle-averaged, a ~5 % depletion beside the
// intruder, a slight excess further out, slightly asymmetric, errors growing outwards), 750 cycles;
// two intruders — separation_time [bin] (17 bins of D to W/2 = 16.7 D, the last 0.67 D wide: the pair's time
// above uniform at 2–5 D, below it further out) and separation_hist [separation] (pixel-wide), 750 cycles.
std::vector<Field> synthetic_halo_fields();
std::vector<Field> synthetic_pair_fields();

// A movie's underlay of the fields' n̄₀ map (the benchmark's and the plan calibration's frames); `fields` must
// outlive it.
render::Underlay synthetic_underlay(const render::FieldSet& fields);

}  // namespace vb::synthetic

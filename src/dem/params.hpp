#pragma once
// Everything the World needs to step, in SI units, already validated and derived (γ per pair type, dt).
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "dem/contact.hpp"

namespace vb::dem {

// Time integrators. Velocity Verlet (second order, damping on the half-step velocity) is the default. Gear's
// fifth-order predictor–corrector, the classic of granular DEM, is kept for the accuracy study (`vibrobed
// bench accuracy`). (Symplectic Euler is not offered: with damping on the half-step velocity it produces the
// same positions as velocity Verlet, only reporting velocities half a step late.)
enum class Integrator : std::uint8_t { VelocityVerlet, Gear5 };

struct Species {
  std::string name;
  double radius = 0;  // m
  double mass = 0;    // kg
};

struct WorldParams {
  std::vector<Species> species;      // 0 = host; larger species are searched separately (see NeighborList)
  std::vector<PairCoeffs> pair;      // species.size()² entries, symmetric, index a * S + b
  std::vector<PairCoeffs> floor;     // one per species (the floor has infinite mass: m_eff = m)
  double width = 0;                  // m, periodic in x
  double gravity = 0;                // m/s², acts along −z; 0 switches it off
  double amplitude = 0;              // m, floor z_b(t) = −A cos(ωt); 0 when the drive is off
  double omega = 0;                  // rad/s
  std::int64_t steps_per_slice = 1;  // m: dt = T / (slices_per_cycle · m)
  int slices_per_cycle = 20;
  double dt = 0;                   // s
  double skin = 0;                 // m, Verlet skin
  double max_overlap_ratio = 0.1;  // guard: overlap / smaller diameter of the pair
  bool clip_tensile = false;       // clip the normal force at zero (off: the closed form assumes unclipped)
  Integrator integrator = Integrator::VelocityVerlet;
  // A held pair (dem/hold.cpp): the two large particles keep their horizontal separation, their pair free to
  // move in x and each free in z.
  bool hold_pair = false;

  int species_count() const { return static_cast<int>(species.size()); }
  // Some pair type or the floor has friction: the disks rotate and contacts keep tangential springs.
  bool friction() const {
    for (const auto* l : {&pair, &floor})
      for (const PairCoeffs& c : *l)
        if (c.friction > 0) return true;
    return false;
  }
  const PairCoeffs& pair_of(int a, int b) const { return pair[a * species_count() + b]; }
  std::int64_t steps_per_cycle() const { return steps_per_slice * slices_per_cycle; }
  double period() const { return dt * static_cast<double>(steps_per_cycle()); }
};

// Initial state of one particle.
struct ParticleInit {
  double x = 0, z = 0;    // m
  double vx = 0, vz = 0;  // m/s
  int species = 0;
  double omega = 0;  // rad/s, counter-clockwise in the (x, z) plane; only with friction
};

// The time step: dt = T / (slices · m) for the smallest integer m with dt ≤ dt_max, so that every
// phase-slice sample falls exactly on a step.
std::int64_t steps_per_slice_for(double period, int slices, double dt_max);

// Shortest contact time over the pair types that can occur (present species, and the floor).
double shortest_contact_time(const WorldParams& p, const std::vector<bool>& present);

}  // namespace vb::dem

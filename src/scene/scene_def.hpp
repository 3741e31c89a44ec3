#pragma once
// SceneDef: plain, validated data in SI units with every default resolved. Loading it (scene/load.cpp) is the
// only place that reads scene files.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "scene/outputs.hpp"

namespace vb::scene {

struct ParticleSpec {
  std::string species = "host";  // "host" or "intruder"
  double x = 0, z = 0;           // m
  double vx = 0, vz = 0;         // m/s
  double omega = 0;              // rad/s, counter-clockwise in (x, z); needs friction to matter
};

// Pair types in the order used everywhere (check output, keys, hashes).
enum class PairType { HostHost, HostIntruder, IntruderIntruder, HostFloor, IntruderFloor };
inline constexpr const char* kPairNames[5] = {"host_host", "host_intruder", "intruder_intruder", "host_floor",
                                              "intruder_floor"};

struct SceneDef {
  std::string name = "default";

  // [bed]
  int hosts = 1000;
  double host_diameter = 0.002;  // m
  double host_mass = 0.003;      // kg
  double width = 0.2;            // m, periodic in x

  // [intruders]
  int intruders = 2;
  double intruder_diameter = 0.006;      // m
  std::optional<double> intruder_mass;   // kg; default: same areal density as the hosts
  std::vector<Vec2> intruder_positions;  // m, optional initial (x, z)
  // m: the two intruders' horizontal centre distance, held fixed (dem::WorldParams::hold_pair); unset: free.
  std::optional<double> held_separation;

  // [contact]
  double stiffness = 1e6;                     // N/m, all pairs and the floor
  double restitution = 0.9;                   // default e for every pair type
  std::optional<double> pair_restitution[5];  // per pair type, overrides `restitution`
  std::optional<double> pair_damping[5];      // kg/s per pair type, overrides the e-derived γ
  bool clip_tensile = false;
  double friction = 0;                     // μ of every pair type and the floor (0: frictionless)
  std::optional<double> pair_friction[5];  // per pair type, overrides `friction`
  double tangential_stiffness_ratio =
      1.0 / 3;                                // k_t / k (dem/contact.hpp: the disks' equal-frequency choice)
  double tangential_damping_ratio = 1.0 / 3;  // γ_t / γ per pair type

  // [drive]
  bool drive = true;
  double frequency = 30;            // Hz
  double gamma = 3.6;               // Γ = A ω² / g
  std::optional<double> amplitude;  // m; overrides Γ when given
  double gravity = 9.81;            // m/s²; 0 switches gravity off

  // [run]
  std::int64_t cycles = 100;        // driven cycles measured after settling
  std::optional<double> seconds;    // alternative to cycles (s)
  double settle_seconds = 0.5;      // s of undriven settling under gravity
  std::int64_t settle_cycles = 50;  // driven cycles before any measurement
  double tc_over_dt = 50;           // N: dt ≤ t_c(shortest pair) / N
  std::optional<double> dt;         // s; overrides tc_over_dt (still rounded to T / (20 m))
  std::uint64_t seed = 1;
  std::optional<double> skin;  // Verlet skin in host diameters; default: skin_value()
  static constexpr double kSkin = 0.1, kWideBedSkin = 0.3;  // skin_value()'s defaults (host diameters)
  double max_overlap = 0.1;                                 // guard: overlap / smaller diameter
  double checkpoint_minutes = 5;                            // wall-clock minutes between checkpoints
  std::string integrator = "velocity_verlet";               // or "gear5" (accuracy study)

  // [stats]: what is measured, never the trajectory (these keys are not physics; see stats/ and
  // docs/ARCHITECTURE.md)
  bool stats_enabled = false;
  std::string stats_reference;           // folder of a finished no-intruder run of the same bed ("" none)
  std::int64_t stats_block_cycles = 50;  // cycles per block of the block-average standard errors
  double stats_pixel = 0.002;            // m, pixel side of the lab-frame grid
  double stats_height = 0.06;            // m, grid height above the floor's lowest position (−A)
  double stats_max_separation = 0;       // m, separation bins with maps reach this far; 0: up to W/2
  double stats_eos_clip = 0.95;          // the EOS clips n at this fraction of close packing n_c
  // Not a key: the stats.block_cycles the scene asked for when pipeline::fit_blocks_to_length shortened it
  // for a short run (0: not shortened). The run's scene.toml keeps this one; the shortened one is the run's.
  std::int64_t stats_block_cycles_asked = 0;

  // [[particle]]: an explicit list replaces the generated bed
  std::vector<ParticleSpec> particles;

  // [[figure]], [[movie]], [[export]]: what the run produces (not physics; pipeline/plan.hpp derives the
  // work)
  Outputs outputs;

  bool explicit_particles() const { return !particles.empty(); }
  int host_count() const;
  int intruder_count() const;
  double intruder_mass_value() const;
  double amplitude_value() const;
  double skin_value() const;
  double restitution_of(PairType t) const;
  double friction_of(PairType t) const;
  // Some pair type has μ > 0: the disks rotate (dem/friction.cpp).
  bool has_friction() const;
};

}  // namespace vb::scene

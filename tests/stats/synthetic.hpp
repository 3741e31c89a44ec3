#pragma once
// Hand-made Samples for the statistics tests: a bed of hosts and intruders placed exactly where a test wants.
#include <vector>

#include "core/rng.hpp"
#include "dem/sample.hpp"
#include "stats/config.hpp"

namespace vb::test {

// A 20 mm × 2 mm-pixel grid unless a test changes it: W = 20 mm (10 columns), 10 rows from z = 0, D = 6 mm.
inline stats::Config small_config(stats::Observers obs, int intruders) {
  stats::Config c;
  c.width = 0.02;
  c.hosts = 10;
  c.intruders = intruders;
  c.host_diameter = 0.002;
  c.host_mass = 0.003;
  c.intruder_diameter = 0.006;
  c.intruder_mass = 0.027;
  c.gravity = 9.81;
  c.period = 1.0 / 30;
  c.slices = 20;
  c.pixel = 0.002;
  c.z_lo = 0;
  c.block_cycles = 1;
  c.obs = obs;
  c.derive(0.02, 0);
  return c;
}

struct SyntheticBed {
  std::vector<double> x, z, vx, vz, radius, mass;
  std::vector<std::uint8_t> species;
  std::vector<Index> large;
  std::vector<double> impulse;
  double width = 0.02;

  void host(double xi, double zi, double vxi = 0, double vzi = 0) { add(xi, zi, vxi, 0.001, 0.003, 0, vzi); }
  void intruder(double xi, double zi, double impulse_x = 0) {
    large.push_back(static_cast<Index>(x.size()));
    impulse.push_back(impulse_x);
    add(xi, zi, 0, 0.003, 0.027, 1);
  }
  dem::Sample sample(int slice) const {
    dem::Sample s;
    s.slice = slice;
    s.width = width;
    s.x = x;
    s.z = z;
    s.vx = vx;
    s.vz = vz;
    s.radius = radius;
    s.mass = mass;
    s.species = species;
    s.large = large;
    s.impulse_x = impulse;
    return s;
  }

 private:
  void add(double xi, double zi, double vxi, double r, double m, std::uint8_t sp, double vzi = 0) {
    x.push_back(xi);
    z.push_back(zi);
    vx.push_back(vxi);
    vz.push_back(vzi);
    radius.push_back(r);
    mass.push_back(m);
    species.push_back(sp);
  }
};

// An approximately normal draw (Irwin–Hall: the sum of 12 uniforms less 6).
inline double normal(Rng& rng) {
  double e = -6;
  for (int k = 0; k < 12; ++k) e += rng.uniform();
  return e;
}

// A bed of the small grid whose hosts (and intruders) sit and move at random, so that every field has noise.
inline SyntheticBed random_bed(Rng& rng, int intruders) {
  SyntheticBed bed;
  for (int i = 0; i < intruders; ++i)
    bed.intruder(rng.uniform(0, 0.02), rng.uniform(0.006, 0.01), 1e-4 * normal(rng));
  for (int i = 0; i < 30; ++i) bed.host(rng.uniform(0, 0.02), rng.uniform(0, 0.022), 0.1 * normal(rng));
  return bed;
}

}  // namespace vb::test

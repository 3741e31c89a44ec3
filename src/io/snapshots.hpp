#pragma once
// Particle snapshots for other tools: VTK PolyData (.vtp per snapshot, binary appended data by default; a
// .pvd time index) for ParaView, and LAMMPS dump text for OVITO and LAMMPS's read_dump. The bed's plane is
// written as x–y (z → y). One time origin for both: the drive's start (drive step 0, t = 0).
#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace vb::io {

struct ParticleSnapshot {
  std::int64_t step = 0;  // drive steps since the drive started
  double time = 0;        // s since the drive started
  double width = 0;       // m, periodic box
  double floor_z = 0;     // m, the floor's height now
  double floor_vz = 0;    // m/s, the floor's velocity now
  std::span<const double> x, z, vx, vz, radius;
  std::span<const std::uint8_t> species;
  // N, the force each particle felt at this step (mass × acceleration: contacts, floor and gravity); empty:
  // written as 0.
  std::span<const double> fx, fz;
  // rad/s and rad: each disk's angular velocity (counter-clockwise in the bed's plane) and the angle it
  // turned since the start; empty without rotation (contact.friction = 0), and then not written at all, so
  // that a frictionless run's files keep every byte.
  std::span<const double> omega, theta;
};

// PolyData with point arrays id (1-based, as in the dump), radius, velocity, species (and omega, theta when
// the disks rotate) and field data TIME, step, floor_z and floor_vz. binary: the arrays as raw appended
// little-endian data (exact, compact); else ascii with 17 significant digits.
void write_vtp(std::ostream& out, const ParticleSnapshot& s, bool binary);
// One dump frame as LAMMPS writes it with dump_modify units yes time yes: ITEM: UNITS (si), ITEM: TIME (the
// drive's time), ITEM: TIMESTEP (the drive step), the box (x periodic from 0 to W; y, the height, from the
// floor's height at this step up to the highest particle's top; z a thin slab of one host radius each side,
// the disks' plane), atoms id type x y z vx vy vz fx fy fz radius (the third components zero), then
// omegaz theta when the disks rotate: the bed's x–z plane is LAMMPS's x–y with y up, so our
// counter-clockwise ω is +omegaz (LAMMPS's name for it), and theta (rad) a column of our own. LAMMPS's
// read_dump skips UNITS and TIME before TIMESTEP, OVITO reads TIME and skips UNITS; a floor item of our own
// would break read_dump, so the floor's height is the box's y lower bound.
void write_lammps_frame(std::ostream& out, const ParticleSnapshot& s);
// The .pvd collection: (time, file) per snapshot, times with 17 significant digits.
std::string pvd_text(const std::vector<std::pair<double, std::string>>& entries);

}  // namespace vb::io

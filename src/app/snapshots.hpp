#pragma once
// Particle snapshots for other tools: VTK PolyData (.vtp per snapshot, a .pvd time index; arrays radius,
// velocity, species) for ParaView, and LAMMPS dump text for OVITO. The bed's plane is written as x–y (z → y).
#include <ostream>
#include <string>

#include "dem/sample.hpp"
#include "scene/scene_def.hpp"

namespace vb::app {

void write_vtp(std::ostream& out, const dem::Sample& s);
void write_lammps_frame(std::ostream& out, const dem::Sample& s);

// Simulates the scene again from its seed (settling, then the drive) and writes e.seconds of snapshots at
// e.rate per simulated second into DIR/export/<format>/. Returns the number of snapshots.
std::int64_t export_snapshots(const scene::SceneDef& s, const scene::ExportSpec& e, const std::string& dir);

}  // namespace vb::app

#pragma once
// dem::Sample → render::ParticleView: the one place where the DEM core's snapshot meets the renderer.
#include <vector>

#include "dem/sample.hpp"
#include "render/particle_view.hpp"

namespace vb::pipeline {

// `frequency` (Hz) gives the phase ωt/2π. When `speed` is given it is filled with |v| (m/s) and used as the
// view's scalar; it must outlive the view.
render::ParticleView to_particle_view(const dem::Sample& s, double frequency,
                                      std::vector<double>* speed = nullptr);

}  // namespace vb::pipeline

#pragma once
// A [[figure]] from Fields in memory (or loaded from a run folder): the one path from a figure's options to
// its pixels, shared by `vibrobed run` (the plan's figures) and `vibrobed render` (saved fields).
#include <string>

#include "io/png.hpp"
#include "render/canvas.hpp"
#include "render/field_set.hpp"
#include "scene/outputs.hpp"

namespace vb::pipeline {

// The field a figure draws: a two-intruder map without a bin gets the bin nearest 3–4 D of those the run has
// maps for (every phase slice needs samples). Throws vb::Error when there is none.
std::string figure_field(const render::FieldSet& run, const scene::FigureSpec& f);

// `other`: the `with` run of the force inset (null: none). Labels from f.labels.
io::Image draw_figure(render::Canvas& c, render::FieldSet& run, const scene::FigureSpec& f,
                      render::FieldSet* other);

}  // namespace vb::pipeline

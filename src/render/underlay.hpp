#pragma once
// How a movie presents its map underlay (the presentation policy the movie sink applies): the scale bar's
// length, the colour map and fade by quantity, the colour limits fixed for the whole movie by the figures'
// rule, and whether a frame's slice has values beyond them.
#include <optional>
#include <string>
#include <vector>

#include "core/field_names.hpp"
#include "render/field_set.hpp"
#include "render/movie_frame.hpp"

namespace vb::render {

// The separation bins whose two-intruder map of quantity q ("dk", "n", …) the fields hold.
std::vector<int> map_bins(const FieldSet& fs, const std::string& q);

// A scale bar of 1, 2 or 5 × 10^k m (1 mm … 10 cm): the longest no longer than an eighth of the frame.
double scale_bar_length(double px_per_m, int frame_width);

// The underlay's colour map by the quantity's colour policy; maps that are not Δ maps fade out below 5 % of
// the range (the empty air above the bed), and intruder-relative maps follow the intruder.
void style_underlay(Underlay& u, const fields::MapName& m);

// The limits of the underlay `name` for the whole movie: the figures' rule (render::map_limits) over every
// slice of every map the movie can show, inside the framed window (its x relative to the map's intruder,
// centred where the camera looks), pixels under the intruders left out. A two-intruder map without a bin
// follows the frame's separation: the bins the pair spends at least a quarter of the most visited bin's time
// in set the scale (a rarely visited bin's map is mostly noise). nullopt: no such map in the fields.
std::optional<Limits> underlay_limits(const FieldSet& fs, const std::string& name, const MovieStyle& st,
                                      ColormapId colormap, std::optional<double> limit);

// Whether slice `slice` of the underlay's map has values below or above its limits (the colour bar's arrows),
// the pixels the intruders occupy left out when the underlay masks them (Underlay::mask_from).
void mark_saturation(Underlay& u, int slice);

}  // namespace vb::render

#pragma once
// What a measured map quantity is, once: the table every other module reads (issue 26). A row names the
// quantity's map-name stem, its accumulated component, its label and unit, what its error means, its colour
// policy and whether the movie's shock arrows follow it. From the table come the field-name grammar and the
// menus (field_names.hpp), the analysis's maps (stats), the figures' and movies' colour and arrow defaults
// (render), the viewer's choices, the plan's messages, the docs' list (`vibrobed fields`) and so index.json
// and the Python loader's variables. Adding a per-pixel quantity is one row here plus its accumulation
// (stats/observers.hpp, fill_grid).
//
// Maps are [slice, z, x] in the frame of 0 (lab: the no-intruder reference), 1 or 2 intruders; a Δ map is the
// run's map minus the reference's x-averaged profile at the same slice and height.
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vb::quantities {

// How a map's colours are chosen by default: a sequential map from its low to its high quantile, or a
// diverging one symmetric about zero (every Δ map is diverging).
enum class Colour { sequential, diverging };

struct Quantity {
  std::string_view stem;        // map-name stem: "n", "k", "kz", "p" (no stem starts with 'd', the Δ prefix)
  std::string_view label;       // the symbol figures print, "K̄" (the frame's subscript is appended)
  std::string_view label_note;  // after the subscript in a field's label: " (EOS)" for P₁ (EOS)
  std::string_view delta_label;  // "ΔK"; empty: no Δ map
  std::string_view units;        // the unit the fields are written in, one spelling
  double scale = 1;              // SI value × scale = value in `units` (1e6: J → µJ)
  int component = -1;            // accumulated component of the pixel grid; −1: derived from others (P)
  std::string_view meaning;      // one line: what is averaged, per what
  Colour colour = Colour::sequential;
  bool shock_arrows = false;  // a movie over this map marks the shock front by default
  // Accumulated only when the disks rotate (contact.friction > 0): a frictionless run's statistics have no
  // such component, no such maps and no note about them, byte for byte as before the row existed.
  bool rotation = false;
};

// Every map quantity, in the order menus and docs list them.
std::span<const Quantity> all();
// The row of `stem` ("kz"), or nullptr.
const Quantity* find(std::string_view stem);
// Components the pixel grids accumulate: one past the highest `component` in the table among the rows a
// bed accumulates (rotation rows only when `rotates`).
int accumulated_components(bool rotates);
// Whether a bed that rotates or not (`rotates`) has maps of row q.
inline bool accumulated(const Quantity& q, bool rotates) {
  return !q.rotation || rotates;
}
// The stems a map name can carry, menus' order: every stem, then "d" + stem for those with a Δ map.
const std::vector<std::string>& map_quantities();
// The frame subscript a label takes: "₀", "₁", "₂".
std::string_view frame_subscript(int intruders);

}  // namespace vb::quantities

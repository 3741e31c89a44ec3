#pragma once
// The field vocabulary: what a field's name says (quantity, Δ, intruder frame, separation bin), what an
// output naming it needs from a run, which names the analysis writes, and the default separation bin. The
// plan, the analysis's consumers (figures, movies, exports) and the viewer all read names through this one
// place.
//
// Maps [slice, z, x]: [d]STEM{0,1,2}[_b<K>], STEM a row of the quantity table (core/quantities.hpp: n̄, K̄, P,
// K̄z), Δ: against the no-intruder reference's x-averaged profile; 0: lab frame (the reference itself), 1:
// relative to the intruder, 2: relative to the left intruder in separation bin K ([K·D, (K+1)·D)).
#include <string>
#include <vector>

#include "core/quantities.hpp"

namespace vb::fields {

// Separations 3–4 D: the paper's Fig 3–5 bin, and the one shown when none is named.
inline constexpr int kDefaultBin = 3;

struct MapName {
  bool known = false;
  bool delta = false;
  std::string quantity;  // the quantity table's stem: "n", "k", "kz", "p"
  int intruders = 0;
  int bin = -1;  // −1: none named
};
MapName parse_map(const std::string& name);
// The quantities of maps, in the order menus list them: the table's stems, then their Δ ("dn", …).
const std::vector<std::string>& quantities();
// A menu's label for one of quantities(): "K̄", "ΔK" (the stem itself if it is none of them).
std::string quantity_label(const std::string& q);
// quantities() joined: "n, k, p, …".
std::string quantity_list();
// A parsed (known) map's row of the quantity table.
const quantities::Quantity& quantity(const MapName& m);
// A map's default colour policy: diverging for a Δ map, else its quantity's.
quantities::Colour colour(const MapName& m);
// "dk2_b3" from its parts (bin < 0: no bin suffix).
std::string map_name(const std::string& quantity, int intruders, int bin = -1);
// A parsed map's quantity as map_name takes it: "k", or "dk" for a difference map.
std::string map_quantity(const MapName& m);

// The reference's x-averaged profile of quantity `stem` ("k0_z"), and whether `name` is one.
std::string profile_name(const std::string& stem);
bool is_profile(const std::string& name);

// What an output that names `field` needs: the frame it is measured in, the reference, the MD force's impulse
// log. `intruders` < 0: not a field an output can name.
struct Need {
  int intruders = -1;
  bool at_least = false;  // `intruders` or more (the clustering figure: 3 or more)
  bool reference = false;
  bool impulse = false;
  bool map = false;  // a map [slice, z, x] (figures of panels, movie underlays)
};
Need need(const std::string& field);
// The maps a scene of `intruders` intruders can name, from the quantity table: "n0, k0, p0, kz0" for none,
// else the lab frame's and those of its own frame with their Δ ("…, n1, …, dn1, dk1, dkz1").
std::string maps_text(int intruders);
// Every field a [[figure]] can draw, for an error that lists them.
std::string figure_fields_text();

// Of the separation bins `have`, the one nearest kDefaultBin (the lower on a tie); −1 when there is none.
int nearest_default_bin(const std::vector<int>& have);

}  // namespace vb::fields

#pragma once
// The field vocabulary: what a field's name says (quantity, Δ, intruder frame, separation bin), what an
// output naming it needs from a run, which names the analysis writes, and the default separation bin. The
// plan, the analysis's consumers (figures, movies, exports) and the viewer all read names through this one
// place.
//
// Maps [slice, z, x]: [d]{n,k,p}{0,1,2}[_b<K>] — n̄ (hosts per pixel), K̄ (µJ per pixel), P (EOS), Δ: against
// the no-intruder reference's x-averaged profile; 0: lab frame (the reference itself), 1: relative to the
// intruder, 2: relative to the left intruder in separation bin K ([K·D, (K+1)·D)).
#include <string>
#include <vector>

namespace vb::fields {

// Separations 3–4 D: the paper's Fig 3–5 bin, and the one shown when none is named.
inline constexpr int kDefaultBin = 3;

struct MapName {
  bool known = false;
  bool delta = false;
  char quantity = '?';  // 'n', 'k' or 'p'
  int intruders = 0;
  int bin = -1;  // −1: none named
};
MapName parse_map(const std::string& name);
// The quantities of maps, in the order menus list them: n, k, p, dn, dk.
const std::vector<std::string>& quantities();
// "dk2_b3" from its parts (bin < 0: no bin suffix).
std::string map_name(const std::string& quantity, int intruders, int bin = -1);
// A parsed map's quantity as map_name takes it: "k", or "dk" for a difference map.
std::string map_quantity(const MapName& m);

// What an output that names `field` needs: the frame it is measured in, the reference, the MD force's impulse
// log. `intruders` < 0: not a field an output can name.
struct Need {
  int intruders = -1;
  bool reference = false;
  bool impulse = false;
  bool map = false;  // a map [slice, z, x] (figures of panels, movie underlays)
};
Need need(const std::string& field);

// Of the separation bins `have`, the one nearest kDefaultBin (the lower on a tie); −1 when there is none.
int nearest_default_bin(const std::vector<int>& have);

}  // namespace vb::fields

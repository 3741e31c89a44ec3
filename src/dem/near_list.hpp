#pragma once
// The near lists: which of the Verlet list's pairs a step tests for contact.
//
// Of the Verlet list (every pair within r_i + r_j + skin at the last build) only ~5 % touch in the vibrated
// bed, so testing the whole list every step is most of a step's work. A near list keeps the pairs within r_i
// + r_j + margin of the Verlet list, made by one pass over it; while no particle is faster than the bound v_b
// set at that refresh (the sweep checks every particle's speed), k steps move two particles at most 2 k v_b
// dt closer, so the near list holds every touching pair for k ≤ margin / (2 v_b dt) steps. Each step one
// branch-free pass over the near list compacts the touching pairs, and the force loop runs over those only.
// The near list is a subsequence of the Verlet list and the touching pairs a subsequence of it, so forces are
// summed in the same order as a test of the whole list would: the trajectory is bit-identical, whatever the
// margin and the bounds.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "dem/kernels.hpp"
#include "dem/neighbor.hpp"

namespace vb::dem {

// The near margin as a fraction of the skin: skin/8, but no more than d/80 (d the hosts' diameter). Measured
// with `bench throughput --paths`: the paper's bed (skin 0.1 d) is fastest at skin/8 (2.14 ns against 2.28 at
// skin/16 and 2.22 at skin/4), the 10⁵ bed (skin 0.2 d) at skin/16 (3.04 ns against 3.20 at skin/8 and 3.46
// at skin/4): both d/80. A wider margin puts more pairs in the touching pass at every step; a narrower one
// remakes the near lists from the Verlet list more often, and that list grows with the skin.
double default_near_fraction(double host_diameter, double skin);

// The pairs of one Verlet list that can touch before the near list's bound runs out, and of those the ones
// touching at this step (positions in the near list). Derived data: not part of the checkpoint.
struct NearList {
  std::vector<Index> i, j;
  std::vector<std::uint32_t> q;      // position in the Verlet list (pair type, impulse slot)
  std::vector<std::uint32_t> touch;  // positions in this list
  std::size_t size = 0, touching = 0;

  void reserve(std::size_t n);  // room for n pairs in i, j, q and touch
  std::size_t bytes() const;
  // Made afresh from the Verlet pairs verlet.i, verlet.j (verlet.n of them), with the pairs touching now.
  void refresh(const kernels::PairsIn& verlet, double margin);
  // The pairs touching now; `at` gives the positions and radii (its i, j and n are this list's).
  void find_touching(const kernels::PairsIn& at);
  // Tiled steps, one segment: the Verlet pairs [from, to) made afresh into this list's positions from `from`
  // on, the touching ones written from touch position t on (as positions in this list); returns the segment's
  // near pairs and its touching ones into *touching.
  std::size_t refresh_segment(const kernels::PairsIn& verlet, std::size_t from, std::size_t to, double margin,
                              std::size_t t, std::size_t* touching);
  // Tiled steps, one segment: of its `count` pairs held from position `from` on, those touching now, written
  // from touch position t on; returns how many.
  std::size_t touch_segment(const kernels::PairsIn& at, std::size_t from, std::size_t count, std::size_t t);
};

// A near list's bound from the fastest particle now: the speed (m/s) no particle may exceed while it is used,
// and for how many steps.
struct NearBound {
  double speed = 0;
  std::int64_t steps = 0;
};
// v2: the squared half-step speed of the fastest particle (as the sweep checks it); margin in m, dt in s.
NearBound near_bound(double v2, double margin, double dt);

// Tiled steps (dem/tiles.cpp): the small–small near list in segments, one per tile (the Verlet pairs between
// the prefixes of tiles c − 1 and c, stored at their Verlet positions), each with its own speed bound from
// the particles its pairs refer to, so that one fast particle refreshes the pairs around it, not the whole
// bed's.
struct NearSegments {
  // Per tile of particles, how many of the small–small Verlet list's pairs (a prefix) refer only to particles
  // of that tile and those before it; empty while the bed is not tiled.
  std::vector<std::size_t> ready;
  std::vector<std::uint32_t> low;  // lowest tile a pair of the segment refers to
  std::vector<std::size_t> count;  // near pairs of the segment
  std::vector<std::int64_t> left;  // steps it stays valid while its tiles keep under the bound (0: refresh)
  std::vector<double> bound2;      // m²/s², squared speed bound
  std::vector<double> speed2;      // m²/s², per tile: this step's largest half-step v²
  bool on = false;  // the small–small near list is held in segments: a staged step remakes it

  // After a build (or a load): the Verlet list's prefixes per tile of a bed of n particles (none unless
  // `tiled`), and every segment to be made afresh.
  void index(const PairList& small, Index n, bool tiled);
  std::size_t bytes() const;
};

// A World's near lists: small–small, then the pairs with a large particle, with one bound for both (the
// staged step's, and that of the large particles' list in a tiled one), and the small–small one's segments.
struct NearLists {
  NearList list[2];
  NearSegments seg;
  double speed = 0;       // m/s, speed bound of the near lists (the fastest particle at the refresh, +25 %)
  std::int64_t left = 0;  // steps the near lists stay valid while no particle exceeds `speed`

  void set_bound(const NearBound& b) {
    speed = b.speed;
    left = b.steps;
  }
  std::size_t pairs() const { return list[0].size + list[1].size; }
  std::size_t bytes() const;
};

}  // namespace vb::dem

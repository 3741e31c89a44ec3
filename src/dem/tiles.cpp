// Tiled steps: stages 1, 3 and 4 of World::step a tile of particles at a time.
//
// Staged, a step passes over the whole bed once per stage (sweep, floor, touching pairs, their forces), so a
// bed whose state outgrows the cache reads it from memory several times a step: a bed of 10⁵ disks cost
// twice as much per particle-step as the paper's 10³. Tiled, the sweep runs a tile ahead and the other stages
// follow it while the tile is still in cache: after tile c is swept come the floor forces of its particles
// and segment c of the pair list (the pairs after tile c − 1's prefix, which refer only to tiles ≤ c). A
// bed this large is kept sorted by cell (dem/cell_order.hpp), so that prefix trails the sweep by about two
// rows of cells.
// Timed over whole cycles, that reuse gains nothing measurable (within ±3 % at 10⁴ and 10⁵ disks,
// docs/PERFORMANCE.md): what pays here is the near list per segment below.
//
// The near list is kept per segment. Staged, one bound (the fastest particle of the bed) decides when the
// whole near list is made afresh; in a bed of 10⁵ disks the fastest one is faster than in the paper's 10³,
// so the whole list was remade every 6 steps instead of every 8. Here each segment has its own bound, from
// the fastest particle of the tiles its pairs refer to (all swept before it), is remade from its stretch of
// the Verlet list when that bound runs out or a particle of those tiles outgrows it, and is stored at its
// Verlet positions. A near list only decides which pairs are tested; the touching ones come out the same in
// the same order, whatever the bounds. The large particles' pairs reach the whole bed and keep one bound.
//
// It is the same step, bit for bit. Every particle still gets its sweep first, then its floor force, then
// its pair forces in list order, then those with the large particles (done after all tiles); the overlap
// guard keeps the floor's worst and the pairs' worst apart and combines them as the staged order would (the
// floor's first, a pair's only when strictly larger); running sums continue across tiles. The sweep's
// displacement check is only known once every tile is swept: when it finds a rebuild due, the forces
// computed so far are dropped — a set back to gravity, nothing committed — and the step goes on from stage 2
// as the staged one does.
#include <algorithm>

#include "dem/kernels.hpp"
#include "dem/world.hpp"

namespace vb::dem {

// One pass over the tiles as it goes: the floor at the new time, the lists' geometry, what the tiles have
// done so far and the sums that run on across them.
struct World::TiledPass {
  double zb = 0, vb = 0;            // m, m/s: the floor at the new time
  kernels::PairsIn verlet{}, at{};  // the small–small Verlet pairs; the positions and radii of its near pairs
  kernels::HostContactsIn contact{};
  double margin = 0;  // m, the near margin
  bool check = false, moved = false, fast = false;
  FloorSums fs;
  kernels::Worst pw{0.0, -1, -1};  // the pairs' worst, apart from the floor's
  double diss = 0;
  // Done so far: floor candidates, Verlet pairs, touching pairs; near pairs held.
  std::size_t fc = 0, q = 0, t = 0, near_pairs = 0;
};

bool World::tiled_usable() const {
  return tuning_.tiles && tuning_.near_lists && uniform_small_ && order_.sorted() && !p_.rotates() &&
         near_.seg.ready.size() == tile_count(p_.size());
}

// After a build (or a load): the Verlet list's prefixes per tile, and every segment of the near list to be
// made afresh.
void World::index_tiles() {
  near_.seg.index(nl_.small_pairs(), p_.size(), order_.sorted());
}

// One pass over the tiles: [the sweep,] the floor, the small–small pairs of each tile's segment, and, unless
// the sweep found a rebuild due (then true: the step must be redone), the rest committed: the large
// particles' pairs, the guard, the ledger.
template <bool kLedger>
bool World::tiled_pass(const bool* pending_kick) {
  NearList& nr = near_.list[0];
  const PairList& pl = nl_.small_pairs();
  nr.reserve(pl.size());
  if (contact_dv_[0].size() < pl.size())
    for (auto& v : contact_dv_) v.resize(pl.size());
  if (!near_.seg.on) {  // the staged step made the near list last: every segment afresh
    std::fill(near_.seg.left.begin(), near_.seg.left.end(), 0);
    near_.seg.on = true;
  }
  TiledPass s{.verlet = pairs_in(0, pl.i.data(), pl.j.data(), 0),
              .at = pairs_in(0, nullptr, nullptr, 0),
              .contact = host_contacts_in(),
              .margin = near_margin(),
              .check = moved_possible(),
              .fs = {.worst = step_worst_.ratio, .wi = step_worst_.i, .wj = step_worst_.j}};
  floor_at(step_ + 1, s.zb, s.vb);
  for (std::size_t tile = 0; tile < near_.seg.ready.size(); ++tile) {
    tile_particles<kLedger>(s, tile, pending_kick);
    tile_pairs<kLedger>(s, tile);
  }
  if (pending_kick) s.moved = settle_drift(s.check, {s.moved, s.fast});
  if (s.moved) return true;  // a rebuild due: this step's forces are not these
  commit_tiled<kLedger>(s);
  return false;
}

// Tile c's particles: [their sweep, or else] their largest half-step speed, then their floor forces.
template <bool kLedger>
void World::tile_particles(TiledPass& s, std::size_t tile, const bool* pending_kick) {
  const Index b = static_cast<Index>(tile) * kTile, e = std::min(p_.size(), b + kTile);
  if (pending_kick) {
    kernels::SweepIn in = sweep_in(b, e, *pending_kick, s.check);
    in.speed = true;
    const kernels::SweepOut o = kernels::sweep(in);
    s.moved = s.moved || o.moved;
    s.fast = s.fast || o.fast;
    near_.seg.speed2[tile] = o.speed2;
  } else {
    near_.seg.speed2[tile] = max_speed2(b, e);
  }
  const auto& cand = nl_.floor_candidates();
  const std::size_t f0 = s.fc;
  s.fc = static_cast<std::size_t>(std::lower_bound(cand.begin() + f0, cand.end(), e) - cand.begin());
  floor_range<kLedger>(cand.data() + f0, s.fc - f0, s.zb, s.vb, s.fs);
}

// Tile c's segment of the small–small pairs: from its near list, or made afresh from the Verlet list when
// the segment's bound has run out or a particle of its tiles has outgrown it; then the touching pairs'
// forces.
template <bool kLedger>
void World::tile_pairs(TiledPass& s, std::size_t tile) {
  NearSegments& seg = near_.seg;
  NearList& nr = near_.list[0];
  const std::size_t qe = seg.ready[tile];
  std::size_t& count = seg.count[tile];
  if (qe == s.q) {
    count = 0;
    return;
  }
  // The segment's pairs refer to tiles low … tile, all swept: their fastest particle now. (A speed that is
  // not finite ends the step in a rebuild, whose guard stops the run: the sweep's checks flag it.)
  double v2 = 0;
  for (std::size_t u = seg.low[tile]; u <= tile; ++u) v2 = std::max(v2, seg.speed2[u]);
  std::size_t touching;
  const bool outgrown = !(v2 <= seg.bound2[tile]);
  if (seg.left[tile] == 0 || outgrown) {
    if (seg.left[tile] > 0) ++counters_.segment_outgrown;
    count = nr.refresh_segment(s.verlet, s.q, qe, s.margin, s.t, &touching);
    const NearBound nb = near_bound(v2, s.margin, params_.dt);
    seg.bound2[tile] = nb.speed * nb.speed;
    seg.left[tile] = nb.steps;
    ++counters_.segment_refreshes;
  } else {
    touching = nr.touch_segment(s.at, s.q, count, s.t);
    --seg.left[tile];  // one step of the segment's bound, as find_pairs takes the lists'
  }
  ++counters_.segment_steps;
  s.near_pairs += count;
  s.contact.touch = nr.touch.data() + s.t;
  s.contact.n = touching;
  double* dv[4] = {contact_dv_[0].data() + s.t, contact_dv_[1].data() + s.t, contact_dv_[2].data() + s.t,
                   kLedger ? contact_dv_[3].data() + s.t : nullptr};
  kernels::host_contacts(s.contact, dv[0], dv[1], dv[2], dv[3]);
  kernels::add_host_contacts(s.contact.touch, touching, nr.i.data(), nr.j.data(), dv[0], dv[1], dv[2], dv[3],
                             p_.ax.data(), p_.az.data(), s.pw, &s.diss);
  s.t += touching;
  s.q = qe;
}

// The pass's floor and small–small pairs committed, then the large particles' pairs, the guard, the ledger.
template <bool kLedger>
void World::commit_tiled(TiledPass& s) {
  floor_z_ = s.zb;
  floor_vz_ = s.vb;
  commit_floor<kLedger>(s.fs);
  near_.list[0].size = s.near_pairs;
  near_.list[0].touching = s.t;
  // The large particles' pairs reach anywhere in the bed: their near list keeps one bound, the fastest
  // particle of all tiles.
  if (near_.left == 0 || s.fast) {
    ++counters_.near_refreshes;
    refresh_near(1);
    double v2 = 0;
    for (const double s2 : near_.seg.speed2) v2 = std::max(v2, s2);
    set_near_bound(v2);
  } else {
    --near_.left;
    near_.list[1].find_touching(pairs_in(1, nullptr, nullptr, 0));
  }
  counters_.near_pairs = near_.pairs();
  kernels::Worst worst = step_worst_;
  if (s.pw.ratio > worst.ratio) worst = s.pw;
  large_pair_forces(worst, s.diss);
  step_worst_ = worst;
  if constexpr (kLedger) ledger_.dissipated += params_.dt * s.diss;
}

template <bool kLedger>
void World::tiled_step(bool pending_kick) {
  ++counters_.tiled_steps;
  if (!tiled_pass<kLedger>(&pending_kick)) return;
  // The staged step from stage 2 on, from the state the sweep left; its forces tiled again when they can be.
  ++counters_.tiled_redone;
  std::fill(p_.ax.begin(), p_.ax.end(), 0.0);
  std::fill(p_.az.begin(), p_.az.end(), -params_.gravity);
  maybe_rebuild(true);
  if (tiled_usable())
    tiled_pass<kLedger>(nullptr);
  else
    compute_forces();
}

template void World::tiled_step<false>(bool);
template void World::tiled_step<true>(bool);

}  // namespace vb::dem

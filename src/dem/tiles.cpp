// Tiled steps: stages 1, 3 and 4 of World::step a tile of particles at a time.
//
// Staged, a step passes over the whole bed once per stage (sweep, floor, touching pairs, their forces), so a
// bed whose state outgrows the cache reads it from memory several times a step: a bed of 10⁵ disks cost
// twice as much per particle-step as the paper's 10³. Tiled, the sweep runs a tile ahead and the other stages
// follow it while the tile is still in cache: after tile c is swept come the floor forces of its particles
// and segment c of the pair list (the pairs after tile c − 1's prefix, which refer only to tiles ≤ c). A
// bed this large is kept sorted by cell (World::sort_by_cell), so that prefix trails the sweep by about two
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
namespace {
// 2048 particles: their sweep arrays (64 B each) and the two rows of cells a pair can reach ahead of it in
// a 20 m bed stay within a 1 MB L2 cache.
constexpr Index kTile = 2048;
static_assert(World::kSortedFrom >= 4 * kTile, "tiles pay only in beds of several tiles");

std::size_t tile_count(Index n) {
  return static_cast<std::size_t>((n + kTile - 1) / kTile);
}

// Per tile c, how many pairs of the list (a prefix) refer only to particles of tiles ≤ c; and per segment c
// (the pairs between the prefixes of tiles c − 1 and c) the lowest tile its pairs refer to. The largest index
// seen so far only grows, so tile c's prefix ends at the first pair that reaches past it, and a pair is in
// the segment of the tile its prefix's reach has got to.
void segment_tiles(const Index* i, const Index* j, std::size_t pairs, Index n,
                   std::vector<std::size_t>& ready, std::vector<std::uint32_t>& low) {
  const std::size_t tiles = tile_count(n);
  ready.resize(tiles);
  low.resize(tiles);
  for (std::size_t c = 0; c < tiles; ++c) low[c] = static_cast<std::uint32_t>(c);
  Index reach = 0;
  std::size_t c = 0;
  for (std::size_t q = 0; q < pairs; ++q) {
    const Index a = std::min(i[q], j[q]), b = std::max(i[q], j[q]);
    reach = std::max(reach, b);
    const auto t = static_cast<std::size_t>(reach / kTile);
    while (c < t) ready[c++] = q;
    low[t] = std::min(low[t], static_cast<std::uint32_t>(a / kTile));
  }
  while (c < tiles) ready[c++] = pairs;
}
}  // namespace

bool World::tiled_usable() const {
  return tiles_on_ && near_on_ && uniform_small_ && !id_.empty() &&
         list_ready_.size() == tile_count(p_.size());
}

// After a build (or a load): the Verlet list's prefixes per tile, and every segment of the near list to be
// made afresh.
void World::index_list_tiles() {
  list_ready_.clear();
  const PairList& l = nl_.small_pairs();
  if (!id_.empty()) segment_tiles(l.i.data(), l.j.data(), l.size(), p_.size(), list_ready_, seg_.low);
  const std::size_t tiles = list_ready_.size();
  seg_.count.assign(tiles, 0);
  seg_.left.assign(tiles, 0);
  seg_.bound2.assign(tiles, 0.0);
  tile_speed2_.assign(tiles, 0.0);
}

// One pass over the tiles: [the sweep,] the floor, the small–small pairs of each tile's segment (from its
// near list, or made afresh from the Verlet list when the segment's bound has run out or a particle of its
// tiles has outgrown it), and, unless the sweep found a rebuild due (then true: the step must be redone), the
// rest committed: the large particles' pairs, the guard, the ledger.
template <bool kLedger>
bool World::tiled_pass(const bool* pending_kick) {
  const Index n = p_.size();
  double zb, vb;
  floor_at(step_ + 1, zb, vb);
  NearList& nr = near_[0];
  const PairList& pl = nl_.small_pairs();
  nr.reserve(pl.size());
  if (contact_dv_[0].size() < pl.size())
    for (auto& v : contact_dv_) v.resize(pl.size());
  if (!seg_.on) {  // the staged step made the near list last: every segment afresh
    std::fill(seg_.left.begin(), seg_.left.end(), 0);
    seg_.on = true;
  }
  const kernels::PairsIn verlet = pairs_in(0, pl.i.data(), pl.j.data(), 0);
  const kernels::PairsIn near = pairs_in(0, nr.i.data(), nr.j.data(), 0);
  kernels::HostContactsIn contact = host_contacts_in();
  const double margin = near_margin();
  const auto& cand = nl_.floor_candidates();
  FloorSums fs{.worst = step_worst_, .wi = worst_i_, .wj = worst_j_};
  kernels::Worst pw{0.0, -1, -1};  // the pairs' worst, apart from the floor's
  double diss = 0;
  bool moved = false, fast = false;
  const bool check = moved_possible();
  // Done so far: floor candidates, Verlet pairs, touching pairs; near pairs held.
  std::size_t fc = 0, q = 0, t = 0, near_pairs = 0;
  for (std::size_t tile = 0; tile < list_ready_.size(); ++tile) {
    const Index b = static_cast<Index>(tile) * kTile, e = std::min(n, b + kTile);
    if (pending_kick) {
      kernels::SweepIn in = sweep_in(b, e, *pending_kick, check);
      in.speed = true;
      const kernels::SweepOut o = kernels::sweep(in);
      moved = moved || o.moved;
      fast = fast || o.fast;
      tile_speed2_[tile] = o.speed2;
    } else {
      tile_speed2_[tile] = max_speed2(b, e);
    }
    const std::size_t f0 = fc;
    fc = static_cast<std::size_t>(std::lower_bound(cand.begin() + f0, cand.end(), e) - cand.begin());
    floor_range<kLedger>(cand.data() + f0, fc - f0, zb, vb, fs);
    const std::size_t qe = list_ready_[tile];
    std::size_t& count = seg_.count[tile];
    if (qe == q) {
      count = 0;
      continue;
    }
    // The segment's pairs refer to tiles low … tile, all swept: their fastest particle now. (A speed that is
    // not finite ends the step in a rebuild, whose guard stops the run: the sweep's checks flag it.)
    double v2 = 0;
    for (std::size_t u = seg_.low[tile]; u <= tile; ++u) v2 = std::max(v2, tile_speed2_[u]);
    std::size_t touching;
    const bool outgrown = !(v2 <= seg_.bound2[tile]);
    if (seg_.left[tile] == 0 || outgrown) {
      if (seg_.left[tile] > 0) ++segment_outgrown_;
      kernels::PairsIn in = verlet;
      in.i += q;
      in.j += q;
      in.n = qe - q;
      count = kernels::find_near(in, margin, nr.i.data() + q, nr.j.data() + q, nr.q.data() + q,
                                 nr.touch.data() + t, &touching);
      for (std::size_t u = q; u < q + count; ++u) nr.q[u] += static_cast<std::uint32_t>(q);
      const NearBound nb = near_bound(v2);
      seg_.bound2[tile] = nb.speed * nb.speed;
      seg_.left[tile] = nb.steps;
      ++segment_refreshes_;
    } else {
      kernels::PairsIn in = near;
      in.i += q;
      in.j += q;
      in.n = count;
      touching = kernels::find_touching(in, nr.touch.data() + t);
      --seg_.left[tile];  // one step of the segment's bound, as find_pairs takes the lists'
    }
    ++segment_steps_;
    for (std::size_t u = t; u < t + touching; ++u) nr.touch[u] += static_cast<std::uint32_t>(q);
    near_pairs += count;
    contact.touch = nr.touch.data() + t;
    contact.n = touching;
    double* dv[4] = {contact_dv_[0].data() + t, contact_dv_[1].data() + t, contact_dv_[2].data() + t,
                     kLedger ? contact_dv_[3].data() + t : nullptr};
    kernels::host_contacts(contact, dv[0], dv[1], dv[2], dv[3]);
    kernels::add_host_contacts(contact.touch, touching, nr.i.data(), nr.j.data(), dv[0], dv[1], dv[2], dv[3],
                               p_.ax.data(), p_.az.data(), pw, &diss);
    t += touching;
    q = qe;
  }
  if (pending_kick) moved = settle_drift(check, {moved, fast});
  if (moved) return true;  // a rebuild due: this step's forces are not these
  floor_z_ = zb;
  floor_vz_ = vb;
  commit_floor<kLedger>(fs);
  nr.size = near_pairs;
  nr.touching = t;
  // The large particles' pairs reach anywhere in the bed: their near list keeps one bound, the fastest
  // particle of all tiles.
  if (near_left_ == 0 || fast) {
    ++near_refreshes_;
    refresh_near(1);
    double v2 = 0;
    for (const double s2 : tile_speed2_) v2 = std::max(v2, s2);
    set_near_bound(v2);
  } else {
    --near_left_;
    touch_near(1);
  }
  double worst = step_worst_;
  Index wi = worst_i_, wj = worst_j_;
  if (pw.ratio > worst) {
    worst = pw.ratio;
    wi = pw.i;
    wj = pw.j;
  }
  large_pair_forces(worst, wi, wj, diss);
  step_worst_ = worst;
  worst_i_ = wi;
  worst_j_ = wj;
  if constexpr (kLedger) ledger_.dissipated += params_.dt * diss;
  return false;
}

template <bool kLedger>
void World::tiled_step(bool pending_kick) {
  ++tiled_steps_;
  if (!tiled_pass<kLedger>(&pending_kick)) return;
  // The staged step from stage 2 on, from the state the sweep left; its forces tiled again when they can be.
  ++tiled_redone_;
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

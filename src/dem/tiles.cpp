// Tiled steps: stages 1, 3 and 4 of World::step a tile of particles at a time.
//
// Staged, a step passes over the whole bed once per stage (sweep, floor, touching pairs, their forces), so a
// bed whose state outgrows the cache reads it from memory several times a step: a bed of 10⁵ disks cost
// twice as much per particle-step as the paper's 10³. Tiled, the sweep runs a tile ahead and the other stages
// follow it while the tile is still in cache: after tile c is swept come the floor forces of its particles
// and the prefix of the pair list (the near list, or at a refresh the Verlet list it is made from) whose
// pairs refer only to tiles ≤ c. A bed this large is kept sorted by cell (World::sort_by_cell), so that
// prefix trails the sweep by about two rows of cells.
//
// It is the same step, bit for bit. Every particle still gets its sweep first, then its floor force, then
// its pair forces in list order, then those with the large particles (done after all tiles); the overlap
// guard keeps the floor's worst and the pairs' worst apart and combines them as the staged order would (the
// floor's first, a pair's only when strictly larger); running sums continue across tiles, and the near-list
// bound takes the largest speed of all tiles. The sweep's two checks (a particle moved past skin/2, or is
// faster than the near lists' bound) are only known once every tile is swept: when one fires that the step
// must act on, the forces computed so far are dropped — a set back to gravity, nothing committed — and the
// step goes on from stage 2 as the staged one does.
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

// Per tile c, how many pairs of the list (a prefix) refer only to particles of tiles ≤ c. The largest index
// seen so far only grows, so tile c's prefix ends at the first pair that reaches past it.
void ready_by_tile(const Index* i, const Index* j, std::size_t pairs, Index n,
                   std::vector<std::size_t>& ready) {
  const std::size_t tiles = tile_count(n);
  ready.resize(tiles);
  Index reach = 0;
  std::size_t c = 0;
  for (std::size_t q = 0; q < pairs; ++q) {
    reach = std::max({reach, i[q], j[q]});
    const auto t = static_cast<std::size_t>(reach / kTile);
    while (c < t) ready[c++] = q;
  }
  while (c < tiles) ready[c++] = pairs;
}
}  // namespace

bool World::tiled_usable() const {
  return tiles_on_ && near_on_ && uniform_small_ && !id_.empty() &&
         (near_left_ > 0 ? near_[0].ready.size() : list_ready_.size()) == tile_count(p_.size());
}

void World::index_near_tiles() {
  near_[0].ready.clear();
  if (!id_.empty())
    ready_by_tile(near_[0].i.data(), near_[0].j.data(), near_[0].size, p_.size(), near_[0].ready);
}

void World::index_list_tiles() {
  list_ready_.clear();
  const PairList& l = nl_.small_pairs();
  if (!id_.empty()) ready_by_tile(l.i.data(), l.j.data(), l.size(), p_.size(), list_ready_);
}

// One pass over the tiles: [the sweep,] the floor, the small–small pairs of the near list (kRefresh: the near
// list made afresh from the Verlet list), and, unless the sweep's checks say the step must be redone, the
// rest committed: the large particles' pairs, the guard, the ledger, the near-list bound.
template <bool kLedger, bool kRefresh>
World::TiledOut World::tiled_pass(const bool* pending_kick) {
  const Index n = p_.size();
  double zb, vb;
  floor_at(step_ + 1, zb, vb);
  NearList& nr = near_[0];
  const PairList& pl = nl_.small_pairs();
  const std::size_t room = kRefresh ? pl.size() : nr.size;
  if constexpr (kRefresh) nr.reserve(room);
  if (contact_dv_[0].size() < room)
    for (auto& v : contact_dv_) v.resize(room);
  const std::vector<std::size_t>& ready = kRefresh ? list_ready_ : nr.ready;
  const kernels::PairsIn pairs =
      kRefresh ? pairs_in(0, pl.i.data(), pl.j.data(), 0) : pairs_in(0, nr.i.data(), nr.j.data(), 0);
  kernels::HostContactsIn contact = host_contacts_in();
  const double margin = near_margin();
  const auto& cand = nl_.floor_candidates();
  FloorSums fs{.worst = step_worst_, .wi = worst_i_, .wj = worst_j_};
  kernels::Worst pw{0.0, -1, -1};  // the pairs' worst, apart from the floor's
  double diss = 0, v2 = 0;
  TiledOut out;
  const bool check = moved_possible();
  std::size_t fc = 0, q = 0, m = 0, t = 0;  // floor candidates, list pairs, near pairs, touching pairs done
  for (std::size_t tile = 0; tile < ready.size(); ++tile) {
    const Index b = static_cast<Index>(tile) * kTile, e = std::min(n, b + kTile);
    if (pending_kick) {
      const kernels::SweepOut o = kernels::sweep(sweep_in(b, e, *pending_kick, check));
      out.moved = out.moved || o.moved;
      out.fast = out.fast || o.fast;
    }
    if constexpr (kRefresh) v2 = std::max(v2, max_speed2(b, e));
    const std::size_t f0 = fc;
    while (fc < cand.size() && cand[fc] < e) ++fc;
    floor_range<kLedger>(cand.data() + f0, fc - f0, zb, vb, fs);
    const std::size_t qe = ready[tile];
    if (qe == q) continue;
    kernels::PairsIn in = pairs;
    in.i += q;
    in.j += q;
    in.n = qe - q;
    std::size_t touching;
    if constexpr (kRefresh) {
      const std::size_t near = kernels::find_near(in, margin, nr.i.data() + m, nr.j.data() + m,
                                                  nr.q.data() + m, nr.touch.data() + t, &touching);
      for (std::size_t u = m; u < m + near; ++u) nr.q[u] += static_cast<std::uint32_t>(q);
      for (std::size_t u = t; u < t + touching; ++u) nr.touch[u] += static_cast<std::uint32_t>(m);
      m += near;
    } else {
      touching = kernels::find_touching(in, nr.touch.data() + t);
      for (std::size_t u = t; u < t + touching; ++u) nr.touch[u] += static_cast<std::uint32_t>(q);
    }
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
  if (pending_kick) out.moved = settle_drift(check, {out.moved, out.fast});
  // A rebuild due, or (the near lists in use) their bound broken: this step's forces are not these.
  if (out.moved || (!kRefresh && out.fast)) return out;
  floor_z_ = zb;
  floor_vz_ = vb;
  commit_floor<kLedger>(fs);
  if constexpr (kRefresh) {
    ++near_refreshes_;
    nr.size = m;
    refresh_near(1);
    set_near_bound(v2);
  } else {
    --near_left_;  // one step of the near lists' bound, as find_pairs takes it
    touch_near(1);
  }
  nr.touching = t;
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
  return out;
}

template <bool kLedger>
void World::tiled_step(bool pending_kick) {
  ++tiled_steps_;
  const bool refresh = near_left_ == 0;
  const TiledOut o =
      refresh ? tiled_pass<kLedger, true>(&pending_kick) : tiled_pass<kLedger, false>(&pending_kick);
  if (!o.moved && (refresh || !o.fast)) return;
  // The staged step from stage 2 on, from the state the sweep left; its forces tiled again when they can be.
  ++tiled_redone_;
  std::fill(p_.ax.begin(), p_.ax.end(), 0.0);
  std::fill(p_.az.begin(), p_.az.end(), -params_.gravity);
  if (o.fast) near_left_ = 0;
  maybe_rebuild(o.moved);
  if (tiled_usable() && near_left_ == 0)
    tiled_pass<kLedger, true>(nullptr);
  else
    compute_forces();
}

template void World::tiled_step<false>(bool);
template void World::tiled_step<true>(bool);

}  // namespace vb::dem

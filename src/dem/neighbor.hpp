#pragma once
// Verlet list with a skin, built from a cell list of host-sized cells. Particles no larger than species 0
// ("small") live in the cells; the few large ones (intruders) search the cells around themselves and each
// other directly, so they never inflate the cell size. The list stays valid while no particle has moved more
// than skin/2 since the build.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "dem/cells.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"

namespace vb::dem {

struct PairList {
  std::vector<Index> i, j;
  std::vector<std::uint8_t> type;  // pair-type index a * S + b
  // For pairs with a large particle only: slot of the large particle in the impulse log when the other one is
  // a host (species 0), else −1. Large pairs are stored with j the large particle.
  std::vector<std::int32_t> slot;
  void clear() {
    i.clear();
    j.clear();
    type.clear();
    slot.clear();
  }
  std::size_t size() const { return i.size(); }
};

class NeighborList {
 public:
  void configure(const WorldParams& p, const Particles& s);
  // Rebuild both lists from the current positions and remember them as the reference.
  void build(const Particles& s);
  const PairList& small_pairs() const { return small_; }
  const PairList& large_pairs() const { return large_; }
  const std::vector<Index>& large() const { return large_idx_; }
  const std::vector<Index>& small() const { return small_idx_; }
  double cell() const { return cell_; }  // m, side of the small particles' cells
  // Particles that can touch the floor before the next build: bottom within skin/2 of the floor's highest
  // position at the build. Ascending index order.
  const std::vector<Index>& floor_candidates() const { return floor_idx_; }
  std::int64_t builds() const { return builds_; }
  // Bytes held by the list and its cell grids (capacities): bounded by the particle count.
  std::size_t bytes() const;
  // Reference positions of the last build (for the displacement criterion).
  const std::vector<double>& x0() const { return x0_; }
  const std::vector<double>& z0() const { return z0_; }

  // Checkpoint support: the list itself is part of the exact state (its order fixes the summation order).
  template <class W>
  void save(W& w) const;
  template <class R>
  void load(R& r);
  // Recompute what follows from the saved reference positions (after load).
  void find_floor_candidates(const Particles& s);

 private:
  void add_small_pairs(const Particles& s);
  void add_large_pairs(const Particles& s);

  double width_ = 0, skin_ = 0, cell_ = 0, large_cell_ = 0;
  double floor_top_ = 0;  // m, highest floor position (+A)
  std::vector<Index> floor_idx_;
  int species_count_ = 1;
  double r_small_ = 0;
  std::vector<Index> small_idx_, large_idx_;
  std::vector<std::int32_t> slot_of_;  // per particle: its slot among the large particles, or −1
  PairList small_, large_;
  std::vector<double> x0_, z0_;
  std::int64_t builds_ = 0;
  CellGrid cells_;        // the small particles
  CellGrid large_cells_;  // the large ones, when there are many
};

template <class W>
void NeighborList::save(W& w) const {
  for (const PairList* l : {&small_, &large_}) {
    w.put_vec(l->i);
    w.put_vec(l->j);
    w.put_vec(l->type);
    w.put_vec(l->slot);
  }
  w.put_vec(x0_);
  w.put_vec(z0_);
  w.put(builds_);
}

template <class R>
void NeighborList::load(R& r) {
  for (PairList* l : {&small_, &large_}) {
    l->i = r.template get_vec<Index>();
    l->j = r.template get_vec<Index>();
    l->type = r.template get_vec<std::uint8_t>();
    l->slot = r.template get_vec<std::int32_t>();
    if (l->j.size() != l->i.size() || l->type.size() != l->i.size() || l->slot.size() != l->i.size())
      r.fail("pair list arrays differ in length");
  }
  x0_ = r.template get_vec<double>();
  z0_ = r.template get_vec<double>();
  builds_ = r.template get<std::int64_t>();
}

}  // namespace vb::dem

#pragma once
// The tangential springs of the pair contacts (friction only): one ξ per pair of the Verlet lists and the
// force pass that last found the pair touching. A contact's spring lives while its pair touches at every
// pass; a pair that touches again after a pass apart starts from ξ = 0. At a Verlet rebuild the springs of
// the pairs touching at the last pass move to the same pairs of the new lists, found by the particles' given
// indices (so a re-sorted bed keeps them too); with the lists, they are part of the exact state.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/bytes.hpp"
#include "dem/cell_order.hpp"
#include "dem/neighbor.hpp"

namespace vb::dem {

class ContactHistory {
 public:
  // A new force pass: the springs touched by the previous one continue.
  void begin_pass() { ++pass_; }
  std::uint64_t pass() const { return pass_; }
  // List l (0: small–small, 1: with a large particle), one entry per pair of that Verlet list.
  double* xi(int l) { return xi_[l].data(); }
  std::uint64_t* stamp(int l) { return stamp_[l].data(); }
  // The springs of list l that live after the last pass, as (position in the list, ξ).
  template <class F>
  void for_each_live(int l, F&& f) const {
    for (std::size_t q = 0; q < xi_[l].size(); ++q)
      if (stamp_[l][q] == pass_) f(q, xi_[l][q]);
  }
  // Before a rebuild (and before any re-sort): the live springs, keyed by their particles' given indices.
  void stash(const NeighborList& nl, const CellOrder& order);
  // After it: the stashed springs onto the new lists' pairs, every other pair without one.
  void restore(const NeighborList& nl, const CellOrder& order);
  std::size_t bytes() const;

  void save(ByteWriter& w) const;
  // Checked against the lists just loaded.
  void load(ByteReader& r, const NeighborList& nl);

 private:
  std::vector<double> xi_[2];
  std::vector<std::uint64_t> stamp_[2];
  std::uint64_t pass_ = 0;
  std::vector<std::pair<std::uint64_t, double>> stash_;  // (pair key, ξ), sorted by key
};

}  // namespace vb::dem

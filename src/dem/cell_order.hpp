#pragma once
// The storage order of a wide bed (kSortedFrom particles or more, dem/sizes.hpp). The small particles' slots
// get them in the order of the neighbour list's cells (the order its pairs are listed in), so that the two
// particles of a pair, and the pairs of a stretch of the list, lie close in memory; the large particles keep
// their slots. Only an order of storage: the pairs are then listed in a different order, which changes the
// order forces are summed in, not the physics. The World's arrays and pair lists are in storage order; the
// order is saved with the state, and the particles are exported in the order they were given.
#include <cstdint>
#include <span>
#include <vector>

#include "core/bytes.hpp"
#include "core/types.hpp"
#include "dem/cells.hpp"
#include "dem/particles.hpp"
#include "dem/sizes.hpp"

namespace vb::dem {

class CellOrder {
 public:
  // A bed of n particles in the order given: kept sorted from kSortedFrom on, else in that order for good.
  void start(Index n);
  bool sorted() const { return !id_.empty(); }
  // The particle's index in the order it was given (the order Samples export), for a slot of storage.
  Index id(Index slot) const { return id_.empty() || slot < 0 ? slot : id_[slot]; }
  const std::vector<Index>& ids() const { return id_; }
  // Between rebuilds no particle moves more than skin/2, so the order stays nearly sorted: every
  // kSortEvery-th rebuild re-sorts (the count is part of the saved state, so a resumed run re-sorts where
  // this one does).
  bool due(std::int64_t builds) const { return sorted() && builds % kSortEvery == 0; }
  // The small particles (their slots, `small`, binned into cells of side `cell`) re-sorted into the cells'
  // order: every array of p and each of `extra` that holds one value per particle follows them.
  void sort(Particles& p, std::span<std::vector<double>> extra, const std::vector<Index>& small, double width,
            double cell);
  // p's positions, velocities, radii, masses and species in the given order, as of `step` (gathered once per
  // step however many observers ask).
  const Particles& given(const Particles& p, std::int64_t step) const;
  // The storage order of a saved state (version 3 reads it, version 2 is the given order), checked to be a
  // permutation that leaves the `large` particles in their slots; empty when this bed is not sorted.
  std::vector<Index> read(ByteReader& r, std::uint32_t version, const std::vector<Index>& large) const;
  void adopt(std::vector<Index> ids);
  // Bytes held (array capacities: the order, the sort's scratch, the export).
  std::size_t bytes() const;

 private:
  std::vector<Index> id_;  // per slot: the particle's given index; empty while the bed is not sorted
  CellGrid cells_;
  std::vector<Index> src_;    // per slot: the slot its particle comes from
  std::vector<double> tmp_;   // a gathered array
  mutable Particles export_;  // given(): the arrays in the given order, as of export_step_
  mutable std::int64_t export_step_ = -1;
};

}  // namespace vb::dem

#include "dem/contact_history.hpp"

#include <algorithm>
#include <cmath>

namespace vb::dem {
namespace {
// The pair's key from the given indices of its particles, whichever way round the list has them.
std::uint64_t key_of(Index a, Index b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (std::uint64_t{lo} << 32) | hi;
}
const PairList& list(const NeighborList& nl, int l) {
  return l == 0 ? nl.small_pairs() : nl.large_pairs();
}
}  // namespace

void ContactHistory::stash(const NeighborList& nl, const CellOrder& order) {
  stash_.clear();
  for (int l = 0; l < 2; ++l) {
    const PairList& pl = list(nl, l);
    if (xi_[l].size() != pl.size()) continue;  // no pass since the lists were made
    for_each_live(l, [&](std::size_t q, double xi) {
      stash_.emplace_back(key_of(order.id(pl.i[q]), order.id(pl.j[q])), xi);
    });
  }
  std::sort(stash_.begin(), stash_.end());
}

void ContactHistory::restore(const NeighborList& nl, const CellOrder& order) {
  for (int l = 0; l < 2; ++l) {
    const PairList& pl = list(nl, l);
    xi_[l].assign(pl.size(), 0.0);
    stamp_[l].assign(pl.size(), 0);
    if (stash_.empty()) continue;
    for (std::size_t q = 0; q < pl.size(); ++q) {
      const std::uint64_t k = key_of(order.id(pl.i[q]), order.id(pl.j[q]));
      const auto it = std::lower_bound(stash_.begin(), stash_.end(), k,
                                       [](const auto& e, std::uint64_t key) { return e.first < key; });
      if (it == stash_.end() || it->first != k) continue;
      xi_[l][q] = it->second;
      stamp_[l][q] = pass_;
    }
  }
  stash_.clear();
}

std::size_t ContactHistory::bytes() const {
  std::size_t b = stash_.capacity() * sizeof(stash_[0]);
  for (int l = 0; l < 2; ++l) b += xi_[l].capacity() * sizeof(double) + stamp_[l].capacity() * 8;
  return b;
}

void ContactHistory::save(ByteWriter& w) const {
  w.put(pass_);
  for (int l = 0; l < 2; ++l) {
    w.put_vec(xi_[l]);
    w.put_vec(stamp_[l]);
  }
}

void ContactHistory::load(ByteReader& r, const NeighborList& nl) {
  pass_ = r.get<std::uint64_t>();
  for (int l = 0; l < 2; ++l) {
    xi_[l] = r.get_vec<double>();
    stamp_[l] = r.get_vec<std::uint64_t>();
    if (xi_[l].size() != list(nl, l).size() || stamp_[l].size() != xi_[l].size())
      r.fail("contact springs do not match the pair lists");
  }
  stash_.clear();
}

}  // namespace vb::dem

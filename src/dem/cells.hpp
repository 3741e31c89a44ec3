#pragma once
// A cell list over a periodic-in-x strip whose memory is bounded by the number of particles binned, never by
// the bed's width or height: a particle flying far above, or a sparse bed kilometres wide, adds no cells.
//
// Cells are `cell` tall and width/ncx ≥ `cell` wide, rows counted from the lowest binned particle. While the
// occupied rectangle has at most a few cells per particle (every bed at rest or vibrated) the cells are a
// dense array filled by a counting sort; otherwise only the occupied cells are kept, sorted by key (row,
// column), and neighbours are found by binary search. Both give the same traversal: cells in (row, column)
// order, a cell's items in the order they were given, so the pair order — which fixes the force summation
// order — does not depend on which representation a build used.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace vb::dem {

class CellGrid {
 public:
  // Bins items (indices into x and z; x in [0, width)) into cells of side ≥ cell.
  void bin(const double* x, const double* z, const std::vector<Index>& items, double width, double cell);

  int columns() const { return ncx_; }
  // The items binned, in traversal order: cells in (row, column) order, a cell's items in the given order.
  const std::vector<Index>& items() const { return items_; }
  std::int64_t rows() const { return ncz_; }
  bool sparse() const { return sparse_; }
  // Bytes this grid holds (capacity of its arrays): bounded by a constant times the items binned.
  std::size_t bytes() const;

  // f(a, b) once for every pair of items in the same or adjacent cells (half stencil, periodic in x; needs
  // columns() ≥ 3 so that no neighbour cell is visited twice). a comes first in the traversal.
  template <class F>
  void for_each_pair(F&& f) const;
  // f(a) for every item in the cells that can hold a point within `reach` of (x, z).
  template <class F>
  void for_each_near(double x, double z, double reach, F&& f) const;

 private:
  struct Range {
    Index begin = 0, end = 0;
  };
  std::uint64_t key(int cx, std::int64_t cz) const { return static_cast<std::uint64_t>(cz) * ncx_ + cx; }
  Range range(int cx, std::int64_t cz) const;

  double width_ = 0, cell_ = 0, cw_ = 0, zmin_ = 0;
  int ncx_ = 1;
  std::int64_t ncz_ = 1;
  bool sparse_ = false;
  std::vector<Index> items_;         // binned items, sorted by cell (stable)
  std::vector<Index> start_;         // dense: per cell c = row·ncx + column, then the end; sparse: per key
  std::vector<std::uint64_t> keys_;  // sparse only: occupied cell keys, ascending
  std::vector<std::pair<std::uint64_t, Index>> scratch_;  // sparse only: (key, position in items) to sort
};

inline CellGrid::Range CellGrid::range(int cx, std::int64_t cz) const {
  const std::uint64_t k = key(cx, cz);
  if (!sparse_) return {start_[k], start_[k + 1]};
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
  if (it == keys_.end() || *it != k) return {};
  const auto u = it - keys_.begin();
  return {start_[u], start_[u + 1]};
}

template <class F>
void CellGrid::for_each_pair(F&& f) const {
  // Half stencil: the same cell (later items), then the four forward neighbours.
  static constexpr int kStencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  auto visit = [&](Index b, Index e, const Range(&nb)[4]) {
    for (Index u = b; u < e; ++u) {
      const Index a = items_[u];
      for (Index v = u + 1; v < e; ++v) f(a, items_[v]);
      for (const Range& r : nb)
        for (Index v = r.begin; v < r.end; ++v) f(a, items_[v]);
    }
  };
  if (!sparse_) {
    // Row by row, column by column (the cell index order), neighbours found without dividing.
    for (std::int64_t cz = 0; cz < ncz_; ++cz) {
      const bool up = cz + 1 < ncz_;
      const std::size_t row = static_cast<std::size_t>(cz) * ncx_;
      for (int cx = 0; cx < ncx_; ++cx) {
        const Index b = start_[row + cx], e = start_[row + cx + 1];
        if (b == e) continue;
        const int left = cx == 0 ? ncx_ - 1 : cx - 1, right = cx + 1 == ncx_ ? 0 : cx + 1;
        auto dense = [&](std::size_t c) { return Range{start_[c], start_[c + 1]}; };
        const Range nb[4] = {dense(row + right), up ? dense(row + ncx_ + left) : Range{},
                             up ? dense(row + ncx_ + cx) : Range{}, up ? dense(row + ncx_ + right) : Range{}};
        visit(b, e, nb);
      }
    }
    return;
  }
  for (std::size_t c = 0; c < keys_.size(); ++c) {
    const Index b = start_[c], e = start_[c + 1];
    if (b == e) continue;
    const std::uint64_t k = keys_[c];
    const int cx = static_cast<int>(k % ncx_);
    const auto cz = static_cast<std::int64_t>(k / ncx_);
    Range nb[4];
    for (int s = 0; s < 4; ++s) {
      const std::int64_t nz = cz + kStencil[s][1];
      if (nz < ncz_) nb[s] = range((cx + kStencil[s][0] + ncx_) % ncx_, nz);
    }
    visit(b, e, nb);
  }
}

template <class F>
void CellGrid::for_each_near(double x, double z, double reach, F&& f) const {
  if (items_.empty()) return;
  const double lo = std::floor((z - reach - zmin_) / cell_), hi = std::floor((z + reach - zmin_) / cell_);
  if (!(hi >= 0) || !(lo < static_cast<double>(ncz_))) return;
  const std::int64_t cz_lo = lo > 0 ? static_cast<std::int64_t>(lo) : 0;
  const std::int64_t cz_hi = hi < static_cast<double>(ncz_ - 1) ? static_cast<std::int64_t>(hi) : ncz_ - 1;
  const int span_x = static_cast<int>(std::min<double>(ncx_, std::ceil(reach / cw_) * 2 + 1));
  const auto cx0 = static_cast<std::int64_t>(std::floor((x - reach) / cw_));
  for (std::int64_t cz = cz_lo; cz <= cz_hi; ++cz) {
    for (int k = 0; k < span_x; ++k) {
      const int cx = static_cast<int>(((cx0 + k) % ncx_ + ncx_) % ncx_);
      const Range r = range(cx, cz);
      for (Index v = r.begin; v < r.end; ++v) f(items_[v]);
    }
  }
}

}  // namespace vb::dem

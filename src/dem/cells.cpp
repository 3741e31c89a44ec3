#include "dem/cells.hpp"

#include <cmath>

namespace vb::dem {
namespace {
// Beyond these the cell index would not fit the 64-bit key; cells then only grow wider or hold far-apart
// particles, which the callers' distance tests sort out.
constexpr int kMaxColumns = 1 << 24;
constexpr std::int64_t kMaxRows = std::int64_t{1} << 38;
// The dense array is used while it holds at most this many cells per binned particle (plus a constant).
constexpr double kDenseCellsPerItem = 8;
constexpr double kDenseCellsExtra = 4096;

// floor(t) clamped to [0, hi]; NaN gives 0.
template <class I>
I clamp_index(double t, I hi) {
  if (!(t > 0)) return 0;
  return t < static_cast<double>(hi) ? static_cast<I>(t) : hi;
}
}  // namespace

void CellGrid::bin(const double* x, const double* z, const std::vector<Index>& items, double width,
                   double cell) {
  width_ = width;
  cell_ = cell;
  ncx_ = std::max(1, clamp_index<int>(std::floor(width / cell), kMaxColumns));
  cw_ = width / ncx_;  // ≥ cell
  zmin_ = INFINITY;
  double zmax = -INFINITY;
  for (const Index i : items) {
    zmin_ = std::min(zmin_, z[i]);
    zmax = std::max(zmax, z[i]);
  }
  if (items.empty()) zmin_ = zmax = 0;
  ncz_ = clamp_index<std::int64_t>(std::floor((zmax - zmin_) / cell), kMaxRows - 1) + 1;
  const double cells = static_cast<double>(ncx_) * static_cast<double>(ncz_);
  sparse_ = cells > kDenseCellsPerItem * static_cast<double>(items.size()) + kDenseCellsExtra;
  auto key_of = [&](Index i) {
    return key(clamp_index<int>(x[i] / cw_, ncx_ - 1),
               clamp_index<std::int64_t>((z[i] - zmin_) / cell_, ncz_ - 1));
  };
  items_.resize(items.size());
  if (!sparse_) {
    // Counting sort into the dense array (stable: a cell keeps the items' given order).
    keys_.clear();
    start_.assign(static_cast<std::size_t>(cells) + 1, 0);
    scratch_.resize(items.size());
    for (std::size_t u = 0; u < items.size(); ++u) {
      scratch_[u].first = key_of(items[u]);
      ++start_[scratch_[u].first];
    }
    // Inclusive prefix sums: start_[c] = end of cell c; filling from the back moves it to the beginning.
    for (std::size_t c = 1; c + 1 < start_.size(); ++c) start_[c] += start_[c - 1];
    for (std::size_t u = items.size(); u-- > 0;) items_[--start_[scratch_[u].first]] = items[u];
    start_.back() = static_cast<Index>(items.size());
    return;
  }
  // Only the occupied cells: sort (key, given position), then one range per distinct key.
  scratch_.resize(items.size());
  for (std::size_t u = 0; u < items.size(); ++u) scratch_[u] = {key_of(items[u]), static_cast<Index>(u)};
  std::sort(scratch_.begin(), scratch_.end());
  keys_.clear();
  start_.clear();
  for (std::size_t u = 0; u < scratch_.size(); ++u) {
    items_[u] = items[scratch_[u].second];
    if (keys_.empty() || keys_.back() != scratch_[u].first) {
      keys_.push_back(scratch_[u].first);
      start_.push_back(static_cast<Index>(u));
    }
  }
  start_.push_back(static_cast<Index>(scratch_.size()));
}

std::size_t CellGrid::bytes() const {
  return items_.capacity() * sizeof(Index) + start_.capacity() * sizeof(Index) +
         keys_.capacity() * sizeof(std::uint64_t) + scratch_.capacity() * sizeof(scratch_[0]);
}

}  // namespace vb::dem

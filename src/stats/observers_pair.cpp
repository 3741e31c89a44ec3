// The two-intruder observer: maps per separation bin, the gap between the pair, the right intruder's height.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/rng.hpp"
#include "stats/observers.hpp"
#include "stats/observers_detail.hpp"

namespace vb::stats {
// ---------------------------------------------------------------------------------------------------------------
PairFrame::PairFrame(const Config& c)
    : c_(c),
      maps_(static_cast<std::size_t>(c.slices) * c.bins, detail::plane(c), map_components(c)),
      height_(static_cast<std::size_t>(c.slices) * c.bins, 1),
      force_(static_cast<std::size_t>(c.slices + 1) * c.bins, 1),
      occupancy_(1, c.total_bins),
      fine_(1, c.fine_bins),
      gap_(static_cast<std::size_t>(c.slices + 1) * c.bins, 3),
      right_height_(static_cast<std::size_t>(c.slices) * c.bins, 1),
      sides_(static_cast<std::size_t>(c.slices + 1) * c.bins, 3),
      gap_k_(static_cast<std::size_t>(c.slices + 1) * c.bins, 3),
      gap_rows_(static_cast<std::size_t>(c.slices) * c.bins * c.nz),
      occ_(c.total_bins),
      fine_row_(c.fine_bins) {}

namespace {
// Hosts per pixel area between two intruders and just outside them (PairFrame's gap), and their horizontal
// kinetic energy ½ m v_x² per pixel area (J) in the same regions. With u the position measured rightwards
// from the left edge of the left outer region, wrapped to [0, W): outer left [0, g), between [g + D, 2g + D),
// outer right [2g + 2D, 3g + 2D), g = separation − D the gap width. Entries of `n` and `k`: between, outside,
// between − outside. false when the regions do not fit (g ≤ 0, or wider than the bed).
bool gap_densities(const dem::Sample& s, const Config& c, Index left, Index right, double sep, double n[3],
                   double k[3]) {
  const double dd = c.intruder_diameter, g = sep - dd, w = c.width;
  if (!(g > 0) || 3 * g + 2 * dd > w) return false;
  const double zc = 0.5 * (s.z[left] + s.z[right]), half_d = 0.5 * dd;
  const double u0 = s.x[left] - half_d - g;
  double between = 0, outside = 0, k_between = 0, k_outside = 0;
  const std::size_t hosts = s.x.size();
  for (std::size_t i = 0; i < hosts; ++i) {
    if (s.species[i] != 0 || !(std::fabs(s.z[i] - zc) < half_d)) continue;
    double u = s.x[i] - u0;
    u -= w * std::floor(u / w);
    const double kx = pixel_value(1, s.mass[i], s.vx[i], s.vz[i], 0);  // ½ m v_x², the table's K (J)
    if (u < g || (u >= 2 * g + 2 * dd && u < 3 * g + 2 * dd)) {
      outside += 1;
      k_outside += kx;
    } else if (u >= g + dd && u < 2 * g + dd) {
      between += 1;
      k_between += kx;
    }
  }
  const double pixels = g * dd / (c.pixel * c.pixel);  // pixel areas in one region
  n[0] = between / pixels;
  n[1] = outside / (2 * pixels);
  n[2] = n[0] - n[1];
  k[0] = k_between / pixels;
  k[1] = k_outside / (2 * pixels);
  k[2] = k[0] - k[1];
  return true;
}
}  // namespace

void PairFrame::observe(const dem::Sample& s) {
  detail::need_intruders(s, 2, "two-intruder");
  if (!has_right_height_) throw Error(std::string("the two-intruder statistics ") + kNoRightHeight);
  if (s.impulse_x.size() < 2)
    throw Error("the two-intruder observer needs the intruder impulse: switch on Effects::intruder_impulse");
  const PairGeometry g = pair_geometry(s.x[s.large[0]], s.x[s.large[1]], c_.width);
  const Index left = s.large[g.left];
  const double bw = c_.intruder_diameter;
  std::fill(occ_.begin(), occ_.end(), 0.0);
  occ_[std::min(c_.total_bins - 1, static_cast<int>(g.separation / bw))] = 1.0;
  occupancy_.add(0, occ_.data());
  std::fill(fine_row_.begin(), fine_row_.end(), 0.0);
  fine_row_[std::min(c_.fine_bins - 1, static_cast<int>(g.separation / c_.pixel))] = 1.0;
  fine_.add(0, fine_row_.data());
  const int bin = c_.bin_of(g.separation);
  if (bin < 0) return;  // beyond the mapped bins (stats.max_separation)
  const double x0 = s.x[left];
  check_map_components(maps_, "two-intruder", c_);
  overflow_ += fill_grid(s, c_, grid_, [&](double x) { return relative_column(x, x0, c_); });
  const std::size_t gr = group(s.slice, bin);
  maps_.add(gr, grid_.data());
  height_.add(gr, s.z[left]);
  right_height_.add(gr, s.z[s.large[g.right]]);
  // Towards the other intruder is +x from the left one, −x from the right one.
  const double scale = 1 / (c_.window() * c_.intruder_weight());
  const double f_left = s.impulse_x[g.left] * scale, f_right = -s.impulse_x[g.right] * scale;
  const double force = 0.5 * (f_left + f_right);
  const std::size_t gm = static_cast<std::size_t>(c_.slices) * c_.bins + bin;
  force_.add(gr, force);
  force_.add(gm, force);
  if (has_sides_) {
    const double sides[3] = {f_left, f_right, f_left - f_right};
    sides_.add(gr, sides);
    sides_.add(gm, sides);
  }
  double gap[3], gap_k[3];
  if (gap_densities(s, c_, left, s.large[g.right], g.separation, gap, gap_k)) {
    gap_.add(gr, gap);
    gap_.add(gm, gap);
    // Without the K gap (statistics of layout 6 or before, resumed): it stays absent rather than start now,
    // since a K gap from the resumed samples alone would not match the density gap's samples.
    if (has_gap_k_) {
      gap_k_.add(gr, gap_k);
      gap_k_.add(gm, gap_k);
      add_gap_rows(gr, 0.5 * (s.z[left] + s.z[s.large[g.right]]));
    }
  }
}

// Row r's share of the band zc ± D/2 (its overlap over D): the weight the reference's K̄₀ at row r has in
// the K gap's expectation. Rows off the grid get none (the band lies within it but where the intruders
// touch its top or floor).
void PairFrame::add_gap_rows(std::size_t group, double zc) {
  const double half_d = 0.5 * c_.intruder_diameter, lo = zc - half_d, hi = zc + half_d;
  const int r0 = std::max(0, grid_row(lo, c_)), r1 = std::min(c_.nz - 1, grid_row(hi, c_));
  for (int r = r0; r <= r1; ++r) {
    const double bottom = c_.z_lo + r * c_.pixel;
    const double overlap = std::min(hi, bottom + c_.pixel) - std::max(lo, bottom);
    if (overlap > 0) gap_rows_[group * c_.nz + r] += overlap / c_.intruder_diameter;
  }
}

void PairFrame::close_block(bool count) {
  for (BlockSums* b : {&maps_, &height_, &force_, &occupancy_, &fine_, &gap_}) b->close_block(count);
  if (has_right_height_) right_height_.close_block(count);
  if (has_sides_) sides_.close_block(count);
  if (has_gap_k_) {
    gap_k_.close_block(count);
    gap_rows_.close_block(count);
  }
}

void PairFrame::merge_closed(const PairFrame& o) {
  maps_.merge_closed(o.maps_);
  height_.merge_closed(o.height_);
  force_.merge_closed(o.force_);
  occupancy_.merge_closed(o.occupancy_);
  fine_.merge_closed(o.fine_);
  gap_.merge_closed(o.gap_);
  // The right height of the union only where both sides have it (it must cover the same samples as the
  // left's): the result is the same whatever the order.
  if (has_right_height_ && o.has_right_height_)
    right_height_.merge_closed(o.right_height_);
  else
    drop_right_height();
  // Both sides only where both have them; the mean force of one and the left one's of the other measure the
  // same quantity (mirror symmetry), so force() merges either way.
  if (has_sides_ && o.has_sides_)
    sides_.merge_closed(o.sides_);
  else
    drop_sides();
  // The K gap of the union only where both sides have it: it must cover the density gap's samples.
  if (has_gap_k_ && o.has_gap_k_) {
    gap_k_.merge_closed(o.gap_k_);
    gap_rows_.merge_closed(o.gap_rows_);
  } else
    drop_gap_k();
  overflow_ += o.overflow_;
}

void PairFrame::drop_block(std::int64_t b) {
  for (BlockSums* s : {&maps_, &height_, &force_, &occupancy_, &fine_, &gap_}) s->drop_block(b);
  if (has_right_height_) right_height_.drop_block(b);
  if (has_sides_) sides_.drop_block(b);
  if (has_gap_k_) {
    gap_k_.drop_block(b);
    gap_rows_.drop_block(b);
  }
}

void PairFrame::drop_right_height() {
  has_right_height_ = false;
  right_height_ = BlockSums(static_cast<std::size_t>(c_.slices) * c_.bins, 1);
}

void PairFrame::drop_sides() {
  has_sides_ = false;
  sides_ = BlockSums(static_cast<std::size_t>(c_.slices + 1) * c_.bins, 3);
}

void PairFrame::drop_gap_k() {
  has_gap_k_ = false;
  gap_k_ = BlockSums(static_cast<std::size_t>(c_.slices + 1) * c_.bins, 3);
  gap_rows_ = BlockTotals(static_cast<std::size_t>(c_.slices) * c_.bins * c_.nz);
}

void PairFrame::save(ByteWriter& w, std::uint32_t layout) const {
  for (const BlockSums* b : {&maps_, &height_, &force_, &occupancy_, &fine_}) b->save(w, layout);
  w.put(overflow_);
  gap_.save(w, layout);
  if (layout < 3) return;
  // Layout 3: whether the right height is there, then its sums (the last of the pair's bytes).
  w.put<std::uint8_t>(has_right_height_ ? 1 : 0);
  if (has_right_height_) right_height_.save(w, layout);
  if (layout < 5) return;
  // Layout 5: whether both intruders' forces are there, then their sums.
  w.put<std::uint8_t>(has_sides_ ? 1 : 0);
  if (has_sides_) sides_.save(w, layout);
  if (layout < 7) return;
  // Layout 7: whether the K gap is there, then its sums and its band's row weights.
  w.put<std::uint8_t>(has_gap_k_ ? 1 : 0);
  if (!has_gap_k_) return;
  gap_k_.save(w, layout);
  gap_rows_.save(w, layout);
}

void PairFrame::load(ByteReader& r, std::uint32_t layout) {
  for (BlockSums* b : {&maps_, &height_, &force_, &occupancy_, &fine_}) b->load(r, layout);
  overflow_ = r.get<double>();
  gap_.load(r, layout);
  const auto sb = static_cast<std::size_t>(c_.slices) * c_.bins;
  const std::uint8_t right = layout >= 3 ? r.get<std::uint8_t>() : 0;
  if (right > 1) r.fail("two-intruder statistics: a bad right-height flag");
  if (right == 1) {
    has_right_height_ = true;
    right_height_.load(r, layout);
    if (right_height_.groups() != sb || right_height_.entries() != 1)
      r.fail("two-intruder right-height accumulator does not match the grid and bins");
  } else {
    drop_right_height();
  }
  const std::uint8_t sides = layout >= 5 ? r.get<std::uint8_t>() : 0;
  if (sides > 1) r.fail("two-intruder statistics: a bad both-forces flag");
  if (sides == 1) {
    has_sides_ = true;
    sides_.load(r, layout);
    if (sides_.groups() != sb + c_.bins || sides_.entries() != 3)
      r.fail("two-intruder both-forces accumulator does not match the bins");
  } else {
    drop_sides();
  }
  const std::uint8_t gap_k = layout >= 7 ? r.get<std::uint8_t>() : 0;
  if (gap_k > 1) r.fail("two-intruder statistics: a bad K-gap flag");
  if (gap_k == 1) {
    has_gap_k_ = true;
    gap_k_.load(r, layout);
    if (gap_k_.groups() != sb + c_.bins || gap_k_.entries() != 3)
      r.fail("two-intruder K-gap accumulator does not match the bins");
    gap_rows_.load(r, sb * c_.nz, layout, "two-intruder K-gap rows");
  } else {
    drop_gap_k();
  }
  follow_loaded_components(maps_, c_);
  if (maps_.groups() != sb || maps_.entries() != detail::plane(c_) || !readable_map_components(maps_) ||
      force_.groups() != sb + c_.bins || occupancy_.entries() != static_cast<std::size_t>(c_.total_bins) ||
      fine_.entries() != static_cast<std::size_t>(c_.fine_bins) || gap_.groups() != sb + c_.bins ||
      gap_.entries() != 3)
    r.fail("two-intruder accumulators do not match the grid and bins");
}

// ---------------------------------------------------------------------------------------------------------------
Clusters::Clusters(const Config& c)
    : c_(c),
      scalars_(1, 2),
      sizes_(1, std::max(1, c.intruders)),
      height_(c.slices, 1),
      null_(1, kNullEntries),
      row_(std::max(1, c.intruders)) {}

}  // namespace vb::stats

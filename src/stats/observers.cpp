#include "stats/observers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/rng.hpp"

namespace vb::stats {
namespace {

std::size_t plane(const Config& c) {
  return static_cast<std::size_t>(c.nz) * c.nx;
}

void need_intruders(const dem::Sample& s, std::size_t n, const char* who) {
  if (s.large.size() < n)
    throw Error(std::string("the ") + who + " observer needs " + std::to_string(n) +
                " intruder(s) but the sample has " + std::to_string(s.large.size()));
}

}  // namespace

void check_map_components(const BlockSums& map, const char* who) {
  if (map.components() != map_components())
    throw Error(std::string("the ") + who + " maps hold " + std::to_string(map.components()) +
                " quantities per pixel, this vibrobed accumulates " + std::to_string(map_components()) +
                ": statistics of an earlier vibrobed cannot take more samples");
}

// ---------------------------------------------------------------------------------------------------------------
LabFrame::LabFrame(const Config& c)
    : c_(c),
      map_(c.slices, plane(c), map_components()),
      profile_(c.slices, c.nz, map_components()),
      row_(map_components() * static_cast<std::size_t>(c.nz)) {}

void LabFrame::observe(const dem::Sample& s) {
  check_map_components(map_, "lab-frame");
  overflow_ += fill_grid(s, c_, grid_, [&](double x) { return lab_column(x, c_); });
  map_.add(s.slice, grid_.data());
  const std::size_t p = plane(c_);
  const double inv_nx = 1.0 / c_.nx;
  for (std::size_t q = 0; q < map_components(); ++q)
    for (int r = 0; r < c_.nz; ++r) {
      double v = 0;
      for (int a = 0; a < c_.nx; ++a) v += grid_[q * p + static_cast<std::size_t>(r) * c_.nx + a];
      row_[q * c_.nz + r] = v * inv_nx;
    }
  profile_.add(s.slice, row_.data());
}

void LabFrame::close_block(bool count) {
  map_.close_block(count);
  profile_.close_block(count);
}

void LabFrame::merge_closed(const LabFrame& o) {
  map_.merge_closed(o.map_);
  profile_.merge_closed(o.profile_);
  overflow_ += o.overflow_;
}

void LabFrame::drop_block(std::int64_t b) {
  map_.drop_block(b);
  profile_.drop_block(b);
}

void LabFrame::save(ByteWriter& w, std::uint32_t layout) const {
  map_.save(w, layout);
  profile_.save(w, layout);
  w.put(overflow_);
}

void LabFrame::load(ByteReader& r, std::uint32_t layout) {
  map_.load(r, layout);
  profile_.load(r, layout);
  overflow_ = r.get<double>();
  if (map_.entries() != plane(c_) || map_.groups() != static_cast<std::size_t>(c_.slices) ||
      profile_.entries() != static_cast<std::size_t>(c_.nz) || !readable_map_components(map_) ||
      profile_.components() != map_.components())
    r.fail("lab-frame accumulators do not match the grid");
}

// ---------------------------------------------------------------------------------------------------------------
SingleFrame::SingleFrame(const Config& c)
    : c_(c),
      map_(c.slices, plane(c), map_components()),
      height_(c.slices, 1),
      ring_(c.slices + 1, 1),
      band_(c.slices + 1, static_cast<std::size_t>(c.nx)),
      ring_rows_(static_cast<std::size_t>(c.slices) * c.nz),
      band_rows_(static_cast<std::size_t>(c.slices) * c.nz),
      band_row_(static_cast<std::size_t>(c.nx)) {}

void SingleFrame::observe(const dem::Sample& s) {
  need_intruders(s, 1, "single-intruder");
  const Index ii = s.large[0];
  const double x0 = s.x[ii], z0 = s.z[ii];
  check_map_components(map_, "single-intruder");
  overflow_ += fill_grid(s, c_, grid_, [&](double x) { return relative_column(x, x0, c_); });
  map_.add(s.slice, grid_.data());
  height_.add(s.slice, z0);
  // The ring around the intruder's instantaneous centre: relative column a has its centre at (a − h)·px
  // exactly.
  const double rin = ring_inner(), rout = ring_outer();
  const int reach = static_cast<int>(std::ceil(rout / c_.pixel)) + 1;
  const int rc = grid_row(z0, c_);
  double hosts = 0;
  for (int r = std::max(0, rc - reach); r <= std::min(c_.nz - 1, rc + reach); ++r) {
    const double dz = c_.z_centre(r) - z0;
    // Each column once, also where the ring is wider than the bed.
    for (int da = std::max(-reach, -c_.half()); da <= std::min(reach, c_.nx - 1 - c_.half()); ++da) {
      const double dx = da * c_.pixel;
      const double d2 = dx * dx + dz * dz;
      if (d2 < rin * rin || d2 > rout * rout) continue;
      const int a = ((c_.half() + da) % c_.nx + c_.nx) % c_.nx;
      hosts += grid_[static_cast<std::size_t>(r) * c_.nx + a];
      ring_rows_[static_cast<std::size_t>(s.slice) * c_.nz + r] += 1.0;
    }
  }
  ring_.add(s.slice, hosts);
  ring_.add(c_.slices, hosts);
  // The band: rows whose centres lie within D/2 of the intruder's height (none if it is off the grid).
  const double half_d = 0.5 * c_.intruder_diameter;
  int r_lo = c_.nz, r_hi = -1;
  for (int r = std::max(0, grid_row(z0 - half_d, c_)); r <= std::min(c_.nz - 1, grid_row(z0 + half_d, c_));
       ++r)
    if (std::fabs(c_.z_centre(r) - z0) < half_d) {
      r_lo = std::min(r_lo, r);
      r_hi = std::max(r_hi, r);
    }
  if (r_hi < r_lo) return;
  const double inv_m = 1.0 / (r_hi - r_lo + 1);
  std::fill(band_row_.begin(), band_row_.end(), 0.0);
  for (int r = r_lo; r <= r_hi; ++r) {
    for (int a = 0; a < c_.nx; ++a) band_row_[a] += grid_[static_cast<std::size_t>(r) * c_.nx + a];
    band_rows_[static_cast<std::size_t>(s.slice) * c_.nz + r] += inv_m;
  }
  for (double& v : band_row_) v *= inv_m;
  band_.add(s.slice, band_row_.data());
  band_.add(c_.slices, band_row_.data());
}

void SingleFrame::close_block(bool count) {
  map_.close_block(count);
  height_.close_block(count);
  ring_.close_block(count);
  band_.close_block(count);
  ring_rows_.close_block(count);
  band_rows_.close_block(count);
}

void SingleFrame::merge_closed(const SingleFrame& o) {
  map_.merge_closed(o.map_);
  height_.merge_closed(o.height_);
  ring_.merge_closed(o.ring_);
  band_.merge_closed(o.band_);
  ring_rows_.merge_closed(o.ring_rows_);
  band_rows_.merge_closed(o.band_rows_);
  overflow_ += o.overflow_;
}

void SingleFrame::drop_block(std::int64_t b) {
  for (BlockSums* s : {&map_, &height_, &ring_, &band_}) s->drop_block(b);
  ring_rows_.drop_block(b);
  band_rows_.drop_block(b);
}

void SingleFrame::save(ByteWriter& w, std::uint32_t layout) const {
  map_.save(w, layout);
  height_.save(w, layout);
  ring_.save(w, layout);
  ring_rows_.save(w, layout);
  w.put(overflow_);
  band_.save(w, layout);
  band_rows_.save(w, layout);
}

void SingleFrame::load(ByteReader& r, std::uint32_t layout) {
  const std::size_t rows = static_cast<std::size_t>(c_.slices) * c_.nz;
  map_.load(r, layout);
  height_.load(r, layout);
  ring_.load(r, layout);
  ring_rows_.load(r, rows, layout, "ring rows");
  overflow_ = r.get<double>();
  band_.load(r, layout);
  band_rows_.load(r, rows, layout, "band rows");
  if (map_.entries() != plane(c_) || map_.groups() != static_cast<std::size_t>(c_.slices) ||
      !readable_map_components(map_) || ring_.groups() != static_cast<std::size_t>(c_.slices + 1) ||
      band_.groups() != static_cast<std::size_t>(c_.slices + 1) ||
      band_.entries() != static_cast<std::size_t>(c_.nx))
    r.fail("single-intruder accumulators do not match the grid");
}

// ---------------------------------------------------------------------------------------------------------------
PairFrame::PairFrame(const Config& c)
    : c_(c),
      maps_(static_cast<std::size_t>(c.slices) * c.bins, plane(c), map_components()),
      height_(static_cast<std::size_t>(c.slices) * c.bins, 1),
      force_(static_cast<std::size_t>(c.slices + 1) * c.bins, 1),
      occupancy_(1, c.total_bins),
      fine_(1, c.fine_bins),
      gap_(static_cast<std::size_t>(c.slices + 1) * c.bins, 3),
      right_height_(static_cast<std::size_t>(c.slices) * c.bins, 1),
      sides_(static_cast<std::size_t>(c.slices + 1) * c.bins, 3),
      occ_(c.total_bins),
      fine_row_(c.fine_bins) {}

namespace {
// Hosts per pixel area between two intruders and just outside them (PairFrame's gap). With u the position
// measured rightwards from the left edge of the left outer region, wrapped to [0, W): outer left [0, g),
// between [g + D, 2g + D), outer right [2g + 2D, 3g + 2D), g = separation − D the gap width.
// false when the regions do not fit (g ≤ 0, or wider than the bed).
bool gap_densities(const dem::Sample& s, const Config& c, Index left, Index right, double sep,
                   double out[3]) {
  const double dd = c.intruder_diameter, g = sep - dd, w = c.width;
  if (!(g > 0) || 3 * g + 2 * dd > w) return false;
  const double zc = 0.5 * (s.z[left] + s.z[right]), half_d = 0.5 * dd;
  const double u0 = s.x[left] - half_d - g;
  double between = 0, outside = 0;
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (s.species[i] != 0 || !(std::fabs(s.z[i] - zc) < half_d)) continue;
    double u = s.x[i] - u0;
    u -= w * std::floor(u / w);
    if (u < g || (u >= 2 * g + 2 * dd && u < 3 * g + 2 * dd))
      outside += 1;
    else if (u >= g + dd && u < 2 * g + dd)
      between += 1;
  }
  const double pixels = g * dd / (c.pixel * c.pixel);  // pixel areas in one region
  out[0] = between / pixels;
  out[1] = outside / (2 * pixels);
  out[2] = out[0] - out[1];
  return true;
}
}  // namespace

void PairFrame::observe(const dem::Sample& s) {
  need_intruders(s, 2, "two-intruder");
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
  check_map_components(maps_, "two-intruder");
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
  double gap[3];
  if (gap_densities(s, c_, left, s.large[g.right], g.separation, gap)) {
    gap_.add(gr, gap);
    gap_.add(static_cast<std::size_t>(c_.slices) * c_.bins + bin, gap);
  }
}

void PairFrame::close_block(bool count) {
  for (BlockSums* b : {&maps_, &height_, &force_, &occupancy_, &fine_, &gap_}) b->close_block(count);
  if (has_right_height_) right_height_.close_block(count);
  if (has_sides_) sides_.close_block(count);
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
  overflow_ += o.overflow_;
}

void PairFrame::drop_block(std::int64_t b) {
  for (BlockSums* s : {&maps_, &height_, &force_, &occupancy_, &fine_, &gap_}) s->drop_block(b);
  if (has_right_height_) right_height_.drop_block(b);
  if (has_sides_) sides_.drop_block(b);
}

void PairFrame::drop_right_height() {
  has_right_height_ = false;
  right_height_ = BlockSums(static_cast<std::size_t>(c_.slices) * c_.bins, 1);
}

void PairFrame::drop_sides() {
  has_sides_ = false;
  sides_ = BlockSums(static_cast<std::size_t>(c_.slices + 1) * c_.bins, 3);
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
  if (maps_.groups() != sb || maps_.entries() != plane(c_) || !readable_map_components(maps_) ||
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

namespace {
struct ClusterStats {
  double nn = 0;         // m, mean nearest-neighbour distance
  double largest = 0;    // largest cluster / N
  double clustered = 0;  // fraction of intruders in clusters of two or more
};
// Clusters of n intruders at (x, z) joined by centre distance < link (periodic in x): union–find into
// `parent`, cluster size per root into `size`.
ClusterStats cluster_stats(const double* x, const double* z, std::size_t n, double w, double link,
                           std::vector<int>& parent, std::vector<int>& size) {
  parent.resize(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  double nn_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      double dx = std::fabs(x[i] - x[j]);
      dx = std::min(dx, w - dx);
      const double dz = z[i] - z[j];
      const double d = std::sqrt(dx * dx + dz * dz);
      best = std::min(best, d);
      if (j > i && d < link) parent[root(static_cast<int>(i))] = root(static_cast<int>(j));
    }
    nn_sum += best;
  }
  size.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) ++size[root(static_cast<int>(i))];
  ClusterStats st;
  int largest = 0, in_clusters = 0;
  for (std::size_t i = 0; i < n; ++i) {
    largest = std::max(largest, size[i]);
    if (size[i] >= 2) in_clusters += size[i];
  }
  st.nn = nn_sum / n;
  st.largest = static_cast<double>(largest) / n;
  st.clustered = static_cast<double>(in_clusters) / n;
  return st;
}
}  // namespace

void Clusters::observe(const dem::Sample& s) {
  const std::size_t n = s.large.size();
  if (n < 2) throw Error("the cluster observer needs at least two intruders");
  if (n != sizes_.entries()) throw Error("the cluster observer was made for another number of intruders");
  const double w = c_.width, link = c_.intruder_diameter + c_.host_diameter;
  null_x_.resize(n);
  null_z_.resize(n);
  double z_sum = 0;
  Hasher seed;
  seed.value(s.step);
  for (std::size_t i = 0; i < n; ++i) {
    null_x_[i] = s.x[s.large[i]];
    null_z_[i] = s.z[s.large[i]];
    z_sum += null_z_[i];
    seed.value(null_x_[i]);
    seed.value(null_z_[i]);
  }
  const ClusterStats act = cluster_stats(null_x_.data(), null_z_.data(), n, w, link, parent_, size_);
  std::fill(row_.begin(), row_.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (size_[i] > 0) row_[size_[i] - 1] += static_cast<double>(size_[i]) / n;
  Rng rng(seed.digest());
  for (std::size_t i = 0; i < n; ++i) null_x_[i] = rng.uniform(0.0, w);
  const ClusterStats nul = cluster_stats(null_x_.data(), null_z_.data(), n, w, link, parent_, size_);
  const double sc[2] = {act.nn, act.largest};
  scalars_.add(0, sc);
  sizes_.add(0, row_.data());
  height_.add(s.slice, z_sum / n);
  double nv[kNullEntries];
  nv[kClustered] = act.clustered;
  nv[kClusteredNull] = nul.clustered;
  nv[kClusteredExcess] = act.clustered - nul.clustered;
  nv[kLargestNull] = nul.largest;
  nv[kLargestExcess] = act.largest - nul.largest;
  nv[kNnNull] = nul.nn;
  nv[kNnExcess] = act.nn - nul.nn;
  null_.add(0, nv);
  open_nn_ += act.nn;
  open_n_ += 1;
}

void Clusters::close_block(bool count) {
  for (BlockSums* b : {&scalars_, &sizes_, &height_, &null_}) b->close_block(count);
  if (open_n_ > 0) {
    if (series_.size() <= blocks_seen_) {
      series_.resize(blocks_seen_ + 1, 0.0);
      series_runs_.resize(blocks_seen_ + 1, 0.0);
    }
    series_[blocks_seen_] += open_nn_ / open_n_;
    series_runs_[blocks_seen_] += 1;
    ++blocks_seen_;
  }
  open_nn_ = open_n_ = 0;
}

void Clusters::merge_closed(const Clusters& o) {
  scalars_.merge_closed(o.scalars_);
  sizes_.merge_closed(o.sizes_);
  height_.merge_closed(o.height_);
  null_.merge_closed(o.null_);
  // Runs start together, so block i of each is the same stretch of time: the series is the ensemble mean.
  if (series_.size() < o.series_.size()) {
    series_.resize(o.series_.size(), 0.0);
    series_runs_.resize(o.series_.size(), 0.0);
  }
  for (std::size_t i = 0; i < o.series_.size(); ++i) {
    series_[i] += o.series_[i];
    series_runs_[i] += o.series_runs_[i];
  }
  blocks_seen_ = std::max(blocks_seen_, o.blocks_seen_);
}

void Clusters::drop_block(std::int64_t b) {
  for (BlockSums* s : {&scalars_, &sizes_, &height_, &null_}) s->drop_block(b);
}

void Clusters::save(ByteWriter& w, std::uint32_t layout) const {
  for (const BlockSums* b : {&scalars_, &sizes_, &height_}) b->save(w, layout);
  w.put_vec(series_);
  w.put_vec(series_runs_);
  w.put(open_nn_);
  w.put(open_n_);
  w.put<std::uint64_t>(blocks_seen_);
  null_.save(w, layout);
}

void Clusters::load(ByteReader& r, std::uint32_t layout) {
  for (BlockSums* b : {&scalars_, &sizes_, &height_}) b->load(r, layout);
  series_ = r.get_vec<double>();
  series_runs_ = r.get_vec<double>();
  open_nn_ = r.get<double>();
  open_n_ = r.get<double>();
  blocks_seen_ = r.get<std::uint64_t>();
  null_.load(r, layout);
  if (series_runs_.size() != series_.size() || blocks_seen_ > series_.size() ||
      null_.entries() != static_cast<std::size_t>(kNullEntries) ||
      sizes_.entries() != static_cast<std::size_t>(std::max(1, c_.intruders)))
    r.fail("cluster accumulators are inconsistent");
}

}  // namespace vb::stats

namespace vb::stats {

// ---------------------------------------------------------------------------------------------------------------
Mobility::Mobility(const Config& c)
    : c_(c),
      msd_(kLags, 1),
      last_x_(static_cast<std::size_t>(c.intruders), 0.0),
      unwrapped_(static_cast<std::size_t>(c.intruders), 0.0),
      ring_(static_cast<std::size_t>(kMaxLag + 1) * c.intruders, 0.0),
      ring_cycle_(static_cast<std::size_t>(kMaxLag + 1), -1) {}

void Mobility::observe(const dem::Sample& s, std::int64_t cycle) {
  if (merged_)
    throw Error(
        "the mobility statistics of a merged set cannot take more samples (its recent positions "
        "belong to no single run)");
  const std::size_t n = last_x_.size();
  need_intruders(s, n, "mobility");
  const double w = c_.width;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.x[s.large[i]];
    if (started_) {
      // Minimum image of the step: wrapping adds or removes one W.
      double dx = x - last_x_[i];
      dx -= w * std::round(dx / w);
      unwrapped_[i] += dx;
    } else {
      unwrapped_[i] = x;
    }
    last_x_[i] = x;
  }
  started_ = true;
  if (s.slice != 0) return;
  const std::size_t here = slot(cycle);
  for (int g = 0; g < kLags; ++g) {
    const std::int64_t then = cycle - lag(g);
    if (then < 0 || ring_cycle_[slot(then)] != then) continue;
    const double* old = &ring_[slot(then) * n];
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += (unwrapped_[i] - old[i]) * (unwrapped_[i] - old[i]);
    msd_.add(static_cast<std::size_t>(g), sum / static_cast<double>(n));
  }
  std::copy(unwrapped_.begin(), unwrapped_.end(), ring_.begin() + static_cast<std::ptrdiff_t>(here * n));
  ring_cycle_[here] = cycle;
}

void Mobility::close_block(bool count) {
  msd_.close_block(count);
}

void Mobility::merge_closed(const Mobility& o) {
  msd_.merge_closed(o.msd_);
  merged_ = true;
  started_ = false;
  std::fill(ring_cycle_.begin(), ring_cycle_.end(), -1);
}

void Mobility::drop_block(std::int64_t b) {
  msd_.drop_block(b);
}

void Mobility::save(ByteWriter& w) const {
  msd_.save(w, 4);
  w.put_vec(last_x_);
  w.put_vec(unwrapped_);
  w.put_vec(ring_);
  w.put_vec(ring_cycle_);
  w.put<std::uint8_t>(started_);
  w.put<std::uint8_t>(merged_);
}

void Mobility::load(ByteReader& r) {
  msd_.load(r, 4);
  last_x_ = r.get_vec<double>();
  unwrapped_ = r.get_vec<double>();
  ring_ = r.get_vec<double>();
  ring_cycle_ = r.get_vec<std::int64_t>();
  started_ = r.get<std::uint8_t>() != 0;
  merged_ = r.get<std::uint8_t>() != 0;
  const std::size_t n = static_cast<std::size_t>(c_.intruders);
  if (msd_.groups() != static_cast<std::size_t>(kLags) || last_x_.size() != n || unwrapped_.size() != n ||
      ring_cycle_.size() != static_cast<std::size_t>(kMaxLag + 1) || ring_.size() != ring_cycle_.size() * n)
    r.fail("mobility accumulators do not match the intruders");
}

// ---------------------------------------------------------------------------------------------------------------
PeriodCheck::PeriodCheck(const Config& c) : c_(c), com_(2 * static_cast<std::size_t>(c.slices), 1) {}

void PeriodCheck::observe(const dem::Sample& s, std::int64_t cycle) {
  double mz = 0, m = 0;
  for (std::size_t i = 0; i < s.z.size(); ++i) {
    mz += s.mass[i] * s.z[i];
    m += s.mass[i];
  }
  if (m <= 0) return;
  com_.add(static_cast<std::size_t>(cycle % 2) * c_.slices + s.slice, mz / m);
}

void PeriodCheck::load(ByteReader& r) {
  com_.load(r, 4);
  if (com_.groups() != 2 * static_cast<std::size_t>(c_.slices) || com_.entries() != 1)
    r.fail("period-check accumulators do not match the phase slices");
}

}  // namespace vb::stats

// The lab-frame and single-intruder observers (the pair: observers_pair.cpp; clusters, mobility and the
// period check: observers_clusters.cpp).
#include "stats/observers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/rng.hpp"
#include "stats/observers_detail.hpp"

namespace vb::stats {

void check_map_components(const BlockSums& map, const char* who, const Config& c) {
  if (map.components() != map_components(c))
    throw Error(std::string("the ") + who + " maps hold " + std::to_string(map.components()) +
                " quantities per pixel, this vibrobed accumulates " + std::to_string(map_components(c)) +
                ": statistics of an earlier vibrobed cannot take more samples");
}

// ---------------------------------------------------------------------------------------------------------------
LabFrame::LabFrame(const Config& c)
    : c_(c),
      map_(c.slices, detail::plane(c), map_components(c)),
      profile_(c.slices, c.nz, map_components(c)),
      row_(map_components(c) * static_cast<std::size_t>(c.nz)) {}

void LabFrame::observe(const dem::Sample& s) {
  check_map_components(map_, "lab-frame", c_);
  row_.resize(map_.components() * static_cast<std::size_t>(c_.nz));  // loaded maps may rotate
  overflow_ += fill_grid(s, c_, grid_, [&](double x) { return lab_column(x, c_); });
  map_.add(s.slice, grid_.data());
  const std::size_t p = detail::plane(c_);
  const double inv_nx = 1.0 / c_.nx;
  for (std::size_t q = 0; q < map_.components(); ++q)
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
  follow_loaded_components(map_, c_);
  if (map_.entries() != detail::plane(c_) || map_.groups() != static_cast<std::size_t>(c_.slices) ||
      profile_.entries() != static_cast<std::size_t>(c_.nz) || !readable_map_components(map_) ||
      profile_.components() != map_.components())
    r.fail("lab-frame accumulators do not match the grid");
}

// ---------------------------------------------------------------------------------------------------------------
SingleFrame::SingleFrame(const Config& c)
    : c_(c),
      map_(c.slices, detail::plane(c), map_components(c)),
      height_(c.slices, 1),
      ring_(c.slices + 1, 1),
      band_(c.slices + 1, static_cast<std::size_t>(c.nx)),
      ring_rows_(static_cast<std::size_t>(c.slices) * c.nz),
      band_rows_(static_cast<std::size_t>(c.slices) * c.nz),
      band_row_(static_cast<std::size_t>(c.nx)) {}

void SingleFrame::observe(const dem::Sample& s) {
  detail::need_intruders(s, 1, "single-intruder");
  const Index ii = s.large[0];
  const double x0 = s.x[ii], z0 = s.z[ii];
  check_map_components(map_, "single-intruder", c_);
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
  follow_loaded_components(map_, c_);
  if (map_.entries() != detail::plane(c_) || map_.groups() != static_cast<std::size_t>(c_.slices) ||
      !readable_map_components(map_) || ring_.groups() != static_cast<std::size_t>(c_.slices + 1) ||
      band_.groups() != static_cast<std::size_t>(c_.slices + 1) ||
      band_.entries() != static_cast<std::size_t>(c_.nx))
    r.fail("single-intruder accumulators do not match the grid");
}

}  // namespace vb::stats

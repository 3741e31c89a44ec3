// The many-intruder observers: clusters, the intruders' mobility, and the period check.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/rng.hpp"
#include "stats/observers.hpp"
#include "stats/observers_detail.hpp"

namespace vb::stats {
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
  detail::need_intruders(s, n, "mobility");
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

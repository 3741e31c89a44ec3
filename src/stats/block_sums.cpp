#include "stats/block_sums.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace vb::stats {

BlockSums::BlockSums(std::size_t groups, std::size_t entries, std::size_t components)
    : groups_(groups), entries_(entries), components_(components) {
  if (components_ < 1 || components_ > kMaxComponents)
    throw InternalError("BlockSums: one to four components");
  const std::size_t n = groups_ * components_ * entries_;
  for (auto* v : {&open_v_, &tot_v_, &sq_v_, &bvv_, &bvw_}) v->assign(n, 0.0);
  bcross_.assign(components_ >= 2 ? groups_ * entries_ : 0, 0.0);
  for (auto* v : {&open_w_, &tot_w_, &bww_, &nonempty_}) v->assign(groups_, 0.0);
  keep_blocks_ = n <= kKeepBlocksMax;
}

void BlockSums::add(std::size_t g, const double* values) {
  const std::size_t n = components_ * entries_;
  double* __restrict ov = open_v_.data() + g * n;
  double* __restrict sq = sq_v_.data() + g * n;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = values[i];
    ov[i] += v;
    sq[i] += v * v;
  }
  open_w_[g] += 1.0;
  ++open_samples_;
}

void BlockSums::close_block(bool count) {
  if (open_samples_ == 0 && !count) return;
  if (keep_blocks_) {
    block_v_.insert(block_v_.end(), open_v_.begin(), open_v_.end());
    block_w_.insert(block_w_.end(), open_w_.begin(), open_w_.end());
  }
  const std::size_t n = components_ * entries_;
  for (std::size_t g = 0; g < groups_; ++g) {
    const double w = open_w_[g];
    if (w == 0) continue;  // V_b = W_b = 0: the block adds nothing to this group's sums
    double* ov = open_v_.data() + g * n;
    double* tv = tot_v_.data() + g * n;
    double* vv = bvv_.data() + g * n;
    double* vw = bvw_.data() + g * n;
    for (std::size_t i = 0; i < n; ++i) {
      tv[i] += ov[i];
      vv[i] += ov[i] * ov[i];
      vw[i] += ov[i] * w;
    }
    if (components_ >= 2) {
      double* cr = bcross_.data() + g * entries_;
      for (std::size_t e = 0; e < entries_; ++e) cr[e] += ov[e] * ov[entries_ + e];
    }
    for (std::size_t i = 0; i < n; ++i) ov[i] = 0;
    tot_w_[g] += w;
    bww_[g] += w * w;
    nonempty_[g] += 1;
    open_w_[g] = 0;
  }
  ++blocks_;
  open_samples_ = 0;
}

void BlockSums::merge_closed(const BlockSums& o) {
  if (o.groups_ == groups_ && o.entries_ == entries_ && o.components_ != components_)
    throw Error("statistics with " + std::to_string(components_) + " and " + std::to_string(o.components_) +
                " quantities per entry cannot be merged: one set was written by an earlier vibrobed (before "
                "the maps' K_z, statistics layout 6); merge runs made by one version");
  if (o.groups_ != groups_ || o.entries_ != entries_ || o.components_ != components_)
    throw Error("statistics of different shapes cannot be merged (grid, bins or observers differ)");
  if (o.open_samples_ > 0 || open_samples_ > 0)
    throw InternalError("BlockSums::merge_closed: close the open blocks first");
  auto add = [](std::vector<double>& a, const std::vector<double>& b) {
    for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
  };
  add(tot_v_, o.tot_v_);
  add(sq_v_, o.sq_v_);
  add(bvv_, o.bvv_);
  add(bvw_, o.bvw_);
  add(bcross_, o.bcross_);
  add(tot_w_, o.tot_w_);
  add(bww_, o.bww_);
  add(nonempty_, o.nonempty_);
  blocks_ += o.blocks_;
  if (keep_blocks_ && o.keep_blocks_) {
    block_v_.insert(block_v_.end(), o.block_v_.begin(), o.block_v_.end());
    block_w_.insert(block_w_.end(), o.block_w_.begin(), o.block_w_.end());
  } else {
    keep_blocks_ = false;
    block_v_.clear();
    block_w_.clear();
  }
  stale_ = stale_ || o.stale_;
}

std::vector<double> BlockSums::block_means(std::size_t g0, std::size_t stride, std::size_t count,
                                           std::size_t e, std::size_t c) const {
  if (!keep_blocks_) return {};
  const std::size_t n = components_ * entries_, vals = groups_ * n;
  std::vector<double> out;
  for (std::int64_t b = 0; b < blocks_; ++b) {
    double v = 0, w = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t g = g0 + k * stride;
      v += block_v_[static_cast<std::size_t>(b) * vals + g * n + c * entries_ + e];
      w += block_w_[static_cast<std::size_t>(b) * groups_ + g];
    }
    out.push_back(w > 0 ? v / w : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

void BlockSums::drop_block(std::int64_t b) {
  if (open_samples_ > 0) throw InternalError("BlockSums::drop_block: close the open block first");
  if (b < 0 || b >= blocks_) throw InternalError("BlockSums::drop_block: no such block");
  if (!keep_blocks_) {
    stale_ = true;
    return;
  }
  const std::size_t n = components_ * entries_, vals = groups_ * n;
  const double* vb = block_v_.data() + static_cast<std::size_t>(b) * vals;
  const double* wb = block_w_.data() + static_cast<std::size_t>(b) * groups_;
  for (std::size_t g = 0; g < groups_; ++g) {
    const double w = wb[g];
    if (w == 0) continue;
    for (std::size_t i = g * n; i < (g + 1) * n; ++i) {
      tot_v_[i] -= vb[i];
      bvv_[i] -= vb[i] * vb[i];
      bvw_[i] -= vb[i] * w;
    }
    if (components_ >= 2)
      for (std::size_t e = 0; e < entries_; ++e)
        bcross_[g * entries_ + e] -= vb[g * n + e] * vb[g * n + entries_ + e];
    tot_w_[g] -= w;
    bww_[g] -= w * w;
    nonempty_[g] -= 1;
  }
  block_v_.erase(block_v_.begin() + static_cast<std::ptrdiff_t>(b * vals),
                 block_v_.begin() + static_cast<std::ptrdiff_t>((b + 1) * vals));
  block_w_.erase(block_w_.begin() + static_cast<std::ptrdiff_t>(b * groups_),
                 block_w_.begin() + static_cast<std::ptrdiff_t>((b + 1) * groups_));
  --blocks_;
}

double BlockSums::total_weight() const {
  double w = 0;
  for (std::size_t g = 0; g < groups_; ++g) w += weight(g);
  return w;
}

Estimate BlockSums::estimate(std::size_t g, std::size_t e, std::size_t c) const {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t i = index(g, e, c);
  const double ow = open_w_[g], ov = open_v_[i];
  const double W = tot_w_[g] + ow;
  const double V = tot_v_[i] + ov;
  if (stale_) return {nan, nan, 0, W};
  Estimate r;
  r.samples = W;
  if (W == 0) return {nan, nan, 0, 0};
  r.mean = V / W;
  const auto B = static_cast<double>(blocks_with_open());
  if (B < 2 || blocks_with_samples(g) < 2) {
    r.error = nan;
    r.n_effective = 0;
    return r;
  }
  const double vv = bvv_[i] + ov * ov, vw = bvw_[i] + ov * ow, ww = bww_[g] + ow * ow;
  const double ss = std::max(0.0, vv - 2.0 * r.mean * vw + r.mean * r.mean * ww);
  const double var = B / (B - 1) * ss / (W * W);
  r.error = std::sqrt(var);
  const double s2 = W > 1 ? std::max(0.0, (sq_v_[i] - V * V / W) / (W - 1)) : 0.0;
  r.n_effective = var > 0 ? s2 / var : W;
  return r;
}

double BlockSums::covariance(std::size_t g, std::size_t e) const {
  if (components_ < 2) return 0;
  const std::size_t i0 = index(g, e, 0), i1 = index(g, e, 1);
  const double ow = open_w_[g];
  const double W = tot_w_[g] + ow;
  const auto B = static_cast<double>(blocks_with_open());
  if (W == 0 || B < 2 || blocks_with_samples(g) < 2) return std::numeric_limits<double>::quiet_NaN();
  const double o0 = open_v_[i0], o1 = open_v_[i1];
  const double r0 = (tot_v_[i0] + o0) / W, r1 = (tot_v_[i1] + o1) / W;
  const double cross = bcross_[g * entries_ + e] + o0 * o1;
  const double vw0 = bvw_[i0] + o0 * ow, vw1 = bvw_[i1] + o1 * ow, ww = bww_[g] + ow * ow;
  // Σ_b (V_b − R W_b)(V'_b − R' W_b)
  const double s = cross - r1 * vw0 - r0 * vw1 + r0 * r1 * ww;
  return B / (B - 1) * s / (W * W);
}

void BlockSums::save(ByteWriter& w, std::uint32_t layout) const {
  w.put<std::uint64_t>(groups_);
  w.put<std::uint64_t>(entries_);
  w.put<std::uint64_t>(components_);
  w.put(blocks_);
  w.put(open_samples_);
  for (const auto* v :
       {&open_v_, &tot_v_, &sq_v_, &bvv_, &bvw_, &bcross_, &open_w_, &tot_w_, &bww_, &nonempty_})
    w.put_vec(*v);
  if (layout < 4) return;
  // Layout 4: the kept blocks.
  w.put<std::uint8_t>(keep_blocks_ ? 1 : 0);
  if (keep_blocks_) {
    w.put_vec(block_v_);
    w.put_vec(block_w_);
  }
}

void BlockSums::load(ByteReader& r, std::uint32_t layout) {
  groups_ = r.get<std::uint64_t>();
  entries_ = r.get<std::uint64_t>();
  components_ = r.get<std::uint64_t>();
  blocks_ = r.get<std::int64_t>();
  open_samples_ = r.get<std::int64_t>();
  if (components_ < 1 || components_ > kMaxComponents || groups_ > (1u << 24) || entries_ > (1u << 26))
    r.fail("implausible accumulator shape");
  const std::size_t n = groups_ * components_ * entries_;
  for (auto* v : {&open_v_, &tot_v_, &sq_v_, &bvv_, &bvw_}) {
    *v = r.get_vec<double>();
    if (v->size() != n) r.fail("accumulator array of the wrong length");
  }
  bcross_ = r.get_vec<double>();
  if (bcross_.size() != (components_ >= 2 ? groups_ * entries_ : 0))
    r.fail("accumulator array of the wrong length");
  for (auto* v : {&open_w_, &tot_w_, &bww_, &nonempty_}) {
    *v = r.get_vec<double>();
    if (v->size() != groups_) r.fail("accumulator weights of the wrong length");
  }
  stale_ = false;
  keep_blocks_ = false;
  block_v_.clear();
  block_w_.clear();
  if (layout < 4) return;
  const auto keep = r.get<std::uint8_t>();
  if (keep > 1) r.fail("a bad kept-blocks flag");
  if (keep == 0) return;
  keep_blocks_ = true;
  block_v_ = r.get_vec<double>();
  block_w_ = r.get_vec<double>();
  if (block_v_.size() != static_cast<std::size_t>(blocks_) * n ||
      block_w_.size() != static_cast<std::size_t>(blocks_) * groups_)
    r.fail("kept blocks that do not match the block count");
}

void BlockTotals::close_block(bool count) {
  if (!count) return;
  if (keep_blocks_)
    for (std::size_t i = 0; i < total_.size(); ++i) blocks_.push_back(total_[i] - at_close_[i]);
  at_close_ = total_;
}

void BlockTotals::merge_closed(const BlockTotals& o) {
  for (std::size_t i = 0; i < total_.size(); ++i) total_[i] += o.total_[i];
  at_close_ = total_;
  if (keep_blocks_ && o.keep_blocks_) {
    blocks_.insert(blocks_.end(), o.blocks_.begin(), o.blocks_.end());
  } else {
    keep_blocks_ = false;
    blocks_.clear();
  }
}

void BlockTotals::drop_block(std::int64_t b) {
  // Without kept blocks the totals stay: they are weights the estimates are formed with, not estimates.
  if (!keep_blocks_) return;
  const std::size_t n = total_.size();
  if (b < 0 || static_cast<std::size_t>(b + 1) * n > blocks_.size())
    throw InternalError("BlockTotals::drop_block: no such block");
  for (std::size_t i = 0; i < n; ++i) total_[i] -= blocks_[static_cast<std::size_t>(b) * n + i];
  at_close_ = total_;
  blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(b * n),
                blocks_.begin() + static_cast<std::ptrdiff_t>((b + 1) * n));
}

void BlockTotals::save(ByteWriter& w, std::uint32_t layout) const {
  w.put_vec(total_);
  if (layout < 4) return;
  w.put_vec(at_close_);
  w.put<std::uint8_t>(keep_blocks_ ? 1 : 0);
  if (keep_blocks_) w.put_vec(blocks_);
}

void BlockTotals::load(ByteReader& r, std::size_t n, std::uint32_t layout, const char* what) {
  total_ = r.get_vec<double>();
  if (total_.size() != n) r.fail(std::string(what) + " of the wrong length");
  blocks_.clear();
  if (layout < 4) {
    at_close_ = total_;
    keep_blocks_ = false;
    return;
  }
  at_close_ = r.get_vec<double>();
  const auto keep = r.get<std::uint8_t>();
  if (at_close_.size() != n || keep > 1) r.fail(std::string(what) + ": inconsistent block bookkeeping");
  keep_blocks_ = keep == 1;
  if (keep_blocks_) blocks_ = r.get_vec<double>();
  if (n > 0 && blocks_.size() % n != 0) r.fail(std::string(what) + ": kept blocks of the wrong length");
}

}  // namespace vb::stats

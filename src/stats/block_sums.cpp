#include "stats/block_sums.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace vb::stats {

BlockSums::BlockSums(std::size_t groups, std::size_t entries, std::size_t components)
    : groups_(groups), entries_(entries), components_(components) {
  if (components_ < 1 || components_ > 2) throw Error("BlockSums: one or two components");
  const std::size_t n = groups_ * components_ * entries_;
  for (auto* v : {&open_v_, &tot_v_, &sq_v_, &bvv_, &bvw_}) v->assign(n, 0.0);
  bcross_.assign(components_ == 2 ? groups_ * entries_ : 0, 0.0);
  for (auto* v : {&open_w_, &tot_w_, &bww_, &nonempty_}) v->assign(groups_, 0.0);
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
    if (components_ == 2) {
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
  if (o.groups_ != groups_ || o.entries_ != entries_ || o.components_ != components_)
    throw Error("statistics of different shapes cannot be merged (grid, bins or observers differ)");
  if (o.open_samples_ > 0 || open_samples_ > 0)
    throw Error("BlockSums::merge_closed: close the open blocks first");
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

void BlockSums::save(ByteWriter& w) const {
  w.put<std::uint64_t>(groups_);
  w.put<std::uint64_t>(entries_);
  w.put<std::uint64_t>(components_);
  w.put(blocks_);
  w.put(open_samples_);
  for (const auto* v :
       {&open_v_, &tot_v_, &sq_v_, &bvv_, &bvw_, &bcross_, &open_w_, &tot_w_, &bww_, &nonempty_})
    w.put_vec(*v);
}

void BlockSums::load(ByteReader& r) {
  groups_ = r.get<std::uint64_t>();
  entries_ = r.get<std::uint64_t>();
  components_ = r.get<std::uint64_t>();
  blocks_ = r.get<std::int64_t>();
  open_samples_ = r.get<std::int64_t>();
  if (components_ < 1 || components_ > 2 || groups_ > (1u << 24) || entries_ > (1u << 26))
    r.fail("implausible accumulator shape");
  const std::size_t n = groups_ * components_ * entries_;
  for (auto* v : {&open_v_, &tot_v_, &sq_v_, &bvv_, &bvw_}) {
    *v = r.get_vec<double>();
    if (v->size() != n) r.fail("accumulator array of the wrong length");
  }
  bcross_ = r.get_vec<double>();
  if (bcross_.size() != (components_ == 2 ? groups_ * entries_ : 0))
    r.fail("accumulator array of the wrong length");
  for (auto* v : {&open_w_, &tot_w_, &bww_, &nonempty_}) {
    *v = r.get_vec<double>();
    if (v->size() != groups_) r.fail("accumulator weights of the wrong length");
  }
}

}  // namespace vb::stats

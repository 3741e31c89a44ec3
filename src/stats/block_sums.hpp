#pragma once
// BlockSums: many means at once, each with a standard error from block averages over cycles, in a form that
// is serialisable and mergeable.
//
// Entries are organised as groups × components × entries: a group is one weight (e.g. one phase slice, or one
// slice and separation bin: every entry of a group sees the same samples), a component is one quantity (e.g.
// host count and kinetic energy of the same pixel). Every sample adds weight 1 to one group and its values to
// that group's entries. The mean of an entry is the ratio estimator R = V / W, V = Σ v, W = Σ w over all
// samples.
//
// Errors (cluster sampling; Cochran, Sampling Techniques, §6): the samples are cut into blocks of consecutive
// cycles (docs/ARCHITECTURE.md, "Statistics"), b = 1 … B, with block sums V_b and W_b. Blocks longer than the
// correlation time are independent draws, and
//     var(R) = B / (B − 1) · Σ_b (V_b − R W_b)² / W²,
// which holds for equal block weights (the plain block-average error) and for weights that vary from block to
// block, as the time spent in a separation bin does (a block without a sample of the group contributes V_b =
// W_b = 0 but still counts in B). Only Σ V_b², Σ V_b W_b and Σ W_b² are needed, so blocks are not stored; the
// covariance of two components follows in the same way from Σ V_b V'_b. The effective number of independent
// samples is s² / var(R), s² the variance of single samples (which needs Σ v²).
//
// Merging adds the sums: the blocks of both runs together, as one accumulator fed both with a block boundary
// between them. Sums of doubles agree with that to rounding, not bit for bit (floating-point addition is not
// associative); checkpoints store every sum exactly, so a resumed run continues bit for bit.
//
// Blocks kept (issue 23): an accumulator of at most kKeepBlocksMax values also keeps every block's V_b and
// W_b, so that a block can be left out (drop_block) and any quantity derived from many entries, slices or
// runs gets its error from its own spread over blocks (the jackknife, analysis.hpp) with every covariance
// carried. The large maps (the two-intruder maps: slices × bins × pixels × 2) keep none; leaving a block out
// of them makes their estimates NaN (stale), so nothing derived from them claims a jackknife error. Merging
// concatenates the kept blocks (merging with an accumulator that keeps none keeps none).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/bytes.hpp"

namespace vb::stats {

struct Estimate {
  double mean = 0;
  double error = 0;        // standard error of the mean (NaN unless samples fell into two blocks or more)
  double n_effective = 0;  // independent samples the error corresponds to
  double samples = 0;      // samples behind the mean (the group's weight)
};

class BlockSums {
 public:
  // Components per entry: a pixel's host count, K_x and K_z (quantities.hpp), with room for one more. The
  // covariance is kept for components 0 and 1 only (the EOS pressure's n and K).
  static constexpr std::size_t kMaxComponents = 4;
  static constexpr std::size_t kKeepBlocksMax = std::size_t{1}
                                                << 18;  // values (groups × components × entries)

  BlockSums() = default;
  BlockSums(std::size_t groups, std::size_t entries, std::size_t components = 1);

  std::size_t groups() const { return groups_; }
  std::size_t entries() const { return entries_; }
  std::size_t components() const { return components_; }

  // One sample of group g with values[c · entries + e] for component c, entry e.
  void add(std::size_t g, const double* values);
  // One sample of a group with one entry and one component.
  void add(std::size_t g, double value) { add(g, &value); }

  // Ends the open block. `count`: the block counts in B even if this accumulator saw none of its samples
  // (the owner counts blocks for all its accumulators alike).
  void close_block(bool count);
  bool open() const { return open_samples_ > 0; }
  std::int64_t blocks() const { return blocks_; }

  // Adds the closed blocks of `o` (which must have the same shape and no open block). Throws vb::Error on a
  // shape mismatch.
  void merge_closed(const BlockSums& o);

  // Whether every closed block's sums are kept (small accumulators written by layout 4 or later).
  bool keeps_blocks() const { return keep_blocks_; }
  // Takes closed block b out of every sum, as if its samples had never been added (needs no open block). An
  // accumulator that keeps no blocks turns stale instead: its estimates are NaN from then on. Σ v² (for
  // n_effective only) keeps the block.
  void drop_block(std::int64_t b);
  bool stale() const { return stale_; }
  // The series of block means of entry e, component c, pooled over groups g0, g0 + stride, … (count of them):
  // per kept block Σ_g V_b / Σ_g W_b (NaN for a block without samples of them). Empty without kept blocks.
  std::vector<double> block_means(std::size_t g0, std::size_t stride, std::size_t count, std::size_t e,
                                  std::size_t c = 0) const;
  // Closed block b's V_b of entry e, component c in group g, and its W_b (only where keeps_blocks()): for an
  // error of a quantity whose denominator moves from block to block with V_b (the band's reference).
  double block_sum(std::int64_t b, std::size_t g, std::size_t e, std::size_t c = 0) const {
    return block_v_[static_cast<std::size_t>(b) * groups_ * components_ * entries_ + index(g, e, c)];
  }
  double block_weight(std::int64_t b, std::size_t g) const {
    return block_w_[static_cast<std::size_t>(b) * groups_ + g];
  }

  // Mean, error, effective samples of entry e of component c in group g. The open block, if any, counts as a
  // block.
  Estimate estimate(std::size_t g, std::size_t e, std::size_t c = 0) const;
  // Covariance of the means of components 0 and 1 of entry e in group g (0 for one component; the others'
  // cross sums are not kept).
  double covariance(std::size_t g, std::size_t e) const;
  double weight(std::size_t g) const { return tot_w_[g] + open_w_[g]; }
  // Blocks (the open one included) in which group g had samples.
  double blocks_with_samples(std::size_t g) const { return nonempty_[g] + (open_w_[g] > 0 ? 1 : 0); }
  double total_weight() const;
  // Σ v over all samples of entry e, component c, group g.
  double sum(std::size_t g, std::size_t e, std::size_t c = 0) const {
    const std::size_t i = index(g, e, c);
    return tot_v_[i] + open_v_[i];
  }

  // `layout`: the statistics layout (StatsSet) to write or that the bytes were written in; before 4 no
  // blocks were kept (older layouts are written only to test that they still load).
  void save(ByteWriter& w, std::uint32_t layout = 4) const;
  void load(ByteReader& r, std::uint32_t layout);

 private:
  std::size_t index(std::size_t g, std::size_t e, std::size_t c) const {
    return (g * components_ + c) * entries_ + e;
  }
  std::int64_t blocks_with_open() const { return blocks_ + (open_samples_ > 0 ? 1 : 0); }

  std::size_t groups_ = 0, entries_ = 0, components_ = 1;
  std::int64_t blocks_ = 0;
  std::int64_t open_samples_ = 0;
  // per value (groups × components × entries)
  std::vector<double> open_v_;  // V of the open block
  std::vector<double> tot_v_;   // Σ_b V_b over closed blocks
  std::vector<double> sq_v_;    // Σ v² over every sample (open block included)
  std::vector<double> bvv_;     // Σ_b V_b²
  std::vector<double> bvw_;     // Σ_b V_b W_b
  // per group × entry, with two components: Σ_b V_b V'_b
  std::vector<double> bcross_;
  // per group; nonempty_: closed blocks with W_b > 0 (a group seen in one block only has no error estimate)
  std::vector<double> open_w_, tot_w_, bww_, nonempty_;
  // Kept blocks: V_b per value ([b][value]) and W_b per group ([b][group]), one row per closed block.
  bool keep_blocks_ = false, stale_ = false;
  std::vector<double> block_v_, block_w_;
};

// Plain totals over samples (how often each row was in the band, say) kept per block like BlockSums, so that
// leaving a block out changes them too. The owner adds to total(); each closed block records what it added.
class BlockTotals {
 public:
  BlockTotals() = default;
  explicit BlockTotals(std::size_t n) : total_(n, 0.0), at_close_(n, 0.0) {}
  double& operator[](std::size_t i) { return total_[i]; }
  const std::vector<double>& total() const { return total_; }
  void close_block(bool count);
  void merge_closed(const BlockTotals& o);
  void drop_block(std::int64_t b);
  // The kept blocks (none before layout 4, or after a merge with totals that keep none): block b's share of
  // i.
  std::size_t kept_blocks() const { return total_.empty() ? 0 : blocks_.size() / total_.size(); }
  double block(std::size_t b, std::size_t i) const { return blocks_[b * total_.size() + i]; }
  // Before layout 4 only the totals were written: no blocks are kept then.
  void save(ByteWriter& w, std::uint32_t layout = 4) const;
  void load(ByteReader& r, std::size_t n, std::uint32_t layout, const char* what);

 private:
  std::vector<double> total_, at_close_, blocks_;  // blocks_: [b][i]
  bool keep_blocks_ = true;
};

}  // namespace vb::stats

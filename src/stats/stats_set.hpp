#pragma once
// StatsSet: the observers of one run (or of several merged runs), the conservation ledger beside them, and
// the block bookkeeping they share. The runner feeds it one Sample per phase slice while measuring; it is
// saved in the checkpoint section "stats" (a resumed run continues it bit for bit) and merged across
// replicas.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/bytes.hpp"
#include "dem/sample.hpp"
#include "stats/config.hpp"
#include "stats/observers.hpp"

namespace vb::stats {

// Momentum and energy balance (PHYSICS.md §5.2, §5.3), from the World's ledger.
struct Balance {
  std::vector<double>
      cycle_floor_force;     // N, mean vertical floor force of each measured cycle (runs concatenated)
  double weight = 0;         // N, weight of the grains of one run
  double injected = 0;       // J, work of the floor
  double dissipated = 0;     // J, in contacts
  double energy_change = 0;  // J, change of mechanical energy
  double seconds = 0;        // s measured

  void merge(const Balance& o);
  void save(ByteWriter& w) const;
  void load(ByteReader& r);
};

class StatsSet {
 public:
  explicit StatsSet(const Config& c);

  const Config& config() const { return c_; }
  // The world must log the intruder impulse (dem::Effects::intruder_impulse) for the two-intruder force.
  bool needs_impulse() const { return c_.obs.pair; }

  // One slice sample taken in measured cycle `cycle` (0 = the first measured cycle; a sample at slice 0
  // closes the cycle that began at the previous slice 0 and belongs to it). Blocks are `block_cycles` cycles
  // long.
  void observe(const dem::Sample& s, std::int64_t cycle);
  // Ends the open block (analysis works on a sealed copy; merge seals both sides).
  void close_block();
  // Adds the statistics of `o` (its blocks and its ledger). Throws vb::Error naming the first difference of
  // the configurations when they cannot be merged.
  void merge(const StatsSet& o);

  // The current layout, or an older one (2 …) to test that those still load.
  void save(ByteWriter& w) const;
  void save(ByteWriter& w, std::uint32_t layout) const;
  static StatsSet load(ByteReader& r);
  // Empty when these statistics can take more samples (a resume); else why not: loaded from an older layout
  // that lacks an accumulator the observers now keep (the two-intruder right height, before layout 3), or a
  // merged set whose intruder mobility has no single run's recent positions. Such statistics still analyse
  // and merge.
  std::string cannot_continue() const;

  // Whether every closed block can be left out (without_block): statistics of layout 4 or later, merged only
  // with such. The large two-intruder maps keep no blocks even then (BlockSums::kKeepBlocksMax).
  bool keeps_blocks() const { return keeps_blocks_; }
  // A sealed copy with closed block b left out of every accumulator (for the jackknife, analysis.hpp).
  StatsSet without_block(std::int64_t b) const;
  std::int64_t samples() const { return samples_; }
  std::int64_t blocks() const { return blocks_ + (open_samples_ > 0 ? 1 : 0); }
  int runs() const { return runs_; }

  const std::optional<LabFrame>& lab() const { return lab_; }
  const std::optional<SingleFrame>& single() const { return single_; }
  const std::optional<PairFrame>& pair() const { return pair_; }
  const std::optional<Clusters>& clusters() const { return clusters_; }
  // The intruders' horizontal mobility (any run with intruder statistics) and the period-1 check (every
  // run): statistics layout 4 or later, and absent after a merge with statistics that lack them.
  const std::optional<Mobility>& mobility() const { return mobility_; }
  const std::optional<PeriodCheck>& period() const { return period_; }

  Balance balance;

 private:
  Config c_;
  std::optional<LabFrame> lab_;
  std::optional<SingleFrame> single_;
  std::optional<PairFrame> pair_;
  std::optional<Clusters> clusters_;
  std::optional<Mobility> mobility_;
  std::optional<PeriodCheck> period_;
  std::int64_t block_ = -1;  // id (cycle / block_cycles) of the open block
  std::int64_t open_samples_ = 0, samples_ = 0, blocks_ = 0;
  int runs_ = 1;
  bool keeps_blocks_ = true;
};

}  // namespace vb::stats

#include "stats/stats_set.hpp"

#include <cmath>

#include "core/error.hpp"

namespace vb::stats {
namespace {
constexpr std::uint32_t kLayout = 7;  // statistics layout version in checkpoints
}  // namespace

void Balance::merge(const Balance& o) {
  cycle_floor_force.insert(cycle_floor_force.end(), o.cycle_floor_force.begin(), o.cycle_floor_force.end());
  if (weight == 0) weight = o.weight;
  injected += o.injected;
  dissipated += o.dissipated;
  energy_change += o.energy_change;
  seconds += o.seconds;
}

void Balance::save(ByteWriter& w) const {
  w.put_vec(cycle_floor_force);
  for (double v : {weight, injected, dissipated, energy_change, seconds}) w.put(v);
}

void Balance::load(ByteReader& r) {
  cycle_floor_force = r.get_vec<double>();
  for (double* v : {&weight, &injected, &dissipated, &energy_change, &seconds}) *v = r.get<double>();
}

StatsSet::StatsSet(const Config& c) : c_(c) {
  if (c_.obs.lab) lab_.emplace(c_);
  if (c_.obs.single) single_.emplace(c_);
  if (c_.obs.pair) pair_.emplace(c_);
  if (c_.obs.clusters) clusters_.emplace(c_);
  if (c_.intruders > 0 && (c_.obs.single || c_.obs.pair || c_.obs.clusters)) mobility_.emplace(c_);
  period_.emplace(c_);
}

void StatsSet::observe(const dem::Sample& s, std::int64_t cycle) {
  if (s.slice < 0 || s.slice >= c_.slices)
    throw Error("statistics: a sample off the phase slices (slice " + std::to_string(s.slice) + ")");
  if (s.width != c_.width) throw Error("statistics: the sample's bed width differs from the configured one");
  if (cycle < 0) throw Error("statistics: a sample before the measurement started");
  const std::int64_t b = cycle / c_.block_cycles;
  if (b != block_) {
    if (open_samples_ > 0) close_block();
    block_ = b;
  }
  if (lab_) lab_->observe(s);
  if (single_) single_->observe(s);
  if (pair_) pair_->observe(s);
  if (clusters_) clusters_->observe(s);
  if (mobility_) mobility_->observe(s, cycle);
  if (period_) period_->observe(s, cycle);
  ++open_samples_;
  ++samples_;
}

void StatsSet::close_block() {
  // A block counts for every observer alike, also where one of them (a separation bin never visited, a pair
  // beyond the mapped bins) saw none of its samples.
  const bool count = open_samples_ > 0;
  if (lab_) lab_->close_block(count);
  if (single_) single_->close_block(count);
  if (pair_) pair_->close_block(count);
  if (clusters_) clusters_->close_block(count);
  if (mobility_) mobility_->close_block(count);
  if (period_) period_->close_block(count);
  if (count) ++blocks_;
  open_samples_ = 0;
}

void StatsSet::merge(const StatsSet& other) {
  if (const std::string d = c_.difference(other.c_); !d.empty())
    throw Error("the statistics cannot be merged: " + d);
  StatsSet o = other;
  o.close_block();
  close_block();
  if (lab_) lab_->merge_closed(*o.lab_);
  if (single_) single_->merge_closed(*o.single_);
  if (pair_) pair_->merge_closed(*o.pair_);
  if (clusters_) clusters_->merge_closed(*o.clusters_);
  // Statistics without them (older layouts) leave the union without them.
  if (mobility_ && o.mobility_)
    mobility_->merge_closed(*o.mobility_);
  else
    mobility_.reset();
  if (period_ && o.period_)
    period_->merge_closed(*o.period_);
  else
    period_.reset();
  blocks_ += o.blocks_;
  keeps_blocks_ = keeps_blocks_ && o.keeps_blocks_;
  samples_ += o.samples_;
  runs_ += o.runs_;
  block_ = -1;
  balance.merge(o.balance);
}

StatsSet StatsSet::without_block(std::int64_t b) const {
  StatsSet s = *this;
  s.close_block();
  if (!s.keeps_blocks_) throw Error("these statistics keep no blocks (written before statistics layout 4)");
  if (b < 0 || b >= s.blocks_) throw InternalError("StatsSet::without_block: no block " + std::to_string(b));
  if (s.lab_) s.lab_->drop_block(b);
  if (s.single_) s.single_->drop_block(b);
  if (s.pair_) s.pair_->drop_block(b);
  if (s.clusters_) s.clusters_->drop_block(b);
  if (s.mobility_) s.mobility_->drop_block(b);
  if (s.period_) s.period_->drop_block(b);
  --s.blocks_;
  s.block_ = -1;
  return s;
}

void StatsSet::save(ByteWriter& w) const {
  save(w, kLayout);
}

void StatsSet::save(ByteWriter& w, std::uint32_t layout) const {
  if (layout < 2 || layout > kLayout)
    throw InternalError("StatsSet::save: no statistics layout " + std::to_string(layout));
  w.put<std::uint32_t>(layout);
  c_.save(w);
  w.put(block_);
  w.put(open_samples_);
  w.put(samples_);
  w.put(blocks_);
  w.put(runs_);
  if (lab_) lab_->save(w, layout);
  if (single_) single_->save(w, layout);
  if (pair_) pair_->save(w, layout);
  if (clusters_) clusters_->save(w, layout);
  balance.save(w);
  // After the ledger, so that layout-4 statistics written before these accumulators existed still load.
  if (layout >= 4) {
    w.put<std::uint8_t>(mobility_.has_value());
    if (mobility_) mobility_->save(w);
    w.put<std::uint8_t>(period_.has_value());
    if (period_) period_->save(w);
  }
}

StatsSet StatsSet::load(ByteReader& r) {
  const auto layout = r.get<std::uint32_t>();
  if (layout < 1 || layout > kLayout)
    r.fail("unknown statistics layout version (made by another vibrobed version)");
  StatsSet s(Config::load(r));
  // Layout 2 added the band, gap and null accumulators to the intruder observers; the lab frame is unchanged,
  // so a layout-1 reference still serves. Layout 3 added the two-intruder right height: layout-2 pair
  // statistics load without it (analysis and merges go on; cannot_continue() says why a resume cannot).
  // Layout 5 added both intruders' forces: earlier pair statistics load with the left one's force alone, and
  // a resume goes on without the sides (the mean force measures the same quantity). Layout 6 added the
  // vertical kinetic energy K_z to the maps (a third component): earlier maps load with n and K_x, analyse
  // and merge among themselves, and cannot take more samples (cannot_continue()). Layout 7 added the pair's
  // K gap (½ m v_x² between and outside the intruders, PairFrame::gap_k): earlier pair statistics load
  // without it, analyse without the gap_k fields (a note says so), merge with new ones by dropping it, and a
  // resume goes on without it (a K gap from the resumed part alone would not match the density gap's
  // samples); the density gap and everything else continue.
  if (layout == 1 && (s.single_ || s.pair_ || s.clusters_))
    r.fail(
        "intruder statistics written by an earlier vibrobed (layout 1, before the band, gap and null "
        "accumulators): analyse them with that version, or rerun");
  s.block_ = r.get<std::int64_t>();
  s.open_samples_ = r.get<std::int64_t>();
  s.samples_ = r.get<std::int64_t>();
  s.blocks_ = r.get<std::int64_t>();
  s.runs_ = r.get<int>();
  // Layout 4 keeps every block's sums (BlockSums); earlier statistics analyse with propagated errors only.
  s.keeps_blocks_ = layout >= 4;
  if (s.lab_) s.lab_->load(r, layout);
  if (s.single_) s.single_->load(r, layout);
  if (s.pair_) s.pair_->load(r, layout);
  if (s.clusters_) s.clusters_->load(r, layout);
  // The configuration's rotation is not saved: the maps say (observers.hpp, follow_loaded_components).
  for (const BlockSums* m : {s.lab_ ? &s.lab_->map() : nullptr, s.single_ ? &s.single_->map() : nullptr,
                             s.pair_ ? &s.pair_->maps() : nullptr})
    if (m) follow_loaded_components(*m, s.c_);
  s.balance.load(r);
  // Layouts before 4, and layout-4 statistics written before the mobility and the period check (this
  // version's development), end at the ledger: they load without them.
  if (layout < 4 || r.done()) {
    s.mobility_.reset();
    s.period_.reset();
  } else {
    // Flag 0: statistics that came from an older layout (saved again) or a union with such.
    const bool mobility = r.get<std::uint8_t>() != 0;
    if (mobility && !s.mobility_) r.fail("mobility statistics where the observers have none");
    if (!mobility) s.mobility_.reset();
    if (s.mobility_) s.mobility_->load(r);
    const bool period = r.get<std::uint8_t>() != 0;
    if (!period) s.period_.reset();
    if (s.period_) s.period_->load(r);
  }
  if (!r.done()) r.fail("trailing bytes after the statistics");
  return s;
}

std::string StatsSet::cannot_continue() const {
  const std::size_t want = map_components(c_);
  for (const BlockSums* m :
       {lab_ ? &lab_->map() : nullptr, single_ ? &single_->map() : nullptr, pair_ ? &pair_->maps() : nullptr})
    if (m && m->components() != want)
      return "the statistics' maps hold " + std::to_string(m->components()) +
             " quantities per pixel but this vibrobed accumulates " + std::to_string(want) +
             " (n, K_x, K_z: core/quantities.hpp); they were written by an earlier vibrobed (statistics "
             "layout "
             "5 or before) and cannot be continued: extend the run with the vibrobed that made it, or "
             "analyse "
             "and merge it as it is (vibrobed analyze DIR; its maps then have no K_z)";
  if (pair_ && !pair_->has_right_height())
    return std::string("the two-intruder statistics ") + PairFrame::kNoRightHeight;
  if (mobility_ && mobility_->merged())
    return "the statistics are a merged set: the intruders' mobility needs one run's recent positions to go "
           "on, and a merged set has none; analyse it as it is, or resume each member run";
  return {};
}

}  // namespace vb::stats

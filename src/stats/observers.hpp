#pragma once
// Observers: fed one Sample per phase slice while the run measures; they read the Sample and never touch the
// World. Each keeps its sums in BlockSums (block_sums.hpp) and closes blocks when its owner (StatsSet) says
// so.
//
// Per sample every host (species 0) is put into the pixel that holds its centre (config.hpp) with its count,
// its horizontal kinetic energy ½ m v_x² and its vertical one ½ m v_z² (J): the quantity table's accumulated
// rows (core/quantities.hpp). Hosts above the grid are counted as overflow.
#include <cstdint>
#include <vector>

#include "core/bytes.hpp"
#include "core/error.hpp"
#include "core/quantities.hpp"
#include "dem/sample.hpp"
#include "stats/block_sums.hpp"
#include "stats/config.hpp"

namespace vb::stats {

// Components per pixel of the maps: one per row of the quantity table (core/quantities.hpp) this bed
// accumulates (the rotation rows only when it rotates).
inline std::size_t map_components(const Config& c) {
  return static_cast<std::size_t>(quantities::accumulated_components(c.rotates));
}

// A host's contribution to component c of its pixel, in the quantity table's order: its count, ½ m v_x²,
// ½ m v_z² and its rotational energy `spin` = ½ I ω² (J). A new accumulated quantity adds its row to the
// table and its value here.
inline double pixel_value(std::size_t c, double mass, double vx, double vz, double spin) {
  switch (c) {
    case 0:
      return 1.0;
    case 1:
      return 0.5 * mass * vx * vx;
    case 2:
      return 0.5 * mass * vz * vz;
    case 3:
      return spin;
    default:
      return 0.0;
  }
}

// Fills `grid` (components × nz × nx, map_components(c)) with the sample's hosts, columns from `column(x)`;
// returns the number of hosts above the grid.
template <class Column>
double fill_grid(const dem::Sample& s, const Config& c, std::vector<double>& grid, Column column) {
  const std::size_t plane = static_cast<std::size_t>(c.nz) * c.nx, comps = map_components(c);
  const bool spins = comps > 3;
  if (spins && s.omega.size() != s.x.size())
    throw InternalError("statistics of a rotating bed fed a sample without angular velocities");
  grid.assign(comps * plane, 0.0);
  double over = 0;
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (s.species[i] != 0) continue;
    int r = grid_row(s.z[i], c);
    if (r >= c.nz) {
      over += 1;
      continue;
    }
    if (r < 0) r = 0;  // below the floor's lowest position only through an overlap the guards bound
    const std::size_t p = static_cast<std::size_t>(r) * c.nx + column(s.x[i]);
    // ½ I ω² with I = ½ m r² (a uniform disk).
    const double spin = spins ? 0.25 * s.mass[i] * s.radius[i] * s.radius[i] * s.omega[i] * s.omega[i] : 0.0;
    for (std::size_t k = 0; k < comps; ++k)
      grid[k * plane + p] += pixel_value(k, s.mass[i], s.vx[i], s.vz[i], spin);
  }
  return over;
}

// Refuses more samples into maps written with another set of components (StatsSet::cannot_continue says why
// before a resume starts; this guards every other path).
void check_map_components(const BlockSums& map, const char* who, const Config& c);
// Whether loaded maps have a set of components this vibrobed reads: its own (with or without rotation), or
// the two (n, K_x) of statistics layout 5 and before.
inline bool readable_map_components(const BlockSums& map) {
  const auto n = static_cast<int>(map.components());
  return n == quantities::accumulated_components(false) || n == quantities::accumulated_components(true) ||
         n == 2;
}
// Loaded maps of a rotating bed carry the rotation rows: the observer's configuration follows them (the
// saved configuration does not say).
inline void follow_loaded_components(const BlockSums& map, Config& c) {
  c.rotates = static_cast<int>(map.components()) == quantities::accumulated_components(true);
}

// Lab frame: the no-intruder reference. map: groups = slices, entries = nz × nx (row-major), components n,
// K_x, K_z (map_components()); profile: the same averaged over the columns (the reference bed is homogeneous
// in x, PHYSICS.md §3).
class LabFrame {
 public:
  explicit LabFrame(const Config& c);
  void observe(const dem::Sample& s);
  void close_block(bool count);
  void merge_closed(const LabFrame& o);
  void drop_block(std::int64_t b);  // leaves closed block b out (BlockSums::drop_block)
  void save(ByteWriter& w, std::uint32_t layout) const;
  void load(ByteReader& r, std::uint32_t layout);

  const BlockSums& map() const { return map_; }
  const BlockSums& profile() const { return profile_; }
  double overflow() const { return overflow_; }  // hosts above the grid, summed over samples

 private:
  Config c_;
  BlockSums map_, profile_;
  double overflow_ = 0;
  std::vector<double> grid_, row_;
};

// Relative to the instantaneous x of intruder slot 0 (periodic), z in the lab (Figs 1, 2). Also its height
// per slice, and the halo ring: per sample the hosts in the pixels whose centres lie between D/2 + d and 1.5
// D from the intruder centre, and how many such pixels each row contributed (for the reference expectation).
// The band (the paper's "decrease in the density … next to the intruder", Fig 1): per sample and relative
// column, the hosts per pixel in the rows whose centres lie within D/2 of the intruder's instantaneous height
// (three rows for D = 3 px), and per row the weight 1/m it had in that mean (m rows in the band), so that the
// analysis can form the reference's expectation over exactly the same rows.
class SingleFrame {
 public:
  explicit SingleFrame(const Config& c);
  void observe(const dem::Sample& s);
  void close_block(bool count);
  void merge_closed(const SingleFrame& o);
  void drop_block(std::int64_t b);
  void save(ByteWriter& w, std::uint32_t layout) const;
  void load(ByteReader& r, std::uint32_t layout);

  const BlockSums& map() const { return map_; }        // groups = slices
  const BlockSums& height() const { return height_; }  // groups = slices, intruder z (m)
  const BlockSums& ring() const { return ring_; }      // groups = slices + 1 (the last: all samples), hosts
  // Σ over samples of the ring pixels in row r at slice k, [k · nz + r].
  const std::vector<double>& ring_rows() const { return ring_rows_.total(); }
  const BlockTotals& ring_row_blocks() const { return ring_rows_; }  // the same, per block
  double overflow() const { return overflow_; }
  double ring_inner() const { return 0.5 * c_.intruder_diameter + c_.host_diameter; }  // m
  double ring_outer() const { return 1.5 * c_.intruder_diameter; }                     // m
  const BlockSums& band() const {
    return band_;
  }  // groups = slices + 1 (the last: all), entries = nx columns
  // Σ over samples of 1/m for row r in the band at slice k, [k · nz + r].
  const std::vector<double>& band_rows() const { return band_rows_.total(); }
  const BlockTotals& band_row_blocks() const { return band_rows_; }  // the same, per block

 private:
  Config c_;
  BlockSums map_, height_, ring_, band_;
  BlockTotals ring_rows_, band_rows_;
  std::vector<double> band_row_;
  double overflow_ = 0;
  std::vector<double> grid_;
};

// Two intruders (slots 0, 1), binned by their minimum-image horizontal separation (bin width D), relative to
// the left one (Figs 3–5). Group g = k · bins + K for slice k and bin K. The MD force is the horizontal
// impulse of the host contacts on an intruder over the slice window that ends at the sample, divided by
// the window and projected towards the other intruder (+x from the left one, −x from the right one):
// positive = attraction, in units of W_I. By the mirror symmetry of the bed both are measurements of the same
// force, so force() takes their mean per sample (issue 24); sides() keeps each and their difference, whose
// block error tests that symmetry. The gap (Fig 3: "the low density regions around each intruder merge"): per
// sample, hosts per pixel area in the region between the intruders, x_L + D/2 … x_R − D/2, and in regions of
// the same width just outside each of them, all in the band |z − (z_L + z_R)/2| < D/2, and between − outside;
// the contrast needs no reference run and carries its own error (both from the same samples); the K gap
// (Fig 4's ΔK₂ between and outside, statistics layout 7) does the same for the hosts' horizontal kinetic
// energy ½ m v_x² per pixel area, in the same regions and samples. Both heights
// are kept per group: the left one's (the frame's centre; the other lies within W/2 to its right,
// pair_geometry) and the right's.
class PairFrame {
 public:
  explicit PairFrame(const Config& c);
  void observe(const dem::Sample& s);
  void close_block(bool count);
  void merge_closed(const PairFrame& o);
  void drop_block(std::int64_t b);
  void save(ByteWriter& w, std::uint32_t layout) const;
  // `layout`: the statistics layout the bytes were written in (StatsSet); before 3 there is no right height,
  // before 5 no sides, before 7 no K gap.
  void load(ByteReader& r, std::uint32_t layout);

  std::size_t group(int slice, int bin) const { return static_cast<std::size_t>(slice) * c_.bins + bin; }
  const BlockSums& maps() const { return maps_; }      // groups (slice, bin)
  const BlockSums& height() const { return height_; }  // groups (slice, bin), left intruder z (m)
  // groups (slice, bin), the right intruder's z (m), from the same samples as height(). Absent (false) in
  // statistics written before layout 3, or merged with such: they cannot be continued (observe throws).
  bool has_right_height() const { return has_right_height_; }
  const BlockSums& right_height() const { return right_height_; }
  // Why statistics without the right height cannot take more samples (observe's refusal).
  static constexpr const char* kNoRightHeight =
      "were written by an earlier vibrobed (statistics layout 2, without the right intruder's height per "
      "separation bin) and cannot be continued: a right height from the resumed part alone would not match "
      "the left one's samples. Analyse them as they are (vibrobed analyze DIR: the maps then draw the right "
      "intruder at the left one's height), or run the scene anew into another folder";
  // groups (slice, bin), then `bins` more groups: every slice of bin K (the cycle-averaged force). The mean
  // of both intruders' forces, or the left one's alone in statistics written before layout 5 (has_sides()).
  const BlockSums& force() const { return force_; }
  // groups as force(); entries: the left intruder's force, the right one's, left − right. Absent (false) in
  // statistics written before layout 5, or merged with such.
  bool has_sides() const { return has_sides_; }
  const BlockSums& sides() const { return sides_; }
  const BlockSums& occupancy() const {
    return occupancy_;
  }                                                // 1 group, total_bins entries: fraction of samples
  const BlockSums& fine() const { return fine_; }  // 1 group, fine_bins entries (pixel-wide bins)
  // groups as force(); entries: between, outside, between − outside (hosts per pixel area). Samples whose
  // regions would not fit (intruders overlapping in x, or wider than the bed) are left out.
  const BlockSums& gap() const { return gap_; }
  // groups and entries as gap(), from the same samples: the hosts' ½ m v_x² per pixel area (J). Absent
  // (false) in statistics written before layout 7, merged with such, or resumed from such: a K gap of the
  // resumed part alone would not cover the density gap's samples, so such a run goes on without it.
  bool has_gap_k() const { return has_gap_k_; }
  const BlockSums& gap_k() const { return gap_k_; }
  // With gap_k: per group (slice, bin) and row r, [group · nz + r], Σ over its samples of row r's share of
  // the band (overlap / D), and the same per block: the reference's K̄₀ over these rows is the K gap's
  // expectation in a bed without intruders (both regions share the band).
  const BlockTotals& gap_rows() const { return gap_rows_; }
  double overflow() const { return overflow_; }

 private:
  Config c_;
  void drop_right_height();
  void drop_sides();
  void drop_gap_k();
  void add_gap_rows(std::size_t group, double zc);

  BlockSums maps_, height_, force_, occupancy_, fine_, gap_, right_height_, sides_, gap_k_;
  BlockTotals gap_rows_;
  bool has_right_height_ = true, has_sides_ = true, has_gap_k_ = true;
  double overflow_ = 0;
  std::vector<double> grid_, occ_, fine_row_;
};

// Many intruders: mean nearest-neighbour distance (2D, minimum image in x) and the cluster-size distribution,
// clusters joined by centre distance < D + d (no host fits between two members), and the block means of the
// nearest-neighbour distance over time.
// The null: the same statistics, per sample, of non-interacting intruders at the same heights — each
// intruder's x replaced by an independent uniform draw on [0, W), z kept — and actual − null with its own
// error (same samples). The draws come from an engine seeded by the sample's step and intruder positions, so
// they are fixed by the trajectory (resume and replicas need no generator state).
class Clusters {
 public:
  explicit Clusters(const Config& c);
  void observe(const dem::Sample& s);
  void close_block(bool count);
  void merge_closed(const Clusters& o);
  // The series (one value per block of time) keeps every block: it is shown, not judged.
  void drop_block(std::int64_t b);
  void save(ByteWriter& w, std::uint32_t layout) const;
  void load(ByteReader& r, std::uint32_t layout);

  const BlockSums& scalars() const { return scalars_; }  // entries: mean nn distance (m), largest cluster / N
  const BlockSums& sizes() const {
    return sizes_;
  }  // entry s − 1: fraction of intruders in clusters of size s
  const BlockSums& height() const { return height_; }  // groups = slices: mean intruder z (m)
  // entries (Null): clustered fraction (intruders in clusters of ≥ 2) actual, null, actual − null; largest
  // cluster / N null, actual − null; mean nn distance (m) null, actual − null.
  enum Null {
    kClustered,
    kClusteredNull,
    kClusteredExcess,
    kLargestNull,
    kLargestExcess,
    kNnNull,
    kNnExcess,
    kNullEntries
  };
  const BlockSums& null() const { return null_; }
  // Block means of the nn distance in block order, summed over merged runs, and how many runs each holds.
  const std::vector<double>& series() const { return series_; }
  const std::vector<double>& series_runs() const { return series_runs_; }
  std::size_t blocks_seen() const { return blocks_seen_; }

 private:
  Config c_;
  BlockSums scalars_, sizes_, height_, null_;
  std::vector<double> series_, series_runs_;
  double open_nn_ = 0, open_n_ = 0;
  std::size_t blocks_seen_ = 0;
  std::vector<double> row_, null_x_, null_z_;
  std::vector<int> parent_, size_;
};

}  // namespace vb::stats

namespace vb::stats {

// The intruders' horizontal mobility (issue 23, the deep bed: "prevents the intruders from moving freely").
// Per intruder its x unwrapped across the periodic seam (each sample adds the minimum-image step since the
// previous one: an intruder moves far less than W/2 in one slice window), and at slice 0 of every measured
// cycle c the squared displacement since slice 0 of cycle c − L, averaged over the intruders, for L = 1, 2,
// 4, …, kMaxLag: group i of msd() is lag 2^i, one entry (m²). The recent positions (a ring of kMaxLag + 1
// cycles) are state: saved, so a resumed run continues bit for bit. A merged set's ring belongs to none of
// its members: the sums add, the ring is dropped and the set cannot take more samples (cannot_continue).
class Mobility {
 public:
  static constexpr int kLags = 8;
  static constexpr std::int64_t kMaxLag = std::int64_t{1} << (kLags - 1);  // cycles
  static std::int64_t lag(int i) { return std::int64_t{1} << i; }          // cycles of group i

  explicit Mobility(const Config& c);
  void observe(const dem::Sample& s, std::int64_t cycle);
  void close_block(bool count);
  void merge_closed(const Mobility& o);
  void drop_block(std::int64_t b);
  void save(ByteWriter& w) const;
  void load(ByteReader& r);

  const BlockSums& msd() const { return msd_; }  // groups = lags, mean over intruders of Δx² (m²)
  bool merged() const { return merged_; }

 private:
  std::size_t slot(std::int64_t cycle) const { return static_cast<std::size_t>(cycle % (kMaxLag + 1)); }

  Config c_;
  BlockSums msd_;
  std::vector<double> last_x_, unwrapped_;  // per intruder: x of the previous sample (m), unwrapped x (m)
  std::vector<double> ring_;                // [slot × intruders], unwrapped x at slice 0 of a cycle (m)
  std::vector<std::int64_t> ring_cycle_;    // cycle of each slot (−1: empty)
  bool started_ = false, merged_ = false;
};

// The period-1 check (issue 23, Γ = 6): folding onto one cycle assumes the bed repeats every cycle. Per
// sample the centre of mass height of all grains (mass-weighted, m) in group (cycle parity, slice) = parity ·
// slices + slice; even − odd cycles at each slice is zero for a period-1 bed and the period-2
// (period-doubled) signal otherwise.
class PeriodCheck {
 public:
  explicit PeriodCheck(const Config& c);
  void observe(const dem::Sample& s, std::int64_t cycle);
  void close_block(bool count) { com_.close_block(count); }
  void merge_closed(const PeriodCheck& o) { com_.merge_closed(o.com_); }
  void drop_block(std::int64_t b) { com_.drop_block(b); }
  void save(ByteWriter& w) const { com_.save(w, 4); }
  void load(ByteReader& r);

  const BlockSums& com() const { return com_; }  // groups (parity, slice), centre of mass z (m)

 private:
  Config c_;
  BlockSums com_;
};

}  // namespace vb::stats

#pragma once
// Analysis: Fields and numbers from accumulators alone, no simulation (docs/ARCHITECTURE.md, "Statistics").
// Every value carries a standard error and the number of samples behind it.
//
// Fields (names are the contract with the renderer, core/field.hpp; maps are [slice, z, x]):
//   reference (lab frame, x = lab pixel centres): n0, k0, p0; x-averaged profiles n0_z, k0_z [slice, z];
//     shock_z [slice]
//   one intruder (x relative to it): n1, k1, p1, dn1, dk1; intruder_z [slice]; halo_depth [slice]
//   two intruders, bin K (separation in [K·D, (K+1)·D), x relative to the left one): n2_b<K>, k2_b<K>,
//     p2_b<K>, dn2_b<K>, dk2_b<K>, intruder_z_b<K> (left), intruder_z2_b<K> (right; not from statistics
//     before layout 3) [slice]; force_md, force_eos [bin, slice];
//     force_md_mean, force_eos_mean [bin]; separation_time [bin] (all bins to W/2), separation_hist [sep]
//   many intruders: cluster_sizes [size], cluster_nn_series [block], intruder_z [slice]
// Units: n in hosts per pixel, k in µJ per pixel, p in N/m, forces in intruder weights (attraction positive),
// heights in m. The Δ maps subtract the x-averaged reference profile (the better estimator of a homogeneous
// bed); their errors add the two runs' errors in quadrature (independent runs).
#include <string>
#include <vector>

#include "core/field.hpp"
#include "stats/stats_set.hpp"

namespace vb::stats {

struct Scalar {
  std::string name;
  std::string unit;
  double value = 0;
  double error = 0;
  double n_effective = 0;
  double samples = 0;
  // Jackknife replicas, as Field::jack and Field::jack_groups (one value per replica).
  std::vector<double> jack{};
  std::vector<int> jack_groups{};
};

struct Analysis {
  std::vector<Field> fields;
  std::vector<Scalar> scalars;
  std::vector<std::string> notes;  // what could not be computed, and why
  const Field* find(const std::string& name) const;
  const Scalar* scalar(const std::string& name) const;
};

// `reference`: a no-intruder run of the same bed (lab-frame statistics), or null. Throws vb::Error when the
// reference cannot serve (no lab frame, another grid or bed).
Analysis analyse(const StatsSet& run, const StatsSet* reference);

// The jackknife (issue 23; Efron & Tibshirani, An Introduction to the Bootstrap, §11): adds to every field of
// `a` = analyse(run, reference) with at most kReplicaMaxEntries entries, and to every scalar with an error,
// its replicas: the whole analysis again with one closed block of the run left out, then one of the
// reference's (StatsSet::without_block). Any quantity derived from those fields then has the error of its own
// spread over blocks (Field::jack), covariances included, with no simulation. Fields drawn from the large
// two-intruder maps (which keep no blocks) get none. Statistics that keep no blocks (layout < 4), or have
// fewer than two, get none either, and a note says why.
constexpr std::size_t kReplicaMaxEntries = 10000;
void add_replicas(Analysis& a, const StatsSet& run, const StatsSet* reference);
// The error add_replicas gives entry i (stride entries per replica) of a value with error `propagated`: its
// jackknife over the replicas' groups, except where no replica moves it (a pinned value, such as the shock
// front at the lowest row it resolves: the replicas say nothing of its error) or a replica cannot form it,
// where the propagated error stays.
double adopted_error(const std::vector<double>& jack, const std::vector<int>& groups, std::size_t stride,
                     std::size_t i, double value, double propagated);

// Whether the blocks are long enough (block_correlation.cpp): a block error holds only when consecutive
// blocks are independent. For the quantities with slow dynamics — the intruder's height, the pair's height
// and separation, the clusters — adds the lag-1 autocorrelation of their block means, r₁ = Σ (x_b −
// x̄)(x_{b+1} − x̄) / Σ (x_b − x̄)², as scalars block_r1_<name> (± 1/√B, its spread for independent blocks; Box
// & Jenkins, Time Series Analysis, §2.1.6), and a note for each with r₁ > 2/√B: the blocks are shorter than
// that quantity's correlation time, and its errors too small. Needs kept blocks (layout 4) and five of them.
void block_correlations(Analysis& a, const StatsSet& run);

}  // namespace vb::stats

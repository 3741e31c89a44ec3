#pragma once
// Calibration of the errors (issue 23): independent replicas of one bed, each analysed alone against one
// shared reference, and for every claim-like statistic the replicas' spread against the errors each replica
// quotes. Used by `vibrobed bench calibration` (the paper's bed) and by the calibration test (a small bed).
#include <cstddef>
#include <string>
#include <vector>

#include "stats/analysis.hpp"

namespace vb::bench {

// One statistic over the replicas: value and error per replica and entry ([replica][entry]; NaN where a
// replica could not form it).
struct ReplicaStatistic {
  std::string name;
  std::vector<std::vector<double>> value, error;
};

// Which error a replica quotes.
enum class ErrorSource {
  kQuoted,  // the analysis's own error, less the shared reference's part (the replicas share it, so it
            // is not in their spread): σ² − σ²_J,ref with σ_J,ref from the reference's jackknife group
  kJackknife  // the jackknife over the run's own blocks (its first group)
};

// The claim-like statistics of the analyses of independent replicas (one intruder: the band per pixel, the
// band contrast next to the intruder against the far field, the depletion per slice and cycle-averaged, the
// ring's halo depth, the intruder's height per slice and cycle-averaged; two: the cycle-averaged MD force and
// the gap contrast per separation bin). A number the analysis does not quote an error for (a contrast, a
// cycle mean of a field) takes its jackknife with either source.
std::vector<ReplicaStatistic> calibration_statistics(const std::vector<stats::Analysis>& runs,
                                                     ErrorSource source);

struct CalibrationRow {
  std::string name;
  std::size_t entries = 0;  // entries with at least three replicas' values
  std::size_t replicas = 0;
  double spread = 0;  // median over entries of the replicas' standard deviation
  double quoted = 0;  // median over entries of the median error the replicas quote
  double ratio = 0;   // median over entries of quoted / spread
  double chi2_dof = 0;  // Σ ((x − x̄)/σ)² over replicas and entries / Σ (N_e − 1): ≈ 1 for right errors
  double coverage = 0;  // fraction of |x − x̄| · √(N/(N − 1)) ≤ σ: ≈ 0.68 for right, Gaussian errors
  double pairs = 0;                       // replica × entry values behind chi2_dof and coverage
  double chi2 = 0, dof = 0, covered = 0;  // the sums behind chi2_dof and coverage (for pooling)
};

// The row of one statistic with every error multiplied by `scale` (1: as quoted; the test's negative
// controls scale it).
CalibrationRow calibrate(const ReplicaStatistic& s, double scale = 1.0);
// Rows pooled into one: χ²/dof and coverage the means of the rows' (each statistic weighs alike), spread,
// quoted and ratio the medians of the rows'.
CalibrationRow pool(const std::vector<CalibrationRow>& rows, const std::string& name);

// Markdown table of rows: number, spread of the N replicas, median quoted error, quoted / spread, χ²/dof,
// 1σ coverage.
std::string calibration_table(const std::vector<CalibrationRow>& rows);

// Analyses of the replica folders `dirs` (each one run, or member) against the reference REFDIR, each with
// its jackknife replicas.
std::vector<stats::Analysis> analyse_replicas(const std::vector<std::string>& dirs,
                                              const std::string& ref_dir);
// The member folders of a `run --replicas N` folder: DIR/replicas/r0 … r<N−1>.
std::vector<std::string> replica_folders(const std::string& dir, int replicas);

struct CalibrationOptions {
  std::string out = "out/bench-calibration";  // REF, one/, two/ under it (reused when complete)
  int replicas = 16;
  double seconds = 30;             // s per replica
  double reference_seconds = 300;  // s of the one shared reference
  std::int64_t block_cycles = 90;  // cycles per block (90: 10 blocks in 30 s at 30 Hz)
  bool one = true, two = true;     // the one- and two-intruder beds
  std::string only;                // --only: "one" or "two" clears the other; "" keeps both
  // m: the two-intruder bed as a held pair this far apart (intruders.held_separation), so that its force is
  // calibrated at a separation the free pair may seldom visit in short replicas; 0: the free pair.
  double held_separation = 0;
  std::vector<std::string> sets;  // scene overrides of all three (default: the paper's bed)
  std::string markdown;           // also write the tables to this file
};
int bench_calibration(const CalibrationOptions& o);

}  // namespace vb::bench

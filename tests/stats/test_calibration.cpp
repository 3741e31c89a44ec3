// Calibration of the errors (issue 23 §1): 20 independent replicas of the small bed (tests/data/small.toml,
// made shallow: 75 hosts, 30 mm wide, 4 mm intruders), with one intruder and with two, each analysed alone
// against one shared no-intruder reference; for each claim-like statistic the replicas' spread must match the
// errors each replica quotes (bench/bench_calibration.hpp).
//
// Acceptance bands. With N = 20 replicas one statistic's χ²/dof = Σ ((x − x̄)/σ)² / (N − 1) scatters by
// √(2/19) ≈ 0.32 about its mean, and that mean is ν/(ν − 2) ≈ 1.1 rather than 1 when σ is itself estimated
// from ν ≈ 20 blocks (a Student t). Pooled over the S statistics (each weighing alike; S = 12 here, several
// correlated: count half) the mean χ²/dof scatters by about 0.32/√(S/2) ≈ 0.13 and the 1σ coverage, from
// ≈ N·S/2 = 120 effectively independent draws, by √(0.68 · 0.32 / 120) ≈ 0.045. An error wrong by a factor f
// moves χ²/dof to 1.1/f² and the coverage to P(|t| < f): 0.49 and 87 % for f = 1.5, 2.5 and 50 % for f =
// 1/1.5. So the pooled bands χ²/dof ∈ [0.7, 1.6] and coverage ∈ [0.56, 0.80] (the 68 % ± 12 %) hold
// for right errors with about 2.5σ to spare and fail for a factor 1.5 either way; each statistic alone must
// have χ²/dof ∈ [0.35, 2.8] (its own 3σ range), which a factor 2 (0.28 or 4.4) leaves. The negative controls
// below scale every error by 2, 1/2, 1.5 and 1/1.5 and require the check to fail.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "bench/bench_calibration.hpp"
#include "pipeline/run.hpp"

using namespace vb;
using bench::CalibrationRow;
using bench::ErrorSource;
namespace fs = std::filesystem;

namespace {

const std::string kScene = std::string(VB_TEST_DATA) + "/small.toml";
constexpr int kReplicas = 20;

fs::path work_root() {
  return fs::temp_directory_path() / ("vb_calibration_" + std::to_string(::getpid()));
}

struct Cleanup : ::testing::Environment {
  void TearDown() override { fs::remove_all(work_root()); }
};
[[maybe_unused]] const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new Cleanup);

// The small bed made shallow (75 hosts: five layers), where the intruder's height decorrelates within about
// a second (ten layers: its block means at 0.5 s correlate by 0.8 from block to block, and no short run
// calibrates it). Driven 2 s before measuring (the scene itself settles for two cycles only): the replicas
// start from independent, settled beds. Blocks of 30 cycles (1 s). Each replica runs as a member of its set
// (--replica K --of N: seeded as --replicas seeds it), one after the other: `--replicas N` would also analyse
// the merged set, whose jackknife over all N · B blocks costs more than the runs.
void run(const std::string& dir, int intruders, double seconds, std::optional<int> member = std::nullopt) {
  pipeline::RunOptions o;
  o.scene_path = kScene;
  o.out_dir = dir;
  o.seconds = std::to_string(seconds);
  o.quiet = true;
  if (member) {
    o.replica = *member;
    o.replica_of = kReplicas;
  }
  o.sets = {"intruders.count=" + std::to_string(intruders), "bed.hosts=75", "stats.enabled=true",
            "stats.block_cycles=30", "run.settle_cycles=60"};
  ASSERT_EQ(pipeline::run(o), 0) << dir;
}

struct Ensemble {
  std::vector<stats::Analysis> one, two;
  Ensemble() {
    const fs::path root = work_root();
    fs::remove_all(root);
    fs::create_directories(root);
    const std::string ref = (root / "ref").string();
    run(ref, 0, 40);
    for (const int intruders : {1, 2}) {
      std::vector<std::string> dirs;
      for (int k = 0; k < kReplicas; ++k) {
        std::ostringstream member;  // not "r" + std::to_string(k): GCC 12 warns falsely (-Wrestrict)
        member << "r" << k;
        dirs.push_back((root / (intruders == 1 ? "one" : "two") / member.str()).string());
        run(dirs.back(), intruders, 20, k);
      }
      (intruders == 1 ? one : two) = bench::analyse_replicas(dirs, ref);
    }
  }
};
const Ensemble& ensemble() {
  static const Ensemble e;
  return e;
}

std::vector<CalibrationRow> rows(ErrorSource source, double scale) {
  std::vector<CalibrationRow> out;
  for (const auto* runs : {&ensemble().one, &ensemble().two})
    for (const auto& s : bench::calibration_statistics(*runs, source))
      out.push_back(bench::calibrate(s, scale));
  return out;
}

// Empty when the rows pass the acceptance bands (see the top of the file), else what failed.
std::string verdict(const std::vector<CalibrationRow>& r) {
  std::ostringstream why;
  const CalibrationRow p = bench::pool(r, "pooled");
  if (!(p.chi2_dof >= 0.7 && p.chi2_dof <= 1.6)) why << "pooled χ²/dof " << p.chi2_dof << "; ";
  if (!(p.coverage >= 0.56 && p.coverage <= 0.80)) why << "pooled coverage " << p.coverage << "; ";
  for (const auto& row : r)
    if (!(row.chi2_dof >= 0.35 && row.chi2_dof <= 2.8))
      why << row.name << ": χ²/dof " << row.chi2_dof << "; ";
  return why.str();
}

void expect_calibrated(ErrorSource source) {
  std::vector<CalibrationRow> r = rows(source, 1.0);
  // One intruder: 7 statistics; two: the force and the gap contrast at 1–2 D, 2–3 D and the force at 3–4 D.
  ASSERT_GE(r.size(), 12u) << "the statistics of both beds";
  for (const auto& row : r) EXPECT_GE(row.entries, 1u) << row.name;
  r.push_back(bench::pool(r, "pooled"));
  std::cout << bench::calibration_table(r);
  r.pop_back();
  EXPECT_EQ(verdict(r), "");
}

}  // namespace

// One test, so that the ensemble runs once (ctest runs every gtest case in a process of its own).
TEST(Calibration, ReplicaSpreadMatchesTheQuotedErrors) {
  {
    SCOPED_TRACE("errors from the jackknife over each replica's blocks");
    expect_calibrated(ErrorSource::kJackknife);
  }
  {
    // The errors the analysis quotes itself: the per-pixel band's among them, ~4× too large before its block
    // sums were taken against the same rows' reference.
    SCOPED_TRACE("errors as the analysis quotes them");
    expect_calibrated(ErrorSource::kQuoted);
  }
  // The check can fail: every error scaled by 2, 1/2, 1.5 or 1/1.5 is refused.
  for (const double f : {2.0, 0.5, 1.5, 1.0 / 1.5}) {
    const std::vector<CalibrationRow> r = rows(ErrorSource::kJackknife, f);
    const CalibrationRow p = bench::pool(r, "pooled");
    std::cout << "errors × " << f << ": pooled χ²/dof " << p.chi2_dof << ", coverage " << p.coverage << "\n";
    EXPECT_NE(verdict(r), "") << "errors × " << f << " passed";
  }
}

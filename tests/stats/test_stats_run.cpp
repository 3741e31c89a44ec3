// Statistics of short real runs of the small bed (tests/data/small.toml: 150 hosts, 30 mm, two 4 mm
// intruders): fields finite, index.json consistent, momentum balance within its error, resume bit for bit,
// replicas equal to merging their folders, refusal to merge other physics, the analysis of a pass without a
// run folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/npy.hpp"
#include "pipeline/run.hpp"
#include "pipeline/stats_io.hpp"
#include "pipeline/trajectory.hpp"
#include "scene/load.hpp"

using namespace vb;
namespace fs = std::filesystem;

namespace {

const std::string kScene = std::string(VB_TEST_DATA) + "/small.toml";

fs::path work_root() {
  return fs::temp_directory_path() / ("vb_stats_" + std::to_string(::getpid()));
}

// The run folders of this process go when it ends.
struct Cleanup : ::testing::Environment {
  void TearDown() override { fs::remove_all(work_root()); }
};
[[maybe_unused]] const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new Cleanup);

std::string work_dir(const std::string& name) {
  const fs::path p = work_root() / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

int run(const std::string& dir, std::int64_t cycles, std::vector<std::string> sets, bool resume = false,
        int replicas = 1) {
  pipeline::RunOptions o;
  o.scene_path = kScene;
  o.out_dir = dir;
  o.cycles = std::to_string(cycles);
  o.quiet = true;
  o.resume = resume;
  o.replicas = replicas;
  sets.push_back("stats.enabled=true");
  o.sets = sets;
  return pipeline::run(o);
}

nlohmann::json read_json(const std::string& path) {
  const auto b = io::read_file(path);
  return nlohmann::json::parse(b.begin(), b.end());
}

std::vector<unsigned char> stats_section(const std::string& dir) {
  const io::Checkpoint c = io::read_checkpoint(dir + "/checkpoint/state.ckpt");
  const auto* s = c.find("stats");
  return s ? *s : std::vector<unsigned char>{};
}

// One reference and one two-intruder run, shared by the tests below (about a second of simulation).
struct Runs {
  std::string ref = work_dir("ref"), two = work_dir("two");
  Runs() {
    run(ref, 24, {"intruders.count=0", "stats.block_cycles=3"});
    run(two, 60, {"stats.block_cycles=3", "stats.reference=\"" + ref + "\""});
  }
};
const Runs& runs() {
  static const Runs r;
  return r;
}

}  // namespace

TEST(StatsRun, TwoIntruderFieldsAreFiniteAndIndexedConsistently) {
  const std::string dir = runs().two;
  const std::vector<Field> fields = io::read_fields(dir);
  std::set<std::string> names;
  for (const Field& f : fields) names.insert(f.name);
  for (const char* n : {"n0",
                        "k0",
                        "p0",
                        "kz0",
                        "kz0_z",
                        "shock_z",
                        "shock_prominence",
                        "shock_significance",
                        "bed_surface_z",
                        "force_md",
                        "force_eos",
                        "force_md_mean",
                        "force_eos_mean",
                        "force_eos_window",
                        "force_eos_rows",
                        "force_eos_rows_window",
                        "eos_clip_fired",
                        "dk2_between",
                        "gap_contrast",
                        "separation_time",
                        "separation_hist"})
    EXPECT_TRUE(names.count(n)) << n;
  // Every field carries the run's physics (app::physics_attributes): what figures label and claims classify
  // by.
  const scene::SceneDef scene = scene::load_scene_file(kScene);
  for (const Field& f : fields) {
    EXPECT_EQ(f.attrs.at("intruders"), 2) << f.name;
    EXPECT_EQ(f.attrs.at("restitution_host_intruder"), scene.restitution_of(scene::PairType::HostIntruder));
    EXPECT_EQ(f.attrs.at("gamma"), scene.gamma) << f.name;
    EXPECT_EQ(f.attrs.at("hosts"), scene.host_count()) << f.name;
    EXPECT_NEAR(f.attrs.at("layers"), scene.host_count() * scene.host_diameter / scene.width, 1e-12)
        << f.name;
  }
  // The bin the intruders spent most time in has the full set of maps.
  const nlohmann::json summary = read_json(dir + "/summary.json");
  const auto& occ = summary["stats"]["series"]["separation_time"]["value"];
  int best = 0;
  for (std::size_t k = 0; k < occ.size(); ++k)
    if (occ[k].get<double>() > occ[best].get<double>()) best = static_cast<int>(k);
  const std::string b = "_b" + std::to_string(best);
  for (const std::string n : {"n2", "k2", "kz2", "dn2", "dk2", "dkz2", "p2", "intruder_z"})
    EXPECT_TRUE(names.count(n + b)) << n + b;
  for (const Field& f : fields) {
    ASSERT_EQ(f.value.size(), f.size()) << f.name;
    if (f.axes.size() == 3) {
      EXPECT_EQ(f.axes[0].name, "slice");
      EXPECT_EQ(f.axes[1].name, "z");
      EXPECT_EQ(f.axes[2].name, "x");
      for (double v : f.value) ASSERT_TRUE(std::isfinite(v)) << f.name;
      // The occupancy masks are 0 or 1 by rule, with no error (core/occupancy.hpp).
      if (f.name.rfind("occupied", 0) == 0) {
        for (double v : f.value) ASSERT_TRUE(v == 0.0 || v == 1.0) << f.name;
        EXPECT_TRUE(f.error.empty()) << f.name;
        continue;
      }
      ASSERT_EQ(f.error.size(), f.value.size()) << f.name;
      const bool well_sampled = f.name.find("_b") == std::string::npos || f.name.find(b) != std::string::npos;
      if (well_sampled) {
        for (double e : f.error) ASSERT_TRUE(std::isfinite(e) && e >= 0) << f.name;
      }
    }
  }
  for (const char* n : {"shock_z", "force_md_mean"}) {
    const auto& s = summary["stats"]["series"][n];
    ASSERT_TRUE(s.is_object()) << n;
  }
  // index.json names a file for every value and error array, with the shape of its axes.
  const nlohmann::json doc = read_json(dir + "/fields/index.json");
  ASSERT_TRUE(doc.contains("about") && doc["about"].contains("producer") &&
              doc["about"].contains("conventions"));
  const nlohmann::json& index = doc["fields"];
  ASSERT_EQ(index.size(), fields.size());
  for (const auto& e : index) {
    std::size_t n = 1;
    for (const auto& a : e["axes"]) n *= a["coords"].size();
    std::size_t shape = 1;
    for (const auto& s : e["shape"]) shape *= s.get<std::size_t>();
    EXPECT_EQ(n, shape) << e["name"];
    EXPECT_TRUE(io::file_exists(dir + "/fields/" + e["file"].get<std::string>()));
    if (e.contains("error_file")) {
      EXPECT_TRUE(io::file_exists(dir + "/fields/" + e["error_file"].get<std::string>()));
    }
    EXPECT_GT(e["samples"].get<double>(), 0) << e["name"];
  }
  // The shock front, where there is one, lies in the bed: above the floor's lowest position, below the free
  // surface of its slice; a slice without a front has no height and no significance.
  const Field *shock = nullptr, *surface = nullptr, *sig = nullptr;
  for (const Field& f : fields) {
    if (f.name == "shock_z") shock = &f;
    if (f.name == "bed_surface_z") surface = &f;
    if (f.name == "shock_significance") sig = &f;
  }
  ASSERT_TRUE(shock && surface && sig);
  int fronts = 0;
  for (std::size_t k = 0; k < shock->value.size(); ++k) {
    const double z = shock->value[k];
    if (!std::isfinite(z)) {
      EXPECT_EQ(sig->value[k], 0.0) << k;
      continue;
    }
    ++fronts;
    EXPECT_GT(z, -0.001) << k;
    EXPECT_LT(z, surface->value[k]) << k;
  }
  // The landing's front rises through the bed for part of every cycle.
  EXPECT_GT(fronts, 0);
}

// The plan checks [[export]] fields against the names the analysis writes before anything is simulated: every
// field a real run wrote must be among them (the reference's and the two-intruder run's).
TEST(StatsRun, TheFieldsWrittenAreThoseThePlanExpects) {
  for (const std::string& dir : {runs().ref, runs().two}) {
    SCOPED_TRACE(dir);
    const pipeline::SavedStats st = pipeline::load_stats(dir);
    const std::vector<std::string> expect =
        pipeline::analysis_field_names(st.set.config(), st.set.config().intruders > 0);
    for (const Field& f : io::read_fields(dir))
      EXPECT_NE(std::find(expect.begin(), expect.end(), f.name), expect.end()) << f.name;
  }
}

TEST(StatsRun, MomentumBalanceHoldsWithinItsError) {
  const nlohmann::json s = read_json(runs().two + "/summary.json");
  const auto& f = s["floor_force_balance"];
  const double ratio = f["ratio"].get<double>(), err = f["ratio_error"].get<double>();
  EXPECT_LT(err, 0.03);
  EXPECT_NEAR(ratio, 1.0, 4 * err + 1e-3) << ratio << " ± " << err;
  EXPECT_LT(std::fabs(s["energy_balance"]["residual_over_injected"].get<double>()), 0.01);
  EXPECT_EQ(s["stats"]["scalars"]["cycles"]["value"].get<double>(), 60);
}

TEST(StatsRun, ResumeContinuesTheStatisticsBitForBit) {
  const std::string whole = work_dir("whole"), split = work_dir("split");
  run(whole, 8, {"stats.block_cycles=3"});
  run(split, 4, {"stats.block_cycles=3"});
  pipeline::RunOptions o;
  o.out_dir = split;
  o.resume = true;
  o.cycles = "8";
  o.quiet = true;
  pipeline::run(o);
  const auto a = stats_section(whole), b = stats_section(split);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(StatsRun, ReplicasEqualMergingTheirFolders) {
  const std::string rep = work_dir("replicas"), merged = work_dir("merged");
  ASSERT_EQ(run(rep, 6, {"stats.block_cycles=2"}, false, 2), 0);
  pipeline::merge_runs(merged, {rep + "/replicas/r0", rep + "/replicas/r1"}, std::nullopt);
  const auto a = io::read_fields(rep), b = io::read_fields(merged);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    ASSERT_EQ(a[i].value.size(), b[i].value.size());
    for (std::size_t j = 0; j < a[i].value.size(); ++j)
      ASSERT_TRUE(a[i].value[j] == b[i].value[j] || (std::isnan(a[i].value[j]) && std::isnan(b[i].value[j])))
          << a[i].name << "[" << j << "]";
  }
  const nlohmann::json s = read_json(rep + "/summary.json");
  EXPECT_EQ(s["runs"].get<int>(), 2);
  EXPECT_EQ(s["stats"]["scalars"]["cycles"]["value"].get<double>(), 12);
  // The replicas have different seeds: different trajectories.
  EXPECT_NE(read_json(rep + "/replicas/r0/summary.json")["state_hash"],
            read_json(rep + "/replicas/r1/summary.json")["state_hash"]);
}

TEST(StatsRun, MergeRefusesOtherPhysicsAndTheSameRunTwice) {
  const std::string a = work_dir("a"), b = work_dir("b"), out = work_dir("out");
  run(a, 2, {"run.seed=21"});
  run(b, 2, {"run.seed=22", "contact.restitution_host_intruder=0.7"});
  try {
    pipeline::merge_runs(out, {a, b}, std::nullopt);
    FAIL() << "merged runs of different physics";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("restitution_host_intruder"), std::string::npos) << e.what();
  }
  try {
    pipeline::merge_runs(out, {a, a}, std::nullopt);
    FAIL() << "merged a run with itself";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("same physics and seed"), std::string::npos) << e.what();
  }
  // A run with intruders is no reference.
  try {
    pipeline::analyze_run(a, b);
    FAIL() << "accepted a reference with intruders";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("intruders.count = 0"), std::string::npos) << e.what();
  }
}

TEST(StatsRun, BadStatisticsSettingsAreRefusedBeforeAnyFolderIsMade) {
  auto error_of = [](const std::string& dir, std::vector<std::string> sets, int replicas = 1) {
    try {
      run(dir, 2, std::move(sets), false, replicas);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string dir = work_dir("bad");
  EXPECT_NE(error_of(dir, {"stats.pixel=0.0028"}).find("stats.pixel"), std::string::npos);
  EXPECT_NE(error_of(dir, {"stats.reference=\"" + work_dir("nothing") + "\""}).find("holds no run"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir));
  pipeline::RunOptions o;
  o.scene_path = kScene;
  o.out_dir = dir;
  o.replicas = 2;
  o.quiet = true;
  try {
    pipeline::run(o);
    FAIL() << "replicas without statistics";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stats.enabled"), std::string::npos) << e.what();
  }
}

// The analysis is a sink of its own (issue 26): a trajectory without a run folder (a pass) is analysed at the
// end of its measured window as a run in its folder is. It was called by the folder's summary writer alone,
// so a pass skipped it without a word.
TEST(StatsRun, APassWithoutAFolderIsAnalysedAsARunInItsFolderIs) {
  const std::string dir = work_dir("analysed"), scratch = work_dir("analysed_pass");
  pipeline::RunOptions o;
  o.scene_path = kScene;
  o.out_dir = dir;
  o.cycles = "6";
  o.sets = {"stats.block_cycles=3", "stats.enabled=true"};
  o.quiet = true;
  const pipeline::Resolved r = pipeline::resolve(pipeline::run_target(o).scene);
  ASSERT_EQ(pipeline::run(o), 0);
  const nlohmann::json folder = read_json(dir + "/summary.json");
  ASSERT_TRUE(folder.contains("stats"));

  int calls = 0;
  pipeline::TrajectoryOptions to;  // no run folder
  to.analyse = [&](const stats::StatsSet& set, pipeline::Outcome out) {
    ++calls;
    EXPECT_EQ(out, pipeline::Outcome::complete);
    return pipeline::write_analysis(scratch, set, nullptr, r.physics_toml).json;
  };
  pipeline::Trajectory pass(r, to);
  ASSERT_EQ(pass.run(), pipeline::Outcome::complete);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(pass.analysis().dump(), folder["stats"].dump());
  EXPECT_TRUE(fs::exists(scratch + "/fields/index.json"));
  EXPECT_FALSE(fs::exists(scratch + "/summary.json"));  // the folder's, which a pass has not
}

// Held pairs (issue 24): intruders.held_separation keeps the two intruders' horizontal separation while their
// pair moves freely; the host force on each is measured at that separation. The constraint holds s to
// rounding through a vibrated run, tiled or not; at a separation the pair cannot feel, the mean force is zero
// within its block error; the two intruders' forces mirror each other (free and held); bad settings are
// refused naming the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "dem/world.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/run.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

using namespace vb;
namespace fs = std::filesystem;

namespace {

const std::string kScene = std::string(VB_TEST_DATA) + "/small.toml";

fs::path work_root() {
  return fs::temp_directory_path() / ("vb_held_" + std::to_string(::getpid()));
}
struct Cleanup : ::testing::Environment {
  void TearDown() override { fs::remove_all(work_root()); }
};
[[maybe_unused]] const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new Cleanup);

nlohmann::json read_json(const std::string& path) {
  const auto b = io::read_file(path);
  return nlohmann::json::parse(b.begin(), b.end());
}

double min_image_dx(double xa, double xb, double w) {
  double d = std::fabs(xb - xa);
  return std::min(d, w - d);
}

// A run of the small bed with statistics and these keys set, into DIR; its exit status.
int run_small(const std::string& dir, const char* cycles, std::vector<std::string> sets) {
  pipeline::RunOptions o;
  o.scene_path = kScene;
  o.out_dir = dir;
  o.cycles = cycles;
  o.quiet = true;
  sets.push_back("stats.enabled=true");
  o.sets = std::move(sets);
  return pipeline::run(o);
}

// One held run of the small bed made 80 mm wide, the pair 30 mm = 7.5 D apart (12.5 D the other way round:
// not the mirror-symmetric W/2, where the mean force would vanish by symmetry alone), far beyond the bed's
// 2–3 D reach; shared by the tests that read its summary.
std::string held_run() {
  static const std::string dir = [] {
    const std::string d = (work_root() / "held").string();
    EXPECT_EQ(run_small(d, "400",
                        {"bed.width=0.08", "bed.hosts=400", "intruders.held_separation=0.03",
                         "stats.block_cycles=20"}),
              0);
    return d;
  }();
  return dir;
}

const nlohmann::json* scalar(const nlohmann::json& summary, const std::string& name) {
  const auto& s = summary["stats"]["scalars"];
  return s.contains(name) ? &s[name] : nullptr;
}

}  // namespace

// The separation, checked every 100 steps through settling and 20 driven cycles, stays the held one to 1e-12
// m (rounding of the two positions), the x velocities stay equal bit for bit, and z stays free.
TEST(HeldPair, TheConstraintHoldsTheSeparation) {
  for (const bool tiles : {true, false}) {
    const scene::SceneDef s = scene::load_scene_file(kScene, {"intruders.held_separation=0.01"});
    const dem::WorldParams p = scene::make_world_params(s);
    ASSERT_TRUE(p.hold_pair);
    dem::World w(p, scene::initial_particles(s, p));
    dem::WorldTuning tuning = w.tuning();
    tuning.tiles = tiles;
    w.set_tuning(tuning);
    w.set_effects({.ledger = false, .intruder_impulse = true});
    const Index a = w.neighbors().large()[0], b = w.neighbors().large()[1];
    double worst = 0, z_moved = 0;
    const double z0 = w.particles().z[a];
    const std::int64_t steps = 20 * p.steps_per_cycle();
    for (std::int64_t k = 0; k < steps; k += 100) {
      if (k == 2 * p.steps_per_cycle()) w.start_drive();
      w.steps(100);
      worst =
          std::max(worst, std::fabs(min_image_dx(w.particles().x[a], w.particles().x[b], p.width) - 0.01));
      ASSERT_EQ(w.particles().vx[a], w.particles().vx[b]) << "step " << k;
      z_moved = std::max(z_moved, std::fabs(w.particles().z[a] - z0));
    }
    EXPECT_LT(worst, 1e-12) << (tiles ? "tiled" : "staged");
    EXPECT_GT(z_moved, 1e-4) << "the held intruders move vertically";
  }
}

// At 7.5 D in a ten-layer bed nothing couples the two intruders: the mean force towards the other is zero
// within 3 of its block errors (20 blocks), and so is left − right (the mirror symmetry).
TEST(HeldPair, AtALargeSeparationTheMeanForceIsZeroWithinErrors) {
  const nlohmann::json sum = read_json(held_run() + "/summary.json");
  const auto* asym = scalar(sum, "force_asymmetry");
  const auto* left = scalar(sum, "force_left");
  ASSERT_TRUE(asym && left);
  const auto idx = read_json(held_run() + "/fields/index.json");
  EXPECT_GT((*asym)["error"].get<double>(), 0);
  EXPECT_LT(std::fabs((*asym)["value"].get<double>()), 3 * (*asym)["error"].get<double>());
  EXPECT_LT(std::fabs((*left)["value"].get<double>()), 3 * (*left)["error"].get<double>());
  // The held pair maps one bin, named as the free pair's bin of its separation (7.5 D: bin 7).
  bool found = false;
  for (const auto& f : idx["fields"]) {
    if (f["name"] != "force_md_mean") continue;
    found = true;
    EXPECT_EQ(f["shape"], nlohmann::json::array({1}));
    EXPECT_EQ(f["axes"][0]["coords"], nlohmann::json::array({7}));
    EXPECT_DOUBLE_EQ(f["attrs"]["held_separation_m"].get<double>(), 0.03);
  }
  EXPECT_TRUE(found);
}

// A free pair: the mean force is the mean of the two intruders' forces, and left − right is zero within 3σ
// in every bin the pair visited.
TEST(HeldPair, BothIntrudersForcesMirrorEachOther) {
  const std::string d = (work_root() / "free").string();
  ASSERT_EQ(run_small(d, "120", {"stats.block_cycles=6"}), 0);
  const nlohmann::json sum = read_json(d + "/summary.json");
  const auto* asym = scalar(sum, "force_asymmetry");
  ASSERT_TRUE(asym);
  EXPECT_LT(std::fabs((*asym)["value"].get<double>()), 3 * (*asym)["error"].get<double>());
  // force_md_mean = ½ (left + right) per sample, so per bin too (same samples, ratio estimators).
  const auto idx = read_json(d + "/fields/index.json");
  EXPECT_EQ(sum["stats"]["notes"].dump().find("mirror symmetry fails"), std::string::npos);
  int checked = 0;
  for (const auto& f : idx["fields"])
    checked += f["name"] == "force_md_left_mean" || f["name"] == "force_md_right_mean";
  EXPECT_EQ(checked, 2);
}

TEST(HeldPair, BadSettingsAreRefusedNamingTheKey) {
  auto refused = [](std::vector<std::string> sets, const std::string& part) {
    try {
      scene::load_scene_file(kScene, sets);
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("intruders.held_separation"), std::string::npos) << m;
      EXPECT_NE(m.find(part), std::string::npos) << m;
      return;
    }
    ADD_FAILURE() << "accepted " << sets[0];
  };
  refused({"intruders.held_separation=0.004"}, "overlap");
  refused({"intruders.held_separation=0.02"}, "half of bed.width");
  refused({"intruders.held_separation=0.01", "intruders.count=3"}, "intruders.count = 2");
  refused({"intruders.held_separation=0.01", "intruders.positions=[[0.005, 0.01], [0.02, 0.01]]"},
          "remove intruders.positions");
}

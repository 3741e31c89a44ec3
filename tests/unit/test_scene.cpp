#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

using namespace vb;
using scene::load_scene_text;

namespace {
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scene_text(text, "s.toml", sets);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scene, DefaultIsThePaperBed) {
  const auto s = scene::default_scene();
  EXPECT_EQ(s.hosts, 1000);
  EXPECT_EQ(s.intruders, 2);
  EXPECT_DOUBLE_EQ(s.intruder_mass_value(), 0.027);
  EXPECT_NEAR(s.amplitude_value(), 0.994e-3, 1e-6);
}

TEST(Scene, UnknownKeySuggestsNearest) {
  const std::string e = error_of("[bed]\nhost = 10\n");
  EXPECT_NE(e.find("unknown key bed.host"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean bed.hosts"), std::string::npos) << e;
  EXPECT_NE(error_of("[contct]\n").find("did you mean [contact]"), std::string::npos);
}

TEST(Scene, WrongTypeAndRangeNameTheKey) {
  EXPECT_NE(error_of("[bed]\nhosts = \"many\"\n").find("bed.hosts"), std::string::npos);
  const std::string e = error_of("[contact]\nrestitution = 1.5\n");
  EXPECT_NE(e.find("contact.restitution"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_NE(error_of("[drive]\nfrequency = nan\n").find("drive.frequency"), std::string::npos);
  EXPECT_NE(error_of("[bed]\nwidth = -1\n").find("bed.width"), std::string::npos);
  EXPECT_NE(error_of("[bed\n").find("not valid TOML"), std::string::npos);
}

TEST(Scene, ConflictsAreRefused) {
  EXPECT_NE(error_of("[drive]\ngamma = 3\namplitude = 0.001\n").find("not both"), std::string::npos);
  EXPECT_NE(error_of("[bed]\nhosts = 3\n[[particle]]\nx = 0.1\nz = 0.01\n").find("[[particle]]"),
            std::string::npos);
  EXPECT_NE(error_of("[drive]\ngravity = 0\n").find("drive.amplitude"), std::string::npos);
}

TEST(Scene, OverridesApply) {
  const auto s = load_scene_text("", "s", {"contact.restitution_host_intruder=0.7", "run.cycles=7"});
  EXPECT_DOUBLE_EQ(s.restitution_of(scene::PairType::HostIntruder), 0.7);
  EXPECT_DOUBLE_EQ(s.restitution_of(scene::PairType::HostHost), 0.9);
  EXPECT_EQ(s.cycles, 7);
  EXPECT_NE(error_of("", {"contact.restitutio=0.7"}).find("did you mean"), std::string::npos);
}

TEST(Scene, ResolvedTomlRoundTrips) {
  const auto s = load_scene_text("[intruders]\ncount = 1\n[contact]\nrestitution_host_intruder = 0.7\n", "s");
  const auto again = load_scene_text(scene::to_toml(s), "resolved");
  EXPECT_EQ(scene::physics_hash(s), scene::physics_hash(again));
  EXPECT_EQ(scene::to_toml(s), scene::to_toml(again));
  // Run length is not physics; restitution is.
  auto longer = s;
  longer.cycles *= 2;
  EXPECT_EQ(scene::physics_hash(s), scene::physics_hash(longer));
  auto other = s;
  other.restitution = 0.8;
  EXPECT_NE(scene::physics_hash(s), scene::physics_hash(other));
  EXPECT_NE(scene::physics_difference(scene::physics_toml(s), scene::physics_toml(other)).find("restitution"),
            std::string::npos);
}

// The skin's default follows the bed's size (SceneDef::skin_value): 0.1 d below dem::kSortedFrom particles,
// 0.3 d from there. The physics hash sees the skin in effect: an unset skin hashes as its value written out,
// so the paper's bed keeps the hash (and the trajectory) it had when the default was a plain 0.1.
TEST(Scene, SkinDefaultFollowsTheBedSize) {
  const auto paper = scene::default_scene();
  EXPECT_DOUBLE_EQ(paper.skin_value(), 0.1);
  EXPECT_EQ(scene::physics_hash(paper), scene::physics_hash(scene::default_scene({"run.skin=0.1"})));
  EXPECT_DOUBLE_EQ(scene::make_world_params(paper).skin, 0.1 * paper.host_diameter);
  // 8190 hosts + 2 intruders: the first size that is kept sorted by cell.
  const auto below = scene::default_scene({"bed.hosts=8189", "bed.width=2"});
  const auto at = scene::default_scene({"bed.hosts=8190", "bed.width=2"});
  EXPECT_DOUBLE_EQ(below.skin_value(), 0.1);
  EXPECT_DOUBLE_EQ(at.skin_value(), 0.3);
  EXPECT_DOUBLE_EQ(scene::make_world_params(at).skin, 0.3 * at.host_diameter);
  EXPECT_EQ(scene::physics_hash(at),
            scene::physics_hash(scene::default_scene({"bed.hosts=8190", "bed.width=2", "run.skin=0.3"})));
  const auto chosen = scene::default_scene({"bed.hosts=8190", "bed.width=2", "run.skin=0.1"});
  EXPECT_DOUBLE_EQ(chosen.skin_value(), 0.1);
  EXPECT_NE(scene::physics_hash(at), scene::physics_hash(chosen));
  const auto again = load_scene_text(scene::to_toml(at), "resolved");
  EXPECT_DOUBLE_EQ(again.skin_value(), 0.3);
  EXPECT_EQ(scene::to_toml(at), scene::to_toml(again));
}

TEST(Scene, ExplicitParticles) {
  const auto s = load_scene_text(
      "[drive]\nenabled = false\n[[particle]]\nx = 0.01\nz = 0.01\nvz = -0.5\n[[particle]]\nspecies = "
      "\"intruder\"\n"
      "x = 0.05\nz = 0.01\n",
      "s");
  EXPECT_EQ(s.host_count(), 1);
  EXPECT_EQ(s.intruder_count(), 1);
  EXPECT_EQ(s.settle_seconds, 0);
  const auto p = scene::make_world_params(s);
  const auto ps = scene::initial_particles(s, p);
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[1].species, 1);
  EXPECT_DOUBLE_EQ(ps[0].vz, -0.5);
  EXPECT_NE(error_of("[[particle]]\nx = 0.01\nz = 0.01\nspecies = \"rock\"\n").find("species"),
            std::string::npos);
}

TEST(Scene, OverlappingInitialParticlesAreRefusedWithThePair) {
  const auto s =
      load_scene_text("[[particle]]\nx = 0.01\nz = 0.01\n[[particle]]\nx = 0.0115\nz = 0.01\n", "s");
  const auto p = scene::make_world_params(s);
  try {
    scene::initial_particles(s, p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("[[particle]] 0 and [[particle]] 1"), std::string::npos) << e.what();
  }
}

TEST(Check, RefusesOverdampedAndCoarseDt) {
  auto s = load_scene_text("[contact]\ndamping_host_host = 100\n", "s");
  auto r = scene::check_scene(s);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("contact.damping_host_host"), std::string::npos);
  EXPECT_THROW(scene::make_world_params(s), Error);
  s = load_scene_text("[run]\ntc_over_dt = 2\n", "s");
  EXPECT_FALSE(scene::check_scene(s).ok());
  s = load_scene_text("[run]\ntc_over_dt = 5\n", "s");
  r = scene::check_scene(s);
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.warnings.empty());
  // k raised tenfold with dt held fixed: t_c/dt falls from 50 to about 16, which is warned.
  s = load_scene_text("[contact]\nstiffness = 1e7\n[run]\ndt = 2.43e-6\n", "s");
  r = scene::check_scene(s);
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_TRUE(scene::check_scene(scene::default_scene()).warnings.empty());
}

TEST(Scene, KeyDocsCoverEveryKey) {
  const auto docs = scene::key_docs();
  EXPECT_GT(docs.size(), 30u);
  for (const auto& d : docs) EXPECT_FALSE(d.doc.empty()) << d.key;
}

// docs/scenes.md is generated (`vibrobed keys --markdown`); it must list every key the loader accepts.
TEST(Scene, DocsListEveryKey) {
  std::ifstream in(std::string(VB_TEST_DATA) + "/../../docs/scenes.md");
  ASSERT_TRUE(in) << "docs/scenes.md is missing: vibrobed keys --markdown > docs/scenes.md";
  std::stringstream ss;
  ss << in.rdbuf();
  for (const auto& d : scene::key_docs())
    EXPECT_NE(ss.str().find("`" + d.key + "`"), std::string::npos)
        << d.key << " is not in docs/scenes.md: regenerate it with vibrobed keys --markdown > docs/scenes.md";
}

// The campaign behind docs/RESULTS.md ran assets/campaign/*.toml; each must be the physics of the paper
// preset assets/campaign/campaign.txt names for it (with the campaign's 50 s statistics blocks), so that its
// results are those of the preset a user runs.
TEST(Scene, CampaignScenesAreThePresetsPhysics) {
  const std::string assets = std::string(VB_TEST_DATA) + "/../../assets";
  std::ifstream table(assets + "/campaign/campaign.txt");
  ASSERT_TRUE(table) << assets << "/campaign/campaign.txt";
  int checked = 0;
  for (std::string line; std::getline(table, line);) {
    std::istringstream in(line);
    std::string system, preset;
    if (!(in >> system >> preset) || system.front() == '#' || preset == "-") continue;
    const auto campaign = scene::load_scene_file(assets + "/campaign/" + system + ".toml");
    const auto paper =
        scene::load_scene_file(assets + "/scenes/" + preset + ".toml", {"stats.block_cycles=1500"});
    EXPECT_EQ(scene::physics_difference(scene::physics_toml(campaign), scene::physics_toml(paper)), "")
        << system << " vs " << preset;
    ++checked;
  }
  EXPECT_GE(checked, 9);
}

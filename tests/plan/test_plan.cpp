// The output sections and the plan: parsing, nearest-key suggestions, docs, what a scene's outputs imply.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "pipeline/output_sinks.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/resolved.hpp"
#include "render/frame_sink.hpp"
#include "scene/load.hpp"

using namespace vb;

namespace {

const std::string kSmallBed = "[bed]\nhosts = 60\nwidth = 0.04\n";

std::string error_of(const std::string& text) {
  try {
    scene::load_scene_text(text, "s.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

pipeline::Plan plan_of(const std::string& text) {
  pipeline::PlanOptions o;
  o.root = testing::TempDir() + "/plan_root";
  return pipeline::make_plan(scene::load_scene_text(text, "s.toml"), o.root + "/run", o);
}

bool mentions(const std::vector<std::string>& v, const std::string& word) {
  return std::any_of(v.begin(), v.end(),
                     [&](const std::string& s) { return s.find(word) != std::string::npos; });
}

}  // namespace

TEST(Outputs, SectionsParse) {
  const auto s = scene::load_scene_text(
      "[[figure]]\nfield = \"dn2\"\nslices = [1, 5]\nbin = 3\ncolormap = \"gray\"\n"
      "[[figure]]\nfield = \"force\"\n[[movie]]\nseconds = 0.5\nsize = \"640x360\"\n[[export]]\nfields = "
      "[\"n0\"]\n",
      "s.toml");
  ASSERT_EQ(s.outputs.figures.size(), 2u);
  EXPECT_EQ(s.outputs.figures[0].slices, (std::vector<int>{1, 5}));
  EXPECT_EQ(s.outputs.figures[0].bin, 3);
  EXPECT_EQ(s.outputs.figures[0].colormap, "gray");
  EXPECT_EQ(s.outputs.figures[1].field, "force");
  ASSERT_EQ(s.outputs.movies.size(), 1u);
  EXPECT_DOUBLE_EQ(s.outputs.movies[0].seconds, 0.5);
  EXPECT_EQ(s.outputs.movies[0].size, "640x360");
  ASSERT_EQ(s.outputs.exports.size(), 1u);
  EXPECT_EQ(s.outputs.exports[0].fields, (std::vector<std::string>{"n0"}));
}

TEST(Outputs, WrongKeysSuggestTheNearest) {
  EXPECT_NE(error_of("[[figure]]\nfeild = \"dn2\"\n").find("did you mean figure.field?"), std::string::npos);
  EXPECT_NE(error_of("[[movie]]\nfsp = 30\n").find("did you mean movie.fps?"), std::string::npos);
  EXPECT_NE(error_of("[[export]]\nformt = \"npy\"\n").find("did you mean export.format?"), std::string::npos);
  EXPECT_NE(error_of("[[figur]]\nfield = \"dn2\"\n").find("did you mean [figure]?"), std::string::npos);
}

TEST(Outputs, BadValuesNameTheKey) {
  EXPECT_NE(error_of("[[figure]]\nslices = [0, -1]\n").find("figure[0].slices"), std::string::npos);
  EXPECT_NE(error_of("[[figure]]\ncolormap = \"jet\"\n").find("choose one of"), std::string::npos);
  EXPECT_NE(error_of("[[movie]]\nsize = \"big\"\n").find("1280x720"), std::string::npos);
  EXPECT_NE(error_of("[[export]]\nformat = \"csv\"\n").find("npy"), std::string::npos);
  EXPECT_NE(error_of("[figure]\nfield = \"dn2\"\n").find("[[figure]]"), std::string::npos);
}

TEST(Outputs, AreNotPhysics) {
  const auto a = scene::load_scene_text(kSmallBed, "a.toml");
  const auto b = scene::load_scene_text(
      kSmallBed + "[[figure]]\nfield = \"dn2\"\ncolormap = \"gray\"\n[[movie]]\n", "b.toml");
  EXPECT_EQ(scene::physics_hash(a), scene::physics_hash(b));
}

TEST(Outputs, DocsListEveryOutputKey) {
  std::ifstream in(std::string(VB_TEST_DATA) + "/../../docs/scenes.md");
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const auto& d : scene::output_key_docs())
    EXPECT_NE(ss.str().find("`" + d.key + "`"), std::string::npos)
        << d.key << " is not in docs/scenes.md: regenerate it with vibrobed keys --markdown > docs/scenes.md";
}

TEST(Plan, DisksOnlyMovieHasNoAccumulatorsAndNoReference) {
  const auto p = plan_of(kSmallBed + "[intruders]\ncount = 0\n[[movie]]\nseconds = 0.2\n");
  EXPECT_FALSE(p.stats);
  EXPECT_TRUE(p.observers.empty());
  EXPECT_FALSE(p.reference);
  EXPECT_EQ(p.memory_bytes, 0);
  ASSERT_EQ(p.trajectories.size(), 1u);
  EXPECT_EQ(p.trajectories[0].what, "movie");
  EXPECT_EQ(p.frames, 120);
}

TEST(Plan, DeltaFigureNeedsTheReferenceAndForceTheImpulse) {
  const auto p = plan_of("[[figure]]\nfield = \"dn2\"\n");
  EXPECT_TRUE(p.stats);
  ASSERT_TRUE(p.reference);
  EXPECT_FALSE(p.reference->cached());
  EXPECT_TRUE(mentions(p.unused, "intruder_impulse"));
  const auto f = plan_of("[[figure]]\nfield = \"force\"\n");
  EXPECT_FALSE(f.reference) << "the forces need no reference";
  EXPECT_FALSE(mentions(f.unused, "intruder_impulse"));
}

TEST(Plan, UnneededEffectsAreReportedUnused) {
  const auto p = plan_of(kSmallBed + "[stats]\nenabled = true\nreference = \"out/ref\"\n[[movie]]\n");
  EXPECT_FALSE(p.stats);
  EXPECT_TRUE(mentions(p.unused, "stats.enabled"));
  EXPECT_TRUE(mentions(p.unused, "stats.reference"));
}

// The phase slices of a cycle come from the world's parameters: the plan refuses a slice beyond them.
TEST(Plan, SliceBeyondTheCycleIsRefused) {
  try {
    plan_of("[[figure]]\nfield = \"dn2\"\nslices = [0, 20]\n");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("figure[0].slices: slice 20 is outside 0 … 19"), std::string::npos)
        << e.what();
  }
}

TEST(Plan, FieldOfTheWrongIntruderCountIsRefused) {
  try {
    plan_of("[intruders]\ncount = 2\n[[figure]]\nfield = \"dn1\"\n");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("intruders.count = 1"), std::string::npos) << e.what();
  }
}

// A map of rotation (K̄r, ΔKr) from a bed whose disks do not rotate would never be written: the figure or
// movie underlay asking for it is refused before the run, naming the fix; with friction both plan.
TEST(Plan, RotationMapsOfAFrictionlessBedAreRefused) {
  const std::string one = "[intruders]\ncount = 1\n";
  for (const std::string& out : {std::string("[[figure]]\nfield = \"dkr1\"\n"),
                                 std::string("[[movie]]\nseconds = 0.1\nunderlay = \"kr1\"\n")}) {
    try {
      plan_of(one + out);
      ADD_FAILURE() << "no error for " << out;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("set contact.friction > 0"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("K̄r"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(plan_of(one + "[contact]\nfriction = 0.3\n" + out)) << out;
  }
}

// The clustering figure, which `vibrobed render` draws for 3 or more intruders, is one the plan accepts for
// them too; fewer are refused naming the count. Maps of the quantity table's K̄z are figures like any other,
// and an unknown field's error lists them.
TEST(Plan, ClustersAndKzFiguresFollowTheQuantityTable) {
  const auto many = plan_of("[intruders]\ncount = 4\n[[figure]]\nfield = \"clusters\"\n");
  ASSERT_EQ(many.figures.size(), 1u);
  EXPECT_NE(many.figures[0].path.find("figures/clusters.png"), std::string::npos) << many.figures[0].path;
  try {
    plan_of("[intruders]\ncount = 2\n[[figure]]\nfield = \"clusters\"\n");
    FAIL() << "clusters of two intruders planned";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3 intruders or more"), std::string::npos) << e.what();
  }
  const auto kz = plan_of("[intruders]\ncount = 1\n[[figure]]\nfield = \"dkz1\"\n");
  EXPECT_TRUE(kz.reference) << "a Δ map needs the reference";
  // As a movie's underlay and in an export of two intruders' bins, as the analysis will write them.
  const auto under = plan_of("[intruders]\ncount = 1\n[[movie]]\nseconds = 0.2\nunderlay = \"dkz1\"\n");
  EXPECT_TRUE(under.reference);
  EXPECT_NO_THROW(
      plan_of("[stats]\nenabled = true\n[[export]]\nfields = [\"kz2_b3\", \"dkz2_b3\", \"kz0_z\"]\n"));
  try {
    plan_of("[[figure]]\nfield = \"kx2\"\n");
    FAIL() << "kx2 planned";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("n, k, p, kz, kr in the frame of 0, 1 or 2"), std::string::npos)
        << e.what();
  }
}

// The companion panels: the halo profile is of one intruder and needs the reference (Δn₁/n̄₀); the
// separation histogram is of two and needs none; the wrong count is refused naming intruders.count.
TEST(Plan, CompanionPanelsFollowTheIntruderCount) {
  const auto halo = plan_of("[intruders]\ncount = 1\n[[figure]]\nfield = \"halo_profile\"\n");
  EXPECT_TRUE(halo.reference);
  ASSERT_EQ(halo.figures.size(), 1u);
  EXPECT_NE(halo.figures[0].path.find("figures/halo_profile.png"), std::string::npos) << halo.figures[0].path;
  const auto sep = plan_of("[[figure]]\nfield = \"separation\"\n");
  EXPECT_FALSE(sep.reference) << "the separation time needs no reference";
  ASSERT_EQ(sep.figures.size(), 1u);
  EXPECT_NE(sep.figures[0].path.find("figures/separation.png"), std::string::npos) << sep.figures[0].path;
  for (const auto& [text, want] :
       {std::pair{"[intruders]\ncount = 2\n[[figure]]\nfield = \"halo_profile\"\n", "intruders.count = 1"},
        std::pair{"[intruders]\ncount = 1\n[[figure]]\nfield = \"separation\"\n", "intruders.count = 2"},
        std::pair{"[[figure]]\nfield = \"separation\"\nwidth = 250\n", "choose 300–8000"}}) {
    try {
      plan_of(text);
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }
}

TEST(Plan, ReferenceIsSharedAndIgnoresOutputsAndIntruders) {
  const std::string bed = "[stats]\nblock_cycles = 300\n";
  const auto one = plan_of(bed + "[intruders]\ncount = 1\n[[figure]]\nfield = \"dn1\"\n");
  const auto two = plan_of(bed +
                           "[intruders]\ncount = 2\n[contact]\nrestitution_host_intruder = 0.7\n"
                           "[[figure]]\nfield = \"dk2\"\ncolormap = \"gray\"\n");
  ASSERT_TRUE(one.reference && two.reference);
  EXPECT_EQ(one.reference->hash, two.reference->hash);
  const auto other_bed = plan_of(bed + "[drive]\ngamma = 6\n[[figure]]\nfield = \"dn2\"\n");
  EXPECT_NE(other_bed.reference->hash, one.reference->hash);
}

TEST(Plan, CostAndErrorScaleWithTheRunLength) {
  const auto a = plan_of("[run]\nseconds = 50\n[[figure]]\nfield = \"dn2\"\n");
  const auto b = plan_of("[run]\nseconds = 200\n[[figure]]\nfield = \"dn2\"\n");
  EXPECT_GT(b.trajectories[0].steps, 3 * a.trajectories[0].steps);
  EXPECT_NEAR(a.halo_depth_error / b.halo_depth_error, 2.0, 1e-9);
  EXPECT_GT(a.memory_bytes, 1e6);
}

// Every preset in assets/scenes parses and plans (field names fit the intruder count).
TEST(Plan, EveryPresetPlans) {
  const std::filesystem::path dir = std::string(VB_TEST_DATA) + "/../../assets/scenes";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    auto s = scene::load_scene_file(e.path().string());
    pipeline::PlanOptions o;
    o.root = testing::TempDir() + "/plan_root";
    for (auto& f : s.outputs.figures) {
      if (f.with.empty()) continue;
      // A second run for the inset that is not there yet is planned as a prerequisite (issue 27: the preset
      // plans on a fresh clone); here it stands in for out/paper-two.
      const std::string with = o.root + "/with_run";
      std::filesystem::create_directories(with + "/fields");
      std::filesystem::remove(with + "/fields/index.json");
      f.with = with;
      const pipeline::Plan missing = pipeline::make_plan(s, o.root + "/" + s.name, o);
      ASSERT_EQ(missing.prerequisites.size(), 1u);
      EXPECT_NE(missing.prerequisites[0].find(".with = '" + with + "'"), std::string::npos)
          << missing.prerequisites[0];
      std::ofstream(with + "/fields/index.json") << "[]\n";
    }
    const auto p = pipeline::make_plan(s, o.root + "/" + s.name, o);
    EXPECT_FALSE(s.outputs.empty());
    EXPECT_FALSE(p.trajectories.empty());
    EXPECT_GT(p.wall_s, 0);
    ++n;
  }
  EXPECT_GE(n, 10);
}

// The cost of a trajectory's steps, regime by regime: settling in pieces of Throughput::kSettlePiece (the
// last piece's rate for the rest of the settling), then the first driven cycles one by one, then the
// fluidised rate. dt = 0.05 s makes a piece 2 steps; 4 steps per cycle; settling 5 steps: [0, 2) at 1, [2, 5)
// at 2, [5, 9) at 10, [9, 13) at 20, then 3 ns per particle-step. The sums below are counted by hand.
TEST(Plan, StepsArePricedRegimeByRegime) {
  pipeline::Throughput t;
  t.ns_per_particle_step = 3;
  t.settle_ns = {1, 2};
  t.start_ns = {10, 20};
  EXPECT_DOUBLE_EQ(pipeline::steps_cost_ns(t, 5, 0.05, 4, 0, 20), 2 * 1 + 3 * 2 + 4 * 10 + 4 * 20 + 7 * 3);
  EXPECT_DOUBLE_EQ(pipeline::steps_cost_ns(t, 5, 0.05, 4, 3, 8), 2 * 2 + 4 * 10 + 2 * 20);  // a resumed run
  EXPECT_DOUBLE_EQ(pipeline::steps_cost_ns(t, 5, 0.05, 4, 13, 5), 5 * 3);
  EXPECT_DOUBLE_EQ(pipeline::steps_cost_ns(t, 5, 0.05, 4, 0, 0), 0);
  // A longer settling than was measured goes on at the last piece's rate; one without settling starts driven.
  EXPECT_DOUBLE_EQ(pipeline::steps_cost_ns(t, 9, 0.05, 4, 0, 9), 2 * 1 + 7 * 2);
  EXPECT_DOUBLE_EQ(pipeline::steps_cost_ns(t, 0, 0.05, 4, 0, 10), 4 * 10 + 4 * 20 + 2 * 3);
  // Nothing measured: every step at the one rate.
  pipeline::Throughput flat;
  flat.ns_per_particle_step = 7;
  EXPECT_DOUBLE_EQ(pipeline::steps_cost_ns(flat, 5, 0.05, 4, 0, 20), 20 * 7);
}

// A frictional scene's steps at the throughput's friction factor × the frictionless rate (kFrictionFactor
// until this machine measured its own), the observers' samples as they were.
TEST(Plan, AFrictionalBedIsPricedAtTheMeasuredFrictionRatio) {
  pipeline::Throughput t;
  t.ns_per_particle_step = 2;
  auto r = [](const std::string& mu) {
    return pipeline::resolve(scene::load_scene_text(
        "[bed]\nhosts = 100\nwidth = 0.02\n[contact]\nfriction = " + mu + "\n[run]\ncycles = 5\n", "<test>",
        {}));
  };
  const pipeline::Resolved off = r("0"), on = r("0.3");
  ASSERT_EQ(off.params.dt, on.params.dt);
  const std::int64_t end = 5 * off.params.steps_per_cycle();
  const double a = pipeline::trajectory_cost_ns(t, off, end, 0, 1000, false);
  EXPECT_DOUBLE_EQ(t.friction_factor, pipeline::Throughput::kFrictionFactor);
  EXPECT_DOUBLE_EQ(pipeline::trajectory_cost_ns(t, on, end, 0, 1000, false),
                   pipeline::Throughput::kFrictionFactor * a);
  t.friction_factor = 1.7;
  EXPECT_DOUBLE_EQ(pipeline::trajectory_cost_ns(t, on, end, 0, 1000, false), 1.7 * a);
  EXPECT_DOUBLE_EQ(pipeline::trajectory_cost_ns(t, off, end, 0, 1000, false), a);
  EXPECT_DOUBLE_EQ(a, 2.0 * 1000);
}

// This machine's friction factor, measured once and added to its cache, is read back with the rest; a cache
// without it, or measured at another μ, gives the stored one-machine factor until a frictional scene
// measures it.
TEST(Plan, TheFrictionFactorIsMeasuredOnceAndCached) {
  const std::string root = testing::TempDir() + "/friction_cache";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root + "/.cache");
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::string cache = root + "/.cache/throughput.json";
  nlohmann::json j = {{"host", host},
                      {"ns_per_particle_step", 2.5},
                      {"settle_ns", {4.0}},
                      {"settle_piece_s", 0.1},
                      {"start_ns", {7.0}},
                      {"effects_ns", 2.75},
                      {"sample_ns", nlohmann::json::object()},
                      {"frame_ms", 11},
                      {"frame_pixels", 518400},
                      {"movie_start_ms", 230},
                      {"movie_frame_ms", 18},
                      {"ffmpeg", !render::find_on_path("ffmpeg").empty()},
                      {"date", "test"}};
  std::ofstream(cache) << j.dump();
  pipeline::Throughput t = pipeline::read_throughput(root).value();
  EXPECT_FALSE(t.friction_measured);
  EXPECT_EQ(t.friction_factor, pipeline::Throughput::kFrictionFactor);
  j["friction_factor"] = 1.6;
  j["friction_mu"] = 0.5;
  std::ofstream(cache) << j.dump();
  EXPECT_FALSE(pipeline::read_throughput(root).value().friction_measured);
  pipeline::calibrate_friction(t, root);
  // The two beds' costs per particle-step: friction adds work to every contact, never removes it.
  EXPECT_GT(t.friction_factor, 1.0);
  EXPECT_LT(t.friction_factor, 6.0);
  const pipeline::Throughput back = pipeline::read_throughput(root).value();
  EXPECT_TRUE(back.friction_measured);
  EXPECT_EQ(back.friction_factor, t.friction_factor);
  EXPECT_EQ(back.ns_per_particle_step, 2.5);
}

// A throughput cached by an older vibrobed (one rate, no regimes, or nothing of what rides on a run) is
// measured again rather than trusted, as is one made with or without ffmpeg when that has changed since;
// one with everything is read back whole.
TEST(Plan, ThroughputCacheWithoutRegimesIsMeasuredAgain) {
  const std::string root = testing::TempDir() + "/throughput_cache";
  std::filesystem::create_directories(root + "/.cache");
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::string head = std::string("{\"host\": \"") + host + "\", \"ns_per_particle_step\": 2.5";
  const bool ffmpeg = !render::find_on_path("ffmpeg").empty();
  auto rides = [&](bool with_ffmpeg) {
    return std::string(
               ", \"effects_ns\": 2.75, \"sample_ns\": {\"lab\": 17, \"pair\": 16}, \"frame_ms\": 11, ") +
           "\"frame_pixels\": 518400, \"movie_start_ms\": 230, \"movie_frame_ms\": 18, \"ffmpeg\": " +
           (with_ffmpeg ? "true" : "false");
  };
  const std::string regimes = ", \"settle_ns\": [4, 16.5], \"settle_piece_s\": 0.1, \"start_ns\": [7, 2.2]";
  auto write = [&](const std::string& body) {
    std::ofstream(root + "/.cache/throughput.json") << head << body << "}\n";
  };
  write(", \"date\": \"old\"");
  EXPECT_FALSE(pipeline::read_throughput(root).has_value());
  write(regimes + ", \"date\": \"regimes only\"");
  EXPECT_FALSE(pipeline::read_throughput(root).has_value());
  write(regimes + rides(!ffmpeg));
  EXPECT_FALSE(pipeline::read_throughput(root).has_value());
  write(regimes + rides(ffmpeg) + ", \"date\": \"new\"");
  const auto t = pipeline::read_throughput(root);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->ns_per_particle_step, 2.5);
  EXPECT_EQ(t->settle_ns, (std::vector<double>{4, 16.5}));
  EXPECT_EQ(t->start_ns, (std::vector<double>{7, 2.2}));
  EXPECT_EQ(t->effects_ns, 2.75);
  EXPECT_EQ(t->sample_ns, (std::map<std::string, double>{{"lab", 17}, {"pair", 16}}));
  EXPECT_EQ(t->frame_ms, 11);
  EXPECT_EQ(t->movie_start_ms, 230);
  EXPECT_EQ(t->movie_frame_ms, 18);
  EXPECT_EQ(t->ffmpeg, ffmpeg);
  write(", \"settle_ns\": [], \"settle_piece_s\": 0.1, \"start_ns\": [7]" + rides(ffmpeg));
  EXPECT_FALSE(pipeline::read_throughput(root).has_value());
  // Pieces or frames of another size than this build's are not these.
  write(", \"settle_ns\": [4], \"settle_piece_s\": 0.2, \"start_ns\": [7]" + rides(ffmpeg));
  EXPECT_FALSE(pipeline::read_throughput(root).has_value());
  std::string other = rides(ffmpeg);
  other.replace(other.find("518400"), 6, "921600");
  write(regimes + other);
  EXPECT_FALSE(pipeline::read_throughput(root).has_value());
}

// A trajectory's cost is its steps' regimes, plus, where it keeps a ledger, the effects over exactly its
// measured cycles and a sample per phase slice of them.
TEST(Plan, TrajectoryCostAddsTheMeasuredWindow) {
  const pipeline::Resolved r = pipeline::resolve(scene::load_scene_text(
      kSmallBed + "[run]\ncycles = 4\nsettle_cycles = 2\n[stats]\nenabled = true\n", "s.toml"));
  const pipeline::Timeline tl = r.timeline();
  const std::int64_t total = tl.settle_steps + tl.measure_end, spc = r.params.steps_per_cycle();
  ASSERT_EQ(tl.measure_end - tl.measure_start, 4 * spc);
  pipeline::Throughput t;
  t.ns_per_particle_step = 3;
  const double plain = pipeline::trajectory_cost_ns(t, r, tl.measure_end, 0, total, false);
  EXPECT_DOUBLE_EQ(plain, pipeline::steps_cost_ns(t, tl.settle_steps, r.params.dt, spc, 0, total));
  t.effects_ns = 4;               // 1 ns more per particle-step over the 4 measured cycles
  t.sample_ns = {{"pair", 100}};  // the scene has two intruders
  const double samples = 4.0 * r.params.slices_per_cycle;
  EXPECT_DOUBLE_EQ(pipeline::trajectory_cost_ns(t, r, tl.measure_end, 0, total, true) - plain,
                   4.0 * spc * 1 + samples * 100);
  EXPECT_DOUBLE_EQ(pipeline::trajectory_cost_ns(t, r, tl.measure_end, 0, total, false) - plain,
                   samples * 100);
}

// An ensemble's wall time is its slowest machine's: the longest replica there, slowed when its replicas (and,
// on this machine, the other work) outnumber the cores. Replica k runs on rank k mod ranks.
TEST(Plan, EnsembleWallTimeIsTheSlowestMachine) {
  const std::uint64_t here = 1, there = 2;
  EXPECT_DOUBLE_EQ(pipeline::ensemble_wall_s({10, 10, 10}, {here}, 2, 0), 10 * 1.5);
  EXPECT_DOUBLE_EQ(pipeline::ensemble_wall_s({10, 10}, {here}, 2, 0), 10);
  EXPECT_DOUBLE_EQ(pipeline::ensemble_wall_s({10, 20, 10, 10}, {here, there}, 2, 0), 20);
  EXPECT_DOUBLE_EQ(pipeline::ensemble_wall_s({10, 20, 10, 10}, {here, there}, 2, 3), 10 * (3 + 2) / 2.0);
  EXPECT_DOUBLE_EQ(pipeline::ensemble_wall_s({10, 20, 10, 10}, {here, here}, 2, 0), 20 * 2);  // one machine
  EXPECT_DOUBLE_EQ(pipeline::ensemble_wall_s({10}, {}, 2, 0), 0);
}

// The machine's load is what other processes take between two readings of /proc/stat: busy jiffies (user,
// nice, system, irq, softirq, steal) over all of them, times the cores. Here 50 + 25 + 25 busy of 200.
TEST(Plan, LoadIsTheBusyShareOfTheCoresBetweenTwoReadings) {
  const std::string before = "cpu  100 0 50 800 10 0 0 40 0 0";
  EXPECT_DOUBLE_EQ(pipeline::busy_cores(before, "cpu  150 0 75 900 10 0 0 65 0 0", 2), 1.0);
  EXPECT_DOUBLE_EQ(pipeline::busy_cores(before, "cpu  100 0 50 900 10 0 0 40 0 0", 2), 0.0);  // all idle
  EXPECT_DOUBLE_EQ(pipeline::busy_cores(before, "cpu  200 0 50 800 10 0 0 40 0 0", 4), 4.0);  // all busy
  EXPECT_DOUBLE_EQ(pipeline::busy_cores(before, before, 2), 0.0);                         // no time passed
  EXPECT_DOUBLE_EQ(pipeline::busy_cores("", "cpu  150 0 75 900 10 0 0 65 0 0", 2), 0.0);  // unreadable
  const auto [load, cores] = pipeline::machine_load();
  EXPECT_GE(load, 0.0);
  EXPECT_LE(load, cores);
}

// The measured window and the movies, priced by hand. The window is steps [10, 30) of a run whose steps
// [done, done + count) are left: 3 ns per particle-step driven, 4 with the effects, a pair sample 50 ns per
// particle every 5 steps, a lab one 20.
TEST(Plan, MeasuredWindowAndMoviesArePriced) {
  pipeline::Throughput t;
  t.ns_per_particle_step = 3;
  t.effects_ns = 4;
  t.sample_ns = {{"pair", 50}, {"lab", 20}};
  const std::vector<std::string> pair = {"pair"};
  EXPECT_DOUBLE_EQ(pipeline::window_cost_ns(t, 10, 30, 0, 40, true, 5, pair), 20 * (4 - 3) + 20 / 5 * 50);
  EXPECT_DOUBLE_EQ(pipeline::window_cost_ns(t, 10, 30, 20, 40, true, 5, pair), 10 * (4 - 3) + 10 / 5 * 50);
  EXPECT_DOUBLE_EQ(pipeline::window_cost_ns(t, 10, 30, 30, 40, true, 5, pair), 0);  // the window is done
  EXPECT_DOUBLE_EQ(pipeline::window_cost_ns(t, 10, 30, 0, 40, false, 5, {"lab", "pair"}), 20 / 5 * (20 + 50));
  EXPECT_DOUBLE_EQ(pipeline::window_cost_ns(t, 10, 30, 0, 40, false, 5, {"clusters"}), 0);  // not measured
  pipeline::Throughput unmeasured;
  unmeasured.ns_per_particle_step = 3;
  EXPECT_DOUBLE_EQ(pipeline::window_cost_ns(unmeasured, 10, 30, 0, 40, true, 5, pair), 0);

  // 10 ms a frame of 960×540 and ffmpeg 0.2 s + 20 ms a frame: 90 of 100 frames of 1920×1080 (4× the pixels)
  // still to render, then all 100 encoded.
  t.frame_ms = 10;
  t.movie_start_ms = 200;
  t.movie_frame_ms = 20;
  t.ffmpeg = true;
  const pipeline::MovieCost c = pipeline::movie_cost_s(t, 90, 100, 1920, 1080, true);
  EXPECT_DOUBLE_EQ(c.frames_s, 90 * 10 * 4 * 1e-3);
  EXPECT_DOUBLE_EQ(c.encode_s, (200 + 100 * 20 * 4) * 1e-3);
  EXPECT_EQ(pipeline::movie_cost_s(t, 90, 100, 1920, 1080, false).encode_s, 0);  // movie.mp4 off
  EXPECT_EQ(pipeline::movie_cost_s(t, 0, 100, 1920, 1080, true).encode_s, 0);    // nothing left to do
  t.ffmpeg = false;
  EXPECT_EQ(pipeline::movie_cost_s(t, 90, 100, 1920, 1080, true).encode_s, 0);  // the run only prints how

  // In a plan: a movie riding on the run adds its frames and its encode to the run's estimate.
  pipeline::PlanOptions o;
  o.root = testing::TempDir() + "/plan_priced";
  o.cores = 2;
  const auto s =
      scene::load_scene_text(kSmallBed + "[intruders]\ncount = 0\n[[movie]]\nseconds = 0.2\n", "s.toml");
  o.throughput = t;
  o.throughput->ffmpeg = true;
  const pipeline::Plan with = pipeline::make_plan(s, o.root + "/run", o);
  o.throughput->frame_ms = 0;
  o.throughput->ffmpeg = false;
  const pipeline::Plan without = pipeline::make_plan(s, o.root + "/run", o);
  ASSERT_EQ(with.movies.size(), 1u);
  const pipeline::MovieJob& m = with.movies[0];
  const pipeline::MovieCost expect =
      pipeline::movie_cost_s(with.throughput, m.frames, m.frames, m.width, m.height, true);
  EXPECT_GT(expect.frames_s, 0);
  EXPECT_GT(expect.encode_s, 0);
  EXPECT_DOUBLE_EQ(with.trajectories[0].frames_wall_s, expect.frames_s);
  EXPECT_DOUBLE_EQ(with.trajectories[0].movie_wall_s, expect.encode_s);
  EXPECT_DOUBLE_EQ(with.trajectories[0].wall_s - without.trajectories[0].wall_s,
                   expect.frames_s + expect.encode_s);
  EXPECT_DOUBLE_EQ(without.trajectories[0].frames_wall_s, 0);
}

// issue 28 §5: movie.mp4 at crf 23 by default (crf 18 made the demo 8 Mb/s), and frames deleted after the
// encode when keep_frames = false — the plan says so, and a movie.mp4 without its frames counts as done.
TEST(Plan, MovieQualityAndKeepFrames) {
  const std::string bed = kSmallBed + "[intruders]\ncount = 0\n";
  EXPECT_NE(error_of("[[movie]]\ncrf = 52\n").find("movie[0].crf"), std::string::npos);
  EXPECT_NE(error_of("[[movie]]\nkeep_frames = 1\n").find("movie[0].keep_frames"), std::string::npos);
  const auto def = plan_of(bed + "[[movie]]\nseconds = 0.2\n");
  ASSERT_EQ(def.movies.size(), 1u);
  EXPECT_EQ(def.movies[0].spec.crf, 23);
  EXPECT_TRUE(def.movies[0].spec.keep_frames);
  EXPECT_TRUE(mentions(def.renders, "movie.mp4 (crf 23)"));
  EXPECT_FALSE(mentions(def.renders, "deleted"));
  EXPECT_EQ(pipeline::movie_sink_options(def.movies[0], {}, false).crf, 23);

  const std::string text = bed + "[[movie]]\nseconds = 0.2\ncrf = 30\nkeep_frames = false\n";
  const auto p = plan_of(text);
  EXPECT_TRUE(mentions(p.renders, "movie.mp4 (crf 30); the frames are deleted once movie.mp4 is made"));
  EXPECT_EQ(pipeline::movie_sink_options(p.movies[0], {}, false).crf, 30);
  EXPECT_FALSE(pipeline::movie_sink_options(p.movies[0], {}, false).keep_frames);
  EXPECT_FALSE(p.movies[0].complete());
  // A finished movie whose frames were deleted is not made again; with keep_frames = true it would be.
  const std::string dir = testing::TempDir() + "/plan_root/run";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/movie.mp4") << "x";
  EXPECT_TRUE(plan_of(text).movies[0].complete());
  EXPECT_TRUE(plan_of(text).trajectories[0].movies.empty());
  EXPECT_FALSE(plan_of(bed + "[[movie]]\nseconds = 0.2\n").movies[0].complete());
  std::filesystem::remove(dir + "/movie.mp4");
  // Without movie.mp4 there is nothing to delete the frames after: said, not silently ignored.
  EXPECT_TRUE(mentions(plan_of(bed + "[[movie]]\nseconds = 0.2\nmp4 = false\nkeep_frames = false\n").unused,
                       "keep_frames = false: no movie.mp4"));
}

// movie.layout = map or side_by_side draws the underlay: without one it is refused when the scene is loaded,
// naming both keys; with one it reaches the frame sink.
TEST(Plan, MapLayoutsNeedAnUnderlay) {
  for (const char* layout : {"map", "side_by_side"}) {
    const std::string e = error_of(std::string("[[movie]]\nlayout = \"") + layout + "\"\n");
    EXPECT_NE(e.find(std::string("movie[0].layout = '") + layout + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("movie[0].underlay is not set"), std::string::npos) << e;
  }
  EXPECT_NE(error_of("[[movie]]\nlayout = \"maps\"\n").find("movie[0].layout"), std::string::npos);
  const auto p =
      plan_of(kSmallBed + "[intruders]\ncount = 1\n[[movie]]\nseconds = 0.2\nunderlay = \"dn1\"\n" +
              "layout = \"side_by_side\"\n");
  ASSERT_EQ(p.movies.size(), 1u);
  const render::FrameSinkOptions so = pipeline::movie_sink_options(p.movies[0], {}, true);
  EXPECT_EQ(so.style.layout, render::MovieLayout::side_by_side);
  EXPECT_EQ(so.style.host_alpha, 1) << "beside the map the hosts need not be see-through";
  EXPECT_EQ(
      pipeline::movie_sink_options(plan_of(kSmallBed + "[[movie]]\n").movies[0], {}, false).style.layout,
      render::MovieLayout::particles);
  EXPECT_TRUE(mentions({pipeline::plan_text(p)}, "map | particles side by side"));
}

// The plan's text says what becomes of the frames, ffmpeg installed or not.
TEST(Plan, TextSaysWhatBecomesOfTheFrames) {
  const auto p = plan_of(kSmallBed +
                         "[intruders]\ncount = 0\n[[movie]]\nseconds = 0.2\ncrf = 28\nkeep_frames = false\n");
  const std::string text = pipeline::plan_text(p);
  if (render::find_on_path("ffmpeg").empty()) {
    EXPECT_NE(text.find("ffmpeg is not installed: no movie.mp4, so the frames are kept"), std::string::npos)
        << text;
  } else {
    EXPECT_NE(text.find("then ffmpeg makes movie.mp4 (crf 28"), std::string::npos) << text;
    EXPECT_NE(text.find("and the frames are deleted (keep_frames = false)"), std::string::npos) << text;
  }
}

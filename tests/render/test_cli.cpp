// The commands: `vibrobed render` from saved fields (same pixels as in-process, so the golden image applies),
// `vibrobed compare` exit codes, and one clear error for bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "golden.hpp"
#include "io/npy.hpp"
#include "synthetic/synthetic.hpp"

namespace {

struct CommandResult {
  int status;
  std::string output;
};

// `env` is a prefix of VAR=value settings, e.g. "GALLIUM_DRIVER=bogus ".
CommandResult run(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + std::string(VB_BINARY) + " " + args + " 2>&1";
  CommandResult r{-1, ""};
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string work(const char* name) {
  const std::string d = std::string(VB_OUTPUT_DIR) + "/cli/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

TEST(Cli, RenderDrawsSavedFieldsLikeTheGoldenFigure) {
  const std::string d = work("render");
  vb::io::write_fields(d + "/a", vb::synthetic::synthetic_fields(0.9));
  vb::io::write_fields(d + "/b", vb::synthetic::synthetic_fields(0.7));
  vb::test::write_summary(d + "/a", vb::test::golden_statistics(30, 3));
  vb::test::write_summary(d + "/b", vb::test::golden_statistics(5, 1));
  CommandResult r = run("render " + d + "/a --field dn1 --width 512 --out " + d + "/dn1.png");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("llvmpipe"), std::string::npos) << r.output;  // the renderer is logged
  vb::test::expect_golden("figure_dn1", vb::io::read_png(d + "/dn1.png"));
  r = run("render " + d + "/a --field force --with " + d + "/b --width 512 --height 340 --out " + d +
          "/f.png");
  ASSERT_EQ(r.status, 0) << r.output;
  vb::test::expect_golden("figure_force", vb::io::read_png(d + "/f.png"));
  // Without --field: every standard figure into DIR/figures/.
  r = run("render " + d + "/a --width 600");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"dn1", "dk1", "dn2_b3", "dk2_b3", "force"})
    EXPECT_TRUE(std::filesystem::exists(d + "/a/figures/" + f + ".png")) << f << "\n" << r.output;
}

// The companion panels from saved fields: the same pixels as the golden figures; a run without the field
// gets one clear error naming it.
TEST(Cli, RenderDrawsTheCompanionPanels) {
  const std::string d = work("panels");
  vb::io::write_fields(d + "/one", vb::synthetic::synthetic_halo_fields());
  vb::io::write_fields(d + "/two", vb::synthetic::synthetic_pair_fields());
  for (const char* run : {"/one", "/two"})
    vb::test::write_summary(d + run, vb::test::golden_statistics(15, 1));
  CommandResult r =
      run("render " + d + "/one --field halo_profile --width 512 --height 340 --out " + d + "/h.png");
  ASSERT_EQ(r.status, 0) << r.output;
  vb::test::expect_golden("figure_halo_profile", vb::io::read_png(d + "/h.png"));
  r = run("render " + d + "/two --field separation --width 512 --height 340");
  ASSERT_EQ(r.status, 0) << r.output;
  vb::test::expect_golden("figure_separation", vb::io::read_png(d + "/two/figures/separation.png"));
  r = run("render " + d + "/two --field halo_profile --out " + d + "/x.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no field 'dband1_rel_mean'"), std::string::npos) << r.output;
  std::size_t errors = 0;
  for (std::size_t p = r.output.find("error"); p != std::string::npos; p = r.output.find("error", p + 1))
    ++errors;
  EXPECT_EQ(errors, 1u) << r.output;
}

TEST(Cli, CompareExitsZeroWithinToleranceAndOneOutside) {
  const std::string d = work("compare");
  vb::io::Image a(20, 10, 3), b(20, 10, 3);
  b.at(5, 5)[0] = 30;
  vb::io::write_png(d + "/a.png", a);
  vb::io::write_png(d + "/a9.png", a, {9, false});
  vb::io::write_png(d + "/b.png", b);
  CommandResult r = run("compare " + d + "/a.png " + d + "/a9.png");
  EXPECT_EQ(r.status, 0) << r.output;  // decoded pixels, not bytes
  r = run("compare " + d + "/a.png " + d + "/b.png --diff " + d + "/diff.png");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("max channel difference 30"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 of 200 pixels differ"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(d + "/diff.png"));
  r = run("compare " + d + "/a.png " + d + "/b.png --rms 2 --max 30");
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(Cli, BadInputGetsOneClearError) {
  const std::string d = work("bad");
  vb::io::write_fields(d + "/a", vb::synthetic::synthetic_fields());
  std::FILE* f = std::fopen((d + "/junk.png").c_str(), "w");
  std::fputs("not a png", f);
  std::fclose(f);
  struct Case {
    std::string args, expect, env = "";
  };
  const Case cases[] = {
      {"render " + d + "/nowhere", "does not exist"},
      {"render " + d, "index.json does not exist"},
      {"render " + d + "/a --field dq1", "--field dq1 is not a field vibrobed draws"},
      {"render " + d + "/a --field dn1 --slices 0,40", "slice 40"},
      {"render " + d + "/a --field dn1 --colormap jet",
       "--colormap jet (figure.colormap) = 'jet' is not allowed"},
      {"compare " + d + "/junk.png " + d + "/junk.png", "not a readable PNG"},
      {"compare " + d + "/missing.png " + d + "/junk.png", "no such file"},
      {"render " + d + "/a --field dn1 --out " + d + "/x.png", "GALLIUM_DRIVER=bogus",
       "GALLIUM_DRIVER=bogus "},
  };
  for (const auto& c : cases) {
    const CommandResult r = run(c.args, c.env);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    std::size_t errors = 0;
    for (std::size_t p = r.output.find("error"); p != std::string::npos; p = r.output.find("error", p + 1))
      ++errors;
    EXPECT_EQ(errors, 1u) << c.args << "\n" << r.output;
  }
}

TEST(Cli, BenchRenderReportsFramesPerSecond) {
  const CommandResult r = run("bench render --frames 4 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key : {"\"render_fps\"", "\"png_fps\"", "\"figure_ms\"", "\"settings\"", "\"renderer\"",
                          "\"lp_num_threads\"", "\"frames_png\": 4"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
}

// The friction comparison reports both ways of pricing friction (each bed in its own state, and a
// frictionless copy of the frictional bed's state) and the beds' near pairs; timings are printed, never
// asserted.
TEST(Cli, BenchThroughputReportsFrictionOnTheSameState) {
  const CommandResult r =
      run("bench throughput --friction 0.3 --steps 2000 --settle-seconds 0.05 --warmup-cycles 1 --set "
          "bed.hosts=200 "
          "bed.width=0.04 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key :
       {"\"frictional_ns_per_particle_step\"", "\"same_state_frictionless_ns_per_particle_step\"",
        "\"same_state_ratio\"", "\"near_pairs_per_particle_frictional\"", "\"friction\": 0.3"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
}

TEST(Cli, MovieOfASmallBedResumesBySkippingFrames) {
  const std::string d = work("movie");
  const std::string scene = std::string(VB_SOURCE_DIR) + "/tests/data/small.toml";
  CommandResult r = run("movie " + scene + " --out " + d + " --seconds 0.0667 --size 320x180 --no-mp4");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("40 frames (40 rendered, 0 already there)"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(d + "/frames/frame_00039.png"));
  EXPECT_FALSE(std::filesystem::exists(d + "/frames/frame_00040.png"));
  std::filesystem::remove(d + "/frames/frame_00007.png");
  r = run("movie " + scene + " --out " + d + " --seconds 0.0667 --size 320x180 --no-mp4");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("40 frames (1 rendered, 39 already there)"), std::string::npos) << r.output;
  const vb::io::Image f = vb::io::read_png(d + "/frames/frame_00007.png");
  EXPECT_EQ(f.width, 320);
  EXPECT_EQ(f.height, 180);
  r = run("movie " + scene + " --out " + d + " --size 321x180");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("even"), std::string::npos) << r.output;
  r = run("movie " + scene + " --out " + d + " --rate 700");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--rate"), std::string::npos) << r.output;
}

TEST(Cli, MissingFontFallsBackToImGuisOwnWithAWarning) {
  const std::string d = work("font");
  vb::io::write_fields(d + "/a", vb::synthetic::synthetic_fields());
  const CommandResult r = run("render " + d + "/a --field dn1 --width 400 --out " + d + "/x.png",
                              "VIBROBED_FONT=" + d + "/none.ttf ");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning: font " + d + "/none.ttf not found"), std::string::npos) << r.output;
  EXPECT_EQ(vb::io::read_png(d + "/x.png").width, 400);
}

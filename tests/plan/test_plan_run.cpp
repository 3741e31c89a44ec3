// Outputs change what is produced, never the numbers: the same seed gives the same fields with or without an
// unrelated output; a finished run is reused, not redone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pipeline/run.hpp"

namespace fs = std::filesystem;

namespace {

// A tiny no-intruder bed: its statistics are the lab frame, so no reference run is involved.
const std::string kBed =
    "[bed]\nhosts = 60\nwidth = 0.04\n[intruders]\ncount = 0\n"
    "[run]\ncycles = 4\nsettle_seconds = 0.05\nsettle_cycles = 2\n";
const std::string kGrid = "block_cycles = 1\nheight = 0.03\n";

// One folder per test: CTest runs the tests of this file in parallel.
fs::path root() {
  return fs::path(testing::TempDir()) /
         ("plan_run_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run_text(const std::string& name, const std::string& text) {
  const fs::path scene = root() / (name + ".toml");
  std::ofstream(scene) << text;
  vb::pipeline::RunOptions o;
  o.scene_path = scene.string();
  o.out_dir = (root() / name).string();
  o.quiet = true;
  return vb::pipeline::run(o);
}

class PlanRun : public testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(root());
    fs::create_directories(root() / ".cache");
    // The throughput calibration is not under test: a cached value for this host keeps the plan from
    // measuring.
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    std::ofstream(root() / ".cache/throughput.json")
        << "{\"host\": \"" << host << "\", \"ns_per_particle_step\": 8.0, \"date\": \"test\"}\n";
  }
};

}  // namespace

TEST_F(PlanRun, UnrelatedOutputDoesNotChangeTheFields) {
  ASSERT_EQ(run_text("plain", kBed + "[stats]\nenabled = true\n" + kGrid), 0);
  ASSERT_EQ(run_text("export", kBed + "[stats]\n" + kGrid + "[[export]]\n[[export]]\nfields = [\"n0\"]\n"),
            0);
  int fields = 0;
  for (const auto& e : fs::directory_iterator(root() / "plain/fields")) {
    const fs::path other = root() / "export/fields" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    if (e.path().filename() == "index.json") {
      // The index also records the resolved scene (its name differs); the fields and the physics must not.
      const auto a = nlohmann::json::parse(slurp(e.path())), b = nlohmann::json::parse(slurp(other));
      EXPECT_EQ(a["fields"], b["fields"]);
      EXPECT_EQ(a["about"]["producer"]["physics_hash"], b["about"]["producer"]["physics_hash"]);
      EXPECT_EQ(a["about"]["conventions"], b["about"]["conventions"]);
      continue;
    }
    EXPECT_EQ(slurp(e.path()), slurp(other)) << e.path().filename() << " differs";
    if (e.path().extension() == ".npy") {
      ++fields;
      EXPECT_EQ(slurp(e.path()), slurp(root() / "export/export/npy" / e.path().filename()));
    }
  }
  EXPECT_GT(fields, 2);
  EXPECT_TRUE(fs::exists(root() / "export/plan.json"));
}

TEST_F(PlanRun, FinishedRunIsReused) {
  const std::string text = kBed + "[stats]\n" + kGrid + "[[export]]\n";
  ASSERT_EQ(run_text("again", text), 0);
  const std::string summary = slurp(root() / "again/summary.json");
  const auto stamp = fs::last_write_time(root() / "again/summary.json");
  ASSERT_EQ(run_text("again", text), 0);
  EXPECT_EQ(fs::last_write_time(root() / "again/summary.json"), stamp) << "the finished run was redone";
  EXPECT_EQ(slurp(root() / "again/summary.json"), summary);
}

TEST_F(PlanRun, SnapshotExportsNeedNoStatistics) {
  const std::string text = kBed +
                           "[[export]]\nformat = \"vtk\"\nseconds = 0.1\nrate = 30\n"
                           "[[export]]\nformat = \"lammps\"\nseconds = 0.1\nrate = 60\n";
  ASSERT_EQ(run_text("snap", text), 0);
  EXPECT_FALSE(fs::exists(root() / "snap/fields")) << "no output needed statistics";
  int vtp = 0;
  for (const auto& e : fs::directory_iterator(root() / "snap/export/vtk"))
    vtp += e.path().extension() == ".vtp";
  EXPECT_EQ(vtp, 4);  // 0.1 s at 30 per second, both ends included
  const std::string pvd = slurp(root() / "snap/export/vtk/particles.pvd");
  EXPECT_NE(pvd.find("particles_00003.vtp"), std::string::npos);
  const std::string vtp0 = slurp(root() / "snap/export/vtk/particles_00000.vtp");
  for (const char* a : {"Name=\"radius\"", "Name=\"velocity\"", "Name=\"species\"", "NumberOfPoints=\"60\""})
    EXPECT_NE(vtp0.find(a), std::string::npos) << a;
  const std::string dump = slurp(root() / "snap/export/lammps/dump.lammpstrj");
  std::size_t frames = 0;
  for (std::size_t at = dump.find("ITEM: TIMESTEP"); at != std::string::npos;
       at = dump.find("ITEM: TIMESTEP", at + 1))
    ++frames;
  EXPECT_EQ(frames, 7u);
}

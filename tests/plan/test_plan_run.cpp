// Outputs change what is produced, never the numbers: the same seed gives the same fields with or without an
// unrelated output; a finished run is reused, not redone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "pipeline/run.hpp"
#include "render/frame_sink.hpp"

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
    const std::string rates =
        std::string("\"ns_per_particle_step\": 8.0, \"settle_ns\": [8.0], \"settle_piece_s\": 0.1, ") +
        "\"start_ns\": [8.0], \"effects_ns\": 8.0, \"sample_ns\": {}, \"frame_ms\": 10, \"frame_pixels\": "
        "518400, " +
        "\"movie_start_ms\": 200, \"movie_frame_ms\": 20, \"ffmpeg\": " +
        (vb::render::find_on_path("ffmpeg").empty() ? "false" : "true");
    std::ofstream(root() / ".cache/throughput.json")
        << "{\"host\": \"" << host << "\", " << rates << ", \"date\": \"test\"}\n";
  }
};

}  // namespace

TEST_F(PlanRun, UnrelatedOutputDoesNotChangeTheFields) {
  ASSERT_EQ(run_text("plain", kBed + "[stats]\nenabled = true\n" + kGrid), 0);
  ASSERT_EQ(run_text("export", kBed + "[stats]\n" + kGrid + "[[export]]\n"), 0);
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

// [[export]] format = "vti": every map of the run as a VTK image per phase slice and a .pvd per map; a field
// that is no map is refused at plan time.
TEST_F(PlanRun, MapsExportAsVtkImages) {
  ASSERT_EQ(run_text("vti", kBed + "[stats]\n" + kGrid + "[[export]]\nformat = \"vti\"\n"), 0);
  const auto index = nlohmann::json::parse(slurp(root() / "vti/fields/index.json"));
  int maps = 0;
  std::string non_map;
  for (const auto& f : index["fields"]) {
    const auto& axes = f["axes"];
    if (axes.size() != 3 || axes[0]["name"] != "slice") {
      non_map = f["name"];
      EXPECT_FALSE(fs::exists(root() / "vti/export/vti" / (f["name"].get<std::string>() + ".pvd")));
      continue;
    }
    ++maps;
    const std::string name = f["name"];
    const std::size_t slices = axes[0]["coords"].size();
    EXPECT_TRUE(fs::exists(root() / "vti/export/vti" / (name + ".pvd"))) << name;
    char last[32];
    std::snprintf(last, sizeof last, "_%03zu.vti", slices - 1);
    const std::string vti = slurp(root() / "vti/export/vti" / (name + last));
    EXPECT_NE(vti.find("<VTKFile type=\"ImageData\""), std::string::npos) << name;
    EXPECT_NE(vti.find("WholeExtent=\"0 " + std::to_string(axes[2]["coords"].size() - 1) + " 0 " +
                       std::to_string(axes[1]["coords"].size() - 1) + " 0 0\""),
              std::string::npos)
        << vti.substr(0, 300);
    EXPECT_NE(vti.find("Name=\"" + name + "_error\""), std::string::npos);
  }
  EXPECT_GE(maps, 2);
  ASSERT_FALSE(non_map.empty());
  try {
    run_text("vti_bad",
             kBed + "[stats]\n" + kGrid + "[[export]]\nformat = \"vti\"\nfields = [\"" + non_map + "\"]\n");
    ADD_FAILURE() << "a field that is no map was exported as an image";
  } catch (const vb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("export[0].fields: '" + non_map + "' is not a map"),
              std::string::npos)
        << e.what();
  }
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
  // One time origin (the drive's start) for both formats, the drive step and time in the dump.
  // The first snapshot is at the start of measurement, 2 settling cycles (1/15 s) after the drive started.
  EXPECT_EQ(dump.rfind("ITEM: UNITS\nsi\nITEM: TIME\n0.066666666666666666\nITEM: TIMESTEP\n27400\n", 0), 0u)
      << dump.substr(0, 200);
  // The force each particle felt (m·a), LAMMPS's column names; height is y. A host in free flight (touching
  // neither another disk, across the periodic seam too, nor the floor, the box's y lower bound) feels its
  // weight alone: fx exactly 0, and fy/r² one negative number for every such host (m ∝ r²).
  EXPECT_NE(dump.find("ITEM: ATOMS id type x y z vx vy vz fx fy fz radius\n"), std::string::npos);
  std::istringstream in(dump);
  std::string line;
  std::vector<double> weight_per_r2;
  int touching = 0;
  while (std::getline(in, line)) {
    if (line != "ITEM: NUMBER OF ATOMS") continue;
    std::size_t n = 0;
    double x_lo, width, floor_z, top, z_lo, z_hi;
    in >> n >> std::ws;
    std::getline(in, line);  // ITEM: BOX BOUNDS
    in >> x_lo >> width >> floor_z >> top >> z_lo >> z_hi >> std::ws;
    std::getline(in, line);  // ITEM: ATOMS
    std::vector<std::array<double, 12>> a(n);
    for (auto& r : a)
      for (double& v : r) in >> v;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(a[i][10], 0);  // fz: the third component
      bool free = a[i][3] - a[i][11] > floor_z;
      for (std::size_t j = 0; j < n && free; ++j) {
        if (j == i) continue;
        double dx = std::fabs(a[i][2] - a[j][2]);
        dx = std::min(dx, width - dx);
        free = std::hypot(dx, a[i][3] - a[j][3]) > a[i][11] + a[j][11];
      }
      if (!free) {
        ++touching;
      } else if (a[i][1] == 1) {  // a host (an intruder may be of another density)
        EXPECT_EQ(a[i][8], 0) << "a disk in free flight felt a horizontal force";
        weight_per_r2.push_back(a[i][9] / (a[i][11] * a[i][11]));
      }
    }
  }
  EXPECT_GT(touching, 0);
  ASSERT_FALSE(weight_per_r2.empty()) << "no host in free flight in 7 snapshots";
  for (double w : weight_per_r2) {
    EXPECT_LT(w, 0);
    EXPECT_NEAR(w, weight_per_r2[0], 1e-9 * std::fabs(weight_per_r2[0]));
  }
  EXPECT_NE(pvd.find("timestep=\"0.066666666666666666\" file=\"particles_00000.vtp\""), std::string::npos)
      << pvd;
  EXPECT_NE(vtp0.find("Name=\"id\""), std::string::npos);
  EXPECT_NE(vtp0.find("Name=\"floor_z\""), std::string::npos);
  EXPECT_NE(vtp0.find("<AppendedData encoding=\"raw\">"), std::string::npos) << "binary by default";
  // Every run writes its plan and summary, an export-only scene too.
  EXPECT_TRUE(fs::exists(root() / "snap/plan.json"));
  EXPECT_TRUE(fs::exists(root() / "snap/summary.json"));
}

// A scene with statistics, a movie inside the measured window and an export simulates one trajectory (plus
// the reference): the movie and the snapshots ride on the statistics run. Frames made on it are the frames a
// separate pass of the same scene makes (the statistics' effects leave the trajectory bit-identical).
TEST_F(PlanRun, OutputsRideOnTheStatisticsRunAndEqualASeparatePass) {
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  const std::string text =
      "[bed]\nhosts = 60\nwidth = 0.04\n[intruders]\ncount = 1\n"
      "[run]\ncycles = 6\nsettle_seconds = 0.05\nsettle_cycles = 2\n[stats]\n" +
      kGrid +
      "[[figure]]\nfield = \"dn1\"\nwidth = 400\n"
      "[[movie]]\nstart = 0.1\nseconds = 0.0334\nsize = \"160x90\"\nunderlay = \"dk1\"\n"
      "underlay_statistics = \"running\"\nunderlay_cycles = 1\nmp4 = false\n"
      "[[export]]\nformat = \"vtk\"\nseconds = 0.1\n";
  ASSERT_EQ(run_text("ride", text), 0);
  const nlohmann::json plan = nlohmann::json::parse(slurp(root() / "ride/plan.json"));
  std::int64_t steps = 0;
  int simulated = 0;
  for (const auto& r : plan["runs"]) {
    if (r["skipped"].get<bool>()) continue;
    ++simulated;
    steps += r["steps"].get<std::int64_t>();
    EXPECT_NE(r["kind"], "pass") << r.dump();
    if (r["kind"] == "primary") {
      EXPECT_EQ(r["rides"], nlohmann::json({"movie 0", "export 0"})) << r.dump();
    }
  }
  EXPECT_EQ(simulated, 2) << "the statistics run and its reference, nothing else";
  EXPECT_EQ(plan["steps"].get<std::int64_t>(), steps);
  const nlohmann::json summary = nlohmann::json::parse(slurp(root() / "ride/summary.json"));
  EXPECT_EQ(summary["steps"].get<std::int64_t>(), plan["runs"][0]["steps"].get<std::int64_t>());
  EXPECT_TRUE(fs::exists(root() / "ride/figures/dn1.png"));
  const fs::path frames = root() / "ride/frames";
  std::vector<std::string> rode;
  for (int i = 0; i < 20; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    ASSERT_TRUE(fs::exists(frames / name)) << name;
    rode.push_back(slurp(frames / name));
  }
  EXPECT_FALSE(fs::exists(frames / "frame_00020.png"));
  // Some frames lost: the finished run is not redone; a pass re-simulates the scene and its statistics for
  // them (the running underlay), and they come back bit for bit.
  for (int i : {0, 13, 19}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    fs::remove(frames / name);
  }
  const auto stamp = fs::last_write_time(root() / "ride/summary.json");
  ASSERT_EQ(run_text("ride", text), 0);
  EXPECT_EQ(fs::last_write_time(root() / "ride/summary.json"), stamp) << "the finished run was redone";
  const nlohmann::json again = nlohmann::json::parse(slurp(root() / "ride/plan.json"));
  EXPECT_EQ(again["runs"].back()["kind"], "pass");
  for (int i = 0; i < 20; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    EXPECT_EQ(slurp(frames / name), rode[i]) << name << " differs from the frame made on the statistics run";
  }
}

// A two-intruder map figure without a bin draws the bin nearest 3–4 D that has maps, and is named after it
// (figures/dn2_b<K>.png, as `vibrobed render` names it); the plan, made before the run, says so.
TEST_F(PlanRun, AnAutoBinnedFigureIsNamedAfterTheBinItDraws) {
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  const std::string text =
      "[bed]\nhosts = 60\nwidth = 0.04\n[intruders]\ncount = 2\npositions = [[0.01, 0.01], [0.024, 0.01]]\n"
      "[run]\ncycles = 6\nsettle_seconds = 0.05\nsettle_cycles = 2\n[stats]\n" +
      kGrid + "max_separation = 0.018\n[[figure]]\nfield = \"dn2\"\nwidth = 400\n";
  ASSERT_EQ(run_text("binned", text), 0);
  const nlohmann::json plan = nlohmann::json::parse(slurp(root() / "binned/plan.json"));
  ASSERT_EQ(plan["figures"].size(), 1u) << plan.dump();
  EXPECT_NE(plan["figures"][0]["file"].get<std::string>().find("figures/dn2_b<3–4 D>.png"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(root() / "binned/figures/dn2.png"));
  int drawn = 0;
  for (const auto& e : fs::directory_iterator(root() / "binned/figures")) {
    const std::string name = e.path().filename().string();
    ASSERT_EQ(name.rfind("dn2_b", 0), 0u) << name;
    // The bin it is named after is one the run has maps for.
    const std::string field = name.substr(0, name.size() - 4);
    EXPECT_TRUE(fs::exists(root() / ("binned/fields/" + field + ".npy"))) << field;
    ++drawn;
  }
  EXPECT_EQ(drawn, 1);
}

// An ensemble's estimate prices what its replicas' folders still lack: all of it before they run, nothing
// once they have finished, and the further cycles of a longer run after that (CPU time: the wall time also
// follows the machine's load of the moment).
TEST_F(PlanRun, EnsembleEstimateCountsWhatTheFoldersHold) {
  const fs::path scene = root() / "set.toml";
  std::ofstream(scene) << kBed << "[stats]\nenabled = true\n" << kGrid;
  const vb::scene::SceneDef s = vb::pipeline::load_scene(scene.string(), {});
  const std::string dir = (root() / "set").string();
  const vb::pipeline::ReplicaSet set{vb::pipeline::resolve(s), dir, 2};
  const double fresh = vb::pipeline::ensemble_estimate(set, {0}, true).cpu_s;
  EXPECT_GT(fresh, 0);
  EXPECT_DOUBLE_EQ(vb::pipeline::ensemble_estimate(set, {0}, false).cpu_s, fresh);
  vb::pipeline::RunOptions o;
  o.scene_path = scene.string();
  o.out_dir = dir;
  o.quiet = true;
  o.replicas = 2;
  ASSERT_EQ(vb::pipeline::run(o), 0);
  EXPECT_EQ(vb::pipeline::ensemble_estimate(set, {0}, true).cpu_s, 0);
  EXPECT_DOUBLE_EQ(vb::pipeline::ensemble_estimate(set, {0}, false).cpu_s, fresh);  // not resumed: all again
  vb::scene::SceneDef longer = s;
  longer.cycles = 8;
  const vb::pipeline::ReplicaSet more{vb::pipeline::resolve(longer), dir, 2};
  const double rest = vb::pipeline::ensemble_estimate(more, {0}, true).cpu_s;
  EXPECT_GT(rest, 0);
  EXPECT_LT(rest, vb::pipeline::ensemble_estimate(more, {0}, false).cpu_s);
}

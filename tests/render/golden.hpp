#pragma once
// Golden-image checks: compare a rendered image with tests/golden/NAME.png through the project's compare
// code. On a mismatch the actual, expected and diff images are written to VB_OUTPUT_DIR/golden/ in the build
// tree. VB_REGENERATE=1 (scripts/regenerate) writes the actual image as the new golden instead.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/atomic_file.hpp"
#include "io/png.hpp"
#include "regenerate.hpp"
#include "render/canvas.hpp"
#include "render/compare.hpp"
#include "render/field_set.hpp"
#include "render_test_paths.hpp"

namespace vb::test {

// Images of the same inputs differ only where llvmpipe's arithmetic differs between CPUs (a level or two on
// anti-aliased edges): a changed layer, shifted text or missing marker exceeds both numbers by far.
inline constexpr render::Tolerance kGoldenTolerance{0.5, 48};

// One canvas per test process (gtest_discover_tests runs each test in its own process).
inline render::Canvas& canvas() {
  static render::Canvas c;
  return c;
}

// What the golden figures' footers say (read_run_statistics' fields): `blocks` of 50 cycles at 30 Hz from
// `runs` replicas. The 0.9 fields are a merged ensemble (30 blocks, 3 replicas), the 0.7 fields one short run
// (5 blocks: a first look), the companion panels' one run of 15 blocks.
inline render::RunStatistics golden_statistics(int blocks, int runs) {
  render::RunStatistics s;
  s.block_cycles = 50;
  s.cycles = 50.0 * blocks;
  s.period_s = 1.0 / 30;  // s
  s.blocks = blocks;
  s.runs = runs;
  return s;
}
// DIR/summary.json holding those statistics, as a run writes them (stats.block_cycles, stats.scalars), so
// that `vibrobed render DIR` draws the golden figure's footer.
inline void write_summary(const std::string& dir, const render::RunStatistics& s) {
  char b[256];
  std::snprintf(b, sizeof b,
                "{\"stats\": {\"block_cycles\": %g, \"scalars\": {\"cycles\": {\"value\": %g}, "
                "\"blocks\": {\"value\": %d}, \"runs\": {\"value\": %d}}}}\n",
                s.block_cycles, s.cycles, s.blocks, s.runs);
  io::write_file_atomic(dir + "/summary.json", std::string_view(b));
}

inline void expect_golden(const std::string& name, const io::Image& actual) {
  ASSERT_LE(std::max(actual.width, actual.height), 512) << "golden images are at most 512 px";
  const std::string golden = std::string(VB_GOLDEN_DIR) + "/" + name + ".png";
  if (regenerate()) {
    io::write_png(golden, actual, {9, false});
    std::printf("updated %s\n", golden.c_str());
    return;
  }
  const std::string out = std::string(VB_OUTPUT_DIR) + "/golden";
  std::filesystem::create_directories(out);
  if (!std::filesystem::exists(golden)) {
    io::write_png(out + "/" + name + ".actual.png", actual);
    FAIL() << "no golden image " << golden << "; the actual one is " << out << "/" << name
           << ".actual.png; run scripts/regenerate after checking it";
  }
  const io::Image expected = io::read_png(golden);
  io::Image diff;
  const render::CompareResult r = render::compare_images(actual, expected, &diff);
  if (!render::within(r, kGoldenTolerance)) {
    io::write_png(out + "/" + name + ".actual.png", actual);
    io::write_png(out + "/" + name + ".expected.png", expected);
    if (r.same_size) io::write_png(out + "/" + name + ".diff.png", diff);
    ADD_FAILURE() << name << ": " << (r.same_size ? "" : "size differs; ") << "RMS " << r.rms << ", max "
                  << r.max_diff << ", " << r.differing << " of " << r.pixels
                  << " pixels differ (tolerance RMS " << kGoldenTolerance.rms << ", max "
                  << kGoldenTolerance.max << "); images in " << out << "/" << name
                  << ".{actual,expected,diff}.png";
  }
}

}  // namespace vb::test

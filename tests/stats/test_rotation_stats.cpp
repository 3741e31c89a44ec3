// Issue 25 §3: the rotational kinetic energy per pixel, K_r = Σ ½ I ω² with I = ½ m r², as a map quantity
// (stem "kr") of rotating beds only: exact values in the lab map, its profile and the fields kr0 / kr0_z;
// a frictionless bed accumulates three components, has no kr field and no note about one; a rotating set
// keeps its fourth component through a save and load and goes on accumulating; a rotating set fed a sample
// without ω is an internal error.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.hpp"
#include "helpers.hpp"
#include "stats/analysis.hpp"
#include "stats/observers.hpp"
#include "stats/stats_set.hpp"
#include "synthetic.hpp"

using namespace vb;
using stats::Config;

namespace {

// Three hosts (r = 1 mm, m = 3 g: synthetic.hpp): two in pixel (column 1, row 2) spinning at 40 and −10
// rad/s, one in (9, 0) at rest.
struct SpinningBed {
  test::SyntheticBed bed;
  std::vector<double> omega{40.0, -10.0, 0.0};  // rad/s
  SpinningBed() {
    bed.host(0.0030, 0.0050, 0.2, -0.5);
    bed.host(0.0039, 0.0041, 0.0, 0.3);
    bed.host(0.0195, 0.0001, 0.1, 0.0);
  }
  dem::Sample sample(int slice, bool rotates) const {
    dem::Sample s = bed.sample(slice);
    if (rotates) s.omega = omega;
    return s;
  }
};

// ¼ m r² Σ ω² of the pixel's two hosts (J): 0.25 · 0.003 kg · 1e-6 m² · (1600 + 100) s⁻² = 1.275e-6 J.
constexpr double kPixelKr = 0.25 * 0.003 * 1e-6 * 1700.0;

Config lab(bool rotates) {
  Config c = test::small_config({.lab = true}, 0);
  c.rotates = rotates;
  return c;
}

std::vector<unsigned char> bytes_of(const stats::StatsSet& s) {
  ByteWriter w;
  s.save(w);
  return w.data();
}

}  // namespace

TEST(RotationStats, LabFrameAccumulatesTheRotationalEnergyExactly) {
  const Config c = lab(true);
  stats::StatsSet set(c);
  const SpinningBed b;
  for (int blk = 0; blk < 2; ++blk) {
    set.observe(b.sample(3, true), blk);
    set.close_block();
  }
  const auto& m = set.lab()->map();
  ASSERT_EQ(m.components(), 4u);
  const std::size_t p = 2 * c.nx + 1;
  EXPECT_DOUBLE_EQ(m.estimate(3, p, 3).mean, kPixelKr);
  EXPECT_DOUBLE_EQ(m.estimate(3, 9, 3).mean, 0.0);
  EXPECT_DOUBLE_EQ(m.estimate(3, p, 2).mean, 0.5 * 0.003 * 0.34);  // K_z untouched by the new row
  EXPECT_DOUBLE_EQ(set.lab()->profile().estimate(3, 2, 3).mean, kPixelKr / c.nx);
  const stats::Analysis a = stats::analyse(set, nullptr);
  const Field* kr = a.find("kr0");
  const Field* krz = a.find("kr0_z");
  ASSERT_TRUE(kr && krz);
  EXPECT_EQ(kr->units, "µJ per pixel");
  EXPECT_NEAR(kr->value[kr->offset({3, 2, 1})], 1e6 * kPixelKr, 1e-12);
  EXPECT_NEAR(krz->value[krz->offset({3, 2})], 1e6 * kPixelKr / c.nx, 1e-12);
}

TEST(RotationStats, AFrictionlessBedHasNoRotationRowNoFieldNoNote) {
  stats::StatsSet set(lab(false));
  const SpinningBed b;
  for (int blk = 0; blk < 2; ++blk) {
    set.observe(b.sample(3, false), blk);
    set.close_block();
  }
  EXPECT_EQ(set.lab()->map().components(), 3u);
  const stats::Analysis a = stats::analyse(set, nullptr);
  EXPECT_EQ(a.find("kr0"), nullptr);
  EXPECT_EQ(a.find("kr0_z"), nullptr);
  EXPECT_NE(a.find("kz0"), nullptr);
  for (const std::string& n : a.notes) EXPECT_EQ(n.find("K̄r"), std::string::npos) << n;
}

TEST(RotationStats, ARotatingSetKeepsItsRowThroughSaveAndLoad) {
  stats::StatsSet whole(lab(true)), part(lab(true));
  const SpinningBed b;
  for (int blk = 0; blk < 3; ++blk) {
    whole.observe(b.sample(3, true), blk);
    part.observe(b.sample(3, true), blk);
    if (blk == 1) {  // the saved configuration does not say it rotates: the maps do
      const auto bytes = bytes_of(part);
      ByteReader r(bytes.data(), bytes.size(), "test");
      part = stats::StatsSet::load(r);
      EXPECT_TRUE(part.config().rotates);
      EXPECT_EQ(part.cannot_continue(), "");
    }
    whole.close_block();
    part.close_block();
  }
  EXPECT_EQ(bytes_of(part), bytes_of(whole));
}

TEST(RotationStats, ARotatingSetRefusesASampleWithoutOmega) {
  stats::StatsSet set(lab(true));
  const SpinningBed b;
  EXPECT_THROW(set.observe(b.sample(3, false), 0), InternalError);
}

// The paper's measures derived from Fields (stats/measures.hpp) on hand-made fields with known answers: the
// halo next to one intruder, its range and the excess further out; the EOS force over the MD window, over the
// rows of the intruder's height, and the clip counts at the force pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "stats/measures.hpp"
#include "synthetic.hpp"

using namespace vb;

namespace {

stats::Config wide_config(stats::Observers obs, int intruders) {
  stats::Config c = test::small_config(obs, intruders);
  c.width = 0.2;
  c.derive(0.02, 0);
  return c;
}

Axis x_axis(const stats::Config& c) {
  Axis a{"x", "m", {}, ""};
  for (int i = 0; i < c.nx; ++i) a.coords.push_back(c.rel_x_centre(i));
  return a;
}
Axis slice_axis(const stats::Config& c) {
  Axis a{"slice", "", {}, ""};
  for (int k = 0; k < c.slices; ++k) a.coords.push_back(k);
  return a;
}

}  // namespace

TEST(Measures, HaloNextToTheIntruderItsRangeAndTheExcess) {
  const stats::Config c = wide_config({.single = true}, 1);
  // Δn₁/n̄₀ per column: −4 % up to |x| = 14 mm, then +1 % (σ = 0.002 each): the depletion next to the intruder
  // (columns 6 and 8 mm, both sides) is −4 %, the zero crossing lies halfway between 14 and 16 mm, the excess
  // at 3–6 D (18 … 36 mm) is +1 %.
  auto profile = [](double x) { return std::fabs(x) <= 0.0141 ? -0.04 : 0.01; };
  stats::Analysis a;
  Field rel{"dband1_rel", "", "", {slice_axis(c), x_axis(c)}, {}, {}, 100, 10, {}};
  Field mean{"dband1_rel_mean", "", "", {x_axis(c)}, {}, {}, 100, 10, {}};
  for (int k = 0; k < c.slices; ++k)
    for (int i = 0; i < c.nx; ++i) {
      rel.value.push_back(profile(c.rel_x_centre(i)) * (k == 5 ? 2 : 1));
      rel.error.push_back(0.002);
    }
  for (int i = 0; i < c.nx; ++i) {
    mean.value.push_back(profile(c.rel_x_centre(i)));
    mean.error.push_back(0.002);
  }
  a.fields = {rel, mean};
  stats::add_paper_measures(a, c);
  const stats::Scalar* dep = a.scalar("halo_band_depletion");
  ASSERT_TRUE(dep);
  EXPECT_NEAR(dep->value, -0.04, 1e-12);
  EXPECT_NEAR(dep->error, 0.002 / 2, 1e-12);  // four columns
  const Field* per_slice = a.find("halo_band_depletion");
  ASSERT_TRUE(per_slice);
  EXPECT_NEAR(per_slice->value[5], -0.08, 1e-12);
  EXPECT_NEAR(per_slice->value[0], -0.04, 1e-12);
  const stats::Scalar* range = a.scalar("halo_band_range");
  ASSERT_TRUE(range);
  // Crossing between −0.04 at 14 mm and +0.01 at 16 mm: 14 + 2 · 0.04/0.05 = 15.6 mm.
  EXPECT_NEAR(range->value, 0.0156, 1e-9);
  EXPECT_GT(range->error, 0);
  const stats::Scalar* exc = a.scalar("halo_band_excess");
  ASSERT_TRUE(exc);
  EXPECT_NEAR(exc->value, 0.01, 1e-12);
  // The columns: the first one entirely beyond the contact distance 4 mm is the 6 mm one.
  const auto cols = stats::columns_within(c, 0.004, 0.010);
  ASSERT_EQ(cols.size(), 2u);
  EXPECT_NEAR(c.rel_x_centre(cols[0]), 0.006, 1e-12);
}

TEST(Measures, EosForceOverTheWindowOverTheRowsAndTheClip) {
  const stats::Config c = wide_config({.pair = true}, 2);
  stats::Analysis a;
  const int bins = 4;
  Field feos{
      "force_eos", "", "intruder weights", {Axis{"bin", "", {0, 1, 2, 3}, ""}, slice_axis(c)}, {}, {}, 0,
      0,           {}};
  for (int b = 0; b < bins; ++b)
    for (int k = 0; k < c.slices; ++k) {
      feos.value.push_back(b == 3 ? k : NAN);
      feos.error.push_back(b == 3 ? 0.3 : NAN);
    }
  a.fields.push_back(feos);
  // Bin 3's maps: P = 10 N/m left of the intruder and 4 N/m right of it in the rows of its height (z = 9 mm:
  // rows 3, 4, 5 have centres within 3 mm); n̄ above the clip in one of those pixels at slice 2.
  Axis z{"z", "m", {}, ""};
  for (int r = 0; r < c.nz; ++r) z.coords.push_back(c.z_centre(r));
  Field p2{"p2_b3", "", "N/m", {slice_axis(c), z, x_axis(c)}, {}, {}, 0, 0, {}};
  Field n2 = p2;
  n2.name = "n2_b3";
  p2.value.assign(p2.size(), 1.0);
  p2.error.assign(p2.size(), 0.5);
  n2.value.assign(n2.size(), 0.5);
  n2.error.assign(n2.size(), 0.01);
  const int off = c.eos_offset();
  for (int k = 0; k < c.slices; ++k)
    for (int r = 3; r <= 5; ++r) {
      p2.value[p2.offset({std::size_t(k), std::size_t(r), std::size_t(c.half() - off)})] = 10;
      p2.value[p2.offset({std::size_t(k), std::size_t(r), std::size_t(c.half() + off)})] = 4;
    }
  n2.value[n2.offset({2, 5, std::size_t(c.half() + off)})] = 1.15;
  Field zl{"intruder_z_b3",
           "",
           "m",
           {slice_axis(c)},
           std::vector<double>(c.slices, 0.009),
           std::vector<double>(c.slices, 1e-4),
           0,
           0,
           {}};
  a.fields.push_back(p2);
  a.fields.push_back(n2);
  a.fields.push_back(zl);
  stats::add_paper_measures(a, c);

  const Field* w = a.find("force_eos_window");
  ASSERT_TRUE(w);
  // The trapezoid ½ (F(k−1) + F(k)), cyclic: ½ (19 + 0) at k = 0, k − ½ elsewhere; errors ½ √2 σ.
  EXPECT_NEAR(w->value[w->offset({3, 0})], 9.5, 1e-12);
  EXPECT_NEAR(w->value[w->offset({3, 7})], 6.5, 1e-12);
  EXPECT_NEAR(w->error[w->offset({3, 7})], 0.3 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(w->attrs.at("window_phase_offset_slices"), -0.5);
  const Field* rows = a.find("force_eos_rows");
  ASSERT_TRUE(rows);
  const double scale = c.intruder_diameter / c.intruder_weight();
  EXPECT_NEAR(rows->value[rows->offset({3, 4})], (10 - 4) * scale, 1e-9);
  // Three rows per side, σ = 0.5 each: σ_side = 0.5/√3, the difference √2 of it.
  EXPECT_NEAR(rows->error[rows->offset({3, 4})], 0.5 * std::sqrt(2.0 / 3.0) * scale, 1e-9);
  const Field* rmean = a.find("force_eos_rows_mean");
  EXPECT_NEAR(rmean->value[3], (10 - 4) * scale, 1e-9);
  // The clip: the paper's pixel is row 4 (z = 9 mm), so never; the rows variant sees the one pixel.
  EXPECT_EQ(a.find("eos_clip_fired")->value[3], 0);
  EXPECT_EQ(a.find("eos_clip_fired_rows")->value[3], 1);
  EXPECT_EQ(a.scalar("eos_clip_fired_rows")->samples, 2.0 * 3 * c.slices);
}

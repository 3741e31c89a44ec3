// The intruders' occupancy mask (core/occupancy.hpp), the one rule behind figures, movie underlays, the
// viewer and the occupied1 / occupied2_b<K> fields: a hand-made frame with a covered disk, a 5 % halo and a
// detached 20 % dip, where the answer is known pixel by pixel.
#include <gtest/gtest.h>

#include <cmath>

#include "core/occupancy.hpp"

using vb::Field;
using vb::fields::OccupancyInput;

namespace {
constexpr double kPx = 2e-3;  // m

// One slice, 20 rows (z 1 … 39 mm) × 21 columns (x −20 … 20 mm), the intruder (D = 6 mm) at x = 0, z = 9 mm.
struct Frame {
  Field n, n0z;
  OccupancyInput in;
  Frame() {
    n.name = "n1";
    n.axes = {{"slice", "", {0}, ""}, {"z", "m", {}, ""}, {"x", "m", {}, ""}};
    for (int r = 0; r < 20; ++r) n.axes[1].coords.push_back((r + 0.5) * kPx);
    for (int a = -10; a <= 10; ++a) n.axes[2].coords.push_back(a * kPx);
    n.value.assign(n.size(), 1.0);
    n0z.name = "n0_z";
    n0z.axes = {n.axes[0], n.axes[1]};
    n0z.value.assign(n0z.size(), 1.0);
    in.intruders = 1;
    in.z = n.axes[1].coords;
    in.x = n.axes[2].coords;
    in.host_diameter = 2e-3;
    in.intruder_diameter = 6e-3;
    in.n = &n;
    in.n0z = &n0z;
    in.heights = {9e-3};
  }
  double& at(double x, double z) {
    const int r = static_cast<int>(std::floor(z / kPx)), a = static_cast<int>(std::lround(x / kPx)) + 10;
    return n.value[r * 21 + a];
  }
};
}  // namespace

TEST(Occupancy, MasksTheCoveredDiskNotTheHaloNorADetachedDip) {
  Frame f;
  int covered = 0;
  for (double x : f.in.x)
    for (double z : f.in.z) {
      const double r = std::hypot(x, z - 9e-3);
      if (r < 3e-3) {
        f.at(x, z) = 0.0;  // the intruder covers it: no host centre
        ++covered;
      } else if (r < 6e-3) {
        f.at(x, z) = 0.95;  // the paper's 5 % halo: never masked
      }
    }
  f.at(2e-3, 31e-3) = 0.8;  // a 20 % dip in the intruder's columns, far above it: noise, not the intruder
  const std::vector<char> m = vb::fields::occupied_pixels(f.in, 0);
  int masked = 0;
  for (std::size_t r = 0; r < f.in.z.size(); ++r)
    for (std::size_t a = 0; a < f.in.x.size(); ++a) {
      const bool want = std::hypot(f.in.x[a], f.in.z[r] - 9e-3) < 3e-3;
      EXPECT_EQ(m[r * f.in.x.size() + a] != 0, want) << "x " << f.in.x[a] << " z " << f.in.z[r];
      masked += m[r * f.in.x.size() + a];
    }
  EXPECT_EQ(masked, covered);
  EXPECT_GT(covered, 4);
}

TEST(Occupancy, WithoutDensitiesTheGeometricExclusionOfTheMeanPosition) {
  Frame f;
  f.in.n = nullptr;
  const std::vector<char> m = vb::fields::occupied_pixels(f.in, 0);
  const double excl = 0.5 * (6e-3 + 2e-3) + kPx;  // contact distance and a pixel
  for (std::size_t r = 0; r < f.in.z.size(); ++r)
    for (std::size_t a = 0; a < f.in.x.size(); ++a) {
      const double x = f.in.x[a], z = f.in.z[r];
      const bool reach = std::fabs(x) - 0.5 * kPx < 4e-3;
      EXPECT_EQ(m[r * f.in.x.size() + a] != 0, reach && std::hypot(x, z - 9e-3) < excl) << x << " " << z;
    }
  // No intruder height: nothing can be placed, nothing is masked.
  f.in.heights.clear();
  for (char c : vb::fields::occupied_pixels(f.in, 0)) EXPECT_EQ(c, 0);
  EXPECT_EQ(vb::fields::occupancy_name(1, -1), "occupied1");
  EXPECT_EQ(vb::fields::occupancy_name(2, 3), "occupied2_b3");
  EXPECT_EQ(vb::fields::occupancy_name(0, -1), "");
}
